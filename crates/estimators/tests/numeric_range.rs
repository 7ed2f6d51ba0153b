//! The whole numeric range (issue 17): noiseless data is recovered exactly from
//! spreads of 1e-150 to 1e150, with any uniform weight scale; outside the range
//! the answer is a typed error saying so. The reported cases are here by name.

use framereg_core::scaling::SUPPORTED_SPREAD;
use framereg_core::{
    Estimator, Frame, Isometry3, Point3, PointPair, Problem, Registration, RegistrationError,
    Vector3,
};
use framereg_estimators::registry::{create, methods};
use framereg_estimators::three_point::three_point_transform;
use framereg_estimators::userframe::reference_from_user_frame;
use framereg_estimators::{Horn, Kabsch, ThreePoint, Umeyama};

/// Six well-spread, non-coplanar points (a few hundred units wide).
const SOURCE: [[f64; 3]; 6] = [
    [0.0, 0.0, 0.0],
    [150.0, 0.0, 10.0],
    [0.0, 150.0, -5.0],
    [80.0, 60.0, 200.0],
    [-120.0, 40.0, 90.0],
    [30.0, -70.0, 20.0],
];

/// The transform, with its translation multiplied by `factor`.
fn truth(factor: f64) -> Isometry3 {
    Isometry3::new(
        Vector3::new(600.0, 150.0, -20.0) * factor,
        Vector3::new(1.0, 2.0, 3.0).normalize() * 0.7,
    )
}

/// [`SOURCE`] times `factor` and its exact images under [`truth`]`(factor)`.
fn pairs(factor: f64) -> Vec<PointPair> {
    SOURCE
        .iter()
        .map(|&s| {
            let p = Point3::from(s) * factor;
            PointPair::new(p, truth(factor) * p)
        })
        .collect()
}

/// The factors of the supported range the tests walk through.
const FACTORS: [f64; 13] = [
    1e-150, 1e-140, 1e-120, 1e-100, 1e-90, 1e-50, 1e-3, 1.0, 1e50, 1e90, 1e100, 1e120, 1e150,
];

/// Exact recovery: rotation within 1e-12 rad, translation and residuals within
/// 1e-12 relative, a proper orthonormal rotation, no warning.
fn assert_exact(registration: &Registration, factor: f64, what: &str) {
    let expected = truth(factor);
    let rotation = registration.target_from_source.rotation;
    let error = rotation.angle_to(&expected.rotation);
    assert!(
        error < 1e-12,
        "{what} at {factor:e}: rotation off by {error:e}"
    );
    let matrix = rotation.to_rotation_matrix().into_inner();
    assert!(((matrix.transpose() * matrix) - nalgebra::Matrix3::identity()).norm() < 1e-14);
    assert!(
        (matrix.determinant() - 1.0).abs() < 1e-14,
        "{what} at {factor:e}"
    );
    let t = registration.target_from_source.translation.vector;
    let relative = (t - expected.translation.vector).norm() / expected.translation.vector.norm();
    assert!(
        relative < 1e-12,
        "{what} at {factor:e}: translation off by {relative:e}"
    );
    assert!(
        registration.rms() / factor < 1e-12 && registration.rms().is_finite(),
        "{what} at {factor:e}: rms {:e}",
        registration.rms()
    );
    assert!(
        registration.diagnostics.warnings.is_empty(),
        "{what} at {factor:e}: {:?}",
        registration.diagnostics.warnings
    );
}

/// The methods without a parameter in length units.
fn unit_free_methods() -> Vec<Box<dyn Estimator>> {
    [
        "kabsch",
        "umeyama",
        "horn",
        "three-point",
        "minimax",
        "l1",
        "irls",
    ]
    .iter()
    .map(|name| create(name, &[]).unwrap())
    .collect()
}

