//! End-to-end tests of the `framereg` command-line tool: every test runs the real
//! binary (`CARGO_BIN_EXE_framereg`) in a scratch directory of its own.

use std::fs;
use std::io::Write;
use std::process::{Command, Output, Stdio};

use framereg::core::{Isometry3, Point3, PointPair, Vector3};
use framereg::estimate::{Problem, registry};

mod common;
use common::{Scratch, assert_mentions, assert_success, f64_at, framereg, json, p, stderr, stdout};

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

const HEADER: &str = "src_x,src_y,src_z,dst_x,dst_y,dst_z";

/// The transform the hand-made data sets use.
fn truth() -> Isometry3 {
    Isometry3::new(
        Vector3::new(600.0, 150.0, -20.0),
        Vector3::new(1.0, 2.0, 3.0).normalize() * 0.7,
    )
}

/// Five well-spread, non-coplanar robot points (mm).
const SOURCE: [[f64; 3]; 5] = [
    [0.0, 0.0, 0.0],
    [150.0, 0.0, 10.0],
    [0.0, 150.0, -5.0],
    [80.0, 60.0, 200.0],
    [-120.0, 40.0, 90.0],
];

fn exact_pairs() -> Vec<PointPair> {
    SOURCE
        .iter()
        .map(|&s| {
            let source = Point3::from(s);
            PointPair::new(source, truth() * source)
        })
        .collect()
}

/// A CSV of pairs, every number written in its shortest round-trip form.
fn csv(pairs: &[PointPair]) -> String {
    let mut text = format!("{HEADER}\n");
    for pair in pairs {
        let [a, b, c] = [pair.source.x, pair.source.y, pair.source.z];
        let [d, e, f] = [pair.target.x, pair.target.y, pair.target.z];
        text.push_str(&format!("{a},{b},{c},{d},{e},{f}\n"));
    }
    text
}

/// Runs `register` on `contents` with `-o out.json`; asserts a failure with no
/// output file left behind, and returns standard error.
fn register_fails(name: &str, contents: &str, extra: &[&str]) -> String {
    let scratch = Scratch::new("cli", name);
    let input = scratch.write("pairs.csv", contents);
    let out = scratch.path("out.json");
    let mut args = vec!["register", p(&input), "-o", p(&out), "--json"];
    args.extend_from_slice(extra);
    let output = framereg(&args);
    assert!(
        !output.status.success(),
        "expected failure, got:\n{}",
        stdout(&output)
    );
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    assert!(!out.exists(), "an output file was created");
    assert_eq!(scratch.files(), ["pairs.csv"], "stray files left behind");
    assert!(stdout(&output).is_empty(), "stdout: {}", stdout(&output));
    let message = stderr(&output);
    assert!(message.starts_with("error: "), "{message}");
    message
}

// ---------------------------------------------------------------- register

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
    assert!(report.contains("residual mm"), "{report}");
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

// ---------------------------------------------------------------- register: bad input

#[test]
fn fewer_than_three_pairs() {
    let text = csv(&exact_pairs()[..2]);
    let message = register_fails("few", &text, &[]);
    assert_mentions(&message, &["at least 3 point pairs", "2 pairs"]);
}

#[test]
fn nan_names_the_pair_and_line() {
    let mut text = format!("# comment\n{HEADER}\n");
    text.push_str("0,0,0,1,1,1\n\n1,0,0,2,1,1\nNaN,1,0,1,2,1\n0,0,1,1,1,2\n");
    let message = register_fails("nan", &text, &[]);
    assert_mentions(
        &message,
        &["line 6", "column 1 (src_x)", "pair 2", "non-finite"],
    );
}

#[test]
fn infinity_names_the_pair_and_line() {
    let text = format!("{HEADER}\n0,0,0,1,1,1\n1,0,0,2,1,1\n0,1,0,1,2,1\n0,0,1,1,1,-inf\n");
    let message = register_fails("inf", &text, &[]);
    assert_mentions(&message, &["line 5, column 6 (dst_z)", "pair 3"]);
}

