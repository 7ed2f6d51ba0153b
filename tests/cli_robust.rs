//! The robust methods through the command line: `framereg register --method NAME
//! --param KEY=VALUE --json` for each of them, the inlier mask in the JSON, the
//! parameter listing of `framereg methods`, and usage errors for bad parameters.

use framereg::core::{Isometry3, Point3, Vector3};
use serde_json::Value;

mod common;
use common::{Scratch, assert_mentions, assert_success, framereg, json, p, stderr, stdout};

/// Thirty seats in millimetres with sub-millimetre errors, and three gross ones
/// (pairs 4, 11 and 23: a mis-docked seat, a typo, a lost target).
const OUTLIERS: [usize; 3] = [4, 11, 23];

fn pairs_csv() -> String {
    let world_from_robot = Isometry3::new(
        Vector3::new(650.0, -300.0, 15.0),
        Vector3::new(0.0, 0.0, 0.6),
    );
    let mut csv = String::from(
        "# robot (src) and world (dst) seat positions, mm\nsrc_x,src_y,src_z,dst_x,dst_y,dst_z\n",
    );
    for i in 0..30 {
        let f = i as f64;
        let p = Point3::new(400.0 * (0.7 * f).sin(), 300.0 * (1.3 * f).cos(), 12.0 * f);
        let mut q = world_from_robot * p
            + Vector3::new((3.7 * f).sin(), (5.1 * f).cos(), (2.9 * f).sin()) * 0.05;
        if OUTLIERS.contains(&i) {
            q += Vector3::new(40.0 + f, -25.0, 60.0 - f);
        }
        csv.push_str(&format!(
            "{},{},{},{},{},{}\n",
            p.x, p.y, p.z, q.x, q.y, q.z
        ));
    }
    csv
}

fn run_json(args: &[&str]) -> Value {
    let output = framereg(args);
    assert_success(&output);
    json(&stdout(&output))
}

fn mask(json: &Value) -> Vec<bool> {
    json["inliers"]
        .as_array()
        .expect("inliers is a list")
        .iter()
        .map(|v| v.as_bool().unwrap())
        .collect()
}

#[test]
fn ransac_with_parameters_reports_the_mask() {
    let scratch = Scratch::new("cli-robust", "ransac");
    let file = scratch.write("pairs.csv", &pairs_csv());
    let file = p(&file);
    let json = run_json(&[
        "register",
        file,
        "--method",
        "ransac",
        "--param",
        "threshold=1.0",
        "--param",
        "confidence=0.999",
        "--json",
    ]);
    assert_eq!(json["method"], "ransac");
    let inliers = mask(&json);
    assert_eq!(inliers.len(), 30);
    for (i, &inlier) in inliers.iter().enumerate() {
        assert_eq!(inlier, !OUTLIERS.contains(&i), "pair {i}");
    }
    // RANSAC's final weights: the inliers' (here 1), 0 for the rest.
    let weights = json["weights"].as_array().expect("weights");
    for (i, weight) in weights.iter().enumerate() {
        let expected = if OUTLIERS.contains(&i) { 0.0 } else { 1.0 };
        assert_eq!(weight.as_f64(), Some(expected), "pair {i}");
    }
    assert!(json["rms"].as_f64().unwrap() < 0.2);
    assert!(json["diagnostics"]["extra"]["hypotheses"].as_f64().unwrap() >= 1.0);
    // The spelling of the parameters, with underscores, works too.
    let json = run_json(&[
        "register",
        file,
        "--method",
        "ransac",
        "--param",
        "max_iterations=500",
        "--param",
        "seed=3",
        "--param",
        "known_inliers=0,1",
        "--json",
    ]);
    assert_eq!(mask(&json).iter().filter(|&&inlier| !inlier).count(), 3);
}

