//! The committed data sets under `datasets/` are exactly what the generator
//! makes from their seed (regenerate with the command in each metadata.json).

use std::path::PathBuf;

use framereg_sim::files::{FILE_NAMES, render};
use framereg_sim::scenarios::{SCENARIOS, generate};

fn dataset_dir(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../datasets")
        .join(name)
}

#[test]
fn regenerating_every_committed_scenario_gives_the_same_bytes() {
    for info in &SCENARIOS {
        let scenario = generate(info.name, info.default_seed).unwrap();
        let files = render(&scenario);
        assert_eq!(files.iter().map(|f| f.0).collect::<Vec<_>>(), FILE_NAMES);
        for (file, contents) in files {
            let path = dataset_dir(info.name).join(file);
            let committed = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            if committed != contents {
                let line = committed
                    .lines()
                    .zip(contents.lines())
                    .position(|(a, b)| a != b)
                    .map_or(0, |i| i + 1);
                panic!(
                    "{} differs from the generator at line {line}; regenerate with \
                     `framereg simulate --scenario {} -o datasets/{}`",
                    path.display(),
                    info.name,
                    info.name
                );
            }
        }
    }
}

#[test]
fn every_scenario_has_a_committed_data_set_and_every_data_set_a_scenario() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../datasets");
    let mut committed: Vec<String> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| e.path().is_dir())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    committed.sort();
    let mut names: Vec<String> = SCENARIOS.iter().map(|s| s.name.to_string()).collect();
    names.sort();
    assert_eq!(committed, names);
    for name in ["second-cell", "planar-floor", "laser-tracker-m"] {
        assert!(names.iter().any(|n| n == name), "{name}");
    }
}

#[test]
fn the_files_hold_every_record_and_only_finite_numbers() {
    let scenario = generate("paper", 5).unwrap();
    let files = render(&scenario);
    let lines = |name: &str| {
        files
            .iter()
            .find(|f| f.0 == name)
            .unwrap()
            .1
            .lines()
            .count()
    };
    assert_eq!(lines("pairs.csv"), 1 + 2 * 9);
    assert_eq!(lines("sites.csv"), 1 + 64);
    assert_eq!(lines("verification.csv"), 1 + 12);
    for (name, contents) in &files {
        assert!(
            !contents.contains("NaN") && !contents.contains("inf"),
            "{name}"
        );
        if name.ends_with(".json") {
            serde_json::from_str::<serde_json::Value>(contents).unwrap();
        } else {
            let width = contents.lines().next().unwrap().split(',').count();
            assert!(
                contents.lines().all(|l| l.split(',').count() == width),
                "{name}"
            );
        }
    }
}
