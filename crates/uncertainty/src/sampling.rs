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

/// Reduces per-trial errors (in trial order; an `Err` is a failed trial) at
/// `target_count` targets.
pub(crate) fn reduce(
    outcomes: Vec<Result<Vec<Vector3>, RegistrationError>>,
    target_count: usize,
) -> Result<Sampled, UncertaintyError> {
    let trials = outcomes.len();
    let mut first_failure = None;
    let mut norms: Vec<Vec<f64>> = vec![Vec::with_capacity(trials); target_count];
    let mut covariances = vec![Matrix3::zeros(); target_count];
    let mut failed = 0;
    for outcome in outcomes {
        match outcome {
            Ok(errors) => {
                for (k, error) in errors.iter().enumerate() {
                    norms[k].push(error.norm());
                    covariances[k] += error * error.transpose();
                }
            }
            Err(error) => {
                failed += 1;
                first_failure.get_or_insert(error);
            }
        }
    }
    let succeeded = trials - failed;
    if succeeded == 0 {
        return Err(match first_failure {
            Some(first) => UncertaintyError::AllTrialsFailed { trials, first },
            None => UncertaintyError::NoTrials,
        });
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
