//! Kabsch and Umeyama: exact recovery, weights, scale, three pairs, reflections,
//! typed errors on bad input, the allocation-free hot paths, and bit-identical
//! results whatever the threading.

use framereg_core::metrics::{orthogonality_defect, rotation_error, translation_error};
use framereg_core::reflection::EXACTLY_PLANAR_RATIO;
use framereg_core::testkit::{conformance, pairs_through, random_isometry, random_points};
use framereg_core::{
    Degeneracy, Estimator, Field, Frame, Isometry3, Point3, PointPair, Problem, ReflectionCause,
    Registration, RegistrationError, Translation3, UnitQuaternion, Vector3, Warning,
};
use framereg_estimators::kabsch::{RigidFit, fit_moments, kabsch};
use framereg_estimators::parallel::{Parallelism, accumulate_moments};
use framereg_estimators::umeyama::{SimilarityFit, umeyama};
use framereg_estimators::{Kabsch, Umeyama};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Every rotation framereg returns is orthonormal with determinant +1.
fn assert_proper(registration: &Registration) {
    let rotation = registration
        .target_from_source
        .rotation
        .to_rotation_matrix();
    let defect = orthogonality_defect(rotation.matrix());
    assert!(defect < 1e-12, "orthogonality defect {defect:e}");
    assert!((rotation.matrix().determinant() - 1.0).abs() < 1e-12);
}

fn mirror_z(pairs: &[PointPair]) -> Vec<PointPair> {
    pairs
        .iter()
        .map(|p| PointPair::new(p.source, Point3::new(p.target.x, p.target.y, -p.target.z)))
        .collect()
}

#[test]
fn conformance_suite() {
    conformance(&Kabsch::new());
    conformance(&Umeyama::new());
    for parallelism in [Parallelism::Sequential, Parallelism::Parallel] {
        conformance(&Kabsch::new().with_parallelism(parallelism));
        conformance(&Umeyama::new().with_parallelism(parallelism));
    }
}

#[test]
fn exact_recovery_of_random_transforms() {
    let mut rng = rng(1);
    for trial in 0..200 {
        let truth = random_isometry(&mut rng, 1000.0);
        let count = 3 + trial % 40;
        let points = random_points(&mut rng, count, Point3::new(50.0, -20.0, 10.0), 500.0);
        let pairs = pairs_through(&truth, 1.0, &points);
        for estimator in [&Kabsch::new() as &dyn Estimator, &Umeyama::new()] {
            let registration = estimator.estimate(&Problem::new(&pairs)).unwrap();
            assert_proper(&registration);
            let rotation = rotation_error(&registration.target_from_source, &truth);
            let translation = translation_error(&registration.target_from_source, &truth);
            assert!(
                rotation < 1e-13,
                "{} trial {trial}: rotation {rotation:e}",
                estimator.name()
            );
            assert!(
                translation < 1e-10,
                "{} trial {trial}: translation {translation:e}",
                estimator.name()
            );
            assert!(registration.max_residual() < 1e-10);
            assert!((registration.scale - 1.0).abs() < 1e-13);
            assert!(registration.diagnostics.reflection.is_none());
        }
    }
}

