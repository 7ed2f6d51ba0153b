//! `framereg convert`: map a pose through a registration file.

use framereg_core::quote;
use std::path::{Path, PathBuf};

use clap::{ArgGroup, Args};
use serde::Serialize;

use framereg::core::{Isometry3, Mapping};
use framereg::pose::{Pose, PoseConvention, PoseError};
use framereg_fusion::FusionModel;
use framereg_fusion::region::fitted_region;

use super::args::{ConventionArg, UnitArgs};
use super::csv_input::display_name;
use super::error::{CliError, Location};
use super::json_input::read_json;
use super::output::{print, to_json, warn};
use super::registration_file::load;
use super::report::pose_values;

pub const LONG_ABOUT: &str = "\
Map a pose from the source frame into the target frame through a registration \
(the paper's Eq. 12, pose_N = H(N<-R) * pose_R), or from the target frame back \
into the source frame with --inverse (Eq. 13, pose_R = H(N<-R)^-1 * pose_N).

The registration is a registration file as `framereg register -o FILE` (or \
--json, or `framereg average`) writes it (schema framereg-registration, any \
version up to 1, or the files written before versions); only its \
target_from_source {rotation, translation} is required, and its scale is used \
when present (position s*R*p + t). A rotation must be orthonormal with \
determinant +1 to within 1e-6 (|R^T R - I|); one written with fewer digits is \
made orthonormal. The pose is read and printed in the same \
convention (default xyzrpy: x, y, z, roll, pitch, yaw in degrees). The output \
numbers are printed in the shortest form that reads back to the same value \
(never with an exponent, which pendants may not read; --decimals N rounds them), \
so the printing loses nothing: converting and converting back with --inverse \
gives the original pose to within the rounding of the arithmetic (about 1e-14 \
of its size, e.g. 100.00000000000001).

Instead of --registration, --model MODEL.json maps the pose through a fusion \
model: the local registrations `framereg local -o MODEL.json` writes (or any \
other model of framereg-fusion). Its position and orientation are those of the \
model's mapping at the pose's position; --inverse works when the model can be \
inverted (an error says so when it cannot).";

const AFTER_HELP: &str = "\
Examples:
  framereg convert --registration cell.json --pose \"100, 50, 20, 180, 0, 90\"
  framereg convert --registration cell.json --pose \"706, 256, 20, 180, 0, 135\" --inverse
  framereg convert --registration cell.json --convention abb --pose \"100,50,20,0,1,0,0\"
  framereg convert --registration cell.json --pose \"-10 20 30 0 0 0\" --json
  framereg convert --registration cell.json --pose 100,50,20,180,0,90 --decimals 3
  framereg convert --model cell-local.json --pose \"100, 50, 20, 180, 0, 90\"

Conventions: xyzrpy (x,y,z,roll,pitch,yaw deg), ur (x,y,z,rx,ry,rz rotation vector, \
rad), kuka (X,Y,Z,A,B,C deg), fanuc (X,Y,Z,W,P,R deg), abb (x,y,z,q1..q4 quaternion \
w first), matrix (16 numbers, row-major).

