//! Pairs as the user names them: the optional `name` column, columns in any
//! order, rejected pairs listed by name and line at every size, evo's residual
//! statistics, and the bounds of the streaming reader (`--max-pairs`, binary
//! input).

mod common;

use common::pairs::{exact_pairs, truth};
use common::{Scratch, assert_mentions, assert_success, f64_at, framereg, json, p, stderr, stdout};
use framereg::core::{Point3, PointPair};

/// A pair file with a `name` column first and the coordinates in another order.
fn named_csv(pairs: &[PointPair], names: &[String]) -> String {
    let mut text = String::from("name,dst_x,dst_y,dst_z,src_x,src_y,src_z\n");
    for (pair, name) in pairs.iter().zip(names) {
        text.push_str(&format!(
            "{name},{},{},{},{},{},{}\n",
            pair.target.x,
            pair.target.y,
            pair.target.z,
            pair.source.x,
            pair.source.y,
            pair.source.z
        ));
    }
    text
}

/// `n` well-spread pairs under the shared truth, every `outlier_every`-th target
/// moved by 300 mm (none when 0), named `station_k`.
fn stations(n: usize, outlier_every: usize) -> (Vec<PointPair>, Vec<String>) {
    let pairs = (0..n)
        .map(|k| {
            let t = k as f64;
            let source = Point3::new(
                12.0 * t,
                150.0 * (t * 0.7).sin(),
                120.0 * (t * 1.3).cos() + 3.0 * t,
            );
            let mut target = truth() * source;
            if outlier_every > 0 && k % outlier_every == outlier_every - 1 {
                target.x += 300.0;
            }
            PointPair::new(source, target)
        })
        .collect();
    let names = (0..n).map(|k| format!("station_{k}")).collect();
    (pairs, names)
}

#[test]
fn a_mis_measured_pair_is_named_by_its_name_and_line() {
    let scratch = Scratch::new("names", "blunder");
    let mut pairs = exact_pairs();
    pairs[2].target.x += 40.0;
    let names: Vec<String> = ["seat_a", "seat_b", "seat_c", "seat_d", "seat_e"]
        .map(String::from)
        .to_vec();
    let input = scratch.write(
        "pairs.csv",
        &format!("# comment\n{}", named_csv(&pairs, &names)),
    );
    let output = framereg(&["register", p(&input), "--json"]);
    assert_success(&output);
    assert_mentions(
        &stderr(&output),
        &["pair 2 \"seat_c\" (line 5) is likely mis-measured"],
    );
    let value = json(&stdout(&output));
    assert_eq!(value["names"][2], "seat_c");
    // The residual table shows the names too.
    let report = stdout(&framereg(&["register", p(&input)]));
    assert_mentions(&report, &["pair  name", "seat_c"]);
}

#[test]
fn rejected_pairs_are_listed_by_name_and_line_at_every_size() {
    let scratch = Scratch::new("names", "rejected");
    for (n, expect_more) in [(12, false), (60, false), (150, true)] {
        let (pairs, names) = stations(n, 6);
        let input = scratch.write(&format!("p{n}.csv"), &named_csv(&pairs, &names));
        let output = framereg(&[
            "register",
            p(&input),
            "--method",
            "ransac",
            "-p",
            "threshold=5",
        ]);
        assert_success(&output);
        let report = stdout(&output);
        let rejected = n / 6;
        assert_mentions(
            &report,
            &[
                &format!("rejected: {rejected} pairs of {n}: pair 5 \"station_5\" (line 7), "),
                "pair 11 \"station_11\" (line 13)",
            ],
        );
        assert_eq!(
            report.contains("more (the JSON's inliers mask"),
            expect_more,
            "{report}"
        );
        let value = json(&stdout(&framereg(&[
            "register",
            p(&input),
            "--method",
            "ransac",
            "-p",
            "threshold=5",
            "--json",
        ])));
        let mask = value["inliers"].as_array().unwrap();
        assert_eq!(mask.len(), n);
        for (k, inlier) in mask.iter().enumerate() {
            assert_eq!(inlier.as_bool().unwrap(), k % 6 != 5, "pair {k}");
        }
    }
}

