//! End-to-end tests of `framereg convert`: poses between vendor conventions and
//! registration files, and the errors on bad files and poses. Every test runs
//! the real binary in a scratch directory of its own.

use framereg::core::Point3;

mod common;
use common::pairs::{csv, exact_pairs, truth};
use common::{Scratch, assert_mentions, assert_success, framereg, json, p, stderr, stdout};

#[test]
fn convert_round_trips_through_a_registration_file() {
    let scratch = Scratch::new("cli", "convert");
    let input = scratch.write("pairs.csv", &csv(&exact_pairs()));
    let cell = scratch.path("cell.json");
    assert_success(&framereg(&["register", p(&input), "-o", p(&cell)]));
    let original = "100, -50, 20, 180, 0, 90";
    let forward = framereg(&["convert", "--registration", p(&cell), "--pose", original]);
    assert_success(&forward);
    let mapped = stdout(&forward).trim().to_string();
    // Eq. 12: the position is mapped by the transform.
    let values: Vec<f64> = mapped
        .split(',')
        .map(|v| v.trim().parse().unwrap())
        .collect();
    let expected = truth() * Point3::new(100.0, -50.0, 20.0);
    for i in 0..3 {
        assert!((values[i] - expected[i]).abs() < 1e-9, "{mapped}");
    }
    let back = framereg(&[
        "convert",
        "--registration",
        p(&cell),
        "--pose",
        &mapped,
        "--inverse",
    ]);
    assert_success(&back);
    let values: Vec<f64> = stdout(&back)
        .trim()
        .split(',')
        .map(|v| v.trim().parse().unwrap())
        .collect();
    let wanted = [100.0, -50.0, 20.0, 180.0, 0.0, 90.0];
    for (got, want) in values.iter().zip(wanted) {
        assert!((got - want).abs() < 1e-9, "{values:?}");
    }
}

#[test]
fn convert_json_and_other_conventions() {
    let scratch = Scratch::new("cli", "convert-json");
    let cell = scratch.write(
        "cell.json",
        r#"{"target_from_source": {"rotation": [[0, -1, 0], [1, 0, 0], [0, 0, 1]],
            "translation": [10, 20, 30]}}"#,
    );
    let output = framereg(&[
        "convert",
        "--registration",
        p(&cell),
        "--convention",
        "abb",
        "--pose",
        "1,2,3,1,0,0,0",
        "--json",
    ]);
    assert_success(&output);
    let value = json(&stdout(&output));
    assert_eq!(value["convention"], "abb");
    assert_eq!(value["direction"], "source-to-target");
    let pose: Vec<f64> = value["pose"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let expected = [8.0, 21.0, 33.0, 0.5f64.sqrt(), 0.0, 0.0, 0.5f64.sqrt()];
    for (got, want) in pose.iter().zip(expected) {
        assert!((got - want).abs() < 1e-12, "{pose:?}");
    }
    // A scale is applied when present (Eq. 12 with s R p + t).
    let scaled = scratch.write(
        "scaled.json",
        r#"{"target_from_source": {"rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
            "translation": [0, 0, 0]}, "scale": 2}"#,
    );
    let output = framereg(&[
        "convert",
        "--registration",
        p(&scaled),
        "--pose",
        "1,2,3,0,0,0",
    ]);
    assert_success(&output);
    assert_eq!(stdout(&output).trim(), "2, 4, 6, 0, 0, 0");
}

#[test]
fn convert_reports_bad_files_and_poses() {
    let scratch = Scratch::new("cli", "convert-bad");
    let broken = scratch.write(
        "broken.json",
        "{\n  \"target_from_source\": {\n    \"rotation\": 5\n",
    );
    let output = framereg(&[
        "convert",
        "--registration",
        p(&broken),
        "--pose",
        "0,0,0,0,0,0",
    ]);
    assert_eq!(output.status.code(), Some(1));
    assert_mentions(
        &stderr(&output),
        &["broken.json, line 3", "not a registration file"],
    );
    // A fusion model goes through the same located JSON reader.
    let output = framereg(&["convert", "--model", p(&broken), "--pose", "0,0,0,0,0,0"]);
    assert_eq!(output.status.code(), Some(1));
    assert_mentions(
        &stderr(&output),
        &[
            "broken.json, line 4, column 0",
            "not a fusion model file: EOF",
        ],
    );

    let missing = scratch.write("missing.json", "{\"method\": \"kabsch\"}");
    let output = framereg(&[
        "convert",
        "--registration",
        p(&missing),
        "--pose",
        "0,0,0,0,0,0",
    ]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output).contains("target_from_source"),
        "{}",
        stderr(&output)
    );

    let mirror = scratch.write(
        "mirror.json",
        r#"{"target_from_source": {"rotation": [[1, 0, 0], [0, 1, 0], [0, 0, -1]],
            "translation": [0, 0, 0]}}"#,
    );
    let output = framereg(&[
        "convert",
        "--registration",
        p(&mirror),
        "--pose",
        "0,0,0,0,0,0",
    ]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output).contains("not a rotation"),
        "{}",
        stderr(&output)
    );

    let cell = scratch.write(
        "cell.json",
        r#"{"target_from_source": {"rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
            "translation": [0, 0, 0]}}"#,
    );
    let output = framereg(&["convert", "--registration", p(&cell), "--pose", "1,2,3"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output).contains("needs 6 values, got 3"),
        "{}",
        stderr(&output)
    );
    let output = framereg(&[
        "convert",
        "--registration",
        p(&cell),
        "--pose",
        "1,2,x,0,0,0",
    ]);
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("(z)"), "{}", stderr(&output));
}
