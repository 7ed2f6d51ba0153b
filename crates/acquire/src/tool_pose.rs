//! Point pairs from robot tool poses written in a vendor convention (read off a
//! teach pendant or a controller log) and world points measured at the same
//! stations, with an optional tool-centre-point offset.
//!
//! ## The point in the robot frame
//! A pose is `robot_from_flange` (the flange, or whatever frame the controller
//! reports, in the robot base frame). The measured point, a reflector or a tip
//! mounted off the flange at `tcp_offset` (flange coordinates), is
//!
//! ```text
//! point_in_robot = robot_from_flange * tcp_offset = R · tcp_offset + t
//! ```
//!
//! With `tcp_offset = 0` it is the flange origin `t` itself.
//!
//! ## Files
//! `POSES.csv`: one pose a line in the named
//! [`PoseConvention`] (6 numbers, 7 for `abb`, 16 for `matrix`), comma
//! separated, with an optional header, `#` comments and an optional leading id
//! column. `POINTS.csv`: `x,y,z` a line, the same rules. A header that names
//! every column (the convention's field names, e.g. `x,y,z,rx,ry,rz` or
//! `X,Y,Z,A,B,C`; `x,y,z` for points; any case, any order) selects them by name
//! and may name an `id` column; a header that names some of them but not all
//! is an error listing them; without a header by name, a line with one field
//! more than needed starts with its id.
//!
//! ## Pairing
//! When both files have ids, poses and points are paired by id (in the order
//! of the poses file) and every id must appear in both; otherwise they are
//! paired line by line and the counts must agree. Ids must be unique within a
//! file.
//!
//! ## Units
//! Nothing is scaled silently. A UR controller reports metres (and its rotation
//! vector in radians); a laser tracker usually millimetres. Bring both to one
//! unit with [`RobotPoses::scale_lengths`] or [`WorldPoints::scale_lengths`];
//! the TCP offset is in the robot poses' unit (after any scaling).

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use framereg_core::pose::{Pose, PoseConvention, PoseError};
use framereg_core::{Isometry3, Point3, PointPair, Vector3};

use crate::error::{AcquireError, ParseError, ParseErrorKind};
use crate::table::{self, Record, Separator, Spec, parse_number};
use crate::trajectory::pose_error;

/// The point a tool centre point offset (flange coordinates) is at:
/// `robot_from_flange * tcp_offset`.
///
/// ```
/// use framereg_acquire::tool_pose::point_in_robot;
/// use framereg_core::pose::{Pose, PoseConvention};
/// use framereg_core::{Isometry3, Vector3};
///
/// // The paper's seat pose: tool pointing down, so a tip 100 mm along the
/// // flange's z axis is 100 mm *below* the flange.
/// let flange = Pose::parse(PoseConvention::Xyzrpy, "575, -525, 110, 180, 0, 0")?;
/// let tip = point_in_robot(flange.as_ref(), &Vector3::new(0.0, 0.0, 100.0));
/// assert!((tip - framereg_core::Point3::new(575.0, -525.0, 10.0)).norm() < 1e-12);
/// # Ok::<(), framereg_core::pose::PoseError>(())
/// ```
pub fn point_in_robot(robot_from_flange: &Isometry3, tcp_offset: &Vector3) -> Point3 {
    robot_from_flange * Point3::from(*tcp_offset)
}

/// Parses a TCP offset `x,y,z` (the command line's `--tcp` value; commas or
/// whitespace between the numbers).
///
/// # Errors
///
/// A [`ParseError`] with the 1-based column of the bad number (no line).
///
/// ```
/// use framereg_acquire::tool_pose::parse_tcp_offset;
/// assert_eq!(parse_tcp_offset("0, 0, 120.5")?.z, 120.5);
/// assert_eq!(parse_tcp_offset("0,0").unwrap_err().column, Some(3));
/// # Ok::<(), framereg_acquire::ParseError>(())
/// ```
pub fn parse_tcp_offset(text: &str) -> Result<Vector3, ParseError> {
    const NAMES: [&str; 3] = ["x", "y", "z"];
    let fields: Vec<&str> = text
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|f| !f.is_empty())
        .collect();
    if fields.len() != 3 {
        let column = fields.len().min(3) + 1;
        return Err(ParseError::at_column(
            column,
            NAMES.get(column - 1).copied().unwrap_or(""),
            ParseErrorKind::WrongFieldCount {
                expected: 3,
                id_allowed: false,
                got: fields.len(),
            },
        ));
    }
    let mut v = Vector3::zeros();
    for (i, field) in fields.iter().enumerate() {
        v[i] = parse_number(field).map_err(|kind| ParseError::at_column(i + 1, NAMES[i], kind))?;
    }
    Ok(v)
}

