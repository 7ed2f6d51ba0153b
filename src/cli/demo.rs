//! `framereg demo`: the built-in simulated work cell, registered with every
//! estimator, compared against the truth.

use clap::Args;
use serde::Serialize;

use framereg::demo::{DEFAULT_SEED, DemoDataSet, DemoRow, TimingBudget, compare};

use super::error::CliError;
use super::output::{print, to_json, warn};
use super::registration_file::RigidTransform;
use super::report::{Table, fixed};

pub const LONG_ABOUT: &str = "\
Register the built-in digital twin of the NIST paper's work cell with every \
estimator and compare them.

The cell is the `paper` scenario of framereg-sim (as `framereg simulate \
--scenario paper` writes it): the paper's robot R2, a 6-DoF arm whose base is \
rotated 45 degrees about the world Z axis, with true kinematics that differ from \
the nominal model its controller plans with, so the error of a registration \
grows away from its points as on a real robot. The robot is hand-guided into \
the paper's \"Short Hand\" (150 mm legs) and \"Long Hand\" (300 mm legs) seat \
triangles and reports where it is. It is then commanded to the paper's 32 \
evaluation sites, and a motion-capture system measures where the tool went.

Every estimator runs on two cases: the Short Hand seats alone (the paper's \
method), and both triangles (the three-point method uses only the first three \
pairs; least-squares methods use all six and gain from the wider spread). For \
each it prints the error of the estimated transform against the truth \
(translation mm, rotation degrees), the distance between the registered \
commands and the measured positions at the sites (mean, sample standard \
deviation, max, mm), and the median time per estimate.

The data set is generated in code from --seed (same seed, same data); only the \
times vary between runs.";

const AFTER_HELP: &str = "\
Examples:
  framereg demo
  framereg demo --seed 7
  framereg demo --json

JSON: {seed, world_from_robot {rotation, translation}, cases: [{name, description, \
n_pairs}], rows: [{case, method, n_pairs, skipped: null or \"needs at least N pairs\", score: \
{translation_error_mm, rotation_error_deg, verification_mm {mean, std, max}, rms_mm, \
seconds_per_call, timed_calls, warnings} or null, error: null or \"...\"}]}.";

/// Arguments of `framereg demo`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
pub struct DemoArgs {
    /// Seed of the simulated measurements.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_SEED)]
    pub seed: u64,

    /// Print the comparison as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Serialize)]
struct CaseJson {
    name: String,
    description: String,
    n_pairs: usize,
}

#[derive(Debug, Serialize)]
struct DemoJson {
    seed: u64,
    world_from_robot: RigidTransform,
    cases: Vec<CaseJson>,
    rows: Vec<DemoRow>,
}

/// Runs `framereg demo`.
///
/// # Errors
/// A seed for which the scenario cannot be generated, or a failure to write
/// standard output.
pub fn run(args: &DemoArgs) -> Result<(), CliError> {
    let data = DemoDataSet::generate(args.seed).map_err(|error| {
        CliError::Failed(format!(
            "cannot generate the paper scenario for seed {}: {error}",
            args.seed
        ))
    })?;
    let rows = compare(&data, TimingBudget::default());
    let cases = data.cases();
    if args.json {
        let json = DemoJson {
            seed: data.seed,
            world_from_robot: RigidTransform::from_isometry(&data.world_from_robot),
            cases: cases
                .iter()
                .map(|c| CaseJson {
                    name: c.name.clone(),
                    description: c.description.clone(),
                    n_pairs: c.pairs.len(),
                })
                .collect(),
            rows,
        };
        return print(&to_json(&json)?);
    }
    let truth = &data.world_from_robot;
    let [x, y, z] = [0, 1, 2].map(|k| truth.translation.vector[k]);
    let yaw = truth.rotation.euler_angles().2.to_degrees();
    let distances: Vec<f64> = data
        .verification
        .iter()
        .map(|pair| pair.target.coords.norm())
        .collect();
    let nearest = distances.iter().copied().fold(f64::INFINITY, f64::min);
    let farthest = distances.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut out = format!(
        "framereg demo (seed {}): the digital twin of the NIST paper's cell, robot {}\n\
         truth: world_from_robot = {yaw:.3} deg about Z (yaw), then ({x:.3}, {y:.3}, {z:.3}) mm\n\
         errors: the arm's own kinematics (link, joint-zero, compliance, encoder), seat \
         docking, motion capture\n\
         {} evaluation sites, {nearest:.0} to {farthest:.0} mm from the world origin, never \
         used to register\n\ncases:\n",
        data.seed,
        data.robot.to_uppercase(),
        data.verification.len(),
    );
    for case in &cases {
        out.push_str(&format!(
            "  {} ({} pairs): {}\n",
            case.name,
            case.pairs.len(),
            case.description
        ));
    }
    out.push('\n');
    let mut table = Table::new(&[
        "case",
        "method",
        "pairs",
        "trans err mm",
        "rot err deg",
        "verif mean mm",
        "verif std mm",
        "verif max mm",
        "time/call",
    ])
    .left(0)
    .left(1);
    let mut warnings = Vec::new();
    for row in &rows {
        let mut cells = vec![
            row.case.clone(),
            row.method.clone(),
            row.n_pairs.to_string(),
        ];
        match (&row.score, &row.error) {
            _ if row.skipped.is_some() => {
                cells.push(format!(
                    "n/a: {}",
                    row.skipped.as_deref().unwrap_or_default()
                ));
            }
            (Some(score), _) => {
                cells.extend([
                    fixed(score.translation_error_mm, 3),
                    fixed(score.rotation_error_deg, 4),
                    fixed(score.verification_mm.mean, 3),
                    fixed(score.verification_mm.std, 3),
                    fixed(score.verification_mm.max, 3),
                    duration(score.seconds_per_call),
                ]);
                warnings.extend(
                    score
                        .warnings
                        .iter()
                        .map(|w| format!("{} on {}: {w}", row.method, row.case)),
                );
            }
            (None, error) => {
                cells.push(format!(
                    "failed: {}",
                    error.as_deref().unwrap_or("unknown error")
                ));
            }
        }
        table.row(cells);
    }
    out.push_str(&table.render(""));
    out.push_str(
        "\ntrans/rot err: the estimated world_from_robot against the truth. verif: distance \
         between each mapped\nrobot report and its measured world position (sample std). \
         time/call: median wall-clock time of one\nestimate (debug builds are much slower).\n",
    );
    warn(&warnings);
    print(&out)
}

/// A short human duration: `850 ns`, `12.3 us`, `4.56 ms`, `1.20 s`.
fn duration(seconds: f64) -> String {
    if seconds < 1e-6 {
        format!("{:.0} ns", seconds * 1e9)
    } else if seconds < 1e-3 {
        format!("{:.1} us", seconds * 1e6)
    } else if seconds < 1.0 {
        format!("{:.2} ms", seconds * 1e3)
    } else {
        format!("{seconds:.2} s")
    }
}
