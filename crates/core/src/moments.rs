//! [`PairMoments`]: the weighted sums every closed-form estimator needs, in one pass.
//!
//! Kabsch (1976), Arun et al. (1987), Horn (1987) and Umeyama (1991) all start from
//! the same five quantities: the total weight, the two weighted centroids, and the
//! centred cross-covariance; the centred scatter of each point set gives the
//! degeneracy test too. [`PairMoments::accumulate`] gathers all of them in a single
//! pass over the pairs.
//!
//! # Accuracy
//! A naive one-pass formula `Σ w q pᵀ − W c_q c_pᵀ` loses every digit when the
//! coordinates sit far from the origin (near 1e9, the products are 1e18 and the
//! spread drowns in their rounding). The sums here are taken about a *reference
//! point* (the first pair of positive weight) instead of the origin, so the cancellation is only
//! between numbers of the size of the spread: the result is as exact as a two-pass
//! (centre first, then sum) computation to within a small factor, at the cost of
//! one pass. Partial sums taken about the same reference merge exactly
//! ([`PairMoments::merge`]), which is how the estimators split the pass across
//! threads.

use serde::{Deserialize, Serialize};

use crate::math::{Matrix3, Point3, Vector3};
use crate::pair::PointPair;

/// Weighted first and second moments of a set of point pairs, taken about a
/// reference point in each frame.
///
/// With `d = source − source_reference` and `e = target − target_reference`:
/// `weight_sum = Σ w`, `sum_source = Σ w d`, `sum_target = Σ w e`,
/// `sum_source_source = Σ w d dᵀ`, `sum_target_target = Σ w e eᵀ`,
/// `sum_target_source = Σ w e dᵀ`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PairMoments {
    /// The point the source sums are taken about.
    pub source_reference: Point3,
    /// The point the target sums are taken about.
    pub target_reference: Point3,
    /// `Σ w`.
    pub weight_sum: f64,
    /// `Σ w d`.
    pub sum_source: Vector3,
    /// `Σ w e`.
    pub sum_target: Vector3,
    /// `Σ w d dᵀ`.
    pub sum_source_source: Matrix3,
    /// `Σ w e eᵀ`.
    pub sum_target_target: Matrix3,
    /// `Σ w e dᵀ`.
    pub sum_target_source: Matrix3,
}

impl PairMoments {
    /// Empty sums about the given reference points (the start of an accumulation).
    ///
    /// ```
    /// use framereg_core::{PairMoments, Point3};
    /// let moments = PairMoments::zero(Point3::origin(), Point3::origin());
    /// assert_eq!(moments.weight_sum, 0.0);
    /// ```
    pub fn zero(source_reference: Point3, target_reference: Point3) -> Self {
        Self {
            source_reference,
            target_reference,
            weight_sum: 0.0,
            sum_source: Vector3::zeros(),
            sum_target: Vector3::zeros(),
            sum_source_source: Matrix3::zeros(),
            sum_target_target: Matrix3::zeros(),
            sum_target_source: Matrix3::zeros(),
        }
    }

    /// The reference points [`accumulate`](Self::accumulate) uses: the first pair
    /// that takes part in the fit — the first of positive weight when `weights`
    /// is given, the first pair otherwise, and the first pair when no weight is
    /// positive (the origin when there is no pair). Among weights of very
    /// different sizes, the first pair counts only when its weight is at least
    /// [`REFERENCE_WEIGHT_FRACTION`] of the largest: otherwise the first pair
    /// that heavy is the reference (see there).
    ///
    /// The sums are taken about this point so that coordinates far from the
    /// origin keep their digits; a reference far from the points that count
    /// would bring the cancellation back. A row switched off with weight 0 (a
    /// typo of 1e9 mm, say) must therefore not be the reference.
    ///
    /// ```
    /// use framereg_core::{PairMoments, Point3, PointPair};
    /// let pairs = [
    ///     PointPair::from_arrays([1e9, 2e9, 3e9], [5.0, 5.0, 5.0]),
    ///     PointPair::from_arrays([1.0, 2.0, 3.0], [4.0, 5.0, 6.0]),
    /// ];
    /// let (source, target) = PairMoments::default_references(&pairs, Some(&[0.0, 1.0]));
    /// assert_eq!((source, target), (Point3::new(1.0, 2.0, 3.0), Point3::new(4.0, 5.0, 6.0)));
    /// assert_eq!(PairMoments::default_references(&pairs, None).0.x, 1e9);
    /// ```
    pub fn default_references(pairs: &[PointPair], weights: Option<&[f64]>) -> (Point3, Point3) {
        let reference = Self::default_reference_pair(pairs, weights);
        (reference.source, reference.target)
    }

