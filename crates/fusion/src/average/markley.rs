//! [`Markley`]: the quaternion eigenvector mean.
//!
//! ```text
//! K = Σ ŵₖ qₖ qₖᵀ  (4×4),     q̄ = the eigenvector of K's largest eigenvalue
//! ```
//!
//! (F. L. Markley, Y. Cheng, J. L. Crassidis, Y. Oshman, "Averaging quaternions",
//! J. Guidance, Control, and Dynamics 30(4), 1193–1197, 2007, Eq. 13.)
//! `q qᵀ = (−q)(−q)ᵀ`, so the mean ignores the sign of each quaternion — no
//! hemisphere alignment is needed, unlike the normalised sum `Σ ±qₖ / ‖Σ ±qₖ‖`,
//! which collapses when signs alternate. Because
//! `‖R(q) − R(p)‖_F² = 8 (1 − (q·p)²)`, maximising `q̄ᵀ K q̄` is minimising the
//! chordal cost: this is the same rotation as [`Chordal`](super::Chordal), through
//! different algebra (a test checks they agree to 1e-13 rad). The translation is
//! the weighted arithmetic mean.

use framereg_core::{Isometry3, Translation3, UnitQuaternion};
use nalgebra::{Matrix4, Quaternion, SymmetricEigen};
use serde::{Deserialize, Serialize};

use super::{Average, Averager, Prepared, Sample};
use crate::error::FusionError;
use crate::warning::Warning;

/// Above this λ₂/λ₁ the mean rotation is reported as poorly determined.
const NEARLY_EQUAL: f64 = 1.0 - 1e-9;

/// Markley et al.'s quaternion eigenvector mean.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Markley;

impl Markley {
    /// The registry name, `"markley"`.
    pub const NAME: &'static str = "markley";

    /// The quaternion eigenvector mean.
    ///
    /// ```
    /// use framereg_core::{Isometry3, UnitQuaternion, Vector3};
    /// use framereg_fusion::average::{Averager, Markley, Sample};
    /// let q = UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.3, 0.0));
    /// // The same rotation written with both quaternion signs:
    /// let minus = UnitQuaternion::new_unchecked(-q.into_inner());
    /// let samples = [q, minus].map(|r| Sample::new(Isometry3::from_parts(Default::default(), r)));
    /// let mean = Markley::new().average(&samples, None)?;
    /// assert!(mean.target_from_source.rotation.angle_to(&q) < 1e-15);
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    pub fn new() -> Self {
        Self
    }
}

impl Averager for Markley {
    fn name(&self) -> &str {
        Self::NAME
    }

    fn average(&self, samples: &[Sample], weights: Option<&[f64]>) -> Result<Average, FusionError> {
        let prepared = Prepared::new(samples, weights)?;
        let mut k = Matrix4::zeros();
        for (t, w) in prepared.transforms.iter().zip(&prepared.weights) {
            let q = t.rotation.quaternion().coords;
            k += q * q.transpose() * *w;
        }
        let eigen = SymmetricEigen::new(k);
        let mut order: Vec<usize> = (0..4).collect();
        order.sort_by(|&a, &b| eigen.eigenvalues[b].total_cmp(&eigen.eigenvalues[a]));
        let top = eigen.eigenvectors.column(order[0]).into_owned();
        let q = UnitQuaternion::new_normalize(Quaternion::from(top));
        let mean = Isometry3::from_parts(Translation3::from(prepared.mean_translation()), q);
        let mut average = prepared.finish(Self::NAME, mean, prepared.geometric_scale(), 0);
        let (l1, l2) = (eigen.eigenvalues[order[0]], eigen.eigenvalues[order[1]]);
        if l1 > 0.0 && l2 / l1 > NEARLY_EQUAL {
            average
                .warnings
                .push(Warning::NearlyEqualEigenvalues { ratio: l2 / l1 });
        }
        Ok(average)
    }
}
