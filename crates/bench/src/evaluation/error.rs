//! [`EvaluationError`]: what can go wrong in a study, with where.

use thiserror::Error;

/// Why a study could not be set up, run or written.
///
/// A method that fails on one case (too few pairs, a degenerate triangle, a site
/// out of reach) is not an error of the study: it is recorded among the
/// study's [`failures`](super::StudyResults::failures) and the others go on.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum EvaluationError {
    /// The method configuration (TOML or JSON) cannot be read: the source, the
    /// line and column where the parser knows them, and why.
    #[error("{source_name}{}: {message}", location(*line, *column))]
    Config {
        /// The file name, or `"<inline>"`.
        source_name: String,
        /// 1-based line, when known.
        line: Option<usize>,
        /// 1-based column, when known.
        column: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// A configured method cannot be built: its index in the configuration
    /// (0-based), its label, and why (an unknown name, a bad parameter).
    #[error("method {index} ({label}): {message}")]
    Method {
        /// The method's index in the configuration.
        index: usize,
        /// Its label.
        label: String,
        /// What is wrong.
        message: String,
    },
    /// The scenario cannot be generated or read.
    #[error("scenario: {0}")]
    Scenario(#[from] framereg_sim::SimError),
    /// The scenario has nothing to evaluate (no robot with sites).
    #[error("scenario {name:?} has no robot with evaluation sites")]
    NoSites {
        /// The scenario's name.
        name: String,
    },
    /// A report file cannot be written.
    #[error("cannot write {path}: {message}")]
    Write {
        /// The file.
        path: String,
        /// The system's reason.
        message: String,
    },
}

fn location(line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(line), Some(column)) => format!(", line {line}, column {column}"),
        (Some(line), None) => format!(", line {line}"),
        _ => String::new(),
    }
}
