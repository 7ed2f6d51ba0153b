//! Writing `-o` files so that an interrupted or failed write never damages the
//! destination.
//!
//! - **A regular file, or a name that does not exist yet:** the content goes to
//!   a temporary file in the same directory, named `.NAME.framereg-tmp.PID.N`,
//!   which is flushed to disk (`fsync`) and then renamed over `NAME`. The
//!   replaced file's permissions are kept. A failure at any step, SIGINT or
//!   SIGTERM (see [`signals`](super::signals)) removes the temporary file, so the
//!   destination either keeps its old content (or does not exist) or has the
//!   whole new content. Only SIGKILL or a power loss can leave a temporary file
//!   behind; its name says what it is, and it can be deleted.
//! - **A symbolic link:** the link is followed (through every level) and the
//!   file it points to is replaced as above; the link itself stays.
//! - **A device, FIFO or socket** (`/dev/null`, a named pipe, `/dev/stdout`
//!   on a terminal or a pipe): written in place, without a temporary file or a
//!   rename, so a device node stays a device node; a write error such as ENOSPC
//!   from `/dev/full` is reported.
//! - **A descriptor of the process** (`/dev/stdout`, `/dev/fd/N` or
//!   `/proc/self/fd/N` that the shell redirected to a regular file): written in
//!   place too, into the file as the shell opened it.
//! - **A directory:** an error.

use std::ffi::OsString;
use std::fs::{self, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::error::CliError;
use super::signals::PendingTemporary;

/// The marker in every temporary file name: `.NAME.framereg-tmp.PID.N`.
pub const TEMPORARY_MARKER: &str = ".framereg-tmp.";

/// Symbolic links followed before giving up (Linux's own limit is 40).
const MAX_LINK_HOPS: usize = 40;

/// What `-o` names once links are followed.
#[derive(Debug, PartialEq, Eq)]
enum Destination {
    /// A regular file or a name to create: replaced through a temporary file.
    Replace(PathBuf),
    /// A device, FIFO or socket: written in place.
    InPlace(PathBuf),
}

/// Writes `contents` to `path` as the module documentation says.
///
/// # Errors
/// Any I/O failure: [`CliError::Write`] for a file (untouched, no temporary
/// left), [`CliError::WriteInPlace`] for a device or FIFO.
pub fn write_atomically(path: &Path, contents: &[u8]) -> Result<(), CliError> {
    match destination(path).map_err(|e| CliError::write(path, e))? {
        Destination::Replace(target) => {
            replace(&target, contents).map_err(|e| CliError::write(path, e))
        }
        Destination::InPlace(target) => {
            write_in_place(&target, contents).map_err(|e| CliError::write_in_place(path, e))
        }
    }
}

/// What `path` names: the kernel's view first (it resolves `/dev/stdout` and
/// `/proc/self/fd/N`, whose links name no path), then the link chain to the
/// file to replace.
fn destination(path: &Path) -> io::Result<Destination> {
    match fs::metadata(path) {
        Ok(metadata) if metadata.is_dir() => {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "the output path is a directory",
            ));
        }
        Ok(metadata) if !metadata.is_file() => {
            return Ok(Destination::InPlace(path.to_path_buf()));
        }
        _ => {}
    }
    let resolved = follow_links(path)?;
    // A descriptor of this process (`/dev/stdout` redirected to a file by the
    // shell): write into it as the shell opened it, not beside it.
    if resolved.through_descriptor {
        return Ok(Destination::InPlace(path.to_path_buf()));
    }
    Ok(resolved.destination)
}

/// The end of a link chain, and whether it went through `/proc` or `/dev/fd`.
struct Resolved {
    destination: Destination,
    through_descriptor: bool,
}

/// Follows symbolic links from `path` to what it finally names.
fn follow_links(path: &Path) -> io::Result<Resolved> {
    let mut through_descriptor = false;
    let mut current = path.to_path_buf();
    let resolved = |destination, through_descriptor| {
        Ok(Resolved {
            destination,
            through_descriptor,
        })
    };
    for _ in 0..=MAX_LINK_HOPS {
        let metadata = match fs::symlink_metadata(&current) {
            Ok(metadata) => metadata,
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                return resolved(Destination::Replace(current), through_descriptor);
            }
            Err(e) => return Err(e),
        };
        let kind = metadata.file_type();
        if kind.is_symlink() {
            through_descriptor |= current.starts_with("/proc") || current.starts_with("/dev/fd");
            let target = fs::read_link(&current)?;
            current = match current.parent() {
                Some(parent) if target.is_relative() => parent.join(target),
                _ => target,
            };
        } else if kind.is_dir() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "the output path is a directory",
            ));
        } else if kind.is_file() {
            return resolved(Destination::Replace(current), through_descriptor);
        } else {
            return resolved(Destination::InPlace(current), through_descriptor);
        }
    }
    Err(io::Error::new(
        io::ErrorKind::InvalidInput,
        format!("more than {MAX_LINK_HOPS} levels of symbolic links"),
    ))
}

