//! `framereg demo`: the paper's experiment reproduced on the digital twin,
//! beside the project's methods, with its report.

use std::path::PathBuf;

use clap::Args;

use framereg::bench::evaluation::report::json::report_json;
use framereg::bench::evaluation::report::markdown::pvalue;
use framereg::bench::evaluation::report::table_one::is_paper_method;
use framereg::bench::evaluation::{CaseResult, Study, StudyConfig, StudyResults, report};
use framereg::sim::paper::DEFAULT_SEED;

use super::error::CliError;
use super::evaluate::{cli_error, run_with_progress};
use super::output::{print, to_json};
use super::report::{Table, fixed};
use super::study_text::{failures, findings, preamble, table_one};

pub const LONG_ABOUT: &str = "\
Reproduce the NIST paper (Marvel & Van Wyk) on the built-in digital twin of its \
work cell, and compare the project's methods on the same data. No files are read: \
the `paper` scenario of framereg-sim is generated in process from --seed.

The cell has the paper's two arms (R1 7-DoF, R2 6-DoF with its base turned 45 \
degrees), each with true kinematics that differ from the nominal model its \
controller plans with. Each is registered four ways, as in the paper: the \
three-point method on the Short Hand seats (150 mm triangle), the Long Hand seats \
(300 mm) and three force-plate contacts (CoP), and the element-wise average of \
those three matrices. Then each robot is commanded to 32 evaluation sites through \
each registration and a simulated motion capture measures where the tool went.

Beside the paper's cases the demo runs least squares (kabsch) on each case and on \
all nine points pooled, a proper rotation mean (chordal) of the three \
registrations, and the Long Hand registration re-centred at the six verification \
seats. It prints Table I beside the paper's published values, the improvements \
over the paper's registration of the same case with their KS significance, and \
writes the full report (tables, JSON, per-site CSV, SVG figures) to \
./framereg-report (or -o). `framereg evaluate` runs any other set of methods.";

const AFTER_HELP: &str = "\
Examples:
  framereg demo
  framereg demo --seed 7 -o /tmp/report
  framereg demo --json

JSON (--json): the object `framereg evaluate --json` prints (see `framereg evaluate \
--help`).";

/// Arguments of `framereg demo`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
pub struct DemoArgs {
    /// Seed of the simulated cell and measurements.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_SEED)]
    pub seed: u64,
    /// The report folder.
    #[arg(
        short = 'o',
        long = "output",
        value_name = "DIR",
        default_value = "framereg-report"
    )]
    pub output: PathBuf,
    /// Print the results as one JSON object instead of the tables.
    #[arg(long)]
    pub json: bool,
}

/// Runs `framereg demo`.
///
/// # Errors
/// A seed for which the cell cannot be built, or a report that cannot be
/// written.
pub fn run(args: &DemoArgs) -> Result<(), CliError> {
    let study = Study::builtin("paper", args.seed, &StudyConfig::demo()).map_err(cli_error)?;
    let results = run_with_progress(&study);
    let written = report::write(&results, &args.output).map_err(cli_error)?;
    if args.json {
        return print(&to_json(&report_json(
            &results,
            Some(&written.sites_csv()),
        ))?);
    }
    let mut text = format!(
        "framereg demo: the NIST paper's experiment on the digital twin of its cell\n{}",
        preamble(&results)
    );
    for robot in results.robots() {
        text.push_str(&format!(
            "\n{robot}: Table I (paper's published mean ± std beside its own cases)\n{}\n{}\n{robot}: improvements over the paper's registration of the same case\n{}",
            table_one(&results, &robot, true),
            findings(&results, &robot),
            improvements(&results, &robot),
        ));
    }
    text.push_str(&failures(&results));
    text.push_str(&format!(
        "\nreport: {}\n",
        written.folder.join("index.md").display()
    ));
    print(&text)
}

/// The paper's result a project result is compared with: the paper's method
/// on the same case; for the pooled points, the Long Hand (the paper's best).
fn baseline<'a>(results: &'a StudyResults, result: &CaseResult) -> Option<&'a CaseResult> {
    let case = if result.case == "pooled" {
        "long-hand"
    } else {
        result.case.as_str()
    };
    results
        .results
        .iter()
        .find(|r| r.robot == result.robot && r.case == case && is_paper_method(r))
}

/// The table of each project result against its baseline.
pub fn improvements(results: &StudyResults, robot: &str) -> String {
    let unit = &results.unit;
    let header = [
        "result".to_string(),
        "against".to_string(),
        format!("trans mean {unit}"),
        "change".to_string(),
        "KS p".to_string(),
        "significant".to_string(),
    ];
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut table = Table::new(&header).left(0).left(1).left(5);
    for result in results
        .results
        .iter()
        .filter(|r| r.robot == robot && !is_paper_method(r))
    {
        let Some(base) = baseline(results, result) else {
            continue;
        };
        let change = (result.translation.mean - base.translation.mean) / base.translation.mean;
        let ks = results.ks_between(robot, &result.key(), &base.key());
        table.row(vec![
            result.key(),
            base.key(),
            format!(
                "{} -> {}",
                fixed(base.translation.mean, 3),
                fixed(result.translation.mean, 3)
            ),
            format!("{:+.1} %", 100.0 * change),
            ks.map_or_else(|| "n/a".to_string(), |k| pvalue(k.pvalue)),
            ks.map_or("n/a", |k| if k.significant { "yes" } else { "no" })
                .to_string(),
        ]);
    }
    table.render("  ")
}
