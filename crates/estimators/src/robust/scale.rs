//! The noise scale and inlier threshold a robust method takes from the data
//! when the user gives none.
//!
//! # How the default threshold is chosen, and why
//! A robust method needs to know how large an inlier's residual may be. A fixed
//! default (once 1, "sub-millimetre noise on millimetre data") is wrong in every
//! other unit: on metre data it accepts 0.77 m outliers. So by default the scale
//! comes from the data, in three steps:
//!
//! 1. **The best minimal-sample fits** (least *k*-th order statistic, a
//!    generalisation of Rousseeuw's 1984 least median of squares, "Least median
//!    of squares regression", JASA 79(388)): hypotheses from minimal samples
//!    (three pairs, drawn as RANSAC draws them, or every triple of a small set),
//!    each scored by the `k`-th smallest residual, `k` the [`SCALE_QUANTILE`]
//!    (20 %) of the usable pairs (at least eight, or all of fewer). The best
//!    hypothesis fits a fifth of the pairs best, so up to 80 % outliers cannot
//!    hide it (the median of LMedS would break at 50 %).
//! 2. **The inliers' own scale**: from that fit, the pairs within a provisional
//!    threshold are refitted by least squares, and the scale is their median
//!    residual over [`MEDIAN_RESIDUAL_PER_SIGMA`]
//!    (the per-axis σ of isotropic Gaussian noise with that median), repeated
//!    until the set stops changing. The median ignores the tail, so the few
//!    outliers a provisional threshold lets in do not move it.
//! 3. **The threshold** is [`THRESHOLD_PER_SIGMA`] (10) times that σ.
//!
//! Why ten, and not a Gaussian quantile such as `√χ²₃(0.99) σ = 3.37 σ`: real
//! inlier errors are heavy-tailed. A trajectory's errors are drift, a mixture
//! of noise levels that change along the run, not one Gaussian: on the public
//! TUM and KITTI sets (fr2_desk ORB-SLAM, fr1_xyz RGBD-SLAM, KITTI 00) the
//! largest residual of the least-squares fit is 4.8 to 5.2 times the σ above,
//! where the Gaussian 99.9 % point is 4.03 σ. A Gaussian threshold rejects the
//! inliers of the worst stretch, and the fit on the rest then differs from the
//! fit on every inlier (IRLS at 3.37 σ rejected 15 good pairs of fr2_desk and
//! moved the rotation by 1.2e-4 rad). Ten σ keeps that tail with a factor of
//! two to spare, and still rejects a blunder of 30 σ (fr2_desk's outliers) by a
//! factor of three. It is also what the old fixed default meant on the data it
//! was chosen for: 1 mm for 0.1 mm noise. What it gives up: an outlier within
//! 10 σ is kept; it moves the fit by at most its share of the pairs times 10 σ.
//!
//! The σ is floored at [`RELATIVE_SCALE_FLOOR`] times the source points' RMS
//! spread, so that exact (noise-free) data gets a threshold of the rounding
//! level rather than 0. Every step is unit-free: multiplying every coordinate
//! by 1000 multiplies σ and the threshold by 1000 and keeps the same pairs.

use framereg_core::{Isometry3, PointPair, RegistrationError};

use super::common::base_weight;
use super::irls::MEDIAN_RESIDUAL_PER_SIGMA;
use super::ransac::required_hypotheses;
use super::sampler::{Xoshiro256StarStar, sample_triple, triple_from_rank, triples};
use super::scoring::CompactModel;
use super::shape::{MIN_TRIANGLE_SHAPE, is_flat_sample};
use crate::Kabsch;
use crate::solver::{MinimalSolver, WeightedSolver};

/// The default inlier threshold, in units of the robust σ (see the [module
/// docs](self) for why ten).
pub const THRESHOLD_PER_SIGMA: f64 = 10.0;

