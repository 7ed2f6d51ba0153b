//! `framereg simulate`: lists the scenarios, writes one in the datasets/
//! layout, and never leaves a half-written directory.

use std::fs;

mod common;
use common::{Scratch, assert_mentions, assert_success, framereg, stderr, stdout};

#[test]
fn list_names_every_scenario() {
    let out = framereg(&["simulate", "--list"]);
    assert_success(&out);
    assert!(stdout(&out).starts_with("paper "), "{}", stdout(&out));
    for name in ["second-cell", "planar-floor", "laser-tracker-m"] {
        assert!(
            stdout(&out)
                .lines()
                .any(|l| l.starts_with(&format!("{name} "))),
            "{name}: {}",
            stdout(&out)
        );
    }
}

#[test]
fn writes_the_laser_tracker_cell_in_metres_as_committed() {
    let scratch = Scratch::new("cli_simulate", "tracker");
    let dir = scratch.path("laser-tracker-m");
    let out = framereg(&[
        "simulate",
        "--scenario",
        "laser-tracker-m",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert_success(&out);
    let metadata = fs::read_to_string(dir.join("metadata.json")).unwrap();
    assert!(metadata.contains("\"unit\": \"m\""), "{metadata}");
    let committed =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("datasets/laser-tracker-m");
    assert_eq!(
        fs::read_to_string(dir.join("pairs.csv")).unwrap(),
        fs::read_to_string(committed.join("pairs.csv")).unwrap()
    );
}

#[test]
fn writes_the_paper_scenario_as_the_committed_files() {
    let scratch = Scratch::new("cli_simulate", "paper");
    let dir = scratch.path("paper");
    let out = framereg(&[
        "simulate",
        "--scenario",
        "paper",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert_success(&out);
    let committed = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("datasets/paper");
    for file in [
        "pairs.csv",
        "sites.csv",
        "verification.csv",
        "truth.json",
        "metadata.json",
    ] {
        assert_eq!(
            fs::read_to_string(dir.join(file)).unwrap(),
            fs::read_to_string(committed.join(file)).unwrap(),
            "{file}"
        );
    }
    // Writing again replaces the scenario's own files; another seed differs.
    let out = framereg(&[
        "simulate",
        "--scenario",
        "paper",
        "--seed",
        "7",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert_success(&out);
    let pairs = fs::read_to_string(dir.join("pairs.csv")).unwrap();
    assert_ne!(
        pairs,
        fs::read_to_string(committed.join("pairs.csv")).unwrap()
    );
    assert!(
        fs::read_to_string(dir.join("metadata.json"))
            .unwrap()
            .contains("\"seed\": 7")
    );
}

#[test]
fn bad_requests_fail_and_leave_nothing_behind() {
    let scratch = Scratch::new("cli_simulate", "bad");
    let dir = scratch.path("out");
    let out = framereg(&[
        "simulate",
        "--scenario",
        "nope",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert_mentions(&stderr(&out), &["nope", "paper"]);
    assert!(!dir.exists());

    // A directory holding other files is not overwritten, and stays as it was.
    fs::create_dir_all(&dir).unwrap();
    fs::write(dir.join("notes.txt"), "mine").unwrap();
    let out = framereg(&[
        "simulate",
        "--scenario",
        "paper",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert_mentions(&stderr(&out), &["notes.txt"]);
    let left: Vec<_> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, ["notes.txt"]);
    // No staging directory is left beside it either.
    let siblings: Vec<_> = fs::read_dir(&scratch.dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(siblings, ["out"]);

    // A destination that cannot be created is a write error (status 1), with nothing written.
    let blocker = scratch.write("file", "x");
    let inside = blocker.join("sub");
    let out = framereg(&[
        "simulate",
        "--scenario",
        "paper",
        "-o",
        inside.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(!inside.exists());

    // --list takes no other options; --scenario needs -o.
    assert_eq!(
        framereg(&["simulate", "--list", "--scenario", "paper"])
            .status
            .code(),
        Some(2)
    );
    assert_eq!(
        framereg(&["simulate", "--scenario", "paper"]).status.code(),
        Some(2)
    );
}
