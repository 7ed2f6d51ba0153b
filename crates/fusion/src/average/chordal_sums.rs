//! One pass over the registrations for the [`Chordal`](super::Chordal) mean: the
//! input checks and the weighted sums `Σ ŵₖ Rₖ`, `Σ ŵₖ tₖ`, `Σ ŵₖ ln sₖ`.
//!
//! Each rotation matrix is formed from the quaternion as given,
//! `R(q) = ‖q‖² R(q/‖q‖)` (the entries of `R` are quadratic in `q`), and its
//! weight is divided by `‖q‖²`. That is `R(q/‖q‖)` without the square root and the
//! four divisions of renormalising `q` first, and it differs from it by rounding
//! only: a few ulp in each entry of a summand, so `Σ ŵₖ Rₖ` moves by a few ε and
//! its polar factor by `2 ‖δM‖_F / (σ₂ + σ₃)` (R.-C. Li, "New perturbation bounds
//! for the unitary polar factor", SIAM J. Matrix Anal. Appl. 16(1), 1995). The
//! translation and scale sums are the ones [`Prepared`](super::Prepared) forms,
//! term by term in the same order, so they agree to the bit.

use framereg_core::{Matrix3, UnitQuaternion, Vector3};

use super::Sample;
use super::prepared::{check_sample, check_weights, total_weight, weight_scale};
use crate::error::FusionError;

/// The validated input's weighted sums.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ChordalSums {
    /// `M = Σ ŵₖ Rₖ`.
    pub rotation: Matrix3,
    /// `Σ ŵₖ tₖ`.
    pub translation: Vector3,
    /// `exp(Σ ŵₖ ln sₖ)`, exactly 1 when every kept input is rigid.
    pub scale: f64,
    /// `Σ c wₖ`, the divisor of the weights (`c` a power of two that keeps the
    /// sum finite, 1 for ordinary weights; see `prepared::weight_scale`).
    pub total_weight: f64,
}

impl ChordalSums {
    /// Checks `samples` and `weights` as [`Prepared::new`](super::Prepared::new)
    /// does (the same errors for the same first bad input) and sums them.
    pub(crate) fn new(samples: &[Sample], weights: Option<&[f64]>) -> Result<Self, FusionError> {
        check_weights(samples, weights)?;
        let total = total_weight(samples, weights);
        let mut sums = match weights {
            None => {
                let uniform = 1.0 / total;
                accumulate(samples, |_| 1.0, |_| uniform)?
            }
            Some(weights) => {
                let scale = weight_scale(Some(weights));
                accumulate(samples, |k| weights[k], |k| weights[k] * scale / total)?
            }
        };
        if total == 0.0 {
            return Err(FusionError::AllWeightsZero {
                inputs: samples.len(),
            });
        }
        sums.total_weight = total;
        Ok(sums)
    }
}

/// The pass: `raw(k)` is the weight as given (0 skips the input after checking
/// it), `normalised(k)` is `ŵₖ`.
#[inline(always)]
fn accumulate(
    samples: &[Sample],
    raw: impl Fn(usize) -> f64,
    normalised: impl Fn(usize) -> f64,
) -> Result<ChordalSums, FusionError> {
    let mut rotation = Matrix3::zeros();
    let mut translation = Vector3::zeros();
    let mut log_scale = 0.0;
    let mut all_rigid = true;
    for (index, sample) in samples.iter().enumerate() {
        let norm_squared = check_sample(sample, index)?;
        if raw(index) == 0.0 {
            continue;
        }
        let weight = normalised(index);
        let transform = &sample.target_from_source;
        // nalgebra's quaternion-to-matrix formula is the homogeneous one:
        // applied to q as given, it is ‖q‖² R(q/‖q‖).
        let homogeneous = UnitQuaternion::new_unchecked(transform.rotation.into_inner())
            .to_rotation_matrix()
            .into_inner();
        rotation += homogeneous * (weight / norm_squared);
        translation += transform.translation.vector * weight;
        if sample.scale != 1.0 {
            // ln 1 · ŵ = 0 adds nothing, so skipping rigid inputs keeps the sum.
            all_rigid = false;
            log_scale += sample.scale.ln() * weight;
        }
    }
    Ok(ChordalSums {
        rotation,
        translation,
        scale: if all_rigid { 1.0 } else { f64::exp(log_scale) },
        total_weight: 0.0,
    })
}
