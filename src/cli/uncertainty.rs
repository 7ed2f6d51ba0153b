//! `framereg uncertainty`: the predicted error of a registration at target
//! points, its 6×6 covariance, and optionally a Monte Carlo check.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use clap::Args;
use serde::Serialize;

use framereg::core::{Point3, Problem, Vector3};
use framereg::estimate::{TripleChoice, registry};
use framereg::fuse::field::{GaussianProcess, GpConfig};
use framereg::uncertainty::{
    FleSource, MonteCarlo, NoiseModel, RegistrationCovariance, Sampled, SampledError, TargetError,
    UncertaintyError, bootstrap,
};

use super::covariance_columns::read_pairs_with_covariances;
use super::csv_input::display_name;
use super::error::{CliError, Location};
use super::output::{check_files, print, to_json, warn};
use super::registration_file::load;
use super::report::{Table, fixed};
use super::targets::read_targets;

/// The methods whose first-order covariance the prediction is (unweighted or
/// weighted least squares over all pairs).
const LEAST_SQUARES: [&str; 2] = ["kabsch", "horn"];

/// The paper's 3-point method, whose own first-order covariance is predicted.
const THREE_POINT: &str = "three-point";

/// Monte Carlo and bootstrap runs of at least this many trials show a progress
/// bar (on a terminal).
const PROGRESS_TRIALS: usize = 20_000;

pub const LONG_ABOUT: &str = "\
Predict how wrong a registration is at the points where the robot will work.

The fiducial localisation error (FLE, the RMS 3-D error of one measured pair) is \
given with --fle, or read from per-point covariance columns of PAIRS.csv \
(src_cxx,src_cxy,src_cxz,src_cyy,src_cyz,src_czz in the source frame and/or the \
same with dst_ in the target frame, in the file's unit squared), or estimated from \
the residuals (sigma^2 = sum |e_i|^2 / (3N - 6) per axis; --fle-from-residuals forces \
this even when covariance columns are present). From it and the layout of the \
pairs, the first-order covariance of the registration follows (that of least \
squares over all pairs, or for a three-point registration that of the paper's \
construction on its first three pairs, by its Jacobian), and at each target (TARGETS.csv: x,y,z and optionally name, in the source frame) the \
RMS error (the TRE), its 3x3 covariance and the radius holding the error with 95 % \
probability (the quantile of a weighted sum of chi-square variables, not a \
Gaussian shortcut).

The registration's residual does not predict its error: FRE and TRE are \
uncorrelated. A robot's error is mostly systematic, not random: where you have \
verification points, compare their measured error with this prediction.

--monte-carlo N re-runs the registration's method N times on noise drawn from \
the same model and reports the sampled RMS and 95 % radius beside the prediction. \
--bootstrap N refits N resamples of the pairs (with replacement) and reports the \
same; it needs no noise model and sees what the residuals show, but read it for \
ten pairs or more. Both use --seed and give the same numbers on any number of \
threads. --verify VERIFY.csv (a pair file of points not used in the fit) reports their \
measured error beside the predicted one, and the measured error field at every \
target: framereg-fusion's Gaussian process fitted on the verification errors, \
beside the predicted RMS. A measured field well above the prediction is the \
robot's systematic error, which more points do not average out.";

const AFTER_HELP: &str = "\
Examples:
  framereg uncertainty --registration cell.json --pairs pairs.csv --targets work.csv
  framereg uncertainty --registration cell.json --pairs pairs.csv --fle 0.5 --targets work.csv --monte-carlo 10000 --json

