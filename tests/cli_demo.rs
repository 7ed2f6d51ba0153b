//! End-to-end test of `framereg demo`: every registry method runs on both
//! cases, in the readable and the JSON output.

use framereg::estimate::registry;

mod common;
use common::{assert_success, f64_at, framereg, json, stdout};

#[test]
fn demo_runs_every_method() {
    let output = framereg(&["demo"]);
    assert_success(&output);
    let text = stdout(&output);
    for info in registry::methods() {
        assert!(text.contains(&info.name), "{} missing:\n{text}", info.name);
    }
    assert!(!text.contains("failed"), "{text}");
    let output = framereg(&["demo", "--json", "--seed", "3"]);
    assert_success(&output);
    let value = json(&stdout(&output));
    assert_eq!(value["seed"], 3);
    let rows = value["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2 * registry::methods().len());
    for row in rows {
        assert!(row["error"].is_null(), "{row}");
        if !row["skipped"].is_null() {
            let method = row["method"].as_str().unwrap();
            let info = registry::methods()
                .into_iter()
                .find(|m| m.name == method)
                .unwrap();
            assert!(
                info.details.min_pairs as u64 > row["n_pairs"].as_u64().unwrap(),
                "{row}"
            );
            continue;
        }
        let error = f64_at(row, "/score/translation_error_mm");
        assert!(error < 5.0, "{row}");
        assert!(f64_at(row, "/score/rotation_error_deg") < 1.0, "{row}");
    }
}
