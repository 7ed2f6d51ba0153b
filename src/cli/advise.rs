//! `framereg advise`: where to put the registration points, and the predicted
//! error map of the chosen layout.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use serde::Serialize;

use framereg::core::{Isometry3, Point3, PointPair, UnitQuaternion, Vector3};
use framereg::sim::arm::SerialArm;
use framereg::sim::cell::tool_down_at;
use framereg::sim::ik::IkSolver;
use framereg::sim::robots::{iiwa14, locked_joints, seed_towards, ur10e};
use framereg::uncertainty::{
    ErrorMap, Grid, NoiseModel, Objective, RegionError, RegistrationCovariance, Search,
    choose_layout, heat_map_svg, paper_triangle, region_error,
};

use super::error::CliError;
use super::output::{check_files, print, to_json, write_atomically};
use super::report::{Table, fixed};
use super::targets::{Targets, read_targets};

pub const LONG_ABOUT: &str = "\
Choose where to put the k registration points so that the predicted error where \
the robot works is small.

C.csv lists the candidate locations (x,y,z and optionally name, in the world \
frame, e.g. reachable seats on the table), or --candidates \
grid:X0,Y0,Z0:X1,Y1,Z1:NX,NY,NZ builds a grid of NX x NY x NZ points over that \
box (a count of 1 takes the box's lower bound on that axis). --reachable ROBOT \
(ur10e or iiwa14, the digital twin's arms of framereg-sim) keeps only the \
candidates that arm reaches with its tool pointing straight down (its nominal \
inverse kinematics within the joint limits); the candidates are then in the \
robot's base frame, in mm, and none reachable is an error. R.csv the region where the robot will \
work (x,y,z, the same frame). With an isotropic FLE (the RMS 3-D error of one \
measured point), every layout of k candidates is scored by its predicted TRE over \
the region (Fitzpatrick, West & Maurer 1998): the RMS over the region's points \
(--objective mean) or the largest (--objective worst, the default). The search is \
exhaustive when that is affordable, and greedy plus exchange otherwise (a local \
optimum). The chosen layout is compared with the paper's naive ones: an \
isosceles right triangle with 150 mm or 300 mm legs, the right angle at the \
frame's origin, in its XY plane (lengths in the candidates' unit, taken as mm).

--map-csv FILE writes the chosen layout's predicted RMS error over a grid of the \
region's bounding box (x,y,z,rms); --map-svg FILE a heat map of its middle z \
slice.";

const AFTER_HELP: &str = "\
Examples:
  framereg advise --candidates seats.csv --region work.csv --k 3 --fle 0.5
  framereg advise --candidates seats.csv --region work.csv --k 4 --fle 0.5 --objective mean --map-svg map.svg --json
  framereg advise --candidates grid:300,-600,0:900,600,0:7,13,1 --reachable ur10e --region work.csv --k 3 --fle 0.5

JSON fields: objective, search (exhaustive or greedy-exchange), layouts_scored, \
chosen [{index, name, point}], chosen_error {mean, worst}, naive [{layout, mean, \
worst}]; with --reachable also reachable {robot, candidates, reachable}.";

/// What to minimise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ObjectiveArg {
    /// The largest predicted error at a region point.
    Worst,
    /// The RMS predicted error over the region.
    Mean,
}

/// The digital twin's arms whose reach can filter the candidates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RobotArg {
    /// Universal Robots UR10e (framereg-sim's published DH table).
    Ur10e,
    /// KUKA LBR iiwa 14 (joint 3 locked, as in framereg-sim).
    Iiwa14,
}

impl RobotArg {
    fn arm(self) -> SerialArm {
        match self {
            RobotArg::Ur10e => ur10e(),
            RobotArg::Iiwa14 => iiwa14(),
        }
    }

    fn name(self) -> &'static str {
        match self {
            RobotArg::Ur10e => "ur10e",
            RobotArg::Iiwa14 => "iiwa14",
        }
    }
}

/// Arguments of `framereg advise`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
pub struct AdviseArgs {
    /// Candidate locations: a file (x,y,z[,name]) or grid:X0,Y0,Z0:X1,Y1,Z1:NX,NY,NZ.
    #[arg(long, value_name = "C.csv|grid:...")]
    pub candidates: String,

    /// Keep only the candidates this arm reaches tool-down (base frame, mm).
    #[arg(long, value_enum, value_name = "ROBOT")]
    pub reachable: Option<RobotArg>,

