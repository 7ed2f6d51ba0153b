//! Criterion benchmarks of the closed-form estimators and their kernels.
//!
//! Run everything, or one group by its name:
//!
//! ```text
//! cargo bench --bench estimators
//! cargo bench --bench estimators -- kabsch-vs-plain-nalgebra
//! cargo bench --bench estimators -- bandwidth
//! cargo bench --bench estimators -- kernel-pass-1000
//! cargo bench --bench estimators -- crossover
//! cargo bench --bench estimators -- minimal
//! cargo bench --bench estimators -- 'method/'
//! ```
//!
//! Groups are laid out so that each ratio that matters is measured in one run:
//!
//! - `kabsch-vs-plain-nalgebra` (32 pairs): the full `Kabsch::estimate`, the
//!   allocation-free kernel `kernels::kabsch`, and a plain nalgebra implementation
//!   (centroids, a covariance loop, `Matrix3::svd`, the determinant fix); and the
//!   rotation kernel alone against the SVD alone, on the same matrices.
//! - `kernel-pass-1000` (1 000 pairs, in cache): the kernel's pass over the pairs
//!   (`kernels::kabsch` and the moment pass `accumulate_cross_moments` alone)
//!   against the plain nalgebra Kabsch of the same pairs, at the size of RANSAC
//!   refits, local zones and Monte Carlo trials; with the cheap `fit` and the
//!   rich `estimate` through `&dyn Estimator` beside them.
//! - `bandwidth` (10⁵ and 10⁶ pairs): the kernel against the floor of reading the
//!   pairs once (summing all six coordinates, 48 bytes a pair): on one thread,
//!   plainly and with the kernel's software prefetch, and with rayon (prefetching).
//! - `crossover`: the moment pass on one thread and on the rayon pool, around
//!   `PARALLEL_CROSSOVER`.
//! - `method/<name>` for every closed-form method of the registry, at 3, 32, 10³,
//!   10⁵ and 10⁶ pairs (the full `estimate`: validation, pre-fit checks, fit,
//!   residuals).
//! - `minimal` (3 pairs): the kernels a consensus loop calls per hypothesis, the
//!   paper's `three_point_transform` and `kernels::kabsch`.
//!
//! All data are generated outside the timed closures from fixed seeds. The sample
//! counts and times are modest so that a full run takes a few minutes on two cores.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
// `count` noisy pairs: points in a 1 m cube (millimetres) 2 m from the origin,
// moved by a random rigid transform, with ±0.1 mm of noise on the targets.
use framereg_bench::scenario::noisy_cube as noisy_pairs;
use framereg_core::{
    Estimator, Isometry3, Matrix3, PairMoments, Point3, PointPair, Problem, Rotation3,
    Translation3, UnitQuaternion, Vector3,
};
use framereg_estimators::Kabsch;
use framereg_estimators::kernels;
use framereg_estimators::parallel::{
    PARALLEL_CROSSOVER, Parallelism, accumulate_cross_moments, accumulate_moments_with,
};
use framereg_estimators::registry::create;
use framereg_estimators::rotation::best_rotation;
use framereg_estimators::three_point::three_point_transform;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// The textbook implementation with nalgebra: centroids, then the centred
/// cross-covariance in a second loop, then `Matrix3::svd` and the determinant fix
/// (Arun et al. 1987).
fn plain_nalgebra(pairs: &[PointPair]) -> Isometry3 {
    let n = pairs.len() as f64;
    let (mut source_sum, mut target_sum) = (Vector3::zeros(), Vector3::zeros());
    for pair in pairs {
        source_sum += pair.source.coords;
        target_sum += pair.target.coords;
    }
    let (source_centroid, target_centroid) = (source_sum / n, target_sum / n);
    let mut cross_covariance = Matrix3::zeros();
    for pair in pairs {
        cross_covariance += (pair.target.coords - target_centroid)
            * (pair.source.coords - source_centroid).transpose();
    }
    rotation_by_nalgebra_svd(&cross_covariance).map_or_else(Isometry3::identity, |rotation| {
        let translation = target_centroid - rotation * source_centroid;
        Isometry3::from_parts(
            Translation3::from(translation),
            UnitQuaternion::from_rotation_matrix(&rotation),
        )
    })
}

