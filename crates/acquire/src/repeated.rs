//! Several readings of one physical point (a hand-guided docking repeated, a
//! pendant read twice): a robust mean, the readings it rejected, the spread,
//! and the covariance that goes with the pair.
//!
//! ## Rejection: median and MAD (Iglewicz & Hoaglin 1993)
//! Per axis `j`, with the median `x̃ⱼ` and the median absolute deviation
//! `MADⱼ = median |xᵢⱼ − x̃ⱼ|`, the robust scale is `sⱼ = max(1.4826·MADⱼ, r)`
//! (`1.4826 = 1/Φ⁻¹(3/4)` makes it the standard deviation for normal data; `r`
//! is the instrument's resolution, default 0) and the modified z-score is
//! `zᵢⱼ = |xᵢⱼ − x̃ⱼ| / sⱼ`. A reading whose largest score exceeds the threshold
//! (default 3.5, Iglewicz & Hoaglin's recommendation) is rejected. With fewer
//! than three readings nothing can be rejected (two readings are always equally
//! far from their median).
//!
//! With readings quantised to a display step `q` (a pendant shows 0.01 mm), set
//! the resolution to `q`, otherwise readings identical but for one step have
//! `MAD = 0` and the one that differs is rejected.
//!
//! Worked example: readings 100.00, 100.02, 99.99, 100.01 and 103.50 mm (a
//! typo) have median 100.01, deviations 0.01, 0.01, 0.02, 0 and 3.49, MAD 0.01,
//! scale 0.014826; the typo scores 3.49/0.014826 = 235 and is rejected, the
//! others score at most 1.35.
//!
//! ## The covariance of the mean
//! Of the `n` readings kept, the mean is reported with covariance `C/n`, where
//! `C` is the covariance of one reading: the instrument's, when given
//! ([`RobustMean::with_reading_covariance`]), otherwise the sample covariance of
//! the readings (which needs two). The sample covariance is always reported as
//! well, so the two can be compared. With few readings the sample covariance is
//! itself very uncertain (with three readings a standard deviation is known to
//! within a factor of about two); give the instrument's when you know it.

use serde::{Deserialize, Serialize};

use framereg_core::{Matrix3, Point3, PointPair, Vector3};

use crate::error::{AcquireError, require_non_negative, require_positive};
use crate::measured::MeasuredPair;
use crate::robust::{MAD_TO_STD, mad, median};

/// A reading the robust mean left out.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RejectedReading {
    /// 0-based index of the reading.
    pub index: usize,
    /// The reading.
    pub point: Point3,
    /// Its largest modified z-score over the three axes (`inf` when the scale
    /// of that axis is zero).
    pub score: f64,
    /// The axis of that score: 0 = x, 1 = y, 2 = z.
    pub axis: usize,
}

/// Where a covariance of the mean came from.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CovarianceSource {
    /// The instrument's covariance per reading, given by the caller.
    Instrument,
    /// The sample covariance of the readings kept.
    Sample,
}

/// The robust mean of repeated readings of one point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RepeatedReading {
    /// The mean of the readings kept.
    pub mean: Point3,
    /// The per-axis median of all readings.
    pub median: Point3,
    /// Indices of the readings kept, ascending.
    pub kept: Vec<usize>,
    /// The readings rejected, by ascending index.
    pub rejected: Vec<RejectedReading>,
    /// The robust scale per axis, `max(1.4826·MAD, resolution)` (length unit).
    pub robust_scale: Vector3,
    /// The sample standard deviation per axis of the readings kept (zero for
    /// one reading).
    pub spread: Vector3,
    /// The largest distance of a kept reading from the mean (length unit).
    pub max_deviation: f64,
    /// The sample covariance of one reading, from the readings kept (`None`
    /// for one reading).
    pub sample_covariance: Option<Matrix3>,
    /// The covariance of the mean, `C/n` (`None` for one reading without an
    /// instrument covariance).
    pub covariance: Option<Matrix3>,
    /// Where `C` came from.
    pub covariance_source: Option<CovarianceSource>,
}

/// Median/MAD rejection and the mean of what is left (module docs).
///
/// Defaults: threshold 3.5, resolution 0, no instrument covariance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobustMean {
    threshold: f64,
    resolution: f64,
    reading_covariance: Option<Matrix3>,
}

impl Default for RobustMean {
    fn default() -> Self {
        Self {
            threshold: 3.5,
            resolution: 0.0,
            reading_covariance: None,
        }
    }
}