    /// Where the robot will work (x,y,z[,name]).
    #[arg(long, value_name = "R.csv")]
    pub region: PathBuf,

    /// How many points to place (3 to 10).
    #[arg(long, value_name = "K", default_value_t = 3)]
    pub k: usize,

    /// The FLE: RMS 3-D error of one measured point.
    #[arg(long, value_name = "FLE")]
    pub fle: f64,

    /// What to minimise over the region.
    #[arg(long, value_enum, default_value_t = ObjectiveArg::Worst)]
    pub objective: ObjectiveArg,

    /// Write the chosen layout's error map over the region's bounding box as CSV.
    #[arg(long, value_name = "FILE")]
    pub map_csv: Option<PathBuf>,

    /// Write a heat map of the map's middle z slice as SVG.
    #[arg(long, value_name = "FILE")]
    pub map_svg: Option<PathBuf>,

    /// Print one JSON object instead of the readable report.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Serialize)]
struct ChosenJson<'a> {
    index: usize,
    name: Option<&'a str>,
    point: [f64; 3],
}

#[derive(Debug, Serialize)]
struct NaiveJson {
    layout: String,
    mean: f64,
    worst: f64,
}

#[derive(Debug, Serialize)]
struct ReachableJson {
    robot: &'static str,
    /// Candidates before the reach filter.
    candidates: usize,
    /// Those the arm reaches.
    reachable: usize,
}

#[derive(Debug, Serialize)]
struct AdviseJson<'a> {
    objective: &'static str,
    search: Search,
    layouts_scored: u64,
    chosen: Vec<ChosenJson<'a>>,
    chosen_error: RegionError,
    naive: Vec<NaiveJson>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reachable: Option<ReachableJson>,
}

/// Grid points per axis of the error map (x and y; z gets fewer).
const MAP_POINTS: usize = 40;

/// Runs `framereg advise`.
///
/// # Errors
/// Bad input files, a bad k or FLE (usage errors), all candidates on a line, an
/// unwritable map file.
pub fn run(args: &AdviseArgs) -> Result<(), CliError> {
    let grid = args.candidates.strip_prefix("grid:");
    let candidates_path = PathBuf::from(&args.candidates);
    if grid.is_none() {
        check_files(&[("CANDIDATES", &candidates_path)], None)?;
    }
    check_files(&[("REGION", &args.region)], None)?;
    if !(3..=10).contains(&args.k) {
        return Err(CliError::usage(format!(
            "--k {}: choose 3 to 10 points",
            args.k
        )));
    }
    if !(args.fle.is_finite() && args.fle > 0.0) {
        return Err(CliError::usage(format!(
            "--fle {} must be a positive number",
            args.fle
        )));
    }
    let candidates = match grid {
        Some(spec) => candidate_grid(spec)?,
        None => read_targets(&candidates_path)?,
    };
    let (candidates, reachable) = match args.reachable {
        Some(robot) => {
            let before = candidates.points.len();
            let kept = reachable_candidates(robot, candidates)?;
            let count = kept.points.len();
            (
                kept,
                Some(ReachableJson {
                    robot: robot.name(),
                    candidates: before,
                    reachable: count,
                }),
            )
        }
        None => (candidates, None),
    };
    if candidates.points.len() < args.k {
        return Err(CliError::Failed(format!(
            "{} candidates for --k {}: not enough to choose from",
            candidates.points.len(),
            args.k
        )));
    }
    let region = read_targets(&args.region)?;
    let objective = match args.objective {
        ObjectiveArg::Worst => Objective::Worst,
        ObjectiveArg::Mean => Objective::Mean,
    };
    let placement = choose_layout(
        &candidates.points,
        args.k,
        args.fle,
        &region.points,
        objective,
    )
    .map_err(|e| CliError::Failed(e.to_string()))?;
    let naive = [150.0, 300.0]
        .iter()
        .filter_map(|&leg| {
            region_error(&paper_triangle(leg), args.fle, &region.points).map(|error| NaiveJson {
                layout: format!("paper triangle, {leg} mm legs"),
                mean: error.mean,
                worst: error.worst,
            })
        })
        .collect();
    let chosen_points: Vec<Point3> = placement
        .chosen
        .iter()
        .map(|&i| candidates.points[i])
        .collect();
    if args.map_csv.is_some() || args.map_svg.is_some() {
        write_maps(args, &chosen_points, &region.points)?;
    }
    let report = AdviseJson {
        objective: match objective {
            Objective::Worst => "worst",
            Objective::Mean => "mean",
        },
        search: placement.search,
        layouts_scored: placement.layouts_scored,
        chosen: placement
            .chosen
            .iter()
            .map(|&i| ChosenJson {
                index: i,
                name: candidates.names.as_ref().map(|n| n[i].as_str()),
                point: candidates.points[i].coords.into(),
            })
            .collect(),
        chosen_error: placement.error,
        naive,
        reachable,
    };
    if args.json {
        return print(&to_json(&report)?);
    }
    let mut out = String::new();
    if let Some(reachable) = &report.reachable {
        out.push_str(&format!(
            "{} reaches {} of {} candidates tool-down\n",
            reachable.robot, reachable.reachable, reachable.candidates
        ));
    }
    out.push_str(&format!(
        "advice: {} of {} candidates for the {} predicted error over {} region points, FLE {}\n\
         ({} search, {} layouts scored)\n\nchosen points:\n",
        args.k,
        candidates.points.len(),
        report.objective,
        region.points.len(),
        args.fle,
        match placement.search {
            Search::Exhaustive => "exhaustive",
            Search::GreedyExchange => "greedy plus exchange",
        },
        placement.layouts_scored
    ));
    let mut table = Table::new(&["index", "name", "x", "y", "z"]);
    for chosen in &report.chosen {
        table.row(vec![
            chosen.index.to_string(),
            chosen.name.unwrap_or("").to_string(),
            fixed(chosen.point[0], 3),
            fixed(chosen.point[1], 3),
            fixed(chosen.point[2], 3),
        ]);
    }
    out.push_str(&table.render("  "));
    out.push_str("\npredicted error over the region:\n");
    let mut errors = Table::new(&["layout", "RMS", "worst"]);
    errors.row(vec![
        "chosen".to_string(),
        fixed(report.chosen_error.mean, 6),
        fixed(report.chosen_error.worst, 6),
    ]);
    for naive in &report.naive {
        errors.row(vec![
            naive.layout.clone(),
            fixed(naive.mean, 6),
            fixed(naive.worst, 6),
        ]);
    }
    out.push_str(&errors.render("  "));
    out.push_str(
        "\nThe prediction assumes random, independent errors of the given FLE; a robot's \
         error is mostly systematic, so verify the chosen layout with measured points.\n",
    );
    print(&out)
}

