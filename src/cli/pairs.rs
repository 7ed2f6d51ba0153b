//! `framereg pairs`: point pairs from robot tool poses (in a vendor convention)
//! and the world points measured at the same stations, with an optional TCP
//! offset. Also the writer of point-pair CSV files that `associate` shares.

use std::path::{Path, PathBuf};

use clap::Args;
use serde::Serialize;

use framereg::core::{LengthUnit, Point3, PointPair, UnitMixUp, Vector3, unit_label};
use framereg::pose::PoseConvention;
use framereg_acquire::ParseErrorKind;
use framereg_acquire::csv_record::{RecordReader, Separator};
use framereg_acquire::tool_pose::{
    PairedBy, RobotPoses, ToolPairs, WorldPoints, pair_tool_points, parse_tcp_offset,
};

use super::args::{ConventionArg, UnitArgs};
use super::csv_input::{declared_unit_in_text, display_name, read_text};
use super::error::{CliError, Location};
use super::output::{check_files, print, to_json, write_atomically};
use super::pairs_output::named_pairs_csv;
use super::report::{Table, fixed, pose_values};
use super::unit::{extent_warning, resolve};
use super::warnings::report_warnings;

/// Up to this many pairs the readable report lists every pair.
pub const PAIR_TABLE_LIMIT: usize = 20;

/// Robot and world point sets whose spreads differ by more than this factor
/// get a units warning (a rigid motion keeps every distance).
pub const SPREAD_RATIO_WARNING: f64 = 1.5;

pub const LONG_ABOUT: &str = "\
Point pairs for `framereg register` from robot tool poses and world points \
measured at the same stations.

