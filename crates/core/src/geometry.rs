//! How well a point set pins down a rotation: the singular values of its centred
//! scatter, read as unit-free ratios.
//!
//! For points `pᵢ` with weighted centroid `c`, the singular values σ₁ ≥ σ₂ ≥ σ₃ of the
//! weighted, centred point matrix (the square roots of the eigenvalues of the
//! scatter `Σ wᵢ (pᵢ − c)(pᵢ − c)ᵀ`) say how far the set extends along its three
//! principal axes. Their ratios do not depend on the unit:
//!
//! - σ₁ ≈ 0 (relative to the distance from the origin): the points coincide;
//!   nothing is determined.
//! - σ₂/σ₁ ≈ 0: the points lie on a line; the rotation about it is undetermined.
//! - σ₃/σ₁ ≈ 0: the points lie in a plane — fine for a rigid fit (three points always
//!   do), but noise can then make a mirror image fit better (see
//!   [`ReflectionReport`](crate::ReflectionReport)).
//!
//! The scatter matrix squares the condition number, so a ratio is resolved only
//! down to about √ε ≈ 1.5e-8; the collinearity threshold sits well above that.

use serde::{Deserialize, Serialize};

use crate::error::{Degeneracy, Frame, RegistrationError};
use crate::math::{Matrix3, Point3};

/// Below this σ₂/σ₁ a point set is collinear, and estimating fails.
pub const COLLINEAR_RATIO: f64 = 1e-6;
/// Below this σ₂/σ₁ a point set is nearly collinear, and the result carries a
/// warning: the rotation about the line is poorly determined.
pub const NEARLY_COLLINEAR_RATIO: f64 = 0.05;
/// Below this RMS spread over distance from the origin, the points coincide.
pub const COINCIDENT_RATIO: f64 = 1e-12;

/// The shape of one point set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PointSetGeometry {
    /// The weighted centroid.
    pub centroid: Point3,
    /// Singular values σ₁ ≥ σ₂ ≥ σ₃ of the weighted, centred points (the caller's unit).
    pub singular_values: [f64; 3],
    /// RMS distance of the points from their centroid (the caller's unit).
    pub rms_spread: f64,
    /// σ₂/σ₁: near 0 means collinear (0 when σ₁ is 0).
    pub collinearity_ratio: f64,
    /// σ₃/σ₁: near 0 means planar (0 when σ₁ is 0).
    pub planarity_ratio: f64,
}

impl PointSetGeometry {
    /// The geometry from a centroid, a centred scatter matrix and the total weight
    /// (as [`PairMoments`](crate::PairMoments) gives them).
    ///
    /// ```
    /// use framereg_core::{Matrix3, Point3, PointSetGeometry};
    /// // Three points on the x axis: 0, 1, 2 → scatter diag(2, 0, 0).
    /// let geometry = PointSetGeometry::from_scatter(
    ///     Point3::new(1.0, 0.0, 0.0),
    ///     &Matrix3::from_diagonal(&[2.0, 0.0, 0.0].into()),
    ///     3.0,
    /// );
    /// assert_eq!(geometry.collinearity_ratio, 0.0);
    /// ```
    pub fn from_scatter(centroid: Point3, scatter: &Matrix3, weight_sum: f64) -> Self {
        let symmetric = (scatter + scatter.transpose()) * 0.5;
        let mut eigenvalues: Vec<f64> = symmetric.symmetric_eigenvalues().iter().copied().collect();
        eigenvalues.sort_by(|a, b| b.total_cmp(a));
        let singular_values = [0, 1, 2].map(|i| eigenvalues[i].max(0.0).sqrt());
        let trace = symmetric.trace().max(0.0);
        let rms_spread = if weight_sum > 0.0 {
            (trace / weight_sum).sqrt()
        } else {
            0.0
        };
        let ratio = |value: f64| {
            if singular_values[0] > 0.0 {
                value / singular_values[0]
            } else {
                0.0
            }
        };
        Self {
            centroid,
            singular_values,
            rms_spread,
            collinearity_ratio: ratio(singular_values[1]),
            planarity_ratio: ratio(singular_values[2]),
        }
    }

    /// RMS spread over the centroid's distance from the origin (∞ at the origin):
    /// the unit-free test for coincident points.
    pub fn spread_over_distance(&self) -> f64 {
        let distance = self.centroid.coords.norm();
        if self.rms_spread == 0.0 {
            0.0
        } else if distance == 0.0 {
            f64::INFINITY
        } else {
            self.rms_spread / distance
        }
    }

