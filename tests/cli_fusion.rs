//! The `average`, `local` and `convert --model` subcommands, run as the real
//! binary.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

mod common;
use common::{Scratch, assert_mentions, assert_success, framereg, p, stderr, stdout};

/// `target = Rz(yaw_deg) · source + t`.
fn map(yaw_deg: f64, t: [f64; 3], p: [f64; 3]) -> [f64; 3] {
    let (s, c) = yaw_deg.to_radians().sin_cos();
    [
        c * p[0] - s * p[1] + t[0],
        s * p[0] + c * p[1] + t[1],
        p[2] + t[2],
    ]
}

/// Writes a pair CSV of exact pairs on a grid for `Rz(yaw) + t`.
fn write_pairs(file: &Path, yaw_deg: f64, t: [f64; 3], n: usize) {
    let mut text = String::from("src_x,src_y,src_z,dst_x,dst_y,dst_z\n");
    for i in 0..n {
        let p = [
            (i % 10) as f64 * 60.0,
            ((i / 10) % 10) as f64 * 45.0,
            ((i * 7) % 11) as f64 * 30.0,
        ];
        let q = map(yaw_deg, t, p);
        text.push_str(&format!(
            "{},{},{},{},{},{}\n",
            p[0], p[1], p[2], q[0], q[1], q[2]
        ));
    }
    fs::write(file, text).unwrap();
}

/// `framereg register PAIRS -o REG` for `Rz(yaw) + t`; returns REG.
fn registration(dir: &Path, name: &str, yaw_deg: f64, t: [f64; 3]) -> PathBuf {
    let pairs = dir.join(format!("{name}.csv"));
    write_pairs(&pairs, yaw_deg, t, 12);
    let reg = dir.join(format!("{name}.json"));
    let out = framereg(&["register", p(&pairs), "--json", "-o", p(&reg)]);
    assert!(out.status.success(), "{}", stderr(&out));
    reg
}

/// The JSON a successful run printed.
fn json(output: &Output) -> Value {
    assert_success(output);
    common::json(&stdout(output))
}

fn numbers(value: &Value) -> Vec<f64> {
    match value {
        Value::Array(items) => items.iter().flat_map(numbers).collect(),
        other => vec![other.as_f64().unwrap()],
    }
}

fn close(a: &[f64], b: &[f64], tolerance: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tolerance)
}

#[test]
fn average_of_identical_registrations_is_the_registration() {
    let scratch = Scratch::new("cli-fusion", "identical");
    let dir = &scratch.dir;
    let reg = registration(dir, "a", 30.0, [600.0, 150.0, 20.0]);
    let input: Value = serde_json::from_str(&fs::read_to_string(&reg).unwrap()).unwrap();
    for method in [
        "chordal",
        "markley",
        "karcher",
        "biinvariant",
        "median",
        "elementwise",
    ] {
        let out = json(&framereg(&[
            "average",
            p(&reg),
            p(&reg),
            "--method",
            method,
            "--json",
        ]));
        assert_eq!(out["method"], method);
        assert_eq!(out["n_inputs"], 2);
        assert!(
            close(
                &numbers(&out["target_from_source"]["rotation"]),
                &numbers(&input["target_from_source"]["rotation"]),
                1e-12
            ),
            "{method}: {out}"
        );
        assert!(
            close(
                &numbers(&out["target_from_source"]["translation"]),
                &numbers(&input["target_from_source"]["translation"]),
                1e-9
            ),
            "{method}: {out}"
        );
    }
    // The workspace mean takes its volume as parameters.
    let out = json(&framereg(&[
        "average",
        p(&reg),
        p(&reg),
        "--method",
        "workspace",
        "--param",
        "center=300,200,100",
        "--param",
        "size=600,400,300",
        "--json",
    ]));
    assert!(close(
        &numbers(&out["target_from_source"]["translation"]),
        &numbers(&input["target_from_source"]["translation"]),
        1e-9
    ));
    // The output is a registration file again: convert reads it.
    let mean = dir.join("mean.json");
    let written = framereg(&["average", p(&reg), p(&reg), "--json", "-o", p(&mean)]);
    assert!(written.status.success(), "{}", stderr(&written));
    assert!(stdout(&written).is_empty());
    let converted = framereg(&[
        "convert",
        "--registration",
        p(&mean),
        "--pose",
        "10,0,0,0,0,0",
        "--decimals",
        "6",
    ]);
    assert!(converted.status.success(), "{}", stderr(&converted));
    let q = map(30.0, [600.0, 150.0, 20.0], [10.0, 0.0, 0.0]);
    let values: Vec<f64> = stdout(&converted)
        .split(',')
        .map(|v| v.trim().parse().unwrap())
        .collect();
    assert!(close(&values[..3], &q, 1e-6), "{values:?}");
}

