//! [`AnchoredMaps`]: several registrations, each anchored at a place in the source
//! frame, queried by the nearest anchor or by a smooth blend.
//!
//! # Nearest anchor (the paper's re-centring)
//! `f(x) = T_{n(x)} x` with `n(x) = argminₖ ‖x − cₖ‖`: each query is served by the
//! registration whose anchor is nearest. Inside a zone this is exactly that zone's
//! registration; at the border between two zones (the Voronoi facet) the map
//! **jumps** by `‖(Tₖ − Tⱼ) x‖`, which is the size of the local error differences
//! (millimetres in the paper's R1).
//!
//! # Blend (partition of unity)
//! ```text
//! wₖ(x) = exp(−‖x − cₖ‖² / 2h²) / Σⱼ exp(−‖x − cⱼ‖² / 2h²)        (Σₖ wₖ = 1)
//! f(x)  = Σₖ wₖ(x) Tₖ x
//! ```
//! The weights are smooth, so `f` is smooth (C^∞) everywhere — continuous across
//! the borders where the nearest-anchor map jumps — and equals `Tₖ x` wherever one
//! weight dominates. Blending the *mapped points* keeps the result a point, with
//! no matrix averaging at all. The exponent is shifted by the nearest anchor's
//! (log-sum-exp), so far from every anchor the weights tend to the nearest-anchor
//! ones instead of underflowing to 0/0; weights below `e⁻⁴⁰ ≈ 4·10⁻¹⁸` of the
//! largest are skipped (a discontinuity below 10⁻¹⁷ of the map differences).
//!
//! A blended **frame** is the weighted SE(3) mean of the anchors' transforms at
//! the query: its rotation is the chordal mean `polar(Σ wₖ sₖRₖ)` and its origin is
//! the blended point — which is the [workspace mean](crate::average::WorkspaceMean)
//! of the anchors with weights `wₖ(x)` over an isotropic neighbourhood of `x`.
//!
//! The bandwidth `h` trades locality for smoothness: small `h` approaches the
//! nearest-anchor map (steep but continuous transitions), large `h` approaches one
//! global average.

use framereg_core::{Isometry3, Mapping, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::FusionError;
use crate::projection::nearest_rotation;

/// Weights below `exp(−CUTOFF)` of the largest are dropped.
const CUTOFF: f64 = 40.0;
/// Most Newton iterations of the inverse blended map.
const INVERSE_ITERATIONS: usize = 50;

/// How a set of local registrations answers a query.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename_all = "kebab-case")]
pub enum QueryMode {
    /// The registration of the nearest anchor (the paper's re-centring; jumps at
    /// zone borders).
    #[default]
    Nearest,
    /// The partition-of-unity blend of all registrations (continuous).
    Blended,
}

/// One local registration: where it is anchored and what it maps.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Anchor {
    /// Where it applies, in the source frame (a zone centre, a seat).
    pub center: Point3,
    /// Its rigid part.
    #[serde(deserialize_with = "crate::strict_isometry::deserialize")]
    pub target_from_source: Isometry3,
    /// Its uniform scale (1 for rigid registrations).
    pub scale: f64,
}

impl Anchor {
    /// An anchored rigid registration.
    ///
    /// ```
    /// use framereg_core::{Isometry3, Point3};
    /// use framereg_fusion::local::Anchor;
    /// let anchor = Anchor::new(Point3::new(500.0, 0.0, 0.0), Isometry3::identity());
    /// assert_eq!(anchor.scale, 1.0);
    /// ```
    pub fn new(center: Point3, target_from_source: Isometry3) -> Self {
        Self {
            center,
            target_from_source,
            scale: 1.0,
        }
    }

    /// The same anchor with a scale.
    #[must_use]
    pub fn with_scale(mut self, scale: f64) -> Self {
        self.scale = scale;
        self
    }
}

/// Registrations anchored in the source frame, queried by nearest anchor or blend.
///
/// Serialises as its anchors, bandwidth and mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "AnchoredMapsData", into = "AnchoredMapsData")]
pub struct AnchoredMaps {
    anchors: Vec<Anchor>,
    bandwidth: f64,
    mode: QueryMode,
    /// `sₖ Rₖ` and `tₖ` per anchor, for fast queries.
    linear: Vec<(Matrix3, Vector3)>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct AnchoredMapsData {
    anchors: Vec<Anchor>,
    bandwidth: f64,
    mode: QueryMode,
}

impl TryFrom<AnchoredMapsData> for AnchoredMaps {
    type Error = FusionError;