#[test]
fn coincident_source_points() {
    let text = format!("{HEADER}\n5,5,5,0,0,0\n5,5,5,1,0,0\n5,5,5,0,1,0\n");
    let message = register_fails("coincident-src", &text, &[]);
    assert_mentions(
        &message,
        &[
            "the source points (columns",
            "are coincident",
            "src_x,src_y,src_z",
            "lines 2 to 4",
        ],
    );
}

#[test]
fn coincident_target_points() {
    let text = format!("{HEADER}\n0,0,0,5,5,5\n1,0,0,5,5,5\n0,1,0,5,5,5\n");
    let message = register_fails("coincident-dst", &text, &[]);
    assert_mentions(
        &message,
        &[
            "the target points (columns",
            "are coincident",
            "dst_x,dst_y,dst_z",
        ],
    );
}

#[test]
fn collinear_source_points() {
    let text = format!("{HEADER}\n0,0,0,0,0,0\n1,1,1,1,0,0\n2,2,2,0,1,0\n3,3,3,0,0,1\n");
    let message = register_fails("collinear-src", &text, &[]);
    assert_mentions(&message, &["the source points (columns", "are collinear"]);
}

#[test]
fn collinear_target_points() {
    let text = format!("{HEADER}\n0,0,0,0,0,0\n1,0,0,10,0,0\n0,1,0,20,0,0\n0,0,1,30,0,0\n");
    let message = register_fails("collinear-dst", &text, &[]);
    assert_mentions(&message, &["the target points (columns", "are collinear"]);
}

#[test]
fn collinear_points_fail_for_every_method() {
    let text = format!("{HEADER}\n0,0,0,0,0,0\n1,1,1,1,0,0\n2,2,2,0,1,0\n");
    for method in ["kabsch", "horn", "umeyama", "three-point"] {
        let message = register_fails(&format!("collinear-{method}"), &text, &["-m", method]);
        assert!(message.contains("collinear"), "{method}: {message}");
    }
}

/// Five well-spread pairs whose first three are collinear: three-point's default
/// triple is degenerate, the set is not. The message names the triple's pairs and
/// lines (not the whole file) and the way out, which works.
#[test]
fn a_collinear_first_triple_names_its_pairs_and_the_way_out() {
    let text =
        format!("{HEADER}\n0,0,0,10,0,0\n1,1,1,11,1,1\n2,2,2,12,2,2\n5,0,0,15,0,0\n0,5,3,10,5,3\n");
    let message = register_fails("collinear-triple", &text, &["-m", "three-point"]);
    assert_mentions(
        &message,
        &[
            "pair 0 (line 2), pair 1 (line 3), pair 2 (line 4)",
            "source points",
            "collinear",
            "--param triple=best",
        ],
    );
    assert!(!message.contains("5 pairs on lines"), "{message}");
    let scratch = Scratch::new("cli", "collinear-triple-best");
    let file = scratch.write("pairs.csv", &text);
    let output = framereg(&[
        "register",
        p(&file),
        "-m",
        "three-point",
        "--param",
        "triple=best",
    ]);
    assert_success(&output);
    // The readable report shows the triangle the paper's frame was built on.
    assert_mentions(
        &stdout(&output),
        &[
            "triangle p1, p2, p3 = pair 0 (line 2), pair 3 (line 5), pair 4 (line 6)",
            "smallest angle",
            "from the line p1p2",
        ],
    );
}

/// The eight corners of a cube of side 100 (pairs 0 to 7, lines 3 to 10 after
/// the header and a comment), moved 10 along x, with each `(pair, column,
/// text)` of `typos` written in place of that field (columns 0 to 5 in header
/// order).
fn cube_moved_along_x(typos: &[(usize, usize, &str)]) -> String {
    let mut text = format!("{HEADER}\n# a cube of side 100, moved 10 along x\n");
    for corner in 0..8 {
        let [x, y, z] = [corner & 1, (corner >> 1) & 1, corner >> 2].map(|b| 100 * b);
        let mut fields = [x, y, z, x + 10, y, z].map(|v| v.to_string());
        for &(pair, column, typo) in typos {
            if pair == corner {
                fields[column] = typo.to_string();
            }
        }
        text.push_str(&fields.join(","));
        text.push('\n');
    }
    text
}

