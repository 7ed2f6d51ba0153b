//! The unit-free degeneracy test of a minimal sample: a triangle's shape.
//!
//! Three pairs fix a rotation only if their points span a triangle in both
//! frames. How well they fix it depends on the triangle's *shape*, the ratio of
//! its smallest height to its longest side, not on its size or on the noise:
//! a triangle whose height is a thousandth of its longest side is flat whether it
//! is measured in metres or in micrometres. (Comparing the height with the
//! inlier threshold, as this crate once did, made the test depend on the unit:
//! with a threshold of 1 on data in metres every sample of a 2 m trajectory was
//! "degenerate", and RANSAC reported a consensus of 0 inliers.)

use framereg_core::{Point3, PointPair};

/// A triangle whose smallest height is at most this fraction of its longest
/// side counts as flat (unit-free). A rotation fitted to it is fixed about its
/// long side only to about `noise / height`: at 1e-3, a thousand times worse
/// than along the sides. Such samples are skipped before solving; flatter ones
/// than this are not worth a hypothesis, rounder ones are scored.
pub const MIN_TRIANGLE_SHAPE: f64 = 1e-3;

/// Whether the triangle `a b c` is flat: its smallest height (twice its area
/// over its longest side) at most `shape` times its longest side. Non-finite
/// or coincident triangles count as flat.
///
/// ```
/// use framereg_core::Point3;
/// use framereg_estimators::robust::shape::{MIN_TRIANGLE_SHAPE, is_flat};
/// let (a, b) = (Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0));
/// assert!(is_flat(&a, &b, &Point3::new(0.5, 1e-4, 0.0), MIN_TRIANGLE_SHAPE));
/// assert!(!is_flat(&a, &b, &Point3::new(0.5, 0.1, 0.0), MIN_TRIANGLE_SHAPE));
/// // The same shapes in micrometres: the same answers.
/// let um = |p: Point3| Point3::from(p.coords * 1e6);
/// assert!(is_flat(&um(a), &um(b), &um(Point3::new(0.5, 1e-4, 0.0)), MIN_TRIANGLE_SHAPE));
/// ```
pub fn is_flat(a: &Point3, b: &Point3, c: &Point3, shape: f64) -> bool {
    let (u, v, w) = (b - a, c - a, c - b);
    let longest_squared = u.norm_squared().max(v.norm_squared()).max(w.norm_squared());
    let twice_area_squared = u.cross(&v).norm_squared();
    // height² = (2·area)² / longest², compared with (shape · longest)²; not
    // `Greater` is also true for NaN and for a coincident triangle (0 ≤ 0).
    twice_area_squared.partial_cmp(&(shape * shape * longest_squared * longest_squared))
        != Some(std::cmp::Ordering::Greater)
}

/// Whether a minimal sample is flat ([`is_flat`] at [`MIN_TRIANGLE_SHAPE`]) in
/// either frame.
pub fn is_flat_sample(sample: &[PointPair; 3]) -> bool {
    let [a, b, c] = sample;
    is_flat(&a.source, &b.source, &c.source, MIN_TRIANGLE_SHAPE)
        || is_flat(&a.target, &b.target, &c.target, MIN_TRIANGLE_SHAPE)
}