    fn try_from(data: AnchoredMapsData) -> Result<Self, FusionError> {
        Self::new(data.anchors, data.bandwidth, data.mode)
    }
}

impl From<AnchoredMaps> for AnchoredMapsData {
    fn from(maps: AnchoredMaps) -> Self {
        Self {
            anchors: maps.anchors,
            bandwidth: maps.bandwidth,
            mode: maps.mode,
        }
    }
}

impl AnchoredMaps {
    /// Anchored registrations with blend bandwidth `h` (source length unit).
    ///
    /// # Errors
    /// [`FusionError::Empty`] without anchors; [`FusionError::InvalidParameter`]
    /// for a bandwidth that is not finite and positive, or an anchor that is not
    /// finite or has a non-positive scale.
    ///
    /// ```
    /// use framereg_core::{Isometry3, Mapping, Point3};
    /// use framereg_fusion::local::{Anchor, AnchoredMaps, QueryMode};
    /// let left = Anchor::new(Point3::new(-100.0, 0.0, 0.0), Isometry3::translation(0.0, 0.0, 1.0));
    /// let right = Anchor::new(Point3::new(100.0, 0.0, 0.0), Isometry3::translation(0.0, 0.0, 3.0));
    /// let maps = AnchoredMaps::new(vec![left, right], 50.0, QueryMode::Blended)?;
    /// // Half-way, the blend is half-way between the two maps:
    /// assert!((maps.map_point(&Point3::origin()).z - 2.0).abs() < 1e-12);
    /// // The nearest-anchor map jumps there instead:
    /// let nearest = maps.clone().with_mode(QueryMode::Nearest);
    /// assert_eq!(nearest.map_point(&Point3::new(-1e-9, 0.0, 0.0)).z, 1.0);
    /// assert_eq!(nearest.map_point(&Point3::new(1e-9, 0.0, 0.0)).z, 3.0);
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    pub fn new(anchors: Vec<Anchor>, bandwidth: f64, mode: QueryMode) -> Result<Self, FusionError> {
        if anchors.is_empty() {
            return Err(FusionError::empty("anchors"));
        }
        if !(bandwidth.is_finite() && bandwidth > 0.0) {
            return Err(FusionError::invalid_parameter(
                "bandwidth",
                format!("must be finite and > 0, got {bandwidth}"),
            ));
        }
        for (index, anchor) in anchors.iter().enumerate() {
            let t = &anchor.target_from_source;
            let finite = anchor
                .center
                .iter()
                .chain(t.translation.vector.iter())
                .chain(t.rotation.coords.iter())
                .all(|c| c.is_finite());
            if !(finite && anchor.scale.is_finite() && anchor.scale > 0.0) {
                return Err(FusionError::invalid_parameter(
                    "anchors",
                    format!("anchor {index} must be finite with a positive scale"),
                ));
            }
        }
        Ok(Self::build(anchors, bandwidth, mode))
    }

    fn build(anchors: Vec<Anchor>, bandwidth: f64, mode: QueryMode) -> Self {
        let linear = anchors
            .iter()
            .map(|a| {
                let r = a
                    .target_from_source
                    .rotation
                    .to_rotation_matrix()
                    .into_inner();
                (r * a.scale, a.target_from_source.translation.vector)
            })
            .collect();
        Self {
            anchors,
            bandwidth,
            mode,
            linear,
        }
    }

    /// The same maps answering in another mode.
    #[must_use]
    pub fn with_mode(mut self, mode: QueryMode) -> Self {
        self.mode = mode;
        self
    }

    /// The same maps with another bandwidth.
    ///
    /// # Errors
    /// [`FusionError::InvalidParameter`] unless finite and positive.
    pub fn with_bandwidth(self, bandwidth: f64) -> Result<Self, FusionError> {
        Self::new(self.anchors, bandwidth, self.mode)
    }

    /// The anchors, in order.
    pub fn anchors(&self) -> &[Anchor] {
        &self.anchors
    }

    /// The blend bandwidth `h` (source length unit).
    pub fn bandwidth(&self) -> f64 {
        self.bandwidth
    }

    /// The mode the [`Mapping`] implementation answers in.
    pub fn mode(&self) -> QueryMode {
        self.mode
    }

    /// The index of the anchor nearest to `x` (the lowest index on a tie).
    pub fn nearest(&self, point_in_source: &Point3) -> usize {
        let mut best = (0, f64::INFINITY);
        for (k, anchor) in self.anchors.iter().enumerate() {
            let d = (point_in_source - anchor.center).norm_squared();
            if d < best.1 {
                best = (k, d);
            }
        }
        best.0
    }

