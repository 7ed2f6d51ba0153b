//! End-to-end tests of `framereg associate`, `framereg cop` and `framereg pairs`:
//! every test runs the real binary (`CARGO_BIN_EXE_framereg`) in a scratch
//! directory of its own.

use std::fs;
use std::path::Path;
use std::process::Output;

use framereg::core::{Isometry3, Point3, Vector3};
use framereg::pose::{Pose, PoseConvention};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

mod common;
use common::{Scratch, assert_mentions, assert_success, f64_at, framereg, json, p, stderr, stdout};

/// Asserts exit status `code`, nothing on standard output, and returns
/// standard error.
fn assert_fails(output: &Output, code: i32) -> String {
    assert_eq!(
        output.status.code(),
        Some(code),
        "stdout:\n{}\nstderr:\n{}",
        stdout(output),
        stderr(output)
    );
    assert!(stdout(output).is_empty(), "stdout: {}", stdout(output));
    let message = stderr(output);
    assert!(message.starts_with("error: "), "{message}");
    message
}

/// The rows of a pairs CSV (after its header), as numbers.
fn read_pairs_csv(path: &Path) -> Vec<[f64; 6]> {
    let text = fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("src_x,src_y,src_z,dst_x,dst_y,dst_z"));
    lines
        .map(|line| {
            let values: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
            values.try_into().unwrap()
        })
        .collect()
}

/// The warning lines of standard error, without the `warning: ` prefix.
fn warning_lines(output: &Output) -> Vec<String> {
    stderr(output)
        .lines()
        .filter_map(|l| l.strip_prefix("warning: "))
        .map(str::to_string)
        .collect()
}

/// A transform with every rotation entry non-trivial.
fn truth() -> Isometry3 {
    Isometry3::new(
        Vector3::new(600.0, 150.0, -20.0),
        Vector3::new(1.0, 2.0, 3.0).normalize() * 0.7,
    )
}

/// `framereg register FILE --json`, checked against [`truth`].
fn assert_register_recovers(pairs: &Path, tolerance: f64) {
    let output = framereg(&["register", p(pairs), "--json"]);
    assert_success(&output);
    let value = json(&stdout(&output));
    let rotation = truth().rotation.to_rotation_matrix().into_inner();
    for i in 0..3 {
        for j in 0..3 {
            let got = f64_at(&value, &format!("/target_from_source/rotation/{i}/{j}"));
            assert!(
                (got - rotation[(i, j)]).abs() < tolerance,
                "r{i}{j} = {got}"
            );
        }
        let got = f64_at(&value, &format!("/target_from_source/translation/{i}"));
        let expected = truth().translation.vector[i];
        assert!(
            (got - expected).abs() < tolerance * 1000.0,
            "t{i} = {got}, expected {expected}"
        );
    }
}

// ------------------------------------------------------------- associate

/// The robot at 10 Hz; the tracker at ~25 Hz with jitter, a gap around
/// t = 0.2 (so robot sample 2 is dropped), and positions +10 in x.
const ROBOT_TUM: &str = "# timestamp tx ty tz qx qy qz qw\n\
0.0 0 0 0 0 0 0 1\n\
0.1 1 0 0 0 0 0 1\n\
0.2 2 0 0 0 0 0 1\n\
0.3 3 0 0 0 0 0 1\n";
const TRACKER_TUM: &str = "0.003 10 0 0 0 0 0 1\n\
0.041 10.5 0 0 0 0 0 1\n\
0.079 10.8 0 0 0 0 0 1\n\
0.098 11 0 0 0 0 0 1\n\
0.122 11.2 0 0 0 0 0 1\n\
0.3 13 0 0 0 0 0 1\n";

#[test]
fn associate_tum_matches_drops_and_reports() {
    let scratch = Scratch::new("cli-acquire", "assoc-tum");
    let est = scratch.write("robot.tum", ROBOT_TUM);
    let reference = scratch.write("tracker.tum", TRACKER_TUM);
    let out = scratch.path("pairs.csv");
    let output = framereg(&["associate", p(&est), p(&reference), "-o", p(&out)]);
    assert_success(&output);
    // t = 0 -> 0.003, t = 0.1 -> 0.098, t = 0.3 -> 0.3; t = 0.2 has nothing within 10 ms.
    assert_eq!(
        read_pairs_csv(&out),
        [
            [0.0, 0.0, 0.0, 10.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 11.0, 0.0, 0.0],
            [3.0, 0.0, 0.0, 13.0, 0.0, 0.0],
        ]
    );
    let text = stdout(&output);
    assert!(text.starts_with("matched 3 pairs by timestamp"), "{text}");
    assert!(
        text.contains("dropped:  1 of the 4 estimate samples"),
        "{text}"
    );
    assert!(
        text.contains("unused:   3 of the 6 reference samples"),
        "{text}"
    );
    assert!(text.contains("pairs written to"), "{text}");
    let warnings = warning_lines(&output);
    let dropped: Vec<&String> = warnings
        .iter()
        .filter(|w| w.starts_with("dropped"))
        .collect();
    assert_eq!(dropped.len(), 1, "{warnings:?}");
    // Line 4 of the file (after the comment), the third sample.
    assert!(
        dropped[0].contains("estimate sample 2")
            && dropped[0].contains("robot.tum line 4")
            && dropped[0].contains("t = 0.2 s")
            && dropped[0].contains("no reference sample within 0.01 s"),
        "{}",
        dropped[0]
    );
    // The tracker's gap is a stream warning.
    assert!(
        warnings
            .iter()
            .any(|w| w.starts_with("reference stream") && w.contains("gap")),
        "{warnings:?}"
    );
    assert_eq!(scratch.files(), ["pairs.csv", "robot.tum", "tracker.tum"]);
}