/// The fraction of the usable pairs whose largest residual scores a
/// hypothesis in step 1: the best hypothesis survives up to `1 − q` outliers.
pub const SCALE_QUANTILE: f64 = 0.2;

/// The fewest pairs the scoring order statistic counts (all of them in a
/// smaller set): a minimal fit's own three pairs fit it exactly, so `k` must be
/// well above three.
pub const MIN_SCORED_PAIRS: usize = 8;

/// The σ is at least this times the source's RMS spread: noise-free data
/// gets a threshold of ten times the rounding level, not 0.
pub const RELATIVE_SCALE_FLOOR: f64 = 1e-10;

/// Above this many usable pairs, step 1 scores hypotheses on a seeded random
/// subset of this many (step 2 uses every pair).
pub const SCORING_SUBSET: usize = 4096;

/// The most refits of step 2.
pub const REFINEMENTS: usize = 20;

/// What [`data_scale`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct DataScale {
    /// The robust per-axis noise σ (the data's unit).
    pub sigma: f64,
    /// The inlier threshold, [`THRESHOLD_PER_SIGMA`] σ (the data's unit).
    pub threshold: f64,
    /// The least-squares fit of the pairs within the threshold.
    pub model: Isometry3,
    /// How many pairs are within the threshold of `model`.
    pub inliers: usize,
    /// Minimal samples drawn in step 1.
    pub hypotheses: u64,
}

/// Stream offset of step 1's samples, so that they are not the consensus
/// loop's own.
const STREAM_SALT: u64 = 0x5CA1_E5CA_1E5C_A1E5;

/// The robust scale of `pairs` (those of positive weight) and the threshold
/// of [`THRESHOLD_PER_SIGMA`] scales (see the [module docs](self)).
///
/// `seed` keys the samples; with at most `exhaustive_limit` triples every
/// triple is tried, else as many as draw an all-inlier sample with
/// probability `confidence` when a [`SCALE_QUANTILE`] of the pairs are
/// inliers (860 at 0.999), at most `max_hypotheses`.
///
/// # Errors
/// [`RegistrationError::NoScoredHypothesis`] when every sample was flat or
/// could not be solved; [`RegistrationError::NoConsensus`] when the refits
/// keep fewer than three pairs.
///
/// ```
/// use framereg_core::{Isometry3, Point3, PointPair, Vector3};
/// use framereg_estimators::robust::scale::data_scale;
/// let truth = Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.1, 0.2, 0.3));
/// let mut pairs: Vec<PointPair> = (0..200)
///     .map(|i| {
///         let f = i as f64;
///         let p = Point3::new((0.37 * f).sin(), (0.71 * f).cos(), (0.13 * f).sin());
///         let noise = Vector3::new((3.1 * f).sin(), (5.3 * f).cos(), (7.7 * f).sin()) * 1e-3;
///         PointPair::new(p, truth * p + noise)
///     })
///     .collect();
/// for pair in pairs.iter_mut().step_by(5) {
///     pair.target.x += 0.5; // a fifth of them half a metre off
/// }
/// let found = data_scale(&pairs, None, 7, 0.999, 10_000, 5000)?;
/// assert!(found.sigma > 2e-4 && found.sigma < 2e-3, "{}", found.sigma);
/// assert_eq!(found.inliers, 160);
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
pub fn data_scale(
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    seed: u64,
    confidence: f64,
    max_hypotheses: u64,
    exhaustive_limit: u64,
) -> Result<DataScale, RegistrationError> {
    let usable: Vec<usize> = (0..pairs.len())
        .filter(|&i| base_weight(weights, i) > 0.0)
        .collect();
    let n = usable.len();
    if n < 3 {
        return Err(RegistrationError::TooFewPairs {
            required: 3,
            got: n,
        });
    }
    let floor = RELATIVE_SCALE_FLOOR * source_rms_spread(pairs, &usable);
    let scored = scoring_subset(&usable, seed);
    let k = order_statistic(scored.len());
    let search = best_fit(
        pairs,
        &usable,
        &scored,
        k,
        seed,
        confidence,
        max_hypotheses,
        exhaustive_limit,
    )?;

    // Step 2: the inliers' own scale, from a provisional threshold of ten
    // times the k-th residual (the 20 % point of the χ₃ distribution is 1.00 σ,
    // so about ten σ; more when fewer than all pairs are inliers, which the
    // median of the set then corrects).
    let mut model = search.model;
    let mut residuals = Vec::with_capacity(pairs.len());
    residuals_of(&model, pairs, &mut residuals);
    let mut threshold = THRESHOLD_PER_SIGMA * search.kth_residual.max(floor);
    let mut mask = within(&residuals, &usable, threshold, pairs.len());
    let mut sigma = threshold / THRESHOLD_PER_SIGMA;
    let kabsch = Kabsch::new();
    for _ in 0..REFINEMENTS {
        let count = mask.iter().filter(|&&inside| inside).count();
        if count < 3 {
            return Err(RegistrationError::NoConsensus {
                best_inliers: count,
                required: 3,
            });
        }
        let fit_weights: Vec<f64> = (0..pairs.len())
            .map(|i| {
                if mask[i] {
                    base_weight(weights, i)
                } else {
                    0.0
                }
            })
            .collect();
        let Some(fit) = kabsch.solve_weighted(pairs, Some(&fit_weights)) else {
            break;
        };
        model = fit.target_from_source;
        residuals_of(&model, pairs, &mut residuals);
        let mut inside: Vec<f64> = (0..pairs.len())
            .filter(|&i| mask[i])
            .map(|i| residuals[i])
            .collect();
        sigma = (median(&mut inside) / MEDIAN_RESIDUAL_PER_SIGMA).max(floor);
        threshold = THRESHOLD_PER_SIGMA * sigma;
        let next = within(&residuals, &usable, threshold, pairs.len());
        if next == mask {
            break;
        }
        mask = next;
    }
    let inliers = within(&residuals, &usable, threshold, pairs.len())
        .iter()
        .filter(|&&inside| inside)
        .count();
    Ok(DataScale {
        sigma,
        threshold,
        model,
        inliers,
        hypotheses: search.hypotheses,
    })
}