/// One target typed as 1e9 among points 100 mm apart: least squares names the
/// pair, its line and the way out (it said "collinear"); ransac rejects it and
/// says so.
#[test]
fn a_gross_blunder_is_named_by_least_squares_and_rejected_by_ransac() {
    let text = cube_moved_along_x(&[(2, 3, "1000000000")]);
    let message = register_fails("far-blunder", &text, &[]);
    assert_mentions(
        &message,
        &[
            "line 5:",
            "target point (columns dst_x,dst_y,dst_z) of pair 2 (line 5)",
            "median distances",
            "--method ransac",
        ],
    );
    assert!(!message.contains("collinear ("), "{message}");

    let scratch = Scratch::new("cli", "far-blunder-ransac");
    let file = scratch.write("pairs.csv", &text);
    let output = framereg(&["register", p(&file), "-m", "ransac", "--json"]);
    assert_success(&output);
    assert_mentions(
        &stderr(&output),
        &["warning: the target point (columns dst_x,dst_y,dst_z) of pair 2 (line 5)"],
    );
    let value = json(&stdout(&output));
    let inliers: Vec<bool> = value["inliers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_bool().unwrap())
        .collect();
    assert_eq!(inliers, [true, true, false, true, true, true, true, true]);
    assert!(f64_at(&value, "/rms") < 1e-9, "{value}");
    assert!((f64_at(&value, "/target_from_source/translation/0") - 10.0).abs() < 1e-9);
}

/// A source blunder on one line and a target blunder on another: the error
/// names both lines, not only the first.
#[test]
fn blunders_in_both_frames_are_both_named_with_their_lines() {
    let text = cube_moved_along_x(&[(1, 2, "2000000000"), (6, 3, "1000000000")]);
    let message = register_fails("far-blunders-both", &text, &[]);
    assert_mentions(
        &message,
        &[
            "line 4:",
            "source point (columns src_x,src_y,src_z) of pair 1 (line 4)",
            "so does the target point (columns dst_x,dst_y,dst_z) of pair 6 (line 9)",
            "Check them",
        ],
    );
}

fn weighted(weights: [&str; 4]) -> String {
    let mut text = format!("{HEADER},weight\n");
    let rows = [
        "0,0,0,0,0,0",
        "100,0,0,100,0,0",
        "0,100,0,0,100,0",
        "0,0,100,0,0,100",
    ];
    for (row, weight) in rows.iter().zip(weights) {
        text.push_str(&format!("{row},{weight}\n"));
    }
    text
}

/// A typo row switched off with weight 0 first in the file: every method fits
/// the other pairs exactly (Umeyama's scale stays 1), no warning is raised, and
/// the RMS and largest residual are over the fitted pairs, while the row's own
/// residual is still listed in input order.
#[test]
fn a_far_row_of_weight_zero_changes_nothing_but_its_own_residual() {
    let mut text = format!("{HEADER},weight\n1e9,2e9,3e9,5,5,5,0\n");
    for pair in exact_pairs() {
        let (s, t) = (pair.source, pair.target);
        text.push_str(&format!(
            "{},{},{},{},{},{},1\n",
            s.x, s.y, s.z, t.x, t.y, t.z
        ));
    }
    let scratch = Scratch::new("cli", "far-zero-weight");
    let input = scratch.write("pairs.csv", &text);
    for method in ["kabsch", "umeyama", "horn", "three-point", "ransac", "irls"] {
        let output = framereg(&["register", p(&input), "--json", "-m", method]);
        assert_success(&output);
        assert!(
            !stderr(&output).contains("warning"),
            "{method}: {}",
            stderr(&output)
        );
        let value = json(&stdout(&output));
        assert!((f64_at(&value, "/scale") - 1.0).abs() < 1e-12, "{method}");
        assert!(f64_at(&value, "/rms") < 1e-9, "{method}: {}", value["rms"]);
        assert!(f64_at(&value, "/max_residual") < 1e-9, "{method}");
        assert!(f64_at(&value, "/residuals/0") > 1e9, "{method}");
        assert_eq!(value["inliers"][0], false, "{method}");
        assert_eq!(value["inliers"][1], true, "{method}");
    }
    let report = stdout(&framereg(&["register", p(&input)]));
    assert!(
        report.contains("over the 5 pairs of positive weight"),
        "{report}"
    );
}

#[test]
fn negative_weight() {
    let message = register_fails("negative-weight", &weighted(["1", "1", "-2", "1"]), &[]);
    assert_mentions(
        &message,
        &[
            "line 4, column 7 (weight)",
            "pair 2 (line 4)",
            "negative weight -2",
        ],
    );
}

#[test]
fn non_finite_weight() {
    for (tag, bad) in [("nan", "nan"), ("inf", "inf")] {
        let message = register_fails(
            &format!("weight-{tag}"),
            &weighted(["1", bad, "1", "1"]),
            &[],
        );
        assert_mentions(
            &message,
            &["line 3, column 7 (weight)", "pair 1", "non-finite"],
        );
    }
}

#[test]
fn all_weights_zero() {
    let message = register_fails("zero-weights", &weighted(["0", "0", "0", "0"]), &[]);
    assert!(message.contains("all 4 weights are zero"), "{message}");
}

#[test]
fn too_few_positive_weights() {
    let message = register_fails("two-weights", &weighted(["0", "1", "0", "1"]), &[]);
    assert!(
        message.contains("only 2 of the 4 pairs have a positive weight"),
        "{message}"
    );
}

/// A flat fixture (±2 mm thick over 400 mm) mirrored with noise: the reflection
/// is put down to near-planarity, with its own wording, and the readable report
/// lists the warning as standard error does.
#[test]
fn a_nearly_planar_reflection_is_worded_as_noise_and_listed_in_the_report() {
    let scratch = Scratch::new("cli", "planar-mirror");
    let mut text = format!("{HEADER}\n");
    for k in 0..12_u32 {
        let (x, y) = (
            f64::from(k % 4) * 130.0 - 200.0,
            f64::from(k / 4) * 190.0 - 190.0,
        );
        let z = [1.5, -2.0, 0.5, -1.0, 2.0, -0.5][k as usize % 6];
        // Target: the same plane, z flipped, a little noise.
        let noise = [0.01, -0.02, 0.015, 0.0, -0.01, 0.02][k as usize % 6];
        text.push_str(&format!(
            "{x},{y},{z},{},{},{}\n",
            x + 50.0,
            y + noise,
            -z + noise
        ));
    }
    let input = scratch.write("pairs.csv", &text);
    let output = framereg(&["register", p(&input)]);
    assert_success(&output);
    let warnings = stderr(&output);
    assert_mentions(
        &warnings,
        &[
            "warning: ",
            "reflection",
            "nearly planar",
            "noise can cause this",
            "sigma3/sigma2 = ",
        ],
    );
    let report = stdout(&output);
    assert_mentions(
        &report,
        &[
            "1 warning (also on standard error):",
            "  - the best fit is a reflection",
        ],
    );
    for line in warnings.lines() {
        let message = line.trim_start_matches("warning: ");
        assert!(report.contains(message), "{message} not in\n{report}");
    }
}

#[test]
fn reflected_point_set_succeeds_with_a_warning() {
    let scratch = Scratch::new("cli", "mirror");
    // The world frame is a mirror image of the robot's (z flipped).
    let pairs: Vec<PointPair> = exact_pairs()
        .into_iter()
        .map(|pair| {
            let mut target = pair.target;
            target.z = -target.z;
            PointPair::new(pair.source, target)
        })
        .collect();
    let input = scratch.write("pairs.csv", &csv(&pairs));
    let out = scratch.path("cell.json");
    let output = framereg(&["register", p(&input), "--json", "-o", p(&out)]);
    assert_success(&output);
    let warnings = stderr(&output);
    assert!(warnings.starts_with("warning: "), "{warnings}");
    assert_mentions(
        &warnings,
        &[
            "reflection of well-spread points",
            "almost surely mirrored",
            "handedness",
            "sigma3/sigma2 = ",
        ],
    );
    let value = json(&fs::read_to_string(&out).unwrap());
    let diagnostics = &value["diagnostics"];
    assert!(diagnostics["reflection"].is_object(), "{diagnostics}");
    let messages = diagnostics["warnings"].as_array().unwrap();
    assert!(
        messages
            .iter()
            .any(|m| m.as_str().unwrap().contains("reflection")),
        "{messages:?}"
    );
    // The returned rotation is still a proper rotation.
    let r = |i: usize, j: usize| f64_at(&value, &format!("/target_from_source/rotation/{i}/{j}"));
    let det = r(0, 0) * (r(1, 1) * r(2, 2) - r(1, 2) * r(2, 1))
        - r(0, 1) * (r(1, 0) * r(2, 2) - r(1, 2) * r(2, 0))
        + r(0, 2) * (r(1, 0) * r(2, 1) - r(1, 1) * r(2, 0));
    assert!((det - 1.0).abs() < 1e-12, "{det}");
}

#[test]
fn inconsistent_pair_is_named_with_its_line() {
    let scratch = Scratch::new("cli", "inconsistent");
    let mut pairs = exact_pairs();
    pairs[2].target.x += 40.0;
    let input = scratch.write("pairs.csv", &format!("# header next\n{}", csv(&pairs)));
    let output = framereg(&["register", p(&input)]);
    assert_success(&output);
    let warnings = stderr(&output);
    assert!(
        warnings.contains("warning: distances disagree"),
        "{warnings}"
    );
    assert!(warnings.contains("(line "), "{warnings}");
    // Pair 2 is on line 5 (a comment and the header come first).
    assert!(
        warnings.contains("pair 2 (line 5) is likely mis-measured"),
        "{warnings}"
    );

    // Metres against millimetres: the spread warning, and no talk of a
    // mis-measured pair beside it.
    let metres: Vec<PointPair> = exact_pairs()
        .into_iter()
        .map(|pair| PointPair::new(pair.source, Point3::from(pair.target.coords / 1000.0)))
        .collect();
    let input = scratch.write("metres.csv", &csv(&metres));
    let warnings = stderr(&framereg(&["register", p(&input)]));
    assert!(warnings.contains("metres"), "{warnings}");
    assert_eq!(warnings.lines().count(), 1, "{warnings}");
}

#[test]
fn empty_file() {
    let message = register_fails("empty", "", &[]);
    assert!(
        message.contains("pairs.csv: the file is empty"),
        "{message}"
    );
    let message = register_fails("comments-only", "# nothing\n\n", &[]);
    assert!(message.contains("only comments"), "{message}");
}

#[test]
fn missing_column() {
    let text = "src_x,src_y,src_z,dst_x,dst_y\n1,2,3,4,5\n";
    let message = register_fails("missing", text, &[]);
    assert!(
        message.contains("pairs.csv, line 1: missing column dst_z"),
        "{message}"
    );
}

#[test]
fn unknown_column() {
    let text = format!("{HEADER},temperature\n0,0,0,0,0,0,21\n");
    let message = register_fails("unknown-column", &text, &[]);
    assert!(
        message.contains("unknown column \"temperature\" (column 7)"),
        "{message}"
    );
}

#[test]
fn non_numeric_field_names_line_and_column() {
    let text = format!("{HEADER}\n0,0,0,0,0,0\n\n1,0,0,1,0,0\n0,1,0,0,1.2.3,0\n");
    let message = register_fails("non-numeric", &text, &[]);
    assert!(
        message.contains(
            "pairs.csv, line 5, column 5 (dst_y): pair 2 has \"1.2.3\", which is not a number"
        ),
        "{message}"
    );
}

#[test]
fn empty_field_names_line_and_column() {
    let text = format!("{HEADER}\n0,0,0,0,0,0\n1,0,,1,0,0\n");
    let message = register_fails("empty-field", &text, &[]);
    assert!(
        message.contains("line 3, column 3 (src_z): pair 1 has an empty field"),
        "{message}"
    );
}

#[test]
fn header_only() {
    let message = register_fails("header-only", &format!("{HEADER}\n# no data\n\n"), &[]);
    assert!(
        message.contains("pairs.csv, line 1: no point pairs"),
        "{message}"
    );
}

#[test]
fn wrong_field_count() {
    let text = format!("{HEADER}\n0,0,0,0,0,0\n1,0,0,1,0\n");
    let message = register_fails("field-count", &text, &[]);
    assert!(
        message.contains("line 3: pair 1 has 5 fields, but the header on line 1 has 6"),
        "{message}"
    );
}

#[test]
fn missing_input_file() {
    let scratch = Scratch::new("cli", "missing-file");
    let output = framereg(&["register", p(&scratch.path("nope.csv"))]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output).contains("cannot read"),
        "{}",
        stderr(&output)
    );
    assert!(stderr(&output).contains("nope.csv"), "{}", stderr(&output));
}

