//! [`Chordal`]: the chordal L2 mean on SO(3) × R³.
//!
//! ```text
//! R̄ = argmin_{R ∈ SO(3)} Σ ŵₖ ‖R − Rₖ‖_F² = polar(Σ ŵₖ Rₖ)     t̄ = Σ ŵₖ tₖ
//! ```
//!
//! `polar(M) = U diag(1, 1, det(U Vᵀ)) Vᵀ` for `M = U Σ Vᵀ` (the determinant fix:
//! without it a widely spread set can project onto a reflection). Closed form,
//! exists always, unique when `rank M ≥ 2` (Hartley, Trumpf, Dai & Li, "Rotation
//! averaging", IJCV 103, 2013, §5.1; Moakher 2002). Since
//! `‖R − Rₖ‖_F² = 8 sin²(θₖ/2)`, it is the geodesic mean to second order in the
//! spread, and exactly the quaternion mean of [`Markley`](super::Markley).
//!
//! Computation: one checking and summing pass ([`ChordalSums`]), the SVD, one
//! lane-parallel pass for the [`Spread`](super::Spread) (see `spread.rs`).
//! The mean equals the polar factor of the rounded `Σ ŵₖ Rₖ` that the iterative
//! methods start from to within `2 ‖δM‖_F / (σ₂ + σ₃)`, `‖δM‖_F` a few ε (see
//! `chordal_sums.rs`), and the translation and scale to the bit.
//!
//! Invariance: left- and right-invariant in the rotation (`polar(G M H) =
//! G polar(M) H`), so averaging `G Tₖ` gives `G T̄`. The translation mean is
//! not right-invariant: it depends on where the source origin is (use
//! [`WorkspaceMean`](super::WorkspaceMean) or [`BiInvariant`](super::BiInvariant)
//! when that matters).

use framereg_core::{Isometry3, Translation3};
use serde::{Deserialize, Serialize};

use super::chordal_sums::ChordalSums;
use super::prepared::assemble;
use super::spread::spread_of_samples;
use super::{Average, Averager, Prepared, Sample};
use crate::error::FusionError;
use crate::projection::{Projection, nearest_rotation};
use crate::warning::Warning;

/// The chordal L2 mean: SVD projection of the mean rotation matrix, arithmetic
/// mean of the translations.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Chordal;

impl Chordal {
    /// The registry name, `"chordal"`.
    pub const NAME: &'static str = "chordal";

    /// The chordal mean.
    ///
    /// ```
    /// use framereg_core::{Isometry3, Vector3};
    /// use framereg_fusion::average::{Averager, Chordal, Sample};
    /// let samples = [0.1, 0.2, 0.3].map(|a| Sample::new(Isometry3::rotation(Vector3::x() * a)));
    /// let mean = Chordal::new().average(&samples, None)?;
    /// assert!((mean.target_from_source.rotation.angle() - 0.2).abs() < 1e-15);
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    pub fn new() -> Self {
        Self
    }

    /// The mean alone, without the spread and the warnings of
    /// [`average`](Averager::average): the same transform and scale, and the
    /// projection (its singular values say whether the mean is unique).
    ///
    /// # Errors
    /// The input errors of [`Averager::average`].
    ///
    /// ```
    /// use framereg_core::{Isometry3, Vector3};
    /// use framereg_fusion::average::{Averager, Chordal, Sample};
    /// let samples = [0.1, 0.2, 0.3].map(|a| Sample::new(Isometry3::rotation(Vector3::x() * a)));
    /// let fit = Chordal::new().fit(&samples, None)?;
    /// assert!(fit.projection.is_unique());
    /// let average = Chordal::new().average(&samples, None)?;
    /// assert_eq!(fit.target_from_source, average.target_from_source);
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    pub fn fit(
        &self,
        samples: &[Sample],
        weights: Option<&[f64]>,
    ) -> Result<ChordalFit, FusionError> {
        Ok(fit_sums(&ChordalSums::new(samples, weights)?)?.0)
    }
}

