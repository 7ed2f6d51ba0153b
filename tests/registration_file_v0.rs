//! Registration files written before the schema had a version (version 0, in
//! `tests/data/registration-v0/`, written by the binary of commit aa8ab72) still
//! load, to the same bits: in the library (`RegistrationFile`, fusion's `Sample`)
//! and through the binary (`convert`, `average`), whose poses and averages are
//! compared with what the old binary printed.

use std::fs;
use std::path::{Path, PathBuf};

use framereg::core::{
    Isometry3, Matrix3, RegistrationFile, RegistrationFileError, Translation3, Vector3,
    quaternion_of_rotation,
};
use framereg_fusion::average::Sample;
use serde_json::Value;

mod common;
use common::{Scratch, assert_mentions, assert_success, framereg, json, p, stderr, stdout};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/registration-v0")
        .join(name)
}

fn read(name: &str) -> String {
    fs::read_to_string(data(name)).unwrap()
}

/// Every file of the fixtures that is a registration file (not the model).
const REGISTRATIONS: [&str; 8] = [
    "register-kabsch.json",
    "register-kabsch-b.json",
    "register-umeyama.json",
    "register-ransac.json",
    "average-chordal.json",
    "average-covariance.json",
    "covariance-input-a.json",
    "covariance-input-b.json",
];

/// The numbers of a JSON array (nested arrays flattened), as bits.
fn bits(value: &Value) -> Vec<u64> {
    match value {
        Value::Array(items) => items.iter().flat_map(bits).collect(),
        other => vec![
            other
                .as_f64()
                .unwrap_or_else(|| panic!("not a number: {other}"))
                .to_bits(),
        ],
    }
}

/// Every number in `a` within `relative` of the one at the same place in `b`
/// (the same shape, the same non-numbers).
fn assert_close_numbers(a: &Value, b: &Value, relative: f64, what: &str) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() <= relative * x.abs().max(y.abs()).max(f64::MIN_POSITIVE),
                "{what}: {x} against {y}"
            );
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{what}");
            x.iter()
                .zip(y)
                .for_each(|(x, y)| assert_close_numbers(x, y, relative, what));
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(
                x.keys().collect::<Vec<_>>(),
                y.keys().collect::<Vec<_>>(),
                "{what}"
            );
            x.iter()
                .for_each(|(key, x)| assert_close_numbers(x, &y[key], relative, what));
        }
        _ => assert_eq!(a, b, "{what}"),
    }
}

fn transform_bits(value: &Value) -> Vec<u64> {
    let mut all = bits(&value["target_from_source"]["rotation"]);
    all.extend(bits(&value["target_from_source"]["translation"]));
    all.push(value["scale"].as_f64().unwrap().to_bits());
    all
}

/// What the loader before the schema computed: Shepperd's quaternion of the
/// matrix as written, and the translation.
fn old_loader(value: &Value) -> Isometry3 {
    let rotation = &value["target_from_source"]["rotation"];
    let matrix = Matrix3::from_fn(|i, j| rotation[i][j].as_f64().unwrap());
    let t = &value["target_from_source"]["translation"];
    let translation = Vector3::from_fn(|i, _| t[i].as_f64().unwrap());
    Isometry3::from_parts(
        Translation3::from(translation),
        quaternion_of_rotation(&matrix),
    )
}

