//! `framereg uncertainty`, `framereg loo`, and the covariance `register -o`
//! writes, run as the real binary.

use std::path::PathBuf;

use serde_json::Value;

mod common;
use common::{Scratch, assert_mentions, assert_success, framereg, p, stderr, stdout};

/// A deterministic wobble in [-1, 1] (no RNG needed in a CLI test).
fn wobble(i: usize, salt: usize) -> f64 {
    (((i * 7919 + salt * 104_729) % 1000) as f64 / 500.0) - 1.0
}

/// Pairs of `Rz(yaw) + t` on a 3-D spread of `n` points, the target measured with
/// up to `noise` error per axis; optional extra columns per row.
fn pairs_csv(
    n: usize,
    yaw_deg: f64,
    t: [f64; 3],
    noise: f64,
    extra: &dyn Fn(usize) -> String,
    header: &str,
) -> String {
    let (s, c) = yaw_deg.to_radians().sin_cos();
    let mut text = format!("src_x,src_y,src_z,dst_x,dst_y,dst_z{header}\n");
    for i in 0..n {
        let p = [
            (i % 4) as f64 * 150.0,
            ((i / 4) % 4) as f64 * 120.0,
            ((i * 5) % 7) as f64 * 40.0,
        ];
        let q = [
            c * p[0] - s * p[1] + t[0] + noise * wobble(i, 1),
            s * p[0] + c * p[1] + t[1] + noise * wobble(i, 2),
            p[2] + t[2] + noise * wobble(i, 3),
        ];
        text.push_str(&format!(
            "{},{},{},{},{},{}{}\n",
            p[0],
            p[1],
            p[2],
            q[0],
            q[1],
            q[2],
            extra(i)
        ));
    }
    text
}

fn no_extra(_: usize) -> String {
    String::new()
}

fn json(output: &std::process::Output) -> Value {
    assert_success(output);
    common::json(&stdout(output))
}

fn register(scratch: &Scratch, name: &str, csv: &str) -> (PathBuf, PathBuf) {
    let pairs = scratch.write(&format!("{name}.csv"), csv);
    let reg = scratch.path(&format!("{name}.json"));
    let out = framereg(&["register", p(&pairs), "-o", p(&reg)]);
    assert_success(&out);
    (pairs, reg)
}

#[test]
fn register_twice_then_average_by_covariance_works_end_to_end() {
    let scratch = Scratch::new("cli-uncertainty", "average");
    let (_, a) = register(
        &scratch,
        "a",
        &pairs_csv(12, 5.0, [1.0, 2.0, 3.0], 0.05, &no_extra, ""),
    );
    let (_, b) = register(
        &scratch,
        "b",
        &pairs_csv(16, 5.0, [1.0, 2.0, 3.0], 0.2, &no_extra, ""),
    );
    let file_a: Value = common::json(&std::fs::read_to_string(&a).unwrap());
    let covariance = file_a["covariance"].as_array().expect("a covariance");
    assert_eq!(covariance.len(), 6);
    // The variances are positive, and the tighter fit's are smaller.
    let file_b: Value = common::json(&std::fs::read_to_string(&b).unwrap());
    for i in 0..6 {
        let (va, vb) = (
            file_a["covariance"][i][i].as_f64().unwrap(),
            file_b["covariance"][i][i].as_f64().unwrap(),
        );
        assert!(va > 0.0 && vb > va, "diagonal {i}: {va} vs {vb}");
    }
    let out = framereg(&["average", p(&a), p(&b), "--method", "covariance", "--json"]);
    let average = json(&out);
    let fused = average["covariance"]
        .as_array()
        .expect("the fused covariance");
    // Information adds: the fused translation variance is below both inputs'.
    let fused_x = fused[3][3].as_f64().unwrap();
    assert!(fused_x < file_a["covariance"][3][3].as_f64().unwrap());
    // And the fused map lies between the inputs, nearer the tighter one (a).
    let tx = average["target_from_source"]["translation"][0]
        .as_f64()
        .unwrap();
    assert!((tx - 1.0).abs() < 0.1, "{tx}");
}