#[test]
fn residual_statistics_are_evos_over_the_fitted_pairs() {
    let scratch = Scratch::new("names", "stats");
    // Noise-free pairs with one moved: kabsch spreads it over every pair.
    let mut pairs = exact_pairs();
    pairs[1].target.y += 2.0;
    let names: Vec<String> = (0..pairs.len()).map(|k| format!("s{k}")).collect();
    let input = scratch.write("pairs.csv", &named_csv(&pairs, &names));
    let value = json(&stdout(&framereg(&["register", p(&input), "--json"])));
    let residuals: Vec<f64> = value["residuals"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_f64().unwrap())
        .collect();
    // evo: NumPy's mean, median (middle of the sorted five), population std.
    let n = residuals.len() as f64;
    let mean = residuals.iter().sum::<f64>() / n;
    let mut sorted = residuals.clone();
    sorted.sort_by(f64::total_cmp);
    let std = (residuals.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / n).sqrt();
    let rms = (residuals.iter().map(|r| r * r).sum::<f64>() / n).sqrt();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
    assert!(close(f64_at(&value, "/residual_stats/mean"), mean));
    assert!(close(f64_at(&value, "/residual_stats/median"), sorted[2]));
    assert!(close(f64_at(&value, "/residual_stats/std"), std));
    assert!(close(f64_at(&value, "/residual_stats/rms"), rms));
    assert!(close(
        f64_at(&value, "/residual_stats/rms"),
        f64_at(&value, "/rms")
    ));
    assert_eq!(f64_at(&value, "/residual_stats/min"), sorted[0]);
    assert_eq!(f64_at(&value, "/residual_stats/max"), sorted[4]);
    let report = stdout(&framereg(&["register", p(&input)]));
    assert_mentions(
        &report,
        &[
            "residual statistics (input units; over the 5 fitted pairs",
            "  median  ",
        ],
    );

    // A robust fit: over its inliers only (an even count: mean of the middles).
    let (pairs, names) = stations(12, 6);
    let input = scratch.write("robust.csv", &named_csv(&pairs, &names));
    let value = json(&stdout(&framereg(&[
        "register",
        p(&input),
        "--method",
        "ransac",
        "-p",
        "threshold=5",
        "--json",
    ])));
    let mut fitted: Vec<f64> = value["residuals"]
        .as_array()
        .unwrap()
        .iter()
        .zip(value["inliers"].as_array().unwrap())
        .filter(|(_, inlier)| inlier.as_bool().unwrap())
        .map(|(r, _)| r.as_f64().unwrap())
        .collect();
    assert_eq!(fitted.len(), 10);
    fitted.sort_by(f64::total_cmp);
    assert_eq!(
        f64_at(&value, "/residual_stats/median"),
        (fitted[4] + fitted[5]) / 2.0
    );
    assert_eq!(f64_at(&value, "/residual_stats/max"), fitted[9]);
}

#[test]
fn a_header_of_numbers_names_the_columns_a_pair_file_needs() {
    let scratch = Scratch::new("names", "header");
    let input = scratch.write("pairs.csv", "1,2,3,4,5,6\n7,8,9,10,11,12\n");
    let output = framereg(&["register", p(&input)]);
    assert_eq!(output.status.code(), Some(1));
    assert_mentions(
        &stderr(&output),
        &[
            "pairs.csv, line 1: the first line holds numbers",
            "src_x,src_y,src_z,dst_x,dst_y,dst_z and optionally weight and name",
        ],
    );
}

#[test]
fn the_reader_stops_at_max_pairs_and_refuses_binary_input() {
    let scratch = Scratch::new("names", "bounds");
    let (pairs, names) = stations(30, 0);
    let input = scratch.write("pairs.csv", &named_csv(&pairs, &names));
    let output = framereg(&["register", p(&input), "--max-pairs", "10"]);
    assert_eq!(output.status.code(), Some(1));
    assert_mentions(
        &stderr(&output),
        &[
            "pairs.csv, line 12: more than 10 pairs",
            "raise --max-pairs",
        ],
    );
    assert_success(&framereg(&["register", p(&input), "--max-pairs", "30"]));
    if std::path::Path::new("/dev/zero").exists() {
        let output = framereg(&["register", "/dev/zero"]);
        assert_eq!(output.status.code(), Some(1));
        assert_mentions(
            &stderr(&output),
            &["/dev/zero, line 1: the line is longer than"],
        );
    }
}

#[test]
fn pairs_switched_off_by_weight_are_listed_as_left_out() {
    let scratch = Scratch::new("names", "weight0");
    let mut text = String::from("name,src_x,src_y,src_z,dst_x,dst_y,dst_z,weight\n");
    for (k, pair) in exact_pairs().iter().enumerate() {
        let (s, t) = (pair.source, pair.target);
        text.push_str(&format!(
            "seat_{k},{},{},{},{},{},{},1\n",
            s.x, s.y, s.z, t.x, t.y, t.z
        ));
    }
    text.push_str("junk,1,2,3,4,5,6,0\n");
    let input = scratch.write("pairs.csv", &text);
    let output = framereg(&["register", p(&input)]);
    assert_success(&output);
    assert_mentions(
        &stdout(&output),
        &["left out (weight 0): 1 pair of 6: pair 5 \"junk\" (line 7)"],
    );
    assert!(
        !stdout(&output).contains("rejected:"),
        "{}",
        stdout(&output)
    );
}
