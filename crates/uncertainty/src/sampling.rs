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
            norms.sort_by(f64::total_cmp);
            SampledError {
                trials: norms.len(),
                rms,
                radius_95: empirical_quantile(&norms, RADIUS_PROBABILITY),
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

/// The `p` quantile of sorted values, linearly interpolated (Hyndman & Fan type 7).
fn empirical_quantile(sorted: &[f64], p: f64) -> f64 {
    match sorted.len() {
        0 => 0.0,
        1 => sorted[0],
        n => {
            let position = p * (n - 1) as f64;
            let below = position.floor() as usize;
            let above = (below + 1).min(n - 1);
            let fraction = position - below as f64;
            sorted[below] + fraction * (sorted[above] - sorted[below])
        }
    }
}
