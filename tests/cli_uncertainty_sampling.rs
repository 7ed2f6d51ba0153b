//! `framereg uncertainty --bootstrap`, and the first-order prediction of a
//! three-point registration, run as the real binary.

use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

mod common;
use common::{Scratch, assert_mentions, assert_success, framereg, p, stderr, stdout};

/// A deterministic wobble in [-1, 1].
fn wobble(i: usize, salt: usize) -> f64 {
    (((i * 7919 + salt * 104_729) % 1000) as f64 / 500.0) - 1.0
}

/// `n` pairs of a yaw of 20° and a shift, on a 3-D spread, the target measured
/// with up to `noise` error per axis.
fn pairs_csv(n: usize, noise: f64) -> String {
    let (s, c) = 20f64.to_radians().sin_cos();
    let mut text = String::from("src_x,src_y,src_z,dst_x,dst_y,dst_z\n");
    for i in 0..n {
        // The first three points are the paper's right triangle (p1 at the
        // corner), then a spread of others.
        let p = match i {
            0 => [0.0, 0.0, 0.0],
            1 => [300.0, 0.0, 0.0],
            2 => [0.0, 300.0, 0.0],
            _ => [
                (i % 4) as f64 * 150.0,
                ((i / 4) % 4) as f64 * 120.0,
                ((i * 5) % 7) as f64 * 40.0,
            ],
        };
        let q = [
            c * p[0] - s * p[1] + 500.0 + noise * wobble(i, 1),
            s * p[0] + c * p[1] - 20.0 + noise * wobble(i, 2),
            p[2] + 7.0 + noise * wobble(i, 3),
        ];
        text.push_str(&format!(
            "{},{},{},{},{},{}\n",
            p[0], p[1], p[2], q[0], q[1], q[2]
        ));
    }
    text
}

fn register(scratch: &Scratch, name: &str, csv: &str, method: &str) -> (PathBuf, PathBuf) {
    let pairs = scratch.write(&format!("{name}.csv"), csv);
    let reg = scratch.path(&format!("{name}.json"));
    assert_success(&framereg(&[
        "register",
        p(&pairs),
        "--method",
        method,
        "-o",
        p(&reg),
    ]));
    (pairs, reg)
}

/// The binary with `threads` rayon threads.
fn framereg_on_threads(threads: usize, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_framereg"))
        .args(args)
        .env("RAYON_NUM_THREADS", threads.to_string())
        .output()
        .unwrap()
}

#[test]
fn bootstrap_reports_per_target_and_gives_the_same_bits_on_any_thread_count() {
    let scratch = Scratch::new("cli-uncertainty-sampling", "bootstrap");
    let (pairs, reg) = register(&scratch, "cell", &pairs_csv(16, 0.2), "kabsch");
    let targets = scratch.write("t.csv", "x,y,z\n200,200,100\n1500,0,600\n");
    let args = [
        "uncertainty",
        "--registration",
        p(&reg),
        "--pairs",
        p(&pairs),
        "--targets",
        p(&targets),
        "--bootstrap",
        "2000",
        "--seed",
        "9",
        "--json",
    ];
    let one = framereg_on_threads(1, &args);
    let three = framereg_on_threads(3, &args);
    assert_success(&one);
    assert_success(&three);
    assert_eq!(
        stdout(&one),
        stdout(&three),
        "bits differ across thread counts"
    );
    let value = common::json(&stdout(&one));
    for target in value["targets"].as_array().unwrap() {
        assert_eq!(target["monte_carlo"], Value::Null);
        let bootstrap = &target["bootstrap"];
        assert_eq!(bootstrap["trials"], 2000);
        let (rms, radius) = (
            bootstrap["rms"].as_f64().unwrap(),
            bootstrap["radius_95"].as_f64().unwrap(),
        );
        assert!(radius > rms && rms > 0.0, "{bootstrap}");
        // The FLE comes from the same residuals: the two agree to a factor 2
        // (the residuals are a deterministic wobble, not Gaussian noise).
        let predicted = target["rms"].as_f64().unwrap();
        assert!(
            rms > 0.5 * predicted && rms < 2.0 * predicted,
            "bootstrap {rms} vs predicted {predicted}"
        );
    }
    // Another seed draws other resamples.
    let mut other = args;
    other[10] = "10";
    let reseeded = framereg_on_threads(2, &other);
    assert_success(&reseeded);
    assert_ne!(stdout(&reseeded), stdout(&one));
    // The readable report has the bootstrap columns.
    let readable = framereg(&args[..args.len() - 1]);
    assert_success(&readable);
    assert_mentions(
        &stdout(&readable),
        &["bootstrap rms", "bootstrap radius 95%"],
    );
    // Zero resamples is a usage error.
    let mut zero = args;
    zero[8] = "0";
    let out = framereg(&zero);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert_mentions(&stderr(&out), &["--bootstrap"]);
}

#[test]
fn a_three_point_registration_gets_its_own_prediction_and_it_agrees_with_its_monte_carlo() {
    let scratch = Scratch::new("cli-uncertainty-sampling", "three-point");
    let (pairs, reg) = register(&scratch, "cell", &pairs_csv(6, 0.1), "three-point");
    // p1 itself, the triangle's middle, and a point far above it.
    let targets = scratch.write("t.csv", "x,y,z\n0,0,0\n100,100,0\n100,100,900\n");
    let out = framereg(&[
        "uncertainty",
        "--registration",
        p(&reg),
        "--pairs",
        p(&pairs),
        "--fle",
        "0.5",
        "--targets",
        p(&targets),
        "--monte-carlo",
        "4000",
        "--json",
    ]);
    assert_success(&out);
    // No warning that the prediction is another method's.
    assert!(!stderr(&out).contains("least-squares"), "{}", stderr(&out));
    let value = common::json(&stdout(&out));
    let targets = value["targets"].as_array().unwrap();
    // The method maps p1 exactly: its error there is p1's own, the FLE.
    assert!((targets[0]["rms"].as_f64().unwrap() - 0.5).abs() < 1e-9);
    for target in targets {
        let (predicted, sampled) = (
            target["rms"].as_f64().unwrap(),
            target["monte_carlo"]["rms"].as_f64().unwrap(),
        );
        assert!(
            (sampled / predicted - 1.0).abs() < 0.05,
            "{}: predicted {predicted}, Monte Carlo {sampled}",
            target["point"]
        );
    }
    assert!(targets[2]["rms"].as_f64().unwrap() > 3.0 * targets[1]["rms"].as_f64().unwrap());
    // Least squares over the same six pairs predicts less at the far target
    // (it uses every pair): the three-point prediction is not least squares'.
    let (ls_pairs, ls_reg) = register(&scratch, "ls", &pairs_csv(6, 0.1), "kabsch");
    let least_squares = common::json(&stdout(&framereg(&[
        "uncertainty",
        "--registration",
        p(&ls_reg),
        "--pairs",
        p(&ls_pairs),
        "--fle",
        "0.5",
        "--targets",
        p(&scratch.path("t.csv")),
        "--json",
    ])));
    assert!(
        least_squares["targets"][2]["rms"].as_f64().unwrap() < targets[2]["rms"].as_f64().unwrap()
    );
    let readable = framereg(&[
        "uncertainty",
        "--registration",
        p(&reg),
        "--pairs",
        p(&pairs),
        "--fle",
        "0.5",
        "--targets",
        p(&scratch.path("t.csv")),
    ]);
    assert_success(&readable);
    assert_mentions(&stdout(&readable), &["three-point construction"]);
}
