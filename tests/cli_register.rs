//! End-to-end tests of `framereg register` on good input: the JSON and the
//! readable report, the output file, standard input, the CSV dialect (BOM,
//! CRLF, comments, column order) and the weight column. Every test runs the real
//! binary in a scratch directory of its own.

use std::fs;
use std::io::Write;
use std::process::{Command, Output, Stdio};

use framereg::core::{Point3, PointPair};
use framereg::estimate::{Problem, registry};

mod common;
use common::pairs::{HEADER, csv, exact_pairs, truth};
use common::{Scratch, assert_success, f64_at, framereg, json, p, stderr, stdout};

fn framereg_with_stdin(args: &[&str], stdin: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_framereg"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    child.wait_with_output().unwrap()
}

#[test]
fn register_json_recovers_a_known_transform() {
    let scratch = Scratch::new("cli", "known");
    let mut pairs = exact_pairs();
    pairs[3].target.x += 0.5; // makes pair 3 the worst, to check the order
    let input = scratch.write("pairs.csv", &csv(&pairs));
    let output = framereg(&["register", p(&input), "--json"]);
    assert_success(&output);
    let value = json(&stdout(&output));
    assert_eq!(value["method"], "kabsch");
    assert_eq!(value["n_pairs"], 5);
    assert_eq!(value["scale"], 1.0);
    assert!(value["inliers"].is_null());
    assert!(value["weights"].is_null());
    let rotation = truth().rotation.to_rotation_matrix().into_inner();
    for i in 0..3 {
        for j in 0..3 {
            let got = f64_at(&value, &format!("/target_from_source/rotation/{i}/{j}"));
            // A 0.5 mm error on one of five points moves the fit a little.
            assert!((got - rotation[(i, j)]).abs() < 1e-2, "r{i}{j}");
        }
    }
    let residuals: Vec<f64> = value["residuals"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_f64().unwrap())
        .collect();
    assert_eq!(residuals.len(), 5);
    let worst = (0..5)
        .max_by(|&a, &b| residuals[a].total_cmp(&residuals[b]))
        .unwrap();
    assert_eq!(worst, 3, "residuals not in input order: {residuals:?}");
    assert_eq!(f64_at(&value, "/max_residual"), residuals[3]);
    assert!(value["diagnostics"]["warnings"].is_array());
}

#[test]
fn register_exact_data_matches_rotation_to_1e12() {
    let scratch = Scratch::new("cli", "exact");
    let input = scratch.write("pairs.csv", &csv(&exact_pairs()));
    for method in ["kabsch", "horn", "umeyama", "three-point"] {
        let output = framereg(&["register", p(&input), "--json", "--method", method]);
        assert_success(&output);
        let value = json(&stdout(&output));
        assert_eq!(value["method"], method);
        let rotation = truth().rotation.to_rotation_matrix().into_inner();
        for i in 0..3 {
            let t = f64_at(&value, &format!("/target_from_source/translation/{i}"));
            assert!(
                (t - truth().translation.vector[i]).abs() < 1e-9,
                "{method} t{i}"
            );
            for j in 0..3 {
                let got = f64_at(&value, &format!("/target_from_source/rotation/{i}/{j}"));
                assert!((got - rotation[(i, j)]).abs() < 1e-12, "{method} r{i}{j}");
            }
        }
        assert!(f64_at(&value, "/rms") < 1e-9, "{method}");
    }
}

#[test]
fn register_json_floats_round_trip_bit_identically() {
    let scratch = Scratch::new("cli", "bits");
    let mut pairs = exact_pairs();
    pairs[0].target.y += 0.123_456_789;
    pairs[4].source.z -= 0.987_654_321;
    let input = scratch.write("pairs.csv", &csv(&pairs));
    let output = framereg(&["register", p(&input), "--json"]);
    assert_success(&output);
    let value = json(&stdout(&output));
    // The same computation in process: the JSON must carry the same bits.
    let expected = registry::create("kabsch", &[])
        .unwrap()
        .estimate(&Problem::new(&pairs))
        .unwrap();
    let matrix = expected
        .target_from_source
        .rotation
        .to_rotation_matrix()
        .into_inner();
    for i in 0..3 {
        for j in 0..3 {
            let got = f64_at(&value, &format!("/target_from_source/rotation/{i}/{j}"));
            assert_eq!(got.to_bits(), matrix[(i, j)].to_bits(), "r{i}{j}");
        }
        let got = f64_at(&value, &format!("/target_from_source/translation/{i}"));
        assert_eq!(
            got.to_bits(),
            expected.target_from_source.translation.vector[i].to_bits()
        );
    }
    for (k, residual) in expected.residuals.iter().enumerate() {
        assert_eq!(
            f64_at(&value, &format!("/residuals/{k}")).to_bits(),
            residual.to_bits()
        );
    }
    assert_eq!(f64_at(&value, "/rms").to_bits(), expected.rms().to_bits());
    assert_eq!(
        f64_at(&value, "/max_residual").to_bits(),
        expected.max_residual().to_bits()
    );
}

