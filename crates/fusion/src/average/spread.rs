//! [`Spread`]: how far the registrations lie from a transform, and the public
//! [`spread`] of samples about any transform.
//!
//! For the unit quaternions `q̄` (the mean) and `qₖ`, `p = q̄* qₖ = (w, v)` is the
//! rotation from the mean to input `k`, and its geodesic angle is
//! `θₖ = 2 atan2(‖v‖, |w|)`, which is unchanged when `qₖ` is scaled (so the inputs
//! need no renormalisation here). The translation distance is `dₖ = ‖tₖ − t̄‖`.
//! Reported: `max θₖ`, `√(Σ ŵₖ θₖ²)`, `max dₖ` and `√(Σ ŵₖ dₖ²)` over the inputs
//! with `ŵₖ > 0`.
//!
//! The pass runs over [`LANES`] inputs at a time with one accumulator per lane,
//! and the arctangent is [`atan2_first_quadrant`], so that it compiles to vector
//! instructions. Accuracy: each angle is within 4 ulp plus the rounding of `p`
//! (below 10⁻¹⁵ rad) of `2 atan2(‖v‖, |w|)` from the C library; the sums are
//! taken in another order than one by one, so the RMS values can differ from a
//! sequential sum by the usual `K ε` relative bound of a sum of `K` positive
//! terms.

use framereg_core::{Isometry3, Vector3};
use nalgebra::Quaternion;

use super::Sample;
use super::atan2::atan2_first_quadrant;
use super::prepared::{check_sample, check_weights, total_weight};
use super::sample::Spread;
use crate::error::FusionError;

/// Inputs handled together (one accumulator each).
const LANES: usize = 4;

/// One input of the spread: its rotation (a quaternion of any positive norm), its
/// translation and its normalised weight (0 leaves it out).
#[derive(Debug, Clone, Copy)]
pub(crate) struct SpreadInput {
    /// The rotation, `qₖ` (need not be unit).
    pub rotation: Quaternion<f64>,
    /// The translation `tₖ`.
    pub translation: Vector3,
    /// `ŵₖ`, the weight over the sum of weights.
    pub weight: f64,
}

/// The spread of `count` inputs, `input(k)` for `k < count`, about `mean`.
#[inline]
pub(crate) fn spread_about(
    mean: &Isometry3,
    count: usize,
    input: impl Fn(usize) -> SpreadInput,
) -> Spread {
    let mean_rotation = mean.rotation.quaternion();
    let mean_translation = mean.translation.vector;
    let mut lanes = Lanes::default();
    let full = count - count % LANES;
    for start in (0..full).step_by(LANES) {
        let batch: [SpreadInput; LANES] = std::array::from_fn(|lane| input(start + lane));
        lanes.add(mean_rotation, &mean_translation, &batch);
    }
    if full < count {
        // The tail, padded with inputs of zero weight at the mean.
        let padding = SpreadInput {
            rotation: *mean_rotation,
            translation: mean_translation,
            weight: 0.0,
        };
        let batch: [SpreadInput; LANES] = std::array::from_fn(|lane| {
            if full + lane < count {
                input(full + lane)
            } else {
                padding
            }
        });
        lanes.add(mean_rotation, &mean_translation, &batch);
    }
    lanes.spread()
}

/// The running sums and maxima, one per lane.
#[derive(Debug, Default)]
struct Lanes {
    /// `Σ ŵₖ θₖ²`.
    rotation_squares: [f64; LANES],
    /// `max θₖ`.
    max_rotation: [f64; LANES],
    /// `Σ ŵₖ dₖ²`.
    translation_squares: [f64; LANES],
    /// `max dₖ²`.
    max_translation_squared: [f64; LANES],
}

