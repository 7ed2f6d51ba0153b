//! The conformance suite every estimator in framereg runs (feature `testkit`).
//!
//! [`conformance`] checks the contract of [`Estimator`] on seeded
//! synthetic data and panics with a message naming the estimator and the property
//! that failed, so it is meant for tests:
//!
//! 1. exact recovery of the identity and of random transforms on noiseless data
//!    (and of a random scale when the method estimates one);
//! 2. swapping source and target gives the inverse;
//! 3. pre-shifting the source composes: pairs `(shift⁻¹ p, q)` give
//!    `target_from_source * shift`;
//! 4. permuting the pairs permutes the residuals and leaves the transform alone;
//! 5. one residual per pair, a mask (when given) of the same length;
//! 6. `TooFewPairs` below `min_pairs`, `NonFinite` naming the pair on NaN, and
//!    `Degenerate` on collinear points;
//! 7. the same problem and seed give bit-identical output;
//! 8. the method runs from several threads at once as `&dyn Estimator`;
//! 9. the cheap [`Estimator::fit`] and `estimate` agree to
//!    the bit (transform, scale, mask, weights, method report), and `fit` gives
//!    the same typed input errors.
//!
//! Every rotation returned is checked to be orthonormal with determinant +1.
//!
//! ```
//! # #[cfg(feature = "testkit")] {
//! // In an estimator crate's tests:
//! // framereg_core::testkit::conformance(&MyEstimator::new());
//! # }
//! ```

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{Degeneracy, Field, Frame, RegistrationError};
use crate::estimator::Estimator;
use crate::math::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use crate::metrics::{orthogonality_defect, rotation_error, translation_error};
use crate::pair::PointPair;
use crate::problem::Problem;
use crate::registration::Registration;

/// Relative tolerance for "exact" recovery on noiseless data.
pub const EXACT_TOLERANCE: f64 = 1e-9;

/// A seeded random rotation, uniform on SO(3) (normalised 4-vector by rejection).
pub fn random_rotation(rng: &mut impl Rng) -> UnitQuaternion {
    loop {
        let q = nalgebra::Quaternion::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let norm = q.norm();
        if norm > 1e-3 && norm <= 1.0 {
            return UnitQuaternion::from_quaternion(q);
        }
    }
}

/// A seeded random rigid transform with translation components in ±`reach`.
pub fn random_isometry(rng: &mut impl Rng, reach: f64) -> Isometry3 {
    let translation = Vector3::new(
        rng.random_range(-reach..reach),
        rng.random_range(-reach..reach),
        rng.random_range(-reach..reach),
    );
    Isometry3::from_parts(Translation3::from(translation), random_rotation(rng))
}

/// `count` seeded random points in a cube of side `size` centred at `center`.
pub fn random_points(rng: &mut impl Rng, count: usize, center: Point3, size: f64) -> Vec<Point3> {
    let half = size / 2.0;
    (0..count)
        .map(|_| {
            center
                + Vector3::new(
                    rng.random_range(-half..half),
                    rng.random_range(-half..half),
                    rng.random_range(-half..half),
                )
        })
        .collect()
}

/// Noiseless pairs `(p, scale · T p)` for the given points.
pub fn pairs_through(
    target_from_source: &Isometry3,
    scale: f64,
    points: &[Point3],
) -> Vec<PointPair> {
    points
        .iter()
        .map(|p| {
            let target =
                target_from_source.rotation * (p * scale) + target_from_source.translation.vector;
            PointPair::new(*p, target)
        })
        .collect()
}

