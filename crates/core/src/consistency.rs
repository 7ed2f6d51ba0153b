//! Rigid consistency: a rigid motion keeps distances, so the distance between two
//! points must be the same in both frames. A pair that breaks this is a
//! mis-measured point (or the two frames are in different units) before any fit
//! is made, and naming it is worth more than any residual after the fit.
//!
//! Up to [`ALL_PAIRS_LIMIT`] pairs every distance |pᵢ − pⱼ| is compared with
//! |qᵢ − qⱼ|; above that each point's distance to the weighted centroid, to the
//! first point and to the point farthest from the centroid is compared (affine
//! combinations such as the centroid are preserved by a rigid motion, so these
//! distances must agree too), which keeps the check O(n).

use serde::{Deserialize, Serialize};

use crate::math::Point3;
use crate::problem::Problem;

/// Up to this many pairs, every pairwise distance is compared.
pub const ALL_PAIRS_LIMIT: usize = 64;

/// The two frames' spreads differ by more than this factor: likely a unit mismatch.
pub const SPREAD_MISMATCH_TOLERANCE: f64 = 0.05;

/// The worst disagreement found between a source distance and its target distance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DistanceDisagreement {
    /// The pair whose distance disagrees most.
    pub first: usize,
    /// The other end of the distance: a second pair, or `None` for the centroid.
    pub second: Option<usize>,
    /// The distance in the source frame.
    pub source_distance: f64,
    /// The distance in the target frame (divided by the spread ratio when the
    /// method estimates scale).
    pub target_distance: f64,
    /// |source_distance − target_distance|, the caller's unit.
    pub difference: f64,
    /// `difference` over the source set's RMS spread (unit-free).
    pub relative: f64,
    /// The pair most likely at fault, when one stands out: a single mis-measured
    /// point disagrees in its distances to *most* other points, while each other
    /// point disagrees only in its distance to that one. So each pair's median
    /// disagreement over the distances it was compared in is taken, and the
    /// largest is named when it is at least twice the next and at least four
    /// pairs count (`None` otherwise, e.g. when every distance disagrees because
    /// the frames are in different units).
    pub likely_culprit: Option<usize>,
    /// That pair's median disagreement, the caller's unit (0 without a culprit).
    pub culprit_median_difference: f64,
}

/// Outcome of the rigid-consistency check.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RigidConsistency {
    /// The target set's RMS spread over the source set's: 1 for a rigid motion,
    /// 1000 or 0.001 when one frame is in metres and the other in millimetres.
    pub spread_ratio: f64,
    /// The worst distance disagreement (None when fewer than two pairs count).
    pub worst: Option<DistanceDisagreement>,
    /// Whether every pairwise distance was compared (or the O(n) anchor scheme).
    pub all_pairs: bool,
}