/// The order statistic (1-based) that scores a hypothesis among `scored` pairs.
fn order_statistic(scored: usize) -> usize {
    ((SCALE_QUANTILE * scored as f64).ceil() as usize)
        .max(MIN_SCORED_PAIRS)
        .min(scored)
}

/// Step 1's outcome.
struct Search {
    model: Isometry3,
    /// The k-th smallest residual of `model` over the scored pairs.
    kth_residual: f64,
    hypotheses: u64,
}

/// Step 1: the minimal-sample fit with the smallest k-th residual.
#[allow(clippy::too_many_arguments)]
fn best_fit(
    pairs: &[PointPair],
    usable: &[usize],
    scored: &[usize],
    k: usize,
    seed: u64,
    confidence: f64,
    max_hypotheses: u64,
    exhaustive_limit: u64,
) -> Result<Search, RegistrationError> {
    let n = usable.len();
    let all = triples(n);
    let exhaustive = all <= exhaustive_limit;
    let budget = if exhaustive { all } else { max_hypotheses };
    let kabsch = Kabsch::new();
    let mut best: Option<(Isometry3, f64)> = None;
    // Enough samples to draw an all-inlier one with `confidence` when only the
    // k scored pairs of the order statistic are inliers (the most outliers it
    // survives): a provisional count from the best fit so far would stop early
    // on a wrong fit, whose k-th residual is large and counts every pair in.
    let required = if exhaustive {
        budget
    } else {
        let k_of_usable = (k * n).div_ceil(scored.len().max(1));
        required_hypotheses(k_of_usable, n, confidence, budget)
    };
    let (mut degenerate, mut solver_failed) = (0u64, 0u64);
    let mut squared = Vec::with_capacity(scored.len());
    let mut h = 0;
    while h < budget && h < required {
        let [a, b, c] = if exhaustive {
            triple_from_rank(h)
        } else {
            let mut rng = Xoshiro256StarStar::for_stream(seed ^ STREAM_SALT, h);
            sample_triple(&mut rng, n)
        };
        h += 1;
        let sample = [pairs[usable[a]], pairs[usable[b]], pairs[usable[c]]];
        if is_flat_sample(&sample) {
            degenerate += 1;
            continue;
        }
        let Some(hypothesis) = kabsch.solve_minimal(&sample) else {
            solver_failed += 1;
            continue;
        };
        let model = CompactModel::new(&hypothesis.target_from_source);
        squared.clear();
        squared.extend(scored.iter().map(|&i| model.squared_residual(&pairs[i])));
        let (_, kth, _) = squared.select_nth_unstable_by(k - 1, f64::total_cmp);
        let kth = *kth;
        if best.is_none_or(|(_, top)| kth < top) {
            best = Some((hypothesis.target_from_source, kth));
        }
    }
    match best {
        Some((model, kth)) => Ok(Search {
            model,
            kth_residual: kth.sqrt(),
            hypotheses: h,
        }),
        None => Err(RegistrationError::NoScoredHypothesis {
            hypotheses: h,
            degenerate,
            inconsistent: 0,
            solver_failed,
            shape_tolerance: MIN_TRIANGLE_SHAPE,
            threshold: f64::NAN,
        }),
    }
}