POSES.csv holds one pose a line in the convention given by --convention (6 \
numbers; 7 for abb; 16 for matrix): robot_from_flange, the flange (or whatever \
frame the controller reports) in the robot base frame. POINTS.csv holds one world \
point x,y,z a line (a laser tracker, a motion-capture marker, a probed seat ...). \
Both are comma-separated, with an optional header line, `#` comments and blank \
lines. A header that names every column (the convention's field names, e.g. \
x,y,z,rx,ry,rz for ur or X,Y,Z,A,B,C for kuka; x,y,z for points; any case, any \
order) selects the columns by name and may name an `id` column; a header that names \
none of them is a label and the columns are taken by position; a header that names \
some but not all (or one twice) is an error listing the expected columns. Without a \
header by name, a line with one field more than needed starts with its id.

Pairing: when both files have ids, poses and points are paired by id (in the \
poses file's order) and every id must appear in both files; otherwise they are \
paired line by line and the counts must agree.

The source point of each pair is the tool point in the robot frame, \
robot_from_flange * tcp = R * tcp + t, with --tcp given in flange coordinates \
(default 0,0,0: the flange origin). The destination is the world point. Nothing \
is scaled: both files and --tcp must use one length unit (a UR controller reports \
metres, a tracker usually millimetres); a warning says so when the two point sets \
differ in size by more than a factor 1.5.

Units: --unit (mm, m, um, in) or a `# unit: ...` line in either file declares the \
length unit of both files and --tcp; the two files must not declare different \
ones. PAIRS.csv then starts with the same `# unit:` line, which `framereg register` \
reads.

PAIRS.csv is written atomically with the header src_x,src_y,src_z,dst_x,dst_y,dst_z \
(after a `name` column with --names: the station ids) and every number in its shortest round-trip form, so `framereg register` reads back \
exactly the computed values. A readable summary (and the pairs, up to 20) goes to \
standard output, or one JSON object with --json; warnings go to standard error as \
`warning: ...` lines and into the JSON.";

const AFTER_HELP: &str = "\
Examples:
  framereg pairs --robot poses.csv --convention ur --world tracker.csv -o pairs.csv
  framereg pairs --robot poses.csv --convention kuka --world points.csv --tcp 0,0,120 -o pairs.csv
  framereg pairs --robot poses.csv --convention xyzrpy --world points.csv -o pairs.csv --json
  framereg register pairs.csv

A POSES.csv (xyzrpy: x, y, z mm; roll, pitch, yaw deg) and its POINTS.csv:
  id,x,y,z,roll,pitch,yaw            id,x,y,z
  A,0,0,100,180,0,0                  A,500,0,0
  B,150,0,100,180,0,0                B,650,0,0
  C,0,150,100,180,0,0                C,500,150,0
With --tcp 0,0,100 (a 100 mm tip along the flange z axis, pointing down) the \
source points are (0,0,0), (150,0,0) and (0,150,0).

Conventions: xyzrpy (x,y,z,roll,pitch,yaw deg), ur (x,y,z,rx,ry,rz rotation \
vector, rad), kuka (X,Y,Z,A,B,C deg), fanuc (X,Y,Z,W,P,R deg), abb (x,y,z,q1..q4 \
quaternion w first), matrix (16 numbers, row-major).

JSON fields: n_pairs, paired_by (\"id\" or \"order\"), convention, tcp, robot, \
world, output, pairs [{id, robot_line, world_line, source, target}], warnings.";

/// Arguments of `framereg pairs`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
pub struct PairsArgs {
    /// Robot tool poses, one a line, in --convention (`-` reads standard input).
    #[arg(long, value_name = "POSES.csv")]
    pub robot: PathBuf,

    /// How the poses are written.
    #[arg(long, value_enum, value_name = "NAME")]
    pub convention: ConventionArg,

    /// World points x,y,z, one a line (`-` reads standard input).
    #[arg(long, value_name = "POINTS.csv")]
    pub world: PathBuf,

    /// Tool centre point offset in flange coordinates, x,y,z (the poses' length
    /// unit) [default: 0,0,0].
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, value_parser = parse_tcp)]
    pub tcp: Option<Vector3>,

    /// The point-pair CSV file to write (atomically).
    #[arg(short, long, value_name = "PAIRS.csv")]
    pub output: PathBuf,

    /// Print one JSON object instead of the readable summary.
    #[arg(long)]
    pub json: bool,

    /// Write a `name` column: each pair's station id (`pose_1`, `pose_2`, ...
    /// when the files have no ids), which `register` shows in every message.
    #[arg(long)]
    pub names: bool,

    #[command(flatten)]
    pub unit: UnitArgs,
}

/// `--tcp x,y,z`, every number finite.
fn parse_tcp(text: &str) -> Result<Vector3, String> {
    parse_tcp_offset(text).map_err(|e| e.to_string())
}

#[derive(Debug, Serialize)]
struct PairJson<'a> {
    id: Option<&'a str>,
    robot_line: Option<usize>,
    world_line: Option<usize>,
    source: [f64; 3],
    target: [f64; 3],
}

#[derive(Debug, Serialize)]
struct PairsJson<'a> {
    n_pairs: usize,
    paired_by: PairedBy,
    convention: PoseConvention,
    tcp: [f64; 3],
    robot: &'a str,
    world: &'a str,
    output: String,
    pairs: Vec<PairJson<'a>>,
    warnings: &'a [String],
}