impl RobustMean {
    /// The defaults.
    ///
    /// ```
    /// use framereg_acquire::repeated::RobustMean;
    /// use framereg_core::Point3;
    ///
    /// let readings = [100.00, 100.02, 99.99, 100.01, 103.50].map(|x| Point3::new(x, 50.0, 10.0));
    /// let r = RobustMean::new().combine(&readings)?;
    /// assert_eq!(r.kept, [0, 1, 2, 3]);
    /// assert_eq!(r.rejected[0].index, 4);
    /// assert!((r.rejected[0].score - 3.49 / 0.014826).abs() < 0.1);
    /// assert!((r.mean.x - 100.005).abs() < 1e-12);
    /// # Ok::<(), framereg_acquire::AcquireError>(())
    /// ```
    pub fn new() -> Self {
        Self::default()
    }

    /// The same with another rejection threshold on the modified z-score
    /// (`> 0`; `f64::INFINITY` turns rejection off). Default: 3.5.
    ///
    /// # Errors
    ///
    /// [`AcquireError::InvalidParameter`] unless `> 0` (NaN is refused).
    pub fn with_threshold(self, threshold: f64) -> Result<Self, AcquireError> {
        if threshold.is_nan() || threshold <= 0.0 {
            return Err(AcquireError::invalid_parameter(
                "threshold",
                format!("must be > 0, got {threshold}"),
            ));
        }
        Ok(Self { threshold, ..self })
    }

    /// The same with a floor on the robust scale: the instrument's resolution
    /// (length unit, `>= 0`), e.g. the pendant's display step. Default: 0.
    ///
    /// # Errors
    ///
    /// [`AcquireError::InvalidParameter`] unless finite and `>= 0`.
    pub fn with_resolution(self, resolution: f64) -> Result<Self, AcquireError> {
        require_non_negative("resolution", resolution)?;
        Ok(Self { resolution, ..self })
    }

    /// The same with the covariance of one reading (length unit²), used for the
    /// covariance of the mean instead of the sample covariance.
    ///
    /// # Errors
    ///
    /// [`AcquireError::InvalidParameter`] unless finite, symmetric and positive
    /// semi-definite.
    ///
    /// ```
    /// use framereg_acquire::repeated::{CovarianceSource, RobustMean};
    /// use framereg_core::{Matrix3, Point3};
    /// let robust = RobustMean::new().with_reading_covariance(Matrix3::identity() * 0.04)?;
    /// let r = robust.combine(&[Point3::new(1.0, 2.0, 3.0), Point3::new(1.1, 2.0, 3.0)])?;
    /// assert_eq!(r.covariance_source, Some(CovarianceSource::Instrument));
    /// assert!((r.covariance.unwrap()[(0, 0)] - 0.02).abs() < 1e-15);
    /// # Ok::<(), framereg_acquire::AcquireError>(())
    /// ```
    pub fn with_reading_covariance(self, covariance: Matrix3) -> Result<Self, AcquireError> {
        let ok = covariance.iter().all(|v| v.is_finite())
            && (covariance - covariance.transpose()).amax() <= 1e-12 * covariance.amax()
            && covariance.symmetric_eigenvalues().min() >= -1e-12 * covariance.amax();
        if !ok {
            return Err(AcquireError::invalid_parameter(
                "reading_covariance",
                "must be finite, symmetric and positive semi-definite",
            ));
        }
        Ok(Self {
            reading_covariance: Some(covariance),
            ..self
        })
    }

    /// The same with an isotropic standard deviation of one reading (length
    /// unit, `> 0`): `with_reading_covariance(σ² I)`.
    ///
    /// # Errors
    ///
    /// [`AcquireError::InvalidParameter`] unless finite and `> 0`.
    pub fn with_reading_std(self, std: f64) -> Result<Self, AcquireError> {
        require_positive("reading_std", std)?;
        self.with_reading_covariance(Matrix3::identity() * (std * std))
    }

    /// The threshold.
    pub fn threshold(&self) -> f64 {
        self.threshold
    }

