//! Point pairs from two pose streams: the robot's (or an estimator's) and a
//! tracker's, matched by timestamp (TUM) or by line (KITTI).
//!
//! ## Matching by timestamp
//! The estimate's times are shifted by a constant `offset` (seconds; `t_est +
//! offset` is compared with `t_ref`) and each sample of the stream **with fewer
//! samples** is walked in time order (the estimate when both have as many). For
//! each, the nearest **unused** sample of the other stream with
//! `|Δt| <= max_diff` (default 0.01 s) becomes its partner; of two equally near,
//! the earlier. A sample with no partner is dropped, with the reason:
//! [`DropReason::NoPartnerWithinTolerance`] (the nearest sample of the other
//! stream, used or not, is further than `max_diff`) or
//! [`DropReason::PartnersTaken`] (every sample within `max_diff` was already
//! taken by an earlier sample).
//!
//! ## Agreement with evo
//! This is `evo.core.sync.associate_trajectories(ref, est, max_diff,
//! offset_2)` (evo 1.x): the same walk over the shorter stream, the same
//! inclusive tolerance, the same tie rule (NumPy's `argmin` takes the first,
//! earlier, index), the offset applied the same way (added to the longer
//! stream's times when that is the estimate, subtracted from them when it is the
//! reference), so the time differences are bit for bit evo's. One difference,
//! which the issue asks for: evo may give one sample of the longer stream to
//! several samples of the shorter one (when the shorter stream is denser
//! locally, e.g. at repeated timestamps); here a sample is used at most once,
//! and the later sample takes the nearest *unused* partner or is dropped. On
//! data where evo uses no sample twice the two agree exactly. Also unlike evo,
//! timestamps must not decrease (see [`Trajectory`]).
//!
//! ## Matching by line
//! Streams without timestamps (KITTI) are matched line by line and must have the
//! same length.
//!
//! The pairs are `source = estimate position`, `target = reference position`
//! (the translations of the poses): a registration of them maps the estimate's
//! frame into the reference's.

use serde::{Deserialize, Serialize};

use framereg_core::{Point3, PointPair};

use crate::error::{AcquireError, Stream, require_finite, require_non_negative};
use crate::stream::{StreamCheck, StreamReport, StreamWarning};
use crate::trajectory::Trajectory;
use crate::unused::UnusedIndices;

/// How two streams are matched.
///
/// Defaults: `max_diff` 0.01 s, offset 0 s, the default [`StreamCheck`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AssociationParams {
    max_diff: f64,
    offset: f64,
    check: StreamCheck,
}

impl Default for AssociationParams {
    fn default() -> Self {
        Self {
            max_diff: Self::DEFAULT_MAX_DIFF,
            offset: 0.0,
            check: StreamCheck::default(),
        }
    }
}

impl AssociationParams {
    /// The default tolerance, seconds (evo's).
    pub const DEFAULT_MAX_DIFF: f64 = 0.01;

    /// The defaults.
    ///
    /// ```
    /// use framereg_acquire::associate::AssociationParams;
    /// let params = AssociationParams::new().with_max_diff(0.02)?.with_offset(-0.5)?;
    /// assert_eq!((params.max_diff(), params.offset()), (0.02, -0.5));
    /// # Ok::<(), framereg_acquire::AcquireError>(())
    /// ```
    pub fn new() -> Self {
        Self::default()
    }

    /// The largest accepted `|t_ref − (t_est + offset)|`, seconds (`>= 0`;
    /// inclusive). Default: 0.01 s.
    ///
    /// # Errors
    ///
    /// [`AcquireError::InvalidParameter`] unless finite and `>= 0`.
    pub fn with_max_diff(self, max_diff: f64) -> Result<Self, AcquireError> {
        require_non_negative("max_diff", max_diff)?;
        Ok(Self { max_diff, ..self })
    }

    /// The constant offset added to the estimate's timestamps, seconds.
    /// Default: 0.
    ///
    /// # Errors
    ///
    /// [`AcquireError::InvalidParameter`] unless finite.
    pub fn with_offset(self, offset: f64) -> Result<Self, AcquireError> {
        require_finite("offset", offset)?;
        Ok(Self { offset, ..self })
    }

    /// The stream health thresholds.
    #[must_use]
    pub fn with_check(self, check: StreamCheck) -> Self {
        Self { check, ..self }
    }