    /// The partition-of-unity weights `wₖ(x)` (one per anchor, summing to 1).
    ///
    /// ```
    /// use framereg_core::{Isometry3, Point3};
    /// use framereg_fusion::local::{Anchor, AnchoredMaps, QueryMode};
    /// let anchors = [-1.0, 1.0].map(|x| Anchor::new(Point3::new(x, 0.0, 0.0), Isometry3::identity()));
    /// let maps = AnchoredMaps::new(anchors.to_vec(), 1.0, QueryMode::Blended)?;
    /// let w = maps.weights(&Point3::origin());
    /// assert!((w[0] - 0.5).abs() < 1e-15 && (w[0] + w[1] - 1.0).abs() < 1e-15);
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    pub fn weights(&self, point_in_source: &Point3) -> Vec<f64> {
        let mut out = vec![0.0; self.anchors.len()];
        self.weights_into(point_in_source, &mut out);
        out
    }

    /// [`weights`](Self::weights) into a caller's buffer (one slot per anchor).
    fn weights_into(&self, x: &Point3, out: &mut [f64]) {
        let scale = 0.5 / (self.bandwidth * self.bandwidth);
        let mut nearest = f64::INFINITY;
        for (w, anchor) in out.iter_mut().zip(&self.anchors) {
            *w = (x - anchor.center).norm_squared() * scale;
            nearest = nearest.min(*w);
        }
        let mut total = 0.0;
        for w in out.iter_mut() {
            let exponent = *w - nearest;
            *w = if exponent > CUTOFF {
                0.0
            } else {
                (-exponent).exp()
            };
            total += *w;
        }
        for w in out.iter_mut() {
            *w /= total;
        }
    }

    /// `T_{n(x)} x`, the nearest anchor's map.
    pub fn map_point_nearest(&self, point_in_source: &Point3) -> Point3 {
        let (l, t) = &self.linear[self.nearest(point_in_source)];
        Point3::from(l * point_in_source.coords + t)
    }

    /// `Σₖ wₖ(x) Tₖ x`, the blended map.
    pub fn map_point_blended(&self, point_in_source: &Point3) -> Point3 {
        let x = point_in_source;
        let scale = 0.5 / (self.bandwidth * self.bandwidth);
        let nearest = self
            .anchors
            .iter()
            .map(|a| (x - a.center).norm_squared())
            .fold(f64::INFINITY, f64::min)
            * scale;
        let (mut sum, mut total) = (Vector3::zeros(), 0.0);
        for (anchor, (l, t)) in self.anchors.iter().zip(&self.linear) {
            let exponent = (x - anchor.center).norm_squared() * scale - nearest;
            if exponent <= CUTOFF {
                let w = (-exponent).exp();
                sum += (l * x.coords + t) * w;
                total += w;
            }
        }
        Point3::from(sum / total)
    }

    /// The frame of a source pose under the nearest anchor's map.
    pub fn map_pose_nearest(&self, pose_in_source: &Isometry3) -> Isometry3 {
        let origin = Point3::from(pose_in_source.translation.vector);
        let anchor = &self.anchors[self.nearest(&origin)];
        Isometry3::from_parts(
            Translation3::from(self.map_point_nearest(&origin).coords),
            anchor.target_from_source.rotation * pose_in_source.rotation,
        )
    }

    /// The blended frame: rotation `polar(Σ wₖ sₖ Rₖ)` (the weighted chordal mean),
    /// origin the blended point.
    pub fn map_pose_blended(&self, pose_in_source: &Isometry3) -> Isometry3 {
        let origin = Point3::from(pose_in_source.translation.vector);
        let rotation = self.blended_rotation(&origin);
        Isometry3::from_parts(
            Translation3::from(self.map_point_blended(&origin).coords),
            rotation * pose_in_source.rotation,
        )
    }

    /// The weighted chordal mean of the anchors' rotations at `x`.
    pub fn blended_rotation(&self, point_in_source: &Point3) -> UnitQuaternion {
        let weights = self.weights(point_in_source);
        let mut a = Matrix3::zeros();
        for (w, (l, _)) in weights.iter().zip(&self.linear) {
            a += l * *w;
        }
        nearest_rotation(&a).map_or(
            self.anchors[self.nearest(point_in_source)]
                .target_from_source
                .rotation,
            |p| p.rotation,
        )
    }