/// One line of a poses or points file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Entry<T> {
    /// 1-based line in the file (`None` for entries not read from a file).
    pub line: Option<usize>,
    /// The id, when the file has an id column.
    pub id: Option<String>,
    /// The pose or point.
    pub value: T,
}

/// Robot tool poses `robot_from_flange`, read in one convention.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotPoses {
    /// The convention the poses were written in.
    pub convention: PoseConvention,
    /// The poses, in file order.
    pub entries: Vec<Entry<Isometry3>>,
}

impl RobotPoses {
    /// Reads a poses file's text in `convention` (module docs).
    ///
    /// # Errors
    ///
    /// A [`ParseError`] with the line and column: a wrong field count, a field
    /// that is not a finite number, values that are not a valid pose
    /// ([`ParseErrorKind::Pose`]), a repeated id, or no data.
    ///
    /// ```
    /// use framereg_acquire::tool_pose::RobotPoses;
    /// use framereg_core::pose::PoseConvention;
    /// let text = "id,x,y,z,rx,ry,rz\n1,-0.77187,-0.25427,0.27186,-0.17898,0.27310,-0.21716\n";
    /// let poses = RobotPoses::parse(PoseConvention::Ur, text)?;
    /// assert_eq!(poses.entries[0].id.as_deref(), Some("1"));
    /// assert_eq!(poses.entries[0].value.translation.vector.x, -0.77187);
    /// # Ok::<(), framereg_acquire::ParseError>(())
    /// ```
    pub fn parse(convention: PoseConvention, text: &str) -> Result<Self, ParseError> {
        let names = convention.field_names();
        let records = read_entries(text, names, header_aliases(convention))?;
        let mut entries = Vec::with_capacity(records.len());
        for record in records {
            let pose = Pose::from_values(convention, &record.values).map_err(|error| {
                // A quaternion's norm is the fault of its four values; point at the first.
                if matches!(error, PoseError::NotNormalised { .. })
                    && convention == PoseConvention::Abb
                {
                    ParseError::at_field(
                        record.line,
                        record.columns[3],
                        names[3],
                        ParseErrorKind::Pose { error },
                    )
                } else {
                    pose_error(record.line, &error, &record.columns, names)
                }
            })?;
            entries.push(Entry {
                line: Some(record.line),
                id: record.id,
                value: Isometry3::from(pose),
            });
        }
        Ok(Self {
            convention,
            entries,
        })
    }

    /// Poses built in code (no lines, no ids), written in `convention` only
    /// for the record.
    ///
    /// ```
    /// use framereg_acquire::tool_pose::RobotPoses;
    /// use framereg_core::pose::PoseConvention;
    /// use framereg_core::Isometry3;
    /// let poses = RobotPoses::from_poses(PoseConvention::Matrix, vec![Isometry3::identity()]);
    /// assert_eq!(poses.entries.len(), 1);
    /// ```
    pub fn from_poses(convention: PoseConvention, poses: Vec<Isometry3>) -> Self {
        Self {
            convention,
            entries: poses
                .into_iter()
                .map(|value| Entry {
                    line: None,
                    id: None,
                    value,
                })
                .collect(),
        }
    }

    /// The same poses with every translation multiplied by `factor` (`1000.0`
    /// turns metres into millimetres); rotations are unchanged.
    ///
    /// ```
    /// use framereg_acquire::tool_pose::RobotPoses;
    /// use framereg_core::pose::PoseConvention;
    /// let poses = RobotPoses::parse(PoseConvention::Ur, "0.5,0,0,0,0,0\n")?.scale_lengths(1000.0);
    /// assert_eq!(poses.entries[0].value.translation.vector.x, 500.0);
    /// # Ok::<(), framereg_acquire::ParseError>(())
    /// ```
    #[must_use]
    pub fn scale_lengths(mut self, factor: f64) -> Self {
        for entry in &mut self.entries {
            entry.value.translation.vector *= factor;
        }
        self
    }
}

/// World points, one a line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldPoints {
    /// The points, in file order.
    pub entries: Vec<Entry<Point3>>,
}

