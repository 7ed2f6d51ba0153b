//! End-to-end tests of `framereg register` on bad input: every failure names
//! what and where (pair, line, column), exits with 1 and leaves no output file;
//! usage errors exit with 2. Every test runs the real binary in a scratch
//! directory of its own.

use std::fs;

use framereg::core::{Point3, PointPair};

mod common;
use common::pairs::{HEADER, csv, exact_pairs};
use common::{Scratch, assert_mentions, assert_success, f64_at, framereg, json, p, stderr, stdout};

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
