//! [`FittedRegion`]: where a fusion model was fitted, so that a query far
//! outside it can be warned about. Local registrations, seat corrections and
//! error fields are interpolations: beyond their points they extrapolate (a
//! thin-plate spline can do so wildly), while a single averaged transform
//! applies everywhere.
//!
//! The region is the axis-aligned box of the model's points in the source
//! frame — the zones' centres widened by twice their RMS spread, the seats'
//! reported positions, the Gaussian process's training inputs — grown on
//! every side by [`MARGIN`] of its diagonal, so that a query just past the
//! outermost point is not flagged.

use framereg_core::Point3;
use serde::{Deserialize, Serialize};

use crate::model::FusionModel;

/// How far past its points the region reaches, as a fraction of its diagonal.
pub const MARGIN: f64 = 0.1;

/// An axis-aligned box in the source frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FittedRegion {
    /// The lowest corner.
    pub min: Point3,
    /// The highest corner.
    pub max: Point3,
}

impl FittedRegion {
    /// The box of `points`, grown by [`MARGIN`] of its diagonal (`None` without
    /// points or with a non-finite one).
    ///
    /// ```
    /// use framereg_core::Point3;
    /// use framereg_fusion::region::FittedRegion;
    /// let region = FittedRegion::around(&[Point3::origin(), Point3::new(100.0, 100.0, 0.0)]).unwrap();
    /// assert!(region.contains(&Point3::new(105.0, 50.0, 5.0)));
    /// assert!(!region.contains(&Point3::new(300.0, 50.0, 0.0)));
    /// ```
    pub fn around(points: &[Point3]) -> Option<Self> {
        let first = points.first()?;
        let (mut min, mut max) = (*first, *first);
        for p in points {
            if !p.coords.iter().all(|c| c.is_finite()) {
                return None;
            }
            min = min.inf(p);
            max = max.sup(p);
        }
        let grow = MARGIN * (max - min).norm();
        let grow = framereg_core::Vector3::repeat(grow);
        Some(Self {
            min: min - grow,
            max: max + grow,
        })
    }

    /// Whether `point` lies inside the box.
    pub fn contains(&self, point: &Point3) -> bool {
        (0..3).all(|k| self.min[k] <= point[k] && point[k] <= self.max[k])
    }

    /// How far `point` lies outside the box (0 inside).
    pub fn distance_outside(&self, point: &Point3) -> f64 {
        let clamped = point.sup(&self.min).inf(&self.max);
        (point - clamped).norm()
    }
}

/// Where `model` was fitted, or `None` when it applies everywhere (an
/// averaged registration) or does not record its points (a thin-plate
/// spline keeps only normalised centres).
pub fn fitted_region(model: &FusionModel) -> Option<FittedRegion> {
    match model {
        FusionModel::Local(local) => {
            let corners: Vec<Point3> = local
                .zones()
                .iter()
                .flat_map(|zone| {
                    let reach = framereg_core::Vector3::repeat(2.0 * zone.rms_spread);
                    [zone.center - reach, zone.center + reach]
                })
                .collect();
            FittedRegion::around(&corners)
        }
        FusionModel::Seats(seats) => {
            let points: Vec<Point3> = seats
                .seats
                .iter()
                .map(|seat| Point3::from(seat.reported_in_source.translation.vector))
                .collect();
            FittedRegion::around(&points)
        }
        FusionModel::GaussianProcess(gp) => FittedRegion::around(gp.field.inputs()),
        _ => None,
    }
}
