//! Contacts in a wrench stream: finding them, rejecting the transient, fitting
//! the point by least squares over the samples, and propagating the sensor
//! noise into its covariance.
//!
//! ## Finding contacts
//! A sensor streams at hundreds of hertz to kilohertz; one press of the tool is
//! hundreds of samples. A contact starts at the first sample whose pressing
//! force (the force into the plate, [`ForceSense`](crate::cop::ForceSense))
//! reaches [`ContactDetection::contact_force`] and ends before the first sample
//! below [`ContactDetection::release_force`] (hysteresis, so that noise near the
//! threshold does not split a contact). Lift-off separates contacts; one log may
//! hold many.
//!
//! ## Rejecting the transient
//! While the tool lands and lifts off the force ramps and the tip may slide.
//! Of each contact's samples, [`CopEstimator`] keeps those
//! - at least [`ContactDetection::settle_time`] after the contact starts and at
//!   least [`ContactDetection::release_time`] before it ends,
//! - pressing with at least [`ContactDetection::plateau_fraction`] of the
//!   contact's median pressing force,
//! - that pass [`CopSolver::check`] (strong enough, not too oblique).
//!
//! ## Least squares over the samples
//! Each kept sample `i` gives a point `uᵢ` in the plane's coordinates (two
//! numbers along [`ContactPlane::basis`](crate::plane::ContactPlane::basis)) by
//! Eqs 14–15 or the line of action, with covariance `Cᵢ = Jᵢ Σ Jᵢᵀ` from the
//! per-sample sensor noise `Σ` and the Jacobian `Jᵢ = ∂uᵢ/∂[M, F]`. The fit is
//! the generalised least-squares mean
//!
//! ```text
//! û = (Σᵢ Wᵢ)⁻¹ Σᵢ Wᵢ uᵢ,    Wᵢ = Cᵢ⁻¹,    Cov_noise(û) = (Σᵢ Wᵢ)⁻¹
//! ```
//!
//! computed twice: the second pass evaluates each `Jᵢ` at the fitted point
//! (the wrench `(Fᵢ, p̂ × Fᵢ)`) instead of the sample's own noisy point.
//! For Eqs 14–15 on a plate `z = d` with a square press this is the
//! force-weighted mean `px = Σ Fzᵢ(d·Fxᵢ − Myᵢ) / Σ Fzᵢ²` when the moment noise
//! dominates.
//!
//! Errors common to all samples do not average out and are added in full:
//! the sensor's systematic covariance `Σs` through the weighted mean Jacobian
//! `J̄ = (Σ Wᵢ)⁻¹ Σ Wᵢ Jᵢ`, giving `J̄ Σs J̄ᵀ`, and the plate offset's `σd²` along
//! the weighted mean of `Fᵢ/(n·Fᵢ)`.
//!
//! The fit also reports the scatter of the per-sample points and the reduced
//! chi-square `χ²/(2(N − 1))` of the residuals under the noise model. Near 1
//! the model fits; well above 1 the noise is underestimated, the tip slid, or
//! the samples are correlated (a sensor's internal filter makes neighbouring
//! samples correlated, and then `(Σ Wᵢ)⁻¹` is too optimistic: give the noise of
//! the filtered signal and decimate to its bandwidth).
//!
//! ## Frames
//! Points and covariances are in the sensor frame unless a
//! [`SensorMounting`] is set; then they are in world coordinates (covariance
//! `R C Rᵀ`, plus the mounting's own uncertainty).
//!
//! ## Where the code is
//! The finding of contacts is in `detect.rs`, the choice of each contact's
//! samples in `segment.rs`, and the least squares and its covariance in
//! `fit.rs`; this file holds the estimator that ties them together.

mod detect;
mod fit;
mod segment;
#[cfg(test)]
mod test_streams;

pub use detect::{ContactDetection, ContactSegment};
pub use fit::{CopFit, PointFrame};
pub use segment::Rejections;

use serde::{Deserialize, Serialize};

use crate::cop::CopSolver;
use crate::error::AcquireError;
use crate::mounting::SensorMounting;
use crate::noise::SensorNoise;
use crate::wrench::WrenchSample;

/// A contact of a stream and its fitted point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactEstimate {
    /// The contact.
    pub segment: ContactSegment,
    /// Samples dropped, by reason.
    pub rejected: Rejections,
    /// The fit over the samples kept.
    pub fit: CopFit,
}

/// One contact of a stream with its estimate, or why it has none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactOutcome {
    /// The contact.
    pub segment: ContactSegment,
    /// Its estimate or the reason it has none.
    pub result: Result<ContactEstimate, AcquireError>,
}

/// Contact points from wrench streams: [`CopSolver`] for each sample,
/// [`ContactDetection`] to find and clean the contacts, [`SensorNoise`] for the
/// covariance and an optional [`SensorMounting`] for world coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CopEstimator {
    solver: CopSolver,
    noise: SensorNoise,
    detection: ContactDetection,
    mounting: Option<SensorMounting>,
}

