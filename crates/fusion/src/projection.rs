//! The nearest rotation to a 3×3 matrix: the projection that turns an arithmetic
//! mean of rotations (or any linear map) back into a rotation.
//!
//! For `M = U Σ Vᵀ` (singular values σ₁ ≥ σ₂ ≥ σ₃ ≥ 0),
//!
//! ```text
//! polar(M) = argmax_{R ∈ SO(3)} tr(Rᵀ M) = argmin_{R ∈ SO(3)} ‖R − M‖_F
//!          = U diag(1, 1, det(U Vᵀ)) Vᵀ
//! ```
//!
//! The `diag(1, 1, det(U Vᵀ))` factor is the determinant fix: without it a matrix
//! with `det M < 0` projects onto a reflection. The projection is unique when
//! `rank M ≥ 2` and, if `det M < 0`, `σ₂ > σ₃` (Hartley, Trumpf, Dai & Li,
//! "Rotation averaging", IJCV 103, 2013, §5; Moakher, SIAM J. Matrix Anal. Appl.
//! 24(1), 2002; Kabsch 1976 for the same fix in point registration).

use framereg_core::scaling::{COMFORTABLE, power_of_two_reciprocal};
use framereg_core::{Matrix3, UnitQuaternion};
use serde::{Deserialize, Serialize};

/// Below this σ₂/σ₁ the projection is not unique (the input is nearly rank one).
pub const RANK_DEFICIENT_RATIO: f64 = 1e-9;

/// The nearest rotation to a matrix, with what the projection saw.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Projection {
    /// `polar(M)`, the nearest rotation.
    pub rotation: UnitQuaternion,
    /// The singular values σ₁ ≥ σ₂ ≥ σ₃ of `M`.
    pub singular_values: [f64; 3],
    /// `det M` (negative when the determinant fix flipped the last axis).
    pub determinant: f64,
}

impl Projection {
    /// Whether the projection is unique: `σ₂/σ₁` above [`RANK_DEFICIENT_RATIO`],
    /// and `σ₂ > σ₃` when `det M < 0`.
    pub fn is_unique(&self) -> bool {
        let [s1, s2, s3] = self.singular_values;
        s1 > 0.0
            && s2 / s1 > RANK_DEFICIENT_RATIO
            && (self.determinant >= 0.0 || (s2 - s3) / s1 > RANK_DEFICIENT_RATIO)
    }
}

/// Projects `m` onto SO(3): `U diag(1, 1, det(U Vᵀ)) Vᵀ`.
///
/// Returns `None` only when `m` has a non-finite entry.
///
/// ```
/// use framereg_core::{Matrix3, UnitQuaternion, Vector3};
/// use framereg_fusion::projection::nearest_rotation;
/// let r = UnitQuaternion::from_scaled_axis(Vector3::new(0.2, -0.4, 1.0));
/// // Shrink the rotation (as averaging does): the projection restores it.
/// let shrunk = r.to_rotation_matrix().into_inner() * 0.97;
/// let projection = nearest_rotation(&shrunk).unwrap();
/// assert!(projection.rotation.angle_to(&r) < 1e-14);
/// assert!(projection.is_unique());
/// // A reflection projects onto a rotation, not onto itself.
/// let mirror = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
/// let fixed = nearest_rotation(&mirror).unwrap();
/// assert!((fixed.rotation.to_rotation_matrix().matrix().determinant() - 1.0).abs() < 1e-15);
/// ```
pub fn nearest_rotation(m: &Matrix3) -> Option<Projection> {
    if !m.iter().all(|v| v.is_finite()) {
        return None;
    }
    // The polar factor of c·M is that of M for any c > 0. A matrix whose
    // largest entry is far from 1 is decomposed as 2^k·M, with k bringing that
    // entry near 1 (exact), so that the SVD's sums of squares neither overflow
    // nor underflow: a finite matrix near 1e308 had given NaN singular values
    // and a panic in nalgebra's sort (found by fuzzing the averagers). Within
    // the comfortable range nothing is scaled and the bits are as before.
    let largest = m.amax();
    let (to_scaled, from_scaled) = if largest > 0.0 && !COMFORTABLE.contains(&largest) {
        let factor = power_of_two_reciprocal(largest);
        (factor, 1.0 / factor)
    } else {
        (1.0, 1.0)
    };
    let scaled = m * to_scaled;
    let mut svd = scaled.svd(true, true);
    if !svd.singular_values.iter().all(|s| s.is_finite()) {
        return None;
    }
    svd.sort_by_singular_values();
    let u = svd.u?;
    let v_t = svd.v_t?;
    let s = svd.singular_values * from_scaled;
    let d = (u * v_t).determinant();
    let fix = Matrix3::from_diagonal(&[1.0, 1.0, d.signum()].into());
    let r = u * fix * v_t;
    Some(Projection {
        rotation: rotation_from_matrix(&r),
        singular_values: [s[0], s[1], s[2]],
        // Its sign is what the projection's uniqueness reads; taken on the
        // scaled matrix it overflows to ±∞ at worst, never to NaN.
        determinant: scaled.determinant() * from_scaled.powi(3),
    })
}

