//! Shared data for the robust-estimator tests: the accuracy set (pairs in
//! a 1 m cube, in millimetres, 0.1 mm noise, a fraction of gross outliers; the
//! generator is `framereg_bench::scenario::Contaminated::shuffled`) and the
//! reference fit (Kabsch on the true inliers).

#![allow(dead_code)]

use std::ops::{Deref, DerefMut};

use framereg_bench::scenario;
use framereg_core::{Estimator, Isometry3, Point3, Registration};
use framereg_estimators::Kabsch;

/// Side of the cube the points fill (mm).
pub const CUBE: f64 = scenario::CUBE_SIDE;
/// Per-axis standard deviation of the measurement noise (mm).
pub const NOISE: f64 = scenario::NOISE_SIGMA;
/// Outliers are at least this far from where they belong (mm): "gross".
pub const GROSS: f64 = scenario::GROSS_MISS;

/// A synthetic registration problem with known truth: `truth`, `pairs` and
/// `inliers` (`true` for the pairs that are not outliers) of the scenario.
pub struct Contaminated(scenario::Contaminated);

impl Contaminated {
    /// `count` pairs, a fraction `outlier_ratio` of them gross outliers whose target
    /// is the image of a uniform point of the cube (a seat docked in the wrong
    /// place), the rest with Gaussian noise of `NOISE` per axis on the target.
    pub fn new(count: usize, outlier_ratio: f64, seed: u64) -> Self {
        Self(scenario::Contaminated::shuffled(count, outlier_ratio, seed))
    }

    /// Kabsch on the true inliers: what a robust method should return.
    pub fn reference(&self) -> Registration {
        let chosen = self.inlier_pairs();
        Kabsch::new()
            .estimate(&framereg_core::Problem::new(&chosen))
            .unwrap()
    }
}

impl Deref for Contaminated {
    type Target = scenario::Contaminated;

    fn deref(&self) -> &Self::Target {
        &self.0
    }
}

impl DerefMut for Contaminated {
    fn deref_mut(&mut self) -> &mut Self::Target {
        &mut self.0
    }
}

/// How far apart two transforms are: the angle between their rotations (rad) and
/// the distance between their images of the cube's centre (mm).
pub fn distance(a: &Isometry3, b: &Isometry3) -> (f64, f64) {
    let centre = Point3::new(CUBE / 2.0, CUBE / 2.0, CUBE / 2.0);
    (
        a.rotation.angle_to(&b.rotation),
        (a * centre - b * centre).norm(),
    )
}
