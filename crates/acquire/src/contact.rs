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

use serde::{Deserialize, Serialize};

use framereg_core::{Matrix3, Point3, Vector3};
use nalgebra::{Matrix2, Vector2};

use crate::cop::{CopSolver, PlaneFrame, PlaneJacobian, solve_in_plane};
use crate::error::{AcquireError, require_non_negative, require_positive};
use crate::mounting::SensorMounting;
use crate::noise::SensorNoise;
use crate::robust::median;
use crate::wrench::{Wrench, WrenchSample};

/// How contacts are found in a stream and which of their samples are kept.
///
/// Defaults: contact at 5 N, release at 2.5 N, settle time 0.1 s, release time
/// 0.05 s, plateau fraction 0.5, at least 5 samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactDetection {
    contact_force: f64,
    release_force: f64,
    settle_time: f64,
    release_time: f64,
    plateau_fraction: f64,
    min_samples: usize,
}

impl Default for ContactDetection {
    fn default() -> Self {
        Self {
            contact_force: 5.0,
            release_force: 2.5,
            settle_time: 0.1,
            release_time: 0.05,
            plateau_fraction: 0.5,
            min_samples: 5,
        }
    }
}

impl ContactDetection {
    /// The defaults (see the type's docs).
    ///
    /// ```
    /// use framereg_acquire::contact::ContactDetection;
    /// let detection = ContactDetection::new().with_forces(10.0, 4.0)?.with_settle_time(0.2)?;
    /// assert_eq!(detection.contact_force(), 10.0);
    /// assert_eq!(detection.release_force(), 4.0);
    /// # Ok::<(), framereg_acquire::AcquireError>(())
    /// ```
    pub fn new() -> Self {
        Self::default()
    }

    /// The pressing force that starts a contact and the one below which it
    /// ends, newtons, `0 < release <= contact`. Default: 5 N and 2.5 N.
    ///
    /// # Errors
    ///
    /// [`AcquireError::InvalidParameter`] otherwise.
    pub fn with_forces(self, contact_force: f64, release_force: f64) -> Result<Self, AcquireError> {
        require_positive("contact_force", contact_force)?;
        require_positive("release_force", release_force)?;
        if release_force > contact_force {
            return Err(AcquireError::invalid_parameter(
                "release_force",
                format!("must not exceed contact_force {contact_force}, got {release_force}"),
            ));
        }
        Ok(Self {
            contact_force,
            release_force,
            ..self
        })
    }

    /// Seconds dropped at the start of each contact (landing). Default: 0.1 s.
    ///
    /// # Errors
    ///
    /// [`AcquireError::InvalidParameter`] unless finite and `>= 0`.
    pub fn with_settle_time(self, seconds: f64) -> Result<Self, AcquireError> {
        require_non_negative("settle_time", seconds)?;
        Ok(Self {
            settle_time: seconds,
            ..self
        })
    }

    /// Seconds dropped at the end of each contact (lift-off). Default: 0.05 s.
    ///
    /// # Errors
    ///
    /// [`AcquireError::InvalidParameter`] unless finite and `>= 0`.
    pub fn with_release_time(self, seconds: f64) -> Result<Self, AcquireError> {
        require_non_negative("release_time", seconds)?;
        Ok(Self {
            release_time: seconds,
            ..self
        })
    }

    /// Samples pressing with less than this fraction of the contact's median
    /// pressing force are dropped, in `[0, 1]`. Default: 0.5.
    ///
    /// # Errors
    ///
    /// [`AcquireError::InvalidParameter`] outside `[0, 1]`.
    pub fn with_plateau_fraction(self, fraction: f64) -> Result<Self, AcquireError> {
        if !(0.0..=1.0).contains(&fraction) {
            return Err(AcquireError::invalid_parameter(
                "plateau_fraction",
                format!("must be in [0, 1], got {fraction}"),
            ));
        }
        Ok(Self {
            plateau_fraction: fraction,
            ..self
        })
    }

