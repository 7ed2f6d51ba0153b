//! [`leave_one_out`]: refit without each pair, and Baarda's data-snooping w-test
//! to name a blunder.
//!
//! For each pair `i` the method is refitted without it (`T₋ᵢ`, the cheap
//! [`Estimator::fit`]) and the report says
//! - `loo_distance`: how far the pair lands from the refit, `‖qᵢ − T₋ᵢ pᵢ‖` (the
//!   deleted residual: a blunder cannot pull the refit toward itself);
//! - `moved_translation`: how far leaving it out moves the map at the centroid of
//!   the source points, `‖T₋ᵢ c − T̂ c‖`, and `moved_rotation_deg`, the angle of
//!   `R₋ᵢ R̂ᵀ`;
//! - `w`: its standardised residual in the w-test of W. Baarda, "A testing
//!   procedure for use in geodetic networks", Netherlands Geodetic Commission,
//!   1968: `w = e / (σ √qᵢᵢ)`, `qᵢᵢ` the redundancy (cofactor) of the residual.
//!
//! # The w-test of a 3-D point
//! A pair's residual `eᵢ = qᵢ − T̂ pᵢ` is a 3-vector with cofactor
//! `Qᵢ = I/wᵢ − Jᵢ H⁻¹ Jᵢᵀ` (the 3×3 block of `I − J (JᵀWJ)⁻¹ JᵀW`, the model of
//! [`RegistrationCovariance`](crate::RegistrationCovariance)). The test of "pair
//! `i` has a blunder in an unknown direction" is `w² = eᵢᵀ Qᵢ⁻¹ eᵢ / σ²`, χ²₃ under
//! the null hypothesis (Teunissen, "Testing Theory", Delft 2000, §4.4, the test of a
//! 3-D point); for an isotropic `Qᵢ = qᵢᵢ I` it is Baarda's `w = ‖eᵢ‖/(σ √qᵢᵢ)`.
//! A pair is flagged by Baarda's iterative data snooping: while the largest `w`
//! exceeds `√χ²₃(1 − α)` (α = 0.001: 4.03), that pair is flagged, the fit is redone
//! without it and the others are tested again (one blunder leaks into the other
//! residuals, so only the largest is rejected at a time). The reported `w` are
//! those of the full fit. `σ` is the per-axis
//! σ̂ of the residuals (`Σ wᵢ ‖eᵢ‖²/(3N − 6)`), or given; a blunder inflates σ̂,
//! which makes the test conservative (Pope's τ-test uses the same statistic with
//! the τ distribution). With σ̂ from the same residuals `w` cannot exceed
//! `√(3N − 6)` (the blunder's residual cannot hold more than all of them), so at
//! α = 0.001 (critical 4.03) no pair of a set of 7 or fewer can be flagged: give
//! the a-priori σ there. The cofactor is that of a least-squares fit: for a method
//! that fits a subset exactly the w of the other pairs is not meaningful.

use framereg_core::{Estimator, Isometry3, Matrix3, Point3, PointPair, Problem, Vector3};
use rayon::prelude::*;
use serde::Serialize;

use crate::chi_square_mixture::chi_square_quantile;
use crate::error::UncertaintyError;
use crate::noise::weighted_square_sum;
use crate::registration_covariance::{invert_information, point_jacobian};

/// The default significance of the w-test.
pub const DEFAULT_ALPHA: f64 = 0.001;

/// What leaving one pair out showed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LeftOut {
    /// The pair (0-based, input order).
    pub index: usize,
    /// Its residual in the full fit, `‖qᵢ − T̂ pᵢ‖`.
    pub residual: f64,
    /// Its distance from the refit without it, `‖qᵢ − T₋ᵢ pᵢ‖`.
    pub loo_distance: f64,
    /// Its w statistic (`None` for a pair of weight 0, or with no redundancy).
    pub w: Option<f64>,
    /// Rejected by the iterative data snooping (see the module docs).
    pub flagged: bool,
    /// How far leaving it out moves the map at the source centroid.
    pub moved_translation: f64,
    /// The rotation angle leaving it out adds, in degrees.
    pub moved_rotation_deg: f64,
}

/// A leave-one-out report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeaveOneOut {
    /// The per-axis σ the test used.
    pub sigma: f64,
    /// The significance α.
    pub alpha: f64,
    /// The critical value `√χ²₃(1 − α)`.
    pub critical_w: f64,
    /// One per pair, in input order.
    pub pairs: Vec<LeftOut>,
}