#[test]
fn register_writes_no_covariance_without_redundancy() {
    let scratch = Scratch::new("cli-uncertainty", "three");
    let (_, reg) = register(
        &scratch,
        "three",
        &pairs_csv(3, 5.0, [1.0, 2.0, 3.0], 0.05, &no_extra, ""),
    );
    let file: Value = common::json(&std::fs::read_to_string(&reg).unwrap());
    assert!(file.get("covariance").is_none());
}

#[test]
fn uncertainty_json_has_the_issue_fields_and_agrees_with_its_monte_carlo() {
    let scratch = Scratch::new("cli-uncertainty", "json");
    let (pairs, reg) = register(
        &scratch,
        "cell",
        &pairs_csv(10, 20.0, [500.0, -20.0, 7.0], 0.1, &no_extra, ""),
    );
    let target_file = scratch.write(
        "targets.csv",
        "x,y,z,name\n200,200,100,inside\n1500,0,600,far\n",
    );
    let out = framereg(&[
        "uncertainty",
        "--registration",
        p(&reg),
        "--pairs",
        p(&pairs),
        "--fle",
        "0.5",
        "--targets",
        p(&target_file),
        "--monte-carlo",
        "3000",
        "--seed",
        "4",
        "--json",
    ]);
    let value = json(&out);
    let keys: Vec<&str> = value
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(keys, ["covariance", "covariance_origin", "fle", "targets"]);
    assert_eq!(value["fle"]["from"], "given");
    assert_eq!(value["fle"]["value"], 0.5);
    assert_eq!(value["covariance"].as_array().unwrap().len(), 6);
    assert_eq!(value["covariance_origin"].as_array().unwrap().len(), 3);
    let targets = value["targets"].as_array().unwrap();
    assert_eq!(targets.len(), 2);
    let (near, far) = (&targets[0], &targets[1]);
    let mut target_keys: Vec<&str> = near
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    target_keys.sort_unstable();
    assert_eq!(
        target_keys,
        [
            "bootstrap",
            "covariance",
            "monte_carlo",
            "point",
            "radius_95",
            "rms"
        ]
    );
    // No --bootstrap: its field is there, and null.
    assert_eq!(near["bootstrap"], Value::Null);
    assert_eq!(near["point"], serde_json::json!([200.0, 200.0, 100.0]));
    assert!(far["rms"].as_f64().unwrap() > 2.0 * near["rms"].as_f64().unwrap());
    for target in targets {
        let rms = target["rms"].as_f64().unwrap();
        let radius = target["radius_95"].as_f64().unwrap();
        assert!(radius > rms && radius < 2.5 * rms);
        let mc = &target["monte_carlo"];
        assert_eq!(mc["trials"], 3000);
        let ratio = mc["rms"].as_f64().unwrap() / rms;
        assert!(
            (ratio - 1.0).abs() < 0.05,
            "Monte Carlo rms / predicted = {ratio}"
        );
    }
    // Without --fle the FLE comes from the residuals, and there is no Monte Carlo.
    let out = framereg(&[
        "uncertainty",
        "--registration",
        p(&reg),
        "--pairs",
        p(&pairs),
        "--targets",
        p(&target_file),
        "--json",
    ]);
    let value = json(&out);
    assert_eq!(value["fle"]["from"], "residuals");
    assert!(value["fle"]["value"].as_f64().unwrap() > 0.0);
    assert_eq!(value["targets"][0]["monte_carlo"], Value::Null);
    // The readable report says the same and says FRE does not predict TRE.
    let out = framereg(&[
        "uncertainty",
        "--registration",
        p(&reg),
        "--pairs",
        p(&pairs),
        "--targets",
        p(&target_file),
    ]);
    assert_success(&out);
    assert_mentions(
        &stdout(&out),
        &["FLE", "inside", "far", "does not predict", "systematic"],
    );
}