    /// [`default_references`](Self::default_references) as the pair they come
    /// from (a pair of `pairs`, or a pair at the origin when there is none), so
    /// that a moment loop can read them where they are instead of from a copy.
    ///
    /// ```
    /// use framereg_core::{PairMoments, PointPair};
    /// let pairs = [
    ///     PointPair::from_arrays([1e9, 2e9, 3e9], [5.0, 5.0, 5.0]),
    ///     PointPair::from_arrays([1.0, 2.0, 3.0], [4.0, 5.0, 6.0]),
    /// ];
    /// assert!(std::ptr::eq(PairMoments::default_reference_pair(&pairs, Some(&[0.0, 1.0])), &pairs[1]));
    /// assert_eq!(PairMoments::default_reference_pair(&[], None).source.x, 0.0);
    /// ```
    #[inline]
    pub fn default_reference_pair<'a>(
        pairs: &'a [PointPair],
        weights: Option<&[f64]>,
    ) -> &'a PointPair {
        let first_counted = weights.and_then(first_weighty).unwrap_or(0);
        pairs
            .get(first_counted)
            .or(pairs.first())
            .unwrap_or(&ORIGIN_PAIR)
    }

    /// The moments of `pairs` (weighted when `weights` is given; one weight per
    /// pair, already validated), in one pass, about the first pair of positive
    /// weight ([`default_references`](Self::default_references)).
    ///
    /// ```
    /// use framereg_core::{PairMoments, PointPair};
    /// let pairs = [
    ///     PointPair::from_arrays([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
    ///     PointPair::from_arrays([2.0, 0.0, 0.0], [3.0, 0.0, 0.0]),
    /// ];
    /// let moments = PairMoments::accumulate(&pairs, None);
    /// assert_eq!(moments.source_centroid().x, 1.0);
    /// assert_eq!(moments.target_centroid().x, 2.0);
    /// ```
    pub fn accumulate(pairs: &[PointPair], weights: Option<&[f64]>) -> Self {
        let (source_reference, target_reference) = Self::default_references(pairs, weights);
        Self::accumulate_about(pairs, weights, source_reference, target_reference)
    }

    /// The moments of `pairs` about given reference points (what a parallel
    /// accumulation uses, so that its chunks can be [merged](Self::merge)).
    pub fn accumulate_about(
        pairs: &[PointPair],
        weights: Option<&[f64]>,
        source_reference: Point3,
        target_reference: Point3,
    ) -> Self {
        let mut sums = RawSums::default();
        let (sr, tr) = (source_reference, target_reference);
        match weights {
            None => {
                for pair in pairs {
                    sums.add(1.0, pair.source - sr, pair.target - tr);
                }
            }
            Some(weights) => {
                for (pair, &weight) in pairs.iter().zip(weights) {
                    sums.add(weight, pair.source - sr, pair.target - tr);
                }
            }
        }
        sums.into_moments(sr, tr)
    }

    /// The sums of two disjoint sets of pairs, both taken about the same reference
    /// points.
    ///
    /// # Panics
    /// When the two were taken about different reference points (a programming
    /// error in the caller, not a data error).
    #[must_use]
    pub fn merge(&self, other: &Self) -> Self {
        assert!(
            self.source_reference == other.source_reference
                && self.target_reference == other.target_reference,
            "PairMoments::merge needs sums taken about the same reference points"
        );
        Self {
            weight_sum: self.weight_sum + other.weight_sum,
            sum_source: self.sum_source + other.sum_source,
            sum_target: self.sum_target + other.sum_target,
            sum_source_source: self.sum_source_source + other.sum_source_source,
            sum_target_target: self.sum_target_target + other.sum_target_target,
            sum_target_source: self.sum_target_source + other.sum_target_source,
            ..*self
        }
    }

    /// The weighted centroid of the source points.
    pub fn source_centroid(&self) -> Point3 {
        self.source_reference + self.mean_source_offset()
    }

    /// The weighted centroid of the target points.
    pub fn target_centroid(&self) -> Point3 {
        self.target_reference + self.mean_target_offset()
    }

    fn mean_source_offset(&self) -> Vector3 {
        self.sum_source / self.weight_sum
    }

    fn mean_target_offset(&self) -> Vector3 {
        self.sum_target / self.weight_sum
    }

    /// The centred scatter of the source points, `Σ w (p − c_p)(p − c_p)ᵀ`.
    pub fn source_scatter(&self) -> Matrix3 {
        let mean = self.mean_source_offset();
        self.sum_source_source - self.sum_source * mean.transpose()
    }

    /// The centred scatter of the target points, `Σ w (q − c_q)(q − c_q)ᵀ`.
    pub fn target_scatter(&self) -> Matrix3 {
        let mean = self.mean_target_offset();
        self.sum_target_target - self.sum_target * mean.transpose()
    }

    /// The centred cross-covariance `H = Σ w (q − c_q)(p − c_p)ᵀ` (target times
    /// source transposed), whose polar factor is the best rotation: Kabsch (1976),
    /// Arun et al. (1987) Eq. 11, Umeyama (1991) Eq. 38 (up to the 1/W factor).
    pub fn cross_covariance(&self) -> Matrix3 {
        let mean_source = self.mean_source_offset();
        self.sum_target_source - self.sum_target * mean_source.transpose()
    }
}

