//! A laser spiral search that stops on the target's rim.
//!
//! A laser on the flange searches for a reflector (or a hole) of radius `R`
//! by moving along an Archimedean spiral `r = pitch · θ / 2π` from where the
//! target is believed to be, and stops at the first detection. The beam first
//! meets the target on its rim, so the stop point is off the centre by about
//! `R`, in the direction the spiral came from: a bias of up to the target
//! radius (PAPER.md, "Lasers"). Only a start inside the target gives a smaller
//! error (the start itself).
//!
//! [`SpiralSearch::search`] simulates it: the start is uniform in a disc of
//! radius `start_uncertainty` around the true centre, the spiral is walked in
//! steps of at most `step`, and the first point within `R` of the centre is the
//! answer. A pitch of `2R` or more could step over the target and is refused.

use serde::{Deserialize, Serialize};

use framereg_core::Vector3;
use rand::Rng;

use crate::error::{SimError, require_non_negative, require_positive};
use crate::sampling::uniform_in_disc;

/// The spiral search's geometry (all mm).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpiralSearch {
    /// Radius of the target, mm.
    pub target_radius_mm: f64,
    /// Distance between turns of the spiral, mm (`< 2 R`).
    pub pitch_mm: f64,
    /// Radius of the disc the start is drawn from, mm.
    pub start_uncertainty_mm: f64,
    /// Largest step along the spiral, mm.
    pub step_mm: f64,
}

impl SpiralSearch {
    /// A search, checked: radius, pitch and step `> 0`, pitch `< 2R`, step `< R`,
    /// start uncertainty `>= 0`.
    ///
    /// ```
    /// use framereg_sim::acquisition::spiral::SpiralSearch;
    /// assert!(SpiralSearch::new(3.0, 2.0, 20.0, 0.05).is_ok());
    /// assert!(SpiralSearch::new(3.0, 6.0, 20.0, 0.05).is_err());
    /// ```
    pub fn new(
        target_radius_mm: f64,
        pitch_mm: f64,
        start_uncertainty_mm: f64,
        step_mm: f64,
    ) -> Result<Self, SimError> {
        require_positive("target_radius_mm", target_radius_mm)?;
        require_positive("pitch_mm", pitch_mm)?;
        require_non_negative("start_uncertainty_mm", start_uncertainty_mm)?;
        require_positive("step_mm", step_mm)?;
        if pitch_mm >= 2.0 * target_radius_mm {
            return Err(SimError::InvalidParameter {
                name: "pitch_mm",
                value: pitch_mm,
                requirement: "must be less than twice the target radius",
            });
        }
        if step_mm >= target_radius_mm {
            return Err(SimError::InvalidParameter {
                name: "step_mm",
                value: step_mm,
                requirement: "must be less than the target radius",
            });
        }
        Ok(Self {
            target_radius_mm,
            pitch_mm,
            start_uncertainty_mm,
            step_mm,
        })
    }

    /// One search: where it stops relative to the target's centre, in the
    /// target's plane (z = 0), mm.
    pub fn search<R: Rng + ?Sized>(&self, rng: &mut R) -> Vector3 {
        let (sx, sy) = uniform_in_disc(rng, self.start_uncertainty_mm);
        let radius = self.target_radius_mm;
        let turns_per_mm = std::f64::consts::TAU / self.pitch_mm;
        let mut theta = 0.0_f64;
        loop {
            let r = theta / turns_per_mm;
            let (x, y) = (sx + r * theta.cos(), sy + r * theta.sin());
            if x.hypot(y) <= radius {
                return Vector3::new(x, y, 0.0);
            }
            // Arc length per radian is about sqrt(r² + (pitch/2π)²).
            let ds = (r * r + (1.0 / turns_per_mm).powi(2)).sqrt();
            theta += self.step_mm / ds;
        }
    }
}
