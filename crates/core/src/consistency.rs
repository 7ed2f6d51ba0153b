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
//!
//! # Calibrated to the noise
//! Measured points disagree by their noise: on a clean camera trajectory
//! (TUM fr1_xyz, RGBD-SLAM) the worst distance differs by 17 % of the spread
//! between the frames, and nothing is mis-measured. So a disagreement over
//! [`INCONSISTENCY_WARNING`] of the spread is compared with what the noise
//! explains, estimated from the data itself: the disagreements of the
//! distances from each pair (of positive weight, in input order) to the pair
//! half the set further on, whose median over 0.6745 (the median of `|x|` for a
//! unit normal `x`) is the robust standard deviation of a distance difference
//! ([`RigidConsistency::noise_difference`]). A blunder moves two of those
//! distances, so even a tenth of the pairs displaced leaves the median to the
//! others; and the partner is far along a trajectory, so drift that nearby
//! poses share does not cancel out of the estimate. (The distances the check
//! itself compares would not do: their anchors, the first pair and the
//! centroid, may be a blunder or be moved by many.) The disagreement is
//! reported only when it is over [`NOISE_FACTOR`] (10) such deviations:
//! heavy-tailed errors reach 4.6 (the worst over the deviation is 1.6 on TUM
//! fr2_desk ORB-SLAM, 2.9 on fr1_xyz RGBD-SLAM, 4.6 on KITTI 00 ORB-SLAM and
//! 2.0 on a UR5 measured by a laser tracker), while fr2_desk with a tenth of its
//! pairs moved by 0.77 m gives 38 and a single gross blunder hundreds.

use serde::{Deserialize, Serialize};

use crate::diagnostics::INCONSISTENCY_WARNING;
use crate::math::Point3;
use crate::pair::PointPair;
use crate::problem::Problem;
use crate::select::upper_median_in_place;

/// Up to this many pairs, every pairwise distance is compared.
pub const ALL_PAIRS_LIMIT: usize = 64;

/// A disagreement is reported only beyond this many robust deviations of a
/// distance difference ([`RigidConsistency::noise_difference`]; see the
/// [module docs](self)).
pub const NOISE_FACTOR: f64 = 10.0;

/// The median of `|x|` for a standard normal `x`: a median absolute
/// difference over it estimates the differences' standard deviation.
pub const MEDIAN_ABSOLUTE_PER_DEVIATION: f64 = 0.674_489_75;

/// The two frames' spreads differ by more than this factor: likely a unit mismatch.
pub const SPREAD_MISMATCH_TOLERANCE: f64 = 0.05;

/// Whether [`RigidConsistency::check`] looks for the likely mis-measured pair
/// ([`DistanceDisagreement::likely_culprit`]).
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CulpritSearch {
    /// When the worst disagreement is over [`INCONSISTENCY_WARNING`]: for the
    /// least-squares methods, where one bad pair spoils the fit.
    WhenInconsistent,
    /// Never: for the robust methods, whose inlier mask names the bad pairs
    /// (the search costs about as much as the check itself, a fifth of
    /// RANSAC's whole run at 1000 pairs).
    Never,
}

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
    /// the frames are in different units). Looked for only when
    /// [`relative`](Self::relative) is over [`INCONSISTENCY_WARNING`] (`None`
    /// below it).
    pub likely_culprit: Option<usize>,
    /// That pair's median disagreement, the caller's unit (0 without a culprit).
    pub culprit_median_difference: f64,
}

impl DistanceDisagreement {
    /// How far the distances disagree, for a message: a percentage of the
    /// spread up to 1000 %, a multiple of it beyond (a blunder can be billions
    /// of per cent off, which reads as noise).
    ///
    /// ```
    /// use framereg_core::DistanceDisagreement;
    /// let mut worst = DistanceDisagreement {
    ///     first: 0,
    ///     second: Some(1),
    ///     source_distance: 100.0,
    ///     target_distance: 103.0,
    ///     difference: 3.0,
    ///     relative: 0.0345,
    ///     likely_culprit: None,
    ///     culprit_median_difference: 0.0,
    /// };
    /// assert_eq!(worst.relative_to_spread(), "3.45% of the spread");
    /// worst.relative = 23_094_009.6;
    /// assert_eq!(worst.relative_to_spread(), "2.309e7 times the spread");
    /// ```
    pub fn relative_to_spread(&self) -> String {
        if self.relative <= 10.0 {
            format!("{:.2}% of the spread", 100.0 * self.relative)
        } else {
            format!("{:.3e} times the spread", self.relative)
        }
    }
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
    /// The robust standard deviation of a distance difference, estimated from
    /// the data (the caller's unit; see the [module docs](self)); computed only
    /// when the worst disagreement is over [`INCONSISTENCY_WARNING`] of the
    /// spread, `None` otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise_difference: Option<f64>,
}