    /// The resolution.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// Combines repeated readings of one point.
    ///
    /// # Errors
    ///
    /// [`AcquireError::TooFewReadings`] for none, [`AcquireError::NonFinite`]
    /// (what = `reading`, with the index) for NaN or infinity.
    pub fn combine(&self, readings: &[Point3]) -> Result<RepeatedReading, AcquireError> {
        if readings.is_empty() {
            return Err(AcquireError::TooFewReadings {
                required: 1,
                got: 0,
            });
        }
        if let Some(index) = readings
            .iter()
            .position(|p| !p.iter().all(|c| c.is_finite()))
        {
            return Err(AcquireError::NonFinite {
                what: "reading".into(),
                index,
            });
        }
        let axis = |j: usize| readings.iter().map(|p| p[j]).collect::<Vec<f64>>();
        let mut centre = Vector3::zeros();
        let mut scale = Vector3::zeros();
        for j in 0..3 {
            let values = axis(j);
            let m = median(&values).unwrap_or(0.0);
            centre[j] = m;
            scale[j] = (MAD_TO_STD * mad(&values, m).unwrap_or(0.0)).max(self.resolution);
        }
        let mut kept = Vec::with_capacity(readings.len());
        let mut rejected = Vec::new();
        for (index, p) in readings.iter().enumerate() {
            let (score, worst) = (0..3)
                .map(|j| {
                    let deviation = (p[j] - centre[j]).abs();
                    let z = if deviation == 0.0 {
                        0.0
                    } else {
                        deviation / scale[j]
                    };
                    (z, j)
                })
                .fold((0.0, 0), |best, c| if c.0 > best.0 { c } else { best });
            if readings.len() >= 3 && score > self.threshold {
                rejected.push(RejectedReading {
                    index,
                    point: *p,
                    score,
                    axis: worst,
                });
            } else {
                kept.push(index);
            }
        }
        let n = kept.len();
        let mean =
            Point3::from(kept.iter().map(|&i| readings[i].coords).sum::<Vector3>() / n as f64);
        let sample_covariance = (n >= 2).then(|| {
            kept.iter()
                .map(|&i| {
                    let d = readings[i] - mean;
                    d * d.transpose()
                })
                .sum::<Matrix3>()
                / (n - 1) as f64
        });
        let spread = sample_covariance
            .map(|c| c.diagonal().map(|v| v.max(0.0).sqrt()))
            .unwrap_or_else(Vector3::zeros);
        let max_deviation = kept
            .iter()
            .map(|&i| (readings[i] - mean).norm())
            .fold(0.0, f64::max);
        let (per_reading, covariance_source) = match (self.reading_covariance, sample_covariance) {
            (Some(c), _) => (Some(c), Some(CovarianceSource::Instrument)),
            (None, Some(c)) => (Some(c), Some(CovarianceSource::Sample)),
            (None, None) => (None, None),
        };
        Ok(RepeatedReading {
            mean,
            median: Point3::from(centre),
            kept,
            rejected,
            robust_scale: scale,
            spread,
            max_deviation,
            sample_covariance,
            covariance: per_reading.map(|c| c / n as f64),
            covariance_source,
        })
    }

    /// Combines repeated readings of one physical point in both frames into a
    /// pair with covariances (each side combined on its own).
    ///
    /// # Errors
    ///
    /// As [`RobustMean::combine`] on either side.
    ///
    /// ```
    /// use framereg_acquire::repeated::RobustMean;
    /// use framereg_core::Point3;
    /// let in_robot = [Point3::new(10.0, 0.0, 0.0), Point3::new(10.2, 0.0, 0.0)];
    /// let in_world = [Point3::new(510.0, 0.0, 0.0)];
    /// let pair = RobustMean::new().combine_pair(&in_robot, &in_world)?;
    /// assert!((pair.measured.pair.source.x - 10.1).abs() < 1e-12);
    /// assert!(pair.measured.source_covariance.is_some());
    /// assert!(pair.measured.target_covariance.is_none()); // one reading, no instrument covariance
    /// # Ok::<(), framereg_acquire::AcquireError>(())
    /// ```
    pub fn combine_pair(
        &self,
        source: &[Point3],
        target: &[Point3],
    ) -> Result<RepeatedPair, AcquireError> {
        let source = self.combine(source)?;
        let target = self.combine(target)?;
        let measured = MeasuredPair::new(
            PointPair::new(source.mean, target.mean),
            source.covariance,
            target.covariance,
        );
        Ok(RepeatedPair {
            measured,
            source,
            target,
        })
    }
}