#[test]
fn version_zero_files_load_to_the_same_bits_in_the_library() {
    for name in REGISTRATIONS {
        let text = read(name);
        let old: Value = serde_json::from_str(&text).unwrap();
        assert!(
            old.get("version").is_none(),
            "{name} is not a version-0 file"
        );
        let file = RegistrationFile::from_json(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(file.version, 0, "{name}");
        let value = serde_json::to_value(&file).unwrap();
        assert_eq!(transform_bits(&value), transform_bits(&old), "{name}");
        let isometry = file.isometry().unwrap();
        let expected = old_loader(&old);
        assert_eq!(
            isometry.rotation.coords.map(f64::to_bits),
            expected.rotation.coords.map(f64::to_bits),
            "{name}"
        );
        assert_eq!(
            isometry.translation.vector.map(f64::to_bits),
            expected.translation.vector.map(f64::to_bits),
            "{name}"
        );
        // The report is kept as written.
        for (key, field) in old.as_object().unwrap() {
            if !["method", "target_from_source", "scale", "covariance"].contains(&key.as_str()) {
                assert_eq!(&file.report[key], field, "{name}: {key}");
            }
        }
        // fusion's Sample reads the same file to the same transform, with the
        // covariance bit for bit.
        let sample: Sample = serde_json::from_str(&text).unwrap();
        assert_eq!(sample.target_from_source, isometry, "{name}");
        assert_eq!(sample.scale.to_bits(), file.scale.to_bits());
        match old.get("covariance") {
            Some(covariance) => assert_eq!(
                sample
                    .covariance
                    .unwrap()
                    .transpose()
                    .as_slice()
                    .iter()
                    .map(|v| v.to_bits())
                    .collect::<Vec<_>>(),
                bits(covariance),
                "{name}"
            ),
            None => assert!(sample.covariance.is_none()),
        }
    }
}

#[test]
fn convert_maps_through_version_zero_files_as_before() {
    let before: Value = serde_json::from_str(&read("convert-before.json")).unwrap();
    let pose = before["pose_xyzrpy"].as_str().unwrap();
    for name in REGISTRATIONS {
        let expected = &before["poses"][name];
        for (direction, extra) in [("forward", None), ("inverse", Some("--inverse"))] {
            let path = data(name);
            let mut args = vec![
                "convert",
                "--registration",
                p(&path),
                "--pose",
                pose,
                "--json",
            ];
            args.extend(extra);
            let out = framereg(&args);
            assert_success(&out);
            assert_eq!(
                bits(&json(&stdout(&out))["pose"]),
                bits(&expected[direction]),
                "{name} {direction}"
            );
        }
    }
    // The model file of `local -o` too.
    let model = data("local-2.json");
    let out = framereg(&["convert", "--model", p(&model), "--pose", pose, "--json"]);
    assert_success(&out);
    assert_eq!(
        bits(&json(&stdout(&out))["pose"]),
        bits(&before["poses"]["local-2.json"]["forward"])
    );
}

#[test]
fn averaging_version_zero_files_gives_the_same_results_as_before() {
    let scratch = Scratch::new("registration-v0", "average");
    for (inputs, method, before) in [
        (
            ["register-kabsch.json", "register-kabsch-b.json"],
            "chordal",
            "average-chordal.json",
        ),
        (
            ["covariance-input-a.json", "covariance-input-b.json"],
            "covariance",
            "average-covariance.json",
        ),
    ] {
        let out_path = scratch.path(before);
        let (a, b) = (data(inputs[0]), data(inputs[1]));
        let out = framereg(&[
            "average",
            p(&a),
            p(&b),
            "--method",
            method,
            "-o",
            p(&out_path),
        ]);
        assert_success(&out);
        let new = json(&fs::read_to_string(&out_path).unwrap());
        let old = json(&read(before));
        assert_eq!(new["schema"], "framereg-registration");
        assert_eq!(new["version"], 1);
        assert_eq!(new["unit"], Value::Null);
        if method == "chordal" {
            // Since the chordal mean's speed work (issue 12) each rotation is
            // built from its quaternion as stored, its weight divided by |q|²,
            // instead of renormalising first: the mean rotation moves by
            // rounding only (the bound is tested in framereg-fusion,
            // `the_mean_is_the_renormalised_mean_to_rounding`), the translation
            // and scale keep their bits, and the spread's angles move by a few
            // ulp (a vectorised atan2 within 4 ulp of the C library's).
            let (new_bits, old_bits) = (transform_bits(&new), transform_bits(&old));
            assert_eq!(
                new_bits[9..],
                old_bits[9..],
                "{method}: translation and scale"
            );
            for (a, b) in new_bits[..9].iter().zip(&old_bits[..9]) {
                let (a, b) = (f64::from_bits(*a), f64::from_bits(*b));
                assert!((a - b).abs() <= 1e-14, "{method}: rotation {a} against {b}");
            }
        } else {
            assert_eq!(transform_bits(&new), transform_bits(&old), "{method}");
        }
        // Every method's spread is taken the same way since that work: the
        // angles within a few ulp, the translations to the bit.
        assert_close_numbers(&new["spread"], &old["spread"], 1e-12, method);
        assert_eq!(
            new["spread"]["max_translation"], old["spread"]["max_translation"],
            "{method}"
        );
        match old.get("covariance") {
            Some(covariance) => assert_eq!(bits(&new["covariance"]), bits(covariance)),
            None => assert!(new.get("covariance").is_none()),
        }
    }
}

#[test]
fn register_writes_version_one_with_the_same_numbers() {
    let scratch = Scratch::new("registration-v0", "register");
    for (pairs, method, before) in [
        ("pairs-a.csv", "kabsch", "register-kabsch.json"),
        ("pairs-scaled.csv", "umeyama", "register-umeyama.json"),
    ] {
        let out_path = scratch.path(before);
        let input = data(pairs);
        let out = framereg(&[
            "register",
            p(&input),
            "--method",
            method,
            "-o",
            p(&out_path),
        ]);
        assert_success(&out);
        let text = fs::read_to_string(&out_path).unwrap();
        let new = json(&text);
        let old = json(&read(before));
        assert_eq!(new["schema"], "framereg-registration");
        assert_eq!(new["version"], 1);
        assert_eq!(new["unit"], Value::Null);
        assert_eq!(new["method"], method);
        assert_eq!(transform_bits(&new), transform_bits(&old), "{method}");
        for key in [
            "n_pairs",
            "rms",
            "max_residual",
            "residuals",
            "inliers",
            "weights",
        ] {
            assert_eq!(new[key], old[key], "{method}: {key}");
        }
        assert_eq!(new["diagnostics"], old["diagnostics"], "{method}");
        assert_eq!(
            RegistrationFile::from_json(&text).unwrap().version,
            1,
            "{method}"
        );
    }
}

#[test]
fn a_newer_version_is_refused_by_every_reader() {
    let scratch = Scratch::new("registration-v0", "newer");
    let mut newer = json(&read("register-kabsch.json"));
    newer["schema"] = "framereg-registration".into();
    newer["version"] = 2.into();
    let path = scratch.write("newer.json", &newer.to_string());
    assert_eq!(
        RegistrationFile::from_json(&newer.to_string()).unwrap_err(),
        RegistrationFileError::UnsupportedVersion {
            found: 2,
            supported: 1
        }
    );
    let out = framereg(&[
        "convert",
        "--registration",
        p(&path),
        "--pose",
        "0,0,0,0,0,0",
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert_mentions(&stderr(&out), &["newer.json", "schema version 2"]);
    let old = data("register-kabsch.json");
    let out = framereg(&["average", p(&old), p(&path)]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert_mentions(&stderr(&out), &["newer.json", "schema version 2"]);
    assert!(stdout(&out).is_empty());
}

#[test]
fn inputs_in_different_units_are_not_averaged() {
    let scratch = Scratch::new("registration-v0", "units");
    let mut in_mm = json(&read("register-kabsch.json"));
    in_mm["unit"] = "mm".into();
    let mut in_m = json(&read("register-kabsch-b.json"));
    in_m["unit"] = "m".into();
    let mm = scratch.write("mm.json", &in_mm.to_string());
    let m = scratch.write("m.json", &in_m.to_string());
    let out = framereg(&["average", p(&mm), p(&m)]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert_mentions(&stderr(&out), &["m.json", "\"m\"", "\"mm\""]);
    // One declared unit is the average's unit.
    let undeclared = data("register-kabsch-b.json");
    let out = framereg(&["average", p(&mm), p(&undeclared), "--json"]);
    assert_success(&out);
    assert_eq!(json(&stdout(&out))["unit"], "mm");
}