#[test]
fn weights_equal_repeated_pairs() {
    let mut rng = rng(2);
    let truth = random_isometry(&mut rng, 100.0);
    let points = random_points(&mut rng, 7, Point3::origin(), 200.0);
    let mut pairs = pairs_through(&truth, 1.0, &points);
    for pair in pairs.iter_mut() {
        pair.target += Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
    }
    let multiplicities = [1usize, 3, 2, 1, 4, 1, 2];
    let weights: Vec<f64> = multiplicities.iter().map(|&m| m as f64).collect();
    let repeated: Vec<PointPair> = pairs
        .iter()
        .zip(multiplicities)
        .flat_map(|(p, m)| std::iter::repeat_n(*p, m))
        .collect();
    for estimator in [&Kabsch::new() as &dyn Estimator, &Umeyama::new()] {
        let weighted = estimator
            .estimate(&Problem::new(&pairs).with_weights(&weights))
            .unwrap();
        let copies = estimator.estimate(&Problem::new(&repeated)).unwrap();
        let rotation = rotation_error(&weighted.target_from_source, &copies.target_from_source);
        let translation =
            translation_error(&weighted.target_from_source, &copies.target_from_source);
        assert!(rotation < 1e-14, "{}: {rotation:e}", estimator.name());
        assert!(translation < 1e-11, "{}: {translation:e}", estimator.name());
        assert!((weighted.scale - copies.scale).abs() < 1e-14);
    }
    // A zero weight leaves its pair out.
    let mut outlier = pairs.clone();
    outlier.push(PointPair::from_arrays([1.0, 2.0, 3.0], [1e6, 0.0, 0.0]));
    let mut with_zero = weights.clone();
    with_zero.push(0.0);
    let without = Kabsch::new()
        .estimate(&Problem::new(&pairs).with_weights(&weights))
        .unwrap();
    let ignored = Kabsch::new()
        .estimate(&Problem::new(&outlier).with_weights(&with_zero))
        .unwrap();
    assert!(rotation_error(&without.target_from_source, &ignored.target_from_source) < 1e-14);
    assert_eq!(ignored.residuals.len(), outlier.len());
}

#[test]
fn umeyama_recovers_scale() {
    let mut rng = rng(3);
    for &scale in &[1e-3, 0.0254, 0.5, 1.0, 2.0, 25.4, 1000.0] {
        let truth = random_isometry(&mut rng, 500.0);
        let points = random_points(&mut rng, 20, Point3::new(10.0, 20.0, 30.0), 100.0);
        let pairs = pairs_through(&truth, scale, &points);
        let registration = Umeyama::new().estimate(&Problem::new(&pairs)).unwrap();
        assert_proper(&registration);
        assert!(
            (registration.scale / scale - 1.0).abs() < 1e-13,
            "{scale}: {}",
            registration.scale
        );
        // The targets sit |t| ≈ 500 from the origin with a spread of 100 · scale:
        // they carry ε |t| of rounding, ε |t| / (100 scale) relative to the spread.
        let spread = 100.0 * scale;
        let input_precision = f64::EPSILON * (truth.translation.vector.norm() + spread) / spread;
        let rotation = rotation_error(&registration.target_from_source, &truth);
        assert!(
            rotation < 20.0 * input_precision,
            "{scale}: rotation {rotation:e}"
        );
        let translation = translation_error(&registration.target_from_source, &truth);
        assert!(
            translation < 1e-12 * (500.0 + spread),
            "{scale}: {translation:e}"
        );
        assert!(registration.rms() < 1e-12 * (500.0 + spread));
        // The rigid method cannot absorb a scale and says so.
        if (scale - 1.0).abs() > 0.1 {
            let rigid = Kabsch::new().estimate(&Problem::new(&pairs)).unwrap();
            assert!(
                rigid
                    .diagnostics
                    .warnings
                    .iter()
                    .any(|w| matches!(w, Warning::SpreadMismatch { .. })),
                "{scale}"
            );
        }
    }
}

#[test]
fn three_pairs_give_rank_two_cross_covariance_and_still_work() {
    let mut rng = rng(4);
    for _ in 0..100 {
        let truth = random_isometry(&mut rng, 1000.0);
        let points = random_points(&mut rng, 3, Point3::origin(), 300.0);
        let pairs = pairs_through(&truth, 1.0, &points);
        for estimator in [&Kabsch::new() as &dyn Estimator, &Umeyama::new()] {
            let registration = estimator.estimate(&Problem::new(&pairs)).unwrap();
            assert_proper(&registration);
            let error = rotation_error(&registration.target_from_source, &truth);
            // Three random points can be nearly collinear; the error scales with that.
            let geometry = &registration.diagnostics.source;
            assert!(error < 1e-14 / geometry.collinearity_ratio, "{error:e}");
            // A triangle is exactly planar: no reflection is ever reported for it.
            assert!(registration.diagnostics.reflection.is_none());
        }
    }
    // The paper's Long Hand triangle: isosceles right triangle with 300 mm legs.
    let world_from_robot = Isometry3::new(
        Vector3::new(600.0, -400.0, 0.0),
        Vector3::z() * 0.25 * std::f64::consts::PI,
    );
    let triangle = [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(300.0, 0.0, 0.0),
        Point3::new(0.0, 300.0, 0.0),
    ];
    let pairs = pairs_through(&world_from_robot, 1.0, &triangle);
    let registration = Kabsch::new().estimate(&Problem::new(&pairs)).unwrap();
    assert!(rotation_error(&registration.target_from_source, &world_from_robot) < 1e-15);
    assert!(translation_error(&registration.target_from_source, &world_from_robot) < 1e-12);
}

