//! Benchmarks of framereg-fusion, each group measuring the ratio the fusion issue
//! names against its baseline in the same group:
//!
//! - `average/K` (K = 3, 100, 10 000): every averaging method against
//!   `elementwise` (target: `chordal` within 3× of it), and `chordal` through
//!   `dyn Averager` against `chordal-plain-nalgebra`, the textbook chordal mean
//!   written with nalgebra (target: within 2× at K = 100 and 10 000), and the
//!   two parts of `chordal` apart, `chordal-part-mean` (`Chordal::fit`) and
//!   `chordal-part-spread` (`average::spread` about it; target: no more than the
//!   mean);
//! - `local/fit-10000`: fitting 8 local zones to 10 000 pairs against one global
//!   Kabsch fit (target: under 50 ms);
//! - `local/fit-auto-1000`: local zones with the count and bandwidth chosen by
//!   5-fold cross-validation on 1 000 pairs, on the cheap path (the zones and
//!   folds fitted by `Estimator::fit` and the refusals of `estimate`) against
//!   `rich-inner-fits`, the same fit through an estimator whose `fit` is Kabsch's
//!   full `estimate` (every inner call as before issue 12's change);
//! - `local/query-100000`: blended and nearest-zone queries against the global
//!   registration, in points per second (target: blended over 10⁶ points/s);
//! - `field/fit-1000`: Gaussian-process fits on 1 000 pairs (fixed and searched
//!   hyper-parameters) and the thin-plate spline (target: GP under 100 ms);
//! - `field/predict-100000`: GP and spline predictions, points per second (target:
//!   GP over 10⁵ points/s).
//!
//! Run: `cargo bench --bench fusion` (about three minutes); one group:
//! `cargo bench --bench fusion -- local/query`; the chordal comparison alone:
//! `cargo bench --bench fusion -- 'average/.*/chordal'`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
// The work cell: a robot error growing with reach (the same shape as the fusion
// crate's tests), its base in the world, points of its volume, and noisy pairs.
use framereg_bench::scenario::{
    scattered_twists, workcell_pairs as pairs, workcell_points as volume_points,
    workcell_world_from_robot as world_from_robot,
};
use framereg_core::metrics::rotation_error;
use framereg_core::{
    Estimator, Isometry3, Mapping, Matrix3, Point3, Problem, Rotation3, Translation3,
    UnitQuaternion, Vector3,
};
use framereg_estimators::Kabsch;
use framereg_fusion::average::{self, Averager, Chordal, Sample, Workspace, WorkspaceMean};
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

/// The textbook chordal mean with nalgebra, the baseline of `chordal`: the
/// weighted sum of the rotation matrices, its polar factor by `Matrix3::svd` with
/// the determinant fix, and the weighted mean translation, with the weights the
/// averager uses when given none (`ŵₖ = 1/K`). No validation, no spread.
fn plain_nalgebra_chordal(samples: &[Sample]) -> Option<Isometry3> {
    let weight = 1.0 / samples.len() as f64;
    let mut rotation_sum = Matrix3::zeros();
    let mut translation_sum = Vector3::zeros();
    for sample in samples {
        let transform = &sample.target_from_source;
        rotation_sum += transform.rotation.to_rotation_matrix().into_inner() * weight;
        translation_sum += transform.translation.vector * weight;
    }
    let mut svd = rotation_sum.svd(true, true);
    svd.sort_by_singular_values();
    let (u, v_t) = (svd.u?, svd.v_t?);
    let sign = (u * v_t).determinant().signum();
    let rotation = Rotation3::from_matrix_unchecked(
        u * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, sign)) * v_t,
    );
    Some(Isometry3::from_parts(
        Translation3::from(translation_sum),
        UnitQuaternion::from_rotation_matrix(&rotation),
    ))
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
        let plain = plain_nalgebra_chordal(&samples).expect("finite");
        let chordal = Chordal::new().fit(&samples, None).expect("averages");
        assert!(
            rotation_error(&plain, &chordal.target_from_source) < 1e-14
                && (plain.translation.vector - chordal.target_from_source.translation.vector)
                    .norm()
                    < 1e-9,
            "the baseline computes the chordal mean"
        );
        group.bench_function("chordal-plain-nalgebra", |b| {
            b.iter(|| plain_nalgebra_chordal(black_box(&samples)).expect("finite"))
        });
        // The two parts of `chordal`: the mean alone, and the spread about it
        // (with its own input checks, which `average` does once for both).
        group.bench_function("chordal-part-mean", |b| {
            b.iter(|| {
                Chordal::new()
                    .fit(black_box(&samples), None)
                    .expect("averages")
            })
        });
        let mean = chordal.target_from_source;
        group.bench_function("chordal-part-spread", |b| {
            b.iter(|| average::spread(black_box(&samples), None, &mean).expect("spread"))
        });
        let method = WorkspaceMean::new(workspace);
        group.bench_function("workspace", |b| {
            b.iter(|| method.average(black_box(&samples), None).expect("averages"))
        });
        group.finish();
    }
}

/// An estimator whose cheap `fit` is the inner one's full `estimate` (with every
/// pre-fit diagnostic): a composite method run through it pays what its inner
/// loops paid before they moved to `fit`.
#[derive(Debug)]
struct RichInnerFits<'a>(&'a dyn Estimator);

impl Estimator for RichInnerFits<'_> {
    fn name(&self) -> &str {
        self.0.name()
    }

    fn min_pairs(&self) -> usize {
        self.0.min_pairs()
    }

    fn unit_free(&self) -> bool {
        self.0.unit_free()
    }

    fn fit(
        &self,
        problem: &Problem<'_>,
    ) -> Result<framereg_core::Fit, framereg_core::RegistrationError> {
        let registration = self.0.estimate(problem)?;
        Ok(framereg_core::Fit::new(
            registration.target_from_source,
            registration.scale,
        ))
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

    // Cross-validated zones on 1 000 pairs: the cheap inner path against the rich
    // one (the same choices and zones to the bit, as the fusion tests check).
    let small = pairs(3, 1000);
    let small_problem = Problem::new(&small);
    let auto = LocalConfig::new().with_zones(ZoneCount::Auto { max: 12 });
    let rich = RichInnerFits(&kabsch);
    let cheap_model = LocalRegistrations::fit(&small_problem, &kabsch, &auto).expect("fits");
    let rich_model = LocalRegistrations::fit(&small_problem, &rich, &auto).expect("fits");
    assert_eq!(cheap_model.selection(), rich_model.selection());
    let mut group = c.benchmark_group("local/fit-auto-1000");
    group.bench_function("cheap-inner-fits", |b| {
        b.iter(|| LocalRegistrations::fit(black_box(&small_problem), &kabsch, &auto).expect("fits"))
    });
    group.bench_function("rich-inner-fits", |b| {
        b.iter(|| LocalRegistrations::fit(black_box(&small_problem), &rich, &auto).expect("fits"))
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
