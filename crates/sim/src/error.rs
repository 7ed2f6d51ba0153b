//! [`SimError`]: everything the simulator refuses, with the numbers.

use thiserror::Error;

/// Why a simulation step failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// A joint vector of the wrong length for the arm.
    #[error("{arm} has {expected} joints, got a joint vector of {found}")]
    JointCount {
        /// The arm's name.
        arm: String,
        /// Its number of joints.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A joint vector with a NaN or infinite entry.
    #[error("joint {joint} of {arm} is not finite ({value})")]
    NonFiniteJoint {
        /// The arm's name.
        arm: String,
        /// 1-based joint number.
        joint: usize,
        /// The value.
        value: f64,
    },
    /// The inverse kinematics found no joint vector for the pose.
    #[error(
        "{arm} cannot reach the pose at ({x:.1}, {y:.1}, {z:.1}) mm in its base frame: \
         best residual {residual_mm:.3} mm, {residual_deg:.3}° after {iterations} iterations"
    )]
    Unreachable {
        /// The arm's name.
        arm: String,
        /// The target position in the base frame, mm.
        x: f64,
        /// See `x`.
        y: f64,
        /// See `x`.
        z: f64,
        /// The remaining position error, mm.
        residual_mm: f64,
        /// The remaining rotation error, degrees.
        residual_deg: f64,
        /// Iterations spent.
        iterations: usize,
    },
    /// The inverse kinematics converged, but outside a joint limit.
    #[error(
        "{arm} reaches the pose only with joint {joint} at {angle_deg:.2}°, outside its \
         limit of ±{limit_deg:.1}°"
    )]
    JointLimit {
        /// The arm's name.
        arm: String,
        /// 1-based joint number.
        joint: usize,
        /// The angle found, degrees.
        angle_deg: f64,
        /// The symmetric limit, degrees.
        limit_deg: f64,
    },
    /// A model parameter out of its range.
    #[error("parameter {name} = {value} is invalid: {requirement}")]
    InvalidParameter {
        /// The parameter's name (with its unit).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// The centre-of-pressure solver of framereg-acquire refused a simulated press.
    #[error("centre of pressure: {0}")]
    Cop(#[from] framereg_acquire::AcquireError),
    /// No scenario of that name.
    #[error("no scenario named {name:?}; the scenarios are: {known}")]
    UnknownScenario {
        /// The name asked for.
        name: String,
        /// The known names, comma-separated.
        known: String,
    },
    /// A data-set file (`datasets/NAME/…`) that cannot be read back: the file,
    /// the 1-based line (0 for the file as a whole) and what is wrong.
    #[error("{file}, line {line}: {message}")]
    DataSet {
        /// The file's path.
        file: String,
        /// The 1-based line, 0 for the whole file.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The scenario generator could not find enough sites reachable by every arm.
    #[error("found only {found} of {wanted} evaluation sites after {tries} draws")]
    TooFewSites {
        /// Sites found.
        found: usize,
        /// Sites wanted.
        wanted: usize,
        /// Candidate poses drawn.
        tries: usize,
    },
}

/// Checks `value > 0` and finite.
pub(crate) fn require_positive(name: &'static str, value: f64) -> Result<f64, SimError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SimError::InvalidParameter {
            name,
            value,
            requirement: "must be finite and > 0",
        })
    }
}

/// Checks `value >= 0` and finite.
pub(crate) fn require_non_negative(name: &'static str, value: f64) -> Result<f64, SimError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(SimError::InvalidParameter {
            name,
            value,
            requirement: "must be finite and >= 0",
        })
    }
}