/// Runs `framereg pairs`.
///
/// # Errors
/// Malformed files (file, line and column), ids or counts that do not pair up,
/// an unwritable output file.
pub fn run(args: &PairsArgs) -> Result<(), CliError> {
    check_files(
        &[("--robot", &args.robot), ("--world", &args.world)],
        Some(&args.output),
    )?;
    let convention = args.convention.convention();
    let robot_name = display_name(&args.robot);
    let world_name = display_name(&args.world);
    let robot_text = read_text(&args.robot)?;
    let world_text = read_text(&args.world)?;
    let robot = RobotPoses::parse(convention, &robot_text).map_err(|e| {
        match header_hint(&robot_text, convention, &robot_name) {
            Some(hint) if matches!(e.kind, ParseErrorKind::HeaderMissingColumns { .. }) => {
                CliError::input(
                    Location::from_parse_error(&robot_name, &e),
                    format!("{}; {hint}", e.kind),
                )
            }
            _ => CliError::parse(&robot_name, &e),
        }
    })?;
    let world = WorldPoints::parse(&world_text).map_err(|e| CliError::parse(&world_name, &e))?;
    let tcp = args.tcp.unwrap_or_else(Vector3::zeros);
    let pairs = pair_tool_points(&robot, &world, &tcp)
        .map_err(|e| CliError::acquire_in(&format!("{robot_name} and {world_name}"), e))?;

    if let Some(bad) = pairs
        .pairs
        .iter()
        .find(|p| !(p.pair.source.iter().chain(p.pair.target.iter())).all(|c| c.is_finite()))
    {
        let (file, line) = match (bad.robot_line, bad.world_line) {
            (Some(line), _) if !bad.pair.source.iter().all(|c| c.is_finite()) => {
                (&robot_name, Some(line))
            }
            (_, Some(line)) => (&world_name, Some(line)),
            (line, None) => (&robot_name, line),
        };
        let location = match line {
            Some(line) => Location::line(file, line),
            None => Location::file(file),
        };
        return Err(CliError::input(
            location,
            format!(
                "the pair computed from this line is not finite (tool point {:?}, world point \
                 {:?}): its values overflow the range of the numbers (about 1.8e308) once \
                 combined with the pose and --tcp; no pair file was written",
                [bad.pair.source.x, bad.pair.source.y, bad.pair.source.z],
                [bad.pair.target.x, bad.pair.target.y, bad.pair.target.z],
            ),
        ));
    }

    let mut warnings = Vec::new();
    if let Some(warning) = spread_warning(&pairs.point_pairs(), &robot_name, &world_name) {
        warnings.push(warning);
    }

    let unit = poses_unit(args, &robot_name, &robot_text, &world_name, &world_text)?;
    warnings.extend(extent_warning(unit, &pairs.point_pairs()));
    let names: Option<Vec<String>> = args.names.then(|| {
        (0..pairs.pairs.len())
            .map(|k| {
                pairs.pairs[k]
                    .id
                    .clone()
                    .unwrap_or_else(|| format!("pose_{}", k + 1))
            })
            .collect()
    });
    let csv = named_pairs_csv(&pairs.point_pairs(), names.as_deref(), unit);
    write_atomically(&args.output, csv.as_bytes())?;
    if args.json {
        let json = PairsJson {
            n_pairs: pairs.pairs.len(),
            paired_by: pairs.paired_by,
            convention,
            tcp: [tcp.x, tcp.y, tcp.z],
            robot: &robot_name,
            world: &world_name,
            output: args.output.display().to_string(),
            pairs: pairs
                .pairs
                .iter()
                .map(|p| PairJson {
                    id: p.id.as_deref(),
                    robot_line: p.robot_line,
                    world_line: p.world_line,
                    source: p.pair.source.coords.into(),
                    target: p.pair.target.coords.into(),
                })
                .collect(),
            warnings: &warnings,
        };
        report_warnings(&warnings, None);
        print(&to_json(&json)?)
    } else {
        let mut text = readable(
            &pairs,
            convention,
            &robot_name,
            &world_name,
            &args.output,
            unit,
        );
        report_warnings(&warnings, Some(&mut text));
        print(&text)
    }
}

/// The unit of the poses and points: --unit, or the `# unit:` line of either
/// file; the two files must not declare different units.
fn poses_unit(
    args: &PairsArgs,
    robot_name: &str,
    robot_text: &str,
    world_name: &str,
    world_text: &str,
) -> Result<Option<LengthUnit>, CliError> {
    let robot = declared_unit_in_text(robot_name, robot_text)?;
    let world = declared_unit_in_text(world_name, world_text)?;
    if let (Some(r), Some(w)) = (robot, world)
        && r.unit != w.unit
    {
        return Err(CliError::input(
            Location::line(world_name, w.line),
            format!(
                "the world points are in {} but the robot poses ({robot_name}, line {}) in {}; \
                 a rigid registration needs one unit: convert one file",
                w.unit, r.line, r.unit
            ),
        ));
    }
    let flag = args.unit.unit();
    let from_robot = resolve(flag, robot, robot_name)?;
    let from_world = resolve(flag, world, world_name)?;
    Ok(from_robot.or(from_world))
}