/// `U diag(1, 1, det(U Vᵀ)) Vᵀ` from nalgebra's SVD.
fn rotation_by_nalgebra_svd(cross_covariance: &Matrix3) -> Option<Rotation3> {
    let svd = cross_covariance.svd(true, true);
    let (u, v_t) = (svd.u?, svd.v_t?);
    let sign = (u * v_t).determinant().signum();
    Some(Rotation3::from_matrix_unchecked(
        u * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, sign)) * v_t,
    ))
}

/// The floor of one pass over the pairs: every coordinate read and summed once.
fn read_floor(pairs: &[PointPair]) -> [f64; 6] {
    let mut sums = [0.0; 6];
    for pair in pairs {
        add_coordinates(&mut sums, pair);
    }
    sums
}

/// Adds the six coordinates of `pair` to `sums` (what each read floor does a pair).
#[inline(always)]
fn add_coordinates(sums: &mut [f64; 6], pair: &PointPair) {
    sums[0] += pair.source.x;
    sums[1] += pair.source.y;
    sums[2] += pair.source.z;
    sums[3] += pair.target.x;
    sums[4] += pair.target.y;
    sums[5] += pair.target.z;
}

/// The same floor with the software prefetch the AVX2 moment loop issues (a hint
/// for the cache line 64 pairs ahead, the loop's private `PREFETCH_DISTANCE` in
/// `parallel/avx2.rs`), where the CPU has AVX2; the plain floor
/// elsewhere. Without the hint, a single thread reading pairs from main memory
/// keeps too few cache misses in flight to reach the memory's bandwidth, and the
/// plain floor is then no floor: the prefetching kernel beats it.
fn read_floor_prefetch(pairs: &[PointPair]) -> [f64; 6] {
    #[cfg(target_arch = "x86_64")]
    if let Some(simd) = pulp::x86::V3::try_new() {
        return simd.vectorize(|| {
            let mut sums = [0.0; 6];
            for pair in pairs {
                let ahead = std::ptr::from_ref(pair).wrapping_add(64);
                simd.sse
                    ._mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(ahead.cast::<i8>());
                add_coordinates(&mut sums, pair);
            }
            sums
        });
    }
    read_floor(pairs)
}

/// The prefetching floor split across the rayon pool.
fn read_floor_prefetch_rayon(pairs: &[PointPair]) -> [f64; 6] {
    pairs.par_chunks(16 * 1024).map(read_floor_prefetch).reduce(
        || [0.0; 6],
        |a, b| {
            [
                a[0] + b[0],
                a[1] + b[1],
                a[2] + b[2],
                a[3] + b[3],
                a[4] + b[4],
                a[5] + b[5],
            ]
        },
    )
}

