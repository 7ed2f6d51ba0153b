//! Hand-guided docking into a collared seat.
//!
//! A seat is a pin/collar fit: the operator guides the tool in until it
//! stops. What is left (workcell note §3):
//!
//! - **Clearance**: the tool's axis may sit anywhere within the radial
//!   clearance `c` of the seat's axis. The offset is drawn uniform in the disc
//!   of radius `c` (uniform in area: the radius is `c·√u`, so
//!   `P(r ≤ x) = x²/c²` and the mean radius is `2c/3`).
//! - **Tilt**: the same clearance over the engagement length `L` lets the tool
//!   tilt by up to `c / L` rad, drawn uniform in `[0, c/L]` about a uniformly
//!   random axis in the seat's plane.
//! - **Seating bias**: the tool stops short of the seat's bottom (burr, dirt,
//!   a light push), by a distance uniform in `[0, b]` along the tool axis, so
//!   the mean axial error is `b/2` and never of the other sign.
//!
//! The seat's pose is the tool's pose when perfectly seated (tool z pointing
//! into the seat). [`SeatDocking::sample`] returns `seat_from_tool`; the docked
//! tool is at `world_from_seat * seat_from_tool`.

use std::f64::consts::TAU;

use serde::{Deserialize, Serialize};

use framereg_core::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;

use crate::error::{SimError, require_non_negative, require_positive};
use crate::sampling::{uniform, uniform_in_disc};

/// The docking error model (all lengths mm).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SeatDocking {
    /// Radial clearance between tool and collar, mm.
    pub radial_clearance_mm: f64,
    /// Largest distance the tool stops short of the seat bottom, mm.
    pub seating_bias_mm: f64,
    /// Length of the tool engaged in the collar, mm (sets the tilt).
    pub engagement_mm: f64,
}

impl SeatDocking {
    /// A docking model, checked (clearance and bias `>= 0`, engagement `> 0`).
    ///
    /// ```
    /// use framereg_sim::acquisition::docking::SeatDocking;
    /// let docking = SeatDocking::new(0.15, 0.1, 10.0)?;
    /// assert!((docking.max_tilt_rad() - 0.015).abs() < 1e-15);
    /// assert!(SeatDocking::new(0.15, 0.1, 0.0).is_err());
    /// # Ok::<(), framereg_sim::SimError>(())
    /// ```
    pub fn new(
        radial_clearance_mm: f64,
        seating_bias_mm: f64,
        engagement_mm: f64,
    ) -> Result<Self, SimError> {
        Ok(Self {
            radial_clearance_mm: require_non_negative("radial_clearance_mm", radial_clearance_mm)?,
            seating_bias_mm: require_non_negative("seating_bias_mm", seating_bias_mm)?,
            engagement_mm: require_positive("engagement_mm", engagement_mm)?,
        })
    }

    /// The largest tilt the clearance allows, rad: `c / L`.
    pub fn max_tilt_rad(&self) -> f64 {
        self.radial_clearance_mm / self.engagement_mm
    }

    /// One docking: the tool's pose in the seat frame.
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> Isometry3 {
        let (x, y) = uniform_in_disc(rng, self.radial_clearance_mm);
        let short = uniform(rng, 0.0, self.seating_bias_mm);
        let tilt = uniform(rng, 0.0, self.max_tilt_rad());
        let axis_angle = TAU * rng.random::<f64>();
        let axis = Vector3::new(axis_angle.cos(), axis_angle.sin(), 0.0);
        Isometry3::from_parts(
            // Short of the bottom: back along the tool axis (−z).
            Translation3::new(x, y, -short),
            UnitQuaternion::from_scaled_axis(axis * tilt),
        )
    }
}
