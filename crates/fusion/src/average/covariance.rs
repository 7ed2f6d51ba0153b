//! [`CovarianceFusion`]: maximum-likelihood fusion of registrations that carry
//! 6×6 covariances (Gauss–Newton on SE(3)).
//!
//! Each input is a noisy measurement of one pose, `T̄ₖ = Exp(nₖ) T`, with the left
//! perturbation `nₖ ~ N(0, Σₖ)` ordered `[rotation ω, translation ν]`. The fused
//! pose minimises
//!
//! ```text
//! J(T) = Σₖ wₖ eₖᵀ Σₖ⁻¹ eₖ,    eₖ = Log(T̄ₖ T⁻¹)
//! ```
//!
//! by Gauss–Newton with the perturbation `T = Exp(ε) T_op` (T. D. Barfoot &
//! P. T. Furgale, "Associating uncertainty with three-dimensional poses for use in
//! estimation problems", IEEE T-RO 30(3), 2014, §IV-B, "fusing poses"):
//!
//! ```text
//! eₖ = Log(T̄ₖ T_op⁻¹),   Gₖ = 𝒥(−eₖ)⁻¹            (SE(3) left Jacobian, see se3)
//! Σ⁻¹ = Σₖ wₖ Gₖᵀ Σₖ⁻¹ Gₖ,   ε = Σ Σₖ wₖ Gₖᵀ Σₖ⁻¹ eₖ,   T_op ← Exp(ε) T_op
//! ```
//!
//! (their Eqs. 66–68 with the blocks in `[ω; ν]` order). It starts from the chordal
//! mean and typically converges in 3–4 iterations; the returned
//! [`Average::covariance`](super::Average::covariance) is `Σ` at the optimum — the
//! information of the inputs adds up, so `K` equal inputs give `Σₖ/K`.
//!
//! Weights multiply the information matrices as given (they are **not**
//! normalised: `w = 1` takes each covariance at face value, `w = 2` counts an
//! input twice). A scale is averaged geometrically and does not enter the fusion.
//!
//! The fusion is left-invariant when the covariances move with the frame: for
//! `G T̄ₖ` with `Ad(G) Σₖ Ad(G)ᵀ` it returns `G T̂` with `Ad(G) Σ Ad(G)ᵀ`.

use framereg_core::Isometry3;
use nalgebra::Cholesky;
use serde::{Deserialize, Serialize};

use super::chordal::chordal_mean;
use super::{Average, Averager, Convergence, Prepared, Sample};
use crate::error::FusionError;
use crate::se3::{
    Matrix6, Vector6, rotation_part, se3_exp, se3_left_jacobian_inverse, se3_log, translation_part,
};

/// Relative asymmetry a covariance may have (it is symmetrised).
const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// Covariance-weighted (maximum-likelihood) fusion on SE(3).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CovarianceFusion {
    convergence: Convergence,
}

impl CovarianceFusion {
    /// The registry name, `"covariance"`.
    pub const NAME: &'static str = "covariance";

    /// Covariance fusion with the default [`Convergence`].
    ///
    /// ```
    /// use framereg_core::{Isometry3, Vector3};
    /// use framereg_fusion::average::{Averager, CovarianceFusion, Sample};
    /// use framereg_fusion::se3::{Matrix6, Vector6};
    /// // Two estimates; the second is four times as certain in translation.
    /// let loose = Matrix6::from_diagonal(&Vector6::new(1e-6, 1e-6, 1e-6, 4.0, 4.0, 4.0));
    /// let tight = Matrix6::from_diagonal(&Vector6::new(1e-6, 1e-6, 1e-6, 1.0, 1.0, 1.0));
    /// let a = Sample::new(Isometry3::translation(0.0, 0.0, 0.0)).with_covariance(loose);
    /// let b = Sample::new(Isometry3::translation(10.0, 0.0, 0.0)).with_covariance(tight);
    /// let fused = CovarianceFusion::new().average(&[a, b], None)?;
    /// assert!((fused.target_from_source.translation.x - 8.0).abs() < 1e-9);
    /// let covariance = fused.covariance.unwrap();
    /// assert!((covariance[(3, 3)] - 0.8).abs() < 1e-9); // (1/4 + 1)⁻¹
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

impl Averager for CovarianceFusion {
    fn name(&self) -> &str {
        Self::NAME
    }