    /// The fewest samples a contact must keep, `>= 2`. Default: 5.
    ///
    /// # Errors
    ///
    /// [`AcquireError::InvalidParameter`] below 2.
    pub fn with_min_samples(self, min_samples: usize) -> Result<Self, AcquireError> {
        if min_samples < 2 {
            return Err(AcquireError::invalid_parameter(
                "min_samples",
                format!("must be at least 2, got {min_samples}"),
            ));
        }
        Ok(Self {
            min_samples,
            ..self
        })
    }

    /// The pressing force that starts a contact, newtons.
    pub fn contact_force(&self) -> f64 {
        self.contact_force
    }

    /// The pressing force below which a contact ends, newtons.
    pub fn release_force(&self) -> f64 {
        self.release_force
    }

    /// Seconds dropped at the start of each contact.
    pub fn settle_time(&self) -> f64 {
        self.settle_time
    }

    /// Seconds dropped at the end of each contact.
    pub fn release_time(&self) -> f64 {
        self.release_time
    }

    /// The plateau fraction.
    pub fn plateau_fraction(&self) -> f64 {
        self.plateau_fraction
    }

    /// The fewest samples a contact must keep.
    pub fn min_samples(&self) -> usize {
        self.min_samples
    }
}

/// One contact found in a stream: a run of consecutive samples pressing into
/// the plate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactSegment {
    /// 0-based index of the contact in the stream.
    pub index: usize,
    /// Index of its first sample in the stream.
    pub first: usize,
    /// Index of its last sample in the stream (inclusive).
    pub last: usize,
    /// Time of the first sample, seconds.
    pub start_time: f64,
    /// Time of the last sample, seconds.
    pub end_time: f64,
    /// The largest pressing force in the contact, newtons.
    pub peak_force: f64,
    /// Whether the stream ends before the tool lifts off.
    pub open_ended: bool,
}

impl ContactSegment {
    /// Number of samples in the contact.
    pub fn len(&self) -> usize {
        self.last + 1 - self.first
    }

    /// Always `false`: a segment has at least one sample.
    pub fn is_empty(&self) -> bool {
        false
    }
}

/// How many samples of a contact were dropped, by reason.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Rejections {
    /// In the settle or release time.
    pub transient: usize,
    /// Below the plateau fraction, below the solver's minimum force, or not
    /// pressing.
    pub weak: usize,
    /// Closer to the plate than the solver's minimum angle.
    pub oblique: usize,
}

impl Rejections {
    /// All rejected samples.
    pub fn total(&self) -> usize {
        self.transient + self.weak + self.oblique
    }
}

/// The frame a point is expressed in.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PointFrame {
    /// The force/torque sensor's frame.
    Sensor,
    /// World coordinates, through a [`SensorMounting`].
    World,
}

/// The least-squares contact point of many wrenches, with its covariance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CopFit {
    /// The contact point (length unit), in [`CopFit::frame`].
    pub point: Point3,
    /// Which frame `point` and the covariances are in.
    pub frame: PointFrame,
    /// The total covariance (length unit²): `noise + systematic`.
    pub covariance: Matrix3,
    /// The part from per-sample noise, `(Σ Wᵢ)⁻¹` (shrinks with more samples).
    pub noise_covariance: Matrix3,
    /// The part from errors common to all samples: the sensor's systematic
    /// covariance, the plate offset's uncertainty and the mounting's.
    pub systematic_covariance: Matrix3,
    /// The sample covariance of the per-sample points (length unit²), `None`
    /// for a single sample.
    pub scatter: Option<Matrix3>,
    /// `χ² / (2(N − 1))` of the per-sample points about the fit under the noise
    /// model (≈ 1 when the model is right), `None` for a single sample.
    pub reduced_chi_square: Option<f64>,
    /// Samples used.
    pub samples: usize,
    /// Mean pressing force of the samples used, newtons.
    pub mean_normal_force: f64,
    /// Median angle between force and plate of the samples used, radians.
    pub median_plate_angle: f64,
    /// Median `|M − p × F|` of the samples (a free moment such as torsional
    /// friction), newton × length unit.
    pub median_residual_moment: f64,
}

