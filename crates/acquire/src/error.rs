//! The crate's two error types: [`ParseError`] for malformed input text, always
//! with the line and the column, and [`AcquireError`] for everything a
//! computation can refuse.
//!
//! Policy (the same as `framereg_core`'s): anything that depends on the caller's
//! data is an `Err` carrying the numbers that explain it; nothing panics on user
//! data and nothing returns a silent default.

use std::fmt;

use framereg_core::LengthUnit;
use framereg_core::pose::PoseError;
use framereg_core::quote;
use framereg_core::unit::UnknownUnit;
use serde::{Deserialize, Serialize};

/// Which of two associated streams a finding is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stream {
    /// The estimate (the `EST` file; the pairs' source points).
    Estimate,
    /// The reference (the `REF` file; the pairs' target points).
    Reference,
}

impl fmt::Display for Stream {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(match self {
            Stream::Estimate => "estimate",
            Stream::Reference => "reference",
        })
    }
}

/// What is wrong at a [`ParseError`]'s location.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum ParseErrorKind {
    /// The text holds no data line (only blank lines, comments or a header).
    Empty,
    /// A line has the wrong number of fields.
    WrongFieldCount {
        /// How many fields a line needs (without the optional id column).
        expected: usize,
        /// Whether one more leading field, an id, would also be accepted.
        id_allowed: bool,
        /// How many fields the line has.
        got: usize,
    },
    /// A field is not a number (an empty field, e.g. between two commas, has an
    /// empty `text`).
    NotANumber {
        /// The field as written.
        text: String,
    },
    /// A field is `nan`, `inf` or a number too large for `f64`.
    NonFinite {
        /// The field as written.
        text: String,
    },
    /// A quaternion whose norm is too far from 1 to be a rounded unit
    /// quaternion (see [`QUATERNION_NORM_TOLERANCE`](crate::trajectory::QUATERNION_NORM_TOLERANCE)).
    QuaternionNorm {
        /// The norm of the four values as written.
        norm: f64,
    },
    /// The values of a line do not make a valid pose in the stated convention.
    Pose {
        /// Why, from `framereg_core::pose` (its field indices count from the first
        /// pose value, not from the first column).
        error: PoseError,
    },
    /// Time goes backwards (or stands still where it must advance).
    TimeNotIncreasing {
        /// The time on the previous data line.
        previous: f64,
        /// The time on this line.
        time: f64,
    },
    /// A header that names some of the expected columns but not all of them:
    /// neither a header by name nor a plain label row, so the columns cannot be
    /// taken by position safely (two swapped columns would be read silently).
    HeaderMissingColumns {
        /// Every column the format expects, in its order.
        expected: Vec<String>,
        /// The expected columns the header does not name.
        missing: Vec<String>,
    },
    /// A header that names one expected column twice.
    HeaderRepeatsColumn {
        /// The column's name as the format spells it.
        name: String,
        /// The 1-based column where it first appears.
        first_column: usize,
    },
    /// The same id appears on two lines.
    DuplicateId {
        /// The id.
        id: String,
        /// The line it first appeared on (1-based).
        first_line: usize,
    },
    /// The input could not be read (an I/O error) at a line.
    Unreadable {
        /// The 1-based line that could not be read.
        line: usize,
        /// The system's message.
        message: String,
    },
    /// A line longer than the reader takes
    /// ([`MAX_LINE_BYTES`](crate::csv_record::MAX_LINE_BYTES)): binary data, or
    /// a device such as `/dev/zero` with no line end at all.
    LineTooLong {
        /// The limit, in bytes.
        limit: usize,
    },
    /// A line holds a NUL byte (binary data).
    NulByte,
    /// A line is not UTF-8 text.
    NotUtf8,
    /// A field opens a double quote and the line ends before it closes.
    UnclosedQuote {
        /// The 1-based field.
        field: usize,
    },
    /// Something other than a separator follows a field's closing quote.
    TextAfterQuote {
        /// The 1-based field.
        field: usize,
        /// The character found.
        found: char,
    },
    /// A `# unit: ...` comment names a unit framereg does not know.
    UnknownUnit {
        /// The unit as written.
        text: String,
    },
    /// A `# unit: ...` comment contradicts an earlier one.
    ContradictoryUnit {
        /// The unit this comment declares.
        unit: LengthUnit,
        /// The unit the earlier comment declares.
        first: LengthUnit,
        /// The earlier comment's 1-based line.
        first_line: usize,
    },
}