/// The chordal mean without its spread: what [`Chordal::fit`] returns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChordalFit {
    /// `(polar(Σ ŵₖ Rₖ), Σ ŵₖ tₖ)`.
    pub target_from_source: Isometry3,
    /// `exp(Σ ŵₖ ln sₖ)`, exactly 1 for rigid inputs.
    pub scale: f64,
    /// The projection of `Σ ŵₖ Rₖ` onto SO(3).
    pub projection: Projection,
}

/// The fit of the sums, and their total weight.
fn fit_sums(sums: &ChordalSums) -> Result<(ChordalFit, f64), FusionError> {
    let projection =
        nearest_rotation(&sums.rotation).ok_or_else(|| FusionError::non_finite("mean", 0))?;
    let fit = ChordalFit {
        target_from_source: Isometry3::from_parts(
            Translation3::from(sums.translation),
            projection.rotation,
        ),
        scale: sums.scale,
        projection,
    };
    Ok((fit, sums.total_weight))
}

impl Averager for Chordal {
    fn name(&self) -> &str {
        Self::NAME
    }

    fn average(&self, samples: &[Sample], weights: Option<&[f64]>) -> Result<Average, FusionError> {
        let (fit, total) = fit_sums(&ChordalSums::new(samples, weights)?)?;
        let mean = fit.target_from_source;
        let spread = spread_of_samples(samples, weights, total, &mean);
        let mut average = assemble(Self::NAME, mean, fit.scale, 0, spread);
        if !fit.projection.is_unique() {
            average.warnings.push(Warning::NonUniqueProjection {
                singular_values: fit.projection.singular_values,
            });
        }
        Ok(average)
    }
}

/// The chordal mean of prepared input, the start of the iterative means: the
/// polar factor of `Σ ŵₖ Rₖ` from the renormalised quaternions.
pub(crate) fn chordal_mean(prepared: &Prepared, method: &str) -> Result<Average, FusionError> {
    let projection = nearest_rotation(&prepared.mean_rotation_matrix())
        .ok_or_else(|| FusionError::non_finite("mean", 0))?;
    let mean = Isometry3::from_parts(
        Translation3::from(prepared.mean_translation()),
        projection.rotation,
    );
    let mut average = prepared.finish(method, mean, prepared.geometric_scale(), 0);
    if !projection.is_unique() {
        average.warnings.push(Warning::NonUniqueProjection {
            singular_values: projection.singular_values,
        });
    }
    Ok(average)
}