/// Leaves each pair out in turn (see the module docs). `target_from_source` is the
/// full fit; `sigma` the a-priori per-axis σ (Baarda) or `None` for σ̂ from the
/// residuals.
///
/// # Errors
/// [`UncertaintyError::InvalidProbability`] for α outside (0, 1);
/// [`UncertaintyError::NoRedundancy`] below 4 pairs of positive weight (one left
/// out must leave 3); [`UncertaintyError::Degenerate`] for points that do not
/// determine the fit; the error of a refit, as
/// [`UncertaintyError::Registration`].
///
/// ```
/// use framereg_core::{Estimator, PointPair, Problem};
/// use framereg_estimators::Kabsch;
/// use framereg_uncertainty::leave_one_out;
/// let mut pairs: Vec<PointPair> = (0..10)
///     .map(|i| {
///         let p = [(i % 4) as f64 * 100.0, (i / 4) as f64 * 100.0, ((i * 7) % 5) as f64 * 30.0];
///         let wobble = 0.02 * (((i * 37) % 11) as f64 - 5.0) / 5.0;
///         PointPair::from_arrays(p, [p[0] + wobble, p[1] - wobble, p[2] + 0.5 * wobble])
///     })
///     .collect();
/// pairs[6].target.y += 2.0; // a blunder
/// let fit = Kabsch::new().fit(&Problem::new(&pairs))?;
/// let report = leave_one_out(&Kabsch::new(), &pairs, None, &fit.target_from_source, None, 0.001)?;
/// let flagged: Vec<usize> = report.pairs.iter().filter(|p| p.flagged).map(|p| p.index).collect();
/// assert_eq!(flagged, [6]);
/// # Ok::<(), framereg_uncertainty::UncertaintyError>(())
/// ```
pub fn leave_one_out(
    estimator: &dyn Estimator,
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    target_from_source: &Isometry3,
    sigma_given: Option<f64>,
    alpha: f64,
) -> Result<LeaveOneOut, UncertaintyError> {
    let sigma = sigma_given;
    if !(alpha > 0.0 && alpha < 1.0) {
        return Err(UncertaintyError::InvalidProbability { value: alpha });
    }
    let weight = |i: usize| weights.map_or(1.0, |w| w[i]);
    let (sigma, statistics) = w_statistics(pairs, weights, target_from_source, sigma)?;
    let critical_w = chi_square_quantile(3, 1.0 - alpha).sqrt();
    let flagged = data_snooping(
        estimator,
        pairs,
        weights,
        &statistics,
        sigma_given,
        critical_w,
    );
    let (mut centroid, mut total) = (Vector3::zeros(), 0.0);
    for (i, pair) in pairs.iter().enumerate() {
        let w = weight(i);
        if w > 0.0 {
            centroid += pair.source.coords * w;
            total += w;
        }
    }
    let source_centroid = Point3::from(centroid / total);
    let reports: Vec<Result<LeftOut, UncertaintyError>> = (0..pairs.len())
        .into_par_iter()
        .map(|i| {
            let pair = &pairs[i];
            let residual_vector = pair.target - target_from_source * pair.source;
            let mut kept = Vec::with_capacity(pairs.len() - 1);
            let mut kept_weights = Vec::with_capacity(pairs.len() - 1);
            for (j, other) in pairs.iter().enumerate() {
                if j != i {
                    kept.push(*other);
                    kept_weights.push(weight(j));
                }
            }
            let mut problem = Problem::new(&kept);
            if weights.is_some() {
                problem = problem.with_weights(&kept_weights);
            }
            let refit = estimator.fit(&problem)?.target_from_source;
            let moved = refit * source_centroid - target_from_source * source_centroid;
            let turn = refit.rotation * target_from_source.rotation.inverse();
            Ok(LeftOut {
                index: i,
                residual: residual_vector.norm(),
                loo_distance: (pair.target - refit * pair.source).norm(),
                w: statistics[i],
                flagged: flagged[i],
                moved_translation: moved.norm(),
                moved_rotation_deg: turn.angle().to_degrees(),
            })
        })
        .collect();
    Ok(LeaveOneOut {
        sigma,
        alpha,
        critical_w,
        pairs: reports.into_iter().collect::<Result<_, _>>()?,
    })
}