/// The usable pairs step 1 scores on: all of them up to [`SCORING_SUBSET`],
/// else a seeded random subset of that many (a partial Fisher–Yates shuffle),
/// in input order.
fn scoring_subset(usable: &[usize], seed: u64) -> Vec<usize> {
    if usable.len() <= SCORING_SUBSET {
        return usable.to_vec();
    }
    let mut shuffled = usable.to_vec();
    let mut rng = Xoshiro256StarStar::for_stream(seed ^ STREAM_SALT, u64::MAX);
    for i in 0..SCORING_SUBSET {
        let j = i + rng.below((shuffled.len() - i) as u64) as usize;
        shuffled.swap(i, j);
    }
    let mut chosen = shuffled[..SCORING_SUBSET].to_vec();
    chosen.sort_unstable();
    chosen
}

/// `|T pᵢ − qᵢ|` for every pair into `out`.
fn residuals_of(model: &Isometry3, pairs: &[PointPair], out: &mut Vec<f64>) {
    let compact = CompactModel::new(model);
    out.clear();
    out.extend(pairs.iter().map(|p| compact.squared_residual(p).sqrt()));
}

/// The mask of the usable pairs with a residual at most `threshold`.
fn within(residuals: &[f64], usable: &[usize], threshold: f64, n: usize) -> Vec<bool> {
    let mut mask = vec![false; n];
    for &i in usable {
        mask[i] = residuals[i] <= threshold;
    }
    mask
}

/// The median (the mean of the middle two of an even count); 0 when empty.
fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let (len, middle) = (values.len(), values.len() / 2);
    let (lower, upper, _) = values.select_nth_unstable_by(middle, f64::total_cmp);
    let upper = *upper;
    if len.is_multiple_of(2) {
        let below = lower.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        0.5 * (upper + below)
    } else {
        upper
    }
}

/// The RMS distance of the usable source points from their centroid.
pub(crate) fn source_rms_spread(pairs: &[PointPair], usable: &[usize]) -> f64 {
    if usable.is_empty() {
        return 0.0;
    }
    let count = usable.len() as f64;
    let centroid = usable
        .iter()
        .fold(framereg_core::Vector3::zeros(), |sum, &i| {
            sum + pairs[i].source.coords
        })
        / count;
    let sum: f64 = usable
        .iter()
        .map(|&i| (pairs[i].source.coords - centroid).norm_squared())
        .sum();
    (sum / count).sqrt()
}
