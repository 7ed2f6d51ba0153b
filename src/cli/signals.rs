//! SIGINT and SIGTERM while an output file is being written: the temporary file
//! is removed and the process then dies of the signal as it would have without a
//! handler (the shell reports 130 for SIGINT, 143 for SIGTERM).
//!
//! The handler is installed the first time a temporary file is registered
//! ([`PendingTemporary::register`]); commands that write no file keep the
//! default signal behaviour. The handler runs on its own thread (signal-hook's
//! iterator), so nothing is done inside the asynchronous signal context itself.
//!
//! The rename of a finished temporary file and the handler's clean-up take the
//! same lock ([`PendingTemporary::commit`]): a signal arriving during the rename
//! either finds the file still pending (and removes it, so the destination keeps
//! its old content) or finds it already renamed (and the destination has the
//! whole new content).

use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, OnceLock};

use signal_hook::consts::{SIGINT, SIGTERM};
use signal_hook::iterator::Signals;

/// The temporary files being written right now.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Whether the handler thread was started (and whether that succeeded).
static INSTALLED: OnceLock<Result<(), String>> = OnceLock::new();

fn pending() -> MutexGuard<'static, Vec<PathBuf>> {
    // A panic while holding the lock leaves a list that is still valid.
    PENDING
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Starts the handler thread once. An error (no thread, no signal pipe) is
/// returned to the writer, which then refuses to write rather than leave a
/// temporary file that a signal would orphan.
fn install() -> io::Result<()> {
    INSTALLED
        .get_or_init(|| {
            let mut signals = Signals::new([SIGINT, SIGTERM]).map_err(|e| e.to_string())?;
            std::thread::Builder::new()
                .name("framereg-signals".into())
                .spawn(move || {
                    if let Some(signal) = signals.forever().next() {
                        remove_pending_and_die(signal);
                    }
                })
                .map(drop)
                .map_err(|e| e.to_string())
        })
        .clone()
        .map_err(io::Error::other)
}

/// Removes every pending temporary file, then dies of `signal`. The lock is
/// kept to the end, so no rename can happen after the clean-up.
fn remove_pending_and_die(signal: i32) -> ! {
    let files = pending();
    for file in files.iter() {
        let _ = fs::remove_file(file);
    }
    // The default action of SIGINT and SIGTERM is to terminate: restore it and
    // raise the signal again, so the parent sees the signal itself.
    let _ = signal_hook::low_level::emulate_default_handler(signal);
    // Not reached unless the default action could not be restored.
    std::process::exit(128 + signal);
}

/// A temporary file registered for removal on SIGINT/SIGTERM until it is
/// committed (renamed into place) or dropped (removed).
pub struct PendingTemporary {
    path: PathBuf,
    committed: bool,
}

impl PendingTemporary {
    /// Registers `path` (not yet created) and installs the handler if needed.
    ///
    /// # Errors
    /// The handler could not be installed.
    pub fn register(path: PathBuf) -> io::Result<Self> {
        install()?;
        pending().push(path.clone());
        Ok(Self {
            path,
            committed: false,
        })
    }

    /// The temporary file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Renames the temporary file to `destination` under the handler's lock, and
    /// unregisters it.
    ///
    /// # Errors
    /// The rename failed; the temporary file is then removed (by the drop).
    pub fn commit(mut self, destination: &Path) -> io::Result<()> {
        let mut files = pending();
        fs::rename(&self.path, destination)?;
        files.retain(|file| file != &self.path);
        self.committed = true;
        Ok(())
    }
}

impl Drop for PendingTemporary {
    /// An uncommitted temporary file (a failed write) is removed.
    fn drop(&mut self) {
        if self.committed {
            return;
        }
        let mut files = pending();
        let _ = fs::remove_file(&self.path);
        files.retain(|file| file != &self.path);
    }
}
