//! Declared length units on the command line: `--unit`, a `# unit:` line in
//! the input, their conflict, the reports and JSON that name the unit, and the
//! warning for a unit the points' extent makes implausible.

mod common;

use common::pairs::{csv, exact_pairs, truth};
use common::{Scratch, assert_mentions, assert_success, framereg, json, p, stderr, stdout};
use framereg::core::{Point3, PointPair};

/// The hand-made pairs in metres (they are millimetres).
fn metre_pairs() -> Vec<PointPair> {
    exact_pairs()
        .iter()
        .map(|pair| {
            PointPair::new(
                Point3::from(pair.source.coords / 1000.0),
                Point3::from(pair.target.coords / 1000.0),
            )
        })
        .collect()
}

#[test]
fn undeclared_lengths_are_input_units_and_null_in_the_json() {
    let scratch = Scratch::new("units", "undeclared");
    let input = scratch.write("pairs.csv", &csv(&exact_pairs()));
    let output = framereg(&["register", p(&input)]);
    assert_success(&output);
    let report = stdout(&output);
    assert_mentions(
        &report,
        &[
            "lengths in input units",
            "x, y, z input units;",
            "RMS residual:     0.000000 input units",
        ],
    );
    assert!(!report.contains(" mm"), "{report}");
    let value = json(&stdout(&framereg(&["register", p(&input), "--json"])));
    assert!(value["unit"].is_null(), "{value}");
}

#[test]
fn a_flag_or_a_comment_declares_the_unit() {
    let scratch = Scratch::new("units", "declared");
    let metres = scratch.write("m.csv", &csv(&metre_pairs()));
    let output = framereg(&["register", p(&metres), "--unit", "m"]);
    assert_success(&output);
    assert_mentions(
        &stdout(&output),
        &[
            "lengths in m\n",
            "x, y, z m;",
            "largest residual: 0.000000000 m",
        ],
    );
    assert_eq!(stderr(&output), "", "a plausible unit warns of nothing");

    let commented = scratch.write("c.csv", &format!("# unit: m\n{}", csv(&metre_pairs())));
    let out = scratch.path("cell.json");
    let output = framereg(&["register", p(&commented), "-o", p(&out)]);
    assert_success(&output);
    let file = json(&std::fs::read_to_string(&out).unwrap());
    assert_eq!(file["unit"], "m");
    // The same unit both ways is fine; two different ones are an input error
    // naming the comment's line.
    assert_success(&framereg(&["register", p(&commented), "--unit", "m"]));
    let output = framereg(&["register", p(&commented), "--unit", "mm"]);
    assert_eq!(output.status.code(), Some(1));
    assert_mentions(
        &stderr(&output),
        &["c.csv, line 1: the file declares `# unit: m` but --unit mm"],
    );
    let bad = scratch.write(
        "bad.csv",
        &format!("# unit: furlong\n{}", csv(&exact_pairs())),
    );
    let output = framereg(&["register", p(&bad)]);
    assert_eq!(output.status.code(), Some(1));
    assert_mentions(&stderr(&output), &["bad.csv, line 1:", "\"furlong\""]);
}

#[test]
fn metres_labelled_millimetres_warn_and_name_the_likely_unit() {
    let scratch = Scratch::new("units", "implausible");
    let metres = scratch.write("m.csv", &csv(&metre_pairs()));
    let output = framereg(&["register", p(&metres), "--unit", "mm", "--json"]);
    assert_success(&output);
    let warnings = stderr(&output);
    assert_mentions(
        &warnings,
        &[
            "warning: the points span 0.",
            " mm",
            "small for data measured in mm",
            "are they in m",
        ],
    );
    let value = json(&stdout(&output));
    assert_eq!(value["unit"], "mm");
    let messages = value["diagnostics"]["warnings"].as_array().unwrap();
    assert!(
        messages
            .iter()
            .any(|m| m.as_str().unwrap().contains("are they in m")),
        "{messages:?}"
    );
    // The same points declared in metres pass.
    let output = framereg(&["register", p(&metres), "--unit", "m", "--json"]);
    assert!(!stderr(&output).contains("warning"), "{}", stderr(&output));
}

#[test]
fn local_and_average_carry_the_unit() {
    let scratch = Scratch::new("units", "local");
    // Twelve pairs so that two zones can be fitted.
    let pairs: Vec<PointPair> = (0..12)
        .map(|k| {
            let k = f64::from(k);
            let source = Point3::new(
                0.1 * k,
                0.05 * (k * 0.9).sin(),
                0.04 * (k * 1.7).cos() + 0.01 * k,
            );
            PointPair::new(
                source,
                Point3::from((truth() * (source * 1000.0)).coords / 1000.0),
            )
        })
        .collect();
    let input = scratch.write("pairs.csv", &format!("# unit: m\n{}", csv(&pairs)));
    let model = scratch.path("model.json");
    let output = framereg(&[
        "local",
        p(&input),
        "--zones",
        "1",
        "-o",
        p(&model),
        "--json",
    ]);
    assert_success(&output);
    assert_eq!(json(&stdout(&output))["unit"], "m");
    let output = framereg(&["local", p(&input), "--zones", "1", "-o", p(&model)]);
    assert_mentions(&stdout(&output), &["RMS (m)", "max (m)"]);

    let a = scratch.path("a.json");
    assert_success(&framereg(&["register", p(&input), "--json", "-o", p(&a)]));
    let output = framereg(&["average", p(&a), p(&a)]);
    assert_success(&output);
    assert_mentions(
        &stdout(&output),
        &["x, y, z m;", "translation: max 0.000000 m"],
    );
    let output = framereg(&["average", p(&a), p(&a), "--unit", "mm"]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
}

#[test]
fn convert_and_userframe_state_the_unit() {
    let scratch = Scratch::new("units", "convert");
    let input = scratch.write("pairs.csv", &format!("# unit: m\n{}", csv(&metre_pairs())));
    let cell = scratch.path("cell.json");
    assert_success(&framereg(&[
        "register",
        p(&input),
        "--json",
        "-o",
        p(&cell),
    ]));
    let pose = "0.1, 0.05, 0.02, 180, 0, 90";
    let output = framereg(&[
        "convert",
        "--registration",
        p(&cell),
        "--pose",
        pose,
        "--json",
    ]);
    assert_success(&output);
    assert_eq!(json(&stdout(&output))["unit"], "m");
    let output = framereg(&[
        "convert",
        "--registration",
        p(&cell),
        "--pose",
        pose,
        "--unit",
        "mm",
    ]);
    assert_eq!(output.status.code(), Some(2));
    assert_mentions(&stderr(&output), &["--unit mm contradicts", "\"m\""]);
    let output = framereg(&[
        "userframe",
        "--p1",
        "0,0,0",
        "--p2",
        "1,0,0",
        "--p3",
        "0,1,0",
        "--unit",
        "in",
        "--json",
    ]);
    assert_success(&output);
    assert_eq!(json(&stdout(&output))["unit"], "in");
}

#[test]
fn methods_say_which_parameters_are_lengths_in_the_unit() {
    let output = framereg(&["methods", "--unit", "m"]);
    assert_success(&output);
    assert_mentions(
        &stdout(&output),
        &["--param threshold=VALUE [length, m]", "lengths in m"],
    );
    let output = framereg(&["methods"]);
    assert_mentions(&stdout(&output), &["--param threshold=VALUE [length]"]);
}