    /// The source point of a target point under the nearest-anchor map: the anchor
    /// whose inverse lands in its own cell (the one nearest its centre when several
    /// do, where zones overlap); in a gap at a border, where none does, the anchor
    /// whose inverse lands closest to its own cell.
    pub fn inverse_map_point_nearest(&self, point_in_target: &Point3) -> Option<Point3> {
        let mut best: Option<(f64, Point3)> = None;
        for (k, (l, t)) in self.linear.iter().enumerate() {
            let inverse = l.try_inverse()?;
            let x = Point3::from(inverse * (point_in_target.coords - t));
            let own = (x - self.anchors[k].center).norm_squared();
            let closest = self
                .anchors
                .iter()
                .map(|a| (x - a.center).norm_squared())
                .fold(f64::INFINITY, f64::min);
            // 0 when x lies in cell k; otherwise how far outside it is.
            let violation = own - closest;
            let score = if violation <= 0.0 {
                -1.0 / (1.0 + own)
            } else {
                violation
            };
            if best.as_ref().is_none_or(|(s, _)| score < *s) {
                best = Some((score, x));
            }
        }
        best.map(|(_, x)| x)
    }

    /// The source point of a target point under the blended map, by Newton's method
    /// with the blended linear part as the Jacobian (weights held fixed within a
    /// step), from the nearest-anchor inverse. `None` when it does not converge
    /// to 10⁻¹² of the point's size in 50 iterations (the blend is then not
    /// invertible there).
    pub fn inverse_map_point_blended(&self, point_in_target: &Point3) -> Option<Point3> {
        let mut x = self.inverse_map_point_nearest(point_in_target)?;
        let size = point_in_target.coords.norm().max(self.bandwidth);
        let mut weights = vec![0.0; self.anchors.len()];
        for _ in 0..INVERSE_ITERATIONS {
            let residual = point_in_target - self.map_point_blended(&x);
            if residual.norm() <= 1e-12 * size {
                return Some(x);
            }
            self.weights_into(&x, &mut weights);
            let mut jacobian = Matrix3::zeros();
            for (w, (l, _)) in weights.iter().zip(&self.linear) {
                jacobian += l * *w;
            }
            x += jacobian.try_inverse()? * residual;
        }
        let residual = point_in_target - self.map_point_blended(&x);
        (residual.norm() <= 1e-9 * size).then_some(x)
    }

    /// Maps many points in parallel (rayon) in the current mode.
    pub fn map_points(&self, points_in_source: &[Point3]) -> Vec<Point3> {
        use rayon::prelude::*;
        match self.mode {
            QueryMode::Nearest => points_in_source
                .par_iter()
                .map(|p| self.map_point_nearest(p))
                .collect(),
            QueryMode::Blended => points_in_source
                .par_iter()
                .map(|p| self.map_point_blended(p))
                .collect(),
        }
    }
}

/// The median distance from each centre to its nearest neighbour (`None` for
/// fewer than two centres or when they all coincide).
pub(crate) fn median_neighbour_distance(centers: &[Point3]) -> Option<f64> {
    if centers.len() < 2 {
        return None;
    }
    let mut nearest: Vec<f64> = centers
        .iter()
        .enumerate()
        .map(|(i, a)| {
            centers
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != i)
                .map(|(_, b)| (a - b).norm())
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    nearest.sort_by(f64::total_cmp);
    let median = nearest[nearest.len() / 2];
    (median > 0.0).then_some(median)
}

impl Mapping for AnchoredMaps {
    fn map_point(&self, point_in_source: &Point3) -> Point3 {
        match self.mode {
            QueryMode::Nearest => self.map_point_nearest(point_in_source),
            QueryMode::Blended => self.map_point_blended(point_in_source),
        }
    }

    fn map_pose(&self, pose_in_source: &Isometry3) -> Isometry3 {
        match self.mode {
            QueryMode::Nearest => self.map_pose_nearest(pose_in_source),
            QueryMode::Blended => self.map_pose_blended(pose_in_source),
        }
    }

    fn inverse_map_point(&self, point_in_target: &Point3) -> Option<Point3> {
        match self.mode {
            QueryMode::Nearest => self.inverse_map_point_nearest(point_in_target),
            QueryMode::Blended => self.inverse_map_point_blended(point_in_target),
        }
    }

    /// The source pose whose forward map is `pose_in_target`: the position by
    /// [`inverse_map_point`](Mapping::inverse_map_point), the rotation by undoing
    /// the rotation the forward map applies there.
    fn inverse_map_pose(&self, pose_in_target: &Isometry3) -> Option<Isometry3> {
        let position = self.inverse_map_point(&Point3::from(pose_in_target.translation.vector))?;
        let rotation = match self.mode {
            QueryMode::Nearest => {
                self.anchors[self.nearest(&position)]
                    .target_from_source
                    .rotation
            }
            QueryMode::Blended => self.blended_rotation(&position),
        };
        Some(Isometry3::from_parts(
            Translation3::from(position.coords),
            rotation.inverse() * pose_in_target.rotation,
        ))
    }
}
