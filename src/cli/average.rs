//! `framereg average`: one registration from several registration files.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use clap::Args;
use serde::Serialize;

use framereg::core::{Matrix4, RegistrationFile};
use framereg_fusion::average::{self, Average, Sample};

use super::args::{UnitArgs, parse_param};
use super::csv_input::display_name;
use super::error::{CliError, Location};
use super::output::{check_files, print, warn, write_atomically};
use super::registration_file::{load, located, render};
use super::report::{fixed, matrix4, transform_block};
use super::warnings::report_warnings;

pub const LONG_ABOUT: &str = "\
Average several registrations of the same frames into one rigid transform.

Each REG.json is a registration file as `framereg register -o FILE` (or --json) \
writes it (schema framereg-registration, any version up to 1, or the files \
written before versions): only target_from_source {rotation, translation} is \
required; scale is used when present, and so is a covariance (six rows of six \
numbers, ordered [rotation, translation], left perturbation in the target \
frame). Files that declare different units are refused. The result is a \
registration file too, so it can be used by `framereg convert --registration` \
or averaged again.

Methods (--method):
  elementwise  the paper's entry-by-entry mean of the 4x4 matrices (not a rigid \
transform: its orthogonality defect is reported as a warning) and its nearest \
rigid transform
  chordal      SVD projection of the mean rotation matrix, mean translation
  markley      quaternion eigenvector mean (the same rotation as chordal)
  karcher      geodesic (Karcher) mean of the rotations, mean translation
  biinvariant  bi-invariant mean on SE(3)
  median       robust geodesic median (one bad registration does not drag it)
  workspace    the transform that best agrees with the inputs over a work volume: \
--param center=x,y,z --param size=x,y,z (source frame)
  covariance   maximum-likelihood fusion; every input needs a covariance

--weights gives each registration's relative trust (one finite number >= 0 per \
file, in file order; zero drops a file). Without --json a readable report goes to \
standard output and warnings to standard error as `warning: ...` lines; with \
--json one JSON object goes to standard output (or to FILE with -o, written \
atomically).";

const AFTER_HELP: &str = "\
Examples:
  framereg average short.json long.json cop.json --method chordal
  framereg average short.json long.json --method median --weights 2,1 --json
  framereg average a.json b.json --method workspace --param center=600,0,400 --param size=800,800,600
  framereg average a.json b.json --method elementwise     # the paper's mean, with its defect
  framereg average a.json b.json --method karcher -o mean.json

JSON fields (a registration file, schema framereg-registration version 1): \
schema, version, method, unit (the inputs' unit; null when none declares one), \
target_from_source {rotation (3x3, row-major), translation}, scale, covariance \
(when fused), n_inputs, inputs, weights, iterations, spread \
{max_rotation_deg, rms_rotation_deg, max_translation, rms_translation}, \
element_wise {matrix (4x4 rows), orthogonality_defect, determinant} (elementwise \
only), extra, diagnostics {warnings}.";

/// Arguments of `framereg average`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
pub struct AverageArgs {
    /// Registration files written by `framereg register -o` (`-` reads standard
    /// input, at most once).
    #[arg(value_name = "REG.json", required = true)]
    pub registrations: Vec<PathBuf>,

    /// Averaging method: elementwise, chordal, markley, karcher, biinvariant,
    /// median, workspace, covariance.
    #[arg(short, long, value_name = "NAME", default_value = "chordal")]
    pub method: String,

    /// One weight per registration, in file order (relative trust, >= 0).
    #[arg(
        short,
        long,
        value_name = "W1,W2,...",
        value_delimiter = ',',
        allow_hyphen_values = true
    )]
    pub weights: Option<Vec<f64>>,

    /// Method parameter, repeatable (e.g. center=x,y,z and size=x,y,z for
    /// workspace).
    #[arg(short = 'p', long = "param", value_name = "KEY=VALUE", value_parser = parse_param)]
    pub params: Vec<(String, String)>,

    /// Print one JSON object instead of the readable report.
    #[arg(long)]
    pub json: bool,

    /// Write the JSON object to FILE (atomically); with --json, instead of
    /// standard output.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,

    #[command(flatten)]
    pub unit: UnitArgs,
}