/// The per-axis σ (given, or `√(Σ wᵢ‖eᵢ‖²/(3N − 6))`) and every pair's `w` at
/// the fit `target_from_source` (`None` for a pair of weight 0).
fn w_statistics(
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    target_from_source: &Isometry3,
    sigma: Option<f64>,
) -> Result<(f64, Vec<Option<f64>>), UncertaintyError> {
    let weight = |i: usize| weights.map_or(1.0, |w| w[i]);
    let (square_sum, count) = weighted_square_sum(pairs, weights, target_from_source);
    if count < 4 {
        return Err(UncertaintyError::NoRedundancy { pairs: count });
    }
    let sigma = match sigma {
        Some(sigma) if sigma.is_finite() && sigma > 0.0 => sigma,
        Some(sigma) => return Err(UncertaintyError::InvalidFle { value: sigma }),
        None => (square_sum / (3 * count - 6) as f64).sqrt(),
    };
    // The normal matrix H = Σ wᵢ Jᵢᵀ Jᵢ about the mapped centroid (the cofactors
    // do not depend on where ν is stated).
    let (mut centroid, mut total) = (Vector3::zeros(), 0.0);
    for (i, pair) in pairs.iter().enumerate() {
        let w = weight(i);
        if w > 0.0 {
            centroid += (target_from_source * pair.source).coords * w;
            total += w;
        }
    }
    let centroid = centroid / total;
    let mut information = nalgebra::Matrix6::zeros();
    for (i, pair) in pairs.iter().enumerate() {
        let w = weight(i);
        if w > 0.0 {
            let jacobian = point_jacobian(&((target_from_source * pair.source).coords - centroid));
            information += jacobian.transpose() * jacobian * w;
        }
    }
    let inverse = invert_information(&information)?;
    let statistics = pairs
        .iter()
        .enumerate()
        .map(|(i, pair)| {
            let w = weight(i);
            if w <= 0.0 {
                return None;
            }
            let jacobian = point_jacobian(&((target_from_source * pair.source).coords - centroid));
            let cofactor: Matrix3 =
                Matrix3::identity() / w - jacobian * inverse * jacobian.transpose();
            standardised(
                &cofactor,
                &(pair.target - target_from_source * pair.source),
                sigma,
            )
        })
        .collect();
    Ok((sigma, statistics))
}

/// Baarda's iterative data snooping: while the largest `w` exceeds the critical
/// value, flag that pair, refit without it (weight 0) and test the rest again —
/// one blunder spreads into the other residuals, so only the largest is
/// rejected at a time. Stops when fewer than 4 pairs would remain.
fn data_snooping(
    estimator: &dyn Estimator,
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    first: &[Option<f64>],
    sigma: Option<f64>,
    critical_w: f64,
) -> Vec<bool> {
    let mut active: Vec<f64> = (0..pairs.len())
        .map(|i| weights.map_or(1.0, |w| w[i]))
        .collect();
    let mut flagged = vec![false; pairs.len()];
    let mut statistics = first.to_vec();
    loop {
        let largest = statistics
            .iter()
            .enumerate()
            .filter_map(|(i, w)| w.map(|w| (i, w)))
            .fold(None, |best: Option<(usize, f64)>, (i, w)| match best {
                Some((_, b)) if b >= w => best,
                _ => Some((i, w)),
            });
        let Some((worst, w)) = largest else { break };
        if w <= critical_w {
            break;
        }
        flagged[worst] = true;
        active[worst] = 0.0;
        if active.iter().filter(|&&w| w > 0.0).count() < 4 {
            break;
        }
        // A remaining set that cannot be refitted or tested (degenerate once the
        // flagged pairs are out) ends the search with the flags found so far.
        let problem = Problem::new(pairs).with_weights(&active);
        let Ok(refit) = estimator.fit(&problem) else {
            break;
        };
        match w_statistics(pairs, Some(&active), &refit.target_from_source, sigma) {
            Ok((_, next)) => statistics = next,
            Err(_) => break,
        }
    }
    flagged
}

/// `√(eᵀ Q⁻¹ e)/σ` on the range of the cofactor `Q` (its pseudo-inverse: a
/// direction with no redundancy carries no test); `None` when `Q` is zero.
fn standardised(cofactor: &Matrix3, residual: &Vector3, sigma: f64) -> Option<f64> {
    let symmetric = (cofactor + cofactor.transpose()) * 0.5;
    let eigen = symmetric.symmetric_eigen();
    let largest = eigen.eigenvalues.max();
    if largest <= 1e-12 {
        return None;
    }
    let mut quadratic = 0.0;
    for k in 0..3 {
        let q = eigen.eigenvalues[k];
        if q > 1e-9 * largest {
            let along = eigen.eigenvectors.column(k).dot(residual);
            quadratic += along * along / q;
        }
    }
    Some(quadratic.sqrt() / sigma)
}