#[test]
fn every_robust_method_runs_from_the_command_line() {
    let scratch = Scratch::new("cli-robust", "methods");
    let file = scratch.write("pairs.csv", &pairs_csv());
    let file = p(&file);
    let runs: [(&str, &[&str]); 8] = [
        ("gnc", &["noise_bound=1.0", "surrogate=tls"]),
        ("gnc", &["noise_bound=1.0", "surrogate=gm"]),
        ("irls", &["kernel=cauchy"]),
        ("irls", &["kernel=huber", "scale=0.05"]),
        ("irls", &["kernel=tukey"]),
        ("irls", &["kernel=gm", "scale=mad"]),
        ("minimax", &["max_iterations=40"]),
        ("l1", &["max_iterations=40"]),
    ];
    for (method, params) in runs {
        let mut args = vec!["register", file, "--method", method, "--json"];
        for param in params {
            args.push("--param");
            args.push(param);
        }
        let json = run_json(&args);
        assert_eq!(json["method"], method);
        let inliers = mask(&json);
        assert_eq!(inliers.len(), 30, "{method} {params:?}");
        // The final weights, one a pair in input order, finite and non-negative;
        // for the reweighting methods also at most 1, every outlier below every
        // inlier, and the inlier mask exact (minimax and l1 report their own
        // support weights).
        let weights: Vec<f64> = json["weights"]
            .as_array()
            .unwrap_or_else(|| panic!("{method}: weights"))
            .iter()
            .map(|w| w.as_f64().unwrap())
            .collect();
        assert_eq!(weights.len(), 30, "{method} {params:?}");
        assert!(
            weights.iter().all(|w| w.is_finite() && *w >= 0.0),
            "{method}"
        );
        if method == "gnc" || method == "irls" {
            assert!(weights.iter().all(|w| *w <= 1.0), "{method} {params:?}");
            let outlier_weight = OUTLIERS.iter().map(|&i| weights[i]).fold(0.0, f64::max);
            let inlier_weight = (0..30)
                .filter(|i| !OUTLIERS.contains(i))
                .map(|i| weights[i])
                .fold(f64::INFINITY, f64::min);
            assert!(
                outlier_weight < inlier_weight,
                "{method} {params:?}: an outlier weighs {outlier_weight}, an inlier {inlier_weight}"
            );
            for (i, &inlier) in inliers.iter().enumerate() {
                assert_eq!(
                    inlier,
                    !OUTLIERS.contains(&i),
                    "{method} {params:?}: pair {i}"
                );
            }
        }
    }
}

#[test]
fn methods_lists_every_parameter_with_unit_and_default() {
    let output = framereg(&["methods", "--json"]);
    assert!(output.status.success());
    let methods: Value = serde_json::from_slice(&output.stdout).unwrap();
    let find = |name: &str| {
        methods
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["name"] == name)
            .unwrap_or_else(|| panic!("{name}"))
            .clone()
    };
    let param = |method: &Value, name: &str| {
        method["params"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["name"] == name)
            .unwrap_or_else(|| panic!("{name}"))
            .clone()
    };
    let ransac = find("ransac");
    assert_eq!(param(&ransac, "threshold")["unit"], "length");
    // Issue 16: the threshold and the noise bound come from the data by default.
    assert_eq!(param(&ransac, "threshold")["default"], "auto");
    assert_eq!(param(&ransac, "confidence")["default"], "0.999");
    assert_eq!(param(&ransac, "max-iterations")["default"], "10000");
    assert_eq!(param(&ransac, "seed")["default"], "problem");
    let gnc = find("gnc");
    assert_eq!(param(&gnc, "noise-bound")["unit"], "length");
    assert_eq!(param(&gnc, "noise-bound")["default"], "auto");
    assert_eq!(param(&gnc, "surrogate")["default"], "tls");
    let irls = find("irls");
    assert_eq!(param(&irls, "kernel")["default"], "cauchy");
    assert_eq!(param(&irls, "scale")["default"], "mad");
    for name in ["minimax", "l1"] {
        assert_eq!(param(&find(name), "max-iterations")["default"], "50");
    }
    assert_mentions(
        &stdout(&framereg(&["methods"])),
        &["--param threshold=VALUE [length] (default auto)"],
    );
}

#[test]
fn bad_parameters_and_failures_exit_non_zero() {
    let scratch = Scratch::new("cli-robust", "errors");
    let file = scratch.write("pairs.csv", &pairs_csv());
    let file = p(&file);
    for args in [
        [
            "register",
            file,
            "--method",
            "ransac",
            "--param",
            "threshold=-1",
        ],
        [
            "register",
            file,
            "--method",
            "ransac",
            "--param",
            "confidence=1.5",
        ],
        ["register", file, "--method", "irls", "--param", "kernel=l2"],
        [
            "register",
            file,
            "--method",
            "gnc",
            "--param",
            "surrogate=huber",
        ],
    ] {
        let output = framereg(&args);
        assert!(!output.status.success(), "{args:?}");
        let name = args[5].split('=').next().unwrap();
        assert_mentions(&stderr(&output), &[name]);
        assert!(output.stdout.is_empty());
    }
    // Too few hypotheses for the confidence: a not-converged error, not a result.
    let output = framereg(&[
        "register",
        file,
        "--method",
        "ransac",
        "--param",
        "max_iterations=1",
        "--param",
        "exhaustive-limit=0",
    ]);
    assert!(!output.status.success());
    assert_mentions(&stderr(&output), &["did not converge"]);
}