impl RigidConsistency {
    /// Compares distances in the two frames. With `compare_scaled`, target
    /// distances are divided by `spread_ratio` first (for similarity methods).
    /// `source_rms_spread` makes the worst disagreement unit-free
    /// ([`DistanceDisagreement::relative`]).
    ///
    /// The likely culprit is looked for (with
    /// [`CulpritSearch::WhenInconsistent`]) only when the worst disagreement is
    /// over [`INCONSISTENCY_WARNING`] of the spread, so that consistent data
    /// (the usual case) pay for one pass over the distances and nothing more;
    /// below that level, or with [`CulpritSearch::Never`],
    /// [`DistanceDisagreement::likely_culprit`] is `None`.
    ///
    /// ```
    /// use framereg_core::{CulpritSearch, PointPair, Problem, RigidConsistency};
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
    ///     1.0,
    ///     CulpritSearch::WhenInconsistent,
    /// );
    /// let worst = check.worst.unwrap();
    /// assert_eq!(worst.first.max(worst.second.unwrap()), 2);
    /// assert!((worst.difference - 0.5).abs() < 1e-12 || worst.difference > 0.5);
    /// assert_eq!(worst.relative, worst.difference);
    /// ```
    pub fn check(
        problem: &Problem<'_>,
        centroids: (Point3, Point3),
        spread_ratio: f64,
        compare_scaled: bool,
        source_rms_spread: f64,
        culprit_search: CulpritSearch,
    ) -> Self {
        let comparisons = Comparisons::new(problem, centroids, spread_ratio, compare_scaled);
        let mut worst = if comparisons.all_pairs {
            worst_of_all_pairs(problem, comparisons.divisor)
        } else {
            worst_about_anchors(problem, centroids, comparisons.anchors, comparisons.divisor)
        };
        let mut noise_difference = None;
        if let Some(worst) = worst.as_mut() {
            worst.relative = if source_rms_spread > 0.0 {
                worst.difference / source_rms_spread
            } else {
                0.0
            };
            if worst.relative > INCONSISTENCY_WARNING {
                noise_difference = noise_of(problem, comparisons.divisor);
                if culprit_search == CulpritSearch::WhenInconsistent
                    && let Some((culprit, median)) = likely_culprit(&pair_medians(&comparisons))
                {
                    worst.likely_culprit = Some(culprit);
                    worst.culprit_median_difference = median;
                }
            }
        }
        Self {
            spread_ratio,
            worst,
            all_pairs: comparisons.all_pairs,
            noise_difference,
        }
    }