/// A hint for the error on a poses file whose header names another
/// convention's columns exactly (reading them by position in --convention
/// would give wrong poses).
fn header_hint(text: &str, convention: PoseConvention, file: &str) -> Option<String> {
    let mut records = RecordReader::new(text.as_bytes(), Separator::Comma);
    let first = records.next_record().ok()??;
    let fields: Vec<String> = first
        .fields()
        .map(str::to_ascii_lowercase)
        .filter(|f| f != "id")
        .collect();
    if fields.iter().any(|f| f.parse::<f64>().is_ok()) {
        return None;
    }
    let names_of = |c: PoseConvention| -> Vec<String> {
        let mut names: Vec<String> = c
            .field_names()
            .iter()
            .map(|n| n.to_ascii_lowercase())
            .collect();
        names.sort();
        names
    };
    let mut header = fields.clone();
    header.sort();
    if header == names_of(convention) {
        return None;
    }
    // xyzrpy and fanuc are the same rotation, in the same order.
    let same = |a: PoseConvention, b: PoseConvention| {
        a == b
            || matches!(
                (a, b),
                (PoseConvention::Xyzrpy, PoseConvention::Fanuc)
                    | (PoseConvention::Fanuc, PoseConvention::Xyzrpy)
            )
    };
    let other = PoseConvention::ALL
        .into_iter()
        .find(|&c| !same(c, convention) && names_of(c) == header)?;
    Some(format!(
        "the header of {file} names the {other} columns ({}), but --convention is {convention} \
         ({}); pass --convention {other} if the poses are {other} poses",
        other.field_names().join(","),
        convention.field_names().join(",")
    ))
}

/// The RMS distance of points from their centroid.
fn spread(points: &[Point3]) -> f64 {
    let n = points.len() as f64;
    let centroid = points.iter().map(|p| p.coords).sum::<Vector3>() / n;
    (points
        .iter()
        .map(|p| (p.coords - centroid).norm_squared())
        .sum::<f64>()
        / n)
        .sqrt()
}

/// A warning when the robot and world points differ in size (a rigid motion
/// keeps every distance): most often a units mismatch.
fn spread_warning(pairs: &[PointPair], robot: &str, world: &str) -> Option<String> {
    if pairs.len() < 2 {
        return None;
    }
    let source: Vec<Point3> = pairs.iter().map(|p| p.source).collect();
    let target: Vec<Point3> = pairs.iter().map(|p| p.target).collect();
    let (s, t) = (spread(&source), spread(&target));
    if !(s > 0.0 && t > 0.0) {
        return None;
    }
    let ratio = t / s;
    if (1.0 / SPREAD_RATIO_WARNING..=SPREAD_RATIO_WARNING).contains(&ratio) {
        return None;
    }
    let units = UnitMixUp::explaining(ratio).map_or_else(String::new, |mix_up| {
        format!(
            " ({})",
            mix_up.describe("the robot tool points", "the world points")
        )
    });
    Some(format!(
        "the world points ({world}) spread {}x as far as the robot tool points ({robot}): RMS \
         distance from their centroid {} vs {}{units}; a rigid registration needs both in one \
         length unit and the right --tcp",
        fixed(ratio, 3),
        fixed(t, 6),
        fixed(s, 6)
    ))
}

