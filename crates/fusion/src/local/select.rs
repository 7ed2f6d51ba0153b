//! Choosing the number of zones and the blend bandwidth by K-fold
//! cross-validation.
//!
//! The pairs (those with positive weight) are shuffled with the problem's seed and
//! dealt into `F` folds. For every candidate zone count `k` and every fold, zones
//! are fitted on the other `F − 1` folds and the held-out pairs are mapped — by
//! the nearest zone and by the blend at each candidate bandwidth — and the mean
//! held-out error `‖f(xᵢ) − yᵢ‖` is recorded. The count (and bandwidth) with the
//! lowest mean error wins; a tie goes to fewer zones and the wider bandwidth.
//! The folds' zones are fitted on the cheap path (the estimator's `fit` with the refusals of its `estimate`): the
//! same transforms, without the diagnostics.
//! Every fit is seeded the same way, so the choice does not depend on the number
//! of threads that run the folds.
//!
//! (Cross-validation for model selection: M. Stone, "Cross-validatory choice and
//! assessment of statistical predictions", J. R. Stat. Soc. B 36, 1974; T. Hastie,
//! R. Tibshirani, J. Friedman, *The Elements of Statistical Learning*, 2nd ed.,
//! 2009, §7.10.)

use framereg_core::{Estimator, Mapping, PointPair, Problem};
use rand_xoshiro::Xoshiro256Plus;
use rand_xoshiro::rand_core::{RngCore, SeedableRng};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::blend::{AnchoredMaps, QueryMode, median_neighbour_distance};
use super::zones::{Zone, ZoneSettings, fit_zones};
use crate::checked_fit::Checks;
use crate::error::FusionError;

/// The bandwidth factors (times the zone spacing) cross-validation tries.
pub const BANDWIDTH_FACTORS: [f64; 7] = [0.15, 0.25, 0.35, 0.5, 0.7, 1.0, 1.4];

/// The held-out error of one zone count.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZoneScore {
    /// The zone count asked of k-means.
    pub zones: usize,
    /// Mean held-out error of the nearest-zone map (the caller's length unit);
    /// infinite when the count could not be fitted.
    pub nearest: f64,
    /// Mean held-out error of the blend, one per factor of [`BANDWIDTH_FACTORS`].
    pub blended: Vec<f64>,
}

/// What cross-validation chose, and the scores it chose from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Selection {
    /// Number of folds.
    pub folds: usize,
    /// One score per candidate zone count.
    pub scores: Vec<ZoneScore>,
    /// The zone count chosen.
    pub zones: usize,
    /// The bandwidth factor chosen (times the zone spacing).
    pub bandwidth_factor: f64,
}

/// The spacing a relative bandwidth multiplies: the median distance from a zone
/// centre to the nearest other centre (the zone's RMS spread for one zone).
pub(crate) fn zone_spacing(zones: &[Zone]) -> f64 {
    let centers: Vec<framereg_core::Point3> = zones.iter().map(|z| z.center).collect();
    median_neighbour_distance(&centers).unwrap_or_else(|| {
        let spread = zones.first().map_or(1.0, |z| z.rms_spread);
        if spread > 0.0 { spread } else { 1.0 }
    })
}

/// Anchored maps of fitted zones at `factor` times their spacing.
pub(crate) fn maps_of(
    zones: &[Zone],
    factor: f64,
    mode: QueryMode,
) -> Result<AnchoredMaps, FusionError> {
    AnchoredMaps::new(
        zones.iter().map(Zone::anchor).collect(),
        factor * zone_spacing(zones),
        mode,
    )
}