    /// Whether the worst disagreement is beyond what the noise explains: over
    /// [`INCONSISTENCY_WARNING`] of the spread (below it no deviation is
    /// estimated) and over [`NOISE_FACTOR`] robust deviations of a distance
    /// difference ([`noise_difference`](Self::noise_difference)).
    ///
    /// ```
    /// use framereg_core::{CulpritSearch, Point3, PointPair, Problem, RigidConsistency};
    /// // 40 points a metre apart, measured to about 2 cm in the target frame.
    /// let mut pairs: Vec<PointPair> = (0..40)
    ///     .map(|i| {
    ///         let f = i as f64;
    ///         let p = [(0.37 * f).sin(), (0.71 * f).cos(), (0.13 * f).sin()];
    ///         let e = [(3.1 * f).sin(), (5.3 * f).cos(), (7.7 * f).sin()];
    ///         PointPair::from_arrays(p, [p[0] + 0.02 * e[0], p[1] + 0.02 * e[1], p[2] + 0.02 * e[2]])
    ///     })
    ///     .collect();
    /// let check = |pairs: &[PointPair]| {
    ///     let problem = Problem::new(pairs);
    ///     let n = pairs.len() as f64;
    ///     let source = pairs.iter().fold(Point3::origin(), |c, p| c + p.source.coords / n);
    ///     let target = pairs.iter().fold(Point3::origin(), |c, p| c + p.target.coords / n);
    ///     RigidConsistency::check(&problem, (source, target), 1.0, false, 0.8, CulpritSearch::WhenInconsistent)
    /// };
    /// let clean = check(&pairs);
    /// assert!(clean.worst.unwrap().relative > 0.01); // over 1 % of the spread,
    /// assert!(!clean.beyond_noise()); // but what the noise explains
    /// pairs[5].target.z += 0.5;
    /// assert!(check(&pairs).beyond_noise());
    /// ```
    pub fn beyond_noise(&self) -> bool {
        match (self.worst, self.noise_difference) {
            (Some(worst), Some(noise)) => {
                worst.relative > INCONSISTENCY_WARNING && worst.difference > NOISE_FACTOR * noise
            }
            _ => false,
        }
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

/// Which distances are compared: all of them up to [`ALL_PAIRS_LIMIT`] pairs,
/// else each point's distance to the centroid, the first point and the point
/// farthest from the centroid (pairs of zero weight take no part).
struct Comparisons<'a> {
    problem: &'a Problem<'a>,
    centroids: (Point3, Point3),
    /// Target distances are divided by this (the spread ratio for similarity
    /// methods, else 1).
    divisor: f64,
    all_pairs: bool,
    /// Above [`ALL_PAIRS_LIMIT`]: the first pair of positive weight and the one
    /// farthest from the source centroid (found once, for every pass).
    anchors: [usize; 2],
}

impl<'a> Comparisons<'a> {
    fn new(
        problem: &'a Problem<'a>,
        centroids: (Point3, Point3),
        spread_ratio: f64,
        compare_scaled: bool,
    ) -> Self {
        let pairs = problem.pairs();
        let all_pairs = pairs.len() <= ALL_PAIRS_LIMIT;
        let counted = || (0..pairs.len()).filter(|&i| problem.weight(i) > 0.0);
        let anchors = if all_pairs {
            [0, 0]
        } else {
            let source_centroid = centroids.0;
            let farthest = counted()
                .max_by(|&a, &b| {
                    let da = (pairs[a].source - source_centroid).norm_squared();
                    let db = (pairs[b].source - source_centroid).norm_squared();
                    da.total_cmp(&db)
                })
                .unwrap_or(0);
            [counted().next().unwrap_or(0), farthest]
        };
        Self {
            problem,
            centroids,
            divisor: if compare_scaled && spread_ratio > 0.0 {
                spread_ratio
            } else {
                1.0
            },
            all_pairs,
            anchors,
        }
    }

