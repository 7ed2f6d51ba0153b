//! `framereg userframe`: the teach-pendant three-point user frame as a pose.

use clap::Args;
use serde::Serialize;

use framereg::core::{Point3, RegistrationError};
use framereg::estimators::userframe::reference_from_user_frame;
use framereg::pose::{Pose, PoseConvention};

use super::args::{ConventionArg, UnitArgs, parse_point};
use super::error::CliError;
use super::output::{print, to_json};
use super::registration_file::RigidTransform;
use super::report::pose_values;

pub const LONG_ABOUT: &str = "\
The user frame a robot's teach pendant builds from three taught points (FANUC \
THREE POINT, ABB work object X1 X2 Y1, KUKA 3-point base, ...): origin at p1, +X \
from p1 toward p2, the XY plane through p3 with p3 on the +Y side, Z = X x Y.

It is printed as a pose (the frame in the coordinates the points were taught in, \
reference_from_user) in the chosen convention, default xyzrpy (x, y, z, roll, \
pitch, yaw in degrees). Note that the paper's intermediate frame O on the same \
points differs (its y axis is the triangle's normal); registrations do not depend \
on that choice.";

const AFTER_HELP: &str = "\
Examples:
  framereg userframe --p1 500,200,0 --p2 500,350,0 --p3 400,200,0
  framereg userframe --p1 \"0 0 0\" --p2 \"100 0 0\" --p3 \"0 100 0\" --convention kuka
  framereg userframe --p1 -10,0,5 --p2 90,0,5 --p3 -10,80,5 --json
  framereg userframe --p1 0,0,0 --p2 3,4,0 --p3 0,5,1 --decimals 3

JSON: {convention, pose (numbers in the convention), reference_from_user \
{rotation (3x3, row-major), translation}}.";

/// Arguments of `framereg userframe`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
pub struct UserframeArgs {
    /// The origin, x,y,z.
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, value_parser = parse_point)]
    pub p1: [f64; 3],

    /// A point on the +X axis, x,y,z.
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, value_parser = parse_point)]
    pub p2: [f64; 3],

    /// A point in the XY plane on the +Y side, x,y,z.
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, value_parser = parse_point)]
    pub p3: [f64; 3],

    /// How the pose is written.
    #[arg(long, value_enum, value_name = "NAME", default_value = "xyzrpy")]
    pub convention: ConventionArg,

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
struct UserframeJson {
    convention: PoseConvention,
    unit: Option<framereg::core::LengthUnit>,
    pose: Vec<f64>,
    reference_from_user: RigidTransform,
}

/// Runs `framereg userframe`.
///
/// # Errors
/// Coincident or collinear points.
pub fn run(args: &UserframeArgs) -> Result<(), CliError> {
    let [p1, p2, p3] = [args.p1, args.p2, args.p3].map(Point3::from);
    let frame = reference_from_user_frame(p1, p2, p3).map_err(|error| match error {
        RegistrationError::Degenerate { kind, ratio, .. } => CliError::Failed(format!(
            "--p1, --p2 and --p3 are {kind} (spread ratio {ratio:.3e}): a user frame needs \
             three points that span a triangle"
        )),
        RegistrationError::NonFinite { index, .. } => {
            CliError::usage(format!("--p{} is not finite", index + 1))
        }
        other => CliError::Failed(format!("cannot build the user frame: {other}")),
    })?;
    let convention = args.convention.convention();
    let pose = Pose::from_isometry(frame);
    if args.json {
        let json = UserframeJson {
            convention,
            unit: args.unit.unit(),
            pose: pose.to_values(convention),
            reference_from_user: RigidTransform::from_isometry(&frame),
        };
        print(&to_json(&json)?)
    } else {
        let values = pose.to_values(convention);
        print(&format!(
            "{}\n",
            pose_values(&values, args.decimals.map(usize::from))
        ))
    }
}