#[derive(Debug, Serialize)]
struct SpreadJson {
    max_rotation_deg: f64,
    rms_rotation_deg: f64,
    max_translation: f64,
    rms_translation: f64,
}

#[derive(Debug, Serialize)]
struct ElementWiseJson {
    matrix: [[f64; 4]; 4],
    orthogonality_defect: f64,
    determinant: f64,
}

#[derive(Debug, Serialize)]
struct Diagnostics {
    warnings: Vec<String>,
}

/// What `average` reports in its registration file beside the map (the schema's
/// report fields).
#[derive(Debug, Serialize)]
struct AverageReport {
    n_inputs: usize,
    inputs: Vec<String>,
    weights: Option<Vec<f64>>,
    iterations: usize,
    spread: SpreadJson,
    #[serde(skip_serializing_if = "Option::is_none")]
    element_wise: Option<ElementWiseJson>,
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    extra: BTreeMap<String, f64>,
    diagnostics: Diagnostics,
}

/// Runs `framereg average`.
///
/// # Errors
/// An unreadable or invalid registration file (named), an unknown method or
/// parameter, bad weights (usage errors), a failed average, or an unwritable
/// output file.
pub fn run(args: &AverageArgs) -> Result<(), CliError> {
    let labels: Vec<String> = (1..=args.registrations.len())
        .map(|k| format!("REGISTRATION {k}"))
        .collect();
    let inputs: Vec<(&str, &Path)> = labels
        .iter()
        .map(String::as_str)
        .zip(args.registrations.iter().map(PathBuf::as_path))
        .collect();
    check_files(&inputs, args.output.as_deref())?;
    let averager = average::create(&args.method, &args.params).map_err(CliError::from)?;
    if let Some(weights) = args
        .weights
        .as_ref()
        .filter(|weights| weights.len() != args.registrations.len())
    {
        return Err(CliError::usage(format!(
            "--weights gives {} weights for {} registration files; give one per file",
            weights.len(),
            args.registrations.len()
        )));
    }
    let loaded = args
        .registrations
        .iter()
        .map(|path| load_sample(path))
        .collect::<Result<Vec<_>, _>>()?;
    let unit = match (common_unit(&loaded)?, args.unit.unit()) {
        (Some(declared), Some(flag)) if declared != flag.symbol() => {
            return Err(CliError::usage(format!(
                "--unit {flag} contradicts the unit the registration files declare, {declared:?}"
            )));
        }
        (declared, flag) => declared.or(flag.map(|unit| unit.symbol().to_string())),
    };
    let samples: Vec<Sample> = loaded.iter().map(|(_, sample, _)| *sample).collect();
    let mean = averager
        .average(&samples, args.weights.as_deref())
        .map_err(|e| match CliError::from(e) {
            CliError::Usage(message) if args.weights.is_some() => {
                CliError::usage(format!("--weights: {message}"))
            }
            other => other,
        })?;

    let warnings = describe_warnings(&mean);
    let report = AverageReport {
        n_inputs: samples.len(),
        inputs: args.registrations.iter().map(|p| display_name(p)).collect(),
        weights: args.weights.clone(),
        iterations: mean.iterations,
        spread: SpreadJson {
            max_rotation_deg: mean.spread.max_rotation.to_degrees(),
            rms_rotation_deg: mean.spread.rms_rotation.to_degrees(),
            max_translation: mean.spread.max_translation,
            rms_translation: mean.spread.rms_translation,
        },
        element_wise: mean.element_wise.as_ref().map(|report| ElementWiseJson {
            matrix: rows(&report.matrix),
            orthogonality_defect: report.orthogonality_defect,
            determinant: report.determinant,
        }),
        extra: mean.extra.clone(),
        diagnostics: Diagnostics {
            warnings: warnings.clone(),
        },
    };
    let mut file = RegistrationFile::from(&mean.to_sample()).with_method(mean.method.clone());
    if let Some(unit) = &unit {
        file = file.with_unit(unit.clone());
    }
    let file = file
        .with_report(&report)
        .map_err(|e| CliError::Failed(format!("cannot write the registration file: {e}")))?;
    let json = render(&file)?;
    if let Some(path) = &args.output {
        write_atomically(path, json.as_bytes())?;
    }
    if args.json {
        warn(&warnings);
        if args.output.is_none() {
            print(&json)?;
        }
    } else {
        let mut text = readable_report(&mean, &report, unit.as_deref());
        report_warnings(&warnings, Some(&mut text));
        if let Some(path) = &args.output {
            text.push_str(&format!("\nJSON written to {}\n", path.display()));
        }
        print(&text)?;
    }
    Ok(())
}

