//! `framereg evaluate`: the paper's test method over any set of methods on a
//! scenario, with its report folder.

use std::path::{Path, PathBuf};

use clap::Args;

use framereg::bench::evaluation::report::json::report_json;
use framereg::bench::evaluation::{EvaluationError, Study, StudyConfig, StudyResults, report};
use framereg::sim::scenarios::SCENARIOS;

use super::error::CliError;
use super::output::{print, to_json};
use super::progress::Progress;
use super::study_text::{failures, findings, preamble, table_one};

pub const LONG_ABOUT: &str = "\
Evaluate registration methods the way the NIST paper (Marvel & Van Wyk) does: for \
each robot and each registration case, register, command the robot to every \
evaluation site through the registration, measure where the tool went, and report \
the translation error (L2, the scenario's unit) and the rotation error (geodesic, \
degrees) per site; per case the mean, the sample standard deviation (n - 1) and \
the maximum; two-sample Kolmogorov-Smirnov tests (alpha = 0.05) between every pair \
of a robot's results; the Pearson and Spearman correlations of the error with \
distance from the world origin; and the verification seats (the paper's Tables \
II-III).

--scenario is a built-in scenario (`framereg simulate --list`) or a folder in the \
datasets/ layout (as `framereg simulate` writes it). The built-in `paper` scenario \
is measured on its simulated cell: the robot really is commanded through each \
registration. Other scenarios are measured from their records: the registration \
applied to the recorded command, against the recorded measurement (the same error \
to first order).

--methods is a TOML or JSON file of [[method]] entries (kind = estimator, average, \
local, field or recentre; name; params; estimator; cases); without it, the paper's \
four cases: the three-point method on short-hand, long-hand and cop, and the \
element-wise average of those three. -o writes the report folder: index.md (the \
tables), results.json, sites.csv, seats.csv and SVG figures. The same scenario, \
seed and methods give the same numbers.";

const AFTER_HELP: &str = "\
Examples:
  framereg evaluate --scenario paper -o report
  framereg evaluate --scenario outliers --methods robust.toml -o report-outliers --json
  framereg evaluate --scenario datasets/many-points --methods methods.toml -o report

A methods file:
  [[method]]
  kind = \"estimator\"
  name = \"three-point\"
  cases = [\"short-hand\", \"long-hand\", \"cop\"]

  [[method]]
  kind = \"average\"
  name = \"chordal\"          # any averager; the paper's is \"elementwise\"
  estimator = \"three-point\" # how each source case is registered

JSON (--json): {scenario, seed, unit, measurement, std, alpha, results: [{robot, case, \
method, kind, n_pairs, n_sites, translation {mean, std, max}, rotation_deg {mean, std, \
max}, correlation_with_distance {pearson, spearman}, \
rotation_correlation_with_rotation_distance {pearson, spearman}, seats, warnings}], ks: \
[{robot, a, b, statistic, pvalue, significant}], ks_rotation, failures, sites_csv}.";

/// Arguments of `framereg evaluate`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
pub struct EvaluateArgs {
    /// A built-in scenario name, or a folder in the datasets/ layout.
    #[arg(long, value_name = "NAME|DIR")]
    pub scenario: String,
    /// The methods: a TOML or JSON file (default: the paper's four cases).
    #[arg(long, value_name = "FILE")]
    pub methods: Option<PathBuf>,
    /// The report folder to write.
    #[arg(short = 'o', long = "output", value_name = "REPORT_DIR")]
    pub output: Option<PathBuf>,
    /// The seed (default: a built-in scenario's committed seed, a folder's own).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Print the results as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// The error of the harness as the command line reports it.
pub fn cli_error(error: EvaluationError) -> CliError {
    match error {
        EvaluationError::Config { .. } | EvaluationError::Method { .. } => {
            CliError::usage(error.to_string())
        }
        other => CliError::Failed(other.to_string()),
    }
}

/// Builds the study `--scenario` names.
///
/// # Errors
/// An unknown scenario or unreadable folder, or a method that cannot be built.
pub fn study(scenario: &str, seed: Option<u64>, config: &StudyConfig) -> Result<Study, CliError> {
    if let Some(info) = SCENARIOS.iter().find(|s| s.name == scenario) {
        return Study::builtin(info.name, seed.unwrap_or(info.default_seed), config)
            .map_err(cli_error);
    }
    let folder = Path::new(scenario);
    if !folder.is_dir() {
        let known: Vec<&str> = SCENARIOS.iter().map(|s| s.name).collect();
        return Err(CliError::usage(format!(
            "--scenario {scenario:?} is neither a built-in scenario ({}) nor a folder",
            known.join(", ")
        )));
    }
    let loaded =
        framereg::sim::load::load_dir(folder).map_err(|e| CliError::Failed(e.to_string()))?;
    let seed = seed.unwrap_or(loaded.seed);
    Study::recorded(loaded, seed, config).map_err(cli_error)
}

/// Runs the study with a progress indicator on stderr (shown after a second,
/// and only on a terminal).
pub fn run_with_progress(study: &Study) -> StudyResults {
    let progress = Progress::start(
        "evaluating",
        &format!("of {} (robot, method) jobs", study.job_count()),
    );
    study.run(&|done, _| progress.set_position(done as u64))
}

/// Runs `framereg evaluate`.
///
/// # Errors
/// A bad scenario or methods file (usage), or a report that cannot be written.
pub fn run(args: &EvaluateArgs) -> Result<(), CliError> {
    let config = match &args.methods {
        Some(path) => StudyConfig::from_path(path).map_err(cli_error)?,
        None => StudyConfig::paper(),
    };
    let study = study(&args.scenario, args.seed, &config)?;
    let results = run_with_progress(&study);
    let written = match &args.output {
        Some(folder) => Some(report::write(&results, folder).map_err(cli_error)?),
        None => None,
    };
    if args.json {
        let sites = written.as_ref().map(report::ReportFiles::sites_csv);
        return print(&to_json(&report_json(&results, sites.as_deref()))?);
    }
    print(&summary(
        &results,
        written.as_ref().map(|w| w.folder.as_path()),
    ))
}

/// The readable summary: Table I and the significant differences per robot,
/// the failures, and where the report is.
pub fn summary(results: &StudyResults, folder: Option<&Path>) -> String {
    let mut text = preamble(results);
    let with_paper = results.scenario == "paper";
    for robot in results.robots() {
        text.push_str(&format!(
            "\n{robot}\n{}\n{}",
            table_one(results, &robot, with_paper),
            findings(results, &robot)
        ));
    }
    text.push_str(&failures(results));
    if let Some(folder) = folder {
        text.push_str(&format!(
            "\nreport: {}\n",
            folder.join("index.md").display()
        ));
    }
    text
}