    /// The tolerance, seconds.
    pub fn max_diff(&self) -> f64 {
        self.max_diff
    }

    /// The offset, seconds.
    pub fn offset(&self) -> f64 {
        self.offset
    }

    /// The stream health thresholds.
    pub fn check(&self) -> &StreamCheck {
        &self.check
    }
}

/// One matched pair of samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Match {
    /// Index of the estimate's sample.
    pub estimate_index: usize,
    /// Index of the reference's sample.
    pub reference_index: usize,
    /// The estimate's timestamp as written (without the offset), seconds.
    pub estimate_time: Option<f64>,
    /// The reference's timestamp, seconds.
    pub reference_time: Option<f64>,
    /// `t_ref − (t_est + offset)`, seconds (`None` when matched by line).
    pub time_diff: Option<f64>,
}

/// Why a sample of the walked stream found no partner.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum DropReason {
    /// The nearest sample of the other stream is further than the tolerance.
    NoPartnerWithinTolerance {
        /// The smallest `|Δt|` to any sample of the other stream, seconds.
        nearest_diff: f64,
    },
    /// Every sample within the tolerance was already used.
    PartnersTaken {
        /// How many samples were within the tolerance.
        candidates: usize,
    },
}

/// A sample of the walked stream that was not matched.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DroppedSample {
    /// Which stream (the walked one).
    pub stream: Stream,
    /// Its index.
    pub index: usize,
    /// Its timestamp as written, seconds.
    pub time: f64,
    /// Why.
    pub reason: DropReason,
}

/// How a result was matched.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum AssociationMethod {
    /// By nearest timestamp.
    Timestamps {
        /// The tolerance, seconds.
        max_diff: f64,
        /// The offset added to the estimate's times, seconds.
        offset: f64,
    },
    /// Line by line.
    Index,
}

/// Matched samples of two streams and everything that was left out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Association {
    /// How the streams were matched.
    pub method: AssociationMethod,
    /// The stream that was walked (the one with fewer samples; the estimate
    /// for equal lengths and for matching by line).
    pub walked: Stream,
    /// The matches, in the walked stream's order.
    pub matches: Vec<Match>,
    /// One pair per match: source = estimate position, target = reference
    /// position.
    pub pairs: Vec<PointPair>,
    /// The walked stream's samples that were not matched.
    pub dropped: Vec<DroppedSample>,
    /// How many samples of the other stream were not used.
    pub unused: usize,
    /// The estimate stream's health.
    pub estimate_report: StreamReport,
    /// The reference stream's health.
    pub reference_report: StreamReport,
}

/// The figures the command line prints (`--json` writes this object).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AssociationSummary {
    /// Pairs matched.
    pub n_pairs: usize,
    /// The estimate's timestamp of the first pair, seconds.
    pub first_timestamp: Option<f64>,
    /// The estimate's timestamp of the last pair, seconds.
    pub last_timestamp: Option<f64>,
    /// Samples of the walked stream that were not matched.
    pub dropped: usize,
    /// Of those, how many had partners, all already taken.
    pub dropped_partners_taken: usize,
    /// Samples of the other stream that were not used.
    pub unused: usize,
    /// The stream walked.
    pub walked: Stream,
    /// Samples in the estimate.
    pub estimate_samples: usize,
    /// Samples in the reference.
    pub reference_samples: usize,
    /// The largest `|Δt|` of a pair, seconds.
    pub max_abs_time_diff: Option<f64>,
    /// The mean `|Δt|` of the pairs, seconds.
    pub mean_abs_time_diff: Option<f64>,
    /// The tolerance, seconds (`None` when matched by line).
    pub max_diff: Option<f64>,
    /// The offset, seconds (`None` when matched by line).
    pub offset: Option<f64>,
    /// The streams' warnings, as text, each prefixed with its stream.
    pub warnings: Vec<String>,
}

impl Association {
    /// The number of pairs.
    pub fn n_pairs(&self) -> usize {
        self.pairs.len()
    }

    /// Each stream's warnings with the stream they are about.
    pub fn warnings(&self) -> Vec<(Stream, StreamWarning)> {
        let tag = |s: Stream, r: &StreamReport| {
            r.warnings.iter().map(move |w| (s, *w)).collect::<Vec<_>>()
        };
        let mut all = tag(Stream::Estimate, &self.estimate_report);
        all.extend(tag(Stream::Reference, &self.reference_report));
        all
    }

