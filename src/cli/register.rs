//! `framereg register`: estimate a registration from a CSV file of point pairs.

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use framereg::core::{
    Degeneracy, LengthUnit, Registration, RegistrationError, RegistrationFile, ResidualStats,
    Warning, unit_label,
};
use framereg::estimate::{Problem, registry};

use super::args::{MaxPairsArgs, UnitArgs, parse_param};
use super::covariance_of_fit::with_fit_covariance;
use super::csv_input::{PairsFile, read_pairs};
use super::error::{CliError, Location};
use super::output::{check_files, print, write_atomically};
use super::pair_names::{FileNames, frame_columns};
use super::progress::Progress;
use super::registration_file::render;
use super::report::{Table, fixed, rejected_pairs, residual_stats_block, transform_block};
use super::unit::{decimals, extent_warning, resolve};
use super::warnings::report_warnings;

/// Up to this many pairs the readable report lists every residual.
pub const RESIDUAL_TABLE_LIMIT: usize = 20;

pub const LONG_ABOUT: &str = "\
Estimate a registration target_from_source from a CSV file of point pairs.

Each line of PAIRS.csv is one physical point measured in both frames: the source \
frame (src_x, src_y, src_z; the robot base R) and the target frame (dst_x, dst_y, \
dst_z; the world N). The first line that is not blank or a comment is the header; \
columns are matched by name in any order; an optional `weight` column gives each \
pair's relative trust (1/sigma^2 is the usual choice). Lines starting with `#` are \
comments and blank lines are ignored. An optional `name` column names each pair \
(a seat or station) in every message. Any other column is an error. A comment \
`# unit: m` (or mm, um, in) declares the length unit, as --unit does; a conflict \
between the two is an error. Undeclared, lengths are reported in \"input units\". \
At most --max-pairs pairs are read.