JSON fields: fle {value, from (residuals, given or covariances)}, covariance (6x6 \
of [omega (rad), nu], a left perturbation in the target frame, nu stated at \
covariance_origin), covariance_origin (the centroid of the mapped pairs, target \
frame), targets [{point (as given, source frame), rms, covariance (3x3, target \
frame), radius_95, monte_carlo {trials, rms, radius_95} or null, bootstrap {trials, \
rms, radius_95} or null}]; with --verify also \
verification {points [{line, measured, predicted_rms}], measured_rms, predicted_rms, \
measured_field_model (\"gp\" or null)} and per target measured_field {error [x,y,z], \
norm, sigma}.";

/// Arguments of `framereg uncertainty`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
pub struct UncertaintyArgs {
    /// The registration file (`register -o`).
    #[arg(long, value_name = "REG.json")]
    pub registration: PathBuf,

    /// The pairs it was fitted on.
    #[arg(long, value_name = "PAIRS.csv")]
    pub pairs: PathBuf,

    /// The FLE: RMS 3-D error of one pair (sqrt(3) sigma for sigma per axis).
    #[arg(long, value_name = "FLE", conflicts_with = "fle_from_residuals")]
    pub fle: Option<f64>,

    /// Estimate the FLE from the residuals even when covariance columns exist.
    #[arg(long)]
    pub fle_from_residuals: bool,

    /// Points where the error is predicted (x,y,z[,name], source frame).
    #[arg(long, value_name = "TARGETS.csv")]
    pub targets: PathBuf,

    /// Also run this many Monte Carlo trials of the registration's method.
    #[arg(long, value_name = "N")]
    pub monte_carlo: Option<usize>,

    /// Also refit this many bootstrap resamples of the pairs.
    #[arg(long, value_name = "N")]
    pub bootstrap: Option<usize>,

    /// Seed of the Monte Carlo trials and the bootstrap resamples.
    #[arg(long, value_name = "N", default_value_t = framereg::core::DEFAULT_SEED)]
    pub seed: u64,

    /// Verification pairs not used in the fit (a pair file): their measured
    /// error beside the prediction.
    #[arg(long, value_name = "VERIFY.csv")]
    pub verify: Option<PathBuf>,

    /// Print one JSON object instead of the readable report.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Serialize)]
struct VerificationPointJson {
    line: usize,
    measured: f64,
    predicted_rms: f64,
}

#[derive(Debug, Serialize)]
struct VerificationJson {
    points: Vec<VerificationPointJson>,
    measured_rms: f64,
    predicted_rms: f64,
    /// The model of the measured error field at the targets (`"gp"`), or null
    /// when it could not be fitted (the reason is warned).
    measured_field_model: Option<&'static str>,
}

/// The measured error field at one target: framereg-fusion's Gaussian process
/// fitted on the verification points' errors `q − T̂ p`.
#[derive(Debug, Serialize)]
struct MeasuredFieldJson {
    /// The field's error vector at the target (target frame axes).
    error: [f64; 3],
    /// Its length, beside the predicted `rms`.
    norm: f64,
    /// The process's standard deviation there (large far from the
    /// verification points, where the field is only its mean).
    sigma: f64,
}

#[derive(Debug, Serialize)]
struct FleJson {
    value: f64,
    from: FleSource,
}

/// A sampling run's figures at one target (Monte Carlo or bootstrap).
#[derive(Debug, Serialize)]
struct SampledJson {
    trials: usize,
    rms: f64,
    radius_95: f64,
}

impl SampledJson {
    fn of(sampled: &SampledError) -> Self {
        Self {
            trials: sampled.trials,
            rms: sampled.rms,
            radius_95: sampled.radius_95,
        }
    }
}

#[derive(Debug, Serialize)]
struct TargetJson {
    point: [f64; 3],
    rms: f64,
    covariance: [[f64; 3]; 3],
    radius_95: f64,
    monte_carlo: Option<SampledJson>,
    bootstrap: Option<SampledJson>,
    /// With --verify only.
    #[serde(skip_serializing_if = "Option::is_none")]
    measured_field: Option<MeasuredFieldJson>,
}

#[derive(Debug, Serialize)]
struct UncertaintyJson {
    fle: FleJson,
    covariance: [[f64; 6]; 6],
    covariance_origin: [f64; 3],
    targets: Vec<TargetJson>,
    #[serde(skip_serializing_if = "Option::is_none")]
    verification: Option<VerificationJson>,
}

/// Runs `framereg uncertainty`.
///
/// # Errors
/// Bad input files (located), a scaled registration, no redundancy to estimate
/// the FLE, a degenerate layout, a Monte Carlo whose trials all fail.
pub fn run(args: &UncertaintyArgs) -> Result<(), CliError> {
    check_files(
        &[
            ("REGISTRATION", &args.registration),
            ("PAIRS", &args.pairs),
            ("TARGETS", &args.targets),
        ],
        None,
    )?;
    if let Some(verify) = &args.verify {
        check_files(&[("VERIFY", verify)], None)?;
    }
    let registration = load(&args.registration)?;
    let registration_name = display_name(&args.registration);
    if registration.scale != 1.0 {
        return Err(CliError::input(
            Location::file(&registration_name),
            format!(
                "the prediction models a rigid registration; this one has the scale {}",
                registration.scale
            ),
        ));
    }
    let transform = registration.target_from_source;
    let method = registration.file.method.as_deref();
    if let Some(method) = method
        && !LEAST_SQUARES.contains(&method)
        && method != THREE_POINT
    {
        warn(&[format!(
            "{registration_name} was fitted by {method}; the prediction is that of a \
             least-squares fit of all pairs (kabsch), which {method} is not: its own error \
             is measured by --monte-carlo"
        )]);
    }
    let pairs = read_pairs_with_covariances(&args.pairs)?;
    let input = &pairs.input;
    let weights = input.weights.as_deref();
    let noise = match (args.fle, &pairs.covariances, args.fle_from_residuals) {
        (Some(fle), _, _) => {
            NoiseModel::from_fle(fle).map_err(|e| CliError::usage(format!("--fle {fle}: {e}")))?
        }
        (None, Some(covariances), false) => NoiseModel::per_point(covariances.clone()),
        _ => NoiseModel::from_residuals(&input.pairs, weights, &transform)
            .map_err(|e| CliError::input(Location::file(&input.file), e.to_string()))?,
    };
    let covariance = if method == Some(THREE_POINT) {
        // The paper's construction on the triple it used (the default choice,
        // the first three pairs of positive weight: the file records no other).
        let mut problem = Problem::new(&input.pairs);
        if let Some(weights) = weights {
            problem = problem.with_weights(weights);
        }
        let triple = TripleChoice::First.select(&problem).ok_or_else(|| {
            CliError::input(
                Location::file(&input.file),
                "a three-point registration needs three pairs of positive weight",
            )
        })?;
        RegistrationCovariance::three_point(&input.pairs, weights, &transform, &noise, triple)
    } else {
        RegistrationCovariance::first_order(&input.pairs, weights, &transform, &noise)
    }
    .map_err(|e| CliError::input(Location::file(&input.file), e.to_string()))?;
    let targets = read_targets(&args.targets)?;
    let predicted = covariance
        .target_errors(&targets.points)
        .map_err(|e| CliError::Failed(e.to_string()))?;
    let sampler = Sampler {
        seed: args.seed,
        method,
        input,
        transform: &transform,
        targets: &targets.points,
    };
    let sampled = match args.monte_carlo {
        Some(trials) => Some(sampler.run(Sampling::MonteCarlo(&noise), trials)?),
        None => None,
    };
    let resampled = match args.bootstrap {
        Some(trials) => Some(sampler.run(Sampling::Bootstrap, trials)?),
        None => None,
    };
    let verify = match &args.verify {
        Some(path) => Some(super::csv_input::read_pairs(
            path,
            super::csv_input::DEFAULT_MAX_PAIRS,
        )?),
        None => None,
    };
    let field = verify
        .as_ref()
        .and_then(|verify| measured_field(verify, &transform, &targets.points));
    let origin = covariance.centroid();
    let about = covariance.about(&origin);
    let mut rows = [[0.0; 6]; 6];
    for (i, row) in rows.iter_mut().enumerate() {
        for (j, value) in row.iter_mut().enumerate() {
            *value = about[(i, j)];
        }
    }
    let report = UncertaintyJson {
        fle: FleJson {
            value: noise.fle(),
            from: noise.source(),
        },
        covariance: rows,
        covariance_origin: origin.coords.into(),
        targets: targets
            .points
            .iter()
            .zip(&predicted)
            .enumerate()
            .map(|(k, (point, error))| TargetJson {
                point: point.coords.into(),
                rms: error.rms,
                covariance: error.covariance.transpose().into(),
                radius_95: error.radius_95,
                monte_carlo: sampled.as_ref().map(|s| SampledJson::of(&s[k])),
                bootstrap: resampled.as_ref().map(|s| SampledJson::of(&s[k])),
                measured_field: field.as_ref().map(|f| {
                    let (error, variance) = f[k];
                    MeasuredFieldJson {
                        error: error.into(),
                        norm: error.norm(),
                        sigma: variance.max(0.0).sqrt(),
                    }
                }),
            })
            .collect(),
        verification: verify.as_ref().map(|verify| VerificationJson {
            measured_field_model: field.as_ref().map(|_| "gp"),
            ..verification(verify, &covariance, &noise, &transform)
        }),
    };
    if args.json {
        print(&to_json(&report)?)
    } else {
        let unit = registration.file.unit.clone();
        print(&readable(
            &report,
            &Columns {
                predicted: &predicted,
                monte_carlo: sampled.as_deref(),
                bootstrap: resampled.as_deref(),
                three_point: method == Some(THREE_POINT),
            },
            targets.names.as_deref(),
            unit,
        ))
    }
}

/// The measured error of verification pairs beside its prediction: the
/// predicted RMS of `‖q − T̂ p‖` is `√(TRE²(p) + FLE²)`, the registration's
/// error and the verification point's own measurement error (the FLE of a unit
/// weight pair; per-point covariances give no FLE for a new point, so their RMS
/// is used).
fn verification(
    input: &super::csv_input::PairsFile,
    covariance: &RegistrationCovariance,
    noise: &NoiseModel,
    transform: &framereg::core::Isometry3,
) -> VerificationJson {
    let field = covariance.rms_field();
    let fle = noise.fle();
    let points: Vec<VerificationPointJson> = input
        .pairs
        .iter()
        .zip(&input.lines)
        .map(|(pair, &line)| VerificationPointJson {
            line,
            measured: (pair.target - transform * pair.source).norm(),
            predicted_rms: (field.mean_square(&pair.source) + fle * fle).sqrt(),
        })
        .collect();
    let n = points.len().max(1) as f64;
    let rms = |f: &dyn Fn(&VerificationPointJson) -> f64| {
        (points.iter().map(|p| f(p) * f(p)).sum::<f64>() / n).sqrt()
    };
    VerificationJson {
        measured_rms: rms(&|p| p.measured),
        predicted_rms: rms(&|p| p.predicted_rms),
        points,
        measured_field_model: None,
    }
}

/// The measured error field at the targets: framereg-fusion's Gaussian process
/// (its default configuration: hyper-parameters by marginal likelihood) fitted
/// on the verification points' errors `q − T̂ p` at `p` (source frame), its
/// predictive mean and latent variance at each target. `None`, with a warning,
/// when it cannot be fitted (fewer than two verification points, a singular
/// system).
fn measured_field(
    verify: &super::csv_input::PairsFile,
    transform: &framereg::core::Isometry3,
    targets: &[Point3],
) -> Option<Vec<(Vector3, f64)>> {
    let inputs: Vec<Point3> = verify.pairs.iter().map(|pair| pair.source).collect();
    let errors: Vec<Vector3> = verify
        .pairs
        .iter()
        .map(|pair| pair.target - transform * pair.source)
        .collect();
    match GaussianProcess::fit(&inputs, &errors, &GpConfig::new()) {
        Ok(process) => Some(process.predict_many_with_variance(targets)),
        Err(error) => {
            warn(&[format!(
                "{}: no measured error field at the targets: {error}",
                verify.file
            )]);
            None
        }
    }
}

/// Which sampling run: the Monte Carlo under a noise model, or the bootstrap
/// over the pairs.
#[derive(Clone, Copy)]
enum Sampling<'a> {
    MonteCarlo(&'a NoiseModel),
    Bootstrap,
}

impl Sampling<'_> {
    /// The option that asked for it, and its name on the progress bar.
    fn names(self) -> (&'static str, &'static str) {
        match self {
            Sampling::MonteCarlo(_) => ("--monte-carlo", "Monte Carlo"),
            Sampling::Bootstrap => ("--bootstrap", "bootstrap"),
        }
    }
}

/// What a sampling run re-fits: the registration's method (Kabsch when the file
/// names none) on the pairs, and where it measures the error.
struct Sampler<'a> {
    seed: u64,
    method: Option<&'a str>,
    input: &'a super::csv_input::PairsFile,
    transform: &'a framereg::core::Isometry3,
    targets: &'a [Point3],
}

impl Sampler<'_> {
    /// Runs `trials` trials of `sampling`, with a progress bar on a terminal for
    /// long runs.
    fn run(&self, sampling: Sampling<'_>, trials: usize) -> Result<Vec<SampledError>, CliError> {
        let (option, label) = sampling.names();
        let method = self.method.unwrap_or("kabsch");
        let estimator = registry::create(method, &[]).map_err(|e| {
            CliError::Failed(format!("cannot re-run {method:?} for the {label}: {e}"))
        })?;
        let weights = self.input.weights.as_deref();
        let show = trials >= PROGRESS_TRIALS && std::io::stderr().is_terminal();
        let result = with_progress(label, trials, show, |done| match sampling {
            Sampling::MonteCarlo(noise) => MonteCarlo::new(trials).with_seed(self.seed).run(
                estimator.as_ref(),
                &self.input.pairs,
                weights,
                self.transform,
                noise,
                self.targets,
                Some(done),
            ),
            Sampling::Bootstrap => bootstrap(
                estimator.as_ref(),
                &self.input.pairs,
                weights,
                self.transform,
                self.targets,
                trials,
                self.seed,
                Some(done),
            ),
        });
        match result {
            Ok(sampled) => Ok(sampled.targets),
            Err(UncertaintyError::NoTrials) => {
                Err(CliError::usage(format!("{option} needs at least 1 trial")))
            }
            Err(other) => Err(CliError::Failed(format!("{label}: {other}"))),
        }
    }
}

