//! The averagers over the whole numeric range (issue 17): translations from
//! 1e-150 to 1e150 and weights of any uniform scale (1e-320 to 1e308) give the
//! same mean as ordinary ones. `average --weights 1e308,1e308` returned the
//! identity: the weights summed to infinity and normalised to zero.

use framereg_core::{Isometry3, Point3, Vector3};
use framereg_fusion::average::{self, Averager, Sample, Workspace, WorkspaceMean};

/// Every method of the registry that needs nothing but the samples, and the
/// workspace mean over a box scaled like the translations.
fn methods(factor: f64) -> Vec<Box<dyn Averager>> {
    let mut methods: Vec<Box<dyn Averager>> = average::methods()
        .iter()
        .filter(|m| !m.details.needs_covariance && m.name != "workspace")
        .map(|m| average::create(&m.name, &[]).unwrap())
        .collect();
    methods.push(Box::new(WorkspaceMean::new(Workspace::from_box(
        Point3::new(-1.0, -1.0, -1.0) * factor,
        Point3::new(1.0, 1.0, 1.0) * factor,
    ))));
    methods
}

/// Three registrations: one rotation about z, translations 100, 200 and 300
/// along x (times `factor`) — every mean is the rotation and 200 · factor.
fn samples(factor: f64) -> Vec<Sample> {
    [100.0, 200.0, 300.0]
        .iter()
        .map(|&x| {
            Sample::new(Isometry3::new(
                Vector3::new(x, 50.0, -20.0) * factor,
                Vector3::z() * 0.5,
            ))
        })
        .collect()
}

fn assert_mean(samples: &[Sample], weights: Option<&[f64]>, factor: f64, method: &dyn Averager) {
    let mean = method
        .average(samples, weights)
        .unwrap_or_else(|e| panic!("{} at {factor:e} with {weights:?}: {e}", method.name()));
    let t = mean.target_from_source.translation.vector;
    let expected = Vector3::new(200.0, 50.0, -20.0) * factor;
    let relative = (t - expected).norm() / expected.norm();
    assert!(
        relative < 1e-12,
        "{} at {factor:e} with {weights:?}: {t:?}",
        method.name()
    );
    let angle = mean.target_from_source.rotation.angle();
    assert!(
        (angle - 0.5).abs() < 1e-12,
        "{}: angle {angle}",
        method.name()
    );
    assert_eq!(mean.scale, 1.0);
}

#[test]
fn every_averager_keeps_its_digits_from_1e_minus_150_to_1e150() {
    for factor in [1e-150, 1e-100, 1e-50, 1.0, 1e50, 1e100, 1e150] {
        for method in methods(factor) {
            assert_mean(&samples(factor), None, factor, method.as_ref());
        }
    }
}

#[test]
fn uniform_weights_of_any_scale_give_the_unweighted_mean() {
    for weight in [5e-324, 1e-320, 1e-300, 1.0, 1e300, 1e308, f64::MAX] {
        for method in methods(1.0) {
            assert_mean(&samples(1.0), Some(&[weight; 3]), 1.0, method.as_ref());
        }
    }
}

#[test]
fn two_weights_of_1e308_are_not_the_identity() {
    let two = &samples(1.0)[..2];
    for method in methods(1.0) {
        let mean = method.average(two, Some(&[1e308, 1e308])).unwrap();
        let t = mean.target_from_source.translation.vector;
        assert!((t.x - 150.0).abs() < 1e-9, "{}: {t:?}", method.name());
        assert!((mean.target_from_source.rotation.angle() - 0.5).abs() < 1e-12);
        // The reported spread is finite and the same as with unit weights.
        let unit = method.average(two, Some(&[1.0, 1.0])).unwrap();
        assert!(mean.spread.rms_translation.is_finite());
        assert!((mean.spread.rms_translation - unit.spread.rms_translation).abs() < 1e-9);
    }
}

/// Covariance fusion multiplied each information matrix by its raw weight:
/// weights near 1e308 overflowed the sum ("not positive definite"). The
/// weights are scaled by a power of two and the fused covariance scaled back:
/// the same mean, and the covariance of unit weights divided by the weight.
#[test]
fn covariance_fusion_with_weights_near_the_top_of_the_range() {
    let fusion = average::create("covariance", &[]).unwrap();
    // Variances of 0.1: information of 10, so that weights of 1e308 overflowed
    // the sum (3e309) without the scaling; the fused covariance, 3e-310, is a
    // subnormal number that still holds 45 bits.
    let with_covariance = |factor: f64| -> Vec<Sample> {
        samples(factor)
            .into_iter()
            .map(|s| {
                let mut covariance = nalgebra::Matrix6::<f64>::identity() * 0.1;
                covariance[(0, 4)] = 0.01;
                covariance[(4, 0)] = 0.01;
                s.with_covariance(covariance)
            })
            .collect()
    };
    // (Translations of 1e100 with standard deviations of 0.3 are a singular
    // system whatever the weights: the rotation–translation coupling of the
    // SE(3) Jacobians is 1e100 times the rotation's own information.)
    for factor in [1e-100, 1e-3, 1.0] {
        let inputs = with_covariance(factor);
        let unit = fusion
            .average(&inputs, Some(&[1.0; 3]))
            .unwrap_or_else(|e| panic!("unit weights at {factor:e}: {e}"));
        let unit_covariance = unit.covariance.unwrap();
        for weight in [1e300, 1e308, f64::MAX] {
            let mean = fusion
                .average(&inputs, Some(&[weight; 3]))
                .unwrap_or_else(|e| panic!("{weight:e} at {factor:e}: {e}"));
            assert_mean(&inputs, Some(&[weight; 3]), factor, fusion.as_ref());
            let covariance = mean.covariance.unwrap();
            assert!(covariance.iter().all(|c| c.is_finite()));
            let relative = (covariance * weight - unit_covariance).norm() / unit_covariance.norm();
            assert!(relative < 1e-12, "{weight:e} at {factor:e}: {relative:e}");
        }
        // One weight of 1e308 among ones: the heavy sample's information dominates.
        let mean = fusion.average(&inputs, Some(&[1.0, 1e308, 1.0])).unwrap();
        let t = mean.target_from_source.translation.vector;
        let expected = Vector3::new(200.0, 50.0, -20.0) * factor;
        assert!((t - expected).norm() / expected.norm() < 1e-12, "{t:?}");
        assert!(mean.covariance.unwrap().iter().all(|c| c.is_finite()));
    }
}