impl CopFit {
    /// The standard deviation along each axis of [`CopFit::frame`]: the square
    /// roots of the covariance's diagonal (length unit).
    pub fn std(&self) -> Vector3 {
        self.covariance.diagonal().map(|v| v.max(0.0).sqrt())
    }
}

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

    /// Finds the contacts of a stream (see the module docs).
    ///
    /// # Errors
    ///
    /// [`AcquireError::NonFinite`] and [`AcquireError::TimeNotIncreasing`] with
    /// the sample index; [`AcquireError::NoContact`] when nothing presses hard
    /// enough.
    pub fn segment(&self, samples: &[WrenchSample]) -> Result<Vec<ContactSegment>, AcquireError> {
        let normal = self.solver.plane().normal();
        let sense = self.solver.force_sense();
        let mut segments = Vec::new();
        let mut open: Option<(usize, f64)> = None; // (first index, peak force)
        let mut max_pressing = f64::NEG_INFINITY;
        for (i, sample) in samples.iter().enumerate() {
            if !sample.time.is_finite() {
                return Err(AcquireError::NonFinite {
                    what: "time".into(),
                    index: i,
                });
            }
            if !sample.wrench.is_finite() {
                return Err(AcquireError::NonFinite {
                    what: "wrench".into(),
                    index: i,
                });
            }
            if i > 0 && sample.time <= samples[i - 1].time {
                return Err(AcquireError::TimeNotIncreasing {
                    index: i,
                    previous: samples[i - 1].time,
                    time: sample.time,
                });
            }
            let pressing = sense.pressing_force(&sample.wrench.force, &normal);
            max_pressing = max_pressing.max(pressing);
            open = match open {
                None if pressing >= self.detection.contact_force => Some((i, pressing)),
                None => None,
                Some((first, peak)) if pressing < self.detection.release_force => {
                    segments.push(segment(segments.len(), first, i - 1, samples, peak, false));
                    None
                }
                Some((first, peak)) => Some((first, peak.max(pressing))),
            };
        }
        if let Some((first, peak)) = open {
            segments.push(segment(
                segments.len(),
                first,
                samples.len() - 1,
                samples,
                peak,
                true,
            ));
        }
        if segments.is_empty() {
            return Err(AcquireError::NoContact {
                samples: samples.len(),
                max_pressing_force: if samples.is_empty() {
                    0.0
                } else {
                    max_pressing
                },
                contact_force: self.detection.contact_force,
            });
        }
        Ok(segments)
    }

    /// The fitted point of one contact of `samples` (a segment from
    /// [`CopEstimator::segment`] on the same samples).
    ///
    /// # Errors
    ///
    /// [`AcquireError::InvalidParameter`] for a segment outside `samples`;
    /// when too few samples are kept, the reason most of them were dropped:
    /// [`AcquireError::ForceNearlyParallel`] (with the median angle),
    /// [`AcquireError::ForceTooSmall`], or
    /// [`AcquireError::TooFewContactSamples`].
    pub fn estimate_segment(
        &self,
        samples: &[WrenchSample],
        segment: &ContactSegment,
    ) -> Result<ContactEstimate, AcquireError> {
        if segment.first > segment.last || segment.last >= samples.len() {
            return Err(AcquireError::invalid_parameter(
                "segment",
                format!(
                    "samples {}..={} are not in a stream of {}",
                    segment.first,
                    segment.last,
                    samples.len()
                ),
            ));
        }
        let in_contact = &samples[segment.first..=segment.last];
        let normal = self.solver.plane().normal();
        let sense = self.solver.force_sense();
        let pressing: Vec<f64> = in_contact
            .iter()
            .map(|s| sense.pressing_force(&s.wrench.force, &normal))
            .collect();
        let plateau = self.detection.plateau_fraction * median(&pressing).unwrap_or(0.0);
        let keep_from = segment.start_time + self.detection.settle_time;
        let keep_to = segment.end_time - self.detection.release_time;
        let mut rejected = Rejections::default();
        let mut kept: Vec<Wrench> = Vec::with_capacity(in_contact.len());
        let mut oblique_angles = Vec::new();
        let mut weak_forces = Vec::new();
        for (sample, &force) in in_contact.iter().zip(&pressing) {
            if sample.time < keep_from || sample.time > keep_to {
                rejected.transient += 1;
                continue;
            }
            if force < plateau {
                rejected.weak += 1;
                weak_forces.push(sample.wrench.force.norm());
                continue;
            }
            match self.solver.check(&sample.wrench) {
                Ok(_) => kept.push(sample.wrench),
                Err(AcquireError::ForceNearlyParallel { angle_deg, .. }) => {
                    rejected.oblique += 1;
                    oblique_angles.push(angle_deg);
                }
                Err(_) => {
                    rejected.weak += 1;
                    weak_forces.push(sample.wrench.force.norm());
                }
            }
        }
        if kept.len() < self.detection.min_samples {
            let dropped_for_quality = rejected.oblique + rejected.weak;
            if rejected.oblique > 0 && rejected.oblique * 2 >= dropped_for_quality {
                return Err(AcquireError::ForceNearlyParallel {
                    angle_deg: median(&oblique_angles).unwrap_or(0.0),
                    min_angle_deg: self.solver.min_plate_angle_deg(),
                });
            }
            if rejected.weak > 0 && rejected.weak * 2 > in_contact.len() - rejected.transient {
                let force = median(&weak_forces).unwrap_or(0.0);
                if force < self.solver.min_force() {
                    return Err(AcquireError::ForceTooSmall {
                        force,
                        min_force: self.solver.min_force(),
                    });
                }
            }
            return Err(AcquireError::TooFewContactSamples {
                contact: segment.index,
                start_time: segment.start_time,
                end_time: segment.end_time,
                samples: segment.len(),
                kept: kept.len(),
                required: self.detection.min_samples,
            });
        }
        let fit = self.fit_checked(&kept);
        Ok(ContactEstimate {
            segment: *segment,
            rejected,
            fit,
        })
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

    /// The least-squares point of wrenches known to come from one contact (no
    /// detection, no transient rejection).
    ///
    /// # Errors
    ///
    /// [`AcquireError::TooFewReadings`] for no wrenches; the first failure of
    /// [`CopSolver::check`] otherwise.
    ///
    /// ```
    /// use framereg_acquire::contact::CopEstimator;
    /// use framereg_acquire::cop::CopSolver;
    /// use framereg_acquire::noise::SensorNoise;
    /// use framereg_acquire::plane::ContactPlane;
    /// use framereg_acquire::wrench::Wrench;
    ///
    /// let solver = CopSolver::new(ContactPlane::horizontal(10.0)?);
    /// let estimator = CopEstimator::new(solver, SensorNoise::new(0.05, 2.0)?);
    /// let wrenches = [
    ///     Wrench::from_components([0.0, 0.0, -20.0, 800.0, 600.0, 0.0]),
    ///     Wrench::from_components([0.0, 0.0, -40.0, 1600.0, 1200.0, 0.0]),
    /// ];
    /// let fit = estimator.fit(&wrenches)?;
    /// assert!((fit.point.x - 30.0).abs() < 1e-12 && (fit.point.y + 40.0).abs() < 1e-12);
    /// assert_eq!(fit.samples, 2);
    /// # Ok::<(), framereg_acquire::AcquireError>(())
    /// ```
    pub fn fit(&self, wrenches: &[Wrench]) -> Result<CopFit, AcquireError> {
        if wrenches.is_empty() {
            return Err(AcquireError::TooFewReadings {
                required: 1,
                got: 0,
            });
        }
        for wrench in wrenches {
            self.solver.check(wrench)?;
        }
        Ok(self.fit_checked(wrenches))
    }

    /// The fit itself, on wrenches that passed [`CopSolver::check`]. Runs in
    /// the plate's axes, where the plane is `z' = d`.
    fn fit_checked(&self, wrenches: &[Wrench]) -> CopFit {
        let plane = self.solver.plane();
        let method = self.solver.method();
        let frame = PlaneFrame::of(plane);
        let d = frame.d;
        let sigma = frame.covariance_to_plane(self.noise.per_sample());
        let rotated: Vec<([f64; 3], [f64; 3])> =
            wrenches.iter().map(|w| frame.wrench_to_plane(w)).collect();
        let per_sample: Vec<(Vector2<f64>, PlaneJacobian)> = rotated
            .iter()
            .map(|(f, m)| {
                let (u, v, j) = solve_in_plane(method, d, f, m);
                (Vector2::new(u, v), j)
            })
            .collect();
        let points: Vec<Vector2<f64>> = per_sample.iter().map(|(uv, _)| *uv).collect();

        // Pass 1 linearises at each sample's own point, pass 2 at the fit
        // (the wrench of the sample's force applied at the fitted point).
        let mut weights: Vec<Matrix2<f64>> = per_sample
            .iter()
            .map(|(_, j)| invert_2x2(&sandwich(j, &sigma)))
            .collect();
        let mut uv = weighted_mean(&points, &weights);
        let jacobians: Vec<PlaneJacobian> = rotated
            .iter()
            .map(|(f, _)| {
                let p = [uv.x, uv.y, d];
                let m = [
                    p[1] * f[2] - p[2] * f[1],
                    p[2] * f[0] - p[0] * f[2],
                    p[0] * f[1] - p[1] * f[0],
                ];
                solve_in_plane(method, d, f, &m).2
            })
            .collect();
        weights = jacobians
            .iter()
            .map(|j| invert_2x2(&sandwich(j, &sigma)))
            .collect();
        uv = weighted_mean(&points, &weights);

        let information: Matrix2<f64> = weights.iter().sum();
        let noise_2d = invert_2x2(&information);
        // Common errors: the weighted mean Jacobian for the sensor's systematic
        // error, the weighted mean of F/(n·F) for the plate offset.
        let mut weighted_j = [[0.0; 6]; 2];
        let mut weighted_s = Vector2::zeros();
        for ((w, j), (f, _)) in weights.iter().zip(&jacobians).zip(&rotated) {
            for c in 0..6 {
                let column = w * Vector2::new(j[0][c], j[1][c]);
                weighted_j[0][c] += column.x;
                weighted_j[1][c] += column.y;
            }
            weighted_s += w * Vector2::new(f[0] / f[2], f[1] / f[2]);
        }
        let mut mean_j = [[0.0; 6]; 2];
        for c in 0..6 {
            let column = noise_2d * Vector2::new(weighted_j[0][c], weighted_j[1][c]);
            mean_j[0][c] = column.x;
            mean_j[1][c] = column.y;
        }
        let systematic_2d = sandwich(&mean_j, &frame.covariance_to_plane(self.noise.systematic()));
        let slide = noise_2d * weighted_s;
        let offset_direction = frame.r * Vector3::new(slide.x, slide.y, 1.0);
        let offset_var = plane.offset_std() * plane.offset_std();

        let basis = frame.r.fixed_view::<3, 2>(0, 0).into_owned();
        let to_sensor = |c: &Matrix2<f64>| -> Matrix3 { basis * c * basis.transpose() };
        let point = frame.point_from_plane(uv.x, uv.y);
        let noise_covariance = to_sensor(&noise_2d);
        let systematic_covariance = to_sensor(&systematic_2d)
            + offset_direction * offset_direction.transpose() * offset_var;

        let n = wrenches.len();
        let (scatter, reduced_chi_square) = if n >= 2 {
            let mean = points.iter().sum::<Vector2<f64>>() / n as f64;
            let mut s = Matrix2::zeros();
            let mut chi2 = 0.0;
            for (u, w) in points.iter().zip(&weights) {
                let d = u - mean;
                s += d * d.transpose();
                let r = u - uv;
                chi2 += r.dot(&(w * r));
            }
            (
                Some(to_sensor(&(s / (n - 1) as f64))),
                Some(chi2 / (2.0 * (n - 1) as f64)),
            )
        } else {
            (None, None)
        };

        let sense = self.solver.force_sense();
        let normal = Vector3::z();
        let p = [uv.x, uv.y, d];
        let mut forces = Vec::with_capacity(n);
        let mut angles = Vec::with_capacity(n);
        let mut residuals = Vec::with_capacity(n);
        for (f, m) in &rotated {
            let force = Vector3::new(f[0], f[1], f[2]);
            let pressing = sense.pressing_force(&force, &normal);
            forces.push(pressing);
            angles.push((pressing / force.norm()).clamp(0.0, 1.0).asin());
            let residual = Vector3::new(
                m[0] - (p[1] * f[2] - p[2] * f[1]),
                m[1] - (p[2] * f[0] - p[0] * f[2]),
                m[2] - (p[0] * f[1] - p[1] * f[0]),
            );
            residuals.push(residual.norm());
        }
        let mut fit = CopFit {
            point,
            frame: PointFrame::Sensor,
            covariance: noise_covariance + systematic_covariance,
            noise_covariance,
            systematic_covariance,
            scatter,
            reduced_chi_square,
            samples: n,
            mean_normal_force: forces.iter().sum::<f64>() / n as f64,
            median_plate_angle: median(&angles).unwrap_or(0.0),
            median_residual_moment: median(&residuals).unwrap_or(0.0),
        };
        if let Some(mounting) = &self.mounting {
            fit = to_world(&fit, mounting);
        }
        fit
    }
}

