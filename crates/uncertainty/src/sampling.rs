//! What a sampling run (Monte Carlo or bootstrap) measured: the error of every
//! target point over the trials, reduced in trial order.

use framereg_core::{Matrix3, RegistrationError, Vector3};
use serde::Serialize;

use crate::error::UncertaintyError;
use crate::target_error::RADIUS_PROBABILITY;

/// The sampled error of one target point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SampledError {
    /// Trials that produced a registration.
    pub trials: usize,
    /// RMS of the error's norm over those trials.
    pub rms: f64,
    /// The empirical 95 % quantile of the error's norm.
    pub radius_95: f64,
    /// The sample covariance (about zero: the error of an unbiased fit).
    pub covariance: Matrix3,
}

/// A sampling run's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sampled {
    /// Trials asked for.
    pub trials: usize,
    /// Trials whose fit failed (a degenerate draw); left out of the figures.
    pub failed_trials: usize,
    /// One per target, in input order.
    pub targets: Vec<SampledError>,
}

/// Reduces a run's errors: `errors` holds `width` slots per trial, in trial
/// order, of which the first `target_count` are the targets' errors; `failures`
/// are the failed trials (ascending), whose slots are skipped.
pub(crate) fn reduce(
    errors: &[Vector3],
    width: usize,
    target_count: usize,
    failures: Vec<(usize, RegistrationError)>,
) -> Result<Sampled, UncertaintyError> {
    let trials = errors.len() / width.max(1);
    let failed = failures.len();
    let succeeded = trials - failed;
    let mut failures = failures.into_iter().peekable();
    let first_failure = failures.peek().map(|(_, e)| e.clone());
    if succeeded == 0 {
        return Err(match first_failure {
            Some(first) => UncertaintyError::AllTrialsFailed { trials, first },
            None => UncertaintyError::NoTrials,
        });
    }
    let mut norms: Vec<Vec<f64>> = vec![Vec::with_capacity(succeeded); target_count];
    let mut covariances = vec![Matrix3::zeros(); target_count];
    for (trial, slots) in errors.chunks(width.max(1)).enumerate() {
        if failures.peek().is_some_and(|(index, _)| *index == trial) {
            failures.next();
            continue;
        }
        for (k, error) in slots[..target_count].iter().enumerate() {
            norms[k].push(error.norm());
            covariances[k] += error * error.transpose();
        }
    }
    let targets = norms
        .into_iter()
        .zip(covariances)
        .map(|(mut norms, covariance)| {
            let n = norms.len() as f64;
            let rms = (norms.iter().map(|e| e * e).sum::<f64>() / n).sqrt();
            SampledError {
                trials: norms.len(),
                rms,
                radius_95: empirical_quantile(&mut norms, RADIUS_PROBABILITY),
                covariance: covariance / n,
            }
        })
        .collect();
    Ok(Sampled {
        trials,
        failed_trials: failed,
        targets,
    })
}

/// The `p` quantile of `values`, linearly interpolated between the order
/// statistics around `p (n − 1)` (Hyndman & Fan type 7). The two order
/// statistics are found by selection (O(n)), not by sorting; `values` is left
/// reordered.
fn empirical_quantile(values: &mut [f64], p: f64) -> f64 {
    match values.len() {
        0 => 0.0,
        1 => values[0],
        n => {
            let position = p * (n - 1) as f64;
            let below = (position.floor() as usize).min(n - 1);
            let fraction = position - below as f64;
            let (_, &mut lower, larger) = values.select_nth_unstable_by(below, f64::total_cmp);
            // The next order statistic is the least of those above it.
            let upper = larger
                .iter()
                .copied()
                .min_by(f64::total_cmp)
                .unwrap_or(lower);
            lower + fraction * (upper - lower)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_selected_quantile_is_the_sorted_one() {
        let sorted_quantile = |values: &[f64], p: f64| {
            let mut sorted = values.to_vec();
            sorted.sort_by(f64::total_cmp);
            let n = sorted.len();
            let position = p * (n - 1) as f64;
            let below = position.floor() as usize;
            let above = (below + 1).min(n - 1);
            sorted[below] + (position - below as f64) * (sorted[above] - sorted[below])
        };
        // A scrambled sequence with repeats.
        let values: Vec<f64> = (0..1001)
            .map(|i| ((i * 7919) % 613) as f64 * 0.37)
            .collect();
        for n in [2, 3, 10, 20, 1001] {
            for p in [0.0, 0.5, 0.95, 0.999, 1.0] {
                let mut scratch = values[..n].to_vec();
                assert_eq!(
                    empirical_quantile(&mut scratch, p).to_bits(),
                    sorted_quantile(&values[..n], p).to_bits(),
                    "n {n}, p {p}"
                );
            }
        }
        assert_eq!(empirical_quantile(&mut [4.0], 0.95), 4.0);
        assert_eq!(empirical_quantile(&mut [], 0.95), 0.0);
    }
}