/// The unit quaternion of a matrix that is a rotation to rounding (no iterative
/// re-orthogonalisation: `UnitQuaternion::from_matrix` starts at the identity and
/// iterates, which is neither needed nor exact here).
pub(crate) fn rotation_from_matrix(r: &Matrix3) -> UnitQuaternion {
    let q = framereg_core::quaternion_of_rotation(r);
    UnitQuaternion::new_normalize(q.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;
    use framereg_core::Vector3;

    #[test]
    fn a_finite_matrix_near_the_top_or_bottom_of_the_range_projects_without_panic() {
        // Found by fuzzing the averagers: nalgebra's SVD of a finite matrix near
        // 1e308 gave NaN singular values, and its sort panicked.
        let r = UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.2, 0.9));
        // A subnormal matrix keeps only about 14 bits of each entry, so its
        // rotation is recovered to about 1e-4 rad; the others to rounding.
        for (size, tolerance) in [
            (1e308, 1e-12),
            (1.7e308, 1e-12),
            (1e-300, 1e-12),
            (5e-320, 1e-3),
        ] {
            let m = r.to_rotation_matrix().into_inner() * size;
            let projection = nearest_rotation(&m).expect("a finite matrix projects");
            assert!(
                projection.rotation.angle_to(&r) < tolerance,
                "size {size:e}"
            );
            let matrix = projection.rotation.to_rotation_matrix().into_inner();
            assert!((matrix.transpose() * matrix - Matrix3::identity()).norm() < 1e-14);
            assert!((matrix.determinant() - 1.0).abs() < 1e-14);
            // det M itself underflows to 0 at 1e-300 (as it did before), but is
            // never negative or NaN for a rotation.
            assert!(projection.determinant >= 0.0, "size {size:e}");
        }
        // Entries at the very top of the range, of both signs.
        let extreme = Matrix3::new(
            f64::MAX,
            -f64::MAX,
            0.0,
            f64::MAX,
            f64::MAX,
            0.0,
            0.0,
            0.0,
            f64::MAX,
        );
        let projection = nearest_rotation(&extreme).expect("a finite matrix projects");
        let matrix = projection.rotation.to_rotation_matrix().into_inner();
        assert!((matrix.determinant() - 1.0).abs() < 1e-14);
        assert!(!projection.determinant.is_nan());
    }

    #[test]
    fn projection_of_a_rotation_is_itself() {
        let r = UnitQuaternion::from_scaled_axis(Vector3::new(1.0, 2.0, -0.5));
        let p = nearest_rotation(&r.to_rotation_matrix().into_inner()).unwrap();
        assert!(p.rotation.angle_to(&r) < 1e-15);
        assert!((p.determinant - 1.0).abs() < 1e-14);
    }

    #[test]
    fn rank_one_is_flagged() {
        let m = Vector3::new(1.0, 2.0, 3.0) * Vector3::new(0.0, 1.0, 0.0).transpose();
        let p = nearest_rotation(&m).unwrap();
        assert!(!p.is_unique());
    }

    #[test]
    fn non_finite_gives_none() {
        let mut m = Matrix3::identity();
        m[(1, 2)] = f64::NAN;
        assert!(nearest_rotation(&m).is_none());
    }
}
