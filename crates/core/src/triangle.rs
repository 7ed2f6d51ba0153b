//! [`TriangleGeometry`]: how good a three-point registration's triangle is.

use serde::{Deserialize, Serialize};

use crate::math::Point3;

/// The shape of the triangle p1 p2 p3 that the paper's 3-point method builds its
/// intermediate frame on. The method trusts p1 and the direction p1→p2 fully and
/// uses p3 only for the plane, so a short side p1p2 or a p3 close to the line p1p2
/// makes the frame's axes sensitive to noise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TriangleGeometry {
    /// Indices of the three pairs used, in the order p1, p2, p3.
    pub indices: [usize; 3],
    /// |p2 − p1|, |p3 − p1|, |p3 − p2| (the caller's unit).
    pub side_lengths: [f64; 3],
    /// The smallest interior angle, degrees.
    pub smallest_angle_deg: f64,
    /// Distance of p3 from the line through p1 and p2 (the caller's unit).
    pub p3_distance_from_line: f64,
}

/// The index of the side (`side_lengths` order) that is shorter than the other
/// two by a relative 10⁻⁶, in a triangle whose angles are all at least about
/// 10⁻³ rad (twice its area at least 10⁻³ of the longest side squared) and whose
/// figures are far from overflow and underflow; `None` otherwise. There the
/// angle opposite it is the smallest one by far more than its rounding error
/// (about 10⁻¹³ relative), so no other angle need be computed to find it.
fn clearly_shortest_side(side_lengths: &[f64; 3], twice_area: f64) -> Option<usize> {
    const MARGIN: f64 = 1.0 + 1e-6;
    let longest = side_lengths.iter().copied().fold(0.0_f64, f64::max);
    let comfortable = (1e-100..1e100).contains(&longest)
        && side_lengths.iter().all(|s| (1e-100..1e100).contains(s))
        && twice_area >= 1e-3 * longest * longest;
    if !comfortable {
        return None;
    }
    let shortest = (0..3).min_by(|&a, &b| side_lengths[a].total_cmp(&side_lengths[b]))?;
    (0..3)
        .filter(|&other| other != shortest)
        .all(|other| side_lengths[other] >= MARGIN * side_lengths[shortest])
        .then_some(shortest)
}

impl TriangleGeometry {
    /// The geometry of the triangle `points`, which are pairs `indices` of a problem.
    ///
    /// ```
    /// use framereg_core::{Point3, TriangleGeometry};
    /// let triangle = TriangleGeometry::of(
    ///     [0, 1, 2],
    ///     [Point3::origin(), Point3::new(150.0, 0.0, 0.0), Point3::new(0.0, 150.0, 0.0)],
    /// );
    /// assert!((triangle.smallest_angle_deg - 45.0).abs() < 1e-12);
    /// assert!((triangle.p3_distance_from_line - 150.0).abs() < 1e-12);
    /// ```
    pub fn of(indices: [usize; 3], points: [Point3; 3]) -> Self {
        let [p1, p2, p3] = points;
        let side_lengths = [(p2 - p1).norm(), (p3 - p1).norm(), (p3 - p2).norm()];
        let angle = |at: Point3, a: Point3, b: Point3| {
            let (u, v) = (a - at, b - at);
            u.cross(&v).norm().atan2(u.dot(&v)).to_degrees()
        };
        let base = p2 - p1;
        let twice_area = base.cross(&(p3 - p1)).norm();
        let smallest_angle_deg = match clearly_shortest_side(&side_lengths, twice_area) {
            // The smallest angle lies opposite the shortest side (the law of
            // sines): one arctangent instead of three, the same bits (the 3-point
            // fit builds this per call, the Monte Carlo per trial).
            Some(2) => angle(p1, p2, p3),
            Some(1) => angle(p2, p1, p3),
            Some(_) => angle(p3, p1, p2),
            None => [angle(p1, p2, p3), angle(p2, p1, p3), angle(p3, p1, p2)]
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min),
        };
        let p3_distance_from_line = if side_lengths[0] > 0.0 {
            twice_area / side_lengths[0]
        } else {
            side_lengths[1]
        };
        Self {
            indices,
            side_lengths,
            smallest_angle_deg,
            p3_distance_from_line,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vector3;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The smallest angle as it was always computed: all three, the least.
    fn smallest_of_all_three(points: [Point3; 3]) -> f64 {
        let [p1, p2, p3] = points;
        let angle = |at: Point3, a: Point3, b: Point3| {
            let (u, v) = (a - at, b - at);
            u.cross(&v).norm().atan2(u.dot(&v)).to_degrees()
        };
        [angle(p1, p2, p3), angle(p2, p1, p3), angle(p3, p1, p2)]
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn the_one_arctangent_gives_the_bits_of_all_three() {
        let mut rng = ChaCha8Rng::seed_from_u64(15);
        let mut shortcuts = 0;
        for trial in 0..20_000 {
            // Spreads from 1e-3 to 1e3, some triangles nearly flat, some
            // isosceles (two equal sides: no shortcut) and some equilateral.
            let size = 10f64.powi(rng.random_range(-3..=3));
            let mut point = || {
                Point3::new(
                    rng.random_range(-size..size),
                    rng.random_range(-size..size),
                    rng.random_range(-size..size),
                )
            };
            let mut points = [point(), point(), point()];
            match trial % 4 {
                1 => {
                    points[2] =
                        points[0] + (points[1] - points[0]) * 0.5 + Vector3::z() * size * 1e-4
                }
                2 => points[2] = points[0] + (points[1] - points[0]) * 0.5 + Vector3::z() * size,
                3 => {
                    points = [
                        Point3::new(0.0, 0.0, 0.0),
                        Point3::new(size, 0.0, 0.0),
                        Point3::new(0.5 * size, 0.75f64.sqrt() * size, 0.0),
                    ]
                }
                _ => {}
            }
            let geometry = TriangleGeometry::of([0, 1, 2], points);
            let side_lengths = geometry.side_lengths;
            let twice_area = (points[1] - points[0])
                .cross(&(points[2] - points[0]))
                .norm();
            shortcuts += usize::from(clearly_shortest_side(&side_lengths, twice_area).is_some());
            assert_eq!(
                geometry.smallest_angle_deg.to_bits(),
                smallest_of_all_three(points).to_bits(),
                "{points:?}"
            );
        }
        // Most random triangles take the shortcut (the test exercises it).
        assert!(shortcuts > 8_000, "{shortcuts}");
    }
}
