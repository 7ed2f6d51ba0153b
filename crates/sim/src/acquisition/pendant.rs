//! Transcribing a pose off the teach pendant.
//!
//! A pendant shows the tool pose rounded to its display step: UR PolyScope
//! shows the position to 0.01 mm and the rotation vector to 0.01° (the readout
//! `x: 243.69mm … Rx: 149.49 degree` in Universal_Robots_ROS2_Driver issue
//! #791). Copying the numbers rounds each one to the nearest step `q`, an error
//! uniform in `±q/2` with standard deviation `q/√12` (3 µm for 0.01 mm:
//! negligible next to everything else, which is the point of modelling it).
//!
//! The rotation is shown, and rounded, as the UR rotation vector
//! `(Rx, Ry, Rz)` in degrees.

use serde::{Deserialize, Serialize};

use framereg_core::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::error::{SimError, require_positive};

/// The pendant's display steps.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PendantTranscription {
    /// Position display step, mm.
    pub position_step_mm: f64,
    /// Rotation-vector display step, degrees.
    pub angle_step_deg: f64,
}

impl PendantTranscription {
    /// PolyScope's steps: 0.01 mm and 0.01°.
    pub const POLYSCOPE: Self = Self {
        position_step_mm: 0.01,
        angle_step_deg: 0.01,
    };

    /// A pendant with the given steps (both `> 0`).
    ///
    /// ```
    /// use framereg_core::Isometry3;
    /// use framereg_sim::acquisition::pendant::PendantTranscription;
    /// let pendant = PendantTranscription::new(0.01, 0.01)?;
    /// let copied = pendant.transcribe(&Isometry3::translation(243.6912, 0.0, -10.004));
    /// assert!((copied.translation.x - 243.69).abs() < 1e-9);
    /// assert!((copied.translation.z + 10.0).abs() < 1e-9);
    /// # Ok::<(), framereg_sim::SimError>(())
    /// ```
    pub fn new(position_step_mm: f64, angle_step_deg: f64) -> Result<Self, SimError> {
        Ok(Self {
            position_step_mm: require_positive("position_step_mm", position_step_mm)?,
            angle_step_deg: require_positive("angle_step_deg", angle_step_deg)?,
        })
    }

    /// The pose as displayed and copied: each position coordinate and each
    /// rotation-vector component (degrees) rounded to its step.
    pub fn transcribe(&self, pose: &Isometry3) -> Isometry3 {
        let round = |value: f64, step: f64| (value / step).round() * step;
        let p = pose
            .translation
            .vector
            .map(|v| round(v, self.position_step_mm));
        let rotation_deg = pose.rotation.scaled_axis().map(f64::to_degrees);
        let rounded: Vector3 = rotation_deg.map(|v| round(v, self.angle_step_deg).to_radians());
        Isometry3::from_parts(
            Translation3::from(p),
            UnitQuaternion::from_scaled_axis(rounded),
        )
    }
}