/// Runs the whole suite on `estimator`; panics on the first failure.
pub fn conformance(estimator: &dyn Estimator) {
    let name = estimator.name().to_string();
    assert!(!name.is_empty(), "estimator name must not be empty");
    assert!(
        name.chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-'),
        "{name}: names are kebab-case"
    );
    assert!(
        estimator.min_pairs() >= 3,
        "{name}: a rigid fit needs at least three pairs"
    );
    let mut rng = ChaCha8Rng::seed_from_u64(0xC0FFEE);
    let count = estimator.min_pairs().max(12);

    check_recovery(estimator, &mut rng, count);
    check_inverse(estimator, &mut rng, count);
    check_pre_shift(estimator, &mut rng, count);
    check_permutation(estimator, &mut rng, count);
    check_errors(estimator, &mut rng, count);
    check_determinism_and_threads(estimator, &mut rng, count);
    check_fit_agrees_with_estimate(estimator, &mut rng, count);
}

/// The cheap [`Estimator::fit`] and the rich [`Estimator::estimate`] give the same
/// transform, scale, inlier mask and weights to the bit, on clean and on noisy
/// data, and `fit` gives the same typed errors for too few pairs and a NaN.
fn check_fit_agrees_with_estimate(estimator: &dyn Estimator, rng: &mut ChaCha8Rng, count: usize) {
    let name = estimator.name();
    let truth = random_isometry(rng, 800.0);
    let points = random_points(rng, count, Point3::new(100.0, -50.0, 20.0), 700.0);
    for noise in [0.0, 0.3] {
        let mut pairs = pairs_through(&truth, 1.0, &points);
        for pair in pairs.iter_mut() {
            pair.target += Vector3::new(
                rng.random_range(-noise..=noise),
                rng.random_range(-noise..=noise),
                rng.random_range(-noise..=noise),
            );
        }
        let problem = Problem::new(&pairs).with_seed(7);
        let fit = estimator
            .fit(&problem)
            .unwrap_or_else(|e| panic!("{name}: fit: unexpected error: {e}"));
        let registration = estimate_ok(estimator, &problem, "fit against estimate");
        assert_eq!(
            fit.target_from_source, registration.target_from_source,
            "{name}: fit and estimate give the same transform (noise {noise})"
        );
        assert_eq!(
            fit.scale.to_bits(),
            registration.scale.to_bits(),
            "{name}: same scale"
        );
        assert_eq!(
            fit.inliers, registration.inliers,
            "{name}: same inlier mask"
        );
        assert_eq!(fit.weights, registration.weights, "{name}: same weights");
        assert_eq!(
            fit.report, registration.report,
            "{name}: same method report"
        );
    }
    let pairs = pairs_through(&truth, 1.0, &points);
    let too_few = &pairs[..estimator.min_pairs() - 1];
    assert!(
        matches!(
            estimator.fit(&Problem::new(too_few)),
            Err(RegistrationError::TooFewPairs { .. })
        ),
        "{name}: fit below min_pairs gives TooFewPairs"
    );
    let mut with_nan = pairs.clone();
    with_nan[1].source.y = f64::NAN;
    assert!(
        matches!(
            estimator.fit(&Problem::new(&with_nan)),
            Err(RegistrationError::NonFinite { index: 1, .. })
        ),
        "{name}: fit names the pair with a NaN"
    );
}

fn estimate_ok(estimator: &dyn Estimator, problem: &Problem<'_>, what: &str) -> Registration {
    let registration = estimator
        .estimate(problem)
        .unwrap_or_else(|e| panic!("{}: {what}: unexpected error: {e}", estimator.name()));
    check_shape(estimator, &registration, problem.len(), what);
    registration
}

fn check_shape(estimator: &dyn Estimator, registration: &Registration, pairs: usize, what: &str) {
    let name = estimator.name();
    let rotation = registration
        .target_from_source
        .rotation
        .to_rotation_matrix();
    let defect = orthogonality_defect(rotation.matrix());
    let determinant = rotation.matrix().determinant();
    assert!(
        defect < 1e-12,
        "{name}: {what}: rotation not orthonormal (defect {defect:e})"
    );
    assert!(
        (determinant - 1.0).abs() < 1e-12,
        "{name}: {what}: det R = {determinant}"
    );
    assert_eq!(
        registration.residuals.len(),
        pairs,
        "{name}: {what}: one residual per pair"
    );
    if let Some(mask) = &registration.inliers {
        assert_eq!(mask.len(), pairs, "{name}: {what}: one mask entry per pair");
    }
    if let Some(weights) = &registration.weights {
        assert_eq!(weights.len(), pairs, "{name}: {what}: one weight per pair");
    }
    if !estimator.estimates_scale() {
        assert_eq!(
            registration.scale, 1.0,
            "{name}: {what}: rigid methods report scale 1"
        );
    }
    assert!(registration.scale.is_finite() && registration.scale > 0.0);
}

