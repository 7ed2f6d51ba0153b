//! [`Karcher`]: the geodesic L2 (Karcher / Fréchet) mean on SO(3) × R³.
//!
//! ```text
//! R̄ = argmin_{R ∈ SO(3)} Σ ŵₖ d∠(R, Rₖ)²,   d∠(R, S) = ‖Log(Rᵀ S)‖ (the rotation angle)
//! iterate  r = Σ ŵₖ Log(Rᵀ Rₖ),  R ← R Exp(r)   until ‖r‖ < tolerance
//! t̄ = Σ ŵₖ tₖ
//! ```
//!
//! The fixed-point iteration is Hartley, Trumpf, Dai & Li, "Rotation averaging",
//! IJCV 103, 2013, Alg. 1 (after Manton 2004); started from the chordal mean it
//! typically converges in 3–5 iterations for spreads of a few degrees. The mean is
//! unique and the iteration converges when all rotations lie in an open ball of
//! radius π/2 (Hartley et al. §6); wider inputs get a
//! [`Warning::WideSpread`](crate::Warning::WideSpread).
//!
//! Invariance: the geodesic distance is bi-invariant, so the rotation mean is
//! left- and right-invariant; the translation mean is left-invariant only (as
//! for [`Chordal`](super::Chordal)).

use framereg_core::{Isometry3, Translation3, Vector3};
use serde::{Deserialize, Serialize};

use super::chordal::chordal_mean;
use super::{Average, Averager, Convergence, Prepared, Sample};
use crate::error::FusionError;
use crate::se3::{so3_exp, so3_log};

/// The geodesic L2 mean of the rotations, with the arithmetic mean translation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Karcher {
    convergence: Convergence,
}

impl Karcher {
    /// The registry name, `"karcher"`.
    pub const NAME: &'static str = "karcher";

    /// The Karcher mean with the default [`Convergence`] (100 iterations, 1e-12 rad).
    ///
    /// ```
    /// use framereg_core::{Isometry3, Vector3};
    /// use framereg_fusion::average::{Averager, Karcher, Sample};
    /// // Rotations about one axis: the geodesic mean is the mean angle.
    /// let samples = [0.1, 0.5, 0.6].map(|a| Sample::new(Isometry3::rotation(Vector3::y() * a)));
    /// let mean = Karcher::new().average(&samples, None)?;
    /// assert!((mean.target_from_source.rotation.angle() - 0.4).abs() < 1e-14);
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

impl Averager for Karcher {
    fn name(&self) -> &str {
        Self::NAME
    }

    fn average(&self, samples: &[Sample], weights: Option<&[f64]>) -> Result<Average, FusionError> {
        self.convergence.validate()?;
        let prepared = Prepared::new(samples, weights)?;
        let start = chordal_mean(&prepared, Self::NAME)?;
        let translation = Translation3::from(prepared.mean_translation());
        let scale = prepared.geometric_scale();
        let mut rotation = start.target_from_source.rotation;
        let mut last_step = f64::INFINITY;
        for iteration in 1..=self.convergence.max_iterations {
            let inverse = rotation.inverse();
            let mut step = Vector3::zeros();
            for (t, w) in prepared.transforms.iter().zip(&prepared.weights) {
                step += so3_log(&(inverse * t.rotation)) * *w;
            }
            rotation *= so3_exp(&step);
            last_step = step.norm();
            if last_step < self.convergence.tolerance {
                let mean = Isometry3::from_parts(translation, rotation);
                return Ok(prepared.finish(Self::NAME, mean, scale, iteration));
            }
        }
        let mean = Isometry3::from_parts(translation, rotation);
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