/// A pair from repeated readings in both frames.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RepeatedPair {
    /// The pair of means with their covariances.
    pub measured: MeasuredPair,
    /// The source side's summary.
    pub source: RepeatedReading,
    /// The target side's summary.
    pub target: RepeatedReading,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn xs(values: &[f64]) -> Vec<Point3> {
        values.iter().map(|&x| Point3::new(x, 0.0, 0.0)).collect()
    }

    #[test]
    fn hand_checked_scores() {
        // Median 3, deviations 2, 1, 0, 1, 7 → MAD 1, scale 1.4826.
        let r = RobustMean::new()
            .combine(&xs(&[1.0, 2.0, 3.0, 4.0, 10.0]))
            .unwrap();
        assert_eq!(r.median.x, 3.0);
        assert!((r.robust_scale.x - MAD_TO_STD).abs() < 1e-15);
        assert_eq!(r.rejected.len(), 1);
        assert!((r.rejected[0].score - 7.0 / MAD_TO_STD).abs() < 1e-12);
        assert_eq!(r.rejected[0].axis, 0);
        assert_eq!(r.mean.x, 2.5);
        // Sample std of 1, 2, 3, 4: sqrt(5/3).
        assert!((r.spread.x - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(r.covariance_source, Some(CovarianceSource::Sample));
        assert!((r.covariance.unwrap()[(0, 0)] - 5.0 / 3.0 / 4.0).abs() < 1e-15);
        assert_eq!(r.max_deviation, 1.5);
    }

    #[test]
    fn quantised_readings_need_the_resolution() {
        let readings = xs(&[5.00, 5.00, 5.01]);
        let strict = RobustMean::new().combine(&readings).unwrap();
        assert_eq!(strict.rejected.len(), 1);
        assert!(strict.rejected[0].score.is_infinite());
        let lenient = RobustMean::new()
            .with_resolution(0.01)
            .unwrap()
            .combine(&readings)
            .unwrap();
        assert!(lenient.rejected.is_empty());
        // A real typo is still caught.
        let typo = RobustMean::new()
            .with_resolution(0.01)
            .unwrap()
            .combine(&xs(&[5.00, 5.00, 50.0]))
            .unwrap();
        assert_eq!(typo.kept, [0, 1]);
    }

    #[test]
    fn one_and_two_readings() {
        let one = RobustMean::new().combine(&xs(&[7.0])).unwrap();
        assert_eq!(one.mean.x, 7.0);
        assert!(one.covariance.is_none() && one.sample_covariance.is_none());
        assert_eq!(one.spread, Vector3::zeros());
        let two = RobustMean::new().combine(&xs(&[0.0, 100.0])).unwrap();
        assert!(two.rejected.is_empty());
        assert_eq!(two.mean.x, 50.0);
    }

    #[test]
    fn rejection_on_any_axis() {
        let mut readings: Vec<Point3> = (0..6)
            .map(|i| Point3::new(i as f64 * 0.01, 1.0 + i as f64 * 0.01, 2.0))
            .collect();
        readings[3].y += 5.0;
        let r = RobustMean::new().combine(&readings).unwrap();
        assert_eq!(r.rejected.len(), 1);
        assert_eq!((r.rejected[0].index, r.rejected[0].axis), (3, 1));
        assert_eq!(r.kept, [0, 1, 2, 4, 5]);
    }

    #[test]
    fn errors_and_parameters() {
        assert!(matches!(
            RobustMean::new().combine(&[]),
            Err(AcquireError::TooFewReadings { .. })
        ));
        let bad = [Point3::origin(), Point3::new(0.0, f64::NAN, 0.0)];
        assert!(matches!(
            RobustMean::new().combine(&bad),
            Err(AcquireError::NonFinite { index: 1, .. })
        ));
        assert!(RobustMean::new().with_threshold(0.0).is_err());
        assert!(RobustMean::new().with_threshold(f64::NAN).is_err());
        assert!(RobustMean::new().with_threshold(f64::INFINITY).is_ok());
        assert!(RobustMean::new().with_resolution(-1.0).is_err());
        assert!(RobustMean::new().with_reading_std(0.0).is_err());
        assert!(
            RobustMean::new()
                .with_reading_covariance(-Matrix3::identity())
                .is_err()
        );
        let no_rejection = RobustMean::new().with_threshold(f64::INFINITY).unwrap();
        assert!(
            no_rejection
                .combine(&xs(&[0.0, 0.0, 0.0, 9.0]))
                .unwrap()
                .rejected
                .is_empty()
        );
    }
}
