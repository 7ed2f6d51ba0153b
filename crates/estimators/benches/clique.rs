//! The maximum-clique method against RANSAC on the same 1 000 pairs (1 m cube,
//! 0.1 mm noise, uniform gross outliers; `Contaminated::shuffled`), group
//! `clique/1000-pairs`:
//!
//! - `clique-99pct` beside `ransac-50pct` (the target: within 20×)
//!   and beside `ransac-given-50pct`, RANSAC with its threshold given (1 mm,
//!   the bound), which skips the scale search from the data that the
//!   default runs and is the faster baseline;
//! - `clique-50pct` beside `ransac-50pct` (target: within 3×), and
//!   `clique-full-50pct`, the same with `search=full` (the proven maximum of the
//!   full graph, where the default samples a subgraph);
//! - the two stages of the clique at 99 %: building the consistency graph at the
//!   derived bound, and its maximum clique.
//!
//! Every measurement is the rich `estimate` (the pre-fit checks included, as for
//! RANSAC). After the group each ratio is timed once more in one interleaved loop
//! (the fastest of many rounds of each, `ratio ...` lines), so that a busy
//! machine slows both sides alike.
//!
//! Run: `cargo bench -p framereg-estimators --bench clique` (add
//! `-- --measurement-time 2` for a short run).

use std::hint::black_box;
use std::time::Duration;

use criterion::Criterion;
use framereg_bench::ratio_timer::RatioTimer;
use framereg_bench::scenario::Contaminated;
use framereg_core::Estimator;
use framereg_estimators::robust::consistency_graph::{ConsistencyGraph, PairBounds};
use framereg_estimators::robust::max_clique::{DEFAULT_MAX_NODES, maximum_clique};
use framereg_estimators::robust::prune::CliqueSearch;
use framereg_estimators::robust::{Clique, CliqueParams, Ransac, RansacParams};

fn groups(c: &mut Criterion) {
    let half = Contaminated::shuffled(1000, 0.5, 1);
    let most = Contaminated::shuffled(1000, 0.99, 2);
    let clique = Clique::default();
    let ransac = Ransac::default();
    let mut group = c.benchmark_group("clique/1000-pairs");
    group.bench_function("ransac-50pct", |b| {
        b.iter(|| ransac.estimate(black_box(&half.problem())).unwrap())
    });
    let given = Ransac::new(RansacParams::default().with_threshold(1.0)).unwrap();
    group.bench_function("ransac-given-50pct", |b| {
        b.iter(|| given.estimate(black_box(&half.problem())).unwrap())
    });
    group.bench_function("clique-50pct", |b| {
        b.iter(|| clique.estimate(black_box(&half.problem())).unwrap())
    });
    let full = Clique::new(CliqueParams::default().with_search(CliqueSearch::Full)).unwrap();
    group.bench_function("clique-full-50pct", |b| {
        b.iter(|| full.estimate(black_box(&half.problem())).unwrap())
    });
    group.bench_function("clique-99pct", |b| {
        b.iter(|| clique.estimate(black_box(&most.problem())).unwrap())
    });
    group.bench_function("graph-99pct", |b| {
        b.iter(|| {
            ConsistencyGraph::build(black_box(&most.pairs), PairBounds::Uniform(0.6), None).unwrap()
        })
    });
    let graph = ConsistencyGraph::build(&most.pairs, PairBounds::Uniform(0.6), None).unwrap();
    group.bench_function("max-clique-99pct", |b| {
        b.iter(|| maximum_clique(black_box(&graph), None, DEFAULT_MAX_NODES))
    });
    group.finish();
}

fn print_ratios() {
    let half = Contaminated::shuffled(1000, 0.5, 1);
    let most = Contaminated::shuffled(1000, 0.99, 2);
    let given = Ransac::new(RansacParams::default().with_threshold(1.0)).unwrap();
    let ransac = || {
        black_box(Ransac::default().estimate(&half.problem()).unwrap());
    };
    let ransac_given = || {
        black_box(given.estimate(&half.problem()).unwrap());
    };
    for (name, data) in [("99", &most), ("50", &half)] {
        let clique = || {
            black_box(Clique::default().estimate(&data.problem()).unwrap());
        };
        let timing = RatioTimer::new(30).compare((3, clique), (10, ransac_given));
        println!(
            "ratio clique-{name}pct / ransac-given-50pct: {:.1} ({:.0} us / {:.0} us)",
            timing.ratio(),
            timing.a_micros,
            timing.b_micros
        );
        let timing = RatioTimer::new(10).compare((3, clique), (3, ransac));
        println!(
            "ratio clique-{name}pct / ransac-50pct: {:.2} ({:.0} us / {:.0} us)",
            timing.ratio(),
            timing.a_micros,
            timing.b_micros
        );
    }
}

fn main() {
    let mut criterion = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args();
    groups(&mut criterion);
    criterion.final_summary();
    print_ratios();
}