#[test]
fn unwritable_output_leaves_nothing_behind() {
    let scratch = Scratch::new("cli", "unwritable");
    let input = scratch.write("pairs.csv", &csv(&exact_pairs()));
    let out = scratch.path("no-such-dir").join("cell.json");
    let output = framereg(&["register", p(&input), "-o", p(&out)]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output).contains("cannot write"),
        "{}",
        stderr(&output)
    );
    assert_eq!(scratch.files(), ["pairs.csv"]);
}

#[test]
fn failed_registration_keeps_an_existing_output_file() {
    let scratch = Scratch::new("cli", "keep");
    let out = scratch.write("cell.json", "old");
    let input = scratch.write("pairs.csv", &format!("{HEADER}\n0,0,0,0,0,0\n"));
    let output = framereg(&["register", p(&input), "-o", p(&out)]);
    assert_eq!(output.status.code(), Some(1));
    assert_eq!(fs::read_to_string(&out).unwrap(), "old");
    assert_eq!(scratch.files(), ["cell.json", "pairs.csv"]);
}

#[test]
fn usage_errors_exit_with_two() {
    let scratch = Scratch::new("cli", "usage");
    let input = scratch.write("pairs.csv", &csv(&exact_pairs()));
    let out = scratch.path("out.json");
    for args in [
        vec!["register", p(&input), "--method", "icp", "-o", p(&out)],
        vec!["register", p(&input), "--param", "novalue", "-o", p(&out)],
        vec![
            "register",
            p(&input),
            "--method",
            "kabsch",
            "--param",
            "k=1",
            "-o",
            p(&out),
        ],
        vec!["register", p(&input), "--frobnicate"],
        vec!["register"],
        vec!["no-such-subcommand"],
    ] {
        let output = framereg(&args);
        assert_eq!(
            output.status.code(),
            Some(2),
            "{args:?}: {}",
            stderr(&output)
        );
        assert!(!stderr(&output).is_empty());
        assert!(!out.exists());
    }
    let unknown = framereg(&["register", p(&input), "--method", "icp"]);
    assert!(
        stderr(&unknown).contains("kabsch"),
        "lists the known methods"
    );
}