/// Temporary file, fsync, rename (under the signal handler's lock).
fn replace(target: &Path, contents: &[u8]) -> io::Result<()> {
    let temporary = PendingTemporary::register(temporary_path(target)?)?;
    let mut file = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(temporary.path())?;
    if let Ok(old) = fs::metadata(target) {
        file.set_permissions(old.permissions())?;
    }
    file.write_all(contents)?;
    file.sync_all()?;
    drop(file);
    temporary.commit(target)
}

/// Writes into an existing device, FIFO or descriptor without creating
/// anything. Appending: a descriptor the shell opened with `>>`, or one this
/// process already wrote its report into, keeps what it holds.
fn write_in_place(target: &Path, contents: &[u8]) -> io::Result<()> {
    let mut file = OpenOptions::new().append(true).open(target)?;
    file.write_all(contents)?;
    file.flush()
}

/// A fresh hidden name next to `target`: `.NAME.framereg-tmp.PID.N`.
fn temporary_path(target: &Path) -> io::Result<PathBuf> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let file_name = target.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            "the output path does not name a file",
        )
    })?;
    let mut name = OsString::from(".");
    name.push(file_name);
    name.push(format!(
        "{TEMPORARY_MARKER}{}.{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    Ok(target.with_file_name(name))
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

    #[cfg(unix)]
    #[test]
    fn a_symlink_is_followed_and_its_target_replaced() {
        let dir = scratch_dir("symlink");
        let target = dir.join("real.json");
        fs::write(&target, b"old").unwrap();
        let middle = dir.join("middle");
        let link = dir.join("link.json");
        std::os::unix::fs::symlink("real.json", &middle).unwrap();
        std::os::unix::fs::symlink(&middle, &link).unwrap();
        write_atomically(&link, b"new").unwrap();
        assert!(
            fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert!(
            fs::symlink_metadata(&middle)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(fs::read(&target).unwrap(), b"new");
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 3);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_dangling_symlink_creates_its_target() {
        let dir = scratch_dir("dangling");
        let link = dir.join("link.json");
        std::os::unix::fs::symlink("made.json", &link).unwrap();
        write_atomically(&link, b"made").unwrap();
        assert_eq!(fs::read(dir.join("made.json")).unwrap(), b"made");
        assert!(
            fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_loop_is_an_error() {
        let dir = scratch_dir("loop");
        let a = dir.join("a");
        let b = dir.join("b");
        std::os::unix::fs::symlink(&b, &a).unwrap();
        std::os::unix::fs::symlink(&a, &b).unwrap();
        let error = write_atomically(&a, b"x").unwrap_err();
        assert!(error.to_string().contains("symbolic links"), "{error}");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn permissions_of_the_replaced_file_are_kept() {
        use std::os::unix::fs::PermissionsExt;
        let dir = scratch_dir("mode");
        let path = dir.join("out.json");
        fs::write(&path, b"old").unwrap();
        fs::set_permissions(&path, fs::Permissions::from_mode(0o640)).unwrap();
        write_atomically(&path, b"new").unwrap();
        let mode = fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn dev_full_reports_no_space_and_dev_null_stays_a_device() {
        use std::os::unix::fs::FileTypeExt;
        let error = write_atomically(Path::new("/dev/full"), b"anything").unwrap_err();
        match &error {
            CliError::WriteInPlace { source, .. } => {
                assert_eq!(source.raw_os_error(), Some(28), "ENOSPC expected: {error}")
            }
            other => panic!("expected a write-in-place error, got {other}"),
        }
        write_atomically(Path::new("/dev/null"), b"anything").unwrap();
        let kind = fs::symlink_metadata("/dev/null").unwrap().file_type();
        assert!(kind.is_char_device());
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn descriptors_of_the_process_are_written_in_place() {
        assert_eq!(
            destination(Path::new("/dev/stdout")).unwrap(),
            Destination::InPlace(PathBuf::from("/dev/stdout"))
        );
        assert_eq!(
            destination(Path::new("/dev/null")).unwrap(),
            Destination::InPlace(PathBuf::from("/dev/null"))
        );
    }

    #[test]
    fn temporary_names_are_recognisable() {
        let name = temporary_path(Path::new("/x/out.json")).unwrap();
        let name = name.file_name().unwrap().to_string_lossy().into_owned();
        assert!(name.starts_with(".out.json.framereg-tmp."), "{name}");
    }
}