fn assert_close(
    estimator: &dyn Estimator,
    got: &Isometry3,
    want: &Isometry3,
    spread: f64,
    what: &str,
) {
    let name = estimator.name();
    let rotation = rotation_error(got, want);
    let translation = translation_error(got, want) / spread.max(want.translation.vector.norm());
    assert!(
        rotation < EXACT_TOLERANCE && translation < EXACT_TOLERANCE,
        "{name}: {what}: rotation error {rotation:e} rad, relative translation error \
         {translation:e}\n got {got}\nwant {want}"
    );
}

fn check_recovery(estimator: &dyn Estimator, rng: &mut ChaCha8Rng, count: usize) {
    let size = 1000.0;
    let scale_options: &[f64] = if estimator.estimates_scale() {
        &[1.0, 0.37, 2.5]
    } else {
        &[1.0]
    };
    for trial in 0..6 {
        let truth = if trial == 0 {
            Isometry3::identity()
        } else {
            random_isometry(rng, 2000.0)
        };
        let scale = scale_options[trial % scale_options.len()];
        let points = random_points(rng, count, Point3::new(300.0, -200.0, 100.0), size);
        let pairs = pairs_through(&truth, scale, &points);
        let registration = estimate_ok(estimator, &Problem::new(&pairs), "recovery");
        assert_close(
            estimator,
            &registration.target_from_source,
            &truth,
            size,
            "recovery",
        );
        if estimator.estimates_scale() {
            let error = (registration.scale - scale).abs() / scale;
            assert!(
                error < EXACT_TOLERANCE,
                "{}: scale {} != {scale}",
                estimator.name(),
                registration.scale
            );
        }
        let worst = registration.residuals.iter().copied().fold(0.0, f64::max);
        assert!(
            worst < EXACT_TOLERANCE * size * scale.max(1.0),
            "{}: noiseless residual {worst:e}",
            estimator.name()
        );
    }
}

fn check_inverse(estimator: &dyn Estimator, rng: &mut ChaCha8Rng, count: usize) {
    let truth = random_isometry(rng, 500.0);
    let points = random_points(rng, count, Point3::origin(), 800.0);
    let pairs = pairs_through(&truth, 1.0, &points);
    let swapped: Vec<PointPair> = pairs
        .iter()
        .map(|p| PointPair::new(p.target, p.source))
        .collect();
    let forward = estimate_ok(estimator, &Problem::new(&pairs), "forward");
    let backward = estimate_ok(estimator, &Problem::new(&swapped), "swapped");
    assert_close(
        estimator,
        &backward.target_from_source,
        &forward.target_from_source.inverse(),
        800.0,
        "swapping source and target gives the inverse",
    );
}

fn check_pre_shift(estimator: &dyn Estimator, rng: &mut ChaCha8Rng, count: usize) {
    let truth = random_isometry(rng, 500.0);
    let shift = random_isometry(rng, 300.0);
    let points = random_points(rng, count, Point3::new(-100.0, 50.0, 400.0), 600.0);
    let pairs = pairs_through(&truth, 1.0, &points);
    let shifted: Vec<PointPair> = pairs
        .iter()
        .map(|p| PointPair::new(shift.inverse() * p.source, p.target))
        .collect();
    let registration = estimate_ok(estimator, &Problem::new(&shifted), "pre-shift");
    assert_close(
        estimator,
        &registration.target_from_source,
        &(truth * shift),
        600.0,
        "pre-shifting the source composes",
    );
}

