//! Input validation and the pieces every averaging method shares.

use std::collections::BTreeMap;
use std::f64::consts::FRAC_PI_2;

use framereg_core::{Isometry3, Matrix3, UnitQuaternion, Vector3};

use super::sample::{Average, Sample, Spread};
use super::spread::{SpreadInput, spread_about};
use crate::error::FusionError;
use crate::warning::Warning;

/// How far a deserialised quaternion may be from unit norm before it is refused
/// (closer ones are renormalised).
const UNIT_TOLERANCE: f64 = 1e-6;

/// Validated input: the samples with positive weight, their weights normalised to
/// sum to one, and shared summaries.
#[derive(Debug, Clone)]
pub(crate) struct Prepared {
    /// Rigid parts (renormalised quaternions) of the samples with positive weight.
    pub transforms: Vec<Isometry3>,
    /// Their scales.
    pub scales: Vec<f64>,
    /// Their normalised weights `ŵₖ = wₖ / Σ w` (sum 1).
    pub weights: Vec<f64>,
    /// Their raw weights `wₖ` (as given; 1 when unweighted).
    pub raw_weights: Vec<f64>,
    /// Index into the caller's list of each kept sample.
    pub indices: Vec<usize>,
    /// Whether every kept scale is exactly 1.
    pub all_rigid: bool,
}

impl Prepared {
    /// Validates `samples` and `weights`.
    pub(crate) fn new(samples: &[Sample], weights: Option<&[f64]>) -> Result<Self, FusionError> {
        check_weights(samples, weights)?;
        let mut prepared = Self {
            transforms: Vec::with_capacity(samples.len()),
            scales: Vec::with_capacity(samples.len()),
            weights: Vec::with_capacity(samples.len()),
            raw_weights: Vec::with_capacity(samples.len()),
            indices: Vec::with_capacity(samples.len()),
            all_rigid: true,
        };
        let scale = weight_scale(weights);
        let mut total = 0.0;
        for (index, sample) in samples.iter().enumerate() {
            let transform = checked_transform(sample, index)?;
            let weight = weights.map_or(1.0, |w| w[index]);
            if weight == 0.0 {
                continue;
            }
            total += weight * scale;
            prepared.all_rigid &= sample.scale == 1.0;
            prepared.transforms.push(transform);
            prepared.scales.push(sample.scale);
            prepared.raw_weights.push(weight);
            prepared.indices.push(index);
        }
        if prepared.transforms.is_empty() {
            return Err(FusionError::AllWeightsZero {
                inputs: samples.len(),
            });
        }
        prepared.weights = prepared
            .raw_weights
            .iter()
            .map(|w| w * scale / total)
            .collect();
        Ok(prepared)
    }

    /// Number of kept samples.
    pub(crate) fn len(&self) -> usize {
        self.transforms.len()
    }

    /// `Σ ŵₖ tₖ`.
    pub(crate) fn mean_translation(&self) -> Vector3 {
        self.transforms
            .iter()
            .zip(&self.weights)
            .map(|(t, w)| t.translation.vector * *w)
            .sum()
    }

    /// `Σ ŵₖ Rₖ` (rotation matrices, without scale).
    pub(crate) fn mean_rotation_matrix(&self) -> Matrix3 {
        let mut sum = Matrix3::zeros();
        for (t, w) in self.transforms.iter().zip(&self.weights) {
            sum += rotation_matrix(&t.rotation) * *w;
        }
        sum
    }

    /// `exp(Σ ŵₖ ln sₖ)`, exactly 1 when every input is rigid.
    pub(crate) fn geometric_scale(&self) -> f64 {
        if self.all_rigid {
            return 1.0;
        }
        self.scales
            .iter()
            .zip(&self.weights)
            .map(|(s, w)| s.ln() * w)
            .sum::<f64>()
            .exp()
    }

    /// The length that makes translation tolerances unit-free: the largest input
    /// translation (1 when every translation is zero).
    pub(crate) fn length_scale(&self) -> f64 {
        let largest = self
            .transforms
            .iter()
            .map(|t| t.translation.vector.norm())
            .fold(0.0, f64::max);
        if largest > 0.0 { largest } else { 1.0 }
    }

    /// The spread of the inputs about `mean` (see [`spread_about`]).
    pub(crate) fn spread(&self, mean: &Isometry3) -> Spread {
        spread_about(mean, &self.transforms, |k, transform| SpreadInput {
            rotation: transform.rotation.into_inner(),
            translation: transform.translation.vector,
            weight: self.weights[k],
        })
    }

    /// The [`Average`] of `method` at `mean`, with the spread and the wide-spread
    /// warning filled in.
    pub(crate) fn finish(
        &self,
        method: &str,
        mean: Isometry3,
        scale: f64,
        iterations: usize,
    ) -> Average {
        let spread = self.spread(&mean);
        assemble(method, mean, scale, iterations, spread)
    }
}

/// The [`Average`] of `method` at `mean` with its `spread`, and the wide-spread
/// warning when the inputs lie more than π/2 from the mean.
pub(crate) fn assemble(
    method: &str,
    mean: Isometry3,
    scale: f64,
    iterations: usize,
    spread: Spread,
) -> Average {
    let mut warnings = Vec::new();
    if spread.max_rotation > FRAC_PI_2 {
        warnings.push(Warning::WideSpread {
            max_rotation: spread.max_rotation,
        });
    }
    Average {
        method: method.to_string(),
        target_from_source: mean,
        scale,
        covariance: None,
        iterations,
        spread,
        element_wise: None,
        extra: BTreeMap::new(),
        warnings,
    }
}

