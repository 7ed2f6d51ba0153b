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
    let mut svd = m.svd(true, true);
    svd.sort_by_singular_values();
    let u = svd.u?;
    let v_t = svd.v_t?;
    let s = svd.singular_values;
    let d = (u * v_t).determinant();
    let fix = Matrix3::from_diagonal(&[1.0, 1.0, d.signum()].into());
    let r = u * fix * v_t;
    Some(Projection {
        rotation: rotation_from_matrix(&r),
        singular_values: [s[0], s[1], s[2]],
        determinant: m.determinant(),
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
