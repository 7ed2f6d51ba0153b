//! `framereg advise`: where to put the registration points, and the predicted
//! error map of the chosen layout.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use serde::Serialize;

use framereg::core::{Isometry3, Point3, PointPair};
use framereg::uncertainty::{
    ErrorMap, Grid, NoiseModel, Objective, RegionError, RegistrationCovariance, Search,
    choose_layout, heat_map_svg, paper_triangle, region_error,
};

use super::error::CliError;
use super::output::{check_files, print, to_json, write_atomically};
use super::report::{Table, fixed};
use super::targets::read_targets;

pub const LONG_ABOUT: &str = "\
Choose where to put the k registration points so that the predicted error where \
the robot works is small.

C.csv lists the candidate locations (x,y,z and optionally name, in the world \
frame, e.g. reachable seats on the table); R.csv the region where the robot will \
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

JSON fields: objective, search (exhaustive or greedy-exchange), layouts_scored, \
chosen [{index, name, point}], chosen_error {mean, worst}, naive [{layout, mean, \
worst}].";

/// What to minimise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ObjectiveArg {
    /// The largest predicted error at a region point.
    Worst,
    /// The RMS predicted error over the region.
    Mean,
}

/// Arguments of `framereg advise`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
pub struct AdviseArgs {
    /// Candidate locations (x,y,z[,name]).
    #[arg(long, value_name = "C.csv")]
    pub candidates: PathBuf,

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
struct AdviseJson<'a> {
    objective: &'static str,
    search: Search,
    layouts_scored: u64,
    chosen: Vec<ChosenJson<'a>>,
    chosen_error: RegionError,
    naive: Vec<NaiveJson>,
}

/// Grid points per axis of the error map (x and y; z gets fewer).
const MAP_POINTS: usize = 40;

/// Runs `framereg advise`.
///
/// # Errors
/// Bad input files, a bad k or FLE (usage errors), all candidates on a line, an
/// unwritable map file.
pub fn run(args: &AdviseArgs) -> Result<(), CliError> {
    check_files(
        &[("CANDIDATES", &args.candidates), ("REGION", &args.region)],
        None,
    )?;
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
    let candidates = read_targets(&args.candidates)?;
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
    };
    if args.json {
        return print(&to_json(&report)?);
    }
    let mut out = format!(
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
    );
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