/// Runs `work` with a counter of finished trials, drawing a progress bar from
/// it on stderr every 200 ms while `show`.
fn with_progress(
    label: &str,
    trials: usize,
    show: bool,
    work: impl FnOnce(&AtomicUsize) -> Result<Sampled, UncertaintyError>,
) -> Result<Sampled, UncertaintyError> {
    let done = AtomicUsize::new(0);
    let finished = AtomicBool::new(false);
    std::thread::scope(|scope| {
        if show {
            scope.spawn(|| {
                while !finished.load(Ordering::Relaxed) {
                    let count = done.load(Ordering::Relaxed).min(trials);
                    let filled = 40 * count / trials.max(1);
                    eprint!(
                        "\r{label} [{}{}] {count}/{trials}",
                        "#".repeat(filled),
                        " ".repeat(40 - filled)
                    );
                    std::thread::sleep(Duration::from_millis(200));
                }
                eprintln!();
            });
        }
        let result = work(&done);
        finished.store(true, Ordering::Relaxed);
        result
    })
}

/// The per-target figures of the readable report's table.
struct Columns<'a> {
    predicted: &'a [TargetError],
    monte_carlo: Option<&'a [SampledError]>,
    bootstrap: Option<&'a [SampledError]>,
    /// Whether the prediction is the 3-point construction's (not least squares').
    three_point: bool,
}

