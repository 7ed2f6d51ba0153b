//! `framereg cop`: contact points on a known plate from a force/torque sensor
//! log (centre of pressure), each with its standard deviation.

use framereg_core::quote;
use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use framereg::core::{LengthUnit, Matrix3, Point3, Vector3, unit_label};
use framereg::pose::{Pose, PoseConvention};
use framereg_acquire::AcquireError;
use framereg_acquire::contact::{
    ContactDetection, ContactOutcome, CopEstimator, PointFrame, Rejections,
};
use framereg_acquire::cop::{CopSolver, ForceSense};
use framereg_acquire::mounting::SensorMounting;
use framereg_acquire::noise::SensorNoise;
use framereg_acquire::plane::ContactPlane;
use framereg_acquire::wrench::{WrenchSample, parse_wrench_csv};

use super::args::{ConventionArg, UnitArgs, parse_positive};
use super::convert::describe_pose_error;
use super::csv_input::{declared_unit_in_text, display_name, read_text};
use super::error::{CliError, Location};
use super::output::{check_files, print, to_json, write_atomically};
use super::registration_file::RigidTransform;
use super::report::{Table, fixed, pose_values, rounded};
use super::unit::resolve;
use super::warnings::report_warnings;

/// Default per-sample force noise, newtons.
pub const DEFAULT_FORCE_STD: f64 = 0.05;
/// Default per-sample moment noise, N·mm.
pub const DEFAULT_MOMENT_STD: f64 = 2.0;
/// Default pressing force that starts a contact, newtons (the release is half).
pub const DEFAULT_THRESHOLD: f64 = 5.0;
/// A contact whose reduced chi-square exceeds this gets a warning: its samples
/// scatter more than the noise model says, so its std is too small.
pub const CHI_SQUARE_WARNING: f64 = 3.0;

pub const LONG_ABOUT: &str = "\
Contact points from a 6-axis force/torque sensor log: the tool presses a plate of \
known plane on the sensor, and each press gives the point where it touched (the \
centre of pressure, the paper's Eqs 14-15), with its standard deviation.

WRENCH.csv holds one sample a line, t,fx,fy,fz,mx,my,mz: seconds, newtons, and \
moments in N*mm about the sensor origin in sensor axes, comma-separated, with an \
optional header (a header naming all seven columns selects them by name, in any \
order; one naming none is a label; one naming only some is an error), `#` comments and blank lines. Times must increase. Lengths come out in \
the moments' length unit: N*mm gives millimetres (multiply N*m moments by 1000 \
first, or give every length in metres).

Several contacts may follow each other in one file, separated by lift-off. A \
contact starts when the force pressing into the plate reaches --threshold and ends \
when it falls below half of it. Of each contact the first 0.1 s (landing) and the \
last 0.05 s (lift-off) are dropped, as are samples pressing with less than half the \
contact's median force or closer than 30 degrees to the plate; the rest are fitted \
by weighted least squares under the noise model.

--plane nx,ny,nz,d is the plate surface n . p = d in the sensor frame: n points out \
of the plate towards the tool, d is the plate surface's distance from the sensor \
origin along n (mm). For a sensor that reports the force the plate exerts on the \
tool (the reaction) instead of the force on the plate, negate all four numbers: the \
same plane with the normal reversed.

