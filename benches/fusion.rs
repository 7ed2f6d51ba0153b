//! Benchmarks of framereg-fusion, each group measuring the ratio the fusion issue
//! names against its baseline in the same group:
//!
//! - `average/K` (K = 3, 100, 10 000): every averaging method against
//!   `elementwise` (target: `chordal` within 3× of it);
//! - `local/fit-10000`: fitting 8 local zones to 10 000 pairs against one global
//!   Kabsch fit (target: under 50 ms);
//! - `local/query-100000`: blended and nearest-zone queries against the global
//!   registration, in points per second (target: blended over 10⁶ points/s);
//! - `field/fit-1000`: Gaussian-process fits on 1 000 pairs (fixed and searched
//!   hyper-parameters) and the thin-plate spline (target: GP under 100 ms);
//! - `field/predict-100000`: GP and spline predictions, points per second (target:
//!   GP over 10⁵ points/s).
//!
//! Run: `cargo bench --bench fusion` (about three minutes); one group:
//! `cargo bench --bench fusion -- local/query`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
// The work cell: a robot error growing with reach (the same shape as the fusion
// crate's tests), its base in the world, points of its volume, and noisy pairs.
use framereg_bench::scenario::{
    scattered_twists, workcell_pairs as pairs, workcell_points as volume_points,
    workcell_world_from_robot as world_from_robot,
};
use framereg_core::{Estimator, Mapping, Point3, Problem, Vector3};
use framereg_estimators::Kabsch;
use framereg_fusion::average::{self, Averager, Sample, Workspace, WorkspaceMean};
use framereg_fusion::field::{
    GaussianProcess, GpConfig, GpHyperparameters, RbfConfig, ThinPlateSpline,
};
use framereg_fusion::local::{Bandwidth, LocalConfig, LocalRegistrations, QueryMode, ZoneCount};
use framereg_fusion::se3::{Matrix6, Vector6, se3_exp};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// `k` registrations scattered by about 0.5° and 2 mm around one transform, each
/// with a covariance.
fn registrations(k: usize) -> Vec<Sample> {
    let base = world_from_robot();
    let covariance = Matrix6::from_diagonal(&Vector6::new(1e-5, 1e-5, 1e-5, 1.0, 1.0, 1.0));
    scattered_twists(k, 0.01, 2.0, k as u64)
        .iter()
        .map(|xi| Sample::new(se3_exp(xi) * base).with_covariance(covariance))
        .collect()
}

fn averaging(c: &mut Criterion) {
    let workspace = Workspace::from_box(
        Point3::new(100.0, -600.0, -200.0),
        Point3::new(1300.0, 600.0, 1000.0),
    );
    for k in [3usize, 100, 10_000] {
        let samples = registrations(k);
        let mut group = c.benchmark_group(format!("average/{k}"));
        group.throughput(Throughput::Elements(k as u64));
        for name in [
            "elementwise",
            "chordal",
            "markley",
            "karcher",
            "biinvariant",
            "median",
            "covariance",
        ] {
            let method = average::create(name, &[]).expect("registered");
            group.bench_function(name, |b| {
                b.iter(|| method.average(black_box(&samples), None).expect("averages"))
            });
        }
        let method = WorkspaceMean::new(workspace);
        group.bench_function("workspace", |b| {
            b.iter(|| method.average(black_box(&samples), None).expect("averages"))
        });
        group.finish();
    }
}

fn local(c: &mut Criterion) {
    let data = pairs(1, 10_000);
    let problem = Problem::new(&data);
    let kabsch = Kabsch::new();
    let config = LocalConfig::new()
        .with_zones(ZoneCount::Fixed(8))
        .with_bandwidth(Bandwidth::Relative(0.5));
    let mut group = c.benchmark_group("local/fit-10000");
    group.bench_function("global-kabsch", |b| {
        b.iter(|| kabsch.estimate(black_box(&problem)).expect("fits"))
    });
    group.bench_function("local-8-zones", |b| {
        b.iter(|| LocalRegistrations::fit(black_box(&problem), &kabsch, &config).expect("fits"))
    });
    group.finish();

    let model = LocalRegistrations::fit(&problem, &kabsch, &config).expect("fits");
    let blended = model.clone().with_mode(QueryMode::Blended);
    let global = kabsch.estimate(&problem).expect("fits");
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let queries = volume_points(&mut rng, 100_000);
    let mut group = c.benchmark_group("local/query-100000");
    group.throughput(Throughput::Elements(queries.len() as u64));
    group.bench_function("global", |b| {
        b.iter(|| {
            use rayon::prelude::*;
            black_box(&queries)
                .par_iter()
                .map(|p| global.map_point(p))
                .collect::<Vec<_>>()
        })
    });
    group.bench_function("nearest", |b| {
        b.iter(|| model.map_points(black_box(&queries)))
    });
    group.bench_function("blended", |b| {
        b.iter(|| blended.map_points(black_box(&queries)))
    });
    group.finish();
}

fn fields(c: &mut Criterion) {
    let data = pairs(2, 1000);
    let global = Kabsch::new().estimate(&Problem::new(&data)).expect("fits");
    let inputs: Vec<Point3> = data.iter().map(|p| p.source).collect();
    let residuals: Vec<Vector3> = data
        .iter()
        .map(|p| p.target - global.map_point(&p.source))
        .collect();
    let fixed = GpConfig::new().with_hyperparameters(GpHyperparameters::new(800.0, 10.0, 0.004));
    let searched = GpConfig::new();
    let mut group = c.benchmark_group("field/fit-1000");
    group.bench_function("gp-fixed", |b| {
        b.iter(|| GaussianProcess::fit(black_box(&inputs), &residuals, &fixed).expect("fits"))
    });
    group.bench_function("gp-marginal-likelihood", |b| {
        b.iter(|| GaussianProcess::fit(black_box(&inputs), &residuals, &searched).expect("fits"))
    });
    group.bench_function("thin-plate-loo", |b| {
        b.iter(|| {
            ThinPlateSpline::fit(black_box(&inputs), &residuals, &RbfConfig::new()).expect("fits")
        })
    });
    group.finish();

    let gp = GaussianProcess::fit(&inputs, &residuals, &searched).expect("fits");
    let spline = ThinPlateSpline::fit(&inputs, &residuals, &RbfConfig::new()).expect("fits");
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    let queries = volume_points(&mut rng, 100_000);
    let mut group = c.benchmark_group("field/predict-100000");
    group.throughput(Throughput::Elements(queries.len() as u64));
    group.bench_function("gp-mean", |b| {
        b.iter(|| gp.predict_many(black_box(&queries)))
    });
    group.bench_function("thin-plate", |b| {
        b.iter(|| spline.predict_many(black_box(&queries)))
    });
    group.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
}

criterion_group! { name = benches; config = config(); targets = averaging, local, fields }
criterion_main!(benches);
