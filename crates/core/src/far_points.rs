//! Far points: a few points so far from the others that they alone decide the
//! shape of the scatter.
//!
//! The degeneracy test of [`PointSetGeometry`](crate::PointSetGeometry) reads the singular values of the
//! centred scatter. One gross blunder — a coordinate typed in micrometres, a
//! tracker reading that lost its target, `1e9` for `1e3` — stretches the largest
//! singular value by orders of magnitude while the others stay at the spread of
//! the good points, so that `σ₂/σ₁` falls below
//! [`COLLINEAR_RATIO`](crate::geometry::COLLINEAR_RATIO) and the set *looks*
//! collinear although its other points do not lie on a line. For a least-squares method
//! that is still fatal (the far point dominates every sum, and the rotation about
//! the line to it is determined only to about `ε (σ₁/σ₂)²`), but the error should
//! name the point, not call the set a line; a robust method can simply proceed,
//! as it will reject the point.
//!
//! [`FarPoints::find`] tells the two apart with statistics that one far point
//! cannot move: each point's distance from the coordinate-wise median of the
//! points of positive weight, against the median of those distances. A point
//! more than [`FAR_FACTOR`] median distances out is far. (While fewer than half
//! of the points are far, the median stays a distance between good points.) A
//! *blunder* is far in one frame only: a point far out in both frames is a real
//! measurement that the registration must fit, and a set dominated by it stays
//! degenerate. It all runs only when a set has already been found degenerate, so
//! well-spread data never pay for it.

use serde::{Deserialize, Serialize};

use crate::error::Frame;
use crate::geometry::coordinate_median;
use crate::math::Point3;
use crate::problem::Problem;
use crate::select::upper_median_in_place;

/// A point further than this many median distances from the median point is
/// *far* (a median distance is the typical distance of a point from the middle
/// of the set; measured points a hundred of those out do not occur by accident).
pub const FAR_FACTOR: f64 = 100.0;

/// The blunders of one frame (see the [module docs](self)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FarPoints {
    /// The frame whose points were tested.
    pub frame: Frame,
    /// The 0-based index of the farthest pair.
    pub farthest: usize,
    /// The farthest pair's distance from the median point over the median
    /// distance (above [`FAR_FACTOR`]).
    pub ratio: f64,
    /// The 0-based indices of every far pair, in input order (`farthest` among
    /// them).
    pub pairs: Vec<usize>,
}

impl FarPoints {
    /// The blunders of `frame` among the pairs of positive weight: the pairs
    /// more than [`FAR_FACTOR`] median distances out in `frame` but not in the
    /// other frame. `None` when there is none, or when a median distance is zero
    /// (more than half of the points coincide, and no distance is "far"
    /// relative to it).
    ///
    /// ```
    /// use framereg_core::{Frame, PointPair, Problem, far_points::FarPoints};
    /// // Eight points of a 1 m cube, and one whose target was typed as 1e9.
    /// let mut pairs: Vec<PointPair> = (0..8)
    ///     .map(|i| {
    ///         let corner = [(i & 1) as f64, ((i >> 1) & 1) as f64, (i >> 2) as f64];
    ///         PointPair::from_arrays(corner, corner)
    ///     })
    ///     .collect();
    /// pairs.push(PointPair::from_arrays([0.5; 3], [1e9, 0.5, 0.5]));
    /// let problem = Problem::new(&pairs);
    /// let far = FarPoints::find(&problem, Frame::Target).unwrap();
    /// assert_eq!((far.farthest, far.pairs.clone()), (8, vec![8]));
    /// assert!(far.ratio > 1e8);
    /// assert!(FarPoints::find(&problem, Frame::Source).is_none());
    ///
    /// // Far out in both frames: a real measurement, not a blunder.
    /// pairs[8] = PointPair::from_arrays([1e9, 0.5, 0.5], [1e9, 0.5, 0.5]);
    /// assert!(FarPoints::find(&Problem::new(&pairs), Frame::Target).is_none());
    /// ```
    pub fn find(problem: &Problem<'_>, frame: Frame) -> Option<Self> {
        let other = match frame {
            Frame::Source => Frame::Target,
            Frame::Target => Frame::Source,
        };
        let here = distance_ratios(problem, frame)?;
        let there = distance_ratios(problem, other)?;
        let far: Vec<(usize, f64)> = here
            .iter()
            .zip(&there)
            .filter(|&(&(_, ratio), &(_, other_ratio))| {
                ratio > FAR_FACTOR && other_ratio <= FAR_FACTOR
            })
            .map(|(&far, _)| far)
            .collect();
        let &(farthest, ratio) = far.iter().max_by(|a, b| a.1.total_cmp(&b.1))?;
        Some(Self {
            frame,
            farthest,
            ratio,
            pairs: far.iter().map(|&(i, _)| i).collect(),
        })
    }
}

/// `(pair, distance from the median point over the median distance)` for every
/// pair of positive weight, in input order, in `frame`; `None` when none counts
/// or the median distance is zero.
fn distance_ratios(problem: &Problem<'_>, frame: Frame) -> Option<Vec<(usize, f64)>> {
    let pairs = problem.pairs();
    let (counted, points): (Vec<usize>, Vec<Point3>) = (0..pairs.len())
        .filter(|&i| problem.weight(i) > 0.0)
        .map(|i| match frame {
            Frame::Source => (i, pairs[i].source),
            Frame::Target => (i, pairs[i].target),
        })
        .unzip();
    let centre = coordinate_median(&points)?;
    let distances: Vec<f64> = points.iter().map(|p| (p - centre).norm()).collect();
    let median_distance = upper_median_in_place(&mut distances.clone())?;
    if median_distance.is_nan() || median_distance <= 0.0 {
        return None;
    }
    Some(
        counted
            .into_iter()
            .zip(distances)
            .map(|(i, distance)| (i, distance / median_distance))
            .collect(),
    )
}
