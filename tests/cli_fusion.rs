//! The `average`, `local` and `convert --model` subcommands, run as the real
//! binary.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicU64, Ordering};

use serde_json::Value;

fn binary() -> Command {
    Command::new(env!("CARGO_BIN_EXE_framereg"))
}

/// A fresh directory for one test.
fn scratch(tag: &str) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let dir = std::env::temp_dir().join(format!(
        "framereg-cli-fusion-{tag}-{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(args: &[&str]) -> Output {
    binary().args(args).output().unwrap()
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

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
    let out = run(&["register", path(&pairs), "--json", "-o", path(&reg)]);
    assert!(out.status.success(), "{}", stderr(&out));
    reg
}

fn json(output: &Output) -> Value {
    assert!(output.status.success(), "{}", stderr(output));
    serde_json::from_str(&stdout(output)).unwrap()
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
    let dir = scratch("identical");
    let reg = registration(&dir, "a", 30.0, [600.0, 150.0, 20.0]);
    let input: Value = serde_json::from_str(&fs::read_to_string(&reg).unwrap()).unwrap();
    for method in [
        "chordal",
        "markley",
        "karcher",
        "biinvariant",
        "median",
        "elementwise",
    ] {
        let out = json(&run(&[
            "average",
            path(&reg),
            path(&reg),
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
    let out = json(&run(&[
        "average",
        path(&reg),
        path(&reg),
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
    let written = run(&[
        "average",
        path(&reg),
        path(&reg),
        "--json",
        "-o",
        path(&mean),
    ]);
    assert!(written.status.success(), "{}", stderr(&written));
    assert!(stdout(&written).is_empty());
    let converted = run(&[
        "convert",
        "--registration",
        path(&mean),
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
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn chordal_and_elementwise_differ_on_rotated_inputs() {
    let dir = scratch("rotated");
    let a = registration(&dir, "a", 20.0, [100.0, 0.0, 0.0]);
    let b = registration(&dir, "b", -20.0, [-100.0, 0.0, 0.0]);

    let chordal = run(&["average", path(&a), path(&b), "--method", "chordal"]);
    assert!(chordal.status.success(), "{}", stderr(&chordal));
    assert!(stdout(&chordal).contains("target_from_source"));
    assert!(
        !stderr(&chordal).contains("warning:"),
        "{}",
        stderr(&chordal)
    );

    let raw = run(&["average", path(&a), path(&b), "--method", "elementwise"]);
    assert!(raw.status.success(), "{}", stderr(&raw));
    assert!(stdout(&raw).contains("raw element-wise mean"));
    let warnings = stderr(&raw);
    assert!(
        warnings.contains("warning:") && warnings.contains("orthogonality defect"),
        "{warnings}"
    );

    let chordal = json(&run(&[
        "average",
        path(&a),
        path(&b),
        "--method",
        "chordal",
        "--json",
    ]));
    let raw = json(&run(&[
        "average",
        path(&a),
        path(&b),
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
    assert_eq!(
        raw["diagnostics"]["warnings"].as_array().unwrap().len(),
        1,
        "{raw}"
    );
    // The spread is the half angle.
    let spread = chordal["spread"]["max_rotation_deg"].as_f64().unwrap();
    assert!((spread - 20.0).abs() < 1e-6, "{spread}");

    // Weights pull the mean towards the heavier input.
    let weighted = json(&run(&[
        "average",
        path(&a),
        path(&b),
        "--weights",
        "1,0",
        "--json",
    ]));
    let translation = numbers(&weighted["target_from_source"]["translation"]);
    assert!(
        close(&translation, &[100.0, 0.0, 0.0], 1e-6),
        "{translation:?}"
    );
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_weights_and_methods_are_usage_errors_without_output() {
    let dir = scratch("weights");
    let a = registration(&dir, "a", 5.0, [1.0, 2.0, 3.0]);
    let out_file = dir.join("out.json");
    for weights in ["1,-1", "1", "0,0", "1,x"] {
        let out = run(&[
            "average",
            path(&a),
            path(&a),
            "--weights",
            weights,
            "--json",
            "-o",
            path(&out_file),
        ]);
        assert_eq!(out.status.code(), Some(2), "{weights}: {}", stderr(&out));
        assert!(stdout(&out).is_empty());
        assert!(stderr(&out).contains("error"), "{}", stderr(&out));
        assert!(!out_file.exists(), "{weights}");
    }
    let out = run(&["average", path(&a), "--method", "mean"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("chordal"), "{}", stderr(&out));
    let out = run(&[
        "average",
        path(&a),
        "--method",
        "chordal",
        "-p",
        "size=1,1,1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    // Covariance fusion needs a covariance on every input: a data error.
    let out = run(&["average", path(&a), path(&a), "--method", "covariance"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("covariance"), "{}", stderr(&out));
    fs::remove_dir_all(&dir).unwrap();
}

/// `average` and `local` refuse an `-o` that is one of their inputs, and
/// `average` two inputs that are both standard input: usage errors, the input
/// left as it was.
#[test]
fn output_over_an_input_and_stdin_twice_are_refused() {
    let dir = scratch("overwrite");
    let a = registration(&dir, "a", 5.0, [1.0, 2.0, 3.0]);
    let b = registration(&dir, "b", 6.0, [1.0, 2.0, 3.0]);
    let before = fs::read_to_string(&b).unwrap();
    let out = run(&["average", path(&a), path(&b), "-o", path(&b)]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("would overwrite the input file of REGISTRATION 2"),
        "{}",
        stderr(&out)
    );
    assert_eq!(fs::read_to_string(&b).unwrap(), before);
    let out = run(&["average", "-", "-"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("REGISTRATION 1 and REGISTRATION 2 cannot both read standard input"),
        "{}",
        stderr(&out)
    );
    let pairs = dir.join("pairs.csv");
    write_pairs(&pairs, 10.0, [0.0, 0.0, 0.0], 12);
    let before = fs::read_to_string(&pairs).unwrap();
    let out = run(&["local", path(&pairs), "--zones", "1", "-o", path(&pairs)]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("would overwrite the input file of PAIRS"),
        "{}",
        stderr(&out)
    );
    assert_eq!(fs::read_to_string(&pairs).unwrap(), before);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn malformed_files_are_named() {
    let dir = scratch("malformed");
    let a = registration(&dir, "a", 5.0, [1.0, 2.0, 3.0]);
    let bad = dir.join("broken.json");
    fs::write(
        &bad,
        "{ \"target_from_source\": { \"rotation\": [[1,0,0],\n",
    )
    .unwrap();
    let out = run(&["average", path(&a), path(&bad)]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("broken.json"), "{}", stderr(&out));
    assert!(stdout(&out).is_empty());

    let missing = dir.join("no-transform.json");
    fs::write(&missing, "{\"scale\": 1.0}").unwrap();
    let out = run(&["average", path(&a), path(&missing)]);
    assert_eq!(out.status.code(), Some(1));
    let message = stderr(&out);
    assert!(
        message.contains("no-transform.json") && message.contains("target_from_source"),
        "{message}"
    );

    let out = run(&["convert", "--model", path(&bad), "--pose", "0,0,0,0,0,0"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("broken.json"), "{}", stderr(&out));
    // A registration file is not a model.
    let out = run(&["convert", "--model", path(&a), "--pose", "0,0,0,0,0,0"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("a.json"), "{}", stderr(&out));
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn local_models_map_known_points_through_convert() {
    let dir = scratch("local");
    let (yaw, t) = (35.0, [500.0, -120.0, 40.0]);
    let pairs = dir.join("pairs.csv");
    write_pairs(&pairs, yaw, t, 100);
    for (zones, blend) in [("2", false), ("auto", false), ("2", true)] {
        let model = dir.join(format!("model-{zones}-{blend}.json"));
        let mut args = vec!["local", path(&pairs), "--zones", zones, "-o", path(&model)];
        if blend {
            args.push("--blend");
        }
        let out = run(&args);
        assert!(out.status.success(), "{zones}: {}", stderr(&out));
        let summary = stdout(&out);
        assert!(summary.contains("zone"), "{summary}");
        assert!(model.exists());
        if zones == "2" {
            assert!(summary.contains("2 zones"), "{summary}");
        }

        let p = [250.0, 180.0, 90.0];
        let q = map(yaw, t, p);
        let pose = format!("{},{},{},0,0,0", p[0], p[1], p[2]);
        let out = run(&[
            "convert",
            "--model",
            path(&model),
            "--pose",
            &pose,
            "--json",
        ]);
        let converted = json(&out);
        let mapped = numbers(&converted["pose"]);
        assert!(
            close(&mapped[..3], &q, 1e-6),
            "{zones}: {mapped:?} vs {q:?}"
        );
        assert!((mapped[5] - yaw).abs() < 1e-6, "{mapped:?}");

        // Back again, when the model can be inverted.
        let back_pose = format!("{},{},{},0,0,{yaw}", q[0], q[1], q[2]);
        let out = run(&[
            "convert",
            "--model",
            path(&model),
            "--pose",
            &back_pose,
            "--inverse",
            "--json",
        ]);
        if out.status.success() {
            let back = numbers(&json(&out)["pose"]);
            assert!(close(&back[..3], &p, 1e-6), "{back:?}");
        } else {
            assert_eq!(out.status.code(), Some(1));
            assert!(stderr(&out).contains("--inverse"), "{}", stderr(&out));
        }
    }

    // The JSON summary lists every zone with its pairs.
    let model = dir.join("model.json");
    let out = run(&[
        "local",
        path(&pairs),
        "--zones",
        "2",
        "-o",
        path(&model),
        "--json",
    ]);
    let summary = json(&out);
    let zones = summary["zones"].as_array().unwrap();
    assert_eq!(zones.len(), 2);
    let total: u64 = zones.iter().map(|z| z["pairs"].as_u64().unwrap()).sum();
    assert_eq!(total, 100);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn local_and_convert_usage_errors() {
    let dir = scratch("usage");
    let pairs = dir.join("pairs.csv");
    write_pairs(&pairs, 10.0, [0.0; 3], 20);
    let model = dir.join("m.json");
    let out = run(&["local", path(&pairs), "--zones", "0", "-o", path(&model)]);
    assert_eq!(out.status.code(), Some(2));
    let out = run(&[
        "local",
        path(&pairs),
        "--zones",
        "2",
        "--method",
        "nope",
        "-o",
        path(&model),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!model.exists());
    // --registration and --model exclude each other.
    let out = run(&[
        "convert",
        "--registration",
        path(&model),
        "--model",
        path(&model),
        "--pose",
        "0,0,0,0,0,0",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("cannot be used with"),
        "{}",
        stderr(&out)
    );
    fs::remove_dir_all(&dir).unwrap();
}