/// The chosen layout's error map over the region's bounding box.
fn write_maps(args: &AdviseArgs, chosen: &[Point3], region: &[Point3]) -> Result<(), CliError> {
    let pairs: Vec<PointPair> = chosen.iter().map(|p| PointPair::new(*p, *p)).collect();
    let noise = NoiseModel::from_fle(args.fle).map_err(|e| CliError::usage(e.to_string()))?;
    let covariance =
        RegistrationCovariance::first_order(&pairs, None, &Isometry3::identity(), &noise)
            .map_err(|e| CliError::Failed(e.to_string()))?;
    let (mut min, mut max) = (region[0], region[0]);
    for p in region {
        for a in 0..3 {
            min[a] = min[a].min(p[a]);
            max[a] = max[a].max(p[a]);
        }
    }
    let count = |a: usize, n: usize| if max[a] > min[a] { n } else { 1 };
    let grid = Grid::new(
        min,
        max,
        [count(0, MAP_POINTS), count(1, MAP_POINTS), count(2, 5)],
    )
    .map_err(|e| CliError::Failed(e.to_string()))?;
    let map = ErrorMap::predict(&covariance, &grid);
    if let Some(path) = &args.map_csv {
        write_atomically(path, map.to_csv().as_bytes())?;
    }
    if let Some(path) = &args.map_svg {
        let middle = grid.counts()[2] / 2;
        let svg = heat_map_svg(&map, middle, None).map_err(|e| CliError::Failed(e.to_string()))?;
        write_atomically(path, svg.as_bytes())?;
    }
    Ok(())
}

