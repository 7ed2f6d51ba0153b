//! The `framereg` command line: argument parsing (clap derive), dispatch to one
//! module per subcommand, and error reporting with exit statuses.

pub mod advise;
pub mod args;
pub mod associate;
pub mod average;
pub mod average_checks;
pub mod completions;
pub mod convert;
pub mod cop;
pub mod covariance_columns;
pub mod covariance_of_fit;
pub mod csv_input;
pub mod demo;
pub mod error;
pub mod evaluate;
pub mod file_output;
pub mod json_input;
pub mod ks;
pub mod local;
pub mod loo;
pub mod methods;
pub mod output;
pub mod pair_names;
pub mod pairs;
pub mod pairs_output;
pub mod progress;
pub mod register;
pub mod registration_file;
pub mod report;
pub mod signals;
pub mod simulate;
pub mod study_text;
pub mod targets;
pub mod uncertainty;
pub mod unit;
pub mod userframe;
pub mod warnings;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use error::CliError;

const LONG_ABOUT: &str = "\
Register robot, sensor and work-cell coordinate frames from measured point pairs.

A registration is the rigid transform target_from_source that maps points measured \
in a source frame (the robot base R) onto the same points measured in a target frame \
(the world N): target = R * source + t, the paper's H(N<-R). framereg implements the \
NIST 3-point method (Marvel & Van Wyk) and least-squares estimators over any number \
of points, and says how well the points fit.

Lengths are in the input's unit, which --unit (mm, m, um, in) or a `# unit: m` \
line in the input declares; undeclared, reports say \"input units\". Angles are \
degrees in files and reports.";

const AFTER_HELP: &str = "\
Examples:
  framereg register pairs.csv                      # Kabsch fit, readable report
  framereg register pairs.csv --method three-point --json -o cell.json
  framereg convert --registration cell.json --pose \"100, 50, 20, 180, 0, 90\"
  framereg methods
  framereg demo
  framereg associate robot.tum tracker.tum -o pairs.csv   # pairs from two pose streams
  framereg cop presses.csv --plane 0,0,1,12                # contact points from an F/T log
  framereg pairs --robot poses.csv --convention ur --world points.csv -o pairs.csv
  framereg average short.json long.json cop.json --method chordal   # one registration from several
  framereg local pairs.csv --zones auto --blend -o cell-local.json  # a registration per zone
  framereg convert --model cell-local.json --pose \"100, 50, 20, 180, 0, 90\"
  framereg completions bash > ~/.local/share/bash-completion/completions/framereg

Exit status: 0 on success, 1 for bad input data or a failed registration, 2 for a \
command line that cannot be acted on.";