// ---------------------------------------------------------------- convert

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

// ---------------------------------------------------------------- methods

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

// ---------------------------------------------------------------- userframe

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

// ---------------------------------------------------------------- ks

/// Reference values from SciPy 1.17.1:
/// `scipy.stats.ks_2samp(a, b, alternative=..., method=...)` with the samples of
/// `ks_files`.
#[test]
fn ks_matches_scipy() {
    let scratch = Scratch::new("cli", "ks");
    let a = scratch.write(
        "a.csv",
        "# short hand, translation error mm\nsite,error\n1,8.1\n2,9.7\n3,4.2\n4,12.5\n5,7.7\n\
         6,15.0\n7,6.3\n8,9.9\n9,5.5\n",
    );
    let b = scratch.write(
        "b.csv",
        "error\n2.9\n3.1\n2.2\n4.0\n2.6\n3.3\n1.9\n2.8\n\n6.1\n4.4\n10.2\n",
    );
    let cases = [
        (
            "two-sided",
            "auto",
            0.7272727272727273,
            0.00409621338413908,
            "exact",
        ),
        (
            "two-sided",
            "asymp",
            0.7272727272727273,
            0.0032211411292075165,
            "asymp",
        ),
        (
            "less",
            "exact",
            0.7272727272727273,
            0.00204810669206954,
            "exact",
        ),
        ("greater", "auto", 0.0, 1.0, "exact"),
    ];
    for (alternative, mode, statistic, pvalue, used) in cases {
        let output = framereg(&[
            "ks",
            p(&a),
            p(&b),
            "--column",
            "error",
            "--alternative",
            alternative,
            "--mode",
            mode,
            "--json",
        ]);
        assert_success(&output);
        let value = json(&stdout(&output));
        assert_eq!(
            f64_at(&value, "/statistic"),
            statistic,
            "{alternative} {mode}"
        );
        let got = f64_at(&value, "/pvalue");
        assert!(
            (got - pvalue).abs() <= 1e-12 * pvalue.max(1e-300),
            "{alternative} {mode}: {got}"
        );
        assert_eq!(value["mode"], used);
        assert_eq!(value["n_a"], 9);
        assert_eq!(value["n_b"], 11);
    }
    // Without --column: the first column of each (site numbers vs errors).
    let output = framereg(&["ks", p(&a), p(&b)]);
    assert_success(&output);
    assert!(stdout(&output).contains("site"), "{}", stdout(&output));
    let readable = stdout(&framereg(&["ks", p(&a), p(&b), "--column", "error"]));
    assert!(readable.contains("differ significantly"), "{readable}");
}

