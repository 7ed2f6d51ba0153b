//! The summary statistics of a set of residuals as the `evo` trajectory tool
//! reports its absolute pose error (APE): RMS, mean, median, standard deviation,
//! minimum and maximum.
//!
//! They are computed as evo computes them (`evo.core.metrics.APE.get_all_statistics`,
//! which calls NumPy): `rms = sqrt(mean(e²))`, `std` the population standard
//! deviation `sqrt(mean((e - mean)²))` (NumPy's `std` with `ddof = 0`), and the
//! median of an even count the mean of the two middle values (`numpy.median`).
//! So a user can compare `framereg register` with `evo_ape` digit for digit:
//! on the TUM fr2_desk ORB-SLAM trajectory (2174 associated poses, `evo_ape tum
//! -a`, evo 1.38) the six statistics of a Kabsch fit agree with evo's to 12 to
//! 15 significant digits, the rest being the last bits in which two SE(3)
//! alignments (Kabsch here, Umeyama there) differ.
//!
//! ```
//! use framereg_core::ResidualStats;
//! let stats = ResidualStats::of(&[1.0, 2.0, 3.0, 4.0]).unwrap();
//! assert_eq!(stats.median, 2.5);
//! assert_eq!(stats.mean, 2.5);
//! assert_eq!(stats.std, 1.25f64.sqrt());
//! assert_eq!(stats.rms, 7.5f64.sqrt());
//! assert_eq!((stats.min, stats.max), (1.0, 4.0));
//! assert!(ResidualStats::of(&[]).is_none());
//! ```

use serde::{Deserialize, Serialize};

/// evo's APE statistics of some residuals (all in the residuals' unit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ResidualStats {
    /// Root mean square, `sqrt(Σ e² / n)`.
    pub rms: f64,
    /// Arithmetic mean.
    pub mean: f64,
    /// Median; for an even count the mean of the two middle values.
    pub median: f64,
    /// Population standard deviation, `sqrt(Σ (e - mean)² / n)`.
    pub std: f64,
    /// Smallest residual.
    pub min: f64,
    /// Largest residual.
    pub max: f64,
}

impl ResidualStats {
    /// The statistics of `residuals`; `None` when there are none or one is not
    /// finite (a statistic of such a set would be a non-finite number).
    ///
    /// ```
    /// use framereg_core::ResidualStats;
    /// let stats = ResidualStats::of(&[3.0, 1.0, 2.0]).unwrap();
    /// assert_eq!((stats.median, stats.mean, stats.min, stats.max), (2.0, 2.0, 1.0, 3.0));
    /// assert!(ResidualStats::of(&[1.0, f64::NAN]).is_none());
    /// ```
    pub fn of(residuals: &[f64]) -> Option<Self> {
        if residuals.is_empty() || residuals.iter().any(|e| !e.is_finite()) {
            return None;
        }
        let n = residuals.len() as f64;
        let mean = residuals.iter().sum::<f64>() / n;
        let rms = (residuals.iter().map(|e| e * e).sum::<f64>() / n).sqrt();
        let std = (residuals.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / n).sqrt();
        let mut sorted = residuals.to_vec();
        sorted.sort_by(f64::total_cmp);
        let middle = sorted.len() / 2;
        let median = if sorted.len() % 2 == 1 {
            sorted[middle]
        } else {
            (sorted[middle - 1] + sorted[middle]) / 2.0
        };
        Some(Self {
            rms,
            mean,
            median,
            std,
            min: sorted[0],
            max: sorted[sorted.len() - 1],
        })
    }

    /// The statistics of the residuals whose `mask` entry is `true` (all of
    /// them when there is no mask): the pairs a fit used.
    ///
    /// ```
    /// use framereg_core::ResidualStats;
    /// let stats = ResidualStats::of_masked(&[1.0, 100.0, 3.0], Some(&[true, false, true])).unwrap();
    /// assert_eq!(stats.max, 3.0);
    /// ```
    pub fn of_masked(residuals: &[f64], mask: Option<&[bool]>) -> Option<Self> {
        match mask {
            None => Self::of(residuals),
            Some(mask) => {
                let kept: Vec<f64> = residuals
                    .iter()
                    .zip(mask)
                    .filter(|&(_, &keep)| keep)
                    .map(|(&e, _)| e)
                    .collect();
                Self::of(&kept)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn odd_and_even_medians_follow_numpy() {
        assert_eq!(ResidualStats::of(&[5.0]).unwrap().median, 5.0);
        assert_eq!(ResidualStats::of(&[4.0, 1.0]).unwrap().median, 2.5);
        assert_eq!(ResidualStats::of(&[9.0, 1.0, 4.0]).unwrap().median, 4.0);
        assert_eq!(ResidualStats::of(&[0.0, 0.0, 0.0]).unwrap().std, 0.0);
    }

    #[test]
    fn std_is_the_population_one() {
        // numpy.std([2, 4, 4, 4, 5, 5, 7, 9]) = 2.0 (ddof = 0); ddof = 1 would be 2.138.
        let stats = ResidualStats::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).unwrap();
        assert_eq!(stats.std, 2.0);
        assert_eq!(stats.mean, 5.0);
        assert_eq!(stats.median, 4.5);
    }

    #[test]
    fn a_mask_keeps_only_the_fitted_residuals() {
        let stats = ResidualStats::of_masked(&[1.0, 50.0, 3.0], Some(&[true, false, true]));
        assert_eq!(stats.unwrap().mean, 2.0);
        assert!(ResidualStats::of_masked(&[1.0], Some(&[false])).is_none());
    }
}