fn kabsch_vs_plain_nalgebra(c: &mut Criterion) {
    const SETS: usize = 64;
    let mut rng = ChaCha8Rng::seed_from_u64(0x5EED_0001);
    let sets: Vec<Vec<PointPair>> = (0..SETS).map(|_| noisy_pairs(&mut rng, 32)).collect();
    let cross_covariances: Vec<Matrix3> = sets
        .iter()
        .map(|pairs| PairMoments::accumulate(pairs, None).cross_covariance())
        .collect();
    let kabsch = Kabsch::new();
    let mut group = c.benchmark_group("kabsch-vs-plain-nalgebra");
    group.throughput(Throughput::Elements(32));
    // Cycling through 64 data sets keeps the branch predictors honest.
    let mut next = 0;
    group.bench_function("plain-nalgebra", |b| {
        b.iter(|| {
            next = (next + 1) % SETS;
            black_box(plain_nalgebra(black_box(&sets[next])))
        })
    });
    group.bench_function("kabsch-kernel", |b| {
        b.iter(|| {
            next = (next + 1) % SETS;
            black_box(kernels::kabsch(black_box(&sets[next]), None));
        })
    });
    group.bench_function("kabsch-estimate", |b| {
        b.iter(|| {
            next = (next + 1) % SETS;
            black_box(kabsch.estimate(&Problem::new(black_box(&sets[next]))))
        })
    });
    // The issue-12 seams: the rich estimate and the cheap fit through the trait
    // object, as a user who swaps methods pays for them.
    let method: &dyn Estimator = &kabsch;
    group.bench_function("dyn-estimate", |b| {
        b.iter(|| {
            next = (next + 1) % SETS;
            black_box(method.estimate(&Problem::new(black_box(&sets[next]))))
        })
    });
    group.bench_function("dyn-fit", |b| {
        b.iter(|| {
            next = (next + 1) % SETS;
            black_box(method.fit(&Problem::new(black_box(&sets[next]))))
        })
    });
    group.bench_function("rotation-kernel", |b| {
        b.iter(|| {
            next = (next + 1) % SETS;
            black_box(best_rotation(black_box(&cross_covariances[next])))
        })
    });
    group.bench_function("nalgebra-svd-rotation", |b| {
        b.iter(|| {
            next = (next + 1) % SETS;
            black_box(rotation_by_nalgebra_svd(black_box(
                &cross_covariances[next],
            )))
        })
    });
    group.finish();
}

fn kernel_pass_1000(c: &mut Criterion) {
    const SETS: usize = 8;
    const COUNT: usize = 1000;
    let mut rng = ChaCha8Rng::seed_from_u64(0x5EED_0006);
    // Eight sets of 48 kB each: 384 kB, in L2/L3 between calls.
    let sets: Vec<Vec<PointPair>> = (0..SETS).map(|_| noisy_pairs(&mut rng, COUNT)).collect();
    let kabsch = Kabsch::new();
    let method: &dyn Estimator = &kabsch;
    let mut group = c.benchmark_group("kernel-pass-1000");
    group.throughput(Throughput::Elements(COUNT as u64));
    let mut next = 0;
    group.bench_function("plain-nalgebra", |b| {
        b.iter(|| {
            next = (next + 1) % SETS;
            black_box(plain_nalgebra(black_box(&sets[next])))
        })
    });
    group.bench_function("kabsch-kernel", |b| {
        b.iter(|| {
            next = (next + 1) % SETS;
            black_box(kernels::kabsch(black_box(&sets[next]), None));
        })
    });
    group.bench_function("cross-moment-pass", |b| {
        b.iter(|| {
            next = (next + 1) % SETS;
            black_box(accumulate_cross_moments(black_box(&sets[next]), None));
        })
    });
    group.bench_function("dyn-fit", |b| {
        b.iter(|| {
            next = (next + 1) % SETS;
            black_box(method.fit(&Problem::new(black_box(&sets[next]))))
        })
    });
    group.bench_function("dyn-estimate", |b| {
        b.iter(|| {
            next = (next + 1) % SETS;
            black_box(method.estimate(&Problem::new(black_box(&sets[next]))))
        })
    });
    group.finish();
}