/// Checks the list itself: not empty, one weight per sample, every weight finite
/// and non-negative (the first bad one is named).
pub(crate) fn check_weights(
    samples: &[Sample],
    weights: Option<&[f64]>,
) -> Result<(), FusionError> {
    if samples.is_empty() {
        return Err(FusionError::empty("registrations"));
    }
    if let Some(weights) = weights {
        if weights.len() != samples.len() {
            return Err(FusionError::WeightCount {
                weights: weights.len(),
                inputs: samples.len(),
            });
        }
        for (index, &weight) in weights.iter().enumerate() {
            if !(weight.is_finite() && weight >= 0.0) {
                return Err(FusionError::BadWeight { index, weight });
            }
        }
    }
    Ok(())
}

/// `Σ c wₖ` in input order (the number of samples when unweighted), with `c`
/// the [`weight_scale`]: the divisor of the normalised weights
/// `ŵₖ = c wₖ / Σ c w`.
pub(crate) fn total_weight(samples: &[Sample], weights: Option<&[f64]>) -> f64 {
    let scale = weight_scale(weights);
    weights.map_or(samples.len() as f64, |w| {
        w.iter().fold(0.0, |sum, w| sum + w * scale)
    })
}

/// The power of two `c` the weights are multiplied by before they are summed:
/// exactly 1 when the largest lies in
/// [`COMFORTABLE`](framereg_core::scaling::COMFORTABLE) (or there are none),
/// otherwise the one that brings it near 1, so that two weights of 1e308 do not
/// sum to infinity (and normalise to 0), nor uniform weights of 1e-320 lose
/// their digits. A uniform factor changes no normalised weight `ŵₖ`.
pub(crate) fn weight_scale(weights: Option<&[f64]>) -> f64 {
    let Some(weights) = weights else {
        return 1.0;
    };
    let largest = weights.iter().fold(0.0_f64, |a, &w| a.max(w));
    if !(largest > 0.0 && largest.is_finite())
        || framereg_core::scaling::COMFORTABLE.contains(&largest)
    {
        return 1.0;
    }
    framereg_core::scaling::power_of_two_reciprocal(largest)
}

/// The rotation matrix of a unit quaternion.
pub(crate) fn rotation_matrix(q: &UnitQuaternion) -> Matrix3 {
    q.to_rotation_matrix().into_inner()
}

/// The sample's rigid part with its quaternion renormalised, or the error saying
/// why not (see [`check_sample`]).
fn checked_transform(sample: &Sample, index: usize) -> Result<Isometry3, FusionError> {
    check_sample(sample, index)?;
    let mut out = sample.target_from_source;
    out.rotation = UnitQuaternion::new_normalize(out.rotation.into_inner());
    Ok(out)
}

/// Checks one sample: finite quaternion and translation, a quaternion within
/// `UNIT_TOLERANCE` of unit norm, a finite positive scale. Returns the squared
/// norm of the quaternion.
///
/// The common case costs a few instructions: `x · 0` is 0 exactly when `x` is
/// finite, and squared norms well inside the tolerance need no square root. Any
/// other input goes to [`sample_error`], which makes the exact tests.
#[inline(always)]
pub(crate) fn check_sample(sample: &Sample, index: usize) -> Result<f64, FusionError> {
    /// Squared norms surely inside `1 ± UNIT_TOLERANCE` (a margin of 10⁻⁹ beyond
    /// rounding), accepted without the square root.
    const INNER_LOW: f64 = (1.0 - UNIT_TOLERANCE) * (1.0 - UNIT_TOLERANCE) * (1.0 + 1e-9);
    const INNER_HIGH: f64 = (1.0 + UNIT_TOLERANCE) * (1.0 + UNIT_TOLERANCE) * (1.0 - 1e-9);
    let t = &sample.target_from_source;
    let q = t.rotation.quaternion();
    let v = &t.translation.vector;
    let probe =
        (q.i * 0.0 + q.j * 0.0) + (q.k * 0.0 + q.w * 0.0) + (v.x * 0.0 + v.y * 0.0) + v.z * 0.0;
    let norm_squared = q.coords.norm_squared();
    let scale = sample.scale;
    let fine = probe == 0.0
        && (INNER_LOW..=INNER_HIGH).contains(&norm_squared)
        && scale > 0.0
        && scale < f64::INFINITY;
    if fine {
        Ok(norm_squared)
    } else {
        sample_error(sample, index)
    }
}

/// The exact checks of [`check_sample`], off the common path.
#[cold]
#[inline(never)]
fn sample_error(sample: &Sample, index: usize) -> Result<f64, FusionError> {
    let t = &sample.target_from_source;
    let coords = t.rotation.quaternion().coords;
    if !coords
        .iter()
        .chain(t.translation.vector.iter())
        .all(|c| c.is_finite())
    {
        return Err(FusionError::non_finite("registration", index));
    }
    let norm_squared = coords.norm_squared();
    let norm = norm_squared.sqrt();
    if (norm - 1.0).abs() > UNIT_TOLERANCE {
        return Err(FusionError::invalid_parameter(
            "target_from_source.rotation",
            format!("registration {index}: the quaternion has norm {norm}, not 1"),
        ));
    }
    if !(sample.scale.is_finite() && sample.scale > 0.0) {
        return Err(FusionError::BadScale {
            index,
            scale: sample.scale,
        });
    }
    Ok(norm_squared)
}
