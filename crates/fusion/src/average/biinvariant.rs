//! [`BiInvariant`]: the bi-invariant (group exponential) mean on SE(3).
//!
//! ```text
//! M̄ solves  Σ ŵₖ Log(M̄⁻¹ Tₖ) = 0
//! iterate   ξ = Σ ŵₖ Log(M⁻¹ Tₖ),  M ← M Exp(ξ)   until ‖ξ‖ small
//! ```
//!
//! with the SE(3) `Exp`/`Log` of [`se3`](crate::se3) (ξ ordered `[ω; ν]`). This is
//! the exponential barycentre of V. Arsigny & X. Pennec ("Exponential barycenters
//! of the canonical Cartan connection and invariant means on Lie groups", in
//! *Matrix Information Geometry*, Springer 2012; X. Pennec & V. Arsigny, same
//! volume, §4.2), as implemented by Sophus (`average.hpp`, `iterativeMean`) and
//! manif (`average_biinvariant`). It is the only mean here that is invariant under
//! a change of *both* frames: averaging `G Tₖ H` gives `G M̄ H`, so it does not
//! depend on where either origin is. Started from the chordal mean it converges
//! in a few iterations; it exists and is unique for inputs close enough together
//! (rotations within π/2).

use framereg_core::Isometry3;
use serde::{Deserialize, Serialize};

use super::chordal::chordal_mean;
use super::{Average, Averager, Convergence, Prepared, Sample};
use crate::error::FusionError;
use crate::se3::{Vector6, rotation_part, se3_exp, se3_log, translation_part};

/// The bi-invariant group mean of SE(3).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BiInvariant {
    convergence: Convergence,
}

impl BiInvariant {
    /// The registry name, `"biinvariant"`.
    pub const NAME: &'static str = "biinvariant";

    /// The bi-invariant mean with the default [`Convergence`].
    ///
    /// ```
    /// use framereg_core::{Isometry3, Vector3};
    /// use framereg_fusion::average::{Averager, BiInvariant, Sample};
    /// let a = Isometry3::new(Vector3::new(100.0, 0.0, 0.0), Vector3::z() * 0.1);
    /// let b = Isometry3::new(Vector3::new(0.0, 100.0, 0.0), Vector3::z() * -0.1);
    /// let h = Isometry3::new(Vector3::new(5.0, -3.0, 2.0), Vector3::new(0.3, 0.1, -0.2));
    /// let mean = BiInvariant::new().average(&[a.into(), b.into()], None)?;
    /// // Moving the source frame moves the mean with it (right invariance):
    /// let moved = BiInvariant::new().average(&[(a * h).into(), (b * h).into()], None)?;
    /// let expected = mean.target_from_source * h;
    /// assert!((moved.target_from_source.translation.vector - expected.translation.vector).norm() < 1e-10);
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    pub fn new() -> Self {
        Self {
            convergence: Convergence::new(),
        }
    }

    /// The same with other stopping rules.
    #[must_use]
    pub fn with_convergence(mut self, convergence: Convergence) -> Self {
        self.convergence = convergence;
        self
    }
}

impl Averager for BiInvariant {
    fn name(&self) -> &str {
        Self::NAME
    }

    fn average(&self, samples: &[Sample], weights: Option<&[f64]>) -> Result<Average, FusionError> {
        self.convergence.validate()?;
        let prepared = Prepared::new(samples, weights)?;
        let mut mean: Isometry3 = chordal_mean(&prepared, Self::NAME)?.target_from_source;
        let scale = prepared.geometric_scale();
        let length = prepared.length_scale();
        let tolerance = self.convergence.tolerance;
        let mut last_step = f64::INFINITY;
        for iteration in 1..=self.convergence.max_iterations {
            let inverse = mean.inverse();
            let mut step = Vector6::zeros();
            for (t, w) in prepared.transforms.iter().zip(&prepared.weights) {
                step += se3_log(&(inverse * t)) * *w;
            }
            mean *= se3_exp(&step);
            let (rotation_step, translation_step) =
                (rotation_part(&step).norm(), translation_part(&step).norm());
            last_step = rotation_step.max(translation_step / length);
            if rotation_step < tolerance && translation_step < tolerance * length {
                return Ok(prepared.finish(Self::NAME, mean, scale, iteration));
            }
        }
        Err(FusionError::NotConverged {
            method: Self::NAME.into(),
            iterations: self.convergence.max_iterations,
            last_step,
            best: Box::new(prepared.finish(
                Self::NAME,
                mean,
                scale,
                self.convergence.max_iterations,
            )),
        })
    }
}
