//! Output: JSON rendering, standard output, and atomic file writes.
//!
//! Files named with `-o` are written atomically: the content goes to a hidden
//! temporary file in the same directory, is flushed to disk, and is then renamed
//! over the destination. A failure at any step removes the temporary file, so the
//! destination either keeps its old content (or does not exist) or has the whole
//! new content — never half of it.

use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::Serialize;

use super::csv_input::is_stdin;
use super::error::CliError;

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

/// Writes `contents` to `path` atomically (temporary file in the same directory,
/// then rename).
///
/// # Errors
/// Any I/O failure; the destination is then untouched and no temporary file is
/// left behind.
pub fn write_atomically(path: &Path, contents: &[u8]) -> Result<(), CliError> {
    let temporary = temporary_path(path).map_err(|e| CliError::write(path, e))?;
    let result = write_then_rename(&temporary, path, contents);
    if result.is_err() {
        let _ = fs::remove_file(&temporary);
    }
    result.map_err(|e| CliError::write(path, e))
}

fn write_then_rename(temporary: &Path, path: &Path, contents: &[u8]) -> io::Result<()> {
    let mut file: File = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(temporary)?;
    file.write_all(contents)?;
    file.sync_all()?;
    drop(file);
    fs::rename(temporary, path)
}

/// A fresh hidden file name next to `path`: `.NAME.tmp-PID-N`.
fn temporary_path(path: &Path) -> io::Result<PathBuf> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let file_name = path.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            "the output path does not name a file",
        )
    })?;
    if path.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "the output path is a directory",
        ));
    }
    let mut name = std::ffi::OsString::from(".");
    name.push(file_name);
    name.push(format!(
        ".tmp-{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    Ok(path.with_file_name(name))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch_dir(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "framereg-output-{tag}-{}-{:?}",
            std::process::id(),
            std::thread::current().id()
        ));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn atomic_write_replaces_and_leaves_no_temporary() {
        let dir = scratch_dir("replace");
        let path = dir.join("out.json");
        write_atomically(&path, b"first").unwrap();
        write_atomically(&path, b"second").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second");
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn atomic_write_into_missing_directory_fails_cleanly() {
        let dir = scratch_dir("missing");
        let path = dir.join("no-such-dir").join("out.json");
        let error = write_atomically(&path, b"x").unwrap_err();
        assert!(error.to_string().contains("no file was written"), "{error}");
        assert!(!path.exists());
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 0);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn writing_onto_a_directory_fails() {
        let dir = scratch_dir("isdir");
        assert!(write_atomically(&dir, b"x").is_err());
        fs::remove_dir_all(&dir).unwrap();
    }
}
