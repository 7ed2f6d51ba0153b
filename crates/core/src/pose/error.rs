//! The error type of pose parsing and conversion.

use serde::{Deserialize, Serialize};

use super::convention::{PoseConvention, VALID_NAMES};
use super::matrix::MATRIX_ORTHONORMALITY_TOLERANCE;
use super::quaternion::QUATERNION_NORM_TOLERANCE;

/// Why a pose (or one of its parts) could not be built from user data.
///
/// Every variant carries the numbers that explain it. Field indices are
/// **0-based** positions in the value list (or the string's fields, or the
/// array passed to a helper such as
/// [`rotation_from_wxyz`](super::rotation_from_wxyz)); use
/// [`PoseConvention::field_names`] to turn an index into a name such as
/// `pitch`.
///
/// The type serializes with a `kind` tag, e.g.
/// `{"kind":"wrong_count","convention":"ur","expected":6,"got":5}`.
///
/// ```
/// use framereg_core::pose::{Pose, PoseConvention, PoseError};
///
/// let err = Pose::parse(PoseConvention::Ur, "1, 2, 3, 0, 0").unwrap_err();
/// assert!(matches!(err, PoseError::WrongCount { expected: 6, got: 5, .. }));
/// assert_eq!(err.to_string(), "ur pose needs 6 values, got 5");
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum PoseError {
    /// The number of values does not match the convention.
    #[error("{convention} pose needs {expected} values, got {got}")]
    WrongCount {
        /// The convention the values were read in.
        convention: PoseConvention,
        /// How many values the convention needs
        /// ([`PoseConvention::value_count`]).
        expected: usize,
        /// How many values were given.
        got: usize,
    },
    /// A field of a pose string is not a number (an empty field, e.g. between
    /// two commas, is reported with an empty `text`).
    #[error(
        "value at index {field} is not a number: {}",
        crate::quote::field(text)
    )]
    NotANumber {
        /// 0-based index of the field.
        field: usize,
        /// The text of the field, as written.
        text: String,
    },
    /// A value is NaN or infinite.
    #[error("value at index {field} is not finite ({})", crate::quote::number(*value))]
    NonFinite {
        /// 0-based index of the value.
        field: usize,
        /// The offending value (NaN, `inf` or `-inf`; NaN serializes as
        /// `null` in JSON).
        value: f64,
    },
    /// A quaternion's norm is too far from 1 to be a typo-free unit
    /// quaternion: `|norm - 1| > QUATERNION_NORM_TOLERANCE`
    /// (see [`QUATERNION_NORM_TOLERANCE`](super::QUATERNION_NORM_TOLERANCE)).
    #[error("quaternion norm {} is not within {tol:e} of 1", crate::quote::number(*norm), tol = QUATERNION_NORM_TOLERANCE)]
    NotNormalised {
        /// The Euclidean norm of the four given components.
        norm: f64,
    },
    /// A 3×3 rotation block is not a proper rotation: it is not orthonormal
    /// within [`MATRIX_ORTHONORMALITY_TOLERANCE`](super::MATRIX_ORTHONORMALITY_TOLERANCE),
    /// or its determinant is not positive (a reflection: a handedness or
    /// axis-order mistake).
    #[error(
        "rotation block is not a rotation: orthogonality defect {orthogonality_defect:e} \
         (max |RᵀR - I|, tolerance {tol:e}), determinant {determinant} (must be positive)",
        tol = MATRIX_ORTHONORMALITY_TOLERANCE
    )]
    NotRigid {
        /// `max_ij |(RᵀR − I)_ij|`.
        orthogonality_defect: f64,
        /// `det R` (a proper rotation has `+1`).
        determinant: f64,
    },
    /// The last row of a 4×4 homogeneous matrix is not `0 0 0 1` within
    /// [`MATRIX_LAST_ROW_TOLERANCE`](super::MATRIX_LAST_ROW_TOLERANCE).
    #[error(
        "last row of a homogeneous matrix must be 0 0 0 1, got {} {} {} {}",
        row[0],
        row[1],
        row[2],
        row[3]
    )]
    BadLastRow {
        /// The last row as given.
        row: [f64; 4],
    },
    /// A convention name is not one of [`PoseConvention::ALL`].
    #[error("unknown pose convention {}; expected one of: {valid}", crate::quote::field(name), valid = VALID_NAMES)]
    UnknownConvention {
        /// The name as given.
        name: String,
    },
}