    /// The summary the command line prints.
    pub fn summary(&self) -> AssociationSummary {
        let diffs: Vec<f64> = self
            .matches
            .iter()
            .filter_map(|m| m.time_diff.map(f64::abs))
            .collect();
        let (max_diff, offset) = match self.method {
            AssociationMethod::Timestamps { max_diff, offset } => (Some(max_diff), Some(offset)),
            AssociationMethod::Index => (None, None),
        };
        AssociationSummary {
            n_pairs: self.n_pairs(),
            first_timestamp: self.matches.first().and_then(|m| m.estimate_time),
            last_timestamp: self.matches.last().and_then(|m| m.estimate_time),
            dropped: self.dropped.len(),
            dropped_partners_taken: self
                .dropped
                .iter()
                .filter(|d| matches!(d.reason, DropReason::PartnersTaken { .. }))
                .count(),
            unused: self.unused,
            walked: self.walked,
            estimate_samples: self.estimate_report.samples,
            reference_samples: self.reference_report.samples,
            max_abs_time_diff: diffs.iter().copied().reduce(f64::max),
            mean_abs_time_diff: (!diffs.is_empty())
                .then(|| diffs.iter().sum::<f64>() / diffs.len() as f64),
            max_diff,
            offset,
            warnings: self
                .warnings()
                .iter()
                .map(|(s, w)| format!("{s}: {w}"))
                .collect(),
        }
    }
}

/// Matches two streams: by timestamp when both have timestamps, line by line
/// when neither has (module docs).
///
/// # Errors
///
/// [`AcquireError::EmptyStream`], [`AcquireError::MissingTimestamps`] when only
/// one stream has timestamps, [`AcquireError::LengthMismatch`] for streams of
/// different lengths matched by line, [`AcquireError::NoMatches`] when no
/// timestamps match.
///
/// ```
/// use framereg_acquire::associate::{associate, AssociationParams, DropReason};
/// use framereg_acquire::trajectory::Trajectory;
///
/// // The robot at 10 Hz, a tracker at 25 Hz with 3 ms of jitter and a gap.
/// let robot = Trajectory::parse_tum(
///     "0.0 0 0 0 0 0 0 1\n0.1 1 0 0 0 0 0 1\n0.2 2 0 0 0 0 0 1\n0.3 3 0 0 0 0 0 1\n",
/// )?;
/// let tracker = Trajectory::parse_tum(
///     "0.003 10 0 0 0 0 0 1\n0.041 10 0 0 0 0 0 1\n0.079 11 0 0 0 0 0 1\n0.098 11 0 0 0 0 0 1\n\
///      0.122 11 0 0 0 0 0 1\n0.3 13 0 0 0 0 0 1\n",
/// )?;
/// let result = associate(&robot, &tracker, &AssociationParams::new())?;
/// assert_eq!(result.n_pairs(), 3);
/// assert_eq!(result.pairs[1].target.x, 11.0); // t = 0.1 matched 0.098
/// assert_eq!(result.dropped.len(), 1);        // t = 0.2: nothing within 10 ms
/// assert!(matches!(result.dropped[0].reason, DropReason::NoPartnerWithinTolerance { .. }));
/// let summary = result.summary();
/// assert_eq!((summary.n_pairs, summary.dropped), (3, 1));
/// assert_eq!((summary.first_timestamp, summary.last_timestamp), (Some(0.0), Some(0.3)));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn associate(
    estimate: &Trajectory,
    reference: &Trajectory,
    params: &AssociationParams,
) -> Result<Association, AcquireError> {
    if estimate.is_empty() {
        return Err(AcquireError::EmptyStream {
            stream: Stream::Estimate,
        });
    }
    if reference.is_empty() {
        return Err(AcquireError::EmptyStream {
            stream: Stream::Reference,
        });
    }
    match (estimate.timestamps(), reference.timestamps()) {
        (Some(est), Some(refs)) => {
            let matching = match_timestamps(est, refs, params.max_diff, params.offset)?;
            Ok(build(estimate, reference, params, matching))
        }
        (None, None) => associate_by_index_with(estimate, reference, &params.check),
        (None, Some(_)) => Err(AcquireError::MissingTimestamps {
            stream: Stream::Estimate,
        }),
        (Some(_), None) => Err(AcquireError::MissingTimestamps {
            stream: Stream::Reference,
        }),
    }
}

