//! End-to-end tests of `framereg evaluate`: the JSON contract, methods files
//! in TOML and JSON, a scenario folder, and the errors.

mod common;
use common::{Scratch, assert_mentions, assert_success, framereg, json, p, stderr, stdout};

const METHODS: &str = "\
[[method]]
kind = \"estimator\"
name = \"three-point\"
cases = [\"short-hand\", \"long-hand\"]

[[method]]
kind = \"average\"
name = \"chordal\"
";

#[test]
fn evaluate_prints_the_json_contract_and_writes_the_sites_csv() {
    let scratch = Scratch::new("cli_evaluate", "json");
    let methods = scratch.write("methods.toml", METHODS);
    let report = scratch.path("report");
    let output = framereg(&[
        "evaluate",
        "--scenario",
        "paper",
        "--methods",
        p(&methods),
        "-o",
        p(&report),
        "--json",
    ]);
    assert_success(&output);
    let value = json(&stdout(&output));
    assert_eq!(value["scenario"], "paper");
    assert_eq!(value["unit"], "mm");
    let results = value["results"].as_array().unwrap();
    assert_eq!(results.len(), 6); // 2 robots × (2 cases + the average)
    let first = &results[0];
    for key in [
        "robot",
        "case",
        "method",
        "n_sites",
        "translation",
        "rotation_deg",
        "correlation_with_distance",
    ] {
        assert!(!first[key].is_null(), "{key}: {first}");
    }
    assert_eq!(
        (
            first["robot"].as_str(),
            first["case"].as_str(),
            first["method"].as_str()
        ),
        (Some("R1"), Some("short-hand"), Some("three-point"))
    );
    for field in ["mean", "std", "max"] {
        assert!(first["translation"][field].is_f64(), "{field}");
    }
    let ks = value["ks"].as_array().unwrap();
    assert_eq!(ks.len(), 6); // 3 results per robot: 3 pairs each
    for test in ks {
        assert!(test["a"].as_str().unwrap().contains('/'));
        assert_eq!(
            test["significant"].as_bool().unwrap(),
            test["pvalue"].as_f64().unwrap() < 0.05
        );
    }
    let sites = std::fs::read_to_string(value["sites_csv"].as_str().unwrap()).unwrap();
    assert!(
        sites.starts_with("robot,case,method,site,distance,translation_error,rotation_error_deg\n")
    );
    assert_eq!(sites.lines().count(), 1 + 6 * 32);
}

#[test]
fn evaluate_reads_a_scenario_folder_and_json_methods() {
    let scratch = Scratch::new("cli_evaluate", "folder");
    let folder = scratch.path("paper");
    assert_success(&framereg(&[
        "simulate",
        "--scenario",
        "paper",
        "-o",
        p(&folder),
    ]));
    let methods = scratch.write(
        "methods.json",
        r#"{"methods": [{"kind": "estimator", "name": "kabsch", "cases": ["long-hand"]}]}"#,
    );
    let output = framereg(&[
        "evaluate",
        "--scenario",
        p(&folder),
        "--methods",
        p(&methods),
    ]);
    assert_success(&output);
    let text = stdout(&output);
    assert_mentions(&text, &["recorded", "long-hand", "kabsch", "R2"]);
}

#[test]
fn evaluate_refuses_a_bad_methods_file_with_its_line() {
    let scratch = Scratch::new("cli_evaluate", "bad");
    let methods = scratch.write(
        "methods.toml",
        "[[method]]\nkind = \"estimator\"\nname = \"kabsch\"\ncolour = \"red\"\n",
    );
    let output = framereg(&["evaluate", "--scenario", "paper", "--methods", p(&methods)]);
    assert_eq!(output.status.code(), Some(2));
    assert_mentions(&stderr(&output), &["methods.toml", "line 4", "colour"]);
    let unknown = scratch.write(
        "unknown.toml",
        "[[method]]\nkind = \"estimator\"\nname = \"icp\"\n",
    );
    let output = framereg(&["evaluate", "--scenario", "paper", "--methods", p(&unknown)]);
    assert_eq!(output.status.code(), Some(2));
    assert_mentions(&stderr(&output), &["method 0", "icp"]);
    let output = framereg(&["evaluate", "--scenario", "no-such-scenario"]);
    assert_eq!(output.status.code(), Some(2));
    assert_mentions(&stderr(&output), &["no-such-scenario", "paper"]);
}
