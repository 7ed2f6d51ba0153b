//! [`FusionError`]: everything that can go wrong in this crate.
//!
//! Policy (the same as `framereg_core::RegistrationError`): anything that depends
//! on the caller's data is an `Err` carrying the numbers that explain it — which
//! registration, which weight, which zone. Nothing returns a silent identity and
//! nothing panics on user data; an iterative method that runs out of iterations
//! returns its best estimate inside the error.

use framereg_core::RegistrationError;

use crate::average::Average;

fn position(line: usize, column: usize) -> String {
    if line == 0 {
        String::new()
    } else {
        format!("line {line}, column {column}: ")
    }
}

/// An error of averaging, local registrations or error-field models.
#[derive(Debug, Clone, thiserror::Error)]
#[non_exhaustive]
pub enum FusionError {
    /// Nothing to average or fit.
    #[error("no {what} given")]
    Empty {
        /// What was missing, e.g. `"registrations"`.
        what: String,
    },

    /// A weight list whose length is not the number of inputs.
    #[error("{weights} weights given for {inputs} inputs")]
    WeightCount {
        /// Number of weights.
        weights: usize,
        /// Number of inputs.
        inputs: usize,
    },

    /// A weight that is negative, NaN or infinite.
    #[error("weight {index} is {weight}; weights must be finite and >= 0")]
    BadWeight {
        /// 0-based index of the weight.
        index: usize,
        /// The weight given.
        weight: f64,
    },

    /// A model file with a key its kind does not have (a misspelt field, a file
    /// of another tool): refused, not ignored. serde reads a model whole before
    /// its `kind` says how to read it, so the position is mostly unknown (0).
    #[error("{}unknown key `{key}` in the model file", position(*line, *column))]
    UnknownKey {
        /// The key, as written.
        key: String,
        /// Line of the error, from 1 (0: unknown).
        line: usize,
        /// Column of the error, from 1 (0: unknown).
        column: usize,
    },

    /// Every weight is zero.
    #[error("all {inputs} weights are zero; at least one must be positive")]
    AllWeightsZero {
        /// Number of inputs.
        inputs: usize,
    },

    /// A registration (or point) with a NaN or infinite value.
    #[error("{what} {index} is not finite")]
    NonFinite {
        /// What was not finite, e.g. `"registration"`, `"point"`.
        what: String,
        /// Its 0-based index.
        index: usize,
    },

    /// A scale that is not finite and positive.
    #[error("registration {index} has scale {scale}; a scale must be finite and > 0")]
    BadScale {
        /// 0-based index of the registration.
        index: usize,
        /// The scale given.
        scale: f64,
    },

    /// Covariance fusion was asked for, but a registration carries no covariance.
    #[error(
        "registration {index} has no covariance; covariance-weighted fusion needs a 6x6 \
         covariance (ordered [rotation, translation]) on every input"
    )]
    MissingCovariance {
        /// 0-based index of the registration.
        index: usize,
    },

    /// A covariance that is not symmetric positive definite.
    #[error("covariance of registration {index} is not symmetric positive definite: {reason}")]
    BadCovariance {
        /// 0-based index of the registration.
        index: usize,
        /// What is wrong with it.
        reason: String,
    },

    /// An iterative method stopped before converging; its best estimate is kept.
    #[error(
        "{method}: no convergence after {iterations} iterations (last step {last_step:.3e}); \
         the inputs may be spread too widely for a unique mean"
    )]
    NotConverged {
        /// The method's registry name.
        method: String,
        /// Iterations done.
        iterations: usize,
        /// Size of the last step (radians for rotation steps).
        last_step: f64,
        /// The best estimate so far (boxed to keep `Result` small).
        best: Box<Average>,
    },

    /// No averaging method of that name.
    #[error("unknown averaging method `{name}`; known methods: {known}")]
    UnknownMethod {
        /// The name asked for.
        name: String,
        /// The known names, comma separated.
        known: String,
    },

    /// A parameter out of range, or a parameter name a method does not have.
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter's name.
        name: String,
        /// What is wrong and what is allowed.
        reason: String,
    },

    /// Too few points for a model.
    #[error("{what} needs at least {required} points, got {got}")]
    TooFewPoints {
        /// What needed them, e.g. `"a Gaussian process"`.
        what: String,
        /// The minimum.
        required: usize,
        /// How many were given.
        got: usize,
    },

    /// A zone of a local registration could not be fitted and merging was not
    /// allowed (or not possible).
    #[error("zone {zone} ({points} points) cannot be fitted: {source}")]
    ZoneUnfit {
        /// 0-based zone index (before merging).
        zone: usize,
        /// Points in the zone.
        points: usize,
        /// Why the estimator refused it.
        #[source]
        source: RegistrationError,
    },

    /// The inner registration estimator failed on the whole data set.
    #[error("registration failed: {0}")]
    Registration(#[from] RegistrationError),

    /// The clustering step failed.
    #[error("k-means clustering failed: {reason}")]
    Clustering {
        /// linfa's message.
        reason: String,
    },

    /// A linear system stayed singular even after regularisation.
    #[error("{what}: the linear system is singular ({reason})")]
    Singular {
        /// Which system, e.g. `"thin-plate spline"`.
        what: String,
        /// Details.
        reason: String,
    },
}

impl FusionError {
    /// Shorthand for [`FusionError::InvalidParameter`].
    ///
    /// ```
    /// use framereg_fusion::FusionError;
    /// let error = FusionError::invalid_parameter("zones", "must be >= 1, got 0");
    /// assert!(error.to_string().contains("zones"));
    /// ```
    pub fn invalid_parameter(name: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::InvalidParameter {
            name: name.into(),
            reason: reason.into(),
        }
    }

    /// Shorthand for [`FusionError::Empty`].
    pub(crate) fn empty(what: impl Into<String>) -> Self {
        Self::Empty { what: what.into() }
    }

    /// Shorthand for [`FusionError::NonFinite`].
    pub(crate) fn non_finite(what: impl Into<String>, index: usize) -> Self {
        Self::NonFinite {
            what: what.into(),
            index,
        }
    }
}
