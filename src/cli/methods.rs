//! `framereg methods`: list the estimators of the registry.

use clap::Args;

use framereg::estimate::registry;

use super::args::UnitArgs;
use super::error::CliError;
use super::output::{print, to_json};

pub const LONG_ABOUT: &str = "\
List every estimator `framereg register --method NAME` accepts: its name, a \
one-line description, the fewest pairs it needs, whether it estimates a scale, \
and its parameters (name, kind, unit, default, description) for `--param \
KEY=VALUE`. A parameter marked [length] is in the data's length unit and must \
change with it; the others (counts, choices, unit-free numbers) do not. With \
--unit, the length parameters are listed in that unit ([length, m]).";

const AFTER_HELP: &str = "\
Examples:
  framereg methods
  framereg methods --json
  framereg register pairs.csv --method three-point --param triple=best

JSON: an array of {name, description, min_pairs, estimates_scale, params: [{name, \
kind, unit, default, description}]}; kind is length, length-vector, angle, number, \
count, choice or indices; the two length kinds are in the data's length unit (unit \
\"length\"); unit is null for a choice or a unit-free number.";

/// Arguments of `framereg methods`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
pub struct MethodsArgs {
    /// Print a JSON array instead of the readable list.
    #[arg(long)]
    pub json: bool,

    #[command(flatten)]
    pub unit: UnitArgs,
}

/// Runs `framereg methods`.
///
/// # Errors
/// Only a failure to write standard output.
pub fn run(args: &MethodsArgs) -> Result<(), CliError> {
    let methods = registry::methods();
    if args.json {
        return print(&to_json(&methods)?);
    }
    let width = methods.iter().map(|m| m.name.len()).max().unwrap_or(0);
    let unit = args.unit.unit();
    let mut out = String::new();
    if let Some(unit) = unit {
        out.push_str(&format!(
            "lengths in {unit}: a [length] parameter is a distance in the data's unit\n\n"
        ));
    }
    for method in &methods {
        out.push_str(&format!(
            "{:<width$}  {}\n",
            method.name, method.description
        ));
        let scale = if method.details.estimates_scale {
            "; estimates a scale"
        } else {
            ""
        };
        out.push_str(&format!(
            "{:<width$}  needs at least {} pairs{scale}\n",
            "", method.details.min_pairs
        ));
        if method.params.is_empty() {
            out.push_str(&format!("{:<width$}  no parameters\n", ""));
        }
        for param in &method.params {
            // `[length]` (the data's length unit) or `[rad]`; else the kind of value.
            let kind = param.unit.as_deref().unwrap_or(param.kind.name());
            let unit = match unit {
                Some(unit) if param.is_length() => format!(" [{kind}, {unit}]"),
                _ => format!(" [{kind}]"),
            };
            out.push_str(&format!(
                "{:<width$}  --param {}=VALUE{unit} (default {}): {}\n",
                "", param.name, param.default, param.description
            ));
        }
        out.push('\n');
    }
    out.push_str("Use `framereg register PAIRS.csv --method NAME [--param KEY=VALUE]...`.\n");
    print(&out)
}