fn bandwidth(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5EED_0002);
    let mut group = c.benchmark_group("bandwidth");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(3));
    for count in [100_000usize, 1_000_000] {
        let pairs = noisy_pairs(&mut rng, count);
        group.throughput(Throughput::Elements(count as u64));
        group.bench_with_input(
            BenchmarkId::new("kabsch-kernel", count),
            &pairs,
            |b, pairs| {
                b.iter(|| {
                    black_box(kernels::kabsch(black_box(pairs), None));
                })
            },
        );
        group.bench_with_input(
            BenchmarkId::new("read-floor-prefetch-rayon", count),
            &pairs,
            |b, pairs| b.iter(|| black_box(read_floor_prefetch_rayon(black_box(pairs)))),
        );
        group.bench_with_input(
            BenchmarkId::new("kabsch-kernel-sequential", count),
            &pairs,
            |b, pairs| {
                b.iter(|| {
                    black_box(kernels::kabsch_with(
                        black_box(pairs),
                        None,
                        Parallelism::Sequential,
                    ));
                })
            },
        );
        let method: &dyn Estimator = &Kabsch::new();
        group.bench_with_input(
            BenchmarkId::new("dyn-estimate", count),
            &pairs,
            |b, pairs| b.iter(|| black_box(method.estimate(&Problem::new(black_box(pairs))))),
        );
        group.bench_with_input(
            BenchmarkId::new("plain-nalgebra", count),
            &pairs,
            |b, pairs| b.iter(|| black_box(plain_nalgebra(black_box(pairs)))),
        );
        group.bench_with_input(BenchmarkId::new("read-floor", count), &pairs, |b, pairs| {
            b.iter(|| black_box(read_floor(black_box(pairs))))
        });
        group.bench_with_input(
            BenchmarkId::new("read-floor-prefetch", count),
            &pairs,
            |b, pairs| b.iter(|| black_box(read_floor_prefetch(black_box(pairs)))),
        );
    }
    group.finish();
}

fn crossover(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5EED_0003);
    let mut group = c.benchmark_group("crossover");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(1));
    let largest = 4 * PARALLEL_CROSSOVER;
    let pairs = noisy_pairs(&mut rng, largest);
    let mut count = PARALLEL_CROSSOVER / 8;
    while count <= largest {
        let slice = &pairs[..count];
        group.throughput(Throughput::Elements(count as u64));
        for (name, parallelism) in [
            ("sequential", Parallelism::Sequential),
            ("parallel", Parallelism::Parallel),
        ] {
            group.bench_with_input(BenchmarkId::new(name, count), slice, |b, slice| {
                b.iter(|| black_box(accumulate_moments_with(black_box(slice), None, parallelism)))
            });
        }
        count *= 2;
    }
    group.finish();
}

fn methods(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5EED_0004);
    let sizes = [3usize, 32, 1000, 100_000, 1_000_000];
    let data: Vec<Vec<PointPair>> = sizes.iter().map(|&n| noisy_pairs(&mut rng, n)).collect();
    for name in ["kabsch", "umeyama", "horn", "three-point"] {
        let estimator = create(name, &[]).expect("a registered method");
        let mut group = c.benchmark_group(format!("method/{name}"));
        group
            .sample_size(10)
            .measurement_time(Duration::from_secs(2));
        for pairs in &data {
            group.throughput(Throughput::Elements(pairs.len() as u64));
            group.bench_with_input(
                BenchmarkId::from_parameter(pairs.len()),
                pairs,
                |b, pairs| {
                    b.iter(|| black_box(estimator.estimate(&Problem::new(black_box(pairs)))))
                },
            );
        }
        group.finish();
    }
}

fn minimal(c: &mut Criterion) {
    const SETS: usize = 64;
    let mut rng = ChaCha8Rng::seed_from_u64(0x5EED_0005);
    let sets: Vec<Vec<PointPair>> = (0..SETS).map(|_| noisy_pairs(&mut rng, 3)).collect();
    let triangles: Vec<([Point3; 3], [Point3; 3])> = sets
        .iter()
        .map(|pairs| {
            (
                [pairs[0].source, pairs[1].source, pairs[2].source],
                [pairs[0].target, pairs[1].target, pairs[2].target],
            )
        })
        .collect();
    let mut group = c.benchmark_group("minimal");
    group.throughput(Throughput::Elements(3));
    let mut next = 0;
    group.bench_function("three-point-transform", |b| {
        b.iter(|| {
            next = (next + 1) % SETS;
            let (source, target) = black_box(triangles[next]);
            black_box(three_point_transform(source, target))
        })
    });
    group.bench_function("kabsch-kernel", |b| {
        b.iter(|| {
            next = (next + 1) % SETS;
            black_box(kernels::kabsch(black_box(&sets[next]), None));
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(30)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = kabsch_vs_plain_nalgebra, kernel_pass_1000, minimal, bandwidth, crossover, methods
}
criterion_main!(benches);
