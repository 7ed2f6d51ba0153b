//! `framereg loo`: leave each pair out, and name a blunder by Baarda's w-test.

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use framereg::core::{DEFAULT_SEED, Problem, RegistrationError};
use framereg::estimate::registry;
use framereg::uncertainty::{DEFAULT_ALPHA, UncertaintyError, leave_one_out};

use super::covariance_columns::read_pairs_with_covariances;
use super::error::{CliError, Location};
use super::output::{check_files, print, to_json, warn};
use super::report::{Table, fixed};

pub const LONG_ABOUT: &str = "\
Leave each pair out of the fit in turn, and test each pair for a blunder.

For every pair: its residual in the full fit, how far it lands from the refit \
without it (loo_distance), how much leaving it out moves the registration (the \
translation at the centroid of the source points, and the rotation in degrees), \
and its standardised residual w = e / (sigma sqrt(q_ii)), q_ii the redundancy of \
its residual and sigma the per-axis sigma of the residuals, sum |e|^2 / (3N - 6) \
(or the a-priori --sigma): \
Baarda's data-snooping w-test, for a 3-D point (w^2 is chi-square with 3 degrees \
of freedom). A pair is flagged when w exceeds the critical value of --alpha \
(0.001: 4.03). Pairs are named by index, line and, when PAIRS.csv has a name \
column, name.

The test assumes a least-squares fit (the default kabsch); flag a blunder, check \
the pair, and refit without it. With sigma estimated from the same residuals, w \
cannot exceed sqrt(3N - 6): below 8 pairs (at alpha 0.001) no pair can be \
flagged without --sigma, and the command says so.";

const AFTER_HELP: &str = "\
Examples:
  framereg loo pairs.csv
  framereg loo pairs.csv --alpha 0.01 --json

JSON fields: sigma, pairs [{index, name (null without a name column), line, \
residual, loo_distance, w (null for a pair of weight 0), flagged, \
moved_translation, moved_rotation_deg}].";

/// Arguments of `framereg loo`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
pub struct LooArgs {
    /// CSV file of point pairs (`-` reads standard input).
    #[arg(value_name = "PAIRS.csv")]
    pub pairs: PathBuf,

    /// Estimator to fit and refit with (see `framereg methods`).
    #[arg(short, long, value_name = "NAME", default_value = "kabsch")]
    pub method: String,

    /// Significance of the w-test.
    #[arg(long, value_name = "ALPHA", default_value_t = DEFAULT_ALPHA)]
    pub alpha: f64,

    /// The a-priori per-axis sigma of one pair (Baarda's test); without it sigma
    /// is estimated from the residuals.
    #[arg(long, value_name = "SIGMA")]
    pub sigma: Option<f64>,

    /// Print one JSON object instead of the readable report.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Serialize)]
struct PairJson<'a> {
    index: usize,
    name: Option<&'a str>,
    line: usize,
    residual: f64,
    loo_distance: f64,
    w: Option<f64>,
    flagged: bool,
    moved_translation: f64,
    moved_rotation_deg: f64,
}

#[derive(Debug, Serialize)]
struct LooJson<'a> {
    sigma: f64,
    pairs: Vec<PairJson<'a>>,
}