impl fmt::Display for ParseErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParseErrorKind::Empty => f.write_str("no data lines"),
            ParseErrorKind::WrongFieldCount {
                expected,
                id_allowed,
                got,
            } => {
                write!(f, "expected {expected} fields")?;
                if *id_allowed {
                    write!(f, " (or {} with a leading id)", expected + 1)?;
                }
                write!(f, ", got {got}")
            }
            ParseErrorKind::NotANumber { text } => {
                write!(f, "not a number: {}", quote::field(text))
            }
            ParseErrorKind::NonFinite { text } => {
                write!(f, "not a finite number: {}", quote::field(text))
            }
            ParseErrorKind::QuaternionNorm { norm } => write!(
                f,
                "quaternion norm {} is not close to 1 (check the column order: qx qy qz qw)",
                quote::number(*norm)
            ),
            ParseErrorKind::Pose { error } => write!(f, "invalid pose: {error}"),
            ParseErrorKind::TimeNotIncreasing { previous, time } => {
                write!(
                    f,
                    "time {} does not come after the previous line's {}",
                    quote::number(*time),
                    quote::number(*previous)
                )
            }
            ParseErrorKind::HeaderMissingColumns { expected, missing } => write!(
                f,
                "the header names some of the expected columns {} but not {}; name every \
                 one (any order, any case) or none (a label row read by position)",
                expected.join(","),
                missing
                    .iter()
                    .map(|name| quote::name(name))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            ParseErrorKind::HeaderRepeatsColumn { name, first_column } => write!(
                f,
                "the header names column {} twice (first in column {first_column})",
                quote::name(name)
            ),
            ParseErrorKind::DuplicateId { id, first_line } => {
                write!(
                    f,
                    "id {} already used on line {first_line}",
                    quote::field(id)
                )
            }
            ParseErrorKind::Unreadable { line, message } => {
                write!(f, "cannot read line {line}: {message}")
            }
            ParseErrorKind::LineTooLong { limit } => write!(
                f,
                "the line is longer than {limit} bytes; this is not a text table (binary data, \
                 or a device such as /dev/zero?)"
            ),
            ParseErrorKind::NulByte => {
                f.write_str("the line holds a NUL byte; this is binary data, not a text table")
            }
            ParseErrorKind::NotUtf8 => f.write_str("not valid UTF-8 text"),
            ParseErrorKind::UnclosedQuote { field } => {
                write!(f, "field {field} has an opening quote but no closing quote")
            }
            ParseErrorKind::TextAfterQuote { field, found } => {
                write!(
                    f,
                    "field {field}: unexpected {found:?} after the closing quote"
                )
            }
            ParseErrorKind::UnknownUnit { text } => {
                write!(f, "# unit: {}", UnknownUnit(text.clone()))
            }
            ParseErrorKind::ContradictoryUnit {
                unit,
                first,
                first_line,
            } => write!(
                f,
                "`# unit: {unit}` contradicts `# unit: {first}` on line {first_line}"
            ),
        }
    }
}

/// Malformed input text, with where it is: the 1-based line, and the 1-based
/// column (field number) with the column's name when the problem is in one
/// field.
///
/// `line` is `None` for [`ParseErrorKind::Empty`] (the whole text is the
/// problem) and for values that do not come from a file (see
/// [`ParseError::at_column`]). Column names come from the file's header when it has one, from the
/// format otherwise (`tx`, `qw`, `fz`, `m11`, …).
///
/// ```
/// use framereg_acquire::trajectory::Trajectory;
/// use framereg_acquire::error::ParseErrorKind;
///
/// let err = Trajectory::parse_tum("0.0 1 2 3 0 0 0 1\n0.1 1 2 x 0 0 0 1\n").unwrap_err();
/// assert_eq!(err.line, Some(2));
/// assert_eq!(err.column, Some(4));
/// assert_eq!(err.column_name.as_deref(), Some("tz"));
/// assert!(matches!(err.kind, ParseErrorKind::NotANumber { .. }));
/// assert_eq!(err.to_string(), "line 2, column 4 (tz): not a number: \"x\"");
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize, Deserialize)]
#[error("{}", self.display())]
pub struct ParseError {
    /// 1-based line number (`None` when the whole text is the problem).
    pub line: Option<usize>,
    /// 1-based column (field) number, when the problem is in one field.
    pub column: Option<usize>,
    /// The column's name, when known.
    pub column_name: Option<String>,
    /// What is wrong.
    pub kind: ParseErrorKind,
}