#[test]
fn a_mirror_image_is_reported_and_a_proper_rotation_returned() {
    let mut rng = rng(5);
    let truth = random_isometry(&mut rng, 500.0);
    let points = random_points(&mut rng, 30, Point3::origin(), 1000.0);
    let pairs = mirror_z(&pairs_through(&truth, 1.0, &points));
    for estimator in [&Kabsch::new() as &dyn Estimator, &Umeyama::new()] {
        let registration = estimator.estimate(&Problem::new(&pairs)).unwrap();
        assert_proper(&registration);
        let report = registration
            .diagnostics
            .reflection
            .expect("a mirrored frame wants a reflection");
        assert_eq!(report.cause, ReflectionCause::MirrorImage);
        assert!(report.smallest_ratio > 0.05);
        assert!(
            registration.diagnostics.warnings.iter().any(
                |w| matches!(w, Warning::Reflection(r) if r.cause == ReflectionCause::MirrorImage)
            ),
            "{:?}",
            registration.diagnostics.warnings
        );
        // The proper rotation cannot fit a mirror image: the residuals are large.
        assert!(registration.rms() > 10.0);
    }
}

#[test]
fn nearly_planar_data_wanting_a_reflection_is_put_down_to_planarity() {
    let mut rng = rng(6);
    let truth = random_isometry(&mut rng, 500.0);
    // A flat fixture: 400 × 400 wide, ±2 thick.
    let points: Vec<Point3> = (0..25)
        .map(|_| {
            Point3::new(
                rng.random_range(-200.0..200.0),
                rng.random_range(-200.0..200.0),
                rng.random_range(-2.0..2.0),
            )
        })
        .collect();
    let mut pairs = mirror_z(&pairs_through(&Isometry3::identity(), 1.0, &points));
    for pair in pairs.iter_mut() {
        pair.target = truth * pair.target + Vector3::from_fn(|_, _| rng.random_range(-0.05..0.05));
    }
    let registration = Kabsch::new().estimate(&Problem::new(&pairs)).unwrap();
    assert_proper(&registration);
    let report = registration
        .diagnostics
        .reflection
        .expect("reflection wanted");
    assert_eq!(report.cause, ReflectionCause::NearlyPlanar, "{report:?}");
    assert!(
        registration.diagnostics.warnings.iter().any(
            |w| matches!(w, Warning::Reflection(r) if r.cause == ReflectionCause::NearlyPlanar)
        )
    );
}