#[test]
fn associate_json_has_the_issue_fields() {
    let scratch = Scratch::new("cli-acquire", "assoc-json");
    let est = scratch.write("robot.tum", ROBOT_TUM);
    let reference = scratch.write("tracker.tum", TRACKER_TUM);
    let out = scratch.path("pairs.csv");
    let output = framereg(&["associate", p(&est), p(&reference), "-o", p(&out), "--json"]);
    assert_success(&output);
    let value = json(&stdout(&output));
    assert_eq!(value["n_pairs"], 3);
    assert_eq!(value["first_timestamp"], 0.0);
    assert_eq!(value["last_timestamp"], 0.3);
    assert_eq!(value["dropped"], 1);
    assert_eq!(value["unused"], 3);
    assert_eq!(value["walked"], "estimate");
    assert_eq!(value["matched_by"], "timestamps");
    assert_eq!(value["max_diff"], 0.01);
    assert_eq!(value["offset"], 0.0);
    assert_eq!(f64_at(&value, "/max_abs_time_diff"), 0.003);
    assert_eq!(value["dropped_samples"][0]["line"], 4);
    assert_eq!(value["dropped_samples"][0]["time"], 0.2);
    assert_eq!(
        value["dropped_samples"][0]["reason"]["kind"],
        "no_partner_within_tolerance"
    );
    assert!((f64_at(&value, "/estimate_stream/rate_hz") - 10.0).abs() < 1e-9);
    // The JSON's warnings are exactly the lines on standard error.
    let in_json: Vec<String> = value["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap().to_string())
        .collect();
    assert_eq!(in_json, warning_lines(&output));
    assert!(!in_json.is_empty());
    assert_eq!(read_pairs_csv(&out).len(), 3);
}

#[test]
fn associate_lists_ten_dropped_samples_then_counts_the_rest() {
    let scratch = Scratch::new("cli-acquire", "assoc-many");
    // 20 robot samples; the tracker only saw the first five.
    let robot: String = (0..20)
        .map(|i| format!("{} {i} 0 0 0 0 0 1\n", i as f64 * 0.1))
        .collect();
    let tracker: String = (0..50)
        .map(|i| format!("{} {} 0 0 0 0 0 1\n", i as f64 * 0.01, i as f64 + 0.5))
        .collect();
    let robot = scratch.write("robot.tum", &robot);
    let tracker = scratch.write("tracker.tum", &tracker);
    let out = scratch.path("pairs.csv");
    let output = framereg(&["associate", p(&robot), p(&tracker), "-o", p(&out), "--json"]);
    assert_success(&output);
    let value = json(&stdout(&output));
    assert_eq!(value["n_pairs"], 5);
    assert_eq!(value["dropped"], 15);
    assert_eq!(value["dropped_samples"].as_array().unwrap().len(), 15);
    assert_eq!(value["dropped_samples"][14]["line"], 20);
    let warnings = warning_lines(&output);
    let dropped = warnings.iter().filter(|w| w.starts_with("dropped")).count();
    assert_eq!(dropped, 10, "{warnings:?}");
    assert_eq!(
        warnings.last().unwrap(),
        "... and 5 more dropped samples (all are listed in the --json output's dropped_samples)"
    );
    assert_eq!(read_pairs_csv(&out).len(), 5);
}

#[test]
fn associate_offset_shifts_the_estimate_clock() {
    let scratch = Scratch::new("cli-acquire", "assoc-offset");
    // The tracker's clock runs 2.5 s ahead of the robot's.
    let robot = scratch.write(
        "robot.tum",
        "0.0 0 0 0 0 0 0 1\n0.1 1 0 0 0 0 0 1\n0.2 2 0 0 0 0 0 1\n",
    );
    let tracker = scratch.write(
        "tracker.tum",
        "2.5 10 0 0 0 0 0 1\n2.6 11 0 0 0 0 0 1\n2.7 12 0 0 0 0 0 1\n2.8 13 0 0 0 0 0 1\n",
    );
    let out = scratch.path("pairs.csv");
    let output = framereg(&["associate", p(&robot), p(&tracker), "-o", p(&out)]);
    let message = assert_fails(&output, 1);
    assert_mentions(&message, &["no timestamps match", "--offset"]);
    assert!(!out.exists());

    let output = framereg(&[
        "associate",
        p(&robot),
        p(&tracker),
        "--offset",
        "2.5",
        "-o",
        p(&out),
        "--json",
    ]);
    assert_success(&output);
    let value = json(&stdout(&output));
    assert_eq!(value["n_pairs"], 3);
    assert_eq!(value["offset"], 2.5);
    assert_eq!(value["dropped"], 0);
    let rows = read_pairs_csv(&out);
    assert_eq!(
        rows.iter().map(|r| (r[0], r[3])).collect::<Vec<_>>(),
        [(0.0, 10.0), (1.0, 11.0), (2.0, 12.0)]
    );

    // Swapped streams need the negative offset (a hyphen value).
    let output = framereg(&[
        "associate",
        p(&tracker),
        p(&robot),
        "--offset",
        "-2.5",
        "-o",
        p(&out),
        "--json",
    ]);
    assert_success(&output);
    let value = json(&stdout(&output));
    assert_eq!(value["n_pairs"], 3);
    assert_eq!(value["walked"], "reference");
    assert_eq!(value["first_timestamp"], 2.5);
}

/// A KITTI line: rotation about z by `angle`, translation `t`.
fn kitti_line(angle: f64, t: [f64; 3]) -> String {
    let (s, c) = angle.sin_cos();
    format!("{c} {} 0 {} {s} {c} 0 {} 0 0 1 {}\n", -s, t[0], t[1], t[2])
}

#[test]
fn associate_kitti_pairs_line_by_line() {
    let scratch = Scratch::new("cli-acquire", "assoc-kitti");
    let est: String = (0..4)
        .map(|i| kitti_line(0.1 * i as f64, [i as f64, 2.0 * i as f64, 0.5]))
        .collect();
    let gt: String = (0..4)
        .map(|i| kitti_line(0.0, [100.0 + i as f64, -(i as f64), 7.25]))
        .collect();
    let est = scratch.write("est.txt", &est);
    let gt_path = scratch.write("gt.txt", &gt);
    let out = scratch.path("pairs.csv");
    let output = framereg(&[
        "associate",
        p(&est),
        p(&gt_path),
        "--format",
        "kitti",
        "-o",
        p(&out),
        "--json",
    ]);
    assert_success(&output);
    let value = json(&stdout(&output));
    assert_eq!(value["n_pairs"], 4);
    assert_eq!(value["matched_by"], "lines");
    assert!(value["first_timestamp"].is_null());
    assert!(value["max_diff"].is_null());
    let rows = read_pairs_csv(&out);
    for (i, row) in rows.iter().enumerate() {
        let i = i as f64;
        assert_eq!(*row, [i, 2.0 * i, 0.5, 100.0 + i, -i, 7.25]);
    }

    // Readable: says line by line.
    let output = framereg(&[
        "associate",
        p(&est),
        p(&gt_path),
        "--format",
        "kitti",
        "-o",
        p(&out),
    ]);
    assert_success(&output);
    assert!(
        stdout(&output).starts_with("matched 4 pairs line by line"),
        "{}",
        stdout(&output)
    );

    // Different lengths are refused and nothing is written.
    let short = scratch.write("short.txt", &kitti_line(0.0, [1.0, 2.0, 3.0]));
    let other = scratch.path("other.csv");
    let output = framereg(&[
        "associate",
        p(&est),
        p(&short),
        "--format",
        "kitti",
        "-o",
        p(&other),
    ]);
    let message = assert_fails(&output, 1);
    assert!(
        message.contains("has 4 poses") && message.contains("has 1"),
        "{message}"
    );
    assert!(!other.exists());

    // Timestamps options do not apply to KITTI: a usage error.
    let output = framereg(&[
        "associate",
        p(&est),
        p(&gt_path),
        "--format",
        "kitti",
        "--max-diff",
        "0.1",
        "-o",
        p(&other),
    ]);
    let message = assert_fails(&output, 2);
    assert!(message.contains("--max-diff"), "{message}");
    assert!(!other.exists());
}

#[test]
fn associate_csv_feeds_register_bit_for_bit() {
    let scratch = Scratch::new("cli-acquire", "assoc-register");
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut est = String::from("# robot\n");
    let mut reference = String::new();
    let mut positions = Vec::new();
    for i in 0..12 {
        let point = Point3::new(
            rng.random_range(-400.0..400.0),
            rng.random_range(-400.0..400.0),
            rng.random_range(0.0..300.0),
        );
        let world = truth() * point;
        let t = i as f64 * 0.01;
        est.push_str(&format!(
            "{t} {} {} {} 0 0 0 1\n",
            point.x, point.y, point.z
        ));
        // 2 ms of latency on the tracker.
        reference.push_str(&format!(
            "{} {} {} {} 0 0 0 1\n",
            t + 0.002,
            world.x,
            world.y,
            world.z
        ));
        positions.push((point, world));
    }
    let est = scratch.write("est.tum", &est);
    let reference = scratch.write("ref.tum", &reference);
    let out = scratch.path("pairs.csv");
    let output = framereg(&[
        "associate",
        p(&est),
        p(&reference),
        "--max-diff",
        "0.003",
        "-o",
        p(&out),
    ]);
    assert_success(&output);
    assert!(
        warning_lines(&output).is_empty(),
        "{:?}",
        warning_lines(&output)
    );
    let rows = read_pairs_csv(&out);
    assert_eq!(rows.len(), positions.len());
    for (row, (source, target)) in rows.iter().zip(&positions) {
        let expected = [source.x, source.y, source.z, target.x, target.y, target.z];
        for (got, want) in row.iter().zip(expected) {
            assert_eq!(got.to_bits(), want.to_bits(), "{got} != {want}");
        }
    }
    assert_register_recovers(&out, 1e-9);
}

#[test]
fn associate_malformed_line_names_file_line_column_and_writes_nothing() {
    let scratch = Scratch::new("cli-acquire", "assoc-bad");
    let est = scratch.write(
        "robot.tum",
        "# header\n0.0 1 2 3 0 0 0 1\n0.1 1 2 x 0 0 0 1\n",
    );
    let reference = scratch.write("tracker.tum", TRACKER_TUM);
    let out = scratch.write("pairs.csv", "old contents\n");
    let output = framereg(&["associate", p(&est), p(&reference), "-o", p(&out)]);
    let message = assert_fails(&output, 1);
    assert!(
        message.contains("robot.tum, line 3, column 4 (tz): not a number: \"x\""),
        "{message}"
    );
    // The old file is untouched and no temporary file is left behind.
    assert_eq!(fs::read_to_string(&out).unwrap(), "old contents\n");
    assert_eq!(scratch.files(), ["pairs.csv", "robot.tum", "tracker.tum"]);

    // A wrong field count names the line too, in the reference file.
    let est = scratch.write("good.tum", ROBOT_TUM);
    let bad_ref = scratch.write("short.tum", "0.0 1 2 3 0 0 0 1\n0.1 1 2 3 0 0 0\n");
    let fresh = scratch.path("fresh.csv");
    let output = framereg(&["associate", p(&est), p(&bad_ref), "-o", p(&fresh)]);
    let message = assert_fails(&output, 1);
    assert!(
        message.contains("short.tum, line 2, column 8 (qw)"),
        "{message}"
    );
    assert!(!fresh.exists());

    // Writing over an input is refused.
    let output = framereg(&["associate", p(&est), p(&bad_ref), "-o", p(&est)]);
    let message = assert_fails(&output, 2);
    assert!(message.contains("would overwrite the input"), "{message}");
    assert_eq!(fs::read_to_string(&est).unwrap(), ROBOT_TUM);
}

// ------------------------------------------------------------------- cop

/// Standard normal numbers (Box-Muller).
fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

const PLATE: f64 = 10.0;
const FORCE_STD: f64 = 0.05;
const MOMENT_STD: f64 = 2.0;

/// Two presses on the plate z = 10 mm, 500 Hz, with white noise of
/// [`FORCE_STD`] and [`MOMENT_STD`] on every channel: 20 N at (30, -40) from
/// 0.5 s to 1.2 s and 30 N at (-60, 25) from 1.8 s to 2.5 s.
fn presses() -> (String, [Point3; 2], [f64; 2]) {
    let points = [
        Point3::new(30.0, -40.0, PLATE),
        Point3::new(-60.0, 25.0, PLATE),
    ];
    let forces = [20.0, 30.0];
    let windows = [(0.5, 1.2), (1.8, 2.5)];
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let mut text = String::from("t,fx,fy,fz,mx,my,mz\n");
    for i in 0..1500 {
        let t = i as f64 * 0.002;
        let press = windows.iter().position(|(a, b)| (*a..*b).contains(&t));
        let (force, moment) = match press {
            // F into the plate, M = p x F.
            Some(k) => {
                let f = Vector3::new(0.0, 0.0, -forces[k]);
                (f, points[k].coords.cross(&f))
            }
            None => (Vector3::zeros(), Vector3::zeros()),
        };
        let f = force + Vector3::from_fn(|_, _| FORCE_STD * gaussian(&mut rng));
        let m = moment + Vector3::from_fn(|_, _| MOMENT_STD * gaussian(&mut rng));
        text.push_str(&format!(
            "{t},{},{},{},{},{},{}\n",
            f.x, f.y, f.z, m.x, m.y, m.z
        ));
    }
    (text, points, forces)
}

#[test]
fn cop_recovers_two_contacts_with_their_stds() {
    let scratch = Scratch::new("cli-acquire", "cop-two");
    let (text, points, forces) = presses();
    let log = scratch.write("presses.csv", &text);
    let output = framereg(&["cop", p(&log), "--plane", "0,0,1,10", "--json"]);
    assert_success(&output);
    let value = json(&stdout(&output));
    assert_eq!(value["n_contacts"], 2);
    assert_eq!(value["n_located"], 2);
    assert_eq!(value["frame"], "sensor");
    assert_eq!(value["noise"]["force_std"], 0.05);
    assert_eq!(value["noise"]["moment_std"], 2.0);
    for (k, (point, force)) in points.iter().zip(forces).enumerate() {
        let contact = &value["contacts"][k];
        assert_eq!(contact["located"], true);
        let kept = contact["kept"].as_f64().unwrap();
        assert!((250.0..=300.0).contains(&kept), "kept {kept}");
        // One sample's sigma_x on a square press is
        // sqrt(sM^2 + (d sF)^2 + (px sF)^2) / Fz; n samples average it down.
        for (axis, coordinate) in [(0, point.x), (1, point.y)] {
            let one = (MOMENT_STD.powi(2)
                + (PLATE * FORCE_STD).powi(2)
                + (coordinate * FORCE_STD).powi(2))
            .sqrt()
                / force;
            let predicted = one / kept.sqrt();
            let std = f64_at(contact, &format!("/std/{axis}"));
            assert!(
                (std - predicted).abs() < 0.02 * predicted,
                "contact {k} axis {axis}: std {std}, predicted {predicted}"
            );
            let got = f64_at(contact, &format!("/point/{axis}"));
            assert!(
                (got - coordinate).abs() < 5.0 * std,
                "contact {k} axis {axis}: {got} vs {coordinate} (std {std})"
            );
        }
        assert!((f64_at(contact, "/point/2") - PLATE).abs() < 1e-9);
        // The noise in the log is the noise of the model: chi-square near 1.
        let chi = f64_at(contact, "/reduced_chi_square");
        assert!((0.7..1.4).contains(&chi), "reduced chi-square {chi}");
        assert!((f64_at(contact, "/mean_normal_force") - force).abs() < 0.05);
    }
    assert!(value["warnings"].as_array().unwrap().is_empty());

    // The readable report lists both points, 4 decimals, with their stds.
    let output = framereg(&["cop", p(&log), "--plane", "0,0,1,10"]);
    assert_success(&output);
    let text = stdout(&output);
    assert!(text.starts_with("2 contacts in"), "{text}");
    assert!(text.contains("std x"), "{text}");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .map(|l| l.split_whitespace().collect::<Vec<_>>())
        .filter(|f| f.len() == 12 && f[0].parse::<usize>().is_ok())
        .map(|f| f.iter().map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2, "{text}");
    for (row, point) in rows.iter().zip(&points) {
        assert!((row[6] - point.x).abs() < 0.05 && (row[7] - point.y).abs() < 0.05);
        assert!(row[9] > 0.0 && row[10] > 0.0, "stds {row:?}");
    }
}

#[test]
fn cop_noise_flags_scale_the_std() {
    let scratch = Scratch::new("cli-acquire", "cop-noise");
    let (text, _, _) = presses();
    let log = scratch.write("presses.csv", &text);
    let run = |extra: &[&str]| -> Value {
        let mut args = vec!["cop", p(&log), "--plane", "0,0,1,10", "--json"];
        args.extend_from_slice(extra);
        let output = framereg(&args);
        assert_success(&output);
        json(&stdout(&output))
    };
    let base = run(&[]);
    let tenfold = run(&["--force-std", "0.5", "--moment-std", "20"]);
    let (a, b) = (
        f64_at(&base, "/contacts/0/std/0"),
        f64_at(&tenfold, "/contacts/0/std/0"),
    );
    assert!((b / a - 10.0).abs() < 1e-6, "{a} -> {b}");
    assert_eq!(tenfold["noise"]["moment_std"], 20.0);
    // A model ten times too noisy: chi-square about 1/100.
    assert!(f64_at(&tenfold, "/contacts/0/reduced_chi_square") < 0.05);

    // A model ten times too quiet is flagged.
    let output = framereg(&[
        "cop",
        p(&log),
        "--plane",
        "0,0,1,10",
        "--force-std",
        "0.005",
        "--moment-std",
        "0.2",
    ]);
    assert_success(&output);
    let warnings = warning_lines(&output);
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(warnings[0].contains("reduced chi-square"), "{warnings:?}");

    // A threshold above both presses finds nothing.
    let output = framereg(&["cop", p(&log), "--plane", "0,0,1,10", "--threshold", "40"]);
    let message = assert_fails(&output, 1);
    assert!(message.contains("no contact found"), "{message}");
    // Only the 30 N press reaches 25 N.
    let value = run(&["--threshold", "25"]);
    assert_eq!(value["n_contacts"], 1);
    assert_eq!(value["detection"]["release_force"], 12.5);
    assert!((f64_at(&value, "/contacts/0/point/0") + 60.0).abs() < 0.05);
}

#[test]
fn cop_sensor_pose_gives_world_points() {
    let scratch = Scratch::new("cli-acquire", "cop-world");
    let (text, points, _) = presses();
    let log = scratch.write("presses.csv", &text);
    let pose_text = "500, 200, 0, 0, 0, 90";
    let world_from_sensor = Pose::parse(PoseConvention::Xyzrpy, pose_text).unwrap();
    let check = |args: &[&str]| {
        let output = framereg(args);
        assert_success(&output);
        let value = json(&stdout(&output));
        assert_eq!(value["frame"], "world");
        for (k, point) in points.iter().enumerate() {
            let expected = world_from_sensor.as_isometry() * point;
            for axis in 0..3 {
                let got = f64_at(&value, &format!("/contacts/{k}/point/{axis}"));
                assert!((got - expected[axis]).abs() < 0.05, "{got} vs {expected}");
            }
            // 90 degrees about z swaps the x and y stds.
            let sx = f64_at(&value, &format!("/contacts/{k}/std/0"));
            let sy = f64_at(&value, &format!("/contacts/{k}/std/1"));
            assert!(sx > 0.0 && sy > 0.0 && sx != sy);
        }
        value
    };
    let value = check(&[
        "cop",
        p(&log),
        "--plane",
        "0,0,1,10",
        "--sensor-pose",
        pose_text,
        "--json",
    ]);
    assert_eq!(value["sensor_pose"]["convention"], "xyzrpy");
    // The same pose as a UR rotation vector (pi/2 about z, radians).
    let ur = format!("500,200,0,0,0,{}", std::f64::consts::FRAC_PI_2);
    check(&[
        "cop",
        p(&log),
        "--plane",
        "0,0,1,10",
        "--sensor-pose",
        &ur,
        "--convention",
        "ur",
        "--json",
    ]);
    // Without the pose the x std is the y std of the world frame.
    let sensor = framereg(&["cop", p(&log), "--plane", "0,0,1,10", "--json"]);
    let sensor = json(&stdout(&sensor));
    assert!(
        (f64_at(&sensor, "/contacts/0/std/0") - f64_at(&value, "/contacts/0/std/1")).abs() < 1e-12
    );

    let output = framereg(&[
        "cop",
        p(&log),
        "--plane",
        "0,0,1,10",
        "--sensor-pose",
        "1,2,3",
    ]);
    let message = assert_fails(&output, 2);
    assert!(
        message.contains("--sensor-pose") && message.contains("6 values"),
        "{message}"
    );
}

/// A 500 Hz log pressing `force` N at `point` in each `(start, end)` window.
fn noiseless_log(windows: &[(f64, f64)], point: Point3, force: f64, seconds: f64) -> String {
    let mut text = String::from("t,fx,fy,fz,mx,my,mz\n");
    for i in 0..(seconds * 500.0) as usize {
        let t = i as f64 * 0.002;
        let pressing = windows.iter().any(|(a, b)| (*a..*b).contains(&t));
        let f = Vector3::new(0.0, 0.0, if pressing { -force } else { 0.0 });
        let m = point.coords.cross(&f);
        text.push_str(&format!(
            "{t},{},{},{},{},{},{}\n",
            f.x, f.y, f.z, m.x, m.y, m.z
        ));
    }
    text
}

#[test]
fn cop_reports_contacts_it_cannot_locate() {
    let scratch = Scratch::new("cli-acquire", "cop-tap");
    let point = Point3::new(12.0, -7.0, PLATE);
    // A proper press, then a 0.1 s tap that is all landing and lift-off.
    let log = scratch.write(
        "tap.csv",
        &noiseless_log(&[(0.2, 0.9), (1.2, 1.3)], point, 20.0, 1.6),
    );
    let output = framereg(&["cop", p(&log), "--plane", "0,0,1,10", "--json"]);
    assert_success(&output);
    let value = json(&stdout(&output));
    assert_eq!(
        (value["n_contacts"].as_u64(), value["n_located"].as_u64()),
        (Some(2), Some(1))
    );
    assert_eq!(value["contacts"][1]["located"], false);
    assert!(value["contacts"][1]["point"].is_null());
    let error = value["contacts"][1]["error"].as_str().unwrap();
    assert!(error.starts_with("kept 0 of its 50 samples"), "{error}");
    let warnings = warning_lines(&output);
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].starts_with("contact 1 (1.2 s to 1.298 s) not located: kept 0 of its 50"),
        "{warnings:?}"
    );
    // Noise-free data: the point exactly, the std from the model alone.
    assert!((f64_at(&value, "/contacts/0/point/0") - 12.0).abs() < 1e-9);
    assert!(f64_at(&value, "/contacts/0/std/0") > 0.0);

    // Only the tap: nothing to print, a data error.
    let log = scratch.write(
        "only-tap.csv",
        &noiseless_log(&[(0.5, 0.6)], point, 20.0, 1.0),
    );
    let output = framereg(&["cop", p(&log), "--plane", "0,0,1,10"]);
    let message = assert_fails(&output, 1);
    assert!(
        message.contains("no contact point could be located"),
        "{message}"
    );
    assert!(
        message.contains("contact 0 (0.5 s to 0.598 s): kept 0"),
        "{message}"
    );
}