/// The readable report.
fn readable(
    report: &UncertaintyJson,
    columns: &Columns<'_>,
    names: Option<&[String]>,
    unit: Option<String>,
) -> String {
    let unit = unit.unwrap_or_else(|| "(pair-file unit)".to_string());
    let from = match report.fle.from {
        FleSource::Residuals => "estimated from the residuals, sum |e|^2 / (3N - 6)",
        FleSource::Given => "given",
        FleSource::Covariances => "from the per-point covariances",
    };
    let mut out = format!(
        "FLE (RMS 3-D error of one pair): {} {unit}, {from}\n",
        fixed(report.fle.value, 6)
    );
    let c = &report.covariance;
    let origin = report.covariance_origin;
    out.push_str(&format!(
        "\nregistration covariance ([omega, nu], left perturbation in the target frame, about \
         ({}, {}, {})):\n  sigma rotation (deg): {} {} {}\n  sigma translation ({unit}): {} {} {}\n",
        fixed(origin[0], 3),
        fixed(origin[1], 3),
        fixed(origin[2], 3),
        fixed(c[0][0].sqrt().to_degrees(), 6),
        fixed(c[1][1].sqrt().to_degrees(), 6),
        fixed(c[2][2].sqrt().to_degrees(), 6),
        fixed(c[3][3].sqrt(), 6),
        fixed(c[4][4].sqrt(), 6),
        fixed(c[5][5].sqrt(), 6),
    ));
    if columns.three_point {
        out.push_str(
            "  (the paper's three-point construction on its first three pairs: p1 is mapped \
             exactly, p2 gives the direction, p3 the plane)\n",
        );
    }
    let mut header = vec!["target", "x", "y", "z", "rms", "radius 95%"];
    if columns.monte_carlo.is_some() {
        header.extend(["MC rms", "MC radius 95%"]);
    }
    if columns.bootstrap.is_some() {
        header.extend(["bootstrap rms", "bootstrap radius 95%"]);
    }
    let measured = report.targets.iter().all(|t| t.measured_field.is_some());
    if measured && !report.targets.is_empty() {
        header.extend(["measured field", "field sigma"]);
    }
    let mut table = Table::new(&header);
    for (k, (target, error)) in report.targets.iter().zip(columns.predicted).enumerate() {
        let name = names.map_or_else(|| k.to_string(), |n| n[k].clone());
        let mut row = vec![
            name,
            fixed(target.point[0], 3),
            fixed(target.point[1], 3),
            fixed(target.point[2], 3),
            fixed(error.rms, 6),
            fixed(error.radius_95, 6),
        ];
        for sampled in [columns.monte_carlo, columns.bootstrap]
            .into_iter()
            .flatten()
        {
            row.push(fixed(sampled[k].rms, 6));
            row.push(fixed(sampled[k].radius_95, 6));
        }
        if let Some(field) = target.measured_field.as_ref().filter(|_| measured) {
            row.push(fixed(field.norm, 6));
            row.push(fixed(field.sigma, 6));
        }
        table.row(row);
    }
    out.push_str(&format!("\npredicted error at the targets ({unit}):\n"));
    if measured && !report.targets.is_empty() {
        out.push_str(
            "  (measured field: the verification points' error, interpolated by a Gaussian \
             process; its sigma grows away from those points)\n",
        );
    }
    out.push_str(&table.render("  "));
    if let Some(verification) = &report.verification {
        out.push_str(&format!(
            "\nverification points ({}): measured RMS error {} against {} predicted (the \
             registration's error and the points' own FLE){}\n",
            verification.points.len(),
            fixed(verification.measured_rms, 6),
            fixed(verification.predicted_rms, 6),
            if verification.measured_rms > 2.0 * verification.predicted_rms {
                ": well above the prediction, so the error is mostly systematic, not noise"
            } else {
                ""
            }
        ));
    }
    out.push_str(
        "\nThe residual of one registration does not predict its error (FRE and TRE are \
         uncorrelated): this prediction comes from the FLE and the layout. A robot's error is \
         mostly systematic; compare verification points' measured error with it.\n",
    );
    out
}
