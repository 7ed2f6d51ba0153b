//! Finding the contacts of a wrench stream (module docs, "Finding contacts"):
//! the detection settings, the contact segments, and the hysteresis that cuts
//! a stream into them.

use serde::{Deserialize, Serialize};

use super::CopEstimator;
use crate::error::{AcquireError, require_non_negative, require_positive};
use crate::wrench::WrenchSample;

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

impl CopEstimator {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::test_streams::{estimator, stream};
    use crate::wrench::Wrench;
    use framereg_core::{Point3, Vector3};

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