/// The smallest weight, as a fraction of the largest (2⁻²⁰, about 1e-6), of a
/// pair the sums may be taken about.
///
/// The one-pass scatter `Σ w d dᵀ − (Σ w d)(Σ w d)ᵀ / W` cancels terms of the
/// size of `W |c − r|²`, for the distance of the weighted centroid `c` from
/// the reference `r`. One weight of 1e300 among ones puts the centroid on its
/// pair: about a light first pair, the cancellation would swallow the whole
/// scatter of the light pairs; about the heavy pair it is exact. With weights
/// within this fraction of each other (every ordinary case) the reference is
/// the first pair of positive weight, as it always was.
pub const REFERENCE_WEIGHT_FRACTION: f64 = 1.0 / 1_048_576.0;

/// The index of the first weight at least [`REFERENCE_WEIGHT_FRACTION`] of
/// the largest (`None` when no weight is positive). Nearly always the first
/// weight, after one pass for the largest.
fn first_weighty(weights: &[f64]) -> Option<usize> {
    let largest = weights.iter().fold(0.0_f64, |a, &w| a.max(w));
    if largest <= 0.0 {
        return weights.iter().position(|&w| w > 0.0);
    }
    let floor = largest * REFERENCE_WEIGHT_FRACTION;
    weights.iter().position(|&w| w > 0.0 && w >= floor)
}

/// The pair at the origin, the reference of an empty input.
static ORIGIN_PAIR: PointPair = PointPair {
    source: Point3::new(0.0, 0.0, 0.0),
    target: Point3::new(0.0, 0.0, 0.0),
};

/// The running sums in plain scalars (what the compiler keeps in registers).
#[derive(Default)]
struct RawSums {
    w: f64,
    s: [f64; 3],
    t: [f64; 3],
    ss: [f64; 6],
    tt: [f64; 6],
    ts: [f64; 9],
}