JSON: {convention, unit (--unit, else the registration file's; null when neither \
declares one), direction (\"source-to-target\" or \"target-to-source\"), input, \
pose}, input and pose as arrays of numbers. The pose's lengths are in the \
registration's unit; a --unit that contradicts the file's is an error.";

/// Arguments of `framereg convert`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
#[command(group(ArgGroup::new("mapping").required(true).args(["registration", "model"])))]
pub struct ConvertArgs {
    /// Registration JSON written by `framereg register` (`-` reads standard input).
    #[arg(long, value_name = "FILE")]
    pub registration: Option<PathBuf>,

    /// Fusion model JSON written by `framereg local -o` (`-` reads standard
    /// input).
    #[arg(long, value_name = "MODEL.json")]
    pub model: Option<PathBuf>,

    /// The pose: numbers separated by commas and/or spaces, in the convention.
    #[arg(long, value_name = "V1,V2,...", allow_hyphen_values = true)]
    pub pose: String,

    /// How the pose is written, in and out.
    #[arg(long, value_enum, value_name = "NAME", default_value = "xyzrpy")]
    pub convention: ConventionArg,

    /// Map from the target frame back into the source frame (Eq. 13).
    #[arg(long)]
    pub inverse: bool,

    /// Round the printed values to N decimals (default: the shortest text that
    /// reads back to exactly the same number; JSON is never rounded).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u8).range(0..=15))]
    pub decimals: Option<u8>,

    /// Print a JSON object instead of the pose line.
    #[arg(long)]
    pub json: bool,

    #[command(flatten)]
    pub unit: UnitArgs,
}

#[derive(Debug, Serialize)]
struct ConvertJson<'a> {
    convention: PoseConvention,
    unit: Option<String>,
    direction: &'a str,
    input: Vec<f64>,
    pose: Vec<f64>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    warnings: Vec<String>,
}

/// Runs `framereg convert`.
///
/// # Errors
/// An unreadable or invalid registration file, or a pose that does not parse in
/// the convention (a usage error).
pub fn run(args: &ConvertArgs) -> Result<(), CliError> {
    let convention = args.convention.convention();
    let pose = Pose::parse(convention, &args.pose).map_err(|e| {
        CliError::usage(format!(
            "--pose {:?}: {} ({convention}: {})",
            args.pose,
            describe_pose_error(&e, convention),
            convention.field_names().join(", ")
        ))
    })?;
    let direction = if args.inverse {
        "target-to-source"
    } else {
        "source-to-target"
    };
    let mut unit = args.unit.unit().map(|unit| unit.symbol().to_string());
    let mut warnings = Vec::new();
    let mapped = match (&args.registration, &args.model) {
        (Some(path), _) => {
            let registration = load(path)?;
            match (&registration.file.unit, &unit) {
                (Some(declared), Some(flag)) if declared != flag => {
                    return Err(CliError::usage(format!(
                        "--unit {flag} contradicts {}, whose unit is {declared:?}; the pose \
                         must be in the registration's unit",
                        display_name(path)
                    )));
                }
                (Some(declared), None) => unit = Some(declared.clone()),
                _ => {}
            }
            if args.inverse {
                registration.inverse_map_pose(pose.as_isometry())
            } else {
                registration.map_pose(pose.as_isometry())
            }
        }
        (None, Some(path)) => {
            let (mapped, outside) = map_through_model(path, pose.as_isometry(), args.inverse)?;
            warnings.extend(outside);
            mapped
        }
        (None, None) => {
            return Err(CliError::usage(
                "give --registration FILE or --model MODEL.json",
            ));
        }
    };
    let mapped = Pose::from_isometry(mapped);
    let values = mapped.to_values(convention);
    if let Some(index) = values.iter().position(|v| !v.is_finite()) {
        let mapping = match (&args.registration, &args.model) {
            (Some(path), _) => format!("the registration {}", display_name(path)),
            (_, Some(path)) => format!("the model {}", display_name(path)),
            _ => "the mapping".to_string(),
        };
        return Err(CliError::Failed(format!(
            "--pose {:?}: the converted pose is not finite ({} = {}): {mapping} applied to this \
             pose overflows the range of the numbers (about 1.8e308); check the pose's \
             values and the registration's scale and translation",
            args.pose,
            convention
                .field_names()
                .get(index)
                .copied()
                .unwrap_or("a value"),
            values[index]
        )));
    }
    if args.json {
        let json = ConvertJson {
            convention,
            unit,
            direction,
            input: pose.to_values(convention),
            pose: mapped.to_values(convention),
            warnings: warnings.clone(),
        };
        warn(&warnings);
        print(&to_json(&json)?)
    } else {
        warn(&warnings);
        print(&format!(
            "{}\n",
            pose_values(&values, args.decimals.map(usize::from))
        ))
    }
}

/// Maps `pose` through the fusion model in `path` (backwards with `inverse`),
/// with a warning when the pose lies outside the region the model was fitted
/// in ([`fitted_region`]).
fn map_through_model(
    path: &Path,
    pose: &Isometry3,
    inverse: bool,
) -> Result<(Isometry3, Option<String>), CliError> {
    let name = display_name(path);
    let model: FusionModel = read_json(path, "a fusion model file")?;
    model.check_rotations().map_err(|error| {
        CliError::input(
            Location::file(&name),
            format!("not a usable fusion model: {error}"),
        )
    })?;
    let mapped = if inverse {
        model.inverse_map_pose(pose).ok_or_else(|| {
            CliError::Failed(format!(
                "{name}: the {} model cannot map poses back from the target frame (it has no \
                 inverse there); --inverse is not available for it",
                model.kind()
            ))
        })?
    } else {
        model.map_pose(pose)
    };
    let in_source = if inverse { mapped } else { *pose };
    let point = framereg::core::Point3::from(in_source.translation.vector);
    let short = |value: f64| {
        if value == 0.0 || (1e-3..1e7).contains(&value.abs()) {
            format!("{value:.4}")
        } else {
            quote::number(value)
        }
    };
    let outside = fitted_region(&model)
        .filter(|region| !region.contains(&point))
        .map(|region| {
            format!(
                "the pose is {} outside the region {name} was fitted in (source frame, x {}..{}, \
                 y {}..{}, z {}..{}): the {} model extrapolates there; its error is unknown",
                short(region.distance_outside(&point)),
                short(region.min.x),
                short(region.max.x),
                short(region.min.y),
                short(region.max.y),
                short(region.min.z),
                short(region.max.z),
                model.kind()
            )
        });
    Ok((mapped, outside))
}

/// A pose error with the field named by its 1-based position and its name in the
/// convention (e.g. "value 3 (z)").
pub fn describe_pose_error(error: &PoseError, convention: PoseConvention) -> String {
    let field = |index: usize| match convention.field_names().get(index) {
        Some(name) => format!("value {} ({name})", index + 1),
        None => format!("value {}", index + 1),
    };
    match error {
        PoseError::NotANumber { field: index, text } if text.is_empty() => {
            format!("{} is empty", field(*index))
        }
        PoseError::NotANumber { field: index, text } => {
            format!("{} is not a number: {}", field(*index), quote::field(text))
        }
        PoseError::NonFinite {
            field: index,
            value,
        } => {
            format!(
                "{} is not finite ({})",
                field(*index),
                quote::number(*value)
            )
        }
        other => other.to_string(),
    }
}
