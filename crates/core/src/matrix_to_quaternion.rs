//! [`quaternion_of_rotation`]: a rotation matrix as a unit quaternion, the one
//! conversion every crate of the workspace uses, so that the same rotation gets the
//! same quaternion (with `w ≥ 0`) whichever method produced it.

use crate::math::{Matrix3, UnitQuaternion};

/// The unit quaternion `q = (w, x, y, z)`, `w ≥ 0`, of a rotation matrix `R`, by
/// Shepperd's (1978) method.
///
/// The four numbers `4w² = 1 + r₀₀ + r₁₁ + r₂₂`, `4x² = 1 + r₀₀ − r₁₁ − r₂₂`,
/// `4y² = 1 − r₀₀ + r₁₁ − r₂₂`, `4z² = 1 − r₀₀ − r₁₁ + r₂₂` sum to 4, so the
/// largest, `a = 4q_k²`, is at least 1; the off-diagonal sums and differences give
/// `4 q_k q_j` for the other three components (`r₂₁ − r₁₂ = 4wx`,
/// `r₀₁ + r₁₀ = 4xy`, …). Dividing those by `4 q_k = 2√a` is then well
/// conditioned at every angle, 180° included (where `w = 0` and the trace-based
/// formula alone would divide by zero). All four components come from one vector
/// of candidates times `√a / (2a)`, the root and the division side by side. For a
/// rotation matrix orthogonal to rounding, `|q| = 1` to rounding
/// (the same contract as nalgebra's `UnitQuaternion::from_rotation_matrix`, which
/// takes three divisions after the root and branches on the trace).
///
/// ```
/// use framereg_core::{Rotation3, Vector3};
/// use framereg_core::quaternion_of_rotation;
/// let half_turn = Rotation3::from_axis_angle(&Vector3::y_axis(), std::f64::consts::PI);
/// let q = quaternion_of_rotation(half_turn.matrix());
/// assert!(q.w.abs() < 1e-16 && (q.j - 1.0).abs() < 1e-16);
/// ```
#[inline]
pub fn quaternion_of_rotation(rotation: &Matrix3) -> UnitQuaternion {
    let m = |r: usize, c: usize| rotation[(r, c)];
    let (d0, d1, d2) = (m(0, 0), m(1, 1), m(2, 2));
    // 4 q_k q_j for k ≠ j.
    let wx = m(2, 1) - m(1, 2);
    let wy = m(0, 2) - m(2, 0);
    let wz = m(1, 0) - m(0, 1);
    let xy = m(0, 1) + m(1, 0);
    let xz = m(0, 2) + m(2, 0);
    let yz = m(1, 2) + m(2, 1);
    // For each pivot k, 4 q_k² and the candidate 4 q_k q (as [w, x, y, z]).
    let (aw, ax, ay, az) = (
        1.0 + d0 + d1 + d2,
        1.0 + d0 - d1 - d2,
        1.0 - d0 + d1 - d2,
        1.0 - d0 - d1 + d2,
    );
    let candidates = [
        (aw, [aw, wx, wy, wz]),
        (ax, [wx, ax, xy, xz]),
        (ay, [wy, xy, ay, yz]),
        (az, [wz, xz, yz, az]),
    ];
    let larger = |p: (f64, [f64; 4]), q: (f64, [f64; 4])| if q.0 > p.0 { q } else { p };
    let (a, vector) = larger(
        larger(candidates[0], candidates[1]),
        larger(candidates[2], candidates[3]),
    );
    // q = vector / (2√a) = vector · √a / (2a), signed so that w ≥ 0.
    let factor = (a.sqrt() * (0.5 / a)).copysign(vector[0]);
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
        vector[0] * factor,
        vector[1] * factor,
        vector[2] * factor,
        vector[3] * factor,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Rotation3, Vector3};

    /// Shepperd's quaternion agrees with nalgebra's (up to the sign of `q`) and maps
    /// back to the matrix, at every angle and for every pivot: random rotations,
    /// half turns about many axes, and the identity.
    #[test]
    fn quaternion_of_rotation_matches_nalgebra_at_every_angle() {
        let mut rotations: Vec<Rotation3> = Vec::new();
        for i in 0..2000 {
            let f = f64::from(i);
            let axis = Vector3::new((0.7 * f).sin(), (1.3 * f).cos(), (2.9 * f).sin() + 0.1);
            let angle = std::f64::consts::PI * (f / 1999.0);
            rotations.push(Rotation3::from_axis_angle(
                &nalgebra::Unit::new_normalize(axis),
                angle,
            ));
            let half = Rotation3::from_axis_angle(
                &nalgebra::Unit::new_normalize(axis),
                std::f64::consts::PI,
            );
            rotations.push(half);
        }
        rotations.push(Rotation3::identity());
        let mut pivots = [0usize; 4];
        let (mut worst_norm, mut worst_reference_norm) = (0.0f64, 0.0f64);
        let (mut worst_back, mut worst_reference_back) = (0.0f64, 0.0f64);
        for rotation in &rotations {
            let q = quaternion_of_rotation(rotation.matrix());
            let reference = UnitQuaternion::from_rotation_matrix(rotation);
            let agreement = q.coords.dot(&reference.coords).abs();
            assert!(
                (agreement - 1.0).abs() < 1e-15,
                "{rotation}: {q} vs {reference}"
            );
            assert!(q.w >= 0.0);
            worst_norm = worst_norm.max((q.coords.norm() - 1.0).abs());
            worst_reference_norm = worst_reference_norm.max((reference.coords.norm() - 1.0).abs());
            let back = q.to_rotation_matrix();
            worst_back = worst_back.max((back.matrix() - rotation.matrix()).abs().max());
            worst_reference_back = worst_reference_back.max(
                (reference.to_rotation_matrix().matrix() - rotation.matrix())
                    .abs()
                    .max(),
            );
            let c = q.coords;
            let largest = (0..4)
                .max_by(|&a, &b| c[a].abs().total_cmp(&c[b].abs()))
                .unwrap();
            pivots[largest] += 1;
        }
        assert!(
            pivots.iter().all(|&count| count > 100),
            "every pivot used: {pivots:?}"
        );
        // Measured: |q| within 4.4e-16 of 1 (nalgebra 3.3e-16), back to the matrix
        // within 1.05e-15 (nalgebra 1.08e-15).
        assert!(
            worst_norm < 3.0 * f64::EPSILON,
            "{worst_norm:e} vs {worst_reference_norm:e}"
        );
        assert!(
            worst_back < 1.5e-15,
            "{worst_back:e} vs {worst_reference_back:e}"
        );
    }
}