    /// Calls `visit(first, second, source_distance, target_distance)` for every
    /// compared distance, `second = None` for the distance to the centroid. The
    /// comparisons of one `first` come one after the other (at most three of
    /// them in the anchor scheme), which [`anchor_medians`] relies on.
    fn for_each(&self, mut visit: impl FnMut(usize, Option<usize>, f64, f64)) {
        let pairs = self.problem.pairs();
        let counts = |i: usize| self.problem.weight(i) > 0.0;
        // Rigid methods divide by 1, exactly: skip the division (a predictable
        // branch; Kabsch::estimate at 32 pairs went from 4.1 to 3.1 µs).
        let rigid = self.divisor == 1.0;
        let mut compare = |first: usize, second: Option<usize>, source: f64, target: f64| {
            visit(
                first,
                second,
                source,
                if rigid { target } else { target / self.divisor },
            );
        };
        if self.all_pairs {
            for i in (0..pairs.len()).filter(|&i| counts(i)) {
                for j in (i + 1..pairs.len()).filter(|&j| counts(j)) {
                    let source = (pairs[i].source - pairs[j].source).norm();
                    let target = (pairs[i].target - pairs[j].target).norm();
                    compare(i, Some(j), source, target);
                }
            }
            return;
        }
        let (source_centroid, target_centroid) = self.centroids;
        for i in (0..pairs.len()).filter(|&i| counts(i)) {
            let pair = &pairs[i];
            compare(
                i,
                None,
                (pair.source - source_centroid).norm(),
                (pair.target - target_centroid).norm(),
            );
            for anchor in self.anchors {
                if anchor != i {
                    let source = (pair.source - pairs[anchor].source).norm();
                    let target = (pair.target - pairs[anchor].target).norm();
                    compare(i, Some(anchor), source, target);
                }
            }
        }
    }
}

/// Copies the next pairs `indices` yields (as many as `index` holds) into
/// `columns` by coordinate (source x, y, z, target x, y, z) and their indices into
/// `index`; returns how many were copied.
fn gather_columns<const N: usize>(
    pairs: &[PointPair],
    indices: &mut impl Iterator<Item = usize>,
    index: &mut [usize; N],
    columns: &mut [[f64; N]; 6],
) -> usize {
    let mut count = 0;
    for i in indices.take(N) {
        let pair = &pairs[i];
        index[count] = i;
        let coordinates = [
            pair.source.x,
            pair.source.y,
            pair.source.z,
            pair.target.x,
            pair.target.y,
            pair.target.z,
        ];
        for (column, value) in columns.iter_mut().zip(coordinates) {
            column[count] = value;
        }
        count += 1;
    }
    count
}

/// The worst disagreement over every pair `i < j` of positive weight, for at most
/// [`ALL_PAIRS_LIMIT`] pairs: the same pair, distances and difference as the
/// visit of [`Comparisons::for_each`] finds (the first largest difference in its
/// order), in a form the compiler vectorises. The coordinates are gathered by
/// column once; each row's differences are computed in one flat loop (the
/// square roots dominate), and a row's position is looked up only when it beats
/// the best so far. The winner's distances are then taken again as the visit
/// takes them, so that the report is the same to the bit.
fn worst_of_all_pairs(problem: &Problem<'_>, divisor: f64) -> Option<DistanceDisagreement> {
    let pairs = problem.pairs();
    let mut index = [0usize; ALL_PAIRS_LIMIT];
    let mut columns = [[0.0f64; ALL_PAIRS_LIMIT]; 6];
    let mut counted = (0..pairs.len()).filter(|&i| problem.weight(i) > 0.0);
    let count = gather_columns(pairs, &mut counted, &mut index, &mut columns);
    let rigid = divisor == 1.0;
    let [sx, sy, sz, tx, ty, tz] = &columns;
    let mut row = [0.0f64; ALL_PAIRS_LIMIT];
    let mut best: Option<(usize, usize, f64)> = None;
    for a in 0..count.saturating_sub(1) {
        let width = count - a - 1;
        let differences = &mut row[..width];
        let (px, py, pz) = (sx[a], sy[a], sz[a]);
        let (qx, qy, qz) = (tx[a], ty[a], tz[a]);
        // Equal-length slices, so that the loop has no bounds checks.
        let others = a + 1..count;
        let (bx, by, bz) = (
            &sx[others.clone()],
            &sy[others.clone()],
            &sz[others.clone()],
        );
        let (cx, cy, cz) = (&tx[others.clone()], &ty[others.clone()], &tz[others]);
        let (bx, by, bz) = (&bx[..width], &by[..width], &bz[..width]);
        let (cx, cy, cz) = (&cx[..width], &cy[..width], &cz[..width]);
        for k in 0..width {
            let (dx, dy, dz) = (px - bx[k], py - by[k], pz - bz[k]);
            let (ex, ey, ez) = (qx - cx[k], qy - cy[k], qz - cz[k]);
            let source = (dx * dx + dy * dy + dz * dz).sqrt();
            let target = (ex * ex + ey * ey + ez * ez).sqrt();
            let target = if rigid { target } else { target / divisor };
            differences[k] = (source - target).abs();
        }
        let row_largest = differences
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        if best.is_none_or(|(_, _, top)| row_largest > top)
            && let Some(k) = differences.iter().position(|&d| d == row_largest)
        {
            best = Some((a, a + 1 + k, row_largest));
        }
    }
    let (a, b, _) = best?;
    let (first, second) = (index[a], index[b]);
    let source = (pairs[first].source - pairs[second].source).norm();
    let target = (pairs[first].target - pairs[second].target).norm();
    let target = if rigid { target } else { target / divisor };
    Some(DistanceDisagreement {
        first,
        second: Some(second),
        source_distance: source,
        target_distance: target,
        difference: (source - target).abs(),
        relative: 0.0,
        likely_culprit: None,
        culprit_median_difference: 0.0,
    })
}

/// The worst disagreement of the anchor scheme (above [`ALL_PAIRS_LIMIT`] pairs):
/// the same pair, distances and difference as the visit of
/// [`Comparisons::for_each`] finds (the first largest difference in its order:
/// by pair, then the centroid, the first anchor, the second), in blocks whose
/// coordinates are gathered by column, so that the compiler vectorises the
/// distances (the square roots dominate). A block's position is looked up only
/// when it beats the best so far; the winner's distances are then taken again as
/// the visit takes them, so that the report is the same to the bit.
fn worst_about_anchors(
    problem: &Problem<'_>,
    (source_centroid, target_centroid): (Point3, Point3),
    anchors: [usize; 2],
    divisor: f64,
) -> Option<DistanceDisagreement> {
    const BLOCK: usize = 256;
    let pairs = problem.pairs();
    let rigid = divisor == 1.0;
    // The points every pair is compared with: the centroids and the two anchors.
    let references = [
        (source_centroid, target_centroid),
        (pairs[anchors[0]].source, pairs[anchors[0]].target),
        (pairs[anchors[1]].source, pairs[anchors[1]].target),
    ];
    let mut index = [0usize; BLOCK];
    let mut columns = [[0.0f64; BLOCK]; 6];
    let mut differences = [[0.0f64; BLOCK]; 3];
    // (pair, which reference, difference)
    let mut best: Option<(usize, usize, f64)> = None;
    let mut counted = (0..pairs.len()).filter(|&i| problem.weight(i) > 0.0);
    loop {
        let len = gather_columns(pairs, &mut counted, &mut index, &mut columns);
        if len == 0 {
            break;
        }
        let [sx, sy, sz, tx, ty, tz] = &columns;
        let (sx, sy, sz) = (&sx[..len], &sy[..len], &sz[..len]);
        let (tx, ty, tz) = (&tx[..len], &ty[..len], &tz[..len]);
        let indices = &index[..len];
        for (slot, ((p, q), out)) in references.iter().zip(&mut differences).enumerate() {
            let out = &mut out[..len];
            // A pair is not compared with itself as an anchor.
            let itself = if slot == 0 {
                usize::MAX
            } else {
                anchors[slot - 1]
            };
            for k in 0..len {
                let (dx, dy, dz) = (sx[k] - p.x, sy[k] - p.y, sz[k] - p.z);
                let (ex, ey, ez) = (tx[k] - q.x, ty[k] - q.y, tz[k] - q.z);
                let source = (dx * dx + dy * dy + dz * dz).sqrt();
                let target = (ex * ex + ey * ey + ez * ez).sqrt();
                let target = if rigid { target } else { target / divisor };
                let difference = (source - target).abs();
                out[k] = if indices[k] == itself {
                    f64::NEG_INFINITY
                } else {
                    difference
                };
            }
        }
        let block_largest = differences
            .iter()
            .flat_map(|column| column[..len].iter().copied())
            .fold(f64::NEG_INFINITY, f64::max);
        if best.is_none_or(|(_, _, top)| block_largest > top)
            && let Some((k, slot)) = (0..len)
                .flat_map(|k| (0..3).map(move |slot| (k, slot)))
                .find(|&(k, slot)| differences[slot][k] == block_largest)
        {
            best = Some((indices[k], slot, block_largest));
        }
    }
    let (first, slot, _) = best?;
    let pair = &pairs[first];
    let (second, source, target) = match slot {
        0 => (
            None,
            (pair.source - source_centroid).norm(),
            (pair.target - target_centroid).norm(),
        ),
        _ => {
            let anchor = anchors[slot - 1];
            (
                Some(anchor),
                (pair.source - pairs[anchor].source).norm(),
                (pair.target - pairs[anchor].target).norm(),
            )
        }
    };
    let target = if rigid { target } else { target / divisor };
    Some(DistanceDisagreement {
        first,
        second,
        source_distance: source,
        target_distance: target,
        difference: (source - target).abs(),
        relative: 0.0,
        likely_culprit: None,
        culprit_median_difference: 0.0,
    })
}

/// Every compared pair's median disagreement (by the scheme in use).
fn pair_medians(comparisons: &Comparisons<'_>) -> Vec<(usize, f64)> {
    if comparisons.all_pairs {
        all_pairs_medians(comparisons)
    } else {
        anchor_medians(comparisons)
    }
}

/// The robust deviation of a distance difference (see the [module
/// docs](self)): the upper median of the disagreements of the distances from
/// each counted pair to the one half the counted pairs further on (cyclically),
/// over [`MEDIAN_ABSOLUTE_PER_DEVIATION`]; `None` with fewer than two pairs.
fn noise_of(problem: &Problem<'_>, divisor: f64) -> Option<f64> {
    let pairs = problem.pairs();
    let counted: Vec<usize> = (0..pairs.len())
        .filter(|&i| problem.weight(i) > 0.0)
        .collect();
    let m = counted.len();
    if m < 2 {
        return None;
    }
    let half = m / 2;
    let mut differences: Vec<f64> = (0..m)
        .map(|k| {
            let (a, b) = (&pairs[counted[k]], &pairs[counted[(k + half) % m]]);
            let source = (a.source - b.source).norm();
            let target = (a.target - b.target).norm() / divisor;
            (source - target).abs()
        })
        .collect();
    upper_median_in_place(&mut differences).map(|median| median / MEDIAN_ABSOLUTE_PER_DEVIATION)
}

/// The pair whose median disagreement stands out (at least twice the next
/// largest, and positive), with that median; `None` with fewer than four pairs
/// compared, where a median of two or fewer distances cannot tell the bad point
/// from its neighbours.
fn likely_culprit(medians: &[(usize, f64)]) -> Option<(usize, f64)> {
    let mut largest: Option<(usize, f64)> = None;
    let mut second_largest = f64::NEG_INFINITY;
    for &(index, median) in medians {
        match largest {
            Some((_, top)) if median <= top => second_largest = second_largest.max(median),
            _ => {
                if let Some((_, top)) = largest {
                    second_largest = top;
                }
                largest = Some((index, median));
            }
        }
    }
    let (culprit, median) = largest?;
    (medians.len() >= 4 && median > 0.0 && median >= 2.0 * second_largest)
        .then_some((culprit, median))
}

/// Every compared pair's median disagreement when all distances are compared (at
/// most [`ALL_PAIRS_LIMIT`] pairs): the differences in an `n × n` table, and the
/// median of each row.
fn all_pairs_medians(comparisons: &Comparisons<'_>) -> Vec<(usize, f64)> {
    let n = comparisons.problem.pairs().len();
    let mut table = vec![f64::NAN; n * n];
    comparisons.for_each(|first, second, source, target| {
        if let Some(second) = second {
            let difference = (source - target).abs();
            table[first * n + second] = difference;
            table[second * n + first] = difference;
        }
    });
    let mut row_values = Vec::with_capacity(n);
    table
        .chunks_exact(n.max(1))
        .enumerate()
        .filter_map(|(index, row)| {
            row_values.clear();
            row_values.extend(row.iter().copied().filter(|d| !d.is_nan()));
            Some((index, upper_median_in_place(&mut row_values)?))
        })
        .collect()
}

/// Every compared pair's median disagreement under the anchor scheme: a pair's
/// own comparisons (to the centroid and the two anchors) are visited one after
/// the other, so their median is taken as soon as the next pair begins; an
/// anchor's list also holds every other pair's distance to it, and its median
/// is taken at the end.
fn anchor_medians(comparisons: &Comparisons<'_>) -> Vec<(usize, f64)> {
    let anchors = comparisons.anchors;
    // Each anchor's differences (the second list stays empty when both anchors
    // are the same pair).
    let mut anchor_lists: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    let list_of = |index: usize| anchors.iter().position(|&a| a == index);
    let mut medians = Vec::new();
    let mut finish = |index: usize, own: &mut [f64], lists: &mut [Vec<f64>; 2]| match list_of(index)
    {
        Some(list) => lists[list].extend_from_slice(own),
        None => medians.extend(upper_median_in_place(own).map(|m| (index, m))),
    };
    // The pair being visited and its own differences (at most three).
    let mut current: Option<(usize, [f64; 3], usize)> = None;
    comparisons.for_each(|first, second, source, target| {
        let difference = (source - target).abs();
        if let Some(list) = second.and_then(list_of) {
            anchor_lists[list].push(difference);
        }
        match current.as_mut() {
            Some((index, own, count)) if *index == first && *count < 3 => {
                own[*count] = difference;
                *count += 1;
            }
            _ => {
                if let Some((index, mut own, count)) = current.take() {
                    finish(index, &mut own[..count], &mut anchor_lists);
                }
                current = Some((first, [difference, 0.0, 0.0], 1));
            }
        }
    });
    if let Some((index, mut own, count)) = current {
        finish(index, &mut own[..count], &mut anchor_lists);
    }
    for (&index, list) in anchors.iter().zip(&mut anchor_lists) {
        medians.extend(upper_median_in_place(list).map(|m| (index, m)));
    }
    medians
}

#[cfg(test)]
mod fast_path_tests {
    use super::*;
    use crate::pair::PointPair;