#[cfg(test)]
mod tests {
    use super::*;
    use framereg_core::metrics::{orthogonality_defect, rotation_error};
    use framereg_core::{UnitQuaternion, Vector3};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// `k` registrations about a random centre, rotations within `spread` rad
    /// of it; with `off_unit`, quaternions stored up to 5·10⁻⁷ off unit norm (as
    /// a file may hold them; the check accepts 10⁻⁶).
    fn registrations(seed: u64, k: usize, spread: f64, off_unit: bool) -> Vec<Sample> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let center =
            UnitQuaternion::from_scaled_axis(Vector3::from_fn(|_, _| rng.random_range(-2.0..2.0)));
        (0..k)
            .map(|_| {
                let axis = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
                let turn = UnitQuaternion::from_scaled_axis(
                    axis.normalize() * rng.random_range(0.0..spread),
                );
                let mut q = (turn * center).into_inner();
                if off_unit {
                    q *= 1.0 + rng.random_range(-5e-7..5e-7);
                }
                let translation = Vector3::from_fn(|_, _| rng.random_range(-500.0..500.0));
                let scale = if seed.is_multiple_of(2) {
                    1.0
                } else {
                    rng.random_range(0.99..1.01)
                };
                Sample::new(Isometry3::from_parts(
                    translation.into(),
                    UnitQuaternion::new_unchecked(q),
                ))
                .with_scale(scale)
            })
            .collect()
    }

    fn weights(seed: u64, k: usize) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed + 1000);
        (0..k)
            .map(|i| {
                if i % 7 == 3 {
                    0.0
                } else {
                    rng.random_range(0.1..3.0)
                }
            })
            .collect()
    }

    /// The one-pass mean against the polar factor of the sum of renormalised
    /// rotation matrices (what the iterative methods start from): translation and
    /// scale to the bit, the rotation within the perturbation bound of the polar
    /// factor, `2 ‖δM‖_F / (σ₂ + σ₃)` with `‖δM‖_F ≤ 24 ε` (8 ε an entry), plus
    /// 16 ε for the two SVDs' own rounding.
    #[test]
    fn the_mean_is_the_renormalised_mean_to_rounding() {
        let mut worst_ratio: f64 = 0.0;
        for seed in 0..60 {
            let k = [1, 2, 3, 7, 100, 1000][seed as usize % 6];
            let spread = [1e-9, 1e-3, 0.05, 0.5, 1.5, 3.0][(seed / 6) as usize % 6];
            let samples = registrations(seed, k, spread, seed % 3 == 1);
            let w = weights(seed, k);
            for weights in [None, Some(w.as_slice())] {
                if weights.is_some_and(|w| w.iter().all(|&x| x == 0.0)) {
                    continue;
                }
                let fast = Chordal::new().average(&samples, weights).unwrap();
                let reference =
                    chordal_mean(&Prepared::new(&samples, weights).unwrap(), Chordal::NAME)
                        .unwrap();
                assert_eq!(
                    fast.target_from_source.translation,
                    reference.target_from_source.translation
                );
                assert_eq!(fast.scale, reference.scale);
                let fit = Chordal::new().fit(&samples, weights).unwrap();
                let [_, s2, s3] = fit.projection.singular_values;
                let bound = 48.0 * f64::EPSILON / (s2 + s3) + 16.0 * f64::EPSILON;
                let angle = rotation_error(&fast.target_from_source, &reference.target_from_source);
                assert!(
                    angle <= bound,
                    "seed {seed}, K = {k}, spread {spread}: {angle:e} > {bound:e}"
                );
                worst_ratio = worst_ratio.max(angle / bound);
                assert_eq!(fast.warnings.len(), reference.warnings.len());
            }
        }
        // The bound is not vacuous: it is within three orders of what happens.
        assert!(worst_ratio > 1e-3, "worst ratio {worst_ratio:e}");
    }

    #[test]
    fn the_mean_rotation_is_orthonormal_with_determinant_one() {
        for (seed, k, spread) in [
            (2, 10_000, 0.02),
            (4, 10_000, 3.0),
            (6, 3, 1e-12),
            (8, 50, 2.0),
        ] {
            for off_unit in [false, true] {
                let samples = registrations(seed, k, spread, off_unit);
                let mean = Chordal::new().average(&samples, None).unwrap();
                let r = mean
                    .target_from_source
                    .rotation
                    .to_rotation_matrix()
                    .into_inner();
                let defect = orthogonality_defect(&r);
                let determinant = r.determinant();
                assert!(
                    defect < 1e-15,
                    "K = {k}, spread {spread}: ‖RᵀR − I‖ = {defect:e}"
                );
                assert!(
                    (determinant - 1.0).abs() < 1e-15,
                    "K = {k}, spread {spread}: det R = {determinant}"
                );
            }
        }
    }

    #[test]
    fn the_fit_is_the_mean_of_the_average() {
        let samples = registrations(5, 200, 0.3, true);
        let w = weights(5, 200);
        let fit = Chordal::new().fit(&samples, Some(&w)).unwrap();
        let average = Chordal::new().average(&samples, Some(&w)).unwrap();
        assert_eq!(fit.target_from_source, average.target_from_source);
        assert_eq!(fit.scale, average.scale);
    }
}
