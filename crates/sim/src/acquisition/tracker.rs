//! A laser tracker as the reference measurement (a robot-calibration cell).
//!
//! Chosen: a tracker of the Leica AT960 class with a 6-DoF probe, whose data
//! sheet gives the maximum permissible error of a point as
//! `U_xyz = ±(15 µm + 6 µm/m · range)` and of an orientation as ±0.01°
//! (Hexagon, *Leica Absolute Tracker AT960* product brochure; the same sheet
//! says typical errors are half the MPE). So at 2 m a point is good to
//! ±0.027 mm, inside the 0.01–0.05 mm class of trackers used in robot
//! calibration. Here the typical error is read as the RMS of the 3-D error:
//! at range `r` the measurement is a [`MotionCapture`] of accuracy
//! `(fixed + per_metre · r) / 2` mm and `orientation / 2` degrees (each axis
//! `1/√3` of that, see [`crate::acquisition::mocap`]). Lengths in mm; the
//! tracker's head is at the origin of the frame it measures in.

use serde::{Deserialize, Serialize};

use framereg_core::Isometry3;
use rand::Rng;

use crate::acquisition::mocap::MotionCapture;
use crate::error::{SimError, require_non_negative};

/// A laser tracker's maximum permissible errors.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LaserTracker {
    /// Range-independent part of a point's MPE, mm.
    pub fixed_mpe_mm: f64,
    /// Range-dependent part of a point's MPE, mm per metre of range.
    pub mpe_mm_per_m: f64,
    /// MPE of the 6-DoF probe's orientation, degrees.
    pub orientation_mpe_deg: f64,
}

impl LaserTracker {
    /// The AT960 class of the module docs: 15 µm + 6 µm/m, 0.01°.
    pub const AT960: Self = Self {
        fixed_mpe_mm: 0.015,
        mpe_mm_per_m: 0.006,
        orientation_mpe_deg: 0.01,
    };

    /// A tracker of the given MPEs (all `>= 0`).
    ///
    /// ```
    /// use framereg_sim::acquisition::tracker::LaserTracker;
    /// let tracker = LaserTracker::new(0.015, 0.006, 0.01)?;
    /// assert_eq!(tracker, LaserTracker::AT960);
    /// assert!((tracker.point_mpe_mm(2000.0) - 0.027).abs() < 1e-12);
    /// # Ok::<(), framereg_sim::SimError>(())
    /// ```
    pub fn new(
        fixed_mpe_mm: f64,
        mpe_mm_per_m: f64,
        orientation_mpe_deg: f64,
    ) -> Result<Self, SimError> {
        Ok(Self {
            fixed_mpe_mm: require_non_negative("fixed_mpe_mm", fixed_mpe_mm)?,
            mpe_mm_per_m: require_non_negative("mpe_mm_per_m", mpe_mm_per_m)?,
            orientation_mpe_deg: require_non_negative("orientation_mpe_deg", orientation_mpe_deg)?,
        })
    }

    /// A point's MPE at `range_mm` from the tracker's head, mm.
    pub fn point_mpe_mm(&self, range_mm: f64) -> f64 {
        self.fixed_mpe_mm + self.mpe_mm_per_m * range_mm / 1000.0
    }

    /// One measurement of the true pose `tracker_from_tool` (tracker frame,
    /// mm): the typical error, half the MPE at the pose's range, as RMS.
    pub fn measure<R: Rng + ?Sized>(
        &self,
        tracker_from_tool: &Isometry3,
        rng: &mut R,
    ) -> Isometry3 {
        let range_mm = tracker_from_tool.translation.vector.norm();
        let typical = MotionCapture {
            position_accuracy_mm: self.point_mpe_mm(range_mm) / 2.0,
            rotation_accuracy_deg: self.orientation_mpe_deg / 2.0,
        };
        typical.measure(tracker_from_tool, rng)
    }
}
