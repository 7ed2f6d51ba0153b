//! Motion capture as the reference measurement.
//!
//! The paper's eight-camera system is specified at 0.5 mm and 0.5°. Here an
//! accuracy `a` is read as the RMS of the 3-D error, so each axis gets an
//! independent normal error of `a/√3`: the position error's mean squared norm
//! is `a²`, and so is the rotation angle's (in degrees²). (Vicon's own static
//! error is smaller, 0.15 mm mean absolute: Merriaux et al., Sensors 17(7):1591,
//! 2017; the paper's figure is what its cell delivered.)

use serde::{Deserialize, Serialize};

use framereg_core::{Isometry3, Translation3};
use rand::Rng;

use crate::error::{SimError, require_non_negative};
use crate::sampling::{normal_vector, small_rotation};

/// A motion-capture system's accuracy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MotionCapture {
    /// RMS position error, mm.
    pub position_accuracy_mm: f64,
    /// RMS rotation error, degrees.
    pub rotation_accuracy_deg: f64,
}

impl MotionCapture {
    /// The paper's system: 0.5 mm, 0.5°.
    pub const PAPER: Self = Self {
        position_accuracy_mm: 0.5,
        rotation_accuracy_deg: 0.5,
    };

    /// A system of the given accuracy (both `>= 0`).
    ///
    /// ```
    /// use framereg_sim::acquisition::mocap::MotionCapture;
    /// let vicon = MotionCapture::new(0.5, 0.5)?;
    /// assert_eq!(vicon, MotionCapture::PAPER);
    /// # Ok::<(), framereg_sim::SimError>(())
    /// ```
    pub fn new(position_accuracy_mm: f64, rotation_accuracy_deg: f64) -> Result<Self, SimError> {
        Ok(Self {
            position_accuracy_mm: require_non_negative(
                "position_accuracy_mm",
                position_accuracy_mm,
            )?,
            rotation_accuracy_deg: require_non_negative(
                "rotation_accuracy_deg",
                rotation_accuracy_deg,
            )?,
        })
    }

    /// One measurement of the true pose `world_from_tool`.
    pub fn measure<R: Rng + ?Sized>(&self, world_from_tool: &Isometry3, rng: &mut R) -> Isometry3 {
        let per_axis = 1.0 / 3f64.sqrt();
        let dp = normal_vector(rng, self.position_accuracy_mm * per_axis);
        let dr = small_rotation(rng, self.rotation_accuracy_deg.to_radians() * per_axis);
        Isometry3::from_parts(
            Translation3::from(world_from_tool.translation.vector + dp),
            dr * world_from_tool.rotation,
        )
    }
}