/// A flat fixture measured in both frames to micrometres (±500 mm, 10 µm of
/// noise across the plane's thickness in each frame): σ₃/σ₁ ≈ (δ/L)² ≈ 4e-10,
/// and about half of such sets want a reflection from the noise alone. Each of
/// them above the exactly-planar cut must be reported as nearly planar, not
/// silently folded — as they were while the cut sat at σ₃/σ₁ = 1e-9; and an
/// exactly planar set, whose σ₃ is rounding, never is.
#[test]
fn a_flat_fixture_measured_to_micrometres_reports_its_noise_driven_reflections() {
    let mut rng = rng(58);
    let mut newly_reported = 0;
    for _ in 0..60 {
        let truth = random_isometry(&mut rng, 500.0);
        let flat = |rng: &mut ChaCha8Rng| Vector3::new(0.0, 0.0, rng.random_range(-0.01..0.01));
        let pairs: Vec<PointPair> = (0..10)
            .map(|_| {
                let point = Point3::new(
                    rng.random_range(-500.0..500.0),
                    rng.random_range(-500.0..500.0),
                    0.0,
                );
                let source = point + flat(&mut rng);
                PointPair::new(source, truth * (point + flat(&mut rng)))
            })
            .collect();
        let registration = Kabsch::new().estimate(&Problem::new(&pairs)).unwrap();
        assert_proper(&registration);
        let fit = fit_moments(&accumulate_moments(&pairs, None));
        let [s1, _, s3] = fit.rotation.singular_values;
        let ratio = s3 / s1;
        let reflection = registration.diagnostics.reflection;
        if fit.rotation.determinant_sign < 0.0 && ratio > EXACTLY_PLANAR_RATIO {
            let report = reflection.expect("reported");
            assert_eq!(report.cause, ReflectionCause::NearlyPlanar, "{report:?}");
            if ratio < 1e-9 {
                newly_reported += 1;
            }
        } else {
            assert!(reflection.is_none(), "σ₃/σ₁ = {ratio:e}: {reflection:?}");
        }
    }
    assert!(newly_reported >= 10, "only {newly_reported} of 60");

    // Exactly planar (a tilted plane, then rounded): the sign of σ₃ is a coin flip
    // of rounding, and nothing is reported.
    for _ in 0..200 {
        let truth = random_isometry(&mut rng, 500.0);
        let (u, v) = (Vector3::new(0.6, 0.8, 0.0), Vector3::new(-0.48, 0.36, 0.8));
        let pairs: Vec<PointPair> = (0..50)
            .map(|_| {
                let source = Point3::from(
                    u * rng.random_range(-500.0..500.0) + v * rng.random_range(-500.0..500.0),
                );
                PointPair::new(source, truth * source)
            })
            .collect();
        let registration = Kabsch::new().estimate(&Problem::new(&pairs)).unwrap();
        assert!(registration.diagnostics.reflection.is_none());
    }
}

#[test]
fn too_few_pairs_and_non_finite_values_are_typed_errors() {
    let pairs = [
        PointPair::from_arrays([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
        PointPair::from_arrays([1.0, 0.0, 0.0], [2.0, 0.0, 0.0]),
        PointPair::from_arrays([0.0, 1.0, 0.0], [1.0, 1.0, 0.0]),
        PointPair::from_arrays([0.0, 0.0, 1.0], [1.0, 0.0, 1.0]),
    ];
    for estimator in [&Kabsch::new() as &dyn Estimator, &Umeyama::new()] {
        for count in 0..3 {
            let error = estimator
                .estimate(&Problem::new(&pairs[..count]))
                .unwrap_err();
            assert!(
                matches!(error, RegistrationError::TooFewPairs { required: 3, got } if got == count),
                "{error:?}"
            );
        }
        for (index, field) in [(0, Field::Source), (3, Field::Target), (2, Field::Source)] {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut broken = pairs;
                match field {
                    Field::Source => broken[index].source.y = bad,
                    _ => broken[index].target.z = bad,
                }
                let error = estimator.estimate(&Problem::new(&broken)).unwrap_err();
                assert!(
                    matches!(error, RegistrationError::NonFinite { index: i, field: f } if i == index && f == field),
                    "{error:?}"
                );
            }
        }
    }
}

#[test]
fn bad_weights_are_typed_errors() {
    let pairs: Vec<PointPair> = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ]
    .iter()
    .map(|&p| PointPair::from_arrays(p, p))
    .collect();
    let estimate =
        |weights: &[f64]| Kabsch::new().estimate(&Problem::new(&pairs).with_weights(weights));
    assert!(matches!(
        estimate(&[1.0, -0.5, 1.0, 1.0]),
        Err(RegistrationError::NegativeWeight { index: 1, .. })
    ));
    assert!(matches!(
        estimate(&[1.0, 1.0, f64::NAN, 1.0]),
        Err(RegistrationError::NonFinite {
            index: 2,
            field: Field::Weight
        })
    ));
    assert!(matches!(
        estimate(&[1.0, 1.0, 1.0, f64::INFINITY]),
        Err(RegistrationError::NonFinite {
            index: 3,
            field: Field::Weight
        })
    ));
    assert!(matches!(
        estimate(&[0.0; 4]),
        Err(RegistrationError::AllWeightsZero { pairs: 4 })
    ));
    assert!(matches!(
        estimate(&[1.0, 0.0, 0.0, 1.0]),
        Err(RegistrationError::TooFewPairs {
            required: 3,
            got: 2
        })
    ));
    assert!(matches!(
        estimate(&[1.0, 1.0, 1.0]),
        Err(RegistrationError::WeightLengthMismatch {
            weights: 3,
            pairs: 4
        })
    ));
    let umeyama =
        Umeyama::new().estimate(&Problem::new(&pairs).with_weights(&[1.0, 1.0, -1.0, 1.0]));
    assert!(matches!(
        umeyama,
        Err(RegistrationError::NegativeWeight { index: 2, .. })
    ));
}

