//! End-to-end tests of `framereg userframe`: the three-point user frame from
//! the command line, and its errors. Every test runs the real binary.

mod common;
use common::{assert_success, f64_at, framereg, json, stderr, stdout};

#[test]
fn userframe_simple_case() {
    let args = [
        "userframe",
        "--p1",
        "500,200,0",
        "--p2",
        "500,350,0",
        "--p3",
        "400,200,0",
    ];
    let output = framereg(&args);
    assert_success(&output);
    let values: Vec<f64> = stdout(&output)
        .trim()
        .split(',')
        .map(|v| v.trim().parse().unwrap())
        .collect();
    for (got, want) in values.iter().zip([500.0, 200.0, 0.0, 0.0, 0.0, 90.0]) {
        assert!((got - want).abs() < 1e-12, "{values:?}");
    }
    let mut rounded = args.to_vec();
    rounded.extend(["--decimals", "3"]);
    assert_eq!(stdout(&framereg(&rounded)).trim(), "500, 200, 0, 0, 0, 90");
    let mut kuka = args.to_vec();
    kuka.extend(["--convention", "kuka", "--json"]);
    let output = framereg(&kuka);
    assert_success(&output);
    let value = json(&stdout(&output));
    assert_eq!(value["convention"], "kuka");
    let pose: Vec<f64> = value["pose"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    for (got, want) in pose.iter().zip([500.0, 200.0, 0.0, 90.0, 0.0, 0.0]) {
        assert!((got - want).abs() < 1e-12, "{pose:?}");
    }
    assert!((f64_at(&value, "/reference_from_user/rotation/1/0") - 1.0).abs() < 1e-15);
}

#[test]
fn userframe_negative_coordinates_and_errors() {
    let output = framereg(&[
        "userframe",
        "--p1",
        "-10,0,5",
        "--p2",
        "90,0,5",
        "--p3",
        "-10,80,5",
    ]);
    assert_success(&output);
    assert_eq!(stdout(&output).trim(), "-10, 0, 5, 0, 0, 0");
    let json_pose = framereg(&[
        "userframe",
        "--p1",
        "-10,0,5",
        "--p2",
        "90,0,5",
        "--p3",
        "-10,80,5",
        "--json",
    ]);
    assert_success(&json_pose);
    assert_eq!(json(&stdout(&json_pose))["convention"], "xyzrpy");
    let collinear = framereg(&[
        "userframe",
        "--p1",
        "0,0,0",
        "--p2",
        "1,0,0",
        "--p3",
        "2,0,0",
    ]);
    assert_eq!(collinear.status.code(), Some(1));
    assert!(
        stderr(&collinear).contains("collinear"),
        "{}",
        stderr(&collinear)
    );
    let short = framereg(&["userframe", "--p1", "0,0", "--p2", "1,0,0", "--p3", "2,0,0"]);
    assert_eq!(short.status.code(), Some(2));
    assert!(
        stderr(&short).contains("three numbers"),
        "{}",
        stderr(&short)
    );
}

/// Issue 16: p3 nearly on the line p1p2 (2 µm off on a 100 mm edge) is warned
/// about, on standard error and in the JSON; a well-spread triangle is not.
#[test]
fn userframe_warns_when_p3_is_nearly_on_the_line_p1p2() {
    let nearly = [
        "userframe",
        "--p1",
        "0,0,0",
        "--p2",
        "100,0,0",
        "--p3",
        "30,0.002,0",
        "--json",
    ];
    let output = framereg(&nearly);
    assert_success(&output);
    assert!(
        stderr(&output).contains("warning: --p3 is nearly on the line"),
        "{}",
        stderr(&output)
    );
    let value = json(&stdout(&output));
    let warnings = value["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1, "{value}");
    assert!(warnings[0].as_str().unwrap().contains("180 degrees"));
    let spread = framereg(&[
        "userframe",
        "--p1",
        "0,0,0",
        "--p2",
        "100,0,0",
        "--p3",
        "30,80,0",
        "--json",
    ]);
    assert_success(&spread);
    assert!(!stderr(&spread).contains("warning"), "{}", stderr(&spread));
    assert_eq!(
        json(&stdout(&spread))["warnings"].as_array().unwrap().len(),
        0
    );
}