/// The rows of a 4×4 matrix.
fn rows(matrix: &Matrix4) -> [[f64; 4]; 4] {
    [0, 1, 2, 3].map(|i| [0, 1, 2, 3].map(|j| matrix[(i, j)]))
}

/// Reads one registration file as a [`Sample`] (the file named in its
/// errors), with its name and declared unit.
fn load_sample(path: &Path) -> Result<(String, Sample, Option<String>), CliError> {
    let name = display_name(path);
    let loaded = load(path)?;
    let sample = Sample::try_from(&loaded.file).map_err(|e| located(&name, &e))?;
    Ok((name, sample, loaded.file.unit))
}

/// The unit the inputs declare (`None` when none does); inputs that declare two
/// different units cannot be averaged.
fn common_unit(loaded: &[(String, Sample, Option<String>)]) -> Result<Option<String>, CliError> {
    let mut declared = loaded
        .iter()
        .filter_map(|(name, _, unit)| unit.as_ref().map(|unit| (name, unit)));
    let Some((first_name, first_unit)) = declared.next() else {
        return Ok(None);
    };
    match declared.find(|(_, unit)| unit != &first_unit) {
        Some((name, unit)) => Err(CliError::input(
            Location::file(name),
            format!(
                "the registration is in {unit:?} but {first_name} is in {first_unit:?}; \
                 express them in one unit before averaging"
            ),
        )),
        None => Ok(Some(first_unit.clone())),
    }
}

/// The average's warnings as messages, with the element-wise mean's defect.
fn describe_warnings(mean: &Average) -> Vec<String> {
    let mut warnings: Vec<String> = Vec::new();
    if let Some(report) = mean.element_wise.as_ref().filter(|report| {
        report.orthogonality_defect > 1e-12 || (report.determinant - 1.0).abs() > 1e-12
    }) {
        warnings.push(format!(
            "the element-wise mean of the 4x4 matrices is not a rigid transform: orthogonality \
             defect |RᵀR − I| = {:.3e}, determinant {}; its nearest rigid transform is reported",
            report.orthogonality_defect, report.determinant
        ));
    }
    for warning in &mean.warnings {
        let message = warning.to_string();
        if !warnings.contains(&message) {
            warnings.push(message);
        }
    }
    warnings
}

/// The readable report.
fn readable_report(mean: &Average, file: &AverageReport, unit: Option<&str>) -> String {
    let unit = unit.unwrap_or(framereg::core::UNDECLARED);
    let mut out = String::new();
    let weighted = if file.weights.is_some() {
        ", weighted"
    } else {
        ""
    };
    out.push_str(&format!(
        "average: {} of {} registrations ({}){weighted}\n\n",
        mean.method,
        file.n_inputs,
        file.inputs.join(", ")
    ));
    out.push_str(&transform_block(&mean.target_from_source, mean.scale, unit));
    out.push_str(&format!(
        "\nspread of the inputs about the average:\n  rotation:    max {} deg, RMS {} deg\n  \
         translation: max {} {unit}, RMS {} {unit}\n",
        fixed(file.spread.max_rotation_deg, 6),
        fixed(file.spread.rms_rotation_deg, 6),
        fixed(file.spread.max_translation, 6),
        fixed(file.spread.rms_translation, 6)
    ));
    if mean.iterations > 0 {
        out.push_str(&format!("iterations: {}\n", mean.iterations));
    }
    if let Some(report) = &mean.element_wise {
        out.push_str("\nraw element-wise mean (not rigid), 4x4:\n");
        out.push_str(&matrix4(&report.matrix, 9, "  "));
        out.push_str(&format!(
            "  orthogonality defect {:.3e}, determinant {}\n",
            report.orthogonality_defect, report.determinant
        ));
    }
    out
}
