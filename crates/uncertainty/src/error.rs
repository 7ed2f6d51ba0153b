//! [`UncertaintyError`]: what the uncertainty computations refuse, and where.

use framereg_core::{Frame, RegistrationError};

/// A typed refusal of an uncertainty computation, naming the pair or target at
/// fault (0-based indices in input order).
#[derive(Debug, Clone, thiserror::Error)]
#[non_exhaustive]
pub enum UncertaintyError {
    /// A given FLE is negative or not finite.
    #[error("the FLE {value} must be a finite number >= 0")]
    InvalidFle {
        /// The value given.
        value: f64,
    },
    /// A per-point covariance has a non-finite entry.
    #[error("pair {index}: the {frame} covariance has a non-finite entry")]
    NonFiniteCovariance {
        /// The pair.
        index: usize,
        /// The frame the covariance is in.
        frame: Frame,
    },
    /// A per-point covariance is not positive semi-definite.
    #[error(
        "pair {index}: the {frame} covariance is not positive semi-definite (smallest \
         eigenvalue {smallest_eigenvalue:.3e})"
    )]
    NotPositiveSemiDefinite {
        /// The pair.
        index: usize,
        /// The frame the covariance is in.
        frame: Frame,
        /// Its smallest eigenvalue (negative beyond rounding).
        smallest_eigenvalue: f64,
    },
    /// The noise model holds another number of points than the problem.
    #[error("the noise model has {noise} per-point covariances for {pairs} pairs")]
    NoiseLength {
        /// Per-point covariances.
        noise: usize,
        /// Pairs.
        pairs: usize,
    },
    /// The FLE cannot be estimated from the residuals: no redundancy.
    #[error(
        "{pairs} pairs of positive weight leave no redundancy (3N - 6 <= 0): the FLE cannot be \
         estimated from the residuals; give it"
    )]
    NoRedundancy {
        /// The pairs of positive weight.
        pairs: usize,
    },
    /// The points do not determine the registration to first order (collinear or
    /// coincident): its covariance is unbounded.
    #[error(
        "the points do not determine the registration to first order (they are collinear or \
         coincident): its covariance is unbounded"
    )]
    Degenerate,
    /// A target point is not finite.
    #[error("target {index} is not finite")]
    NonFiniteTarget {
        /// The target.
        index: usize,
    },
    /// A probability outside (0, 1).
    #[error("the probability {value} must lie strictly between 0 and 1")]
    InvalidProbability {
        /// The value given.
        value: f64,
    },
    /// Zero trials asked for.
    #[error("the number of trials must be at least 1")]
    NoTrials,
    /// Every trial of a sampling run failed.
    #[error("all {trials} trials failed; the first: {first}")]
    AllTrialsFailed {
        /// The trials run.
        trials: usize,
        /// The first failure.
        first: RegistrationError,
    },
    /// A placement request that cannot be met.
    #[error("placement: {reason}")]
    InvalidPlacement {
        /// What is wrong.
        reason: String,
    },
    /// The registration of the input itself failed.
    #[error(transparent)]
    Registration(#[from] RegistrationError),
}