#[test]
fn cop_malformed_inputs() {
    let scratch = Scratch::new("cli-acquire", "cop-bad");
    let (text, _, _) = presses();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    lines[4] = "0.008,0,0,-2O,0,0,0".to_string(); // line 5: a letter O for a zero
    let log = scratch.write("bad.csv", &(lines.join("\n") + "\n"));
    let output = framereg(&["cop", p(&log), "--plane", "0,0,1,10"]);
    let message = assert_fails(&output, 1);
    assert!(
        message.contains("bad.csv, line 5, column 4 (fz): not a number: \"-2O\""),
        "{message}"
    );

    let good = scratch.write("good.csv", &text);
    // A bad --plane value: a usage error naming the column.
    let output = framereg(&["cop", p(&good), "--plane", "0,0,1,x"]);
    let message = assert_fails(&output, 2);
    assert!(message.contains("column 4 (d)"), "{message}");
    let output = framereg(&["cop", p(&good), "--plane", "0,0,1,10", "--moment-std", "0"]);
    let message = assert_fails(&output, 2);
    assert!(message.contains("--moment-std"), "{message}");
    // The plane's normal reversed: the presses pull, with a hint.
    let output = framereg(&["cop", p(&good), "--plane", "0,0,-1,-10"]);
    let message = assert_fails(&output, 1);
    assert!(
        message.contains("negate all four --plane numbers"),
        "{message}"
    );
    // A time that does not increase.
    lines[4] = "0.004,0,0,0,0,0,0".to_string();
    let log = scratch.write("time.csv", &(lines.join("\n") + "\n"));
    let output = framereg(&["cop", p(&log), "--plane", "0,0,1,10"]);
    let message = assert_fails(&output, 1);
    assert!(
        message.contains("time.csv, line 5, column 1 (t)"),
        "{message}"
    );
}