/// Matches two streams line by line, whether or not they have timestamps.
///
/// # Errors
///
/// [`AcquireError::EmptyStream`], [`AcquireError::LengthMismatch`].
///
/// ```
/// use framereg_acquire::associate::associate_by_index;
/// use framereg_acquire::trajectory::Trajectory;
/// let est = Trajectory::parse_kitti("1 0 0 1 0 1 0 2 0 0 1 3\n1 0 0 4 0 1 0 5 0 0 1 6\n")?;
/// let gt = Trajectory::parse_kitti("1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 9 0 1 0 9 0 0 1 9\n")?;
/// let result = associate_by_index(&est, &gt)?;
/// assert_eq!(result.pairs[1].source.x, 4.0);
/// assert_eq!(result.pairs[1].target.x, 9.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn associate_by_index(
    estimate: &Trajectory,
    reference: &Trajectory,
) -> Result<Association, AcquireError> {
    if estimate.is_empty() {
        return Err(AcquireError::EmptyStream {
            stream: Stream::Estimate,
        });
    }
    if reference.is_empty() {
        return Err(AcquireError::EmptyStream {
            stream: Stream::Reference,
        });
    }
    associate_by_index_with(estimate, reference, &StreamCheck::default())
}

fn associate_by_index_with(
    estimate: &Trajectory,
    reference: &Trajectory,
    check: &StreamCheck,
) -> Result<Association, AcquireError> {
    if estimate.len() != reference.len() {
        return Err(AcquireError::LengthMismatch {
            estimate: estimate.len(),
            reference: reference.len(),
        });
    }
    let est_t = estimate.timestamps();
    let ref_t = reference.timestamps();
    let matches = (0..estimate.len())
        .map(|i| Match {
            estimate_index: i,
            reference_index: i,
            estimate_time: est_t.map(|t| t[i]),
            reference_time: ref_t.map(|t| t[i]),
            time_diff: None,
        })
        .collect::<Vec<_>>();
    Ok(Association {
        method: AssociationMethod::Index,
        walked: Stream::Estimate,
        pairs: pairs_of(estimate, reference, &matches),
        matches,
        dropped: Vec::new(),
        unused: 0,
        estimate_report: check.analyse(estimate),
        reference_report: check.analyse(reference),
    })
}

/// The raw result of [`match_timestamps`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeMatching {
    /// The stream walked.
    pub walked: Stream,
    /// The matches, in the walked stream's order.
    pub matches: Vec<Match>,
    /// The walked stream's samples without a partner.
    pub dropped: Vec<DroppedSample>,
    /// How many samples of the other stream were not used.
    pub unused: usize,
}

