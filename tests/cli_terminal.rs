//! The command line as a terminal user meets it: shell completions, the
//! progress indicator (only on a terminal), and each warning printed once when
//! standard output and standard error are the same terminal. The terminal runs
//! go through `script(1)`, which gives the binary a pseudo-terminal; where it is
//! missing those checks are skipped with a note on standard error.

mod common;

use std::path::Path;
use std::process::Command;

use common::pairs::{csv, exact_pairs};
use common::{Scratch, assert_mentions, assert_success, framereg, p, stderr, stdout};

#[test]
fn completions_cover_every_shell_and_subcommand() {
    for shell in ["bash", "zsh", "fish", "powershell"] {
        let output = framereg(&["completions", shell]);
        assert_success(&output);
        let script = stdout(&output);
        assert_mentions(&script, &["framereg", "register", "completions", "unit"]);
        // The unit's values are completed.
        assert!(script.contains("um"), "{shell}: {script}");
    }
    let output = framereg(&["completions", "tcsh"]);
    assert_eq!(output.status.code(), Some(2));
}

/// The transcript of `args` run on a pseudo-terminal, or `None` without `script`.
fn on_terminal(args: &[&str], progress_after_ms: &str) -> Option<String> {
    if !Path::new("/usr/bin/script").exists() && !Path::new("/bin/script").exists() {
        eprintln!("no script(1): the terminal checks are skipped");
        return None;
    }
    let mut line = shell_quote(env!("CARGO_BIN_EXE_framereg"));
    for arg in args {
        line.push(' ');
        line.push_str(&shell_quote(arg));
    }
    let output = Command::new("script")
        .args(["-qec", &line, "/dev/null"])
        .env("FRAMEREG_PROGRESS_AFTER_MS", progress_after_ms)
        .output()
        .unwrap();
    assert_success(&output);
    Some(String::from_utf8_lossy(&output.stdout).into_owned())
}

fn shell_quote(text: &str) -> String {
    format!("'{}'", text.replace('\'', "'\\''"))
}

#[test]
fn a_terminal_sees_each_warning_once() {
    let scratch = Scratch::new("terminal", "once");
    let mut pairs = exact_pairs();
    pairs[2].target.x += 40.0;
    let input = scratch.write("pairs.csv", &csv(&pairs));
    // Piped: the report keeps the warning and standard error has it too.
    let piped = framereg(&["register", p(&input)]);
    assert_mentions(&stderr(&piped), &["warning: distances disagree"]);
    assert_mentions(
        &stdout(&piped),
        &["(also on standard error)", "distances disagree"],
    );
    let Some(transcript) = on_terminal(&["register", p(&input)], "1000") else {
        return;
    };
    assert_eq!(
        transcript.matches("distances disagree").count(),
        1,
        "{transcript}"
    );
    assert!(
        !transcript.contains("also on standard error"),
        "{transcript}"
    );
}

#[test]
fn the_progress_indicator_shows_only_on_a_terminal() {
    let scratch = Scratch::new("terminal", "progress");
    // Enough pairs that reading them outlasts the indicator's first tick.
    let mut text = String::from("src_x,src_y,src_z,dst_x,dst_y,dst_z\n");
    for k in 0..60_000u32 {
        let t = f64::from(k);
        let (x, y, z) = (t % 97.0, (t * 0.37) % 89.0, (t * 0.11) % 83.0);
        text.push_str(&format!(
            "{x},{y},{z},{},{},{}\n",
            x + 600.0,
            y + 150.0,
            z - 20.0
        ));
    }
    let input = scratch.write("pairs.csv", &text);
    let out = scratch.path("cell.json");
    let piped = Command::new(env!("CARGO_BIN_EXE_framereg"))
        .args(["register", p(&input), "--json", "-o", p(&out)])
        .env("FRAMEREG_PROGRESS_AFTER_MS", "0")
        .output()
        .unwrap();
    assert_success(&piped);
    assert_eq!(stderr(&piped), "", "no indicator off a terminal");
    let Some(transcript) = on_terminal(&["register", p(&input), "--json", "-o", p(&out)], "0")
    else {
        return;
    };
    assert!(transcript.contains("pairs ("), "{transcript:?}");
}