Without --json a readable report goes to standard output: the method, the pair \
count, the unit, the 4x4 matrix H(N<-R), the pose as xyzrpy (x, y, z in the data's \
unit; roll, pitch, yaw degrees), evo's residual statistics (rms, mean, median, \
std, min, max over the fitted pairs, as evo_ape computes them), the per-pair \
residuals for up to 20 pairs, the rejected pairs by name and line (the first few \
and a count), and every warning. With --json one JSON object goes to standard output instead (or to FILE \
with -o). Without --json, -o FILE still writes the JSON object, and the report \
goes to standard output. The file is written atomically: it is complete or not \
there at all. Warnings (nearly collinear points, a pair whose distances disagree \
between the frames, a mirror-image fit, ...) go to standard error as \
`warning: ...` lines, into the JSON's diagnostics.warnings, and at the end of \
the readable report (when standard output and standard error are the same \
terminal, only the report shows them).

Pairs are numbered from 0 in file order (as in the JSON arrays); messages give \
the line number too, e.g. \"pair 4 (line 7)\".";

const AFTER_HELP: &str = "\
Examples:
  framereg register pairs.csv
  framereg register pairs.csv --method three-point
  framereg register pairs.csv --json > cell.json
  framereg register pairs.csv -o cell.json          # report on stdout, JSON in cell.json
  framereg register pairs.csv --method umeyama --json -o cell.json
  cat pairs.csv | framereg register -

A minimal PAIRS.csv:
  # robot (src) and world (dst) positions of three seats, mm
  src_x,src_y,src_z,dst_x,dst_y,dst_z
  0,0,0,600,150,0
  150,0,0,706.066,256.066,0
  0,150,0,493.934,256.066,0

JSON fields (a registration file, schema framereg-registration version 1): \
schema, version, method, unit (\"mm\", \"m\", \"um\", \"in\"; null: undeclared), \
target_from_source {rotation (3x3, row-major), translation}, scale, n_pairs, rms, \
max_residual, residual_stats {rms, mean, median, std, min, max} (over the fitted \
pairs; evo's APE statistics), residuals (input order), names (the name column, or \
null), inliers (null \
unless the method classifies or some weights are 0; rms and max_residual are \
over the inliers then), weights (a robust method's final per-pair \
weights; null otherwise), diagnostics (warnings as strings, geometry, \
consistency, reflection, triangle, ...), and covariance (6x6, [omega, nu], left \
perturbation in the target frame, as `average --method covariance` reads it: \
the first-order covariance of the fit under the noise its residuals show, \
written only for a rigid fit of more than 3 pairs whose residuals are above \
rounding level).

Run `framereg methods` for the estimators and their parameters.";

/// Arguments of `framereg register`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
pub struct RegisterArgs {
    /// CSV file of point pairs (`-` reads standard input).
    #[arg(value_name = "PAIRS.csv")]
    pub pairs: PathBuf,

    /// Estimator to use (see `framereg methods`).
    #[arg(short, long, value_name = "NAME", default_value = "kabsch")]
    pub method: String,

    /// Estimator parameter, repeatable (see `framereg methods`).
    #[arg(short = 'p', long = "param", value_name = "KEY=VALUE", value_parser = parse_param)]
    pub params: Vec<(String, String)>,

    /// Print one JSON object instead of the readable report.
    #[arg(long)]
    pub json: bool,

    /// Write the JSON object to FILE (atomically); with --json, instead of
    /// standard output.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Seed for randomised methods (the same seed gives the same result).
    #[arg(long, value_name = "N", default_value_t = framereg::core::DEFAULT_SEED)]
    pub seed: u64,

    #[command(flatten)]
    pub unit: UnitArgs,

    #[command(flatten)]
    pub max_pairs: MaxPairsArgs,
}

/// Runs `framereg register`.
///
/// # Errors
/// Bad input (with file, line and column), an unknown method or parameter, a
/// failed estimate (with pair indices and lines), or an unwritable output file.
pub fn run(args: &RegisterArgs) -> Result<(), CliError> {
    check_files(&[("PAIRS", &args.pairs)], args.output.as_deref())?;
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
    problem
        .validate(estimator.min_pairs())
        .map_err(|e| explain(&e, &input, estimator.name(), estimator.min_pairs()))?;
    let progress = Progress::start(format!("{}: fitting", estimator.name()), "pairs");
    progress.set_position(input.pairs.len() as u64);
    let registration = estimator
        .estimate(&problem)
        .map_err(|e| explain(&e, &input, estimator.name(), estimator.min_pairs()))?;
    drop(progress);

    let mut warnings: Vec<String> = Vec::new();
    for warning in &registration.diagnostics.warnings {
        let message = describe_warning(warning, &input, unit);
        if !warnings.contains(&message) {
            warnings.push(message);
        }
    }
    if let Some(message) = extent_warning(unit, &input.pairs) {
        warnings.push(message);
    }
    // The registration file is built only when it is written: for 10⁶ pairs its
    // JSON tree and text are tens of megabytes (RELIABILITY.md, memory).
    if args.json || args.output.is_some() {
        let file = registration_file(
            &registration,
            &input,
            unit,
            diagnostics_json(&registration, &warnings)?,
        )?;
        let json = render(&with_fit_covariance(
            file,
            &registration,
            &input.pairs,
            input.weights.as_deref(),
        ))?;
        if let Some(path) = &args.output {
            write_atomically(path, json.as_bytes())?;
        }
        if args.json && args.output.is_none() {
            print(&json)?;
        }
    } else {
        // The same checks of the map as when it is written (a finite, proper
        // transform and scale), without the report.
        RegistrationFile::new(&registration.target_from_source, registration.scale)
            .validate()
            .map_err(|e| CliError::Failed(format!("cannot write the registration file: {e}")))?;
    }
    if args.json {
        report_warnings(&warnings, None);
    } else {
        let mut report = readable_report(&registration, &input, unit);
        report_warnings(&warnings, Some(&mut report));
        if let Some(path) = &args.output {
            report.push_str(&format!("\nJSON written to {}\n", path.display()));
        }
        print(&report)?;
    }
    Ok(())
}

/// What `register` reports in its registration file beside the map (the schema's
/// report fields).
#[derive(Debug, Serialize)]
struct RegisterReport<'a> {
    n_pairs: usize,
    rms: f64,
    max_residual: f64,
    residual_stats: Option<ResidualStats>,
    residuals: &'a [f64],
    names: &'a Option<Vec<String>>,
    inliers: &'a Option<Vec<bool>>,
    weights: &'a Option<Vec<f64>>,
    diagnostics: serde_json::Value,
}

/// The registration file of a registration: the map, the method, the unit
/// (when declared), and the fit's report with the diagnostics already rendered.
fn registration_file(
    registration: &Registration,
    input: &PairsFile,
    unit: Option<LengthUnit>,
    diagnostics: serde_json::Value,
) -> Result<RegistrationFile, CliError> {
    let mut file = RegistrationFile::new(&registration.target_from_source, registration.scale)
        .with_method(registration.method.clone());
    if let Some(unit) = unit {
        file = file.with_unit(unit.symbol());
    }
    file.with_report(&RegisterReport {
        n_pairs: registration.residuals.len(),
        rms: registration.rms(),
        max_residual: registration.max_residual(),
        residual_stats: fitted_stats(registration),
        residuals: &registration.residuals,
        names: &input.names,
        inliers: &registration.inliers,
        weights: &registration.weights,
        diagnostics,
    })
    .map_err(|e| CliError::Failed(format!("cannot write the registration file: {e}")))
}

/// evo's statistics of the residuals of the pairs the fit used (its inliers, or
/// the pairs of positive weight; every pair without a mask).
fn fitted_stats(registration: &Registration) -> Option<ResidualStats> {
    ResidualStats::of_masked(&registration.residuals, registration.inliers.as_deref())
}

/// The diagnostics as JSON: core's structured figures, with `warnings` replaced
/// by the human-readable messages and the structured warnings kept under
/// `warning_details`.
fn diagnostics_json(
    registration: &Registration,
    warnings: &[String],
) -> Result<serde_json::Value, CliError> {
    let mut value = serde_json::to_value(&registration.diagnostics)
        .map_err(|e| CliError::Failed(format!("cannot render the diagnostics as JSON: {e}")))?;
    if let Some(object) = value.as_object_mut() {
        let details = object
            .remove("warnings")
            .unwrap_or(serde_json::Value::Array(Vec::new()));
        object.insert("warnings".to_string(), serde_json::json!(warnings));
        object.insert("warning_details".to_string(), details);
        // What the method reports of its own, where readers of this JSON have
        // always found it: the triangle, the iterations, why it stopped (in words,
        // and as a kind) and its figures, with the typed counters among them.
        let iteration = registration.iteration();
        let mut extra = registration.extra().clone();
        if let Some(hypotheses) = iteration.and_then(|report| report.hypotheses) {
            extra.insert("hypotheses".to_string(), hypotheses as f64);
        }
        if let Some(inliers) = iteration.and_then(|report| report.inliers) {
            extra.insert("inliers".to_string(), inliers as f64);
        }
        object.insert(
            "triangle".to_string(),
            serde_json::json!(registration.triangle()),
        );
        object.insert(
            "iterations".to_string(),
            serde_json::json!(registration.iterations()),
        );
        object.insert(
            "termination".to_string(),
            serde_json::json!(iteration.map(|report| report.detail.as_str())),
        );
        // The robust methods' noise scale and inlier threshold, where a reader
        // looks first (absent for the others, whose JSON stays as it was).
        for key in ["robust_scale", "threshold"] {
            if let Some(value) = extra.get(key) {
                object.insert(key.to_string(), serde_json::json!(value));
            }
        }
        object.insert("extra".to_string(), serde_json::json!(extra));
    }
    Ok(value)
}

/// A warning in the terms of the input file: the core's text, with the pairs
/// named by index, name and line, the frames by their columns and the lengths in
/// `unit` ([`FileNames`]).
pub(super) fn describe_warning(
    warning: &Warning,
    input: &PairsFile,
    unit: Option<LengthUnit>,
) -> String {
    warning.render(&FileNames { input, unit })
}

/// A registration error in the terms of the input file.
fn explain(error: &RegistrationError, input: &PairsFile, method: &str, min: usize) -> CliError {
    let file = &input.file;
    let n = input.pairs.len();
    let weight_location = |index: usize| match (&input.weight_column, input.lines.get(index)) {
        (Some((column, name)), Some(&line)) => Location::field(file, line, *column, name),
        (_, Some(&line)) => Location::line(file, line),
        _ => Location::file(file),
    };
    match error {
        RegistrationError::TooFewPairs { required, got } => {
            let counted = if *got < n {
                format!("only {got} of the {n} pairs have a positive weight")
            } else {
                let plural = if *got == 1 { "" } else { "s" };
                format!("the file has {got} pair{plural}")
            };
            CliError::input(
                Location::file(file),
                format!("{method} needs at least {required} point pairs, but {counted}"),
            )
        }
        RegistrationError::NonFinite { index, field } => CliError::input(
            input
                .lines
                .get(*index)
                .map_or(Location::file(file), |&l| Location::line(file, l)),
            format!(
                "the {field} of {} is not finite",
                input.describe_pair(*index)
            ),
        ),
        RegistrationError::NegativeWeight { index, weight } => CliError::input(
            weight_location(*index),
            format!(
                "{} has the negative weight {weight}; weights must be >= 0",
                input.describe_pair(*index)
            ),
        ),
        RegistrationError::AllWeightsZero { pairs } => CliError::input(
            Location::file(file),
            format!("all {pairs} weights are zero; at least {min} pairs need a positive weight"),
        ),
        RegistrationError::Degenerate {
            frame,
            kind,
            ratio,
            triple,
        } => {
            let why = match kind {
                Degeneracy::Coincident => format!(
                    "coincident (RMS spread over distance from the origin {ratio:.3e}): they \
                     cannot determine a rotation"
                ),
                Degeneracy::Collinear => format!(
                    "collinear (sigma2/sigma1 = {ratio:.3e}): the rotation about their line is \
                     undetermined"
                ),
                other => format!("{other} (ratio {ratio:.3e}): they cannot determine a rotation"),
            };
            match triple {
                // The whole set may be fine: name the triple and the way out.
                Some(triple) => CliError::input(
                    Location::file(file),
                    format!(
                        "cannot register: the triple {method} uses, {}, has {frame} points \
                         (columns {}) that are {why}; reorder the file so that its first \
                         three pairs span a triangle, or let {method} pick the best-conditioned \
                         triple with --param triple=best",
                        triple
                            .iter()
                            .map(|&index| input.describe_pair(index))
                            .collect::<Vec<_>>()
                            .join(", "),
                        frame_columns(*frame),
                    ),
                ),
                None => CliError::input(
                    Location::file(file),
                    format!(
                        "cannot register: the {frame} points (columns {}, {}) are {why}; \
                         measure points that span a triangle",
                        frame_columns(*frame),
                        describe_lines(input)
                    ),
                ),
            }
        }
        RegistrationError::FarPoints {
            frame,
            pair,
            count,
            ratio,
            also,
        } => {
            let plural = |count: usize| if count == 1 { "pair" } else { "pairs" };
            let them = if *count == 1 && also.is_none() {
                "it"
            } else {
                "them"
            };
            let also = also.map_or_else(String::new, |also| {
                format!(
                    "; so does the {} point (columns {}) of {} ({:.3e} median distances, in \
                     its frame only; {} such far {} there)",
                    also.frame,
                    frame_columns(also.frame),
                    input.describe_pair(also.pair),
                    also.ratio,
                    also.count,
                    plural(also.count)
                )
            });
            CliError::input(
                input
                    .lines
                    .get(*pair)
                    .map_or(Location::file(file), |&l| Location::line(file, l)),
                format!(
                    "cannot register: the {frame} point (columns {}) of {} lies {ratio:.3e} \
                     median distances from the middle of the set, in this frame only ({count} \
                     such far {}){also}, so that the points look collinear to {method} although \
                     the others are not; a least-squares fit is decided by {them} and cannot \
                     determine the rotation. Check {them} (a mistyped coordinate or unit?), \
                     switch {them} off with weight 0, or let a robust method reject {them}: \
                     --method ransac",
                    frame_columns(*frame),
                    input.describe_pair(*pair),
                    plural(*count),
                ),
            )
        }
        RegistrationError::OutOfRange { frame, extent } => CliError::input(
            Location::file(file),
            format!(
                "cannot register: the {frame} points (columns {}, {}) spread over {extent:e}, \
                 outside the range framereg computes in (about 1e-150 to 1e150: their squares \
                 underflow or overflow); express them in another unit",
                frame_columns(*frame),
                describe_lines(input)
            ),
        ),
        RegistrationError::UnknownMethod { .. } | RegistrationError::InvalidParameter { .. } => {
            CliError::usage(error.to_string())
        }
        RegistrationError::NotConverged { iterations, best } => CliError::Failed(format!(
            "{file}: {method} did not converge after {iterations} iterations (best RMS so far \
             {}); try another method or its parameters",
            fixed(best.rms(), 6)
        )),
        other => CliError::Failed(format!("{file}: {method} failed: {other}")),
    }
}

/// "3 pairs on lines 2 to 4".
fn describe_lines(input: &PairsFile) -> String {
    match (input.lines.first(), input.lines.last()) {
        (Some(first), Some(last)) if first == last => format!("1 pair on line {first}"),
        (Some(first), Some(last)) => {
            format!("{} pairs on lines {first} to {last}", input.lines.len())
        }
        _ => "no pairs".to_string(),
    }
}

/// The readable report (the warnings are appended by the caller, see
/// [`report_warnings`]).
fn readable_report(
    registration: &Registration,
    input: &PairsFile,
    unit: Option<LengthUnit>,
) -> String {
    let label = unit_label(unit);
    let mut out = String::new();
    let n = registration.residuals.len();
    let weighted = if input.weights.is_some() {
        ", weighted"
    } else {
        ""
    };
    out.push_str(&format!(
        "registration: {} on {n} point pairs from {}{weighted}\nlengths in {label}\n\n",
        registration.method, input.file
    ));
    out.push_str(&transform_block(
        &registration.target_from_source,
        registration.scale,
        label,
    ));
    // A robust method reports its own weights and inliers; any other method has a
    // mask only when some weights were zero, and those pairs were left out.
    let over = match (&registration.inliers, &registration.weights) {
        (Some(_), Some(_)) => format!(" (over {} inliers)", registration.inlier_count()),
        (Some(_), None) => format!(
            " (over the {} pairs of positive weight)",
            registration.inlier_count()
        ),
        (None, _) => String::new(),
    };
    if let Some(triangle) = registration.triangle() {
        // The paper's frame O is built on this triangle (source frame): its shape
        // is what the 3-point method's accuracy depends on.
        let [a, b, c] = triangle.indices;
        let [p1p2, p1p3, p2p3] = triangle.side_lengths;
        out.push_str(&format!(
            "\ntriangle p1, p2, p3 = {}, {}, {} (source frame):\n  sides |p1p2| {} {label}, \
             |p1p3| {} {label}, |p2p3| {} {label}; smallest angle {} deg; p3 {} {label} from \
             the line p1p2\n",
            input.describe_pair(a),
            input.describe_pair(b),
            input.describe_pair(c),
            fixed(p1p2, 3),
            fixed(p1p3, 3),
            fixed(p2p3, 3),
            fixed(triangle.smallest_angle_deg, 3),
            fixed(triangle.p3_distance_from_line, 3),
        ));
    }
    let places = decimals(unit);
    out.push_str(&format!(
        "\nRMS residual:     {} {label}{over}\nlargest residual: {} {label}\n",
        fixed(registration.rms(), places),
        fixed(registration.max_residual(), places)
    ));
    if let Some(stats) = fitted_stats(registration) {
        let fitted = registration
            .inliers
            .as_ref()
            .map_or(n, |mask| mask.iter().filter(|&&keep| keep).count());
        out.push_str(&residual_stats_block(&stats, fitted, label, places));
    }
    if let Some(inliers) = &registration.inliers {
        let what = if registration.weights.is_some() {
            "rejected"
        } else {
            "left out (weight 0)"
        };
        out.push_str(&rejected_pairs(inliers, what, |index| {
            input.describe_pair(index)
        }));
    }
    if n <= RESIDUAL_TABLE_LIMIT {
        let mut header = vec!["pair".to_string()];
        if input.names.is_some() {
            header.push("name".to_string());
        }
        header.push("line".to_string());
        if input.weights.is_some() {
            header.push("weight".to_string());
        }
        if registration.inliers.is_some() {
            header.push(
                if registration.weights.is_some() {
                    "inlier"
                } else {
                    "fitted"
                }
                .to_string(),
            );
        }
        header.push(format!("residual ({label})"));
        let header: Vec<&str> = header.iter().map(String::as_str).collect();
        let mut table = Table::new(&header);
        if input.names.is_some() {
            table = table.left(1);
        }
        for (index, residual) in registration.residuals.iter().enumerate() {
            let mut row = vec![index.to_string()];
            if input.names.is_some() {
                row.push(input.name(index).unwrap_or("").to_string());
            }
            row.push(input.lines[index].to_string());
            if let Some(weights) = &input.weights {
                row.push(weights[index].to_string());
            }
            if let Some(inliers) = &registration.inliers {
                row.push(if inliers[index] { "yes" } else { "no" }.to_string());
            }
            row.push(fixed(*residual, places));
            table.row(row);
        }
        out.push('\n');
        out.push_str(&table.render("  "));
    } else {
        out.push_str(&format!(
            "({n} pairs: residuals are listed in the JSON output, not here)\n"
        ));
    }
    out
}