#[test]
fn register_readable_report_and_output_file() {
    let scratch = Scratch::new("cli", "report");
    let input = scratch.write("pairs.csv", &csv(&exact_pairs()));
    let out = scratch.path("cell.json");
    let output = framereg(&["register", p(&input), "-o", p(&out)]);
    assert_success(&output);
    let report = stdout(&output);
    for needle in [
        "kabsch",
        "5 point pairs",
        "xyzrpy",
        "RMS residual",
        "largest residual",
        "pair",
    ] {
        assert!(
            report.contains(needle),
            "{needle:?} missing from:\n{report}"
        );
    }
    assert!(stderr(&output).is_empty(), "{}", stderr(&output));
    assert!(report.contains("JSON written to"), "{report}");
    let written = json(&fs::read_to_string(&out).unwrap());
    assert_eq!(written["n_pairs"], 5);
    assert_eq!(scratch.files(), ["cell.json", "pairs.csv"]);
}

#[test]
fn register_json_with_output_writes_only_the_file() {
    let scratch = Scratch::new("cli", "json-o");
    let input = scratch.write("pairs.csv", &csv(&exact_pairs()));
    let out = scratch.path("cell.json");
    let output = framereg(&["register", p(&input), "--json", "-o", p(&out)]);
    assert_success(&output);
    assert!(stdout(&output).is_empty());
    let again = framereg(&["register", p(&input), "--json"]);
    assert_eq!(fs::read_to_string(&out).unwrap(), stdout(&again));
}

#[test]
fn register_help_example_file_works() {
    let help = stdout(&framereg(&["register", "--help"]));
    let example: String = help
        .lines()
        .skip_while(|line| !line.starts_with("A minimal PAIRS.csv"))
        .skip(1)
        .take_while(|line| !line.trim().is_empty())
        .map(|line| format!("{}\n", line.trim()))
        .collect();
    assert!(example.contains(HEADER), "{help}");
    let output = framereg_with_stdin(&["register", "-", "--json", "-m", "three-point"], &example);
    assert_success(&output);
    let value = json(&stdout(&output));
    assert!(f64_at(&value, "/rms") < 1e-3);
    assert!((f64_at(&value, "/target_from_source/rotation/1/0") - 0.5f64.sqrt()).abs() < 1e-5);
}

#[test]
fn register_refuses_to_overwrite_its_input() {
    let scratch = Scratch::new("cli", "overwrite");
    let input = scratch.write("pairs.csv", &csv(&exact_pairs()));
    let before = fs::read_to_string(&input).unwrap();
    let output = framereg(&["register", p(&input), "-o", p(&input)]);
    assert_eq!(output.status.code(), Some(2));
    assert_eq!(fs::read_to_string(&input).unwrap(), before);
}

#[test]
fn register_report_lists_residuals_only_for_small_sets() {
    let scratch = Scratch::new("cli", "large");
    let pairs: Vec<PointPair> = (0..25)
        .map(|k| {
            let k = f64::from(k);
            let source = Point3::new(10.0 * k, (k * 0.7).sin() * 100.0, (k * 1.3).cos() * 80.0);
            PointPair::new(source, truth() * source)
        })
        .collect();
    let input = scratch.write("pairs.csv", &csv(&pairs));
    let output = framereg(&["register", p(&input)]);
    assert_success(&output);
    assert!(stdout(&output).contains("25 pairs: residuals are listed in the JSON"));
    let small = scratch.write("small.csv", &csv(&pairs[..20]));
    let report = stdout(&framereg(&["register", p(&small)]));
    assert!(report.contains("residual (input units)"), "{report}");
}