// ----------------------------------------------------------------- pairs

/// Eight flange poses around the workspace, tool pointing mostly down.
fn flange_poses() -> Vec<Pose> {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    (0..8)
        .map(|_| {
            let xyz = [
                rng.random_range(200.0..700.0),
                rng.random_range(-400.0..400.0),
                rng.random_range(50.0..400.0),
            ];
            let rpy = [
                180.0 + rng.random_range(-30.0..30.0),
                rng.random_range(-30.0..30.0),
                rng.random_range(-180.0..180.0),
            ];
            Pose::from_xyz_rpy_deg(xyz, rpy)
        })
        .collect()
}

fn poses_csv(poses: &[Pose], convention: PoseConvention, with_ids: bool) -> String {
    let names = convention.field_names().join(",");
    let mut text = if with_ids {
        format!("id,{names}\n")
    } else {
        format!("{names}\n")
    };
    for (i, pose) in poses.iter().enumerate() {
        let values: Vec<String> = pose
            .to_values(convention)
            .iter()
            .map(|v| v.to_string())
            .collect();
        if with_ids {
            text.push_str(&format!("S{i},"));
        }
        text.push_str(&values.join(","));
        text.push('\n');
    }
    text
}

#[test]
fn pairs_with_tcp_in_two_conventions() {
    let scratch = Scratch::new("cli-acquire", "pairs-tcp");
    let poses = flange_poses();
    let tcp = Vector3::new(5.0, -3.0, 120.0);
    let tips: Vec<Point3> = poses
        .iter()
        .map(|pose| pose.as_isometry() * Point3::from(tcp))
        .collect();
    // World points by id, in another order than the poses.
    let mut world = String::from("id,x,y,z\n");
    for i in (0..tips.len()).rev() {
        let w = truth() * tips[i];
        world.push_str(&format!("S{i},{},{},{}\n", w.x, w.y, w.z));
    }
    let world = scratch.write("world.csv", &world);
    let mut results = Vec::new();
    for convention in [PoseConvention::Xyzrpy, PoseConvention::Ur] {
        let name = convention.name();
        let robot = scratch.write(&format!("{name}.csv"), &poses_csv(&poses, convention, true));
        let out = scratch.path(&format!("pairs-{name}.csv"));
        let output = framereg(&[
            "pairs",
            "--robot",
            p(&robot),
            "--convention",
            name,
            "--world",
            p(&world),
            "--tcp",
            "5,-3,120",
            "-o",
            p(&out),
            "--json",
        ]);
        assert_success(&output);
        assert!(warning_lines(&output).is_empty(), "{}", stderr(&output));
        let value = json(&stdout(&output));
        assert_eq!(value["n_pairs"], 8);
        assert_eq!(value["paired_by"], "id");
        assert_eq!(value["convention"], name);
        assert_eq!(value["tcp"], serde_json::json!([5.0, -3.0, 120.0]));
        assert_eq!(value["pairs"][2]["id"], "S2");
        assert_eq!(value["pairs"][2]["robot_line"], 4);
        assert_eq!(value["pairs"][2]["world_line"], 7);
        let rows = read_pairs_csv(&out);
        assert_eq!(rows.len(), 8);
        for (row, tip) in rows.iter().zip(&tips) {
            let expected_target = truth() * tip;
            for axis in 0..3 {
                assert!(
                    (row[axis] - tip[axis]).abs() < 1e-9,
                    "{name}: {row:?} vs {tip}"
                );
                assert_eq!(row[axis + 3], expected_target[axis]);
            }
        }
        assert_register_recovers(&out, 1e-9);
        results.push(rows);
    }
    // The two conventions describe the same poses.
    for (a, b) in results[0].iter().zip(&results[1]) {
        for k in 0..6 {
            assert!((a[k] - b[k]).abs() < 1e-9);
        }
    }

    // Without --tcp the source is the flange origin; line by line without ids.
    let robot = scratch.write("plain.csv", &poses_csv(&poses, PoseConvention::Kuka, false));
    let mut plain_world = String::new();
    for pose in &poses {
        let w = truth() * Point3::from(pose.translation());
        plain_world.push_str(&format!("{},{},{}\n", w.x, w.y, w.z));
    }
    let plain_world = scratch.write("plain-world.csv", &plain_world);
    let out = scratch.path("plain-pairs.csv");
    let output = framereg(&[
        "pairs",
        "--robot",
        p(&robot),
        "--convention",
        "kuka",
        "--world",
        p(&plain_world),
        "-o",
        p(&out),
    ]);
    assert_success(&output);
    let text = stdout(&output);
    assert!(
        text.contains("8 pairs") && text.contains("line by line"),
        "{text}"
    );
    assert!(
        text.contains("TCP offset (flange coordinates): 0, 0, 0"),
        "{text}"
    );
    let rows = read_pairs_csv(&out);
    for (row, pose) in rows.iter().zip(&poses) {
        let t = pose.translation();
        assert_eq!([row[0], row[1], row[2]], [t.x, t.y, t.z]);
    }
}

