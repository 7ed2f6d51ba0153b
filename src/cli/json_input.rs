//! JSON input files other than registration files (fusion models) read with
//! located errors: a syntax or shape error names the file, the line and the
//! column, as the CSV reader does. Registration files have their own reader with
//! the schema's checks ([`registration_file::load`](super::registration_file::load)).

use std::path::Path;

use framereg_core::quote;
use serde::de::DeserializeOwned;

use super::csv_input::{display_name, read_text};
use super::error::{CliError, Location};

/// Reads `path` (`-` for standard input) and parses it as a `T`; `what` names the
/// kind of file in the message ("a fusion model file").
///
/// # Errors
/// An unreadable file, or JSON that does not parse as a `T`: `not WHAT: …` at the
/// line and column serde reports (the file alone when it reports none).
pub fn read_json<T: DeserializeOwned>(path: &Path, what: &str) -> Result<T, CliError> {
    let name = display_name(path);
    let text = read_text(path)?;
    serde_json::from_str(&text).map_err(|error| {
        let location = if error.line() > 0 {
            Location::field(&name, error.line(), error.column(), "")
        } else {
            Location::file(&name)
        };
        // serde appends the position, which the location already gives.
        let message = error.to_string();
        let suffix = format!(" at line {} column {}", error.line(), error.column());
        let message = message.strip_suffix(&suffix).unwrap_or(&message);
        CliError::input(location, format!("not {what}: {}", quote::message(message)))
    })
}