fn check_permutation(estimator: &dyn Estimator, rng: &mut ChaCha8Rng, count: usize) {
    let truth = random_isometry(rng, 500.0);
    let points = random_points(rng, count, Point3::origin(), 1000.0);
    let pairs = pairs_through(&truth, 1.0, &points);
    let order: Vec<usize> = (0..count).rev().collect();
    let permuted: Vec<PointPair> = order.iter().map(|&i| pairs[i]).collect();
    let original = estimate_ok(estimator, &Problem::new(&pairs), "original order");
    let reordered = estimate_ok(estimator, &Problem::new(&permuted), "permuted");
    assert_close(
        estimator,
        &reordered.target_from_source,
        &original.target_from_source,
        1000.0,
        "permutation invariance",
    );
    for (k, &i) in order.iter().enumerate() {
        let (a, b) = (reordered.residuals[k], original.residuals[i]);
        assert!(
            (a - b).abs() <= EXACT_TOLERANCE * 1000.0,
            "{}: residual of pair {i} moved with the pair: {a} vs {b}",
            estimator.name()
        );
    }
}

fn check_errors(estimator: &dyn Estimator, rng: &mut ChaCha8Rng, count: usize) {
    let name = estimator.name();
    let truth = random_isometry(rng, 100.0);
    let points = random_points(rng, count, Point3::origin(), 100.0);
    let pairs = pairs_through(&truth, 1.0, &points);

    let too_few = &pairs[..estimator.min_pairs() - 1];
    let error = estimator.estimate(&Problem::new(too_few)).err();
    assert!(
        matches!(error, Some(RegistrationError::TooFewPairs { .. })),
        "{name}: below min_pairs gives TooFewPairs, got {error:?}"
    );

    let mut with_nan = pairs.clone();
    with_nan[1].target.z = f64::NAN;
    let error = estimator.estimate(&Problem::new(&with_nan)).err();
    assert!(
        matches!(
            error,
            Some(RegistrationError::NonFinite {
                index: 1,
                field: Field::Target
            })
        ),
        "{name}: NaN at pair 1 gives NonFinite naming it, got {error:?}"
    );

    let line: Vec<Point3> = (0..count)
        .map(|i| Point3::new(i as f64 * 10.0, 2.0 * i as f64, -(i as f64)))
        .collect();
    let collinear = pairs_through(&truth, 1.0, &line);
    let error = estimator.estimate(&Problem::new(&collinear)).err();
    assert!(
        matches!(
            error,
            Some(RegistrationError::Degenerate {
                kind: Degeneracy::Collinear,
                frame: Frame::Source,
                ..
            })
        ),
        "{name}: collinear points give Degenerate, got {error:?}"
    );
}

fn check_determinism_and_threads(estimator: &dyn Estimator, rng: &mut ChaCha8Rng, count: usize) {
    let truth = random_isometry(rng, 500.0);
    let points = random_points(rng, count, Point3::origin(), 1000.0);
    let mut pairs = pairs_through(&truth, 1.0, &points);
    for pair in pairs.iter_mut() {
        pair.target += Vector3::new(
            rng.random_range(-0.5..0.5),
            rng.random_range(-0.5..0.5),
            rng.random_range(-0.5..0.5),
        );
    }
    let problem = Problem::new(&pairs).with_seed(42);
    let first = estimate_ok(estimator, &problem, "determinism");
    let second = estimate_ok(estimator, &problem, "determinism");
    assert_eq!(
        first,
        second,
        "{}: same problem and seed give the same bits",
        estimator.name()
    );
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4)
            .map(|_| scope.spawn(|| estimator.estimate(&problem).map(|r| r.target_from_source)))
            .collect();
        for handle in handles {
            let result = handle.join().expect("estimator panicked on another thread");
            assert_eq!(
                result.ok(),
                Some(first.target_from_source),
                "{}: same result from every thread",
                estimator.name()
            );
        }
    });
}
