//! The command-line tool's error type and exit statuses.
//!
//! Every error says *what* is wrong and *where*: the file, the line, the column
//! (number and header name) and, for registration errors, the pair index together
//! with the line it came from. Exit statuses: [`EXIT_DATA`] for bad data, files
//! and failed estimates, [`EXIT_USAGE`] for a command line that cannot be acted on
//! (clap's own usage errors exit with the same status).

use framereg_core::quote;
use std::fmt;
use std::path::{Path, PathBuf};

use framereg_acquire::{AcquireError, ParseError, ParseErrorKind};
use framereg_fusion::FusionError;

/// Exit status for bad input data, unreadable or unwritable files and failed
/// estimates.
pub const EXIT_DATA: u8 = 1;
/// Exit status for a command line that cannot be acted on (unknown method,
/// malformed `--param`, bad `--pose` text ...), the same as clap's usage errors.
pub const EXIT_USAGE: u8 = 2;

/// Where in an input file something was found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file as the user named it (`<stdin>` for `-`).
    pub file: String,
    /// 1-based line number, when the problem is on one line.
    pub line: Option<usize>,
    /// 1-based column (field) number and the column's header name, when the
    /// problem is in one field.
    pub column: Option<(usize, String)>,
}

impl Location {
    /// A whole-file location.
    pub fn file(file: &str) -> Self {
        Self {
            file: file.to_string(),
            line: None,
            column: None,
        }
    }

    /// A location on one line.
    pub fn line(file: &str, line: usize) -> Self {
        Self {
            file: file.to_string(),
            line: Some(line),
            column: None,
        }
    }

    /// A location in one field of one line.
    pub fn field(file: &str, line: usize, column: usize, name: &str) -> Self {
        Self {
            file: file.to_string(),
            line: Some(line),
            column: Some((column, name.to_string())),
        }
    }

    /// Where a [`ParseError`] of `framereg_acquire` points in `file`: its
    /// 1-based line and its 1-based column with the column's name, whichever it
    /// has.
    pub fn from_parse_error(file: &str, error: &ParseError) -> Self {
        Self {
            file: file.to_string(),
            line: error.line,
            column: error
                .column
                .map(|column| (column, error.column_name.clone().unwrap_or_default())),
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.file)?;
        if let Some(line) = self.line {
            write!(f, ", line {line}")?;
        }
        if let Some((column, name)) = &self.column {
            if name.is_empty() {
                write!(f, ", column {column}")?;
            } else {
                write!(f, ", column {column} ({})", quote::name(name))?;
            }
        }
        Ok(())
    }
}

/// Everything the command-line tool can fail with.
#[derive(Debug)]
pub enum CliError {
    /// A command line that parses but cannot be acted on.
    Usage(String),
    /// A file could not be read.
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// An output file could not be written (nothing was left behind).
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// An output that is not a regular file (a device, a FIFO) failed while
    /// being written in place: part of the output may have reached it.
    WriteInPlace {
        /// The output as named.
        path: PathBuf,
        /// Why (ENOSPC on `/dev/full`, EPIPE on a FIFO whose reader left, ...).
        source: std::io::Error,
    },
    /// Bad content in an input file, with its location.
    Input {
        /// Where.
        location: Location,
        /// What.
        message: String,
    },
    /// A registration (or another computation) failed on valid-looking input.
    Failed(String),
}

impl CliError {
    /// A usage error.
    pub fn usage(message: impl Into<String>) -> Self {
        Self::Usage(message.into())
    }

    /// An input error at `location`.
    pub fn input(location: Location, message: impl Into<String>) -> Self {
        Self::Input {
            location,
            message: message.into(),
        }
    }

    /// A read error on `path`.
    pub fn read(path: &Path, source: std::io::Error) -> Self {
        Self::Read {
            path: path.to_path_buf(),
            source,
        }
    }

    /// A write error on `path`.
    pub fn write(path: &Path, source: std::io::Error) -> Self {
        Self::Write {
            path: path.to_path_buf(),
            source,
        }
    }

    /// A write error on `path`, a device or FIFO written in place.
    pub fn write_in_place(path: &Path, source: std::io::Error) -> Self {
        Self::WriteInPlace {
            path: path.to_path_buf(),
            source,
        }
    }

    /// Malformed text in `file`, located by `framereg_acquire`'s [`ParseError`]
    /// (file, line, column and column name).
    pub fn parse(file: &str, error: &ParseError) -> Self {
        let message = match &error.kind {
            ParseErrorKind::Empty => {
                "no data lines (the file holds only blank lines, comments or a header)".to_string()
            }
            kind => kind.to_string(),
        };
        Self::input(Location::from_parse_error(file, error), message)
    }

    /// An error of `framereg_acquire` that concerns data read from `file`:
    /// a [`ParseError`] is located in the file, anything else is prefixed with
    /// the file's name (see [`CliError::acquire`] for the statuses).
    pub fn acquire_in(file: &str, error: AcquireError) -> Self {
        match error {
            AcquireError::Parse(parse) => Self::parse(file, &parse),
            other => match Self::acquire(other) {
                Self::Failed(message) => Self::Failed(format!("{file}: {message}")),
                located => located,
            },
        }
    }

