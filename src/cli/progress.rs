//! A progress indicator on standard error for work that takes more than about
//! a second (indicatif): reading a file of millions of pairs, `local --zones
//! auto`, a cone-program fit of many pairs.
//!
//! The indicator stays hidden for its first [`SHOW_AFTER`] (or the
//! milliseconds in the environment variable `FRAMEREG_PROGRESS_AFTER_MS`, which
//! the tests set to 0), so quick runs print nothing, and always when standard error is not a terminal, so logs and pipes
//! get no control characters. It is cleared when the work ends.

use std::io::IsTerminal;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// How long work runs before its indicator appears.
pub const SHOW_AFTER: Duration = Duration::from_secs(1);

/// How long work runs before its indicator appears: `FRAMEREG_PROGRESS_AFTER_MS`
/// when set to a whole number, else [`SHOW_AFTER`].
fn show_after() -> Duration {
    std::env::var("FRAMEREG_PROGRESS_AFTER_MS")
        .ok()
        .and_then(|ms| ms.trim().parse().ok())
        .map_or(SHOW_AFTER, Duration::from_millis)
}

/// Whether an indicator is drawn: on a terminal, after [`SHOW_AFTER`].
pub fn visible(stderr_terminal: bool, elapsed: Duration, after: Duration) -> bool {
    stderr_terminal && elapsed >= after
}

/// A running indicator; dropping it clears it.
pub struct Progress {
    bar: ProgressBar,
    done: Arc<AtomicBool>,
    watcher: Option<JoinHandle<()>>,
}

impl Progress {
    /// Starts an indicator saying `message` (a spinner with the elapsed time
    /// and, once [`Progress::set_position`] is called, a count of `unit`s).
    pub fn start(message: impl Into<String>, unit: &str) -> Self {
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
        let template = format!("{{spinner}} {{msg}} {{pos}} {unit} ({{elapsed}})");
        if let Ok(style) = ProgressStyle::with_template(&template) {
            bar.set_style(style);
        }
        bar.set_message(message.into());
        let done = Arc::new(AtomicBool::new(false));
        let watcher = std::io::stderr().is_terminal().then(|| {
            let (bar, done) = (bar.clone(), Arc::clone(&done));
            std::thread::spawn(move || {
                let start = Instant::now();
                let after = show_after();
                while !done.load(Ordering::Relaxed) {
                    if visible(true, start.elapsed(), after) {
                        bar.set_draw_target(ProgressDrawTarget::stderr());
                        bar.enable_steady_tick(Duration::from_millis(120));
                        return;
                    }
                    std::thread::sleep(Duration::from_millis(20));
                }
            })
        });
        Self { bar, done, watcher }
    }

    /// How many units are done.
    pub fn set_position(&self, position: u64) {
        self.bar.set_position(position);
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.done.store(true, Ordering::Relaxed);
        if let Some(watcher) = self.watcher.take() {
            let _ = watcher.join();
        }
        self.bar.finish_and_clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hidden_off_a_terminal_and_for_quick_work() {
        assert!(!visible(false, Duration::from_secs(60), SHOW_AFTER));
        assert!(!visible(true, Duration::from_millis(300), SHOW_AFTER));
        assert!(visible(true, Duration::from_millis(1500), SHOW_AFTER));
    }

    #[test]
    fn an_indicator_ends_cleanly() {
        let progress = Progress::start("test", "pairs");
        progress.set_position(3);
        drop(progress);
    }
}
