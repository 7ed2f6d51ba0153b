//! End-to-end test of `framereg methods`: every estimator of the registry is
//! listed.

mod common;
use common::{assert_success, framereg, json, stdout};

#[test]
fn methods_lists_every_estimator() {
    let output = framereg(&["methods"]);
    assert_success(&output);
    let text = stdout(&output);
    for name in ["kabsch", "umeyama", "horn", "three-point"] {
        assert!(text.contains(name), "{name} missing:\n{text}");
    }
    assert!(
        text.contains("confidence=VALUE [number] (default 0.999)"),
        "{text}"
    );
    let output = framereg(&["methods", "--json"]);
    assert_success(&output);
    let value = json(&stdout(&output));
    let names: Vec<&str> = value
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    for name in ["kabsch", "umeyama", "horn", "three-point"] {
        assert!(names.contains(&name), "{names:?}");
    }
    for method in value.as_array().unwrap() {
        assert!(
            method["description"]
                .as_str()
                .is_some_and(|d| !d.is_empty())
        );
        for param in method["params"].as_array().unwrap() {
            for field in ["name", "kind", "unit", "default", "description"] {
                assert!(param.get(field).is_some(), "{field} missing in {param}");
            }
        }
    }
}