    /// The first largest difference of [`Comparisons::for_each`]'s visit: what
    /// the fast paths must find.
    fn worst_by_visit(comparisons: &Comparisons<'_>) -> Option<DistanceDisagreement> {
        let mut worst: Option<DistanceDisagreement> = None;
        comparisons.for_each(|first, second, source, target| {
            let difference = (source - target).abs();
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
        });
        worst
    }

    /// A small deterministic generator (no dependency): points in a 1000-wide
    /// cube, targets rotated and shifted with noise, some far off, some tied.
    fn pairs(count: usize, seed: u64) -> Vec<PointPair> {
        let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..count)
            .map(|i| {
                let p = [next() * 1000.0, next() * 1000.0, next() * 1000.0];
                let noise = if i % 17 == 5 { 40.0 } else { 1e-3 };
                let q = [
                    -p[1] + 5.0 + noise * (next() - 0.5),
                    p[0] - 3.0 + noise * (next() - 0.5),
                    p[2] + 1.0 + noise * (next() - 0.5),
                ];
                PointPair::from_arrays(p, q)
            })
            .collect()
    }

    #[test]
    fn the_fast_paths_find_what_the_visit_finds_to_the_bit() {
        for count in [2, 3, 7, 40, 64, 65, 300, 1000] {
            for seed in 0..4 {
                let pairs = pairs(count, seed);
                let mut weights: Vec<f64> = (0..count).map(|i| (i % 5) as f64).collect();
                weights[0] = 0.0; // the first anchor is then a later pair
                let weighted: [Option<&[f64]>; 2] = [None, Some(&weights)];
                for weights in weighted {
                    let mut problem = Problem::new(&pairs);
                    if let Some(weights) = weights {
                        problem = problem.with_weights(weights);
                    }
                    let centroids = (
                        Point3::new(500.0, 500.0, 500.0),
                        Point3::new(-495.0, 497.0, 501.0),
                    );
                    for (ratio, scaled) in [(1.0, false), (1.3, true)] {
                        let comparisons = Comparisons::new(&problem, centroids, ratio, scaled);
                        let fast = if comparisons.all_pairs {
                            worst_of_all_pairs(&problem, comparisons.divisor)
                        } else {
                            worst_about_anchors(
                                &problem,
                                centroids,
                                comparisons.anchors,
                                comparisons.divisor,
                            )
                        };
                        assert_eq!(
                            fast,
                            worst_by_visit(&comparisons),
                            "{count} pairs, seed {seed}, weighted {}, ratio {ratio}",
                            weights.is_some()
                        );
                    }
                }
            }
        }
    }
}
