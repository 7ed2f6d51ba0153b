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
use super::prepared::{check_sample, check_weights, total_weight, weight_scale};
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

/// The spread of `items` about `mean`, `input(k, &items[k])` giving input `k`.
#[inline]
pub(crate) fn spread_about<T>(
    mean: &Isometry3,
    items: &[T],
    input: impl Fn(usize, &T) -> SpreadInput,
) -> Spread {
    let mean_rotation = mean.rotation.quaternion();
    let mean_translation = mean.translation.vector;
    let mut lanes = Lanes::default();
    let chunks = items.chunks_exact(LANES);
    let tail = chunks.remainder();
    let full = items.len() - tail.len();
    for (chunk_index, chunk) in chunks.enumerate() {
        let start = chunk_index * LANES;
        let batch: [SpreadInput; LANES] =
            std::array::from_fn(|lane| input(start + lane, &chunk[lane]));
        lanes.add(mean_rotation, &mean_translation, &batch);
    }
    if !tail.is_empty() {
        // The tail, padded with inputs of zero weight at the mean.
        let padding = SpreadInput {
            rotation: *mean_rotation,
            translation: mean_translation,
            weight: 0.0,
        };
        let batch: [SpreadInput; LANES] = std::array::from_fn(|lane| {
            tail.get(lane)
                .map_or(padding, |item| input(full + lane, item))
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
            distance_squared[lane] = d.norm_squared();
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

/// The spread of validated `samples` with total weight `total` (as
/// [`total_weight`] sums it) about `about`.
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
            spread_about(about, samples, |_, sample| input(sample, uniform))
        }
        Some(weights) => {
            let scale = weight_scale(Some(weights));
            spread_about(about, samples, |k, sample| {
                input(sample, weights[k] * scale / total)
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use framereg_core::UnitQuaternion;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The spread one input at a time with the C library's `atan2`, from
    /// renormalised quaternions (the definition).
    fn sequential(samples: &[Sample], weights: &[f64], about: &Isometry3) -> Spread {
        let total: f64 = weights.iter().sum();
        let mut spread = Spread::default();
        let (mut rotation_sq, mut translation_sq) = (0.0, 0.0);
        for (sample, w) in samples.iter().zip(weights) {
            if *w == 0.0 {
                continue;
            }
            let w = w / total;
            let q = UnitQuaternion::new_normalize(sample.target_from_source.rotation.into_inner());
            let relative = about.rotation.inverse() * q;
            let angle = 2.0 * relative.imag().norm().atan2(relative.w.abs());
            let distance =
                (sample.target_from_source.translation.vector - about.translation.vector).norm();
            spread.max_rotation = spread.max_rotation.max(angle);
            spread.max_translation = spread.max_translation.max(distance);
            rotation_sq += w * angle * angle;
            translation_sq += w * distance * distance;
        }
        spread.rms_rotation = rotation_sq.sqrt();
        spread.rms_translation = translation_sq.sqrt();
        spread
    }

    /// The stated accuracy: angles within 4 ulp of the C library plus 2·10⁻¹⁶
    /// rad of rounding in the relative quaternion (8 ε in all, plus 8 ε relative),
    /// sums within `(K + 8) ε` relative.
    #[test]
    fn agrees_with_the_definition_to_rounding() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for case in 0..40 {
            let k = [1, 3, 4, 5, 9, 64, 1001][case % 7];
            let spread = [1e-10, 1e-4, 0.1, 1.0, 2.5, 3.1][case % 6];
            let about = Isometry3::new(
                Vector3::from_fn(|_, _| rng.random_range(-100.0..100.0)),
                Vector3::from_fn(|_, _| rng.random_range(-2.0..2.0)),
            );
            let samples: Vec<Sample> = (0..k)
                .map(|_| {
                    let turn = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize()
                        * rng.random_range(0.0..spread);
                    let mut q =
                        (UnitQuaternion::from_scaled_axis(turn) * about.rotation).into_inner();
                    q *= 1.0 + rng.random_range(-5e-7..5e-7);
                    let offset = Vector3::from_fn(|_, _| rng.random_range(-spread..spread));
                    Sample::new(Isometry3::from_parts(
                        (about.translation.vector + offset).into(),
                        UnitQuaternion::new_unchecked(q),
                    ))
                })
                .collect();
            let weights: Vec<f64> = (0..k)
                .map(|i| {
                    if i % 5 == 2 {
                        0.0
                    } else {
                        rng.random_range(0.5..2.0)
                    }
                })
                .collect();
            if weights.iter().all(|&w| w == 0.0) {
                continue;
            }
            let fast = super::spread(&samples, Some(&weights), &about).unwrap();
            let exact = sequential(&samples, &weights, &about);
            let eps = f64::EPSILON;
            let close = |a: f64, b: f64, relative: f64, absolute: f64| {
                (a - b).abs() <= relative * b + absolute
            };
            let sum_relative = (k as f64 + 8.0) * eps;
            assert!(
                close(fast.max_rotation, exact.max_rotation, 8.0 * eps, 8.0 * eps),
                "case {case}: {fast:?} vs {exact:?}"
            );
            assert!(
                close(
                    fast.rms_rotation,
                    exact.rms_rotation,
                    sum_relative + 8.0 * eps,
                    8.0 * eps
                ),
                "case {case}: {fast:?} vs {exact:?}"
            );
            assert!(
                close(fast.max_translation, exact.max_translation, 0.0, 0.0),
                "case {case}: {fast:?} vs {exact:?}"
            );
            assert!(
                close(
                    fast.rms_translation,
                    exact.rms_translation,
                    sum_relative + 4.0 * eps,
                    0.0
                ),
                "case {case}: {fast:?} vs {exact:?}"
            );
        }
    }

    #[test]
    fn bad_input_is_named() {
        let good = Sample::new(Isometry3::identity());
        let mut bad = good;
        bad.target_from_source.translation.vector.y = f64::NAN;
        let error = spread(&[good, bad], None, &Isometry3::identity()).unwrap_err();
        assert!(
            matches!(error, FusionError::NonFinite { index: 1, .. }),
            "{error:?}"
        );
        let error = spread(&[good], Some(&[0.0]), &Isometry3::identity()).unwrap_err();
        assert!(
            matches!(error, FusionError::AllWeightsZero { inputs: 1 }),
            "{error:?}"
        );
    }
}