#[test]
fn degenerate_geometry_names_the_frame() {
    let far = Vector3::new(1e6, -2e6, 5e5);
    let triangle = [
        [0.0, 0.0, 0.0],
        [100.0, 0.0, 0.0],
        [0.0, 100.0, 0.0],
        [30.0, 30.0, 40.0],
    ];
    let line = [
        [0.0, 0.0, 0.0],
        [1.0, 2.0, 3.0],
        [2.0, 4.0, 6.0],
        [-5.0, -10.0, -15.0],
    ];
    let spot = [[7.0, 8.0, 9.0]; 4];
    let build = |source: &[[f64; 3]; 4], target: &[[f64; 3]; 4]| -> Vec<PointPair> {
        source
            .iter()
            .zip(target)
            .map(|(s, t)| PointPair::new(Point3::from(*s) + far, Point3::from(*t) - far))
            .collect()
    };
    let cases = [
        (
            build(&spot, &triangle),
            Frame::Source,
            Degeneracy::Coincident,
        ),
        (
            build(&triangle, &spot),
            Frame::Target,
            Degeneracy::Coincident,
        ),
        (
            build(&line, &triangle),
            Frame::Source,
            Degeneracy::Collinear,
        ),
        (
            build(&triangle, &line),
            Frame::Target,
            Degeneracy::Collinear,
        ),
    ];
    for (pairs, frame, kind) in &cases {
        for estimator in [&Kabsch::new() as &dyn Estimator, &Umeyama::new()] {
            let error = estimator.estimate(&Problem::new(pairs)).unwrap_err();
            assert!(
                matches!(error, RegistrationError::Degenerate { frame: f, kind: k, .. } if f == *frame && k == *kind),
                "{}: {error:?}",
                estimator.name()
            );
        }
    }
}