/// Issue 17: a header that names another convention's columns is an error (read
/// by position it would give wrong poses); before, it was a warning.
#[test]
fn pairs_refuses_a_header_of_another_convention() {
    let scratch = Scratch::new("cli-acquire", "pairs-other-header");
    // UR poses, read as xyzrpy.
    let robot = scratch.write(
        "ur.csv",
        "x,y,z,rx,ry,rz\n0,0,0.1,3.14159,0,0\n0.15,0,0.1,3.14159,0,0\n0,0.15,0.1,3.14159,0,0\n",
    );
    let world = scratch.write("world.csv", "500,0,0\n650,0,0\n500,150,0\n");
    let out = scratch.path("pairs.csv");
    let output = framereg(&[
        "pairs",
        "--robot",
        p(&robot),
        "--convention",
        "xyzrpy",
        "--world",
        p(&world),
        "-o",
        p(&out),
    ]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    assert_mentions(
        &stderr(&output),
        &[
            "ur.csv, line 1",
            "x,y,z,roll,pitch,yaw",
            "names the ur columns",
            "--convention ur",
        ],
    );
    assert!(!out.exists());
}

#[test]
fn pairs_warns_about_units() {
    let scratch = Scratch::new("cli-acquire", "pairs-warn");
    // UR poses in metres; the tracker in millimetres.
    let robot = scratch.write(
        "ur.csv",
        "x,y,z,rx,ry,rz\n0,0,0.1,3.14159,0,0\n0.15,0,0.1,3.14159,0,0\n0,0.15,0.1,3.14159,0,0\n",
    );
    let world = scratch.write("world.csv", "500,0,0\n650,0,0\n500,150,0\n");
    let out = scratch.path("pairs.csv");
    let output = framereg(&[
        "pairs",
        "--robot",
        p(&robot),
        "--convention",
        "ur",
        "--world",
        p(&world),
        "-o",
        p(&out),
        "--json",
    ]);
    assert_success(&output);
    let warnings = warning_lines(&output);
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains("metres and millimetres"),
        "{warnings:?}"
    );
    let value = json(&stdout(&output));
    assert_eq!(value["warnings"].as_array().unwrap().len(), 1);
    assert!(out.exists());
}