impl ParseError {
    /// An error about the whole text.
    ///
    /// ```
    /// use framereg_acquire::error::{ParseError, ParseErrorKind};
    /// let err = ParseError::whole(ParseErrorKind::Empty);
    /// assert_eq!(err.to_string(), "no data lines");
    /// ```
    pub fn whole(kind: ParseErrorKind) -> Self {
        Self {
            line: None,
            column: None,
            column_name: None,
            kind,
        }
    }

    /// An error about one line.
    ///
    /// ```
    /// use framereg_acquire::error::{ParseError, ParseErrorKind};
    /// let kind = ParseErrorKind::WrongFieldCount { expected: 8, id_allowed: false, got: 7 };
    /// assert_eq!(ParseError::at_line(3, kind).to_string(), "line 3: expected 8 fields, got 7");
    /// ```
    pub fn at_line(line: usize, kind: ParseErrorKind) -> Self {
        Self {
            line: Some(line),
            column: None,
            column_name: None,
            kind,
        }
    }

    /// An error about one field of one line.
    ///
    /// ```
    /// use framereg_acquire::error::{ParseError, ParseErrorKind};
    /// let err = ParseError::at_field(2, 5, "fz", ParseErrorKind::NotANumber { text: "".into() });
    /// assert_eq!(err.to_string(), "line 2, column 5 (fz): not a number: \"\"");
    /// ```
    pub fn at_field(line: usize, column: usize, name: &str, kind: ParseErrorKind) -> Self {
        Self {
            line: Some(line),
            column: Some(column),
            column_name: (!name.is_empty()).then(|| name.to_string()),
            kind,
        }
    }

    /// An error about one field of a value that is not in a file (a
    /// command-line value such as `--plane 0,0,1,x`): a column but no line.
    ///
    /// ```
    /// use framereg_acquire::error::{ParseError, ParseErrorKind};
    /// let err = ParseError::at_column(4, "d", ParseErrorKind::NotANumber { text: "x".into() });
    /// assert_eq!(err.to_string(), "column 4 (d): not a number: \"x\"");
    /// ```
    pub fn at_column(column: usize, name: &str, kind: ParseErrorKind) -> Self {
        Self {
            line: None,
            ..Self::at_field(0, column, name, kind)
        }
    }

    fn display(&self) -> String {
        let mut place = Vec::new();
        if let Some(line) = self.line {
            place.push(format!("line {line}"));
        }
        if let Some(column) = self.column {
            match &self.column_name {
                Some(name) => place.push(format!("column {column} ({})", quote::name(name))),
                None => place.push(format!("column {column}")),
            }
        }
        if place.is_empty() {
            self.kind.to_string()
        } else {
            format!("{}: {}", place.join(", "), self.kind)
        }
    }
}

/// Everything a computation in this crate can refuse.
///
/// Every variant carries the numbers that explain it. Forces are in newtons,
/// angles in **degrees** (these are for people to read), times in seconds and
/// lengths in the caller's unit.
///
/// It serializes with an `error` tag, e.g.
/// `{"error":"force_too_small","force":0.4,"min_force":1.0}`.
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize, Deserialize)]
#[serde(tag = "error", rename_all = "snake_case")]
#[non_exhaustive]
pub enum AcquireError {
    /// Malformed input text.
    #[error(transparent)]
    Parse(#[from] ParseError),

    /// A parameter is out of range.
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter's name.
        name: String,
        /// What is wrong and what is allowed.
        reason: String,
    },

    /// A value given to a computation is NaN or infinite.
    #[error("non-finite {what} at index {index}")]
    NonFinite {
        /// What the value is (`force`, `moment`, `time`, `reading`, …).
        what: String,
        /// 0-based index of the sample, reading or pose.
        index: usize,
    },