#[test]
fn hot_paths_match_the_estimators() {
    let mut rng = rng(7);
    let truth = random_isometry(&mut rng, 300.0);
    let points = random_points(&mut rng, 50, Point3::new(1e4, 2e4, -3e4), 400.0);
    let mut pairs = pairs_through(&truth, 1.0, &points);
    for pair in pairs.iter_mut() {
        pair.target += Vector3::from_fn(|_, _| rng.random_range(-0.2..0.2));
    }
    let weights: Vec<f64> = (0..pairs.len())
        .map(|_| rng.random_range(0.1..2.0))
        .collect();
    for w in [None, Some(weights.as_slice())] {
        let problem = match w {
            Some(w) => Problem::new(&pairs).with_weights(w),
            None => Problem::new(&pairs),
        };
        let full = Kabsch::new().estimate(&problem).unwrap();
        let fit = kabsch(&pairs, w);
        assert!(fit.is_finite());
        assert!(rotation_error(&fit.target_from_source, &full.target_from_source) < 1e-15);
        assert!(translation_error(&fit.target_from_source, &full.target_from_source) < 1e-10);
        let from_moments = fit_moments(&accumulate_moments(&pairs, w));
        assert!(rotation_error(&from_moments.target_from_source, &full.target_from_source) < 1e-15);

        let similarity = Umeyama::new().estimate(&problem).unwrap();
        let fit = umeyama(&pairs, w);
        assert!(fit.is_finite());
        assert!((fit.scale - similarity.scale).abs() < 1e-14);
        assert!(rotation_error(&fit.target_from_source, &similarity.target_from_source) < 1e-15);
    }
    // Unvalidated input does not panic; the result says it is not finite.
    let fit = kabsch(&pairs[..0], None);
    assert!(!fit.is_finite());
    let mut broken = pairs.clone();
    broken[3].source.x = f64::NAN;
    let fit = kabsch(&broken, None);
    assert!(!fit.is_finite());
    let similarity = umeyama(&[PointPair::from_arrays([1.0; 3], [2.0; 3]); 4], None);
    assert!(
        !similarity.is_finite(),
        "a source without spread has no scale"
    );
}

#[test]
fn the_same_bits_on_any_number_of_threads() {
    let mut rng = rng(8);
    let truth = random_isometry(&mut rng, 300.0);
    let points = random_points(&mut rng, 100_000, Point3::new(1e3, 0.0, 0.0), 1000.0);
    let mut pairs = pairs_through(&truth, 1.0, &points);
    for pair in pairs.iter_mut() {
        pair.target += Vector3::from_fn(|_, _| rng.random_range(-0.5..0.5));
    }
    let weights: Vec<f64> = (0..pairs.len()).map(|i| 1.0 + (i % 5) as f64).collect();
    let problem = Problem::new(&pairs).with_weights(&weights);
    let reference = Kabsch::new()
        .with_parallelism(Parallelism::Sequential)
        .estimate(&problem)
        .unwrap();
    for threads in [1, 2, 3, 8] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        for parallelism in [Parallelism::Auto, Parallelism::Parallel] {
            let result = pool
                .install(|| {
                    Kabsch::new()
                        .with_parallelism(parallelism)
                        .estimate(&problem)
                })
                .unwrap();
            assert_eq!(result, reference, "{threads} threads, {parallelism:?}");
        }
        let similarity = pool.install(|| Umeyama::new().estimate(&problem)).unwrap();
        let sequential = Umeyama::new()
            .with_parallelism(Parallelism::Sequential)
            .estimate(&problem)
            .unwrap();
        assert_eq!(similarity, sequential);
    }
    assert!(rotation_error(&reference.target_from_source, &truth) < 1e-5);
}

#[test]
fn public_data_types_are_serde_send_and_sync() {
    fn assert_data<T: serde::Serialize + serde::de::DeserializeOwned + Send + Sync + Copy>() {}
    assert_data::<Kabsch>();
    assert_data::<Umeyama>();
    assert_data::<RigidFit>();
    assert_data::<SimilarityFit>();
    assert_data::<Parallelism>();
    assert_data::<framereg_estimators::parallel::CrossMoments>();
    assert_data::<framereg_estimators::rotation::RotationFit>();
    assert_data::<framereg_estimators::rotation::SignedSvd>();
    assert_eq!(Kabsch::default(), Kabsch::new());
    assert_eq!(Umeyama::default(), Umeyama::new());
    assert_eq!(RigidFit::default(), RigidFit::identity());
    let shift = Isometry3::from_parts(
        Translation3::new(1.0, 2.0, 3.0),
        UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
    );
    let pairs = pairs_through(
        &shift,
        1.0,
        &[
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
            Point3::new(0.0, 0.0, 1.0),
        ],
    );
    let registration = Kabsch::new().estimate(&Problem::new(&pairs)).unwrap();
    assert_eq!(registration.method, "kabsch");
    assert_eq!(
        Umeyama::new()
            .estimate(&Problem::new(&pairs))
            .unwrap()
            .method,
        "umeyama"
    );
}