/// Matches two non-decreasing lists of timestamps (seconds) by the rule of the
/// module docs: `|t_ref − (t_est + offset)| <= max_diff`, walking the shorter
/// list, nearest unused partner, ties to the earlier.
///
/// # Errors
///
/// [`AcquireError::InvalidParameter`] for a bad `max_diff` or `offset`,
/// [`AcquireError::EmptyStream`], [`AcquireError::NonFinite`] (what = `time`)
/// and [`AcquireError::TimeNotIncreasing`] for a decreasing list,
/// [`AcquireError::NoMatches`] when nothing matches.
///
/// ```
/// use framereg_acquire::associate::match_timestamps;
/// // 0.5 is equally near 0.49 and 0.51: the earlier wins. 0.52 then takes 0.51.
/// let m = match_timestamps(&[0.5, 0.52], &[0.49, 0.51, 0.7], 0.011, 0.0)?;
/// let partners: Vec<usize> = m.matches.iter().map(|m| m.reference_index).collect();
/// assert_eq!(partners, [0, 1]);
/// assert_eq!(m.unused, 1);
/// # Ok::<(), framereg_acquire::AcquireError>(())
/// ```
pub fn match_timestamps(
    estimate: &[f64],
    reference: &[f64],
    max_diff: f64,
    offset: f64,
) -> Result<TimeMatching, AcquireError> {
    require_non_negative("max_diff", max_diff)?;
    require_finite("offset", offset)?;
    for (stream, stamps) in [(Stream::Estimate, estimate), (Stream::Reference, reference)] {
        if stamps.is_empty() {
            return Err(AcquireError::EmptyStream { stream });
        }
        if let Some(index) = stamps.iter().position(|t| !t.is_finite()) {
            return Err(AcquireError::NonFinite {
                what: "time".into(),
                index,
            });
        }
        if let Some(i) = stamps.windows(2).position(|w| w[1] < w[0]) {
            return Err(AcquireError::TimeNotIncreasing {
                index: i + 1,
                previous: stamps[i],
                time: stamps[i + 1],
            });
        }
    }
    // evo: the longer stream is shifted, by +offset if it is the estimate and by
    // -offset if it is the reference; the shorter one is walked.
    let walk_estimate = estimate.len() <= reference.len();
    let (short, long, shift, walked) = if walk_estimate {
        (estimate, reference, -offset, Stream::Estimate)
    } else {
        (reference, estimate, offset, Stream::Reference)
    };
    let shifted: Vec<f64> = long.iter().map(|t| t + shift).collect();
    let mut unused = UnusedIndices::new(long.len());
    let mut matches = Vec::new();
    let mut dropped = Vec::new();
    for (i, &t) in short.iter().enumerate() {
        let best = nearest_unused(&shifted, &mut unused, t, max_diff);
        let candidates = best.candidates;
        let best = best.nearest;
        match best {
            Some(j) => {
                unused.take(j);
                let (estimate_index, reference_index) = if walk_estimate { (i, j) } else { (j, i) };
                let (te, tr) = (estimate[estimate_index], reference[reference_index]);
                // The number evo's |stamps_2 - stamp_1| gives, signed as
                // t_ref - (t_est + offset).
                let diff = if walk_estimate {
                    shifted[j] - t
                } else {
                    t - shifted[j]
                };
                matches.push(Match {
                    estimate_index,
                    reference_index,
                    estimate_time: Some(te),
                    reference_time: Some(tr),
                    time_diff: Some(diff),
                });
            }
            None => {
                let reason = if candidates > 0 {
                    DropReason::PartnersTaken { candidates }
                } else {
                    DropReason::NoPartnerWithinTolerance {
                        nearest_diff: nearest_diff(&shifted, t),
                    }
                };
                dropped.push(DroppedSample {
                    stream: walked,
                    index: i,
                    time: t,
                    reason,
                });
            }
        }
    }
    if matches.is_empty() {
        return Err(AcquireError::NoMatches {
            max_diff,
            offset,
            estimate_start: estimate[0],
            estimate_end: estimate[estimate.len() - 1],
            reference_start: reference[0],
            reference_end: reference[reference.len() - 1],
        });
    }
    let unused = unused.count();
    Ok(TimeMatching {
        walked,
        matches,
        dropped,
        unused,
    })
}

/// The partner [`nearest_unused`] finds for one sample, and how many samples
/// lie within the tolerance, used or not.
struct Nearest {
    nearest: Option<usize>,
    candidates: usize,
}

/// The nearest unused sample of `shifted` (sorted) to `t` within `max_diff`, the
/// earliest of equally near ones, in O(log n) plus the amortised cost of the
/// unused set.
///
/// The candidates `|s − t| <= max_diff` are contiguous: `|s − t|` computed in
/// floating point (as evo computes it) still grows monotonically away from `t`
/// on either side, so the window is found by bisection; on each side the
/// nearest unused sample is the unused one closest to `t`, and, of several
/// unused samples at that same difference on the earlier side, the earliest.
fn nearest_unused(shifted: &[f64], unused: &mut UnusedIndices, t: f64, max_diff: f64) -> Nearest {
    let diff = |s: f64| (s - t).abs();
    let start = shifted.partition_point(|&s| s < t && diff(s) > max_diff);
    let split = start + shifted[start..].partition_point(|&s| s < t);
    let end = split + shifted[split..].partition_point(|&s| diff(s) <= max_diff);
    let candidates = end - start;
    // Earlier side: the unused sample nearest `t`, then the earliest unused one
    // at the same difference (equal values, or values whose differences round
    // alike).
    let earlier = unused.last_before(split).filter(|&j| j >= start).map(|j| {
        let d = diff(shifted[j]);
        let first_equal = start + shifted[start..j].partition_point(|&s| diff(s) > d);
        // `j` itself is unused, so one is found at or before it.
        let earliest = unused.first_at_or_after(first_equal).unwrap_or(j);
        (earliest, d)
    });
    let later = unused
        .first_at_or_after(split)
        .filter(|&j| j < end)
        .map(|j| (j, diff(shifted[j])));
    let nearest = match (earlier, later) {
        (Some((a, da)), Some((b, db))) => Some(if db < da { b } else { a }),
        (Some((a, _)), None) => Some(a),
        (None, Some((b, _))) => Some(b),
        (None, None) => None,
    };
    Nearest {
        nearest,
        candidates,
    }
}