#[test]
fn every_unit_free_method_recovers_noiseless_data_from_1e_minus_150_to_1e150() {
    for estimator in unit_free_methods() {
        for factor in FACTORS {
            let pairs = pairs(factor);
            let registration = estimator
                .estimate(&Problem::new(&pairs))
                .unwrap_or_else(|e| panic!("{} at {factor:e}: {e}", estimator.name()));
            assert_exact(&registration, factor, estimator.name());
            if estimator.estimates_scale() {
                assert!((registration.scale - 1.0).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn the_cheap_fit_is_exact_over_the_range_too() {
    let estimators: [&dyn Estimator; 4] =
        [&Kabsch::new(), &Umeyama::new(), &Horn, &ThreePoint::new()];
    for estimator in estimators {
        for factor in FACTORS {
            let pairs = pairs(factor);
            let fit = estimator.fit(&Problem::new(&pairs)).unwrap();
            let expected = truth(factor);
            assert!(fit.is_finite());
            assert!(fit.target_from_source.rotation.angle_to(&expected.rotation) < 1e-12);
            let t = fit.target_from_source.translation.vector;
            let relative =
                (t - expected.translation.vector).norm() / expected.translation.vector.norm();
            assert!(
                relative < 1e-12,
                "{} at {factor:e}: {relative:e}",
                estimator.name()
            );
        }
    }
}

/// The reported cases: `three-point` gave a NaN matrix near 1e-120 and a
/// "rotation" 0.5·R of determinant 0.125 near 1e100.
#[test]
fn three_point_is_exact_near_1e_minus_120_and_1e100() {
    for factor in [1e-120, 1e100] {
        let pairs = pairs(factor);
        let source = [0, 1, 2].map(|i| pairs[i].source);
        let target = [0, 1, 2].map(|i| pairs[i].target);
        let transform = three_point_transform(source, target).unwrap();
        let matrix = transform.rotation.to_rotation_matrix().into_inner();
        assert!((matrix.determinant() - 1.0).abs() < 1e-14, "{factor:e}");
        assert!(transform.rotation.angle_to(&truth(factor).rotation) < 1e-12);
        let registration = ThreePoint::new().estimate(&Problem::new(&pairs)).unwrap();
        assert_exact(&registration, factor, "three-point");
        let triangle = registration.triangle().unwrap();
        assert!(
            (triangle.side_lengths[0] / factor - (150f64.powi(2) + 100.0).sqrt()).abs() < 1e-9,
            "{factor:e}: {:?}",
            triangle.side_lengths
        );
    }
}

/// The reported case: `userframe` printed NaN angles near 1e-90.
#[test]
fn userframe_is_exact_near_1e_minus_90_and_1e90() {
    for factor in [1e-150, 1e-90, 1.0, 1e90, 1e150] {
        let [p1, p2, p3] = [[100.0, 0.0, 50.0], [250.0, 0.0, 50.0], [180.0, 90.0, 50.0]]
            .map(|p| Point3::from(p) * factor);
        let frame = reference_from_user_frame(p1, p2, p3).unwrap();
        let matrix = frame.rotation.to_rotation_matrix().into_inner();
        assert!(matrix.iter().all(|x| x.is_finite()), "{factor:e}");
        assert!((frame.rotation.angle() - 0.0).abs() < 1e-15, "{factor:e}");
        assert_eq!(frame.translation.vector, p1.coords);
    }
}

/// Just outside the range least squares lost four digits without an error;
/// now every method says the spread is out of range, and in which frame.
#[test]
fn spreads_outside_the_range_are_a_typed_error_for_every_method() {
    assert_eq!(*SUPPORTED_SPREAD.start(), 1e-154);
    for factor in [1e-160, 1e-170, 1e160, 1e170] {
        let pairs = pairs(factor);
        for method in methods() {
            let estimator = create(&method.name, &[]).unwrap();
            let error = estimator.estimate(&Problem::new(&pairs)).unwrap_err();
            assert!(
                matches!(error, RegistrationError::OutOfRange { frame: Frame::Source, extent }
                    if extent > factor && extent < 1e3 * factor),
                "{} at {factor:e}: {error:?}",
                method.name
            );
            assert!(error.to_string().contains("outside the range"));
        }
    }
}

fn weighted(factor: f64, weights: &[f64], estimator: &dyn Estimator) -> Registration {
    let pairs = pairs(factor);
    estimator
        .estimate(&Problem::new(&pairs).with_weights(weights))
        .unwrap_or_else(|e| panic!("{} with {weights:?}: {e}", estimator.name()))
}

/// Uniform weights of 1e-320 (subnormal) lost seven digits silently; of 1e300
/// they overflowed into false reflection warnings. Any uniform weight scale
/// now gives the unweighted answer.
#[test]
fn uniform_weights_of_any_scale_give_the_unweighted_answer() {
    for estimator in unit_free_methods() {
        let unweighted = estimator.estimate(&Problem::new(&pairs(1.0))).unwrap();
        for weight in [1e-320, 5e-324, 1e-300, 1e-150, 1e150, 1e300, 1.7e308] {
            let registration = weighted(1.0, &[weight; 6], estimator.as_ref());
            assert_exact(&registration, 1.0, estimator.name());
            assert!(registration.diagnostics.reflection.is_none());
            let drift = registration
                .target_from_source
                .rotation
                .angle_to(&unweighted.target_from_source.rotation);
            assert!(
                drift < 1e-13,
                "{} with {weight:e}: {drift:e}",
                estimator.name()
            );
        }
    }
}

/// One weight of 1e300 among ones was blamed on the point spread ("coincident"
/// or "spread out of range"): the fit is exact and carries no warning.
#[test]
fn one_huge_weight_among_ones_is_not_blamed_on_the_spread() {
    for estimator in unit_free_methods() {
        if ["minimax", "l1"].contains(&estimator.name()) {
            // Their cone-program solver works to a relative tolerance: a typed
            // error names the weights instead of a silently wrong rotation.
            let mut weights = [1.0; 6];
            weights[2] = 1e300;
            let pairs = pairs(1.0);
            let error = estimator
                .estimate(&Problem::new(&pairs).with_weights(&weights))
                .unwrap_err();
            assert!(
                matches!(
                    error,
                    RegistrationError::WeightRange {
                        heaviest: 2,
                        lightest: 0,
                        ..
                    }
                ),
                "{error:?}"
            );
            continue;
        }
        for factor in [1e-100, 1.0, 1e100] {
            for heavy in [0, 2, 5] {
                let mut weights = [1.0; 6];
                weights[heavy] = 1e300;
                let registration = weighted(factor, &weights, estimator.as_ref());
                assert_exact(&registration, factor, estimator.name());
            }
        }
    }
}

/// The robust methods with a length parameter (a threshold, a noise bound, a
/// fixed scale), given or taken from the data, whose minimal-sample checks take
/// fourth powers of the coordinates.
fn length_scaled_methods() -> Vec<Box<dyn Estimator>> {
    ["ransac", "gnc", "irls"]
        .iter()
        .map(|name| create(name, &[]).unwrap())
        .collect()
}

/// RANSAC found no consensus on exact data at spreads of 0.15 and 1e-50, and
/// GNC (and RANSAC) called every minimal sample flat at spreads of 1e100 and
/// beyond (the fourth powers of the shape test overflowed): they now run in
/// scaled lengths and recover noiseless data over the whole range, through
/// `estimate` and through the cheap `fit`.
#[test]
fn robust_methods_recover_noiseless_data_over_the_whole_range() {
    // 5.5e-4: a spread of 0.15 (the largest coordinate difference).
    let factors = FACTORS.iter().copied().chain([5.5e-4]);
    for factor in factors {
        let pairs = pairs(factor);
        for estimator in length_scaled_methods() {
            let name = estimator.name();
            let registration = estimator
                .estimate(&Problem::new(&pairs))
                .unwrap_or_else(|e| panic!("{name} at {factor:e}: {e}"));
            assert_exact(&registration, factor, name);
            assert_eq!(
                registration
                    .inliers
                    .as_ref()
                    .map(|m| m.iter().filter(|&&i| i).count()),
                Some(6),
                "{name} at {factor:e}"
            );
            let threshold = registration.extra()["threshold"];
            assert!(
                threshold > 0.0 && threshold < factor,
                "{name} at {factor:e}: threshold {threshold:e} is not in the data's unit"
            );
            let fit = estimator.fit(&Problem::new(&pairs)).unwrap();
            let rotation = fit.target_from_source.rotation;
            assert!(
                rotation.angle_to(&truth(factor).rotation) < 1e-12,
                "{name} {factor:e}"
            );
            let t = fit.target_from_source.translation.vector;
            let expected = truth(factor).translation.vector;
            assert!(
                (t - expected).norm() / expected.norm() < 1e-12,
                "{name} {factor:e}"
            );
        }
    }
}

/// A threshold, noise bound or fixed scale given in the data's unit is scaled
/// with the coordinates: at 1e-100 and 1e100 a bound of 1e-3 of the spread
/// keeps every pair and is reported as given.
#[test]
fn a_given_length_parameter_is_scaled_with_the_data() {
    for factor in [1e-100, 1e-50, 1.0, 1e50, 1e100] {
        let pairs = pairs(factor);
        let bound = 0.1 * factor;
        for (name, key) in [
            ("ransac", "threshold"),
            ("gnc", "noise-bound"),
            ("irls", "scale"),
        ] {
            let params = [(key.to_string(), bound.to_string())];
            let estimator = create(name, &params).unwrap();
            let registration = estimator
                .estimate(&Problem::new(&pairs))
                .unwrap_or_else(|e| panic!("{name} at {factor:e}: {e}"));
            assert_exact(&registration, factor, name);
            let reported = if name == "irls" {
                registration.extra()["scale"]
            } else {
                registration.extra()["threshold"]
            };
            assert_eq!(reported, bound, "{name} at {factor:e}");
        }
    }
}

/// IRLS and GNC report their own weights (in [0, 1]); weights of 1e300 on
/// every pair used to come back multiplied by the power of two they were
/// scaled by. GNC keeps every pair of exact data at weight 1; IRLS's kernel
/// weights of residuals at rounding level lie in (0, 1].
#[test]
fn robust_weights_stay_in_zero_to_one_whatever_the_weight_scale() {
    for factor in [1e-100, 1.0, 1e100] {
        let pairs = pairs(factor);
        for name in ["gnc", "irls"] {
            let estimator = create(name, &[]).unwrap();
            for weight in [1e-300, 1e300] {
                let weights = [weight; 6];
                let problem = Problem::new(&pairs).with_weights(&weights);
                let registration = estimator.estimate(&problem).unwrap();
                assert_exact(&registration, factor, name);
                let fit = estimator.fit(&problem).unwrap();
                for reported in [registration.weights.unwrap(), fit.weights.unwrap()] {
                    let expected = |w: f64| match name {
                        "gnc" => (w - 1.0).abs() < 1e-9,
                        _ => w > 0.0 && w <= 1.0,
                    };
                    assert!(
                        reported.iter().all(|&w| expected(w)),
                        "{name} at {factor:e} with {weight:e}: {reported:?}"
                    );
                }
            }
        }
    }
}

/// One weight of 1e300 among ones made RANSAC and IRLS call the others' points
/// coincident (their own shape checks judged the raw weights), and at spreads of
/// 1e±100 RANSAC and GNC called every sample flat: exact now.
#[test]
fn one_huge_weight_among_ones_is_exact_for_the_robust_methods() {
    for estimator in length_scaled_methods() {
        for factor in [1e-100, 1.0, 1e100] {
            for heavy in [0, 2, 5] {
                let mut weights = [1.0; 6];
                weights[heavy] = 1e300;
                let registration = weighted(factor, &weights, estimator.as_ref());
                assert_exact(&registration, factor, estimator.name());
            }
        }
    }
}

/// Data already in the comfortable range is computed as given: the same bits
/// as before the scaling existed (here: the same as the kernel's own answer,
/// which never scales).
#[test]
fn comfortable_data_is_not_rescaled() {
    let pairs = pairs(1.0);
    let fit = Kabsch::new().fit(&Problem::new(&pairs)).unwrap();
    let moments = framereg_estimators::parallel::accumulate_moments(&pairs, None);
    let kernel = framereg_estimators::kernels::kabsch_from_moments(&moments);
    assert_eq!(fit.target_from_source, kernel.target_from_source);
    let scale = framereg_core::scaling::ProblemScale::of(&Problem::new(&pairs), true);
    assert!(scale.comfortable && scale.is_identity());
}
