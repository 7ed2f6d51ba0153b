//! The evidence of the maximum-clique method at the rates of its issue, in full:
//! 1 000 pairs in a 1 m cube (millimetres), 0.1 mm Gaussian noise per axis,
//! uniform gross outliers at 50, 90, 95, 98 and 99 %, five seeded sets each
//! (`framereg_bench::scenario::Contaminated::shuffled`, seeds `1000·s + rate
//! index`). For each rate, the worst over the seeds of the rotation (rad) and
//! translation (mm, at the cube's centre) distance from Kabsch on the true
//! inliers, how many sets had their inlier set recovered exactly, the derived
//! noise bound, the largest clique disjoint from the one kept (the outliers'
//! chance cliques), and the time of one `estimate` (release, one call, median
//! of the seeds); each for the default search (`sampled`: a random subgraph
//! first, "sampled" counting the sets it decided, the others going to the full
//! graph) and for `search=full`.
//!
//! The default test (`tests/robust_clique.rs`) runs a smaller version in debug.
//!
//! Run: `cargo run --release -p framereg-estimators --example clique_outliers`.

use std::time::Instant;

use framereg_bench::scenario::{CUBE_SIDE, Contaminated};
use framereg_core::{Estimator, Isometry3, Point3, PointPair, Problem};
use framereg_estimators::Kabsch;
use framereg_estimators::robust::prune::CliqueSearch;
use framereg_estimators::robust::{Clique, CliqueParams};

const PAIRS: usize = 1000;
const RATES: [f64; 5] = [0.5, 0.9, 0.95, 0.98, 0.99];
const SEEDS: u64 = 5;

fn distance(a: &Isometry3, b: &Isometry3) -> (f64, f64) {
    let centre = Point3::new(CUBE_SIDE / 2.0, CUBE_SIDE / 2.0, CUBE_SIDE / 2.0);
    (
        a.rotation.angle_to(&b.rotation),
        (a * centre - b * centre).norm(),
    )
}

fn main() {
    println!(
        "| outliers | search | worst rotation (rad) | worst translation (mm) | exact inlier sets | derived bound (mm) | clique proven maximum | sampled | largest disjoint clique | median time (ms) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let full = Clique::new(CliqueParams::default().with_search(CliqueSearch::Full)).unwrap();
    for (column, &rate) in RATES.iter().enumerate() {
        for (search, method) in [("sampled", &Clique::default()), ("full", &full)] {
            row(column, rate, search, method);
        }
    }
}

fn row(column: usize, rate: f64, search: &str, method: &Clique) {
    {
        let (mut rotation, mut translation) = (0.0f64, 0.0f64);
        let mut exact = 0;
        let mut proven = 0;
        let mut sampled = 0;
        let mut runner_up = 0.0f64;
        let mut bounds = Vec::new();
        let mut times = Vec::new();
        for seed in 0..SEEDS {
            let set = Contaminated::shuffled(PAIRS, rate, 1000 * seed + column as u64);
            let chosen: Vec<PointPair> = set.inlier_pairs();
            let oracle = Kabsch::new().estimate(&Problem::new(&chosen)).unwrap();
            let start = Instant::now();
            let registration = method.estimate(&set.problem()).expect("clique");
            times.push(start.elapsed().as_secs_f64() * 1e3);
            let (r, t) = distance(&registration.target_from_source, &oracle.target_from_source);
            rotation = rotation.max(r);
            translation = translation.max(t);
            exact += u32::from(registration.inliers.as_deref() == Some(set.inliers.as_slice()));
            let extra = &registration.report.iteration().unwrap().extra;
            bounds.push(extra["clique_noise_bound"]);
            proven += u32::from(extra["clique_proven_maximum"] == 1.0);
            sampled += u32::from(extra["clique_sample_size"] > 0.0);
            runner_up = runner_up.max(extra["clique_runner_up"]);
        }
        times.sort_by(f64::total_cmp);
        bounds.sort_by(f64::total_cmp);
        println!(
            "| {:.0} % | {search} | {rotation:.1e} | {translation:.1e} | {exact}/{SEEDS} | {:.3}–{:.3} | {proven}/{SEEDS} | {sampled}/{SEEDS} | {runner_up} | {:.2} |",
            rate * 100.0,
            bounds[0],
            bounds[bounds.len() - 1],
            times[times.len() / 2]
        );
    }
}