impl RawSums {
    #[inline(always)]
    fn add(&mut self, w: f64, d: Vector3, e: Vector3) {
        let (dx, dy, dz) = (d.x, d.y, d.z);
        let (ex, ey, ez) = (e.x, e.y, e.z);
        let (wdx, wdy, wdz) = (w * dx, w * dy, w * dz);
        let (wex, wey, wez) = (w * ex, w * ey, w * ez);
        self.w += w;
        self.s[0] += wdx;
        self.s[1] += wdy;
        self.s[2] += wdz;
        self.t[0] += wex;
        self.t[1] += wey;
        self.t[2] += wez;
        self.ss[0] += wdx * dx;
        self.ss[1] += wdx * dy;
        self.ss[2] += wdx * dz;
        self.ss[3] += wdy * dy;
        self.ss[4] += wdy * dz;
        self.ss[5] += wdz * dz;
        self.tt[0] += wex * ex;
        self.tt[1] += wex * ey;
        self.tt[2] += wex * ez;
        self.tt[3] += wey * ey;
        self.tt[4] += wey * ez;
        self.tt[5] += wez * ez;
        self.ts[0] += wex * dx;
        self.ts[1] += wex * dy;
        self.ts[2] += wex * dz;
        self.ts[3] += wey * dx;
        self.ts[4] += wey * dy;
        self.ts[5] += wey * dz;
        self.ts[6] += wez * dx;
        self.ts[7] += wez * dy;
        self.ts[8] += wez * dz;
    }

    fn into_moments(self, source_reference: Point3, target_reference: Point3) -> PairMoments {
        let symmetric =
            |m: [f64; 6]| Matrix3::new(m[0], m[1], m[2], m[1], m[3], m[4], m[2], m[4], m[5]);
        let ts = self.ts;
        PairMoments {
            source_reference,
            target_reference,
            weight_sum: self.w,
            sum_source: Vector3::from(self.s),
            sum_target: Vector3::from(self.t),
            sum_source_source: symmetric(self.ss),
            sum_target_target: symmetric(self.tt),
            sum_target_source: Matrix3::new(
                ts[0], ts[1], ts[2], ts[3], ts[4], ts[5], ts[6], ts[7], ts[8],
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_pass_cross_covariance(pairs: &[PointPair]) -> Matrix3 {
        let n = pairs.len() as f64;
        let cs = pairs
            .iter()
            .fold(Vector3::zeros(), |a, p| a + p.source.coords)
            / n;
        let ct = pairs
            .iter()
            .fold(Vector3::zeros(), |a, p| a + p.target.coords)
            / n;
        pairs.iter().fold(Matrix3::zeros(), |a, p| {
            a + (p.target.coords - ct) * (p.source.coords - cs).transpose()
        })
    }

    #[test]
    fn far_from_origin_matches_two_pass() {
        let offset = Vector3::new(1e9, -2e9, 3e9);
        let pairs: Vec<PointPair> = (0..50)
            .map(|i| {
                let f = i as f64;
                let s = Point3::new(f.sin(), (2.0 * f).cos(), (0.3 * f).sin()) * 1e3 + offset;
                let t = Point3::new(s.y, -s.x, s.z + 5.0);
                PointPair::new(s, t)
            })
            .collect();
        let one_pass = PairMoments::accumulate(&pairs, None).cross_covariance();
        let two_pass = two_pass_cross_covariance(&pairs);
        let scale = two_pass.norm();
        assert!(
            (one_pass - two_pass).norm() / scale < 1e-9,
            "{one_pass} vs {two_pass}"
        );
    }

    #[test]
    fn merge_equals_whole() {
        let pairs: Vec<PointPair> = (0..10)
            .map(|i| {
                let f = i as f64;
                PointPair::from_arrays([f, f * f, 1.0 - f], [2.0 * f, f, f * 0.5])
            })
            .collect();
        let (sr, tr) = PairMoments::default_references(&pairs, None);
        let whole = PairMoments::accumulate(&pairs, None);
        let left = PairMoments::accumulate_about(&pairs[..4], None, sr, tr);
        let right = PairMoments::accumulate_about(&pairs[4..], None, sr, tr);
        let merged = left.merge(&right);
        assert!((merged.cross_covariance() - whole.cross_covariance()).norm() < 1e-12);
        assert_eq!(merged.weight_sum, 10.0);
    }

    #[test]
    fn weights_scale_like_repetition() {
        let pairs = [
            PointPair::from_arrays([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
            PointPair::from_arrays([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ];
        let weighted = PairMoments::accumulate(&pairs, Some(&[1.0, 3.0]));
        let repeated = PairMoments::accumulate(&[pairs[0], pairs[1], pairs[1], pairs[1]], None);
        assert_eq!(weighted.source_centroid(), repeated.source_centroid());
        assert_eq!(weighted.cross_covariance(), repeated.cross_covariance());
    }
}