#[test]
fn pairs_malformed_inputs_write_nothing() {
    let scratch = Scratch::new("cli-acquire", "pairs-bad");
    let robot = scratch.write(
        "poses.csv",
        "# taught seats\nid,X,Y,Z,A,B,C\nA,0,0,100,0,0,180\nB,150,0,100,0,zero,180\n",
    );
    let world = scratch.write("world.csv", "id,x,y,z\nA,500,0,0\nB,650,0,0\n");
    let out = scratch.path("pairs.csv");
    let run = |robot: &Path, world: &Path, extra: &[&str]| {
        let mut args = vec![
            "pairs",
            "--robot",
            p(robot),
            "--convention",
            "kuka",
            "--world",
            p(world),
            "-o",
            p(&out),
        ];
        args.extend_from_slice(extra);
        framereg(&args)
    };
    let message = assert_fails(&run(&robot, &world, &[]), 1);
    assert!(
        message.contains("poses.csv, line 4, column 6 (B): not a number: \"zero\""),
        "{message}"
    );
    assert!(!out.exists());

    // Ids that do not pair up.
    let robot = scratch.write(
        "ids.csv",
        "id,X,Y,Z,A,B,C\nA,0,0,100,0,0,180\nC,1,0,100,0,0,180\n",
    );
    let message = assert_fails(&run(&robot, &world, &[]), 1);
    assert!(
        message.contains("robot poses with no world point: ids C")
            && message.contains("world points with no robot pose: ids B"),
        "{message}"
    );
    assert!(!out.exists());

    // A world line with two numbers.
    let good = scratch.write(
        "good.csv",
        "id,X,Y,Z,A,B,C\nA,0,0,100,0,0,180\nB,1,0,100,0,0,180\n",
    );
    let short = scratch.write("short.csv", "id,x,y,z\nA,500,0,0\nB,650,0\n");
    let message = assert_fails(&run(&good, &short, &[]), 1);
    assert!(
        message.contains("short.csv, line 3, column 4 (z)"),
        "{message}"
    );
    assert!(!out.exists());

    // A bad --tcp is a usage error.
    let message = assert_fails(&run(&good, &world, &["--tcp", "0,0,x"]), 2);
    assert!(message.contains("column 3 (z)"), "{message}");
    assert!(!out.exists());
    assert_eq!(
        scratch.files(),
        ["good.csv", "ids.csv", "poses.csv", "short.csv", "world.csv"]
    );
}