impl WorldPoints {
    /// Reads a points file's text, `x,y,z` a line (module docs).
    ///
    /// # Errors
    ///
    /// A [`ParseError`] with the line and column.
    ///
    /// ```
    /// use framereg_acquire::tool_pose::WorldPoints;
    /// let points = WorldPoints::parse("1,  1975.568420,  -310.198889,  -257.870805\n")?;
    /// assert_eq!(points.entries[0].id.as_deref(), Some("1"));
    /// assert_eq!(points.entries[0].value.x, 1975.56842);
    /// # Ok::<(), framereg_acquire::ParseError>(())
    /// ```
    pub fn parse(text: &str) -> Result<Self, ParseError> {
        let records = read_entries(text, &["x", "y", "z"], &[])?;
        Ok(Self {
            entries: records
                .into_iter()
                .map(|r| Entry {
                    line: Some(r.line),
                    id: r.id,
                    value: Point3::new(r.values[0], r.values[1], r.values[2]),
                })
                .collect(),
        })
    }

    /// Points built in code (no lines, no ids).
    ///
    /// ```
    /// use framereg_acquire::tool_pose::WorldPoints;
    /// use framereg_core::Point3;
    /// let points = WorldPoints::from_points(vec![Point3::origin()]);
    /// assert_eq!(points.entries.len(), 1);
    /// ```
    pub fn from_points(points: Vec<Point3>) -> Self {
        Self {
            entries: points
                .into_iter()
                .map(|value| Entry {
                    line: None,
                    id: None,
                    value,
                })
                .collect(),
        }
    }

    /// The same points with every coordinate multiplied by `factor` (`0.001`
    /// turns millimetres into metres).
    #[must_use]
    pub fn scale_lengths(mut self, factor: f64) -> Self {
        for entry in &mut self.entries {
            entry.value.coords *= factor;
        }
        self
    }
}

/// How poses and points were paired.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PairedBy {
    /// By the id column of both files.
    Id,
    /// Line by line.
    Order,
}

/// One pair and where it came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ToolPair {
    /// source = `robot_from_flange * tcp_offset`, target = the world point.
    pub pair: PointPair,
    /// The id (from the poses file, else the points file), if any.
    pub id: Option<String>,
    /// The pose's line in its file.
    pub robot_line: Option<usize>,
    /// The point's line in its file.
    pub world_line: Option<usize>,
}

/// Pairs of tool points and world points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ToolPairs {
    /// How they were paired.
    pub paired_by: PairedBy,
    /// The TCP offset used (flange coordinates).
    pub tcp_offset: Vector3,
    /// The pairs, in the poses file's order.
    pub pairs: Vec<ToolPair>,
}

impl ToolPairs {
    /// The bare point pairs, for an estimator.
    pub fn point_pairs(&self) -> Vec<PointPair> {
        self.pairs.iter().map(|p| p.pair).collect()
    }
}