    /// An error of `framereg_acquire` without a file: a bad parameter (or a
    /// malformed command-line value) is a usage error, anything else a failed
    /// computation.
    pub fn acquire(error: AcquireError) -> Self {
        match error {
            AcquireError::Parse(_)
            | AcquireError::InvalidParameter { .. }
            | AcquireError::InvalidNoise { .. } => Self::Usage(error.to_string()),
            other => Self::Failed(other.to_string()),
        }
    }

    /// The process exit status for this error.
    pub fn exit_status(&self) -> u8 {
        match self {
            Self::Usage(_) => EXIT_USAGE,
            _ => EXIT_DATA,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Usage(message) | Self::Failed(message) => f.write_str(message),
            Self::Read { path, source } => write!(f, "cannot read {}: {source}", path.display()),
            Self::Write { path, source } => {
                write!(
                    f,
                    "cannot write {}: {source} (no file was written)",
                    path.display()
                )
            }
            Self::WriteInPlace { path, source } => write!(
                f,
                "cannot write {}: {source} (not a regular file, so it was written in place \
                 and may hold part of the output)",
                path.display()
            ),
            Self::Input { location, message } => write!(f, "{location}: {message}"),
        }
    }
}

impl From<AcquireError> for CliError {
    /// [`CliError::acquire`]; use [`CliError::acquire_in`] when the error is
    /// about a file.
    fn from(error: AcquireError) -> Self {
        Self::acquire(error)
    }
}

impl From<FusionError> for CliError {
    /// An unknown method, a bad parameter or bad weights are usage errors;
    /// anything else (bad data, a failed fit, no convergence) a failed
    /// computation.
    fn from(error: FusionError) -> Self {
        match error {
            FusionError::UnknownMethod { .. }
            | FusionError::InvalidParameter { .. }
            | FusionError::WeightCount { .. }
            | FusionError::BadWeight { .. }
            | FusionError::AllWeightsZero { .. } => Self::Usage(error.to_string()),
            other => Self::Failed(other.to_string()),
        }
    }
}

impl std::error::Error for CliError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Read { source, .. }
            | Self::Write { source, .. }
            | Self::WriteInPlace { source, .. } => Some(source),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn location_formats_file_line_and_column() {
        assert_eq!(Location::file("a.csv").to_string(), "a.csv");
        assert_eq!(Location::line("a.csv", 3).to_string(), "a.csv, line 3");
        assert_eq!(
            Location::field("a.csv", 3, 2, "src_y").to_string(),
            "a.csv, line 3, column 2 (src_y)"
        );
    }

    #[test]
    fn acquire_parse_errors_map_onto_locations() {
        let field =
            ParseError::at_field(7, 3, "ty", ParseErrorKind::NotANumber { text: "x".into() });
        assert_eq!(
            CliError::parse("t.txt", &field).to_string(),
            "t.txt, line 7, column 3 (ty): not a number: \"x\""
        );
        let unnamed =
            ParseError::at_field(2, 4, "", ParseErrorKind::NonFinite { text: "nan".into() });
        assert_eq!(
            Location::from_parse_error("t.txt", &unnamed).to_string(),
            "t.txt, line 2, column 4"
        );
        let line = ParseError::at_line(
            3,
            ParseErrorKind::WrongFieldCount {
                expected: 8,
                id_allowed: false,
                got: 7,
            },
        );
        assert_eq!(
            CliError::acquire_in("t.txt", AcquireError::from(line)).to_string(),
            "t.txt, line 3: expected 8 fields, got 7"
        );
        let empty = CliError::parse("t.txt", &ParseError::whole(ParseErrorKind::Empty));
        assert!(
            empty.to_string().starts_with("t.txt: no data lines"),
            "{empty}"
        );
        assert_eq!(empty.exit_status(), EXIT_DATA);
    }

    #[test]
    fn acquire_errors_have_statuses() {
        let bad = AcquireError::invalid_parameter("max_diff", "must be >= 0, got -1");
        assert_eq!(CliError::from(bad.clone()).exit_status(), EXIT_USAGE);
        assert_eq!(CliError::acquire_in("a", bad).exit_status(), EXIT_USAGE);
        let failed = CliError::acquire_in(
            "a.csv",
            AcquireError::Unpaired {
                what: "ids x".into(),
            },
        );
        assert_eq!(failed.to_string(), "a.csv: ids x");
        assert_eq!(failed.exit_status(), EXIT_DATA);
    }

    #[test]
    fn fusion_errors_have_statuses() {
        let weight = CliError::from(FusionError::BadWeight {
            index: 1,
            weight: -1.0,
        });
        assert_eq!(weight.exit_status(), EXIT_USAGE);
        let empty = CliError::from(FusionError::Empty {
            what: "registrations".into(),
        });
        assert_eq!(empty.exit_status(), EXIT_DATA);
    }

    #[test]
    fn usage_errors_exit_with_two() {
        assert_eq!(CliError::usage("x").exit_status(), EXIT_USAGE);
        assert_eq!(CliError::Failed("x".into()).exit_status(), EXIT_DATA);
    }
}
