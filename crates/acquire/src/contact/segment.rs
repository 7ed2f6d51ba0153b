//! What one contact keeps (module docs, "Rejecting the transient"): its
//! landing and lift-off, weak and oblique samples are dropped and counted, and
//! a contact left with too few samples is refused with the reason most of them
//! were dropped.

use serde::{Deserialize, Serialize};

use super::{ContactEstimate, ContactSegment, CopEstimator};
use crate::error::AcquireError;
use crate::robust::median;
use crate::wrench::{Wrench, WrenchSample};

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

impl CopEstimator {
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
        let plateau = self.detection.plateau_fraction() * median(&pressing).unwrap_or(0.0);
        let keep_from = segment.start_time + self.detection.settle_time();
        let keep_to = segment.end_time - self.detection.release_time();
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
                // Not a weak reading: the whole contact is out of range.
                Err(error @ AcquireError::ForceOutOfRange { .. }) => return Err(error),
                Err(_) => {
                    rejected.weak += 1;
                    weak_forces.push(sample.wrench.force.norm());
                }
            }
        }
        if kept.len() < self.detection.min_samples() {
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
                required: self.detection.min_samples(),
            });
        }
        let fit = self.fit_checked(&kept);
        Ok(ContactEstimate {
            segment: *segment,
            rejected,
            fit,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ContactDetection;
    use crate::contact::test_streams::{estimator, stream};
    use framereg_core::{Point3, Vector3};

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
}