/// Pairs robot tool points with world points (module docs).
///
/// # Errors
///
/// [`AcquireError::InvalidParameter`] for a non-finite TCP offset;
/// [`AcquireError::Unpaired`] naming the ids missing on either side, or giving
/// both counts when pairing line by line.
///
/// ```
/// use framereg_acquire::tool_pose::{pair_tool_points, PairedBy, RobotPoses, WorldPoints};
/// use framereg_core::pose::PoseConvention;
/// use framereg_core::Vector3;
///
/// let robot = RobotPoses::parse(PoseConvention::Xyzrpy, "id,x,y,z,roll,pitch,yaw\n\
///     A,0,0,100,180,0,0\nB,150,0,100,180,0,0\nC,0,150,100,180,0,0\n")?;
/// let world = WorldPoints::parse("C,500,150,0\nA,500,0,0\nB,650,0,0\n")?;
/// let tcp = Vector3::new(0.0, 0.0, 100.0); // a 100 mm tip along the flange z axis
/// let pairs = pair_tool_points(&robot, &world, &tcp)?;
/// assert_eq!(pairs.paired_by, PairedBy::Id);
/// assert_eq!(pairs.pairs[2].id.as_deref(), Some("C"));
/// let tip = pairs.pairs[2].pair.source;
/// assert!((tip - framereg_core::Point3::new(0.0, 150.0, 0.0)).norm() < 1e-12);
/// assert_eq!(pairs.pairs[2].pair.target.x, 500.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn pair_tool_points(
    robot: &RobotPoses,
    world: &WorldPoints,
    tcp_offset: &Vector3,
) -> Result<ToolPairs, AcquireError> {
    if !tcp_offset.iter().all(|c| c.is_finite()) {
        return Err(AcquireError::invalid_parameter(
            "tcp_offset",
            "must be finite",
        ));
    }
    let robot_ids = robot.entries.iter().all(|e| e.id.is_some());
    let world_ids = world.entries.iter().all(|e| e.id.is_some());
    let make = |pose: &Entry<Isometry3>, point: &Entry<Point3>| ToolPair {
        pair: PointPair::new(point_in_robot(&pose.value, tcp_offset), point.value),
        id: pose.id.clone().or_else(|| point.id.clone()),
        robot_line: pose.line,
        world_line: point.line,
    };
    if robot_ids && world_ids && !robot.entries.is_empty() && !world.entries.is_empty() {
        let by_id: HashMap<&str, &Entry<Point3>> = world
            .entries
            .iter()
            .filter_map(|e| e.id.as_deref().map(|id| (id, e)))
            .collect();
        let missing_world: Vec<&str> = robot
            .entries
            .iter()
            .filter_map(|e| e.id.as_deref())
            .filter(|id| !by_id.contains_key(id))
            .collect();
        let robot_set: std::collections::HashSet<&str> = robot
            .entries
            .iter()
            .filter_map(|e| e.id.as_deref())
            .collect();
        let missing_robot: Vec<&str> = world
            .entries
            .iter()
            .filter_map(|e| e.id.as_deref())
            .filter(|id| !robot_set.contains(id))
            .collect();
        if !missing_world.is_empty() || !missing_robot.is_empty() {
            let mut parts = Vec::new();
            if !missing_world.is_empty() {
                parts.push(format!(
                    "robot poses with no world point: ids {}",
                    missing_world.join(", ")
                ));
            }
            if !missing_robot.is_empty() {
                parts.push(format!(
                    "world points with no robot pose: ids {}",
                    missing_robot.join(", ")
                ));
            }
            return Err(AcquireError::Unpaired {
                what: parts.join("; "),
            });
        }
        let pairs = robot
            .entries
            .iter()
            .filter_map(|pose| {
                pose.id
                    .as_deref()
                    .and_then(|id| by_id.get(id))
                    .map(|point| make(pose, point))
            })
            .collect();
        return Ok(ToolPairs {
            paired_by: PairedBy::Id,
            tcp_offset: *tcp_offset,
            pairs,
        });
    }
    if robot.entries.len() != world.entries.len() {
        return Err(AcquireError::Unpaired {
            what: format!(
                "{} robot poses but {} world points (without ids in both files they are paired line by line)",
                robot.entries.len(),
                world.entries.len()
            ),
        });
    }
    let pairs = robot
        .entries
        .iter()
        .zip(&world.entries)
        .map(|(pose, point)| make(pose, point))
        .collect();
    Ok(ToolPairs {
        paired_by: PairedBy::Order,
        tcp_offset: *tcp_offset,
        pairs,
    })
}

/// The other conventions whose header names the same values in the same order:
/// FANUC's `X,Y,Z,W,P,R` are xyzrpy's `x,y,z,roll,pitch,yaw` (both fixed X-Y-Z,
/// `R = Rz(yaw) Ry(pitch) Rx(roll)`), so either header reads either convention.
fn header_aliases(convention: PoseConvention) -> &'static [&'static [&'static str]] {
    const FANUC: &[&str] = &["X", "Y", "Z", "W", "P", "R"];
    const XYZRPY: &[&str] = &["x", "y", "z", "roll", "pitch", "yaw"];
    match convention {
        PoseConvention::Xyzrpy => &[FANUC],
        PoseConvention::Fanuc => &[XYZRPY],
        _ => &[],
    }
}