    fn average(&self, samples: &[Sample], weights: Option<&[f64]>) -> Result<Average, FusionError> {
        self.convergence.validate()?;
        let prepared = Prepared::new(samples, weights)?;
        let mut information = Vec::with_capacity(prepared.len());
        for &index in &prepared.indices {
            information.push(checked_information(samples[index].covariance, index)?);
        }
        // The weights multiply the information matrices: weights near 1e308
        // would overflow their sum, so they enter multiplied by the power of two
        // `c` that brings the largest near 1, and the fused covariance is
        // multiplied back by `c` (`(Σ wₖ Iₖ)⁻¹ = c (Σ c wₖ Iₖ)⁻¹`, exact; the
        // step `H⁻¹ g` does not change).
        let weight_scale = super::prepared::weight_scale(Some(&prepared.raw_weights));
        let scaled_weights: Vec<f64> = prepared
            .raw_weights
            .iter()
            .map(|w| w * weight_scale)
            .collect();
        let step_at = |estimate: &Isometry3| {
            gauss_newton_step(&prepared, &information, &scaled_weights, estimate)
                .map(|(step, covariance)| (step, covariance * weight_scale))
        };
        let mut estimate: Isometry3 = chordal_mean(&prepared, Self::NAME)?.target_from_source;
        let scale = prepared.geometric_scale();
        let length = prepared.length_scale();
        let tolerance = self.convergence.tolerance;
        let mut last_step = f64::INFINITY;
        let mut fused = Matrix6::identity();
        for iteration in 1..=self.convergence.max_iterations {
            let (step, covariance) = step_at(&estimate)?;
            fused = covariance;
            estimate = se3_exp(&step) * estimate;
            let (rotation_step, translation_step) =
                (rotation_part(&step).norm(), translation_part(&step).norm());
            last_step = rotation_step.max(translation_step / length);
            if rotation_step < tolerance && translation_step < tolerance * length {
                // The covariance at the optimum (the last step moved it by < tolerance).
                let (_, covariance) = step_at(&estimate)?;
                let mut average = prepared.finish(Self::NAME, estimate, scale, iteration);
                average.covariance = Some(covariance);
                return Ok(average);
            }
        }
        let mut best =
            prepared.finish(Self::NAME, estimate, scale, self.convergence.max_iterations);
        best.covariance = Some(fused);
        Err(FusionError::NotConverged {
            method: Self::NAME.into(),
            iterations: self.convergence.max_iterations,
            last_step,
            best: Box::new(best),
        })
    }
}

/// One Gauss–Newton step `ε` at `estimate`, and the covariance `(Σ wₖ Gₖᵀ Σₖ⁻¹ Gₖ)⁻¹`
/// for the weights `wₖ` given (one per kept sample).
fn gauss_newton_step(
    prepared: &Prepared,
    information: &[Matrix6],
    weights: &[f64],
    estimate: &Isometry3,
) -> Result<(Vector6, Matrix6), FusionError> {
    let inverse = estimate.inverse();
    let mut hessian = Matrix6::zeros();
    let mut gradient = Vector6::zeros();
    for ((t, info), w) in prepared.transforms.iter().zip(information).zip(weights) {
        let e = se3_log(&(t * inverse));
        let g = se3_left_jacobian_inverse(&(-e));
        let gt_info = g.transpose() * info * *w;
        hessian += gt_info * g;
        gradient += gt_info * e;
    }
    let hessian = (hessian + hessian.transpose()) * 0.5;
    let cholesky = Cholesky::new(hessian).ok_or_else(|| FusionError::Singular {
        what: "covariance fusion".into(),
        reason: "the summed information matrix is not positive definite".into(),
    })?;
    Ok((cholesky.solve(&gradient), cholesky.inverse()))
}

/// `Σ⁻¹` of a sample's covariance, after checking it is symmetric positive definite.
fn checked_information(covariance: Option<Matrix6>, index: usize) -> Result<Matrix6, FusionError> {
    let covariance = covariance.ok_or(FusionError::MissingCovariance { index })?;
    if !covariance.iter().all(|c| c.is_finite()) {
        return Err(FusionError::BadCovariance {
            index,
            reason: "it has a non-finite entry".into(),
        });
    }
    let asymmetry = (covariance - covariance.transpose()).norm();
    if asymmetry > SYMMETRY_TOLERANCE * covariance.norm() {
        return Err(FusionError::BadCovariance {
            index,
            reason: format!("it is not symmetric (‖Σ − Σᵀ‖ = {asymmetry:.3e})"),
        });
    }
    let symmetric = (covariance + covariance.transpose()) * 0.5;
    let cholesky = Cholesky::new(symmetric).ok_or_else(|| FusionError::BadCovariance {
        index,
        reason: "it is not positive definite".into(),
    })?;
    Ok(cholesky.inverse())
}