    /// The force is too small for its line of action to be located: the
    /// moment noise divided by the force swamps the point.
    #[error("force {force:.3} N is below the minimum {min_force} N: press harder")]
    ForceTooSmall {
        /// `|F|`, newtons.
        force: f64,
        /// The minimum, newtons.
        min_force: f64,
    },

    /// The force is beyond the range the contact fit computes in
    /// ([`MAX_FORCE`](crate::cop::MAX_FORCE)): its squares, and the
    /// information `|F|²/σ²` the fit sums, would underflow or overflow. No force
    /// plate measures such a force; the column is most likely not in newtons.
    #[error(
        "force {} N is beyond the {} N the contact fit computes in (beyond it the point \
         and its covariance may come out not finite): is the force column in newtons?",
        framereg_core::quote::number(*force),
        framereg_core::quote::number(*max_force)
    )]
    ForceOutOfRange {
        /// `|F|`, newtons.
        force: f64,
        /// The limit, newtons.
        max_force: f64,
    },

    /// The force pulls away from the plate instead of pressing into it.
    #[error(
        "the force does not press into the plate (normal component {normal_force:.3} N); \
         check the plane normal (it points out of the plate, towards the tool) and the \
         sensor's sign convention"
    )]
    NotPressing {
        /// The pressing component of the force, newtons (negative: pulling).
        normal_force: f64,
    },

    /// The force is nearly parallel to the plate, so the contact point along the
    /// plate is ill-conditioned (errors grow as `1 / sin(angle)`).
    #[error(
        "the force is {angle_deg:.2}° from the plate, below the minimum {min_angle_deg}°: \
         the contact point is ill-conditioned; press more squarely"
    )]
    ForceNearlyParallel {
        /// The angle between the force and the plate, degrees (90 = a square press).
        angle_deg: f64,
        /// The minimum accepted, degrees.
        min_angle_deg: f64,
    },

    /// No sample of a wrench stream presses into the plate with at least the
    /// contact force.
    #[error(
        "no contact found in {samples} samples: the largest pressing force is \
         {max_pressing_force:.3} N, the contact threshold {contact_force} N"
    )]
    NoContact {
        /// Samples in the stream.
        samples: usize,
        /// The largest pressing force seen, newtons (0 for an empty stream).
        max_pressing_force: f64,
        /// The contact threshold, newtons.
        contact_force: f64,
    },

    /// A contact kept too few samples after the transient and quality rejection.
    #[error(
        "contact {contact} ({start_time} s to {end_time} s) kept {kept} of {samples} samples, \
         {required} required (the rest were transient, too weak or too oblique)"
    )]
    TooFewContactSamples {
        /// 0-based index of the contact in the stream.
        contact: usize,
        /// Time of the first sample in contact, seconds.
        start_time: f64,
        /// Time of the last sample in contact, seconds.
        end_time: f64,
        /// Samples in contact.
        samples: usize,
        /// Samples kept.
        kept: usize,
        /// Samples required.
        required: usize,
    },

    /// Sample times of a wrench stream that do not increase.
    #[error("time goes backwards at sample {index}: {time} s after {previous} s")]
    TimeNotIncreasing {
        /// 0-based index of the sample.
        index: usize,
        /// The previous sample's time.
        previous: f64,
        /// This sample's time.
        time: f64,
    },

    /// A noise model whose covariance is not symmetric positive definite.
    #[error("the sensor noise covariance is not symmetric positive definite: {reason}")]
    InvalidNoise {
        /// What is wrong.
        reason: String,
    },

    /// Fewer readings than needed.
    #[error("need at least {required} readings, got {got}")]
    TooFewReadings {
        /// The minimum.
        required: usize,
        /// How many were given (or kept after rejection).
        got: usize,
    },

    /// A stream holds no samples.
    #[error("the {stream} stream is empty")]
    EmptyStream {
        /// Which stream.
        stream: Stream,
    },

    /// Time association needs timestamps, and a stream has none (a KITTI file).
    #[error("the {stream} stream has no timestamps; KITTI files are matched line by line")]
    MissingTimestamps {
        /// Which stream.
        stream: Stream,
    },

    /// Streams matched by index differ in length.
    #[error(
        "the estimate has {estimate} poses and the reference {reference}; streams matched \
         line by line must have the same number"
    )]
    LengthMismatch {
        /// Poses in the estimate.
        estimate: usize,
        /// Poses in the reference.
        reference: usize,
    },

    /// Two time-stamped streams share no sample within the tolerance.
    #[error(
        "no timestamps match within {max_diff} s (offset {offset} s): the estimate spans \
         {estimate_start} s to {estimate_end} s, the reference {reference_start} s to \
         {reference_end} s"
    )]
    NoMatches {
        /// The tolerance, seconds.
        max_diff: f64,
        /// The offset added to the estimate's times, seconds.
        offset: f64,
        /// First estimate time, seconds.
        estimate_start: f64,
        /// Last estimate time, seconds.
        estimate_end: f64,
        /// First reference time, seconds.
        reference_start: f64,
        /// Last reference time, seconds.
        reference_end: f64,
    },

    /// Robot poses and world points whose ids do not pair up.
    #[error("{what}")]
    Unpaired {
        /// Which ids are missing on which side (or the two counts).
        what: String,
    },
}

