//! `framereg local`: local registrations (one per zone of the work cell) from a
//! CSV file of point pairs, written as a model file for `framereg convert --model`.

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use framereg::core::RegistrationError;
use framereg::estimate::{Problem, registry};
use framereg_fusion::FusionModel;
use framereg_fusion::local::{LocalConfig, LocalRegistrations, QueryMode, ZoneCount};

use super::args::{MaxPairsArgs, UnitArgs, parse_param};
use super::csv_input::read_pairs;
use super::error::CliError;
use super::output::{check_files, print, to_json, warn, write_atomically};
use super::progress::Progress;
use super::report::{Table, fixed};
use super::unit::{extent_warning, resolve};

pub const LONG_ABOUT: &str = "\
Fit local registrations: the point pairs are clustered into zones by their source \
position (k-means, seeded), each zone is registered on its own, and a point is \
mapped by the registration of its nearest zone (the paper's re-centring) or, with \
--blend, by a smooth blend of all of them. This follows an error that grows \
across the work volume better than one global registration.

PAIRS.csv is read as by `framereg register` (src_x, src_y, src_z, dst_x, dst_y, \
dst_z, optional weight). --zones K fits K zones (fewer if some are too small to \
fit and are merged); --zones auto chooses the count by cross-validation. The \
model is written to MODEL.json (atomically) and is used by `framereg convert \
--model MODEL.json`. A short summary (zones, pairs per zone, residuals) goes to \
standard output, or a JSON summary with --json; warnings go to standard error as \
`warning: ...` lines.";

const AFTER_HELP: &str = "\
Examples:
  framereg local pairs.csv --zones 4 -o cell-local.json
  framereg local pairs.csv --zones auto --blend -o cell-local.json
  framereg local pairs.csv --zones 3 --method umeyama -o cell-local.json --json
  framereg convert --model cell-local.json --pose \"100, 50, 20, 180, 0, 90\"