/// Reads a CSV of `names` with optional header and ids, and checks that ids
/// are unique.
fn read_entries(
    text: &str,
    names: &[&str],
    aliases: &[&[&str]],
) -> Result<Vec<Record>, ParseError> {
    let spec = Spec {
        names,
        aliases,
        allow_id: true,
        allow_header: true,
        separator: Separator::Comma,
    };
    let records = table::read(text, &spec)?;
    let mut seen: HashMap<&str, usize> = HashMap::new();
    for record in &records {
        if let Some(id) = record.id.as_deref() {
            if let Some(&first_line) = seen.get(id) {
                return Err(ParseError::at_field(
                    record.line,
                    1,
                    "id",
                    ParseErrorKind::DuplicateId {
                        id: id.to_string(),
                        first_line,
                    },
                ));
            }
            seen.insert(id, record.line);
        }
    }
    Ok(records)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_convention_reads() {
        let rows = [
            (PoseConvention::Xyzrpy, "1,2,3,180,0,0"),
            (PoseConvention::Ur, "1,2,3,3.141592653589793,0,0"),
            (PoseConvention::Kuka, "1,2,3,0,0,180"),
            (PoseConvention::Fanuc, "1,2,3,180,0,0"),
            (PoseConvention::Abb, "1,2,3,0,1,0,0"),
            (PoseConvention::Matrix, "1,0,0,1,0,-1,0,2,0,0,-1,3,0,0,0,1"),
        ];
        let tcp = Vector3::new(0.0, 0.0, 10.0);
        for (convention, row) in rows {
            let poses = RobotPoses::parse(convention, row).unwrap();
            let p = point_in_robot(&poses.entries[0].value, &tcp);
            // All six are the same pose: a half turn about x at (1, 2, 3).
            assert!(
                (p - Point3::new(1.0, 2.0, -7.0)).norm() < 1e-12,
                "{convention}: {p}"
            );
        }
    }

    #[test]
    fn malformed_pose_files() {
        let err = RobotPoses::parse(PoseConvention::Ur, "1,2,3,0,0\n").unwrap_err();
        assert_eq!((err.line, err.column), (Some(1), Some(6)));
        let err = RobotPoses::parse(
            PoseConvention::Kuka,
            "X,Y,Z,A,B,C\n1,2,3,0,0,0\n1,2,3,0,zero,0\n",
        )
        .unwrap_err();
        assert_eq!((err.line, err.column), (Some(3), Some(5)));
        assert_eq!(err.column_name.as_deref(), Some("B"));
        let err = RobotPoses::parse(PoseConvention::Abb, "p1,1,2,3,0.9,0,0,0\n").unwrap_err();
        assert_eq!((err.line, err.column), (Some(1), Some(5)));
        assert!(matches!(
            err.kind,
            ParseErrorKind::Pose {
                error: PoseError::NotNormalised { .. }
            }
        ));
        let err = RobotPoses::parse(PoseConvention::Matrix, "1,0,0,1,0,1,0,2,0,0,1,3,0,0,1,1\n")
            .unwrap_err();
        assert!(matches!(
            err.kind,
            ParseErrorKind::Pose {
                error: PoseError::BadLastRow { .. }
            }
        ));
        assert_eq!(err.line, Some(1));
        let err = RobotPoses::parse(
            PoseConvention::Ur,
            "a,1,2,3,0,0,0\nb,1,2,3,0,0,0\na,1,2,3,0,0,0\n",
        )
        .unwrap_err();
        assert_eq!((err.line, err.column), (Some(3), Some(1)));
        assert!(matches!(
            err.kind,
            ParseErrorKind::DuplicateId { first_line: 1, .. }
        ));
        let err = WorldPoints::parse("x,y,z\n1,2,3\n4,5\n").unwrap_err();
        assert_eq!((err.line, err.column), (Some(3), Some(3)));
    }

    #[test]
    fn pairing_by_order_and_mismatches() {
        let robot =
            RobotPoses::parse(PoseConvention::Xyzrpy, "0,0,0,0,0,0\n1,0,0,0,0,0\n").unwrap();
        let world = WorldPoints::parse("10,0,0\n11,0,0\n").unwrap();
        let pairs = pair_tool_points(&robot, &world, &Vector3::zeros()).unwrap();
        assert_eq!(pairs.paired_by, PairedBy::Order);
        assert_eq!(pairs.pairs[1].pair.source.x, 1.0);
        assert_eq!(
            (pairs.pairs[1].robot_line, pairs.pairs[1].world_line),
            (Some(2), Some(2))
        );
        let short = WorldPoints::parse("10,0,0\n").unwrap();
        assert!(matches!(
            pair_tool_points(&robot, &short, &Vector3::zeros()),
            Err(AcquireError::Unpaired { .. })
        ));
        assert!(pair_tool_points(&robot, &world, &Vector3::new(f64::NAN, 0.0, 0.0)).is_err());
    }

    #[test]
    fn pairing_by_id_names_the_missing() {
        let robot =
            RobotPoses::parse(PoseConvention::Xyzrpy, "a,0,0,0,0,0,0\nb,1,0,0,0,0,0\n").unwrap();
        let world = WorldPoints::parse("b,10,0,0\nc,11,0,0\n").unwrap();
        let err = pair_tool_points(&robot, &world, &Vector3::zeros()).unwrap_err();
        assert_eq!(
            err.to_string(),
            "robot poses with no world point: ids a; world points with no robot pose: ids c"
        );
    }

    #[test]
    fn tcp_parse_errors() {
        let err = parse_tcp_offset("1,2,x").unwrap_err();
        assert_eq!((err.line, err.column), (None, Some(3)));
        assert!(parse_tcp_offset("1 2 3").is_ok());
        assert!(parse_tcp_offset("1,2,3,4").is_err());
    }
}