fn readable(
    pairs: &ToolPairs,
    convention: PoseConvention,
    robot: &str,
    world: &str,
    output: &Path,
    unit: Option<LengthUnit>,
) -> String {
    let n = pairs.pairs.len();
    let by = match pairs.paired_by {
        PairedBy::Id => "by id",
        PairedBy::Order => "line by line",
        _ => "by another rule",
    };
    let plural = if n == 1 { "" } else { "s" };
    let tcp = pairs.tcp_offset;
    let mut out = format!(
        "{n} pair{plural} from robot poses {robot} ({convention}) and world points {world}, \
         paired {by}\nlengths in {}\nTCP offset (flange coordinates): {}\n",
        unit_label(unit),
        pose_values(&[tcp.x, tcp.y, tcp.z], None)
    );
    if n <= PAIR_TABLE_LIMIT {
        let mut table = Table::new(&[
            "pair",
            "id",
            "robot line",
            "world line",
            "src_x",
            "src_y",
            "src_z",
            "dst_x",
            "dst_y",
            "dst_z",
        ])
        .left(1);
        let line = |l: Option<usize>| l.map_or_else(|| "-".to_string(), |l| l.to_string());
        for (index, pair) in pairs.pairs.iter().enumerate() {
            let (s, t) = (pair.pair.source, pair.pair.target);
            let mut row = vec![
                index.to_string(),
                pair.id.clone().unwrap_or_else(|| "-".to_string()),
                line(pair.robot_line),
                line(pair.world_line),
            ];
            row.extend([s.x, s.y, s.z, t.x, t.y, t.z].iter().map(|v| fixed(*v, 4)));
            table.row(row);
        }
        out.push('\n');
        out.push_str(&table.render("  "));
        out.push('\n');
    }
    out.push_str(&format!("pairs written to {}\n", output.display()));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trips_every_bit() {
        let pair = PointPair::from_arrays([0.1 + 0.2, -0.0, 1e-300], [1e21, -2.5, 1.0 / 3.0]);
        let text = named_pairs_csv(&[pair], None, None);
        let line = text.lines().nth(1).unwrap();
        let values: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        let expected: [f64; 6] = [0.1 + 0.2, -0.0, 1e-300, 1e21, -2.5, 1.0 / 3.0];
        for (v, e) in values.iter().zip(expected) {
            assert_eq!(v.to_bits(), e.to_bits());
        }
        assert!(text.starts_with("src_x,src_y,src_z,dst_x,dst_y,dst_z\n"));
    }

    #[test]
    fn header_of_another_convention_gets_a_hint() {
        let ur = "id,x,y,z,rx,ry,rz\n1,0,0,0,0,0,0\n";
        let w = header_hint(ur, PoseConvention::Xyzrpy, "p.csv").unwrap();
        assert!(w.contains("names the ur columns"), "{w}");
        assert!(header_hint(ur, PoseConvention::Ur, "p.csv").is_none());
        let fanuc = "X,Y,Z,W,P,R\n0,0,0,0,0,0\n";
        assert!(header_hint(fanuc, PoseConvention::Xyzrpy, "p.csv").is_none());
        assert!(header_hint("0,0,0,0,0,0\n", PoseConvention::Kuka, "p.csv").is_none());
        assert!(header_hint("a,b,c,d,e,f\n0,0,0,0,0,0\n", PoseConvention::Kuka, "p").is_none());
    }

    #[test]
    fn spreads_that_differ_are_flagged() {
        let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [0.3, 0.0, 0.0], [0.0, 0.2, 0.0]]
            .iter()
            .map(|&s| {
                let t = [s[0] * 1000.0 + 5.0, s[1] * 1000.0, s[2] * 1000.0];
                PointPair::from_arrays(s, t)
            })
            .collect();
        let w = spread_warning(&pairs, "r", "w").unwrap();
        assert!(w.contains("1000.000x") && w.contains("millimetres"), "{w}");
        assert!(
            w.contains("the robot tool points in metres, the world points in millimetres?"),
            "{w}"
        );
        let same: Vec<PointPair> = pairs
            .iter()
            .map(|p| PointPair::new(p.target, p.target))
            .collect();
        assert!(spread_warning(&same, "r", "w").is_none());
    }
}