/// Scores every candidate zone count by `folds`-fold cross-validation.
pub(crate) fn cross_validate(
    problem: &Problem<'_>,
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    estimator: &dyn Estimator,
    candidates: &[usize],
    folds: usize,
    settings: &ZoneSettings,
) -> Result<Vec<ZoneScore>, FusionError> {
    let n = pairs.len();
    let folds = folds.clamp(2, n.max(2));
    let fold_of = deal(n, folds, problem.seed());
    let jobs: Vec<(usize, usize)> = candidates
        .iter()
        .flat_map(|&k| (0..folds).map(move |f| (k, f)))
        .collect();
    let results: Vec<Result<Option<FoldErrors>, FusionError>> = jobs
        .par_iter()
        .map(|&(k, fold)| {
            let train: Vec<usize> = (0..n).filter(|&i| fold_of[i] != fold).collect();
            let test: Vec<usize> = (0..n).filter(|&i| fold_of[i] == fold).collect();
            let train_pairs: Vec<PointPair> = train.iter().map(|&i| pairs[i]).collect();
            let train_weights: Option<Vec<f64>> =
                weights.map(|w| train.iter().map(|&i| w[i]).collect());
            let sub = problem.with_pairs(&train_pairs, train_weights.as_deref());
            let fit = match fit_zones(
                &sub,
                &train_pairs,
                train_weights.as_deref(),
                estimator,
                k,
                settings,
                Checks::Refusals,
            ) {
                Ok(fit) => fit,
                Err(FusionError::ZoneUnfit { .. }) => return Ok(None),
                Err(error) => return Err(error),
            };
            let mut errors = FoldErrors {
                count: test.len(),
                nearest: 0.0,
                blended: vec![0.0; BANDWIDTH_FACTORS.len()],
            };
            let nearest = maps_of(&fit.zones, 1.0, QueryMode::Nearest)?;
            let blends: Vec<AnchoredMaps> = BANDWIDTH_FACTORS
                .iter()
                .map(|&f| maps_of(&fit.zones, f, QueryMode::Blended))
                .collect::<Result<_, _>>()?;
            for &i in &test {
                let (x, y) = (pairs[i].source, pairs[i].target);
                errors.nearest += (nearest.map_point(&x) - y).norm();
                for (sum, maps) in errors.blended.iter_mut().zip(&blends) {
                    *sum += (maps.map_point(&x) - y).norm();
                }
            }
            Ok(Some(errors))
        })
        .collect();

    let mut scores = Vec::with_capacity(candidates.len());
    for (c, &k) in candidates.iter().enumerate() {
        let mut total = FoldErrors {
            count: 0,
            nearest: 0.0,
            blended: vec![0.0; BANDWIDTH_FACTORS.len()],
        };
        let mut feasible = true;
        for result in &results[c * folds..(c + 1) * folds] {
            match result {
                Ok(Some(errors)) => {
                    total.count += errors.count;
                    total.nearest += errors.nearest;
                    total
                        .blended
                        .iter_mut()
                        .zip(&errors.blended)
                        .for_each(|(t, e)| *t += e);
                }
                Ok(None) => feasible = false,
                Err(error) => return Err(error.clone()),
            }
        }
        let count = total.count.max(1) as f64;
        scores.push(if feasible {
            ZoneScore {
                zones: k,
                nearest: total.nearest / count,
                blended: total.blended.iter().map(|e| e / count).collect(),
            }
        } else {
            ZoneScore {
                zones: k,
                nearest: f64::INFINITY,
                blended: vec![f64::INFINITY; BANDWIDTH_FACTORS.len()],
            }
        });
    }
    Ok(scores)
}

/// The best zone count for `mode` and, at it, the best bandwidth factor.
pub(crate) fn choose(scores: &[ZoneScore], mode: QueryMode) -> Option<(usize, f64)> {
    let score_of = |s: &ZoneScore| match mode {
        QueryMode::Nearest => s.nearest,
        QueryMode::Blended => s.blended.iter().copied().fold(f64::INFINITY, f64::min),
    };
    let best = scores
        .iter()
        .filter(|s| score_of(s).is_finite())
        .min_by(|a, b| {
            score_of(a)
                .total_cmp(&score_of(b))
                .then(a.zones.cmp(&b.zones))
        })?;
    let (factor_index, _) = best
        .blended
        .iter()
        .enumerate()
        .rev()
        .min_by(|(_, a), (_, b)| a.total_cmp(b))
        .unwrap_or((BANDWIDTH_FACTORS.len() / 2, &0.0));
    Some((best.zones, BANDWIDTH_FACTORS[factor_index]))
}

struct FoldErrors {
    count: usize,
    nearest: f64,
    blended: Vec<f64>,
}

/// Fold numbers `0..folds` for `n` items, dealt after a seeded Fisher–Yates shuffle.
fn deal(n: usize, folds: usize, seed: u64) -> Vec<usize> {
    let mut order: Vec<usize> = (0..n).collect();
    let mut rng = Xoshiro256Plus::seed_from_u64(seed ^ 0xF01D_5EED);
    for i in (1..n).rev() {
        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
        order.swap(i, j);
    }
    let mut fold_of = vec![0; n];
    for (position, &i) in order.iter().enumerate() {
        fold_of[i] = position % folds;
    }
    fold_of
}
