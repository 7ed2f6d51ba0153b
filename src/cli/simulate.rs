//! `framereg simulate`: write a simulated work-cell scenario as plain files.

use std::fs;
use std::path::{Path, PathBuf};

use clap::Args;

use framereg_sim::files::{FILE_NAMES, render};
use framereg_sim::scenarios::{SCENARIOS, generate};

use super::error::CliError;
use super::output::print;

pub const LONG_ABOUT: &str = "\
Generate a scenario of the simulated work cell (framereg-sim) and write it in the \
datasets/ layout: pairs.csv (registration point pairs per robot and case), sites.csv \
(evaluation sites: target, commanded, true and measured poses), verification.csv \
(the verification seats), truth.json (each robot's true world_from_robot and error \
budget) and metadata.json (seed, unit, frames, the regeneration command). Lengths \
in the scenario's unit (mm; m for laser-tracker-m, as metadata.json says), angles in \
degrees.

The write is all-or-nothing: the files go to a temporary directory beside DIR, \
which then replaces DIR. An existing DIR is replaced only if it holds nothing but \
these files.";

const AFTER_HELP: &str = "\
Examples:
  framereg simulate --list
  framereg simulate --scenario paper -o datasets/paper
  framereg simulate --scenario paper --seed 7 -o /tmp/paper-7
  framereg simulate --scenario laser-tracker-m -o datasets/laser-tracker-m";

/// Arguments of `framereg simulate`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
pub struct SimulateArgs {
    /// List the scenarios and exit.
    #[arg(long, conflicts_with_all = ["scenario", "seed", "output"])]
    pub list: bool,
    /// The scenario to generate (see --list).
    #[arg(long, value_name = "NAME", required_unless_present = "list")]
    pub scenario: Option<String>,
    /// The seed (default: the scenario's committed seed).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// The directory to write.
    #[arg(
        short = 'o',
        long = "output",
        value_name = "DIR",
        required_unless_present = "list"
    )]
    pub output: Option<PathBuf>,
}

/// Runs `framereg simulate`.
///
/// # Errors
/// An unknown scenario (usage), a generator failure, or a write failure (with
/// nothing left behind).
pub fn run(args: &SimulateArgs) -> Result<(), CliError> {
    if args.list {
        let width = SCENARIOS.iter().map(|s| s.name.len()).max().unwrap_or(0);
        let mut out = String::new();
        for info in &SCENARIOS {
            out.push_str(&format!(
                "{:<width$}  seed {}  {}\n",
                info.name, info.default_seed, info.summary
            ));
        }
        return print(&out);
    }
    let (Some(name), Some(output)) = (&args.scenario, &args.output) else {
        return Err(CliError::usage("--scenario and -o DIR are required"));
    };
    let Some(info) = SCENARIOS.iter().find(|s| s.name == name) else {
        let known: Vec<&str> = SCENARIOS.iter().map(|s| s.name).collect();
        return Err(CliError::usage(format!(
            "no scenario named {name:?}; the scenarios are: {}",
            known.join(", ")
        )));
    };
    let seed = args.seed.unwrap_or(info.default_seed);
    let scenario = generate(name, seed).map_err(|e| CliError::Failed(e.to_string()))?;
    let files = render(&scenario);
    write_all_or_nothing(output, &files)?;
    print(&format!(
        "wrote scenario {name} (seed {seed}) to {}: {}\n",
        output.display(),
        FILE_NAMES.join(", ")
    ))
}

/// Writes `files` into `dir` so that `dir` ends up with all of them or is left
/// as it was.
fn write_all_or_nothing(dir: &Path, files: &[(&str, String)]) -> Result<(), CliError> {
    if dir.exists() {
        let entries = fs::read_dir(dir).map_err(|e| CliError::write(dir, e))?;
        for entry in entries {
            let entry = entry.map_err(|e| CliError::write(dir, e))?;
            let name = entry.file_name();
            if !FILE_NAMES.iter().any(|f| name == *f) {
                return Err(CliError::usage(format!(
                    "{} exists and holds {:?}, which is not a scenario file; \
                     choose an empty or new directory",
                    dir.display(),
                    name
                )));
            }
        }
    }
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scenario".to_string());
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let staging = parent.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = stage_and_swap(dir, &staging, &parent, &name, files);
    if result.is_err() {
        let _ = fs::remove_dir_all(&staging);
    }
    result
}

fn stage_and_swap(
    dir: &Path,
    staging: &Path,
    parent: &Path,
    name: &str,
    files: &[(&str, String)],
) -> Result<(), CliError> {
    fs::create_dir_all(staging).map_err(|e| CliError::write(staging, e))?;
    for (file, contents) in files {
        let path = staging.join(file);
        fs::write(&path, contents).map_err(|e| CliError::write(&path, e))?;
    }
    if dir.exists() {
        let old = parent.join(format!(".{name}.old-{}", std::process::id()));
        fs::rename(dir, &old).map_err(|e| CliError::write(dir, e))?;
        if let Err(e) = fs::rename(staging, dir) {
            // Put the old directory back.
            let _ = fs::rename(&old, dir);
            return Err(CliError::write(dir, e));
        }
        let _ = fs::remove_dir_all(&old);
    } else {
        fs::rename(staging, dir).map_err(|e| CliError::write(dir, e))?;
    }
    Ok(())
}