/// The `framereg` command line.
#[derive(Debug, Parser)]
#[command(
    name = "framereg",
    version,
    about = "Register robot and world coordinate frames from measured point pairs",
    long_about = LONG_ABOUT,
    after_long_help = AFTER_HELP,
    propagate_version = true,
    arg_required_else_help = true
)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    // A variant's doc comment resets the long help its arguments struct sets,
    // so each variant sets it again.
    /// Estimate a registration from a CSV file of point pairs.
    #[command(long_about = register::LONG_ABOUT)]
    Register(register::RegisterArgs),
    /// List the estimators, their descriptions and parameters.
    #[command(long_about = methods::LONG_ABOUT)]
    Methods(methods::MethodsArgs),
    /// Map a pose through a registration file or a fusion model (or back with --inverse).
    #[command(long_about = convert::LONG_ABOUT)]
    Convert(convert::ConvertArgs),
    /// The teach-pendant user frame through three points, as a pose.
    #[command(long_about = userframe::LONG_ABOUT)]
    Userframe(userframe::UserframeArgs),
    /// Two-sample Kolmogorov-Smirnov test on one column of two CSV files.
    #[command(long_about = ks::LONG_ABOUT)]
    Ks(ks::KsArgs),
    /// Reproduce the NIST paper on the built-in digital twin, beside the project's methods.
    #[command(long_about = demo::LONG_ABOUT)]
    Demo(demo::DemoArgs),
    /// Point pairs from two pose streams (TUM or KITTI), matched by time or line.
    #[command(long_about = associate::LONG_ABOUT)]
    Associate(associate::AssociateArgs),
    /// Contact points with standard deviations from a force/torque sensor log.
    #[command(long_about = cop::LONG_ABOUT)]
    Cop(cop::CopArgs),
    /// Point pairs from robot tool poses in a vendor convention and world points.
    #[command(long_about = pairs::LONG_ABOUT)]
    Pairs(pairs::PairsArgs),
    /// Average several registration files into one rigid transform.
    #[command(long_about = average::LONG_ABOUT)]
    Average(average::AverageArgs),
    /// Local registrations, one per zone of the cell, as a model for convert --model.
    #[command(long_about = local::LONG_ABOUT)]
    Local(local::LocalArgs),
    /// Write a simulated work-cell scenario (framereg-sim) as CSV and JSON files.
    #[command(long_about = simulate::LONG_ABOUT)]
    Simulate(simulate::SimulateArgs),
    /// Predict a registration's error at target points (TRE, 95 % radius, 6x6 covariance).
    #[command(long_about = uncertainty::LONG_ABOUT)]
    Uncertainty(uncertainty::UncertaintyArgs),
    /// Leave each pair out; flag blunders by Baarda's w-test.
    #[command(long_about = loo::LONG_ABOUT)]
    Loo(loo::LooArgs),
    /// Choose where to put the registration points; the predicted error map.
    #[command(long_about = advise::LONG_ABOUT)]
    Advise(advise::AdviseArgs),
    /// Evaluate registration methods by the paper's test method on a scenario.
    #[command(long_about = evaluate::LONG_ABOUT)]
    Evaluate(evaluate::EvaluateArgs),
    /// Print a shell completion script (bash, zsh, fish, powershell, elvish).
    #[command(long_about = completions::LONG_ABOUT)]
    Completions(completions::CompletionsArgs),
}

/// Runs the subcommand.
///
/// # Errors
/// Whatever the subcommand fails with.
pub fn run(cli: &Cli) -> Result<(), CliError> {
    match &cli.command {
        Command::Register(args) => register::run(args),
        Command::Methods(args) => methods::run(args),
        Command::Convert(args) => convert::run(args),
        Command::Userframe(args) => userframe::run(args),
        Command::Ks(args) => ks::run(args),
        Command::Demo(args) => demo::run(args),
        Command::Associate(args) => associate::run(args),
        Command::Cop(args) => cop::run(args),
        Command::Pairs(args) => pairs::run(args),
        Command::Average(args) => average::run(args),
        Command::Local(args) => local::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Uncertainty(args) => uncertainty::run(args),
        Command::Loo(args) => loo::run(args),
        Command::Advise(args) => advise::run(args),
        Command::Evaluate(args) => evaluate::run(args),
        Command::Completions(args) => completions::run(args),
    }
}

/// Parses the command line, runs it, reports an error on standard error, and
/// returns the exit status.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // Prints help or version (status 0) or the usage error (status 2).
        Err(error) => error.exit(),
    };
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            let hint = match (&error, &cli.command) {
                (CliError::Usage(_), command) => {
                    format!(
                        "\n\nFor more information, try 'framereg {} --help'.",
                        name(command)
                    )
                }
                _ => String::new(),
            };
            eprintln!("error: {error}{hint}");
            ExitCode::from(error.exit_status())
        }
    }
}

fn name(command: &Command) -> &'static str {
    match command {
        Command::Register(_) => "register",
        Command::Methods(_) => "methods",
        Command::Convert(_) => "convert",
        Command::Userframe(_) => "userframe",
        Command::Ks(_) => "ks",
        Command::Demo(_) => "demo",
        Command::Associate(_) => "associate",
        Command::Cop(_) => "cop",
        Command::Pairs(_) => "pairs",
        Command::Average(_) => "average",
        Command::Local(_) => "local",
        Command::Simulate(_) => "simulate",
        Command::Uncertainty(_) => "uncertainty",
        Command::Loo(_) => "loo",
        Command::Advise(_) => "advise",
        Command::Evaluate(_) => "evaluate",
        Command::Completions(_) => "completions",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn command_line_definition_is_consistent() {
        Cli::command().debug_assert();
    }
}
