//! Seeded layouts and noise shared by the uncertainty tests.

#![allow(dead_code)]

use framereg_core::{Isometry3, Matrix3, Point3, PointPair, Vector3};
use framereg_uncertainty::PointCovariance;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// A seeded generator.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// `n` points uniform in a box of half-width `half` around `center`.
pub fn layout(rng: &mut ChaCha8Rng, n: usize, center: [f64; 3], half: [f64; 3]) -> Vec<Point3> {
    (0..n)
        .map(|_| {
            Point3::new(
                center[0] + half[0] * rng.random_range(-1.0..1.0),
                center[1] + half[1] * rng.random_range(-1.0..1.0),
                center[2] + half[2] * rng.random_range(-1.0..1.0),
            )
        })
        .collect()
}

/// A work-cell-like transform: a turn about an oblique axis and a shift.
pub fn cell_transform() -> Isometry3 {
    Isometry3::new(
        Vector3::new(2426.6, 209.9, -598.0),
        Vector3::new(0.1, -0.2, 0.56),
    )
}

/// Exact pairs `(p, T p)`.
pub fn exact_pairs(points: &[Point3], target_from_source: &Isometry3) -> Vec<PointPair> {
    points
        .iter()
        .map(|p| PointPair::new(*p, target_from_source * p))
        .collect()
}

/// A standard normal 3-vector.
pub fn normal3(rng: &mut ChaCha8Rng) -> Vector3 {
    Vector3::new(
        rng.sample(StandardNormal),
        rng.sample(StandardNormal),
        rng.sample(StandardNormal),
    )
}

/// A random rotation matrix.
pub fn random_rotation(rng: &mut ChaCha8Rng) -> Matrix3 {
    let axis = normal3(rng);
    *nalgebra::Rotation3::new(axis).matrix()
}

/// `R diag(d) Rᵀ`.
pub fn rotated_diagonal(rotation: &Matrix3, diagonal: [f64; 3]) -> Matrix3 {
    rotation * Matrix3::from_diagonal(&Vector3::from(diagonal)) * rotation.transpose()
}

/// Anisotropic per-point covariances: a robot-like error in the source frame
/// (elongated, a different orientation per point) and a tracker-like one in the
/// target frame (elongated along the line of sight).
pub fn anisotropic_covariances(rng: &mut ChaCha8Rng, n: usize) -> Vec<PointCovariance> {
    let line_of_sight = random_rotation(rng);
    (0..n)
        .map(|i| {
            let robot = rotated_diagonal(&random_rotation(rng), [0.09, 0.01, 0.0025]);
            let tracker = rotated_diagonal(&line_of_sight, [0.0004, 0.0004, 0.0036]);
            PointCovariance::new(i, robot, tracker).expect("valid by construction")
        })
        .collect()
}
