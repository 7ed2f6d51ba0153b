//! Benchmarks of the robust estimators, each group measuring what the robust
//! issue names against its baseline in the same group:
//!
//! - `ransac/1000-pairs`: `Ransac` (threshold 1 mm given, confidence 0.999) on
//!   1 000 pairs in a 1 m cube with 0.1 mm noise and 50 % gross outliers, against
//!   one `Kabsch` solve of the same 1 000 pairs (target: under 0.5 ms and under
//!   150× Kabsch);
//! - `ransac/parallelism`: sequential against parallel hypothesis evaluation at
//!   1 000, 4 000 and 10 000 pairs (where `Parallelism::Auto` switches);
//! - `ransac/per-hypothesis`: 1 024 hypotheses on clean data (confidence 1, no
//!   local optimisation: every sample passes the checks and is scored in full),
//!   against one minimal solve plus one MSAC scoring pass (target: within 2× of
//!   it per hypothesis);
//! - `reweighting/1000-pairs`: `Gnc` (TLS and GM, noise bound 1 mm given, 50 %
//!   outliers) and `Irls`
//!   (Cauchy and Geman–McClure, 30 %) against one weighted `Kabsch` solve
//!   (target: under 20 of them), both as `Kabsch::estimate` (with the pre-fit
//!   checks, which on these contaminated data include the search for the likely
//!   mis-measured pair) and as the kernel `kernels::kabsch` alone;
//! - `minimax/32-pairs`: `Minimax` and `L1` on 32 pairs, 10 % outliers (target:
//!   minimax under 20 ms).
//!
//! After the groups each measurement is timed once more against its baseline in
//! one interleaved loop (the fastest of many rounds of each) and the ratios printed
//! (`ratio ...` lines), so that each ratio comes from one run on one machine and a
//! busy machine slows both sides alike.
//!
//! Run: `cargo bench --bench robust` (about two minutes); one group:
//! `cargo bench --bench robust -- ransac/`.

use std::hint::black_box;
use std::time::Duration;

use criterion::Criterion;
use framereg_bench::ratio_timer::RatioTimer;
use framereg_bench::scenario::Contaminated;
use framereg_core::{Estimator, PointPair, Problem};
use framereg_estimators::Kabsch;
use framereg_estimators::kernels;
use framereg_estimators::parallel::Parallelism;
use framereg_estimators::robust::scoring::msac_score;
use framereg_estimators::robust::{
    Gnc, GncParams, Irls, IrlsParams, Kernel, L1, Minimax, Ransac, RansacParams, Surrogate,
};

/// `count` pairs in a 1 000 mm cube, 0.1 mm Gaussian noise on the target, the
/// first fraction `outliers` of them replaced by the image of a uniform point of
/// the cube ([`Contaminated::leading`]).
fn contaminated(count: usize, outliers: f64, seed: u64) -> Vec<PointPair> {
    Contaminated::leading(count, outliers, seed).pairs
}

fn ransac_groups(c: &mut Criterion) {
    let pairs = contaminated(1000, 0.5, 1);
    let problem = Problem::new(&pairs);
    // The threshold given, as when these targets were set (the default takes it
    // from the data first: `robust::scale`).
    let ransac = Ransac::new(RansacParams::default().with_threshold(1.0)).unwrap();
    let kabsch = Kabsch::new();
    let mut group = c.benchmark_group("ransac/1000-pairs");
    group.bench_function("ransac-50pct-outliers", |b| {
        b.iter(|| ransac.estimate(black_box(&problem)).unwrap())
    });
    group.bench_function("kabsch", |b| {
        b.iter(|| kabsch.estimate(black_box(&problem)).unwrap())
    });
    group.finish();

    // The crossover of `Parallelism::Auto` (`ransac::PARALLEL_PAIRS`).
    let mut group = c.benchmark_group("ransac/parallelism");
    for count in [1000, 4000, 10_000] {
        let pairs = contaminated(count, 0.5, 6);
        let problem = Problem::new(&pairs);
        for parallelism in [Parallelism::Sequential, Parallelism::Parallel] {
            let ransac = Ransac::new(
                RansacParams::default()
                    .with_threshold(1.0)
                    .with_parallelism(parallelism),
            )
            .unwrap();
            group.bench_function(
                format!("{count}-pairs-{parallelism:?}").to_lowercase(),
                |b| b.iter(|| ransac.estimate(black_box(&problem)).unwrap()),
            );
        }
    }
    group.finish();

    let clean = contaminated(1000, 0.0, 2);
    let clean_problem = Problem::new(&clean);
    let every_hypothesis = Ransac::new(
        RansacParams::default()
            .with_threshold(1.0)
            .with_confidence(1.0)
            .with_max_iterations(1024)
            .with_local_iterations(0),
    )
    .unwrap();
    let mut group = c.benchmark_group("ransac/per-hypothesis");
    group.bench_function("ransac-1024-hypotheses", |b| {
        b.iter(|| {
            every_hypothesis
                .estimate(black_box(&clean_problem))
                .unwrap()
        })
    });
    group.bench_function("minimal-solve-plus-score", |b| {
        b.iter(|| minimal_solve_plus_score(black_box(&clean)))
    });
    group.finish();
}