Points are in the sensor frame, or in world coordinates with --sensor-pose (the \
sensor's pose in the world, world_from_sensor, in --convention).

Noise model: --force-std and --moment-std are the white noise of ONE sample on \
every axis, independent from sample to sample, so a contact of n samples averages \
it down by about sqrt(n). The defaults, 0.05 N and 2 N*mm, are of the order of the \
resolution of an ATI Mini40/Mini45-class sensor (typical, unsourced: measure your \
own by logging the unloaded sensor and taking the standard deviation of each \
channel, at the rate you log). Errors common to all samples of a contact \
(calibration, about 1-2% of full scale on ATI-class sensors, also unsourced) do not \
average out and are NOT in the printed std. A sensor's internal filter makes \
neighbouring samples correlated, which makes the std too optimistic: give the noise \
of the filtered signal and log at its bandwidth. A warning says when a contact's \
samples scatter more than the noise model predicts (reduced chi-square above 3).";

const AFTER_HELP: &str = "\
Examples:
  framereg cop presses.csv --plane 0,0,1,12
  framereg cop presses.csv --plane 0,0,1,12 --force-std 0.02 --moment-std 0.5 --threshold 10
  framereg cop presses.csv --plane 0,0,1,12 --sensor-pose \"500, 200, 0, 0, 0, 90\"
  framereg cop presses.csv --plane 0,0,1,12 --sensor-pose 0.5,0.2,0,0,0,1.5708 --convention ur
  framereg cop presses.csv --plane 0,0,-1,-12 --json     # sensor reports the reaction
  framereg cop presses.csv --plane 0,0,1,12 --sensor-pose \"500, 200, 0, 0, 0, 90\" -o points.csv
  framereg pairs --robot poses.csv --convention xyzrpy --world points.csv -o pairs.csv

A WRENCH.csv (a 20 N press at (30, -40) on a plate 10 mm above the sensor origin):
  t,fx,fy,fz,mx,my,mz
  0.000,0,0,-20,800,600,0
  0.002,0,0,-20,800,600,0

JSON fields: file, frame (\"sensor\" or \"world\"), samples, n_contacts, n_located, \
plane {normal, offset}, sensor_pose (null, or {convention, values, \
world_from_sensor {rotation, translation}}), noise {force_std, moment_std}, \
detection {contact_force, release_force, settle_time, release_time, \
plateau_fraction, min_samples}, contacts [{index, start_time, end_time, samples, \
open_ended, peak_force, located, point, std, covariance (3x3, row-major), kept, \
rejected {transient, weak, oblique}, mean_normal_force, median_plate_angle_deg, \
median_residual_moment, reduced_chi_square, error}], warnings.";

/// Arguments of `framereg cop`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
pub struct CopArgs {
    /// Force/torque log t,fx,fy,fz,mx,my,mz (`-` reads standard input).
    #[arg(value_name = "WRENCH.csv")]
    pub wrench: PathBuf,

    /// The plate surface n . p = d in the sensor frame: nx,ny,nz,d (n out of the
    /// plate, towards the tool; d in mm).
    #[arg(long, value_name = "NX,NY,NZ,D", allow_hyphen_values = true, value_parser = parse_plane)]
    pub plane: ContactPlane,

    /// The sensor's pose in the world (world_from_sensor), in --convention; the
    /// points are then in world coordinates.
    #[arg(long, value_name = "V1,V2,...", allow_hyphen_values = true)]
    pub sensor_pose: Option<String>,

    /// How --sensor-pose is written.
    #[arg(long, value_enum, value_name = "NAME", default_value = "xyzrpy")]
    pub convention: ConventionArg,

    /// Per-sample force noise, newtons (one standard deviation, every axis).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_FORCE_STD, value_parser = parse_positive)]
    pub force_std: f64,

    /// Per-sample moment noise, N*mm (one standard deviation, every axis).
    #[arg(long, value_name = "N*mm", default_value_t = DEFAULT_MOMENT_STD, value_parser = parse_positive)]
    pub moment_std: f64,

    /// Pressing force that starts a contact, newtons; the contact ends below
    /// half of it.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_THRESHOLD, value_parser = parse_positive)]
    pub threshold: f64,

    /// Print one JSON object instead of the readable report.
    #[arg(long)]
    pub json: bool,

    /// Write the located contact points to FILE (atomically) as a world-points
    /// file for `framereg pairs --world`: `id,x,y,z`, the id being the contact's
    /// index, with its times and std in a comment line above it.
    #[arg(short, long, value_name = "POINTS.csv")]
    pub output: Option<PathBuf>,

    #[command(flatten)]
    pub unit: UnitArgs,
}

/// `--plane nx,ny,nz,d`.
fn parse_plane(text: &str) -> Result<ContactPlane, String> {
    ContactPlane::parse(text).map_err(|e| e.to_string())
}

#[derive(Debug, Serialize)]
struct PlaneJson {
    normal: [f64; 3],
    offset: f64,
}

#[derive(Debug, Serialize)]
struct SensorPoseJson {
    convention: PoseConvention,
    values: Vec<f64>,
    world_from_sensor: RigidTransform,
}

#[derive(Debug, Serialize)]
struct NoiseJson {
    force_std: f64,
    moment_std: f64,
}

#[derive(Debug, Serialize)]
struct DetectionJson {
    contact_force: f64,
    release_force: f64,
    settle_time: f64,
    release_time: f64,
    plateau_fraction: f64,
    min_samples: usize,
}

#[derive(Debug, Serialize)]
struct ContactJson {
    index: usize,
    start_time: f64,
    end_time: f64,
    samples: usize,
    open_ended: bool,
    peak_force: f64,
    located: bool,
    point: Option<[f64; 3]>,
    std: Option<[f64; 3]>,
    covariance: Option<[[f64; 3]; 3]>,
    kept: Option<usize>,
    rejected: Option<Rejections>,
    mean_normal_force: Option<f64>,
    median_plate_angle_deg: Option<f64>,
    median_residual_moment: Option<f64>,
    reduced_chi_square: Option<f64>,
    error: Option<String>,
}

#[derive(Debug, Serialize)]
struct CopJson<'a> {
    file: &'a str,
    frame: PointFrame,
    samples: usize,
    n_contacts: usize,
    n_located: usize,
    plane: PlaneJson,
    sensor_pose: Option<SensorPoseJson>,
    noise: NoiseJson,
    detection: DetectionJson,
    contacts: Vec<ContactJson>,
    warnings: &'a [String],
}

/// Runs `framereg cop`.
///
/// # Errors
/// A malformed log (file, line and column), a bad --sensor-pose (usage), no
/// contact in the log, or no contact that could be located.
pub fn run(args: &CopArgs) -> Result<(), CliError> {
    let convention = args.convention.convention();
    let sensor_pose = match &args.sensor_pose {
        Some(text) => Some(Pose::parse(convention, text).map_err(|e| {
            CliError::usage(format!(
                "--sensor-pose {}: {} ({convention}: {})",
                quote::field(text),
                describe_pose_error(&e, convention),
                convention.field_names().join(", ")
            ))
        })?),
        None => None,
    };
    let noise = SensorNoise::new(args.force_std, args.moment_std)?;
    let detection = ContactDetection::new().with_forces(args.threshold, args.threshold / 2.0)?;
    let mut estimator =
        CopEstimator::new(CopSolver::new(args.plane), noise).with_detection(detection);
    if let Some(pose) = &sensor_pose {
        estimator = estimator.with_mounting(SensorMounting::new(*pose.as_isometry()));
    }

    check_files(&[("WRENCH", &args.wrench)], args.output.as_deref())?;
    let name = display_name(&args.wrench);
    let text = read_text(&args.wrench)?;
    let unit = resolve(
        args.unit.unit(),
        declared_unit_in_text(&name, &text)?,
        &name,
    )?;
    let samples = parse_wrench_csv(&text).map_err(|e| CliError::parse(&name, &e))?;
    let outcomes = estimator
        .estimate_all(&samples)
        .map_err(|e| explain(e, &name, &samples, &estimator))?;

    // A located contact must have a finite point and covariance: forces or
    // moments near the top of the number range can overflow the fit.
    if let Some((outcome, estimate)) = outcomes.iter().find_map(|o| match &o.result {
        Ok(estimate)
            if !(estimate.fit.point.iter().all(|c| c.is_finite())
                && estimate.fit.covariance.iter().all(|c| c.is_finite())) =>
        {
            Some((o, estimate))
        }
        _ => None,
    }) {
        return Err(CliError::input(
            Location::file(&name),
            format!(
                "{}: the contact point computed from its samples is not finite (point {:?}): \
                 the forces and moments overflow the range of the numbers (about 1.8e308) in \
                 the fit; check the log's values and units",
                describe_contact(outcome),
                [
                    estimate.fit.point.x,
                    estimate.fit.point.y,
                    estimate.fit.point.z
                ],
            ),
        ));
    }

    let located = outcomes.iter().filter(|o| o.result.is_ok()).count();
    if located == 0 {
        let reasons: Vec<String> = outcomes
            .iter()
            .map(|o| format!("{}: {}", describe_contact(o), error_text(o)))
            .collect();
        let n = outcomes.len();
        let plural = if n == 1 { "" } else { "s" };
        return Err(CliError::Failed(format!(
            "{name}: no contact point could be located ({n} contact{plural} found): {}",
            reasons.join("; ")
        )));
    }
    let warnings = warnings(&outcomes);
    if let Some(path) = &args.output {
        write_atomically(path, points_csv(&outcomes, unit).as_bytes())?;
    }

    let frame = if sensor_pose.is_some() {
        PointFrame::World
    } else {
        PointFrame::Sensor
    };
    if args.json {
        let json = CopJson {
            file: &name,
            frame,
            samples: samples.len(),
            n_contacts: outcomes.len(),
            n_located: located,
            plane: PlaneJson {
                normal: args.plane.normal().into(),
                offset: args.plane.offset(),
            },
            sensor_pose: sensor_pose.map(|pose| SensorPoseJson {
                convention,
                values: pose.to_values(convention),
                world_from_sensor: RigidTransform::from_isometry(pose.as_isometry()),
            }),
            noise: NoiseJson {
                force_std: args.force_std,
                moment_std: args.moment_std,
            },
            detection: detection_json(estimator.detection()),
            contacts: outcomes.iter().map(contact_json).collect(),
            warnings: &warnings,
        };
        report_warnings(&warnings, None);
        print(&to_json(&json)?)
    } else {
        let mut text = readable(args, &name, &samples, &outcomes, frame, unit);
        report_warnings(&warnings, Some(&mut text));
        print(&text)
    }
}

/// The located contacts as a world-points file `framereg pairs --world` reads:
/// `id,x,y,z` (id = the contact's index), each after a comment with its times
/// and std, after a `# unit:` line when the unit is declared.
fn points_csv(outcomes: &[ContactOutcome], unit: Option<LengthUnit>) -> String {
    let mut out = String::new();
    if let Some(unit) = unit {
        out.push_str(&format!("# unit: {unit}\n"));
    }
    out.push_str("id,x,y,z\n");
    for outcome in outcomes {
        if let Ok(estimate) = &outcome.result {
            let s = &outcome.segment;
            let (point, std) = (estimate.fit.point, estimate.fit.std());
            out.push_str(&format!(
                "# contact {}: t = {} s to {} s, std {} {} {}\n{},{},{},{}\n",
                s.index,
                s.start_time,
                s.end_time,
                std.x,
                std.y,
                std.z,
                s.index,
                point.x,
                point.y,
                point.z
            ));
        }
    }
    out
}

fn detection_json(d: &ContactDetection) -> DetectionJson {
    DetectionJson {
        contact_force: d.contact_force(),
        release_force: d.release_force(),
        settle_time: d.settle_time(),
        release_time: d.release_time(),
        plateau_fraction: d.plateau_fraction(),
        min_samples: d.min_samples(),
    }
}

fn rows(m: &Matrix3) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[(i, j)]))
}