fn segment(
    index: usize,
    first: usize,
    last: usize,
    samples: &[WrenchSample],
    peak_force: f64,
    open_ended: bool,
) -> ContactSegment {
    ContactSegment {
        index,
        first,
        last,
        start_time: samples[first].time,
        end_time: samples[last].time,
        peak_force,
        open_ended,
    }
}

fn weighted_mean(points: &[Vector2<f64>], weights: &[Matrix2<f64>]) -> Vector2<f64> {
    let mut information = Matrix2::zeros();
    let mut sum = Vector2::zeros();
    for (u, w) in points.iter().zip(weights) {
        information += w;
        sum += w * u;
    }
    invert_2x2(&information) * sum
}

/// `J Σ Jᵀ` for a 2×6 `J` and a 6×6 `Σ`.
fn sandwich(j: &PlaneJacobian, sigma: &[[f64; 6]; 6]) -> Matrix2<f64> {
    let mut js = [[0.0; 6]; 2];
    for r in 0..2 {
        for c in 0..6 {
            js[r][c] = (0..6).map(|k| j[r][k] * sigma[k][c]).sum();
        }
    }
    let entry = |a: usize, b: usize| (0..6).map(|k| js[a][k] * j[b][k]).sum::<f64>();
    let off = 0.5 * (entry(0, 1) + entry(1, 0));
    Matrix2::new(entry(0, 0), off, off, entry(1, 1))
}