/// One minimal Kabsch solve on three pairs and one MSAC pass over all of them.
fn minimal_solve_plus_score(pairs: &[PointPair]) -> f64 {
    let fit = kernels::kabsch(&[pairs[10], pairs[500], pairs[900]], None);
    msac_score(&fit.target_from_source, pairs, 1.0).cost
}

fn reweighting_groups(c: &mut Criterion) {
    let half = contaminated(1000, 0.5, 3);
    let third = contaminated(1000, 0.3, 4);
    let weights = vec![1.0; 1000];
    let mut group = c.benchmark_group("reweighting/1000-pairs");
    let gnc_tls = Gnc::new(GncParams::default().with_noise_bound(1.0)).unwrap();
    let gnc_gm = Gnc::new(
        GncParams::default()
            .with_noise_bound(1.0)
            .with_surrogate(Surrogate::Gm),
    )
    .unwrap();
    let cauchy = Irls::default();
    let gm = Irls::new(IrlsParams::default().with_kernel(Kernel::GemanMcClure)).unwrap();
    group.bench_function("gnc-tls-50pct", |b| {
        b.iter(|| gnc_tls.estimate(black_box(&Problem::new(&half))).unwrap())
    });
    group.bench_function("gnc-gm-50pct", |b| {
        b.iter(|| gnc_gm.estimate(black_box(&Problem::new(&half))).unwrap())
    });
    group.bench_function("irls-cauchy-30pct", |b| {
        b.iter(|| cauchy.estimate(black_box(&Problem::new(&third))).unwrap())
    });
    group.bench_function("irls-gm-30pct", |b| {
        b.iter(|| gm.estimate(black_box(&Problem::new(&third))).unwrap())
    });
    group.bench_function("kabsch-weighted", |b| {
        b.iter(|| {
            Kabsch::new()
                .estimate(black_box(&Problem::new(&half).with_weights(&weights)))
                .unwrap()
        })
    });
    // The id keeps its old name (`kabsch_into` before the kernels returned by
    // value), so that BENCHMARKS.md's history compares.
    group.bench_function("kabsch-into-weighted", |b| {
        b.iter(|| black_box(kernels::kabsch(black_box(&half), Some(&weights))))
    });
    group.finish();
}

fn minimax_groups(c: &mut Criterion) {
    let pairs = contaminated(32, 0.1, 5);
    let mut group = c.benchmark_group("minimax/32-pairs");
    group.bench_function("minimax", |b| {
        b.iter(|| {
            Minimax::default()
                .estimate(black_box(&Problem::new(&pairs)))
                .unwrap()
        })
    });
    group.bench_function("l1", |b| {
        b.iter(|| {
            L1::default()
                .estimate(black_box(&Problem::new(&pairs)))
                .unwrap()
        })
    });
    group.bench_function("kabsch", |b| {
        b.iter(|| {
            Kabsch::new()
                .estimate(black_box(&Problem::new(&pairs)))
                .unwrap()
        })
    });
    group.finish();
}

/// The fastest time per call (µs) of `a` and of `b` over `runs` interleaved
/// rounds ([`RatioTimer`]).
fn paired(runs: usize, a: (usize, impl FnMut()), b: (usize, impl FnMut())) -> (f64, f64) {
    let timing = RatioTimer::new(runs).compare(a, b);
    (timing.a_micros, timing.b_micros)
}