/// The candidates of `grid:X0,Y0,Z0:X1,Y1,Z1:NX,NY,NZ` (after the prefix): the
/// box's corners and the points per axis, named `gI_J_K` by their grid indices.
///
/// # Errors
/// A usage error naming the part that is not three finite numbers, a count
/// that is not 1 to 1000, a lower corner above the upper, or more than 10⁶
/// points.
fn candidate_grid(spec: &str) -> Result<Targets, CliError> {
    let bad = |why: String| CliError::usage(format!("--candidates grid:{spec}: {why}"));
    let parts: Vec<&str> = spec.split(':').collect();
    let [low, high, counts] = parts.as_slice() else {
        return Err(bad(format!(
            "expected X0,Y0,Z0:X1,Y1,Z1:NX,NY,NZ (three parts), got {}",
            parts.len()
        )));
    };
    let triple = |name: &str, text: &str| -> Result<[f64; 3], CliError> {
        let values: Vec<f64> = text
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| bad(format!("the {name} `{text}` is not three numbers")))?;
        match values.as_slice() {
            [x, y, z] if values.iter().all(|v| v.is_finite()) => Ok([*x, *y, *z]),
            _ => Err(bad(format!(
                "the {name} `{text}` is not three finite numbers"
            ))),
        }
    };
    let (low, high) = (triple("lower corner", low)?, triple("upper corner", high)?);
    let counts: Vec<usize> = counts
        .split(',')
        .map(|v| v.trim().parse::<usize>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad(format!("the counts `{counts}` are not three whole numbers")))?;
    let [nx, ny, nz] = counts.as_slice() else {
        return Err(bad(format!("the counts `{counts:?}` are not three")));
    };
    let counts = [*nx, *ny, *nz];
    if counts.iter().any(|&n| !(1..=1000).contains(&n)) {
        return Err(bad("each count must be 1 to 1000".to_string()));
    }
    if (0..3).any(|a| low[a] > high[a]) {
        return Err(bad("the lower corner lies above the upper one".to_string()));
    }
    if counts.iter().product::<usize>() > 1_000_000 {
        return Err(bad("more than 10^6 points".to_string()));
    }
    let coordinate = |axis: usize, i: usize| {
        if counts[axis] == 1 {
            low[axis]
        } else {
            low[axis] + (high[axis] - low[axis]) * i as f64 / (counts[axis] - 1) as f64
        }
    };
    let mut points = Vec::new();
    let mut names = Vec::new();
    for i in 0..counts[0] {
        for j in 0..counts[1] {
            for k in 0..counts[2] {
                points.push(Point3::new(
                    coordinate(0, i),
                    coordinate(1, j),
                    coordinate(2, k),
                ));
                names.push(format!("g{i}_{j}_{k}"));
            }
        }
    }
    Ok(Targets {
        points,
        names: Some(names),
    })
}

/// Whether `arm` reaches `point` (its base frame, mm) with the tool pointing
/// straight down, turned about the vertical as its seed configuration for the
/// point turns it (how framereg-sim's cells guide the tool into a seat): the
/// nominal damped-least-squares inverse kinematics converges within the joint
/// limits.
fn reaches(arm: &SerialArm, point: &Point3) -> bool {
    let seed = seed_towards(arm, point.x, point.y);
    let Ok(seed_pose) = arm.forward(&seed) else {
        return false;
    };
    let down = tool_down_at(point);
    let heading = seed_pose.rotation * Vector3::x();
    let yaw = heading.y.atan2(heading.x);
    let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * down.rotation;
    let pose = Isometry3::from_parts(down.translation, rotation);
    IkSolver::new()
        .solve(arm, &pose, &seed, &locked_joints(arm))
        .is_ok()
}

/// The candidates `robot` reaches tool-down (see [`reaches`]), in their order.
///
/// # Errors
/// [`CliError::Failed`] when it reaches none.
fn reachable_candidates(robot: RobotArg, candidates: Targets) -> Result<Targets, CliError> {
    let arm = robot.arm();
    let keep: Vec<bool> = candidates
        .points
        .iter()
        .map(|point| reaches(&arm, point))
        .collect();
    let count = keep.iter().filter(|&&k| k).count();
    if count == 0 {
        return Err(CliError::Failed(format!(
            "{} reaches none of the {} candidates with the tool pointing down (the \
             candidates are read in the robot's base frame, in mm)",
            robot.name(),
            candidates.points.len()
        )));
    }
    let names = candidates.names.map(|names| {
        names
            .into_iter()
            .zip(&keep)
            .filter_map(|(name, &k)| k.then_some(name))
            .collect()
    });
    let points = candidates
        .points
        .into_iter()
        .zip(&keep)
        .filter_map(|(point, &k)| k.then_some(point))
        .collect();
    Ok(Targets { points, names })
}