#[test]
fn covariance_columns_are_read_and_a_bad_one_is_named_by_line() {
    let scratch = Scratch::new("cli-uncertainty", "columns");
    let header = ",src_cxx,src_cxy,src_cxz,src_cyy,src_cyz,src_czz,name";
    let good = |i: usize| format!(",0.04,0.01,0,0.09,0,0.01,st{i}");
    let (pairs, reg) = register_with_columns(
        &scratch,
        "good",
        &pairs_csv(8, 5.0, [1.0, 2.0, 3.0], 0.1, &good, header),
    );
    let targets = scratch.write("t.csv", "x,y,z\n100,100,50\n");
    let out = framereg(&[
        "uncertainty",
        "--registration",
        p(&reg),
        "--pairs",
        p(&pairs),
        "--targets",
        p(&targets),
        "--json",
    ]);
    let value = json(&out);
    assert_eq!(value["fle"]["from"], "covariances");
    assert!((value["fle"]["value"].as_f64().unwrap() - 0.14f64.sqrt()).abs() < 1e-12);
    // Pair 5 (line 7) has a covariance with a negative eigenvalue.
    let bad = |i: usize| {
        if i == 5 {
            format!(",0.04,0.3,0,0.09,0,0.01,st{i}")
        } else {
            good(i)
        }
    };
    let bad_pairs = scratch.write(
        "bad.csv",
        &pairs_csv(8, 5.0, [1.0, 2.0, 3.0], 0.1, &bad, header),
    );
    let out = framereg(&[
        "uncertainty",
        "--registration",
        p(&reg),
        "--pairs",
        p(&bad_pairs),
        "--targets",
        p(&targets),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert_mentions(
        &stderr(&out),
        &["line 7", "pair 5", "positive semi-definite", "src_cxx"],
    );
}

/// `register` reads only the pair columns: the fit comes from the same pairs
/// written without the extra columns.
fn register_with_columns(scratch: &Scratch, name: &str, csv: &str) -> (PathBuf, PathBuf) {
    let pairs = scratch.write(&format!("{name}.csv"), csv);
    let plain: String = csv
        .lines()
        .map(|line| line.split(',').take(6).collect::<Vec<_>>().join(",") + "\n")
        .collect();
    let (_, reg) = register(scratch, &format!("{name}-plain"), &plain);
    (pairs, reg)
}

#[test]
fn loo_flags_a_blunder_by_name_and_line() {
    let scratch = Scratch::new("cli-uncertainty", "loo");
    let header = ",name";
    let named = |i: usize| format!(",station-{i}");
    let mut csv = pairs_csv(12, 5.0, [1.0, 2.0, 3.0], 0.02, &named, header);
    // A blunder of 20x the RMS residual on pair 4 (line 6).
    let mut lines: Vec<String> = csv.lines().map(str::to_string).collect();
    let mut fields: Vec<String> = lines[5].split(',').map(str::to_string).collect();
    fields[3] = (fields[3].parse::<f64>().unwrap() + 0.5).to_string();
    lines[5] = fields.join(",");
    csv = lines.join("\n") + "\n";
    let pairs = scratch.write("blunder.csv", &csv);
    let out = framereg(&["loo", p(&pairs), "--json"]);
    let value = json(&out);
    assert!(value["sigma"].as_f64().unwrap() > 0.0);
    let rows = value["pairs"].as_array().unwrap();
    assert_eq!(rows.len(), 12);
    let mut keys: Vec<&str> = rows[0]
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "flagged",
            "index",
            "line",
            "loo_distance",
            "moved_rotation_deg",
            "moved_translation",
            "name",
            "residual",
            "w"
        ]
    );
    let flagged: Vec<&Value> = rows.iter().filter(|r| r["flagged"] == true).collect();
    assert_eq!(flagged.len(), 1, "{rows:?}");
    assert_eq!(flagged[0]["index"], 4);
    assert_eq!(flagged[0]["line"], 6);
    assert_eq!(flagged[0]["name"], "station-4");
    assert_mentions(&stderr(&out), &["pair 4 \"station-4\" (line 6)", "w-test"]);
    // The clean set: nothing flagged.
    let clean = scratch.write(
        "clean.csv",
        &pairs_csv(12, 5.0, [1.0, 2.0, 3.0], 0.02, &named, header),
    );
    let value = json(&framereg(&["loo", p(&clean), "--json"]));
    assert!(
        value["pairs"]
            .as_array()
            .unwrap()
            .iter()
            .all(|r| r["flagged"] == false)
    );
    // Bad alpha: a usage error.
    let out = framereg(&["loo", p(&clean), "--alpha", "2"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn loo_on_a_small_set_says_it_cannot_flag_without_an_a_priori_sigma() {
    let scratch = Scratch::new("cli-uncertainty", "loo-small");
    // Six pairs, a blunder of 0.5 on pair 2 (line 4), noise of 0.02.
    let mut lines: Vec<String> = pairs_csv(6, 5.0, [1.0, 2.0, 3.0], 0.02, &no_extra, "")
        .lines()
        .map(str::to_string)
        .collect();
    let mut fields: Vec<String> = lines[3].split(',').map(str::to_string).collect();
    fields[4] = (fields[4].parse::<f64>().unwrap() + 0.5).to_string();
    lines[3] = fields.join(",");
    let pairs = scratch.write("small.csv", &(lines.join("\n") + "\n"));
    let out = framereg(&["loo", p(&pairs), "--json"]);
    let value = json(&out);
    assert!(
        value["pairs"]
            .as_array()
            .unwrap()
            .iter()
            .all(|r| r["flagged"] == false)
    );
    assert_mentions(&stderr(&out), &["cannot flag", "--sigma"]);
    // With the a-priori sigma (the noise's per-axis size) the blunder is named.
    let out = framereg(&["loo", p(&pairs), "--sigma", "0.012", "--json"]);
    let value = json(&out);
    assert_eq!(value["sigma"], 0.012);
    let flagged: Vec<u64> = value["pairs"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["flagged"] == true)
        .map(|r| r["index"].as_u64().unwrap())
        .collect();
    assert_eq!(flagged, [2]);
    assert!(!stderr(&out).contains("cannot flag"));
}

#[test]
fn advise_chooses_a_layout_that_beats_the_paper_s_triangles_and_writes_its_map() {
    let scratch = Scratch::new("cli-uncertainty", "advise");
    let mut candidates = String::from("x,y,z,name\n");
    for i in 0..6 {
        for j in 0..6 {
            candidates.push_str(&format!("{},{},0,seat-{i}-{j}\n", 150 * i, -375 + 150 * j));
        }
    }
    let mut region = String::from("x,y,z\n");
    for i in 0..4 {
        for j in 0..4 {
            region.push_str(&format!(
                "{},{},{}\n",
                300 + 150 * i,
                -225 + 150 * j,
                100 + 100 * (i % 2)
            ));
        }
    }
    let candidates = scratch.write("candidates.csv", &candidates);
    let region = scratch.write("region.csv", &region);
    let (csv, svg) = (scratch.path("map.csv"), scratch.path("map.svg"));
    let out = framereg(&[
        "advise",
        "--candidates",
        p(&candidates),
        "--region",
        p(&region),
        "--k",
        "3",
        "--fle",
        "0.5",
        "--map-csv",
        p(&csv),
        "--map-svg",
        p(&svg),
        "--json",
    ]);
    let value = json(&out);
    assert_eq!(value["search"], "exhaustive");
    assert_eq!(value["layouts_scored"], 7140);
    let chosen = value["chosen"].as_array().unwrap();
    assert_eq!(chosen.len(), 3);
    assert!(chosen[0]["name"].as_str().unwrap().starts_with("seat-"));
    let worst = value["chosen_error"]["worst"].as_f64().unwrap();
    let naive = value["naive"].as_array().unwrap();
    assert_eq!(naive.len(), 2);
    let (short, long) = (
        naive[0]["worst"].as_f64().unwrap(),
        naive[1]["worst"].as_f64().unwrap(),
    );
    assert!(worst < long && long < short, "{worst} {long} {short}");
    let map = std::fs::read_to_string(&csv).unwrap();
    assert!(map.starts_with("x,y,z,rms\n"));
    assert_eq!(map.lines().count(), 1 + 40 * 40 * 5);
    let picture = std::fs::read_to_string(&svg).unwrap();
    assert!(picture.starts_with("<svg") && picture.contains("predicted RMS error"));
    // A bad k is a usage error.
    let out = framereg(&[
        "advise",
        "--candidates",
        p(&candidates),
        "--region",
        p(&region),
        "--k",
        "2",
        "--fle",
        "0.5",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn verification_points_are_reported_beside_the_prediction() {
    let scratch = Scratch::new("cli-uncertainty", "verify");
    let (pairs, reg) = register(
        &scratch,
        "cell",
        &pairs_csv(10, 20.0, [500.0, -20.0, 7.0], 0.1, &no_extra, ""),
    );
    let targets = scratch.write("t.csv", "x,y,z\n200,200,100\n");
    // Verification points of the same cell, and of a cell 2 units off (systematic).
    let good = scratch.write(
        "good.csv",
        &pairs_csv(6, 20.0, [500.0, -20.0, 7.0], 0.1, &no_extra, ""),
    );
    let off = scratch.write(
        "off.csv",
        &pairs_csv(6, 20.0, [502.0, -20.0, 7.0], 0.1, &no_extra, ""),
    );
    let run = |verify: &std::path::Path, json: bool| {
        let mut args = vec![
            "uncertainty",
            "--registration",
            p(&reg),
            "--pairs",
            p(&pairs),
            "--targets",
            p(&targets),
            "--verify",
            p(verify),
        ];
        if json {
            args.push("--json");
        }
        framereg(&args)
    };
    let value = json(&run(&good, true));
    let verification = &value["verification"];
    assert_eq!(verification["points"].as_array().unwrap().len(), 6);
    assert_eq!(verification["points"][0]["line"], 2);
    let (measured, predicted) = (
        verification["measured_rms"].as_f64().unwrap(),
        verification["predicted_rms"].as_f64().unwrap(),
    );
    assert!(measured < 2.0 * predicted, "{measured} vs {predicted}");
    let value = json(&run(&off, true));
    assert!(value["verification"]["measured_rms"].as_f64().unwrap() > 1.5);
    // The measured error field (a Gaussian process on the verification errors)
    // at the target: the cell's 2-unit shift, beside a predicted error of a
    // fraction of that.
    assert_eq!(value["verification"]["measured_field_model"], "gp");
    let target = &value["targets"][0];
    let field = &target["measured_field"];
    let norm = field["norm"].as_f64().unwrap();
    assert!((norm - 2.0).abs() < 0.3, "measured field {field}");
    assert!(
        (field["error"][0].as_f64().unwrap() - 2.0).abs() < 0.3,
        "{field}"
    );
    assert!(field["sigma"].as_f64().unwrap() >= 0.0);
    assert!(norm > 4.0 * target["rms"].as_f64().unwrap(), "{target}");
    // The same cell's verification points measure a small field.
    let good_value = json(&run(&good, true));
    let good_norm = good_value["targets"][0]["measured_field"]["norm"]
        .as_f64()
        .unwrap();
    assert!(good_norm < 0.5, "{good_norm}");
    let out = run(&off, false);
    assert_success(&out);
    assert_mentions(
        &stdout(&out),
        &[
            "verification points (6)",
            "mostly systematic",
            "measured field",
            "uncorrelated",
        ],
    );
    // Without --verify the JSON has no verification field (the issue's fields only).
    let out = framereg(&[
        "uncertainty",
        "--registration",
        p(&reg),
        "--pairs",
        p(&pairs),
        "--targets",
        p(&targets),
        "--json",
    ]);
    let value = json(&out);
    assert!(value.get("verification").is_none());
    assert!(value["targets"][0].get("measured_field").is_none());
}