/// The ratios, each against its baseline timed in the same loop.
fn print_ratios() {
    let pairs = contaminated(1000, 0.5, 1);
    let clean = contaminated(1000, 0.0, 2);
    let third = contaminated(1000, 0.3, 4);
    let small = contaminated(32, 0.1, 5);
    let weights = vec![1.0; 1000];
    let kabsch = || {
        black_box(Kabsch::new().estimate(&Problem::new(&pairs)).unwrap());
    };
    let weighted = || {
        black_box(
            Kabsch::new()
                .estimate(&Problem::new(&pairs).with_weights(&weights))
                .unwrap(),
        );
    };
    // The solve alone: on contaminated data the estimate's pre-fit checks also
    // look for the likely mis-measured pair, which costs more than the solve.
    let weighted_kernel = || {
        let fit = kernels::kabsch(&pairs, Some(&weights));
        black_box(fit);
    };

    // The threshold given, as when these targets were set (the default takes it
    // from the data first: `robust::scale`).
    let ransac = Ransac::new(RansacParams::default().with_threshold(1.0)).unwrap();
    let (ransac_time, kabsch_time) = paired(
        60,
        (20, || {
            black_box(ransac.estimate(&Problem::new(&pairs)).unwrap());
        }),
        (50, kabsch),
    );
    println!(
        "ratio ransac-1000-50pct: {ransac_time:.1} us = {:.1} x kabsch ({kabsch_time:.2} us) [targets: < 500 us, < 150 x]",
        ransac_time / kabsch_time
    );

    let every_hypothesis = Ransac::new(
        RansacParams::default()
            .with_threshold(1.0)
            .with_confidence(1.0)
            .with_max_iterations(1024)
            .with_local_iterations(0),
    )
    .unwrap();
    let (hypotheses, minimal) = paired(
        30,
        (1, || {
            black_box(every_hypothesis.estimate(&Problem::new(&clean)).unwrap());
        }),
        (300, || {
            black_box(minimal_solve_plus_score(&clean));
        }),
    );
    let per_hypothesis = hypotheses / 1024.0;
    println!(
        "ratio ransac per hypothesis: {per_hypothesis:.3} us = {:.2} x (minimal solve + scoring pass: {minimal:.3} us) [target: < 2 x]",
        per_hypothesis / minimal
    );

    let gnc_tls = Gnc::new(GncParams::default().with_noise_bound(1.0)).unwrap();
    let gnc_gm = Gnc::new(
        GncParams::default()
            .with_noise_bound(1.0)
            .with_surrogate(Surrogate::Gm),
    )
    .unwrap();
    let cauchy = Irls::default();
    let gm = Irls::new(IrlsParams::default().with_kernel(Kernel::GemanMcClure)).unwrap();
    let cases: [(&str, &dyn Estimator, &[PointPair]); 4] = [
        ("gnc-tls-50pct", &gnc_tls, &pairs),
        ("gnc-gm-50pct", &gnc_gm, &pairs),
        ("irls-cauchy-30pct", &cauchy, &third),
        ("irls-gm-30pct", &gm, &third),
    ];
    for (name, method, data) in cases {
        let (time, baseline) = paired(
            40,
            (5, || {
                black_box(method.estimate(&Problem::new(data)).unwrap());
            }),
            (50, weighted),
        );
        let (time_again, kernel) = paired(
            40,
            (5, || {
                black_box(method.estimate(&Problem::new(data)).unwrap());
            }),
            (50, weighted_kernel),
        );
        println!(
            "ratio {name}: {time:.1} us = {:.1} weighted kabsch estimates ({baseline:.2} us) [target: < 20]; \
             {time_again:.1} us = {:.1} weighted kernel solves ({kernel:.2} us)",
            time / baseline,
            time_again / kernel
        );
    }

    let minimax = Minimax::default();
    let (minimax_time, _) = paired(
        15,
        (2, || {
            black_box(minimax.estimate(&Problem::new(&small)).unwrap());
        }),
        (1, || {}),
    );
    println!(
        "ratio minimax-32: {:.2} ms [target: < 20 ms]",
        minimax_time / 1000.0
    );
}

fn main() {
    let mut criterion = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args();
    ransac_groups(&mut criterion);
    reweighting_groups(&mut criterion);
    minimax_groups(&mut criterion);
    criterion.final_summary();
    if !std::env::args().any(|a| a == "--list" || a == "--test") {
        print_ratios();
    }
}