/// The smallest `|s − t|` over a sorted, non-empty list.
fn nearest_diff(sorted: &[f64], t: f64) -> f64 {
    let k = sorted.partition_point(|&s| s < t);
    [k.checked_sub(1), (k < sorted.len()).then_some(k)]
        .into_iter()
        .flatten()
        .map(|j| (sorted[j] - t).abs())
        .fold(f64::INFINITY, f64::min)
}

fn build(
    estimate: &Trajectory,
    reference: &Trajectory,
    params: &AssociationParams,
    m: TimeMatching,
) -> Association {
    Association {
        method: AssociationMethod::Timestamps {
            max_diff: params.max_diff,
            offset: params.offset,
        },
        walked: m.walked,
        pairs: pairs_of(estimate, reference, &m.matches),
        matches: m.matches,
        dropped: m.dropped,
        unused: m.unused,
        estimate_report: params.check.analyse(estimate),
        reference_report: params.check.analyse(reference),
    }
}

fn pairs_of(estimate: &Trajectory, reference: &Trajectory, matches: &[Match]) -> Vec<PointPair> {
    let position = |t: &Trajectory, i: usize| Point3::from(t.poses()[i].translation.vector);
    matches
        .iter()
        .map(|m| {
            PointPair::new(
                position(estimate, m.estimate_index),
                position(reference, m.reference_index),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn indices(m: &TimeMatching) -> Vec<(usize, usize)> {
        m.matches
            .iter()
            .map(|m| (m.estimate_index, m.reference_index))
            .collect()
    }

    #[test]
    fn exact_and_jittered_streams() {
        let reference: Vec<f64> = (0..10).map(|i| i as f64 * 0.1).collect();
        let estimate: Vec<f64> = reference
            .iter()
            .enumerate()
            .map(|(i, t)| t + [0.004, -0.003][i % 2])
            .collect();
        let m = match_timestamps(&estimate, &reference, 0.01, 0.0).unwrap();
        assert_eq!(indices(&m), (0..10).map(|i| (i, i)).collect::<Vec<_>>());
        assert_eq!(m.walked, Stream::Estimate); // equal lengths: the estimate
        assert!((m.matches[0].time_diff.unwrap() + 0.004).abs() < 1e-12);
        assert!(m.dropped.is_empty());
    }

    #[test]
    fn the_shorter_stream_is_walked() {
        let dense: Vec<f64> = (0..100).map(|i| i as f64 * 0.01).collect();
        let sparse = [0.101, 0.5, 0.7049];
        let m = match_timestamps(&dense, &sparse, 0.01, 0.0).unwrap();
        assert_eq!(m.walked, Stream::Reference);
        assert_eq!(indices(&m), [(10, 0), (50, 1), (70, 2)]);
        assert_eq!(m.unused, 97);
        let m = match_timestamps(&sparse, &dense, 0.01, 0.0).unwrap();
        assert_eq!(m.walked, Stream::Estimate);
        assert_eq!(indices(&m), [(0, 10), (1, 50), (2, 70)]);
    }

    #[test]
    fn gaps_drop_with_the_nearest_distance() {
        let m = match_timestamps(&[0.0, 0.5, 1.0], &[0.001, 0.48, 0.999], 0.01, 0.0).unwrap();
        assert_eq!(indices(&m), [(0, 0), (2, 2)]);
        match m.dropped[0].reason {
            DropReason::NoPartnerWithinTolerance { nearest_diff } => {
                assert!((nearest_diff - 0.02).abs() < 1e-12)
            }
            other => panic!("{other:?}"),
        }
        assert_eq!((m.dropped[0].index, m.dropped[0].time), (1, 0.5));
    }

    #[test]
    fn ties_go_to_the_earlier_stamp() {
        // 0.25 is 0.05 from both 0.2 and 0.3 (exactly, in binary these differ
        // slightly; use dyadic numbers for an exact tie).
        let m = match_timestamps(&[0.25], &[0.125, 0.375, 0.5], 0.125, 0.0).unwrap();
        assert_eq!(indices(&m), [(0, 0)]);
        let m = match_timestamps(&[0.125, 0.375, 0.5], &[0.25], 0.125, 0.0).unwrap();
        assert_eq!(indices(&m), [(0, 0)]);
        assert_eq!(m.dropped.len(), 0);
    }

    #[test]
    fn duplicates_are_used_once() {
        // The reference repeats 0.2; the estimate has two samples near it.
        let m = match_timestamps(
            &[0.0, 0.198, 0.202, 0.4],
            &[0.0, 0.2, 0.2, 0.4, 0.6],
            0.01,
            0.0,
        )
        .unwrap();
        assert_eq!(indices(&m), [(0, 0), (1, 1), (2, 2), (3, 3)]);
        // Three estimate samples compete for two reference samples: the third is
        // dropped because both partners are taken (evo would reuse one).
        let m = match_timestamps(&[0.199, 0.2, 0.201], &[0.2, 0.205, 0.5, 0.9], 0.01, 0.0).unwrap();
        assert_eq!(indices(&m), [(0, 0), (1, 1)]);
        assert_eq!(
            m.dropped[0].reason,
            DropReason::PartnersTaken { candidates: 2 }
        );
    }

    #[test]
    fn a_taken_nearest_partner_falls_back_to_the_next() {
        let m = match_timestamps(&[0.100, 0.104], &[0.102, 0.109, 0.5], 0.01, 0.0).unwrap();
        assert_eq!(indices(&m), [(0, 0), (1, 1)]);
    }

    #[test]
    fn tolerance_is_inclusive() {
        let m = match_timestamps(&[0.0], &[0.25, 1.0], 0.25, 0.0).unwrap();
        assert_eq!(indices(&m), [(0, 0)]);
        assert!(match_timestamps(&[0.0], &[0.25, 1.0], 0.2499, 0.0).is_err());
    }

    #[test]
    fn offset_shifts_the_estimate() {
        // The tracker's clock runs 2.5 s ahead of the robot's.
        let robot = [0.0, 0.1, 0.2];
        let tracker = [2.5, 2.6, 2.7, 2.8];
        assert!(matches!(
            match_timestamps(&robot, &tracker, 0.01, 0.0),
            Err(AcquireError::NoMatches { .. })
        ));
        let m = match_timestamps(&robot, &tracker, 0.01, 2.5).unwrap();
        assert_eq!(indices(&m), [(0, 0), (1, 1), (2, 2)]);
        // And when the estimate is the longer stream the offset is added to it.
        let m = match_timestamps(&tracker, &robot, 0.01, -2.5).unwrap();
        assert_eq!(m.walked, Stream::Reference);
        assert_eq!(indices(&m), [(0, 0), (1, 1), (2, 2)]);
        assert!(m.matches[1].time_diff.unwrap().abs() < 1e-12);
    }

    /// The quadratic scan this module used before issue 17: every sample within
    /// the tolerance is looked at.
    fn reference_partners(short: &[f64], shifted: &[f64], max_diff: f64) -> Vec<Option<usize>> {
        let mut used = vec![false; shifted.len()];
        let mut partners = Vec::new();
        for &t in short {
            let mut best: Option<(usize, f64)> = None;
            for (j, &s) in shifted.iter().enumerate() {
                let diff = (s - t).abs();
                if diff <= max_diff && !used[j] && best.is_none_or(|(_, b)| diff < b) {
                    best = Some((j, diff));
                }
            }
            if let Some((j, _)) = best {
                used[j] = true;
            }
            partners.push(best.map(|(j, _)| j));
        }
        partners
    }

    #[test]
    fn the_fast_walk_agrees_with_the_quadratic_scan() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        for case in 0..400 {
            let n_short = rng.random_range(1..40);
            let n_long = rng.random_range(n_short..80);
            // Coarse stamps so that duplicates and exact ties are common.
            let stamp = |n: usize, rng: &mut rand_chacha::ChaCha8Rng| {
                let mut v: Vec<f64> = (0..n)
                    .map(|_| rng.random_range(0..60) as f64 * 0.125)
                    .collect();
                v.sort_by(f64::total_cmp);
                v
            };
            let short = stamp(n_short, &mut rng);
            let long = stamp(n_long, &mut rng);
            let max_diff = [0.0, 0.125, 0.3, 1.0, 100.0][case % 5];
            let m = match_timestamps(&short, &long, max_diff, 0.0);
            let expected = reference_partners(&short, &long, max_diff);
            let Ok(m) = m else {
                assert!(expected.iter().all(Option::is_none), "case {case}");
                continue;
            };
            let mut got = vec![None; short.len()];
            for found in &m.matches {
                got[found.estimate_index] = Some(found.reference_index);
            }
            assert_eq!(
                got, expected,
                "case {case}: {short:?} vs {long:?}, max_diff {max_diff}"
            );
            let taken = expected.iter().flatten().count();
            assert_eq!(m.unused, long.len() - taken);
            for d in &m.dropped {
                let within = long
                    .iter()
                    .filter(|s| (*s - d.time).abs() <= max_diff)
                    .count();
                match d.reason {
                    DropReason::PartnersTaken { candidates } => assert_eq!(candidates, within),
                    DropReason::NoPartnerWithinTolerance { .. } => assert_eq!(within, 0),
                }
            }
        }
    }

    #[test]
    fn two_hundred_thousand_samples_with_a_huge_tolerance_are_fast() {
        // Every sample is a candidate of every other: the quadratic scan took
        // minutes here; the walk takes well under a second in release builds.
        let n = 200_000;
        let estimate: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
        let reference: Vec<f64> = (0..n).map(|i| i as f64 * 0.01 + 0.004).collect();
        let started = std::time::Instant::now();
        let m = match_timestamps(&estimate, &reference, 1e6, 0.0).unwrap();
        assert_eq!(m.matches.len(), n);
        assert!(
            m.matches
                .iter()
                .all(|p| p.estimate_index == p.reference_index)
        );
        assert!(started.elapsed().as_secs() < 20, "{:?}", started.elapsed());
    }

    #[test]
    fn bad_inputs() {
        assert!(matches!(
            match_timestamps(&[], &[0.0], 0.01, 0.0),
            Err(AcquireError::EmptyStream { .. })
        ));
        assert!(matches!(
            match_timestamps(&[0.0, f64::NAN], &[0.0], 0.01, 0.0),
            Err(AcquireError::NonFinite { index: 1, .. })
        ));
        assert!(matches!(
            match_timestamps(&[0.0], &[0.3, 0.2], 0.01, 0.0),
            Err(AcquireError::TimeNotIncreasing { index: 1, .. })
        ));
        assert!(match_timestamps(&[0.0], &[0.0], -0.1, 0.0).is_err());
        assert!(match_timestamps(&[0.0], &[0.0], 0.1, f64::NAN).is_err());
        let err = match_timestamps(&[0.0, 1.0], &[5.0, 6.0], 0.01, 0.0).unwrap_err();
        assert_eq!(
            err.to_string(),
            "no timestamps match within 0.01 s (offset 0 s): the estimate spans 0 s to 1 s, \
             the reference 5 s to 6 s"
        );
    }

    #[test]
    fn mixed_streams_are_refused() {
        let tum = Trajectory::parse_tum("0 0 0 0 0 0 0 1\n").unwrap();
        let kitti = Trajectory::parse_kitti("1 0 0 0 0 1 0 0 0 0 1 0\n").unwrap();
        let p = AssociationParams::new();
        assert!(matches!(
            associate(&tum, &kitti, &p),
            Err(AcquireError::MissingTimestamps {
                stream: Stream::Reference
            })
        ));
        assert!(matches!(
            associate(&kitti, &tum, &p),
            Err(AcquireError::MissingTimestamps {
                stream: Stream::Estimate
            })
        ));
        let two =
            Trajectory::parse_kitti("1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1 0\n").unwrap();
        assert!(matches!(
            associate(&kitti, &two, &p),
            Err(AcquireError::LengthMismatch {
                estimate: 1,
                reference: 2
            })
        ));
        assert!(associate_by_index(&tum, &kitti).is_ok());
    }
}