JSON summary fields: model, method, mode (\"nearest\" or \"blended\"), unit \
(\"mm\", \"m\", \"um\", \"in\" or null), zones \
[{zone, center, pairs, rms, max_residual}], n_pairs.";

/// Arguments of `framereg local`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
pub struct LocalArgs {
    /// CSV file of point pairs (`-` reads standard input).
    #[arg(value_name = "PAIRS.csv")]
    pub pairs: PathBuf,

    /// Number of zones: a whole number >= 1, or `auto` (cross-validated).
    #[arg(long, value_name = "K|auto", value_parser = parse_zones)]
    pub zones: ZoneCount,

    /// Blend the zones' registrations smoothly instead of using the nearest.
    #[arg(long)]
    pub blend: bool,

    /// Estimator for each zone (see `framereg methods`).
    #[arg(short, long, value_name = "NAME", default_value = "kabsch")]
    pub method: String,

    /// Estimator parameter, repeatable (see `framereg methods`).
    #[arg(short = 'p', long = "param", value_name = "KEY=VALUE", value_parser = parse_param)]
    pub params: Vec<(String, String)>,

    /// Write the model to FILE (atomically).
    #[arg(short, long, value_name = "MODEL.json")]
    pub output: PathBuf,

    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,

    /// Seed for the clustering and randomised methods.
    #[arg(long, value_name = "N", default_value_t = framereg::core::DEFAULT_SEED)]
    pub seed: u64,

    #[command(flatten)]
    pub unit: UnitArgs,

    #[command(flatten)]
    pub max_pairs: MaxPairsArgs,
}

fn parse_zones(text: &str) -> Result<ZoneCount, String> {
    text.parse::<ZoneCount>()
        .map_err(|_| format!("expected `auto` or a whole number >= 1, got {text:?}"))
}

#[derive(Debug, Serialize)]
struct ZoneJson {
    zone: usize,
    center: [f64; 3],
    pairs: usize,
    rms: f64,
    max_residual: f64,
}

#[derive(Debug, Serialize)]
struct SummaryJson {
    model: String,
    method: String,
    mode: &'static str,
    unit: Option<framereg::core::LengthUnit>,
    n_pairs: usize,
    zones: Vec<ZoneJson>,
    warnings: Vec<String>,
}

/// Runs `framereg local`.
///
/// # Errors
/// Bad input (located), an unknown method or parameter, a failed fit, or an
/// unwritable model file.
pub fn run(args: &LocalArgs) -> Result<(), CliError> {
    check_files(&[("PAIRS", &args.pairs)], Some(&args.output))?;
    let input = read_pairs(&args.pairs, args.max_pairs.max_pairs)?;
    let unit = resolve(args.unit.unit(), input.unit, &input.file)?;
    let estimator = registry::create(&args.method, &args.params).map_err(|e| match e {
        RegistrationError::UnknownMethod { .. } | RegistrationError::InvalidParameter { .. } => {
            CliError::usage(e.to_string())
        }
        other => CliError::Failed(other.to_string()),
    })?;
    let mut problem = Problem::new(&input.pairs).with_seed(args.seed);
    if let Some(weights) = &input.weights {
        problem = problem.with_weights(weights);
    }
    let mode = if args.blend {
        QueryMode::Blended
    } else {
        QueryMode::Nearest
    };
    let config = LocalConfig::new().with_zones(args.zones).with_mode(mode);
    let progress = Progress::start("local: fitting the zones of", "pairs");
    progress.set_position(input.pairs.len() as u64);
    let model = LocalRegistrations::fit(&problem, estimator.as_ref(), &config).map_err(|e| {
        match CliError::from(e) {
            CliError::Failed(message) => CliError::Failed(format!("{}: {message}", input.file)),
            other => other,
        }
    })?;

    drop(progress);
    let mut warnings: Vec<String> = model.warnings().iter().map(ToString::to_string).collect();
    warnings.extend(extent_warning(unit, &input.pairs));
    let summary = SummaryJson {
        model: args.output.display().to_string(),
        method: model.method().to_string(),
        mode: if args.blend { "blended" } else { "nearest" },
        unit,
        n_pairs: input.pairs.len(),
        zones: model
            .zones()
            .iter()
            .enumerate()
            .map(|(index, zone)| ZoneJson {
                zone: index,
                center: [zone.center.x, zone.center.y, zone.center.z],
                pairs: zone.points,
                rms: zone.rms,
                max_residual: zone.max_residual,
            })
            .collect(),
        warnings: warnings.clone(),
    };
    let text = FusionModel::from(model).to_json()?;
    write_atomically(&args.output, format!("{text}\n").as_bytes())?;
    warn(&warnings);
    if args.json {
        print(&to_json(&summary)?)
    } else {
        print(&readable_summary(&summary, &input.file))
    }
}

fn readable_summary(summary: &SummaryJson, file: &str) -> String {
    let mut out = format!(
        "local registrations: {} zone{} ({}, {}) from {} point pairs in {file}\n\n",
        summary.zones.len(),
        if summary.zones.len() == 1 { "" } else { "s" },
        summary.method,
        summary.mode,
        summary.n_pairs
    );
    let label = framereg::core::unit_label(summary.unit);
    let rms = format!("RMS ({label})");
    let max = format!("max ({label})");
    let mut table = Table::new(&["zone", "center", "pairs", &rms, &max]).left(1);
    for zone in &summary.zones {
        table.row(vec![
            zone.zone.to_string(),
            zone.center
                .iter()
                .map(|v| fixed(*v, 3))
                .collect::<Vec<_>>()
                .join(", "),
            zone.pairs.to_string(),
            fixed(zone.rms, 6),
            fixed(zone.max_residual, 6),
        ]);
    }
    out.push_str(&table.render("  "));
    out.push_str(&format!("\nmodel written to {}\n", summary.model));
    out
}
