//! End-to-end test of `framereg demo`: the paper's study on the digital twin,
//! Table I beside the published values, the improvements, the report folder.

mod common;
use common::{Scratch, assert_success, f64_at, framereg, json, p, stdout};

#[test]
fn demo_prints_table_one_beside_the_paper_and_writes_its_report() {
    let scratch = Scratch::new("cli_demo", "table");
    let report = scratch.path("report");
    let output = framereg(&["demo", "-o", p(&report)]);
    assert_success(&output);
    let text = stdout(&output);
    for needle in [
        "R1: Table I",
        "R2: Table I",
        "short-hand  three-point",
        "average     elementwise",
        // The paper's published R2 Long Hand figures, beside the twin's.
        "2.711 ± 0.943",
        "improvements over the paper's registration",
        "long-hand/recentre",
        "sample std (n - 1)",
    ] {
        assert!(text.contains(needle), "{needle:?} missing:\n{text}");
    }
    assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
    for file in [
        "index.md",
        "results.json",
        "sites.csv",
        "seats.csv",
        "error_vs_distance_R1.svg",
        "error_map_R2.svg",
    ] {
        assert!(report.join(file).is_file(), "{file}");
    }
}

#[test]
fn demo_json_is_the_evaluate_object_and_repeats_for_a_seed() {
    let scratch = Scratch::new("cli_demo", "json");
    let run = |dir: &str| {
        let output = framereg(&["demo", "--json", "--seed", "3", "-o", p(&scratch.path(dir))]);
        assert_success(&output);
        json(&stdout(&output))
    };
    let value = run("a");
    assert_eq!(
        (
            value["scenario"].as_str(),
            value["seed"].as_u64(),
            value["unit"].as_str()
        ),
        (Some("paper"), Some(3), Some("mm"))
    );
    let results = value["results"].as_array().unwrap();
    let cases: Vec<&str> = results
        .iter()
        .filter(|r| r["robot"] == "R2")
        .map(|r| r["case"].as_str().unwrap())
        .collect();
    for case in ["short-hand", "long-hand", "cop", "average", "pooled"] {
        assert!(cases.contains(&case), "{case}");
    }
    for row in results {
        assert_eq!(row["n_sites"], 32);
        assert!(f64_at(row, "/translation/mean") > 0.0);
    }
    assert!(value["sites_csv"].as_str().unwrap().ends_with("sites.csv"));
    // Same seed, same numbers (the report path aside).
    let mut again = run("b");
    again["sites_csv"] = value["sites_csv"].clone();
    assert_eq!(value, again);
}
