//! Output: JSON rendering, standard output and warnings. Files named with `-o`
//! are written by [`write_atomically`] (see [`file_output`](super::file_output)):
//! never half-written, links followed, devices written in place.

use std::io::{self, Write};
use std::path::Path;

use serde::Serialize;

use super::csv_input::is_stdin;
use super::error::CliError;
pub use super::file_output::write_atomically;

/// Renders `value` as pretty-printed JSON with a final newline.
///
/// Floating-point numbers are written in the shortest form that parses back to
/// the same `f64` (serde_json's `ryu` output; the workspace builds serde_json with
/// `float_roundtrip`, so reading them back is exact too).
///
/// # Errors
/// A value that cannot be represented in JSON (a map with non-string keys).
pub fn to_json<T: Serialize + ?Sized>(value: &T) -> Result<String, CliError> {
    let mut text = serde_json::to_string_pretty(value)
        .map_err(|e| CliError::Failed(format!("cannot render JSON: {e}")))?;
    text.push('\n');
    Ok(text)
}

/// Writes `text` to standard output.
///
/// # Errors
/// A write error other than a closed pipe (a reader such as `head` that stops
/// early is not an error).
pub fn print(text: &str) -> Result<(), CliError> {
    let mut stdout = io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() != io::ErrorKind::BrokenPipe => {
            Err(CliError::write(Path::new("<stdout>"), e))
        }
        _ => Ok(()),
    }
}

/// Writes one `warning: ...` line per message to standard error.
pub fn warn(messages: &[String]) {
    let mut stderr = io::stderr().lock();
    for message in messages {
        // Nothing sensible can be done when standard error is gone.
        let _ = writeln!(stderr, "warning: {message}");
    }
}

/// The end of a readable report: every warning, as [`warn`] writes it to standard
/// error (so that a report redirected to a file keeps them); nothing when there
/// is none.
pub fn warnings_section(messages: &[String]) -> String {
    if messages.is_empty() {
        return String::new();
    }
    let plural = if messages.len() == 1 { "" } else { "s" };
    let mut out = format!(
        "\n{} warning{plural} (also on standard error):\n",
        messages.len()
    );
    for message in messages {
        out.push_str(&format!("  - {message}\n"));
    }
    out
}

/// A usage error when `-o` names one of the input files (the same file after
/// resolving links and relative paths; an output that does not exist yet is
/// none), or when two inputs are both standard input. Each input comes with the
/// argument that named it (`--robot`, `PAIRS`), for the message. Every command
/// that reads files and writes `-o` checks here first, so that nothing is read
/// before a refusal.
pub fn check_files(inputs: &[(&str, &Path)], output: Option<&Path>) -> Result<(), CliError> {
    let stdin: Vec<&str> = inputs
        .iter()
        .filter(|(_, path)| is_stdin(path))
        .map(|(flag, _)| *flag)
        .collect();
    if stdin.len() > 1 {
        return Err(CliError::usage(format!(
            "{} cannot both read standard input (`-`); name a file for one of them",
            stdin.join(" and ")
        )));
    }
    let Some((output, Ok(out))) = output.map(|output| (output, output.canonicalize())) else {
        return Ok(());
    };
    for (flag, path) in inputs {
        if path.canonicalize().is_ok_and(|p| p == out) {
            return Err(CliError::usage(format!(
                "-o {} would overwrite the input file of {flag}; choose another output file",
                output.display()
            )));
        }
    }
    Ok(())
}