// ------------------------------------------------------------------ help

#[test]
fn help_documents_each_command() {
    let help = |command: &str| {
        let output = framereg(&[command, "--help"]);
        assert_success(&output);
        stdout(&output)
    };
    let associate = help("associate");
    for needle in [
        "Usage: framereg associate [OPTIONS] --output <PAIRS.csv> <EST> <REF>",
        "--format <FORMAT>",
        "--max-diff <SECONDS>",
        "[default: 0.01]",
        "--offset <SECONDS>",
        "KITTI",
        "src_x,src_y,src_z,dst_x,dst_y,dst_z",
        "Examples:",
        "first_timestamp",
    ] {
        assert!(
            associate.contains(needle),
            "associate --help lacks {needle:?}"
        );
    }
    let cop = help("cop");
    for needle in [
        "--plane <NX,NY,NZ,D>",
        "--sensor-pose",
        "--convention <NAME>",
        "--force-std <N>",
        "[default: 0.05]",
        "--moment-std <N*mm>",
        "[default: 2]",
        "--threshold <N>",
        "[default: 5]",
        "ATI",
        "Examples:",
    ] {
        assert!(cop.contains(needle), "cop --help lacks {needle:?}");
    }
    let pairs = help("pairs");
    for needle in [
        "--robot <POSES.csv>",
        "--convention <NAME>",
        "--world <POINTS.csv>",
        "--tcp <X,Y,Z>",
        "robot_from_flange * tcp",
        "src_x,src_y,src_z,dst_x,dst_y,dst_z",
        "Examples:",
    ] {
        assert!(pairs.contains(needle), "pairs --help lacks {needle:?}");
    }
    let top = framereg(&["--help"]);
    assert_success(&top);
    let top = stdout(&top);
    for command in ["associate", "cop", "pairs"] {
        assert!(top.contains(command), "framereg help lacks {command}");
    }
    // -o is required.
    let output = framereg(&["associate", "a.tum", "b.tum"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("--output <PAIRS.csv>"));
}