impl RigidConsistency {
    /// Compares distances in the two frames. With `compare_scaled`, target
    /// distances are divided by `spread_ratio` first (for similarity methods).
    ///
    /// ```
    /// use framereg_core::{PointPair, Problem, RigidConsistency};
    /// let pairs = [
    ///     PointPair::from_arrays([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
    ///     PointPair::from_arrays([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
    ///     PointPair::from_arrays([0.0, 1.0, 0.0], [-1.5, 0.0, 0.0]), // 0.5 off
    /// ];
    /// let check = RigidConsistency::check(
    ///     &Problem::new(&pairs),
    ///     (pairs[0].source, pairs[0].target),
    ///     1.0,
    ///     false,
    /// );
    /// let worst = check.worst.unwrap();
    /// assert_eq!(worst.first.max(worst.second.unwrap()), 2);
    /// assert!((worst.difference - 0.5).abs() < 1e-12 || worst.difference > 0.5);
    /// ```
    pub fn check(
        problem: &Problem<'_>,
        centroids: (Point3, Point3),
        spread_ratio: f64,
        compare_scaled: bool,
    ) -> Self {
        let pairs = problem.pairs();
        let counts = |i: usize| problem.weight(i) > 0.0;
        let divisor = if compare_scaled && spread_ratio > 0.0 {
            spread_ratio
        } else {
            1.0
        };
        let mut worst: Option<DistanceDisagreement> = None;
        // Every pair's disagreements, for its median (see `likely_culprit`).
        let mut per_pair: Vec<Vec<f64>> = vec![Vec::new(); pairs.len()];
        let mut consider = |first: usize, second: Option<usize>, source: f64, target: f64| {
            let target = target / divisor;
            let difference = (source - target).abs();
            per_pair[first].push(difference);
            if let Some(second) = second {
                per_pair[second].push(difference);
            }
            if worst.is_none_or(|w| difference > w.difference) {
                worst = Some(DistanceDisagreement {
                    first,
                    second,
                    source_distance: source,
                    target_distance: target,
                    difference,
                    relative: 0.0,
                    likely_culprit: None,
                    culprit_median_difference: 0.0,
                });
            }
        };
        let all_pairs = pairs.len() <= ALL_PAIRS_LIMIT;
        if all_pairs {
            for i in (0..pairs.len()).filter(|&i| counts(i)) {
                for j in (i + 1..pairs.len()).filter(|&j| counts(j)) {
                    let source = (pairs[i].source - pairs[j].source).norm();
                    let target = (pairs[i].target - pairs[j].target).norm();
                    consider(i, Some(j), source, target);
                }
            }
        } else {
            let (source_centroid, target_centroid) = centroids;
            let farthest = (0..pairs.len())
                .filter(|&i| counts(i))
                .max_by(|&a, &b| {
                    let da = (pairs[a].source - source_centroid).norm_squared();
                    let db = (pairs[b].source - source_centroid).norm_squared();
                    da.total_cmp(&db)
                })
                .unwrap_or(0);
            let first = (0..pairs.len()).find(|&i| counts(i)).unwrap_or(0);
            for i in (0..pairs.len()).filter(|&i| counts(i)) {
                let pair = &pairs[i];
                consider(
                    i,
                    None,
                    (pair.source - source_centroid).norm(),
                    (pair.target - target_centroid).norm(),
                );
                for anchor in [first, farthest] {
                    if anchor != i {
                        let source = (pair.source - pairs[anchor].source).norm();
                        let target = (pair.target - pairs[anchor].target).norm();
                        consider(i, Some(anchor), source, target);
                    }
                }
            }
        }
        if let Some(worst) = worst.as_mut()
            && let Some((culprit, median)) = likely_culprit(&mut per_pair)
        {
            worst.likely_culprit = Some(culprit);
            worst.culprit_median_difference = median;
        }
        Self {
            spread_ratio,
            worst,
            all_pairs,
        }
    }

    /// Fills in the unit-free `relative` figure from the source set's RMS spread.
    #[must_use]
    pub fn relative_to(mut self, source_rms_spread: f64) -> Self {
        if let Some(worst) = self.worst.as_mut() {
            worst.relative = if source_rms_spread > 0.0 {
                worst.difference / source_rms_spread
            } else {
                0.0
            };
        }
        self
    }

    /// Whether one pair stands out as the likely mis-measured one
    /// ([`DistanceDisagreement::likely_culprit`]).
    pub fn has_culprit(&self) -> bool {
        self.worst.is_some_and(|w| w.likely_culprit.is_some())
    }

    /// Whether the spreads of the two frames differ by more than
    /// [`SPREAD_MISMATCH_TOLERANCE`].
    pub fn spreads_mismatch(&self) -> bool {
        (self.spread_ratio - 1.0).abs() > SPREAD_MISMATCH_TOLERANCE
    }
}

/// The pair whose median disagreement stands out (at least twice the next
/// largest, and positive), with that median; `None` with fewer than four pairs
/// compared, where a median of two or fewer distances cannot tell the bad point
/// from its neighbours.
fn likely_culprit(per_pair: &mut [Vec<f64>]) -> Option<(usize, f64)> {
    let mut medians: Vec<(usize, f64)> = per_pair
        .iter_mut()
        .enumerate()
        .filter(|(_, differences)| !differences.is_empty())
        .map(|(index, differences)| {
            differences.sort_by(f64::total_cmp);
            (index, differences[differences.len() / 2])
        })
        .collect();
    if medians.len() < 4 {
        return None;
    }
    medians.sort_by(|a, b| b.1.total_cmp(&a.1));
    let (culprit, median) = medians[0];
    (median > 0.0 && median >= 2.0 * medians[1].1).then_some((culprit, median))
}