#[test]
fn ks_reports_bad_input_with_its_location() {
    let scratch = Scratch::new("cli", "ks-bad");
    let a = scratch.write("a.csv", "x\n1\n2\n3\n");
    let b = scratch.write("b.csv", "x\n1\n# c\ntwo\n");
    let output = framereg(&["ks", p(&a), p(&b), "--json"]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output)
            .contains("b.csv, line 4, column 1 (x): value 1 has \"two\", which is not a number"),
        "{}",
        stderr(&output)
    );
    let output = framereg(&["ks", p(&a), p(&a), "--column", "y"]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output).contains("no column named \"y\""),
        "{}",
        stderr(&output)
    );
    let header_only = scratch.write("h.csv", "x\n");
    let output = framereg(&["ks", p(&a), p(&header_only)]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output).contains("h.csv, line 1: no data"),
        "{}",
        stderr(&output)
    );
    let output = framereg(&["ks", p(&a), p(&a), "--mode", "fast"]);
    assert_eq!(output.status.code(), Some(2));
}

// ---------------------------------------------------------------- demo

#[test]
fn demo_runs_every_method() {
    let output = framereg(&["demo"]);
    assert_success(&output);
    let text = stdout(&output);
    for info in registry::methods() {
        assert!(text.contains(&info.name), "{} missing:\n{text}", info.name);
    }
    assert!(!text.contains("failed"), "{text}");
    let output = framereg(&["demo", "--json", "--seed", "3"]);
    assert_success(&output);
    let value = json(&stdout(&output));
    assert_eq!(value["seed"], 3);
    let rows = value["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2 * registry::methods().len());
    for row in rows {
        assert!(row["error"].is_null(), "{row}");
        if !row["skipped"].is_null() {
            let method = row["method"].as_str().unwrap();
            let info = registry::methods()
                .into_iter()
                .find(|m| m.name == method)
                .unwrap();
            assert!(
                info.details.min_pairs as u64 > row["n_pairs"].as_u64().unwrap(),
                "{row}"
            );
            continue;
        }
        let error = f64_at(row, "/score/translation_error_mm");
        assert!(error < 5.0, "{row}");
        assert!(f64_at(row, "/score/rotation_error_deg") < 1.0, "{row}");
    }
}

// ---------------------------------------------------------------- global

#[test]
fn help_on_every_subcommand_and_version() {
    for command in ["register", "methods", "convert", "userframe", "ks", "demo"] {
        let output = framereg(&[command, "--help"]);
        assert_success(&output);
        let text = stdout(&output);
        assert!(text.contains("Usage: framereg"), "{command}:\n{text}");
        assert!(text.contains("Examples:"), "{command}:\n{text}");
    }
    let output = framereg(&["--version"]);
    assert_success(&output);
    assert!(stdout(&output).contains(env!("CARGO_PKG_VERSION")));
    let output = framereg(&["--help"]);
    assert_success(&output);
    for command in ["register", "methods", "convert", "userframe", "ks", "demo"] {
        assert!(stdout(&output).contains(command));
    }
    let bare = framereg(&[]);
    assert_eq!(bare.status.code(), Some(2));
}
