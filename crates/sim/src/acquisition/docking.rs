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
//! - **Push along the travel** ([`SeatDocking::push_bias_mm`]): the operator
//!   guides the tool from where it was (the previous seat of the case, or the
//!   robot's base for a case's first seat) and pushes it into the seat along
//!   that travel; the collar stops the tip, the probe and wrist between the
//!   tip and the encoders give under the push, and the controller reports the
//!   tip where a rigid tool would be: beyond the seat by `p` along the
//!   horizontal travel ([`SeatDocking::sample_travelling`]). The same
//!   operator visits the seats of every hand-guided case in the same order,
//!   so the bias is shared by the cases, not drawn per docking; a case whose
//!   seats are closer together turns its registration more by it.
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
    /// How far beyond the seat the controller reports the tip, along the
    /// operator's horizontal travel into it, mm (0 in files written before
    /// it existed).
    #[serde(default)]
    pub push_bias_mm: f64,
}

impl SeatDocking {
    /// A docking model without a push bias, checked (clearance and bias
    /// `>= 0`, engagement `> 0`); add one with
    /// [`with_push_bias`](Self::with_push_bias).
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
            push_bias_mm: 0.0,
        })
    }

    /// The same model with the push bias `push_bias_mm` (`>= 0`).
    ///
    /// ```
    /// use framereg_sim::acquisition::docking::SeatDocking;
    /// let docking = SeatDocking::new(0.15, 0.1, 10.0)?.with_push_bias(0.4)?;
    /// assert_eq!(docking.push_bias_mm, 0.4);
    /// assert!(SeatDocking::new(0.15, 0.1, 10.0)?.with_push_bias(-0.1).is_err());
    /// # Ok::<(), framereg_sim::SimError>(())
    /// ```
    ///
    /// # Errors
    /// A negative or non-finite bias.
    pub fn with_push_bias(self, push_bias_mm: f64) -> Result<Self, SimError> {
        Ok(Self {
            push_bias_mm: require_non_negative("push_bias_mm", push_bias_mm)?,
            ..self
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

    /// One docking after travelling `travel_in_seat` (seat frame) into the
    /// seat: [`sample`](Self::sample) (the same draws) with the reported tip
    /// moved [`push_bias_mm`](Self::push_bias_mm) along the travel's part in
    /// the seat's plane. A travel along the seat's axis alone adds nothing.
    pub fn sample_travelling<R: Rng + ?Sized>(
        &self,
        travel_in_seat: &Vector3,
        rng: &mut R,
    ) -> Isometry3 {
        let mut seat_from_tool = self.sample(rng);
        let in_plane = Vector3::new(travel_in_seat.x, travel_in_seat.y, 0.0);
        let length = in_plane.norm();
        if length > 1e-9 {
            seat_from_tool.translation.vector += in_plane * (self.push_bias_mm / length);
        }
        seat_from_tool
    }
}