#[test]
fn chordal_and_elementwise_differ_on_rotated_inputs() {
    let scratch = Scratch::new("cli-fusion", "rotated");
    let dir = &scratch.dir;
    let a = registration(dir, "a", 20.0, [100.0, 0.0, 0.0]);
    let b = registration(dir, "b", -20.0, [-100.0, 0.0, 0.0]);

    let chordal = framereg(&["average", p(&a), p(&b), "--method", "chordal"]);
    assert!(chordal.status.success(), "{}", stderr(&chordal));
    assert!(stdout(&chordal).contains("target_from_source"));
    // A proper mean is rigid: no defect warning (the two inputs, 40° apart,
    // are warned about as most likely of different frames).
    assert!(
        !stderr(&chordal).contains("not a rigid transform"),
        "{}",
        stderr(&chordal)
    );
    assert!(
        stderr(&chordal).contains("40.0 deg apart"),
        "{}",
        stderr(&chordal)
    );

    let raw = framereg(&["average", p(&a), p(&b), "--method", "elementwise"]);
    assert!(raw.status.success(), "{}", stderr(&raw));
    assert!(stdout(&raw).contains("raw element-wise mean"));
    let warnings = stderr(&raw);
    assert!(
        warnings.contains("warning:") && warnings.contains("orthogonality defect"),
        "{warnings}"
    );

    let chordal = json(&framereg(&[
        "average",
        p(&a),
        p(&b),
        "--method",
        "chordal",
        "--json",
    ]));
    let raw = json(&framereg(&[
        "average",
        p(&a),
        p(&b),
        "--method",
        "elementwise",
        "--json",
    ]));
    // Both return the identity rotation, a proper one.
    let identity = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    assert!(close(
        &numbers(&chordal["target_from_source"]["rotation"]),
        &identity,
        1e-9
    ));
    assert!(close(
        &numbers(&raw["target_from_source"]["rotation"]),
        &identity,
        1e-9
    ));
    assert!(chordal.get("element_wise").is_none());
    // Only the element-wise mean reports its shrunk, non-rigid matrix.
    let determinant = raw["element_wise"]["determinant"].as_f64().unwrap();
    let cos = 20f64.to_radians().cos();
    assert!((determinant - cos * cos).abs() < 1e-9, "{determinant}");
    assert!(
        raw["element_wise"]["orthogonality_defect"]
            .as_f64()
            .unwrap()
            > 0.1
    );
    // The defect, and the inputs 40° apart (issue 16): two warnings.
    let warnings = raw["diagnostics"]["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 2, "{raw}");
    assert!(
        warnings[0]
            .as_str()
            .unwrap()
            .contains("not a rigid transform"),
        "{raw}"
    );
    assert!(
        warnings[1].as_str().unwrap().contains("40.0 deg apart"),
        "{raw}"
    );
    // The spread is the half angle.
    let spread = chordal["spread"]["max_rotation_deg"].as_f64().unwrap();
    assert!((spread - 20.0).abs() < 1e-6, "{spread}");

    // Weights pull the mean towards the heavier input.
    let weighted = json(&framereg(&[
        "average",
        p(&a),
        p(&b),
        "--weights",
        "1,0",
        "--json",
    ]));
    let translation = numbers(&weighted["target_from_source"]["translation"]);
    assert!(
        close(&translation, &[100.0, 0.0, 0.0], 1e-6),
        "{translation:?}"
    );
}

#[test]
fn bad_weights_and_methods_are_usage_errors_without_output() {
    let scratch = Scratch::new("cli-fusion", "weights");
    let dir = &scratch.dir;
    let a = registration(dir, "a", 5.0, [1.0, 2.0, 3.0]);
    let out_file = dir.join("out.json");
    for weights in ["1,-1", "1", "0,0", "1,x"] {
        let out = framereg(&[
            "average",
            p(&a),
            p(&a),
            "--weights",
            weights,
            "--json",
            "-o",
            p(&out_file),
        ]);
        assert_eq!(out.status.code(), Some(2), "{weights}: {}", stderr(&out));
        assert!(stdout(&out).is_empty());
        assert_mentions(&stderr(&out), &["error"]);
        assert!(!out_file.exists(), "{weights}");
    }
    let out = framereg(&["average", p(&a), "--method", "mean"]);
    assert_eq!(out.status.code(), Some(2));
    assert_mentions(&stderr(&out), &["chordal"]);
    let out = framereg(&["average", p(&a), "--method", "chordal", "-p", "size=1,1,1"]);
    assert_eq!(out.status.code(), Some(2));
    // Covariance fusion needs a covariance on every input: a data error.
    let out = framereg(&["average", p(&a), p(&a), "--method", "covariance"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert_mentions(&stderr(&out), &["covariance"]);
}

/// `average` and `local` refuse an `-o` that is one of their inputs, and
/// `average` two inputs that are both standard input: usage errors, the input
/// left as it was.
#[test]
fn output_over_an_input_and_stdin_twice_are_refused() {
    let scratch = Scratch::new("cli-fusion", "overwrite");
    let dir = &scratch.dir;
    let a = registration(dir, "a", 5.0, [1.0, 2.0, 3.0]);
    let b = registration(dir, "b", 6.0, [1.0, 2.0, 3.0]);
    let before = fs::read_to_string(&b).unwrap();
    let out = framereg(&["average", p(&a), p(&b), "-o", p(&b)]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert_mentions(
        &stderr(&out),
        &["would overwrite the input file of REGISTRATION 2"],
    );
    assert_eq!(fs::read_to_string(&b).unwrap(), before);
    let out = framereg(&["average", "-", "-"]);
    assert_eq!(out.status.code(), Some(2));
    assert_mentions(
        &stderr(&out),
        &["REGISTRATION 1 and REGISTRATION 2 cannot both read standard input"],
    );
    let pairs = dir.join("pairs.csv");
    write_pairs(&pairs, 10.0, [0.0, 0.0, 0.0], 12);
    let before = fs::read_to_string(&pairs).unwrap();
    let out = framereg(&["local", p(&pairs), "--zones", "1", "-o", p(&pairs)]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert_mentions(&stderr(&out), &["would overwrite the input file of PAIRS"]);
    assert_eq!(fs::read_to_string(&pairs).unwrap(), before);
}

#[test]
fn malformed_files_are_named() {
    let scratch = Scratch::new("cli-fusion", "malformed");
    let dir = &scratch.dir;
    let a = registration(dir, "a", 5.0, [1.0, 2.0, 3.0]);
    let bad = dir.join("broken.json");
    fs::write(
        &bad,
        "{ \"target_from_source\": { \"rotation\": [[1,0,0],\n",
    )
    .unwrap();
    let out = framereg(&["average", p(&a), p(&bad)]);
    assert_eq!(out.status.code(), Some(1));
    assert_mentions(&stderr(&out), &["broken.json"]);
    assert!(stdout(&out).is_empty());

    let missing = dir.join("no-transform.json");
    fs::write(&missing, "{\"scale\": 1.0}").unwrap();
    let out = framereg(&["average", p(&a), p(&missing)]);
    assert_eq!(out.status.code(), Some(1));
    let message = stderr(&out);
    assert!(
        message.contains("no-transform.json") && message.contains("target_from_source"),
        "{message}"
    );

    let out = framereg(&["convert", "--model", p(&bad), "--pose", "0,0,0,0,0,0"]);
    assert_eq!(out.status.code(), Some(1));
    assert_mentions(&stderr(&out), &["broken.json"]);
    // A registration file is not a model.
    let out = framereg(&["convert", "--model", p(&a), "--pose", "0,0,0,0,0,0"]);
    assert_eq!(out.status.code(), Some(1));
    assert_mentions(&stderr(&out), &["a.json"]);
}

#[test]
fn local_models_map_known_points_through_convert() {
    let scratch = Scratch::new("cli-fusion", "local");
    let dir = &scratch.dir;
    let (yaw, t) = (35.0, [500.0, -120.0, 40.0]);
    let pairs = dir.join("pairs.csv");
    write_pairs(&pairs, yaw, t, 100);
    for (zones, blend) in [("2", false), ("auto", false), ("2", true)] {
        let model = dir.join(format!("model-{zones}-{blend}.json"));
        let mut args = vec!["local", p(&pairs), "--zones", zones, "-o", p(&model)];
        if blend {
            args.push("--blend");
        }
        let out = framereg(&args);
        assert!(out.status.success(), "{zones}: {}", stderr(&out));
        let summary = stdout(&out);
        assert!(summary.contains("zone"), "{summary}");
        assert!(model.exists());
        if zones == "2" {
            assert!(summary.contains("2 zones"), "{summary}");
        }

        let point = [250.0, 180.0, 90.0];
        let q = map(yaw, t, point);
        let pose = format!("{},{},{},0,0,0", point[0], point[1], point[2]);
        let out = framereg(&["convert", "--model", p(&model), "--pose", &pose, "--json"]);
        let converted = json(&out);
        let mapped = numbers(&converted["pose"]);
        assert!(
            close(&mapped[..3], &q, 1e-6),
            "{zones}: {mapped:?} vs {q:?}"
        );
        assert!((mapped[5] - yaw).abs() < 1e-6, "{mapped:?}");

        // Back again, when the model can be inverted.
        let back_pose = format!("{},{},{},0,0,{yaw}", q[0], q[1], q[2]);
        let out = framereg(&[
            "convert",
            "--model",
            p(&model),
            "--pose",
            &back_pose,
            "--inverse",
            "--json",
        ]);
        if out.status.success() {
            let back = numbers(&json(&out)["pose"]);
            assert!(close(&back[..3], &point, 1e-6), "{back:?}");
        } else {
            assert_eq!(out.status.code(), Some(1));
            assert_mentions(&stderr(&out), &["--inverse"]);
        }
    }

    // The JSON summary lists every zone with its pairs.
    let model = dir.join("model.json");
    let out = framereg(&[
        "local",
        p(&pairs),
        "--zones",
        "2",
        "-o",
        p(&model),
        "--json",
    ]);
    let summary = json(&out);
    let zones = summary["zones"].as_array().unwrap();
    assert_eq!(zones.len(), 2);
    let total: u64 = zones.iter().map(|z| z["pairs"].as_u64().unwrap()).sum();
    assert_eq!(total, 100);
}

#[test]
fn local_and_convert_usage_errors() {
    let scratch = Scratch::new("cli-fusion", "usage");
    let dir = &scratch.dir;
    let pairs = dir.join("pairs.csv");
    write_pairs(&pairs, 10.0, [0.0; 3], 20);
    let model = dir.join("m.json");
    let out = framereg(&["local", p(&pairs), "--zones", "0", "-o", p(&model)]);
    assert_eq!(out.status.code(), Some(2));
    let out = framereg(&[
        "local",
        p(&pairs),
        "--zones",
        "2",
        "--method",
        "nope",
        "-o",
        p(&model),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!model.exists());
    // --registration and --model exclude each other.
    let out = framereg(&[
        "convert",
        "--registration",
        p(&model),
        "--model",
        p(&model),
        "--pose",
        "0,0,0,0,0,0",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert_mentions(&stderr(&out), &["cannot be used with"]);
}

/// Issue 16: `local` passes on its zones' warnings, naming a blunder by its
/// input line (the zone's own index once named the wrong pair).
#[test]
fn local_passes_on_a_zone_blunder_named_by_input_line() {
    let scratch = Scratch::new("cli-fusion", "local-warnings");
    let dir = &scratch.dir;
    let (yaw, t) = (20.0, [100.0, 50.0, -30.0]);
    let mut text = String::from("src_x,src_y,src_z,dst_x,dst_y,dst_z\n");
    for i in 0..60 {
        // Two cells 5 m apart, 30 pairs each, interleaved in the file.
        let offset = if i % 2 == 0 { 0.0 } else { 5000.0 };
        let k = i / 2;
        let p = [
            offset + (k % 5) as f64 * 60.0,
            ((k / 5) % 6) as f64 * 45.0,
            ((k * 7) % 11) as f64 * 30.0,
        ];
        let mut q = map(yaw, t, p);
        if i == 45 {
            q[2] += 80.0; // the blunder: input pair 45, line 47
        }
        text.push_str(&format!(
            "{},{},{},{},{},{}\n",
            p[0], p[1], p[2], q[0], q[1], q[2]
        ));
    }
    let pairs = dir.join("pairs.csv");
    fs::write(&pairs, text).unwrap();
    let model = dir.join("model.json");
    let out = framereg(&[
        "local",
        p(&pairs),
        "--zones",
        "2",
        "-o",
        p(&model),
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let summary = json(&out);
    let warnings: Vec<String> = summary["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap().to_string())
        .collect();
    let blunder = warnings
        .iter()
        .find(|w| w.contains("mis-measured"))
        .unwrap_or_else(|| panic!("{warnings:?}"));
    assert!(blunder.starts_with("zone "), "{blunder}");
    assert!(
        blunder.contains("45 (line 47) is likely mis-measured"),
        "{blunder}"
    );
    assert!(stderr(&out).contains("line 47"), "{}", stderr(&out));
}