/// Runs `framereg loo`.
///
/// # Errors
/// Bad input, an unknown method, fewer than 4 pairs, a degenerate layout, a
/// failed fit.
pub fn run(args: &LooArgs) -> Result<(), CliError> {
    if !(args.alpha > 0.0 && args.alpha < 1.0) {
        return Err(CliError::usage(format!(
            "--alpha {} must lie strictly between 0 and 1",
            args.alpha
        )));
    }
    if let Some(sigma) = args.sigma
        && !(sigma.is_finite() && sigma > 0.0)
    {
        return Err(CliError::usage(format!(
            "--sigma {sigma} must be a positive number"
        )));
    }
    check_files(&[("PAIRS", &args.pairs)], None)?;
    let file = read_pairs_with_covariances(&args.pairs)?;
    let input = &file.input;
    let estimator = registry::create(&args.method, &[]).map_err(|e| match e {
        RegistrationError::UnknownMethod { .. } | RegistrationError::InvalidParameter { .. } => {
            CliError::usage(e.to_string())
        }
        other => CliError::Failed(other.to_string()),
    })?;
    let weights = input.weights.as_deref();
    let mut problem = Problem::new(&input.pairs).with_seed(DEFAULT_SEED);
    if let Some(weights) = weights {
        problem = problem.with_weights(weights);
    }
    let located =
        |e: &dyn std::fmt::Display| CliError::input(Location::file(&input.file), e.to_string());
    let fit = estimator.fit(&problem).map_err(|e| located(&e))?;
    let report = leave_one_out(
        estimator.as_ref(),
        &input.pairs,
        weights,
        &fit.target_from_source,
        args.sigma,
        args.alpha,
    )
    .map_err(|e| match e {
        UncertaintyError::Registration(inner) => CliError::input(
            Location::file(&input.file),
            format!("a refit without one pair failed: {inner}"),
        ),
        other => located(&other),
    })?;
    let names = file.names.as_deref();
    let json = LooJson {
        sigma: report.sigma,
        pairs: report
            .pairs
            .iter()
            .map(|p| PairJson {
                index: p.index,
                name: names.map(|n| n[p.index].as_str()),
                line: input.lines[p.index],
                residual: p.residual,
                loo_distance: p.loo_distance,
                w: p.w,
                flagged: p.flagged,
                moved_translation: p.moved_translation,
                moved_rotation_deg: p.moved_rotation_deg,
            })
            .collect(),
    };
    let mut warnings: Vec<String> = Vec::new();
    let fitted = (0..input.pairs.len())
        .filter(|&i| weights.is_none_or(|w| w[i] > 0.0))
        .count();
    let ceiling = ((3 * fitted).saturating_sub(6) as f64).sqrt();
    if args.sigma.is_none() && ceiling <= report.critical_w {
        warnings.push(format!(
            "with sigma estimated from the residuals of {fitted} pairs, w cannot exceed \
             sqrt(3N - 6) = {}, below the critical value {}: the test cannot flag any pair; \
             give the a-priori --sigma",
            fixed(ceiling, 3),
            fixed(report.critical_w, 3)
        ));
    }
    warnings.extend(report.pairs.iter().filter(|p| p.flagged).map(|p| {
        format!(
            "{} fails the w-test (w = {} > {} at alpha = {}): a likely blunder; it lands {} \
                 from the fit without it",
            file.describe_pair(p.index),
            fixed(p.w.unwrap_or(f64::NAN), 3),
            fixed(report.critical_w, 3),
            args.alpha,
            fixed(p.loo_distance, 6)
        )
    }));
    warn(&warnings);
    if args.json {
        return print(&to_json(&json)?);
    }
    let mut out = format!(
        "leave-one-out: {} on {} pairs from {}; sigma per axis {} ({}), \
         critical w {} (alpha {})\n\n",
        estimator.name(),
        input.pairs.len(),
        input.file,
        fixed(report.sigma, 6),
        if args.sigma.is_some() {
            "given"
        } else {
            "from the residuals"
        },
        fixed(report.critical_w, 3),
        args.alpha
    );
    let mut table = Table::new(&[
        "pair",
        "line",
        "name",
        "residual",
        "loo distance",
        "w",
        "flagged",
        "moved at centroid",
        "moved deg",
    ]);
    for (p, pair) in report.pairs.iter().zip(&json.pairs) {
        table.row(vec![
            p.index.to_string(),
            pair.line.to_string(),
            pair.name.unwrap_or("").to_string(),
            fixed(p.residual, 6),
            fixed(p.loo_distance, 6),
            p.w.map_or_else(|| "-".to_string(), |w| fixed(w, 3)),
            if p.flagged { "YES" } else { "no" }.to_string(),
            fixed(p.moved_translation, 6),
            fixed(p.moved_rotation_deg, 6),
        ]);
    }
    out.push_str(&table.render("  "));
    if warnings.is_empty() {
        out.push_str("\nno pair fails the w-test\n");
    } else {
        out.push('\n');
        for warning in &warnings {
            out.push_str(&format!("warning: {warning}\n"));
        }
    }
    print(&out)
}