/// The inverse of a symmetric positive definite 2×2 matrix (every `J Σ Jᵀ` here
/// is one: `Σ` is positive definite and `J` has rank 2, its moment block being
/// `±1/F'z` on two distinct rows).
fn invert_2x2(m: &Matrix2<f64>) -> Matrix2<f64> {
    let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
    Matrix2::new(m[(1, 1)], -m[(0, 1)], -m[(1, 0)], m[(0, 0)]) / det
}

fn to_world(fit: &CopFit, mounting: &SensorMounting) -> CopFit {
    let r = mounting.world_from_sensor().rotation.to_rotation_matrix();
    let rotate = |c: &Matrix3| r.matrix() * c * r.matrix().transpose();
    let extra = mounting.mounting_covariance_at(&fit.point);
    let systematic_covariance = rotate(&fit.systematic_covariance) + extra;
    let noise_covariance = rotate(&fit.noise_covariance);
    CopFit {
        point: mounting.point_to_world(&fit.point),
        frame: PointFrame::World,
        covariance: noise_covariance + systematic_covariance,
        noise_covariance,
        systematic_covariance,
        scatter: fit.scatter.as_ref().map(rotate),
        ..*fit
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plane::ContactPlane;
    use framereg_core::Isometry3;

    fn estimator() -> CopEstimator {
        CopEstimator::new(
            CopSolver::new(ContactPlane::horizontal(10.0).unwrap()),
            SensorNoise::new(0.05, 2.0).unwrap(),
        )
    }

    /// A stream at `rate` Hz with presses `(start, end, force, point)`.
    fn stream(rate: f64, duration: f64, presses: &[(f64, f64, f64, Point3)]) -> Vec<WrenchSample> {
        let n = (duration * rate).round() as usize;
        (0..n)
            .map(|i| {
                let t = i as f64 / rate;
                let press = presses.iter().find(|(a, b, _, _)| (*a..*b).contains(&t));
                let wrench = match press {
                    Some((_, _, f, p)) => Wrench::from_point_force(p, Vector3::new(0.0, 0.0, -f)),
                    None => Wrench::from_components([0.01, 0.0, -0.2, 0.0, 0.0, 0.0]),
                };
                WrenchSample::new(t, wrench)
            })
            .collect()
    }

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

    #[test]
    fn hysteresis_keeps_a_noisy_contact_whole() {
        let p = Point3::new(1.0, 2.0, 10.0);
        let samples: Vec<WrenchSample> = (0..400)
            .map(|i| {
                let t = i as f64 * 0.005;
                // Hovers around 5 N with ±1 N wiggle between 0.5 s and 1.5 s.
                let f = if (0.5..1.5).contains(&t) {
                    5.0 + if i % 2 == 0 { 1.0 } else { -1.0 }
                } else {
                    0.0
                };
                WrenchSample::new(t, Wrench::from_point_force(&p, Vector3::new(0.0, 0.0, -f)))
            })
            .collect();
        let segments = estimator().segment(&samples).unwrap();
        assert_eq!(segments.len(), 1);
    }

    #[test]
    fn stream_errors() {
        let e = estimator();
        assert!(matches!(
            e.segment(&[]),
            Err(AcquireError::NoContact { samples: 0, .. })
        ));
        let quiet = stream(100.0, 1.0, &[]);
        match e.segment(&quiet) {
            Err(AcquireError::NoContact {
                samples,
                max_pressing_force,
                contact_force,
            }) => {
                assert_eq!(samples, 100);
                assert!((max_pressing_force - 0.2).abs() < 1e-12);
                assert_eq!(contact_force, 5.0);
            }
            other => panic!("{other:?}"),
        }
        let mut bad = stream(100.0, 1.0, &[]);
        bad[3].time = bad[2].time;
        assert!(matches!(
            e.segment(&bad),
            Err(AcquireError::TimeNotIncreasing { index: 3, .. })
        ));
        let mut bad = stream(100.0, 1.0, &[]);
        bad[5].wrench.moment.x = f64::NAN;
        assert!(matches!(
            e.segment(&bad),
            Err(AcquireError::NonFinite { index: 5, .. })
        ));
    }

    #[test]
    fn short_and_oblique_contacts_are_refused_with_reasons() {
        let p = Point3::new(0.0, 0.0, 10.0);
        // A 0.12 s tap: all of it is transient.
        let tap = stream(500.0, 1.0, &[(0.3, 0.42, 20.0, p)]);
        let out = estimator().estimate_all(&tap).unwrap();
        assert!(matches!(
            out[0].result,
            Err(AcquireError::TooFewContactSamples {
                contact: 0,
                kept: 0,
                ..
            })
        ));
        // A press 20° from the plate.
        let oblique: Vec<WrenchSample> = (0..500)
            .map(|i| {
                let t = i as f64 * 0.002;
                let f = if (0.2..0.8).contains(&t) {
                    Vector3::new(
                        20.0 * 20f64.to_radians().cos(),
                        0.0,
                        -20.0 * 20f64.to_radians().sin(),
                    )
                } else {
                    Vector3::zeros()
                };
                WrenchSample::new(t, Wrench::from_point_force(&p, f))
            })
            .collect();
        let out = estimator().estimate_all(&oblique).unwrap();
        match &out[0].result {
            Err(AcquireError::ForceNearlyParallel { angle_deg, .. }) => {
                assert!((angle_deg - 20.0).abs() < 1e-9)
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn transient_and_weak_samples_are_dropped() {
        let p = Point3::new(12.0, -7.0, 10.0);
        let slip = Point3::new(40.0, 40.0, 10.0);
        // Landing ramp from 5 N to 20 N over 0.05 s at a slipping point, then steady.
        let samples: Vec<WrenchSample> = (0..1000)
            .map(|i| {
                let t = i as f64 * 1e-3;
                let (f, at) = if (0.2..0.25).contains(&t) {
                    (5.0 + 300.0 * (t - 0.2), slip)
                } else if (0.25..0.8).contains(&t) {
                    (20.0, p)
                } else {
                    (0.0, p)
                };
                WrenchSample::new(t, Wrench::from_point_force(&at, Vector3::new(0.0, 0.0, -f)))
            })
            .collect();
        let e = estimator().with_detection(ContactDetection::new().with_settle_time(0.02).unwrap());
        let out = e.estimate_all(&samples).unwrap();
        let est = out[0].result.as_ref().unwrap();
        // The first 20 ms are transient; the ramp below 10 N (half the median 20 N) is weak;
        // the rest of the ramp (10 N to 20 N, 33 samples) is kept and biases the point slightly.
        assert_eq!(est.rejected.transient, 20 + 50);
        assert_eq!(est.rejected.weak, 0);
        assert!(est.fit.samples > 400);
        let strict = estimator().with_detection(
            ContactDetection::new()
                .with_settle_time(0.02)
                .unwrap()
                .with_plateau_fraction(0.99)
                .unwrap(),
        );
        let est = strict.estimate_all(&samples).unwrap()[0]
            .result
            .clone()
            .unwrap();
        assert_eq!(est.rejected.weak, 30);
        assert!((est.fit.point - p).norm() < 1e-9);
    }

    #[test]
    fn mounting_rotates_point_and_covariance() {
        let p = Point3::new(30.0, -40.0, 10.0);
        let samples = stream(500.0, 1.0, &[(0.2, 0.9, 20.0, p)]);
        let world_from_sensor = Isometry3::new(
            Vector3::new(500.0, 200.0, 0.0),
            Vector3::z() * std::f64::consts::FRAC_PI_2,
        );
        let e = estimator().with_mounting(SensorMounting::new(world_from_sensor));
        let in_sensor = estimator().estimate_all(&samples).unwrap()[0]
            .result
            .clone()
            .unwrap()
            .fit;
        let in_world = e.estimate_all(&samples).unwrap()[0]
            .result
            .clone()
            .unwrap()
            .fit;
        assert_eq!(in_world.frame, PointFrame::World);
        assert!((in_world.point - world_from_sensor * p).norm() < 1e-9);
        // 90° about z swaps the x and y variances.
        assert!((in_world.covariance[(0, 0)] - in_sensor.covariance[(1, 1)]).abs() < 1e-15);
        assert!((in_world.covariance[(1, 1)] - in_sensor.covariance[(0, 0)]).abs() < 1e-15);
    }

    #[test]
    fn fit_refuses_bad_wrenches() {
        let e = estimator();
        assert!(matches!(
            e.fit(&[]),
            Err(AcquireError::TooFewReadings { .. })
        ));
        let weak = Wrench::from_components([0.0, 0.0, -0.1, 0.0, 0.0, 0.0]);
        assert!(matches!(
            e.fit(&[weak]),
            Err(AcquireError::ForceTooSmall { .. })
        ));
        let one = e
            .fit(&[Wrench::from_components([
                0.0, 0.0, -20.0, 800.0, 600.0, 0.0,
            ])])
            .unwrap();
        assert!(one.scatter.is_none() && one.reduced_chi_square.is_none());
        // A single sample: the covariance is the single-wrench one.
        let cop = e
            .solver()
            .solve(&Wrench::from_components([
                0.0, 0.0, -20.0, 800.0, 600.0, 0.0,
            ]))
            .unwrap();
        assert!((one.covariance - cop.covariance(e.noise(), 0.0)).amax() < 1e-12);
    }

    #[test]
    fn bad_segments_are_refused() {
        let samples = stream(100.0, 1.0, &[]);
        let seg = ContactSegment {
            index: 0,
            first: 50,
            last: 200,
            start_time: 0.5,
            end_time: 2.0,
            peak_force: 1.0,
            open_ended: false,
        };
        assert!(matches!(
            estimator().estimate_segment(&samples, &seg),
            Err(AcquireError::InvalidParameter { .. })
        ));
    }

    #[test]
    fn detection_parameters_are_checked() {
        let d = ContactDetection::new();
        assert!(d.with_forces(5.0, 6.0).is_err());
        assert!(d.with_forces(0.0, 0.0).is_err());
        assert!(d.with_settle_time(-0.1).is_err());
        assert!(d.with_release_time(f64::NAN).is_err());
        assert!(d.with_plateau_fraction(1.5).is_err());
        assert!(d.with_min_samples(1).is_err());
        assert_eq!(d.with_min_samples(2).unwrap().min_samples(), 2);
    }
}
