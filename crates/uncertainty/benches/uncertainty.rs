//! Benchmarks of framereg-uncertainty, each group measuring the ratio issue 15
//! names against its baseline in the same group:
//!
//! - `tre_map/1000000`: the predicted RMS error at 10⁶ target points
//!   (`RmsField`, two threads) against the two-thread read of the same bytes
//!   (target: within 4×);
//! - `monte_carlo/100000`: 100 000 Monte Carlo trials of a 3-point registration
//!   through `MonteCarlo::run` against 100 000 bare `three_point_transform` calls
//!   on pre-drawn triples, both on two threads (target: within 3×), and
//!   `ThreePoint::fit` through `&dyn Estimator` on the same triples (where the
//!   time goes);
//! - `placement/3-of-500`: choosing 3 of 500 candidates exhaustively (the mean
//!   objective over a 1 000-point region, 20 708 500 layouts) against the bare
//!   enumeration of the same triples (target: under 10 s on 2 cores).
//!
//! Run: `cargo bench -p framereg-uncertainty` (about a minute).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use framereg_core::{Estimator, Isometry3, Point3, PointPair, Problem, Vector3};
use framereg_estimators::{ThreePoint, three_point_transform};
use framereg_uncertainty::{
    MonteCarlo, NoiseModel, Objective, RegistrationCovariance, choose_layout_within,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

fn two_threads() -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("a two-thread pool")
}

fn cell() -> Isometry3 {
    Isometry3::new(
        Vector3::new(2426.6, 209.9, -598.0),
        Vector3::new(0.1, -0.2, 0.56),
    )
}

fn random_points(n: usize, half: f64, seed: u64) -> Vec<Point3> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            Point3::new(
                rng.random_range(-half..half),
                rng.random_range(-half..half),
                rng.random_range(0.0..half),
            )
        })
        .collect()
}

fn tre_map(c: &mut Criterion) {
    let pool = two_threads();
    let seats = random_points(6, 400.0, 1);
    let transform = cell();
    let pairs: Vec<PointPair> = seats
        .iter()
        .map(|p| PointPair::new(*p, transform * p))
        .collect();
    let covariance = RegistrationCovariance::first_order(
        &pairs,
        None,
        &transform,
        &NoiseModel::from_fle(0.5).expect("a valid FLE"),
    )
    .expect("a registration covariance");
    let field = covariance.rms_field();
    let targets = random_points(1_000_000, 1500.0, 2);
    let mut group = c.benchmark_group("tre_map/1000000");
    group.bench_function("read-two-threads", |b| {
        b.iter(|| {
            pool.install(|| {
                black_box(&targets)
                    .par_iter()
                    .map(|p| p.x + p.y + p.z)
                    .sum::<f64>()
            })
        })
    });
    group.bench_function("predict-rms-two-threads", |b| {
        b.iter(|| {
            pool.install(|| {
                black_box(&targets)
                    .par_iter()
                    .map(|p| field.rms(p))
                    .sum::<f64>()
            })
        })
    });
    group.finish();
}

fn monte_carlo(c: &mut Criterion) {
    let pool = two_threads();
    let trials = 100_000;
    let seats = [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(300.0, 0.0, 0.0),
        Point3::new(0.0, 300.0, 0.0),
    ];
    let transform = cell();
    let pairs: Vec<PointPair> = seats
        .iter()
        .map(|p| PointPair::new(*p, transform * p))
        .collect();
    let noise = NoiseModel::from_fle(0.5).expect("a valid FLE");
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let triples: Vec<([Point3; 3], [Point3; 3])> = (0..trials)
        .map(|_| {
            let mut target = [Point3::origin(); 3];
            for (t, p) in target.iter_mut().zip(&pairs) {
                *t = p.target
                    + Vector3::new(
                        rng.random_range(-0.3..0.3),
                        rng.random_range(-0.3..0.3),
                        rng.random_range(-0.3..0.3),
                    );
            }
            (seats, target)
        })
        .collect();
    let targets = [Point3::new(500.0, 500.0, 200.0)];
    let method = ThreePoint::new();
    let mut group = c.benchmark_group("monte_carlo/100000");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(8));
    group.bench_function("bare-three-point-transforms", |b| {
        b.iter(|| {
            pool.install(|| {
                black_box(&triples)
                    .par_iter()
                    .map(|(source, target)| {
                        three_point_transform(*source, *target)
                            .map_or(0.0, |t| t.translation.vector.x)
                    })
                    .sum::<f64>()
            })
        })
    });
    // Where the time goes: the method's own cheap fit through `&dyn Estimator`
    // on the same pre-drawn triples (no noise drawing, no bookkeeping).
    let problems: Vec<Vec<PointPair>> = triples
        .iter()
        .map(|(source, target)| {
            (0..3)
                .map(|i| PointPair::new(source[i], target[i]))
                .collect()
        })
        .collect();
    let dyn_method: &dyn Estimator = &method;
    group.bench_function("dyn-fit-three-point", |b| {
        b.iter(|| {
            pool.install(|| {
                black_box(&problems)
                    .par_iter()
                    .map(|pairs| {
                        dyn_method
                            .fit(&Problem::new(pairs))
                            .map_or(0.0, |fit| fit.target_from_source.translation.vector.x)
                    })
                    .sum::<f64>()
            })
        })
    });
    group.bench_function("monte-carlo-three-point", |b| {
        b.iter(|| {
            pool.install(|| {
                MonteCarlo::new(trials)
                    .with_seed(4)
                    .run(&method, &pairs, None, &transform, &noise, &targets, None)
                    .expect("trials")
            })
        })
    });
    group.finish();
}

fn placement(c: &mut Criterion) {
    let pool = two_threads();
    let candidates = random_points(500, 600.0, 5);
    let region = random_points(1000, 900.0, 6);
    let mut group = c.benchmark_group("placement/3-of-500");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));
    group.bench_function("enumerate-triples", |b| {
        b.iter(|| {
            pool.install(|| {
                (0..500_usize)
                    .into_par_iter()
                    .map(|i| {
                        let mut sum = 0.0;
                        for j in i + 1..500 {
                            for k in j + 1..500 {
                                sum +=
                                    black_box(candidates[i].x + candidates[j].y + candidates[k].z);
                            }
                        }
                        sum
                    })
                    .sum::<f64>()
            })
        })
    });
    group.bench_function("choose-exhaustive-mean-1000-region", |b| {
        b.iter(|| {
            pool.install(|| {
                choose_layout_within(&candidates, 3, 0.5, &region, Objective::Mean, f64::INFINITY)
                    .expect("a layout")
            })
        })
    });
    group.finish();
}

criterion_group!(benches, tre_map, monte_carlo, placement);
criterion_main!(benches);
