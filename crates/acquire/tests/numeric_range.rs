//! `cop` over the numeric range (issue 17): forces far beyond any force plate's
//! (a unit gone wrong, a glitch) give a typed error that names the force and
//! the range, never a NaN point or a misleading "0.00° from the plate".

use framereg_acquire::AcquireError;
use framereg_acquire::contact::{ContactDetection, CopEstimator};
use framereg_acquire::cop::{CopSolver, MAX_FORCE};
use framereg_acquire::noise::SensorNoise;
use framereg_acquire::plane::ContactPlane;
use framereg_acquire::wrench::{Wrench, WrenchSample};
use framereg_core::{Point3, Vector3};

const POINT: Point3 = Point3::new(12.0, -7.0, 10.0);

/// One press of `force` newtons at [`POINT`] on the plate `z = 10`, 500 Hz.
fn press(force: f64) -> Vec<WrenchSample> {
    (0..500)
        .map(|i| {
            let t = i as f64 * 0.002;
            let f = if (0.2..0.8).contains(&t) { force } else { 0.0 };
            let wrench = Wrench::from_point_force(&POINT, Vector3::new(0.0, 0.0, -f));
            WrenchSample::new(t, wrench)
        })
        .collect()
}

fn estimator(force: f64) -> CopEstimator {
    let detection = ContactDetection::new()
        .with_forces(force * 0.1, force * 0.05)
        .unwrap();
    CopEstimator::new(
        CopSolver::new(ContactPlane::horizontal(10.0).unwrap()),
        SensorNoise::new(0.05, 2.0).unwrap(),
    )
    .with_detection(detection)
}

#[test]
fn forces_up_to_the_limit_are_located_exactly_with_finite_figures() {
    for force in [1.0, 1e3, 1e9, 1e30, MAX_FORCE] {
        let outcomes = estimator(force).estimate_all(&press(force)).unwrap();
        assert_eq!(outcomes.len(), 1, "{force:e}");
        let estimate = outcomes[0]
            .result
            .as_ref()
            .unwrap_or_else(|e| panic!("{force:e}: {e}"));
        let fit = &estimate.fit;
        assert!(
            (fit.point - POINT).norm() < 1e-9,
            "{force:e}: {:?}",
            fit.point
        );
        assert!(fit.covariance.iter().all(|c| c.is_finite()), "{force:e}");
        assert!(fit.mean_normal_force.is_finite());
        assert!((fit.median_plate_angle - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
    }
}

/// The reported case: 1e300 N gave "the force is 0.00° from the plate" (its
/// norm overflowed), and 1e100 N a NaN point. Beyond [`MAX_FORCE`] the force is
/// refused for what it is.
#[test]
fn forces_beyond_the_limit_are_refused_naming_the_force() {
    // (f64::MAX itself is refused earlier: its moment p × F overflows.)
    for force in [MAX_FORCE * 4.0, 1e100, 1e200, 1e300, 1e305] {
        let wrench = Wrench::from_point_force(&POINT, Vector3::new(0.0, 0.0, -force));
        let solver = CopSolver::new(ContactPlane::horizontal(10.0).unwrap());
        let error = solver.check(&wrench).unwrap_err();
        assert!(
            matches!(error, AcquireError::ForceOutOfRange { force: f, .. } if (f - force).abs() <= 1e-15 * force),
            "{force:e}: {error:?}"
        );
        let message = error.to_string();
        assert!(message.contains("newtons"), "{message}");
        let outcomes = estimator(1.0).estimate_all(&press(force)).unwrap();
        assert_eq!(outcomes.len(), 1);
        let error = outcomes[0].result.as_ref().unwrap_err();
        assert!(
            matches!(error, AcquireError::ForceOutOfRange { .. }),
            "{force:e}: {error:?}"
        );
    }
}