    /// The degeneracy that rules out a fit, if any.
    pub fn degeneracy(&self) -> Option<(Degeneracy, f64)> {
        let spread = self.spread_over_distance();
        if spread <= COINCIDENT_RATIO {
            Some((Degeneracy::Coincident, spread))
        } else if self.collinearity_ratio < COLLINEAR_RATIO {
            Some((Degeneracy::Collinear, self.collinearity_ratio))
        } else {
            None
        }
    }

    /// Whether the set is nearly (but not fatally) collinear.
    pub fn is_nearly_collinear(&self) -> bool {
        self.collinearity_ratio < NEARLY_COLLINEAR_RATIO
    }

    /// `Err` with the frame named when the set cannot determine a rotation.
    ///
    /// # Errors
    /// [`RegistrationError::Degenerate`] for coincident or collinear points.
    pub fn require_fit(&self, frame: Frame) -> Result<(), RegistrationError> {
        match self.degeneracy() {
            Some((kind, ratio)) => Err(RegistrationError::Degenerate {
                frame,
                kind,
                ratio,
                triple: None,
            }),
            None => Ok(()),
        }
    }
}

/// The coordinate-wise upper median of `points` (each axis by
/// [`upper_median_in_place`](crate::select::upper_median_in_place)), `None` when
/// there is none: a point inside the range of the others that fewer than half of
/// them, lying anywhere, cannot move out of it — the reference for sums that must
/// keep their digits, and the middle of a set for telling its far points.
///
/// ```
/// use framereg_core::{Point3, geometry::coordinate_median};
/// let points = [
///     Point3::new(0.0, 5.0, 1.0),
///     Point3::new(1.0, 6.0, 2.0),
///     Point3::new(1e9, -3.0, 3.0), // a blunder
/// ];
/// assert_eq!(coordinate_median(&points), Some(Point3::new(1.0, 5.0, 2.0)));
/// assert_eq!(coordinate_median(&[]), None);
/// ```
pub fn coordinate_median(points: &[Point3]) -> Option<Point3> {
    let mut values = Vec::with_capacity(points.len());
    let mut median_of = |axis: usize| {
        values.clear();
        values.extend(points.iter().map(|point| point[axis]));
        crate::select::upper_median_in_place(&mut values)
    };
    Some(Point3::new(median_of(0)?, median_of(1)?, median_of(2)?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{PairMoments, PointPair};

    fn geometry_of(points: &[[f64; 3]]) -> PointSetGeometry {
        let pairs: Vec<PointPair> = points
            .iter()
            .map(|p| PointPair::from_arrays(*p, *p))
            .collect();
        let moments = PairMoments::accumulate(&pairs, None);
        PointSetGeometry::from_scatter(
            moments.source_centroid(),
            &moments.source_scatter(),
            moments.weight_sum,
        )
    }

    #[test]
    fn coincident_points() {
        let g = geometry_of(&[[5.0, 5.0, 5.0]; 4]);
        assert_eq!(g.degeneracy().map(|d| d.0), Some(Degeneracy::Coincident));
    }

    #[test]
    fn coincident_at_origin() {
        let g = geometry_of(&[[0.0; 3]; 3]);
        assert_eq!(g.degeneracy().map(|d| d.0), Some(Degeneracy::Coincident));
    }

    #[test]
    fn collinear_points_far_from_origin() {
        let g = geometry_of(&[
            [1e6, 1e6, 1e6],
            [1e6 + 1.0, 1e6 + 2.0, 1e6 + 3.0],
            [1e6 + 2.0, 1e6 + 4.0, 1e6 + 6.0],
        ]);
        assert_eq!(g.degeneracy().map(|d| d.0), Some(Degeneracy::Collinear));
    }

    #[test]
    fn nearly_collinear_is_a_warning_not_an_error() {
        let g = geometry_of(&[[0.0, 0.0, 0.0], [100.0, 0.0, 0.0], [200.0, 1.0, 0.0]]);
        assert!(g.degeneracy().is_none());
        assert!(g.is_nearly_collinear());
    }

    #[test]
    fn right_triangle_is_well_conditioned() {
        let g = geometry_of(&[[0.0, 0.0, 0.0], [150.0, 0.0, 0.0], [0.0, 150.0, 0.0]]);
        assert!(g.degeneracy().is_none());
        assert!(!g.is_nearly_collinear());
        assert!(g.planarity_ratio < 1e-12);
    }
}