impl AcquireError {
    /// Shorthand for [`AcquireError::InvalidParameter`].
    ///
    /// ```
    /// use framereg_acquire::AcquireError;
    /// let err = AcquireError::invalid_parameter("max_diff", "must be >= 0, got -1");
    /// assert_eq!(err.to_string(), "invalid parameter `max_diff`: must be >= 0, got -1");
    /// ```
    pub fn invalid_parameter(name: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::InvalidParameter {
            name: name.into(),
            reason: reason.into(),
        }
    }

    /// The location in the input text, for a [`AcquireError::Parse`].
    pub fn parse_error(&self) -> Option<&ParseError> {
        match self {
            AcquireError::Parse(error) => Some(error),
            _ => None,
        }
    }
}

/// Checks that a parameter is finite and positive (`> 0`).
pub(crate) fn require_positive(name: &str, value: f64) -> Result<(), AcquireError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(AcquireError::invalid_parameter(
            name,
            format!("must be finite and > 0, got {}", quote::number(value)),
        ))
    }
}

/// Checks that a parameter is finite and non-negative (`>= 0`).
pub(crate) fn require_non_negative(name: &str, value: f64) -> Result<(), AcquireError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(AcquireError::invalid_parameter(
            name,
            format!("must be finite and >= 0, got {}", quote::number(value)),
        ))
    }
}

/// Checks that a parameter is finite.
pub(crate) fn require_finite(name: &str, value: f64) -> Result<(), AcquireError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(AcquireError::invalid_parameter(
            name,
            format!("must be finite, got {}", quote::number(value)),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_error_display_has_line_column_and_name() {
        let err =
            ParseError::at_field(7, 3, "ty", ParseErrorKind::NonFinite { text: "nan".into() });
        assert_eq!(
            err.to_string(),
            "line 7, column 3 (ty): not a finite number: \"nan\""
        );
        let unnamed =
            ParseError::at_field(7, 3, "", ParseErrorKind::NotANumber { text: "a".into() });
        assert_eq!(unnamed.to_string(), "line 7, column 3: not a number: \"a\"");
    }

    #[test]
    fn field_count_mentions_the_id_alternative() {
        let kind = ParseErrorKind::WrongFieldCount {
            expected: 6,
            id_allowed: true,
            got: 4,
        };
        assert_eq!(
            kind.to_string(),
            "expected 6 fields (or 7 with a leading id), got 4"
        );
    }

    #[test]
    fn parse_errors_convert_and_are_found_again() {
        let err: AcquireError = ParseError::whole(ParseErrorKind::Empty).into();
        assert_eq!(err.parse_error().unwrap().kind, ParseErrorKind::Empty);
        assert_eq!(err.to_string(), "no data lines");
        assert!(
            AcquireError::invalid_parameter("a", "b")
                .parse_error()
                .is_none()
        );
    }

    #[test]
    fn parameter_checks() {
        assert!(require_positive("x", 1.0).is_ok());
        assert!(require_positive("x", 0.0).is_err());
        assert!(require_positive("x", f64::NAN).is_err());
        assert!(require_non_negative("x", 0.0).is_ok());
        assert!(require_non_negative("x", -1e-300).is_err());
        assert!(require_finite("x", f64::INFINITY).is_err());
    }
}