fn array(v: &Vector3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn point_array(p: &Point3) -> [f64; 3] {
    [p.x, p.y, p.z]
}

fn contact_json(outcome: &ContactOutcome) -> ContactJson {
    let segment = &outcome.segment;
    let estimate = outcome.result.as_ref().ok();
    let fit = estimate.map(|e| &e.fit);
    ContactJson {
        index: segment.index,
        start_time: segment.start_time,
        end_time: segment.end_time,
        samples: segment.len(),
        open_ended: segment.open_ended,
        peak_force: segment.peak_force,
        located: estimate.is_some(),
        point: fit.map(|f| point_array(&f.point)),
        std: fit.map(|f| array(&f.std())),
        covariance: fit.map(|f| rows(&f.covariance)),
        kept: fit.map(|f| f.samples),
        rejected: estimate.map(|e| e.rejected),
        mean_normal_force: fit.map(|f| f.mean_normal_force),
        median_plate_angle_deg: fit.map(|f| f.median_plate_angle.to_degrees()),
        median_residual_moment: fit.map(|f| f.median_residual_moment),
        reduced_chi_square: fit.and_then(|f| f.reduced_chi_square),
        error: outcome.result.is_err().then(|| error_text(outcome)),
    }
}

/// "contact 1 (1.8 s to 2.498 s)".
fn describe_contact(outcome: &ContactOutcome) -> String {
    let s = &outcome.segment;
    if s.open_ended {
        format!(
            "contact {} ({} s to the end of the log)",
            s.index, s.start_time
        )
    } else {
        format!(
            "contact {} ({} s to {} s)",
            s.index, s.start_time, s.end_time
        )
    }
}

/// Why a contact was not located, without repeating which contact it is.
fn error_text(outcome: &ContactOutcome) -> String {
    match &outcome.result {
        Ok(_) => String::new(),
        Err(AcquireError::TooFewContactSamples {
            samples,
            kept,
            required,
            ..
        }) => format!(
            "kept {kept} of its {samples} samples, {required} required (the rest were transient, \
             too weak or too oblique)"
        ),
        Err(e) => e.to_string(),
    }
}

/// The warning lines: contacts that could not be located, contacts still
/// pressing when the log ends, contacts that scatter more than the noise model.
fn warnings(outcomes: &[ContactOutcome]) -> Vec<String> {
    let mut out = Vec::new();
    for outcome in outcomes {
        let what = describe_contact(outcome);
        match &outcome.result {
            Err(_) => out.push(format!("{what} not located: {}", error_text(outcome))),
            Ok(estimate) => {
                if outcome.segment.open_ended {
                    out.push(format!(
                        "{what}: the log ends before lift-off; fitted on the samples recorded"
                    ));
                }
                if let Some(chi) = estimate.fit.reduced_chi_square
                    && chi > CHI_SQUARE_WARNING
                {
                    out.push(format!(
                        "{what}: the samples scatter more than the noise model predicts \
                             (reduced chi-square {}, about 1 expected), so its std is too small; \
                             raise --force-std/--moment-std, or check that the tip did not slide",
                        rounded(chi, 2)
                    ));
                }
            }
        }
    }
    out
}

/// A stream-level error in the terms of the log, with a hint for "no contact".
fn explain(
    error: AcquireError,
    file: &str,
    samples: &[WrenchSample],
    estimator: &CopEstimator,
) -> CliError {
    let AcquireError::NoContact { .. } = &error else {
        return CliError::acquire_in(file, error);
    };
    let normal = estimator.solver().plane().normal();
    let threshold = estimator.detection().contact_force();
    let pulling = samples
        .iter()
        .map(|s| ForceSense::OnTool.pressing_force(&s.wrench.force, &normal))
        .fold(f64::NEG_INFINITY, f64::max);
    let hint = if pulling >= threshold {
        format!(
            "; the force points out of the plate (up to {} N along the --plane normal): if the \
             sensor reports the force on the tool (the reaction), negate all four --plane numbers",
            rounded(pulling, 3)
        )
    } else {
        " (lower --threshold if the presses are lighter)".to_string()
    };
    CliError::Failed(format!("{file}: {error}{hint}"))
}

/// Three significant digits in fixed notation (`0.00123`, `1.50`, `0`).
fn significant(value: f64) -> String {
    if value == 0.0 || !value.is_finite() {
        return rounded(value, 0);
    }
    let magnitude = value.abs().log10().floor() as i32;
    let decimals = (2 - magnitude).clamp(0, 12) as usize;
    fixed(value, decimals)
}

fn readable(
    args: &CopArgs,
    file: &str,
    samples: &[WrenchSample],
    outcomes: &[ContactOutcome],
    frame: PointFrame,
    unit: Option<LengthUnit>,
) -> String {
    let n = outcomes.len();
    let located = outcomes.iter().filter(|o| o.result.is_ok()).count();
    let plural = if n == 1 { "" } else { "s" };
    let span = match (samples.first(), samples.last()) {
        (Some(first), Some(last)) => format!(", {} s to {} s", first.time, last.time),
        _ => String::new(),
    };
    let frame_text = match frame {
        PointFrame::Sensor => "the sensor frame".to_string(),
        PointFrame::World => format!(
            "world coordinates (--sensor-pose {})",
            args.sensor_pose.as_deref().unwrap_or_default()
        ),
        other => format!("the {other:?} frame"),
    };
    let normal = args.plane.normal();
    let mut out = format!(
        "{n} contact{plural} in {file} ({} samples{span}), {located} located; points in \
         {frame_text}, lengths in {}\n",
        samples.len(),
        unit_label(unit)
    );
    out.push_str(&format!(
        "plane n = ({}), d = {} (sensor frame); noise per sample: force {} N, moment {} N*mm; \
         contact at {} N\n\n",
        pose_values(&[normal.x, normal.y, normal.z], Some(6)),
        rounded(args.plane.offset(), 6),
        args.force_std,
        args.moment_std,
        args.threshold
    ));
    let mut table = Table::new(&[
        "contact", "start s", "end s", "samples", "kept", "force N", "x", "y", "z", "std x",
        "std y", "std z",
    ]);
    for outcome in outcomes {
        let s = &outcome.segment;
        let mut row = vec![
            s.index.to_string(),
            s.start_time.to_string(),
            if s.open_ended {
                format!("{}+", s.end_time)
            } else {
                s.end_time.to_string()
            },
            s.len().to_string(),
        ];
        match &outcome.result {
            Ok(estimate) => {
                let fit = &estimate.fit;
                let std = fit.std();
                row.push(fit.samples.to_string());
                row.push(fixed(fit.mean_normal_force, 2));
                row.extend([fit.point.x, fit.point.y, fit.point.z].map(|v| fixed(v, 4)));
                row.extend([std.x, std.y, std.z].map(significant));
            }
            Err(_) => {
                row.push("0".to_string());
                row.extend(std::iter::repeat_n("-".to_string(), 7));
            }
        }
        table.row(row);
    }
    out.push_str(&table.render("  "));
    out.push_str(
        "\n(force: mean pressing force of the samples kept; std: one standard deviation from \
         the per-sample noise model; end s with +: the log ends before lift-off)\n",
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_significant_digits() {
        assert_eq!(significant(0.001234), "0.00123");
        assert_eq!(significant(1.5), "1.50");
        assert_eq!(significant(123.4), "123");
        assert_eq!(significant(0.0), "0");
    }
}