impl Lanes {
    /// Adds one input per lane.
    #[inline(always)]
    fn add(
        &mut self,
        mean: &Quaternion<f64>,
        mean_translation: &Vector3,
        batch: &[SpreadInput; LANES],
    ) {
        let mut angle = [0.0; LANES];
        let mut distance_squared = [0.0; LANES];
        for lane in 0..LANES {
            let q = &batch[lane].rotation;
            // p = q̄* q: w = w̄ w + v̄·v, v = w̄ v − w v̄ − v̄ × v.
            let (mw, mi, mj, mk) = (mean.w, mean.i, mean.j, mean.k);
            let w = mw * q.w + mi * q.i + mj * q.j + mk * q.k;
            let vi = mw * q.i - q.w * mi - (mj * q.k - mk * q.j);
            let vj = mw * q.j - q.w * mj - (mk * q.i - mi * q.k);
            let vk = mw * q.k - q.w * mk - (mi * q.j - mj * q.i);
            let sine = (vi * vi + vj * vj + vk * vk).sqrt();
            angle[lane] = 2.0 * atan2_first_quadrant(sine, w.abs());
            let d = batch[lane].translation - mean_translation;
            distance_squared[lane] = d.x * d.x + d.y * d.y + d.z * d.z;
        }
        for lane in 0..LANES {
            let weight = batch[lane].weight;
            let kept = weight > 0.0;
            self.rotation_squares[lane] += weight * angle[lane] * angle[lane];
            self.translation_squares[lane] += weight * distance_squared[lane];
            if kept && angle[lane] > self.max_rotation[lane] {
                self.max_rotation[lane] = angle[lane];
            }
            if kept && distance_squared[lane] > self.max_translation_squared[lane] {
                self.max_translation_squared[lane] = distance_squared[lane];
            }
        }
    }

    /// The lanes combined.
    fn spread(&self) -> Spread {
        let max = |values: &[f64; LANES]| values.iter().copied().fold(0.0, f64::max);
        Spread {
            max_rotation: max(&self.max_rotation),
            rms_rotation: self.rotation_squares.iter().sum::<f64>().sqrt(),
            // √ is monotone, so √(max dₖ²) = max dₖ exactly.
            max_translation: max(&self.max_translation_squared).sqrt(),
            rms_translation: self.translation_squares.iter().sum::<f64>().sqrt(),
        }
    }
}

/// How far `samples` lie from `about`: the [`Spread`] an average reports, for any
/// transform (a single registration judged against repeated ones, say), with the
/// weights an average would use (`None` for equal weights). Scales are not
/// compared.
///
/// # Errors
/// The input errors of [`Averager::average`](super::Averager::average): no
/// samples, a wrong weight count, a bad weight, a non-finite or non-unit
/// transform, a bad scale, all weights zero.
///
/// ```
/// use framereg_core::{Isometry3, Vector3};
/// use framereg_fusion::average::{self, Sample};
/// let samples = [0.01, -0.01].map(|a| Sample::new(Isometry3::rotation(Vector3::z() * a)));
/// let spread = average::spread(&samples, None, &Isometry3::identity())?;
/// assert!((spread.max_rotation - 0.01).abs() < 1e-15);
/// assert_eq!(spread.max_translation, 0.0);
/// # Ok::<(), framereg_fusion::FusionError>(())
/// ```
pub fn spread(
    samples: &[Sample],
    weights: Option<&[f64]>,
    about: &Isometry3,
) -> Result<Spread, FusionError> {
    check_weights(samples, weights)?;
    for (index, sample) in samples.iter().enumerate() {
        check_sample(sample, index)?;
    }
    let total = total_weight(samples, weights);
    if total == 0.0 {
        return Err(FusionError::AllWeightsZero {
            inputs: samples.len(),
        });
    }
    Ok(spread_of_samples(samples, weights, total, about))
}

/// The spread of validated `samples` with total weight `total` about `about`.
pub(crate) fn spread_of_samples(
    samples: &[Sample],
    weights: Option<&[f64]>,
    total: f64,
    about: &Isometry3,
) -> Spread {
    let input = |sample: &Sample, weight: f64| SpreadInput {
        rotation: *sample.target_from_source.rotation.quaternion(),
        translation: sample.target_from_source.translation.vector,
        weight,
    };
    match weights {
        None => {
            let uniform = 1.0 / total;
            spread_about(about, samples.len(), |k| input(&samples[k], uniform))
        }
        Some(weights) => spread_about(about, samples.len(), |k| {
            input(&samples[k], weights[k] / total)
        }),
    }
}