impl CopEstimator {
    /// An estimator with the default [`ContactDetection`] and points in the
    /// sensor frame.
    ///
    /// ```
    /// use framereg_acquire::contact::CopEstimator;
    /// use framereg_acquire::cop::CopSolver;
    /// use framereg_acquire::noise::SensorNoise;
    /// use framereg_acquire::plane::ContactPlane;
    /// use framereg_acquire::wrench::{Wrench, WrenchSample};
    /// use framereg_core::{Point3, Vector3};
    ///
    /// let solver = CopSolver::new(ContactPlane::horizontal(10.0)?);
    /// let estimator = CopEstimator::new(solver, SensorNoise::new(0.05, 2.0)?);
    /// // One second at 1 kHz: 0.2 s free, 0.6 s pressing 20 N at (30, -40), 0.2 s free.
    /// let p = Point3::new(30.0, -40.0, 10.0);
    /// let samples: Vec<WrenchSample> = (0..1000)
    ///     .map(|i| {
    ///         let t = i as f64 * 1e-3;
    ///         let f = if (0.2..0.8).contains(&t) { 20.0 } else { 0.0 };
    ///         WrenchSample::new(t, Wrench::from_point_force(&p, Vector3::new(0.0, 0.0, -f)))
    ///     })
    ///     .collect();
    /// let outcomes = estimator.estimate_all(&samples)?;
    /// assert_eq!(outcomes.len(), 1);
    /// let estimate = outcomes[0].result.as_ref().unwrap();
    /// assert!((estimate.fit.point - p).norm() < 1e-9);
    /// // About 450 samples kept: 0.6 s less 0.1 s settling and 0.05 s release.
    /// let n = estimate.fit.samples;
    /// assert!((449..=451).contains(&n));
    /// // One sample's σx is sqrt(σMy² + d²σFx² + px²σFz²) / Fz (Eqs 14–15
    /// // differentiated); n of them average down by √n.
    /// let (s_m, s_f, d, px, fz): (f64, f64, f64, f64, f64) = (2.0, 0.05, 10.0, 30.0, 20.0);
    /// let one = (s_m.powi(2) + (d * s_f).powi(2) + (px * s_f).powi(2)).sqrt() / fz;
    /// assert!((estimate.fit.std().x - one / (n as f64).sqrt()).abs() < 1e-12);
    /// # Ok::<(), framereg_acquire::AcquireError>(())
    /// ```
    pub fn new(solver: CopSolver, noise: SensorNoise) -> Self {
        Self {
            solver,
            noise,
            detection: ContactDetection::default(),
            mounting: None,
        }
    }

    /// The same estimator with other detection settings.
    #[must_use]
    pub fn with_detection(self, detection: ContactDetection) -> Self {
        Self { detection, ..self }
    }

    /// The same estimator with points in world coordinates through `mounting`.
    #[must_use]
    pub fn with_mounting(self, mounting: SensorMounting) -> Self {
        Self {
            mounting: Some(mounting),
            ..self
        }
    }

    /// The single-wrench solver.
    pub fn solver(&self) -> &CopSolver {
        &self.solver
    }

    /// The noise model.
    pub fn noise(&self) -> &SensorNoise {
        &self.noise
    }

    /// The detection settings.
    pub fn detection(&self) -> &ContactDetection {
        &self.detection
    }

    /// The mounting, if points come out in world coordinates.
    pub fn mounting(&self) -> Option<&SensorMounting> {
        self.mounting.as_ref()
    }

    /// Finds every contact of a stream and fits each one. A contact that cannot
    /// be fitted has its reason in [`ContactOutcome::result`]; the others are
    /// still fitted.
    ///
    /// # Errors
    ///
    /// As [`CopEstimator::segment`].
    pub fn estimate_all(
        &self,
        samples: &[WrenchSample],
    ) -> Result<Vec<ContactOutcome>, AcquireError> {
        let segments = self.segment(samples)?;
        Ok(segments
            .into_iter()
            .map(|segment| ContactOutcome {
                segment,
                result: self.estimate_segment(samples, &segment),
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::test_streams::{estimator, stream};
    use framereg_core::Point3;

    #[test]
    fn several_contacts_in_one_stream() {
        let a = Point3::new(30.0, -40.0, 10.0);
        let b = Point3::new(-60.0, 25.0, 10.0);
        let c = Point3::new(5.0, 80.0, 10.0);
        let samples = stream(
            500.0,
            4.0,
            &[
                (0.5, 1.2, 20.0, a),
                (1.8, 2.5, 30.0, b),
                (3.0, 4.0, 25.0, c),
            ],
        );
        let out = estimator().estimate_all(&samples).unwrap();
        assert_eq!(out.len(), 3);
        for (outcome, p) in out.iter().zip([a, b, c]) {
            let e = outcome.result.as_ref().unwrap();
            assert!((e.fit.point - p).norm() < 1e-9);
        }
        assert!(!out[0].segment.open_ended);
        assert!(out[2].segment.open_ended);
        assert_eq!(out[1].segment.index, 1);
        assert!((out[1].segment.start_time - 1.8).abs() < 1e-9);
        assert_eq!(out[1].segment.peak_force, 30.0);
    }
}
