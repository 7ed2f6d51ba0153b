//! The controller's pose stream: latency and stale samples.
//!
//! A reader of the stream gets the newest sample the controller has sent,
//! which is older than "now" by
//!
//! ```text
//! age = latency + u / rate + s / rate,   u ~ U[0, 1),  s ~ Bernoulli(p_stale)
//! ```
//!
//! the network and processing latency, the wait for the next sample at the
//! stream's rate (UR RTDE: 500 Hz e-Series, 125 Hz CB3; KUKA FRI up to 1 kHz),
//! and with probability `p_stale` one whole period more (a dropped or repeated
//! packet). The mean age is `latency + (0.5 + p_stale) / rate`. At a static
//! seat the age does not matter; a tool moving at `v` is reported `v · age`
//! behind (100 mm/s × 2 ms = 0.2 mm, workcell note §3).

use serde::{Deserialize, Serialize};

use framereg_core::{Point3, Vector3};
use rand::Rng;

use crate::error::{SimError, require_non_negative, require_positive};

/// The stream's timing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PoseStream {
    /// Fixed latency, seconds.
    pub latency_s: f64,
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// Probability that a read gets a sample one period staler, in `[0, 1]`.
    pub stale_probability: f64,
}

impl PoseStream {
    /// A stream model, checked (latency `>= 0`, rate `> 0`, probability in
    /// `[0, 1]`).
    ///
    /// ```
    /// use framereg_sim::acquisition::stream::PoseStream;
    /// let rtde = PoseStream::new(0.002, 500.0, 0.05)?;
    /// assert!((rtde.mean_age_s() - (0.002 + 0.55 / 500.0)).abs() < 1e-15);
    /// assert!(PoseStream::new(0.002, 500.0, 1.5).is_err());
    /// # Ok::<(), framereg_sim::SimError>(())
    /// ```
    pub fn new(latency_s: f64, rate_hz: f64, stale_probability: f64) -> Result<Self, SimError> {
        require_non_negative("latency_s", latency_s)?;
        require_positive("rate_hz", rate_hz)?;
        if !(0.0..=1.0).contains(&stale_probability) {
            return Err(SimError::InvalidParameter {
                name: "stale_probability",
                value: stale_probability,
                requirement: "must be in [0, 1]",
            });
        }
        Ok(Self {
            latency_s,
            rate_hz,
            stale_probability,
        })
    }

    /// The expected age of a read, seconds.
    pub fn mean_age_s(&self) -> f64 {
        self.latency_s + (0.5 + self.stale_probability) / self.rate_hz
    }

    /// The age of one read, seconds.
    pub fn sample_age<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        let period = 1.0 / self.rate_hz;
        let wait = rng.random::<f64>() * period;
        let stale = if rng.random::<f64>() < self.stale_probability {
            period
        } else {
            0.0
        };
        self.latency_s + wait + stale
    }

    /// What a read reports for a tool now at `position` moving at `velocity`
    /// (mm/s): the position `age` seconds ago.
    pub fn read_position<R: Rng + ?Sized>(
        &self,
        position: &Point3,
        velocity: &Vector3,
        rng: &mut R,
    ) -> Point3 {
        position - velocity * self.sample_age(rng)
    }
}