#[test]
fn register_handles_a_byte_order_mark_and_crlf() {
    let scratch = Scratch::new("cli", "bom");
    let text = format!("\u{feff}{}", csv(&exact_pairs()).replace('\n', "\r\n"));
    let input = scratch.write("pairs.csv", &text);
    let output = framereg(&["register", p(&input), "--json"]);
    assert_success(&output);
    assert_eq!(json(&stdout(&output))["n_pairs"], 5);
}

#[test]
fn register_rejects_invalid_utf8_with_the_line() {
    let scratch = Scratch::new("cli", "utf8");
    let input = scratch.path("pairs.csv");
    let mut bytes = format!("{HEADER}\n0,0,0,0,0,0\n").into_bytes();
    bytes.extend_from_slice(b"1,0,0,\xff,0,0\n");
    fs::write(&input, bytes).unwrap();
    let output = framereg(&["register", p(&input)]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output).contains("pairs.csv, line 3: not valid UTF-8"),
        "{}",
        stderr(&output)
    );
}

#[test]
fn register_reads_standard_input() {
    let output = framereg_with_stdin(&["register", "-", "--json"], &csv(&exact_pairs()));
    assert_success(&output);
    assert_eq!(json(&stdout(&output))["n_pairs"], 5);
    let bad = framereg_with_stdin(&["register", "-"], &format!("{HEADER}\n1,2,3,4,5,x\n"));
    assert_eq!(bad.status.code(), Some(1));
    assert!(
        stderr(&bad).contains("<stdin>, line 2, column 6 (dst_z)"),
        "{}",
        stderr(&bad)
    );
}

#[test]
fn register_accepts_comments_blank_lines_and_any_column_order() {
    let scratch = Scratch::new("cli", "order");
    let mut text = String::from("# measured 2024-06-01\n\ndst_x,dst_y,dst_z,src_x,src_y,src_z\n");
    for pair in exact_pairs() {
        let (s, t) = (pair.source, pair.target);
        text.push_str(&format!(
            "{},{},{},{},{},{}\n# next\n\n",
            t.x, t.y, t.z, s.x, s.y, s.z
        ));
    }
    let input = scratch.write("pairs.csv", &text);
    let output = framereg(&["register", p(&input), "--json"]);
    assert_success(&output);
    assert!(f64_at(&json(&stdout(&output)), "/rms") < 1e-9);
}

#[test]
fn register_weight_column() {
    let scratch = Scratch::new("cli", "weights");
    let mut pairs = exact_pairs();
    pairs.push(PointPair::new(
        Point3::new(40.0, -90.0, 30.0),
        Point3::new(0.0, 0.0, 0.0),
    ));
    let mut text = format!("{HEADER},weight\n");
    for (k, line) in csv(&pairs).lines().skip(1).enumerate() {
        let weight = if k == 5 { "0" } else { "2.5" };
        text.push_str(&format!("{line},{weight}\n"));
    }
    let input = scratch.write("pairs.csv", &text);
    let output = framereg(&["register", p(&input), "--json"]);
    assert_success(&output);
    let value = json(&stdout(&output));
    assert_eq!(value["n_pairs"], 6);
    // The zero-weight outlier does not pull the fit: the others fit exactly...
    for k in 0..5 {
        assert!(
            f64_at(&value, &format!("/residuals/{k}")) < 1e-9,
            "pair {k}"
        );
    }
    // ...and its own residual is reported, in input order.
    assert!(f64_at(&value, "/residuals/5") > 100.0);
    // The same as the library with the same weights, bit for bit.
    let weights = [2.5, 2.5, 2.5, 2.5, 2.5, 0.0];
    let expected = registry::create("kabsch", &[])
        .unwrap()
        .estimate(&Problem::new(&pairs).with_weights(&weights))
        .unwrap();
    let t = expected.target_from_source.translation.vector;
    for i in 0..3 {
        let got = f64_at(&value, &format!("/target_from_source/translation/{i}"));
        assert_eq!(got.to_bits(), t[i].to_bits());
    }
    // The readable report lists the weights.
    let report = stdout(&framereg(&["register", p(&input)]));
    assert!(report.contains("weight"), "{report}");
}
