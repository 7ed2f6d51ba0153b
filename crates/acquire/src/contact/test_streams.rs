//! The estimator and the synthetic wrench streams that the contact tests share.

use framereg_core::{Point3, Vector3};

use super::CopEstimator;
use crate::cop::CopSolver;
use crate::noise::SensorNoise;
use crate::plane::ContactPlane;
use crate::wrench::{Wrench, WrenchSample};

pub(super) fn estimator() -> CopEstimator {
    CopEstimator::new(
        CopSolver::new(ContactPlane::horizontal(10.0).unwrap()),
        SensorNoise::new(0.05, 2.0).unwrap(),
    )
}

/// A stream at `rate` Hz with presses `(start, end, force, point)`.
pub(super) fn stream(
    rate: f64,
    duration: f64,
    presses: &[(f64, f64, f64, Point3)],
) -> Vec<WrenchSample> {
    let n = (duration * rate).round() as usize;
    (0..n)
        .map(|i| {
            let t = i as f64 / rate;
            let press = presses.iter().find(|(a, b, _, _)| (*a..*b).contains(&t));
            let wrench = match press {
                Some((_, _, f, p)) => Wrench::from_point_force(p, Vector3::new(0.0, 0.0, -f)),
                None => Wrench::from_components([0.01, 0.0, -0.2, 0.0, 0.0, 0.0]),
            };
            WrenchSample::new(t, wrench)
        })
        .collect()
}
