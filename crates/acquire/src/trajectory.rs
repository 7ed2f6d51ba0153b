//! [`Trajectory`]: a stream of poses read from TUM or KITTI files.
//!
//! ## TUM (`timestamp tx ty tz qx qy qz qw`)
//! One pose a line: the time in seconds, the position, and the orientation as a
//! quaternion **scalar last**; fields separated by spaces or tabs; lines whose
//! first non-blank character is `#` are comments. The pose is
//! `frame_from_body` (the body's position and orientation in the trajectory's
//! frame). Quaternions are normalised on read: files often round them to four
//! decimals, so their norm is off by up to about `1e-4`; a norm further than
//! [`QUATERNION_NORM_TOLERANCE`] from 1 is an error (a wrong column order or a
//! corrupt line). Timestamps must not decrease (equal timestamps are allowed;
//! the association copes with them).
//!
//! ## KITTI (12 numbers a line)
//! The top three rows of the 4×4 pose matrix, row by row:
//! `r00 r01 r02 tx r10 r11 r12 ty r20 r21 r22 tz`. There are no timestamps;
//! line `i` of one file matches line `i` of the other. The rotation block must
//! be orthonormal within `framereg_core`'s
//! [`MATRIX_ORTHONORMALITY_TOLERANCE`](framereg_core::pose::MATRIX_ORTHONORMALITY_TOLERANCE)
//! (files print about seven digits) and is snapped to the nearest rotation.
//!
//! ## Differences from evo's readers
//! evo (`file_interface.read_tum_trajectory_file`) splits on single spaces, so
//! two spaces in a row are an error there and are accepted here; it accepts
//! timestamps in any order and quaternions of any norm, which are errors here.
//! Lines are numbered as an editor shows them, comments included.
//!
//! ## No header line
//! Both formats are fixed by position and have no header: a line of names is
//! an error at its first field (the TUM benchmark writes its names as a `#`
//! comment, which is skipped).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use framereg_core::pose::{Pose, PoseConvention, PoseError};
use framereg_core::quote;
use framereg_core::{Isometry3, Point3, Translation3, UnitQuaternion};
use nalgebra::Quaternion;

use crate::error::{AcquireError, ParseError, ParseErrorKind};
use crate::table::{self, Separator, Spec};

/// The largest accepted `|‖q‖ − 1|` of a TUM quaternion before it is
/// normalised: `0.01`. Rounding to four decimals gives at most about `1e-4`;
/// anything beyond `0.01` is not a rounded unit quaternion.
pub const QUATERNION_NORM_TOLERANCE: f64 = 0.01;

/// The columns of a TUM file.
pub const TUM_COLUMNS: [&str; 8] = ["timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"];

/// The columns of a KITTI file.
pub const KITTI_COLUMNS: [&str; 12] = [
    "r00", "r01", "r02", "tx", "r10", "r11", "r12", "ty", "r20", "r21", "r22", "tz",
];

/// A trajectory file format.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrajectoryFormat {
    /// `timestamp tx ty tz qx qy qz qw`.
    Tum,
    /// 12 numbers a line, the top 3×4 block of the pose matrix; no timestamps.
    Kitti,
}

impl TrajectoryFormat {
    /// `"tum"` or `"kitti"`.
    pub const fn name(self) -> &'static str {
        match self {
            TrajectoryFormat::Tum => "tum",
            TrajectoryFormat::Kitti => "kitti",
        }
    }
}

impl fmt::Display for TrajectoryFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

impl FromStr for TrajectoryFormat {
    type Err = AcquireError;

    /// `tum` or `kitti`, any ASCII case.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            t if t.eq_ignore_ascii_case("tum") => Ok(TrajectoryFormat::Tum),
            t if t.eq_ignore_ascii_case("kitti") => Ok(TrajectoryFormat::Kitti),
            _ => Err(AcquireError::invalid_parameter(
                "format",
                format!("expected tum or kitti, got {}", quote::field(s)),
            )),
        }
    }
}

/// A stream of poses `frame_from_body`, with timestamps (TUM) or without
/// (KITTI), and the line each pose came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TrajectoryRepr", into = "TrajectoryRepr")]
pub struct Trajectory {
    timestamps: Option<Vec<f64>>,
    poses: Vec<Isometry3>,
    lines: Option<Vec<usize>>,
}

/// The serialized form of [`Trajectory`], validated on the way in.
#[derive(Serialize, Deserialize)]
struct TrajectoryRepr {
    timestamps: Option<Vec<f64>>,
    poses: Vec<Isometry3>,
    #[serde(default)]
    lines: Option<Vec<usize>>,
}

impl TryFrom<TrajectoryRepr> for Trajectory {
    type Error = AcquireError;

    fn try_from(repr: TrajectoryRepr) -> Result<Self, Self::Error> {
        let mut trajectory = match repr.timestamps {
            Some(stamps) => Trajectory::from_stamped(stamps, repr.poses)?,
            None => Trajectory::from_poses(repr.poses)?,
        };
        if let Some(lines) = repr.lines {
            if lines.len() != trajectory.len() {
                return Err(AcquireError::invalid_parameter(
                    "lines",
                    "one line number per pose",
                ));
            }
            trajectory.lines = Some(lines);
        }
        Ok(trajectory)
    }
}

impl From<Trajectory> for TrajectoryRepr {
    fn from(t: Trajectory) -> Self {
        TrajectoryRepr {
            timestamps: t.timestamps,
            poses: t.poses,
            lines: t.lines,
        }
    }
}

impl Trajectory {
    /// Reads a trajectory file's text in the given format.
    ///
    /// # Errors
    ///
    /// A [`ParseError`] with the line and column (see the module docs).
    ///
    /// ```
    /// use framereg_acquire::trajectory::{Trajectory, TrajectoryFormat};
    /// let t = Trajectory::parse(TrajectoryFormat::Kitti, "1 0 0 5  0 1 0 6  0 0 1 7\n")?;
    /// assert_eq!(t.position(0), Some(framereg_core::Point3::new(5.0, 6.0, 7.0)));
    /// assert!(t.timestamps().is_none());
    /// # Ok::<(), framereg_acquire::ParseError>(())
    /// ```
    pub fn parse(format: TrajectoryFormat, text: &str) -> Result<Self, ParseError> {
        match format {
            TrajectoryFormat::Tum => Self::parse_tum(text),
            TrajectoryFormat::Kitti => Self::parse_kitti(text),
        }
    }

    /// Reads a TUM file's text.
    ///
    /// # Errors
    ///
    /// A [`ParseError`] with the line and column: a wrong field count, a field
    /// that is not a finite number, a quaternion norm off by more than
    /// [`QUATERNION_NORM_TOLERANCE`], a timestamp before the previous one, or
    /// no data.
    ///
    /// ```
    /// use framereg_acquire::trajectory::Trajectory;
    /// let text = "# timestamp tx ty tz qx qy qz qw\n\
    ///             1305031098.6659 1.3563 0.6305 1.6380 0.6132 0.5962 -0.3311 -0.3986\n";
    /// let t = Trajectory::parse_tum(text)?;
    /// assert_eq!(t.timestamps().unwrap()[0], 1305031098.6659);
    /// assert_eq!(t.line(0), Some(2));
    /// // The rounded quaternion (norm 0.99997) was normalised.
    /// assert!((t.poses()[0].rotation.into_inner().norm() - 1.0).abs() < 1e-15);
    /// # Ok::<(), framereg_acquire::ParseError>(())
    /// ```
    pub fn parse_tum(text: &str) -> Result<Self, ParseError> {
        let spec = Spec {
            names: &TUM_COLUMNS,
            aliases: &[],
            allow_id: false,
            allow_header: false,
            separator: Separator::Whitespace,
        };
        let records = table::read(text, &spec)?;
        let mut timestamps = Vec::with_capacity(records.len());
        let mut poses = Vec::with_capacity(records.len());
        let mut lines = Vec::with_capacity(records.len());
        for record in &records {
            let v = &record.values;
            let time = v[0];
            if let Some(&previous) = timestamps.last()
                && time < previous
            {
                return Err(ParseError::at_field(
                    record.line,
                    1,
                    "timestamp",
                    ParseErrorKind::TimeNotIncreasing { previous, time },
                ));
            }
            // TUM is scalar last; nalgebra's Quaternion::new takes (w, x, y, z).
            let q = Quaternion::new(v[7], v[4], v[5], v[6]);
            let norm = q.norm();
            // The values are finite, so the norm is too (or +inf on overflow, refused).
            if (norm - 1.0).abs() > QUATERNION_NORM_TOLERANCE || norm.is_nan() {
                return Err(ParseError::at_field(
                    record.line,
                    5,
                    "qx",
                    ParseErrorKind::QuaternionNorm { norm },
                ));
            }
            let rotation = UnitQuaternion::from_quaternion(q);
            timestamps.push(time);
            poses.push(Isometry3::from_parts(
                Translation3::new(v[1], v[2], v[3]),
                rotation,
            ));
            lines.push(record.line);
        }
        Ok(Self {
            timestamps: Some(timestamps),
            poses,
            lines: Some(lines),
        })
    }

    /// Reads a KITTI pose file's text.
    ///
    /// # Errors
    ///
    /// A [`ParseError`] with the line (and the column where one value is to
    /// blame): a wrong field count, a field that is not a finite number, a
    /// rotation block that is not a rotation, or no data.
    ///
    /// ```
    /// use framereg_acquire::trajectory::Trajectory;
    /// use framereg_acquire::error::ParseErrorKind;
    /// // A mirror image is not a pose.
    /// let err = Trajectory::parse_kitti("1 0 0 0 0 1 0 0 0 0 -1 0\n").unwrap_err();
    /// assert_eq!(err.line, Some(1));
    /// assert!(matches!(err.kind, ParseErrorKind::Pose { .. }));
    /// ```
    pub fn parse_kitti(text: &str) -> Result<Self, ParseError> {
        let spec = Spec {
            names: &KITTI_COLUMNS,
            aliases: &[],
            allow_id: false,
            allow_header: false,
            separator: Separator::Whitespace,
        };
        let records = table::read(text, &spec)?;
        let mut poses = Vec::with_capacity(records.len());
        let mut lines = Vec::with_capacity(records.len());
        for record in &records {
            let mut values = record.values.clone();
            values.extend_from_slice(&[0.0, 0.0, 0.0, 1.0]);
            let pose = Pose::from_values(PoseConvention::Matrix, &values).map_err(|error| {
                pose_error(record.line, &error, &record.columns, &KITTI_COLUMNS)
            })?;
            poses.push(Isometry3::from(pose));
            lines.push(record.line);
        }
        Ok(Self {
            timestamps: None,
            poses,
            lines: Some(lines),
        })
    }

    /// A time-stamped trajectory from its parts.
    ///
    /// # Errors
    ///
    /// [`AcquireError::InvalidParameter`] for different lengths,
    /// [`AcquireError::NonFinite`] for a non-finite time or pose (what =
    /// `time` or `pose`), [`AcquireError::TimeNotIncreasing`] for a time before
    /// the previous one.
    ///
    /// ```
    /// use framereg_acquire::trajectory::Trajectory;
    /// use framereg_core::Isometry3;
    /// let t = Trajectory::from_stamped(vec![0.0, 0.1], vec![Isometry3::identity(); 2])?;
    /// assert_eq!(t.len(), 2);
    /// assert!(Trajectory::from_stamped(vec![0.1, 0.0], vec![Isometry3::identity(); 2]).is_err());
    /// # Ok::<(), framereg_acquire::AcquireError>(())
    /// ```
    pub fn from_stamped(timestamps: Vec<f64>, poses: Vec<Isometry3>) -> Result<Self, AcquireError> {
        if timestamps.len() != poses.len() {
            return Err(AcquireError::invalid_parameter(
                "timestamps",
                format!("{} timestamps for {} poses", timestamps.len(), poses.len()),
            ));
        }
        for (index, pair) in timestamps.windows(2).enumerate() {
            if pair[1] < pair[0] {
                return Err(AcquireError::TimeNotIncreasing {
                    index: index + 1,
                    previous: pair[0],
                    time: pair[1],
                });
            }
        }
        if let Some(index) = timestamps.iter().position(|t| !t.is_finite()) {
            return Err(AcquireError::NonFinite {
                what: "time".into(),
                index,
            });
        }
        check_poses(&poses)?;
        Ok(Self {
            timestamps: Some(timestamps),
            poses,
            lines: None,
        })
    }

    /// A trajectory without timestamps (matched by index).
    ///
    /// # Errors
    ///
    /// [`AcquireError::NonFinite`] (what = `pose`) for a non-finite pose.
    ///
    /// ```
    /// use framereg_acquire::trajectory::Trajectory;
    /// use framereg_core::Isometry3;
    /// let t = Trajectory::from_poses(vec![Isometry3::translation(1.0, 2.0, 3.0)])?;
    /// assert_eq!(t.position(0).unwrap().y, 2.0);
    /// # Ok::<(), framereg_acquire::AcquireError>(())
    /// ```
    pub fn from_poses(poses: Vec<Isometry3>) -> Result<Self, AcquireError> {
        check_poses(&poses)?;
        Ok(Self {
            timestamps: None,
            poses,
            lines: None,
        })
    }

    /// The number of poses.
    pub fn len(&self) -> usize {
        self.poses.len()
    }

    /// Whether there are no poses.
    pub fn is_empty(&self) -> bool {
        self.poses.is_empty()
    }

    /// The timestamps in seconds, if the stream has them.
    pub fn timestamps(&self) -> Option<&[f64]> {
        self.timestamps.as_deref()
    }

    /// The poses `frame_from_body`.
    pub fn poses(&self) -> &[Isometry3] {
        &self.poses
    }

    /// The position (body origin) of pose `index`.
    pub fn position(&self, index: usize) -> Option<Point3> {
        self.poses
            .get(index)
            .map(|p| Point3::from(p.translation.vector))
    }

    /// All positions.
    pub fn positions(&self) -> Vec<Point3> {
        self.poses
            .iter()
            .map(|p| Point3::from(p.translation.vector))
            .collect()
    }

    /// The 1-based line of the file that pose `index` came from (for parsed
    /// trajectories).
    pub fn line(&self, index: usize) -> Option<usize> {
        self.lines.as_ref().and_then(|l| l.get(index).copied())
    }
}

fn check_poses(poses: &[Isometry3]) -> Result<(), AcquireError> {
    let finite = |p: &Isometry3| {
        p.translation.vector.iter().all(|c| c.is_finite())
            && p.rotation.coords.iter().all(|c| c.is_finite())
    };
    match poses.iter().position(|p| !finite(p)) {
        Some(index) => Err(AcquireError::NonFinite {
            what: "pose".into(),
            index,
        }),
        None => Ok(()),
    }
}

/// A pose error on a line, with the column when one value is to blame.
pub(crate) fn pose_error(
    line: usize,
    error: &PoseError,
    columns: &[usize],
    names: &[&str],
) -> ParseError {
    let field = match error {
        PoseError::NonFinite { field, .. } | PoseError::NotANumber { field, .. } => Some(*field),
        _ => None,
    };
    let kind = ParseErrorKind::Pose {
        error: error.clone(),
    };
    match field.filter(|&f| f < columns.len()) {
        Some(f) => {
            ParseError::at_field(line, columns[f], names.get(f).copied().unwrap_or(""), kind)
        }
        None => ParseError::at_line(line, kind),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use framereg_core::Vector3;

    #[test]
    fn tum_comments_blank_lines_and_whitespace() {
        let text = "# header\n\n0.0  1 2 3\t0 0 0 1\n  # indented comment\n0.5 4 5 6 0 0 1 0\r\n";
        let t = Trajectory::parse_tum(text).unwrap();
        assert_eq!(t.len(), 2);
        assert_eq!(t.timestamps().unwrap(), &[0.0, 0.5]);
        assert_eq!((t.line(0), t.line(1)), (Some(3), Some(5)));
        assert_eq!(t.position(1), Some(Point3::new(4.0, 5.0, 6.0)));
        // qz = 1 is a half turn about z: x maps to -x.
        let x = t.poses()[1].rotation * Vector3::x();
        assert!((x + Vector3::x()).norm() < 1e-15);
    }

    #[test]
    fn tum_malformed_lines() {
        let err = Trajectory::parse_tum("0 1 2 3 0 0 0 1\n1 1 2 3 0 0 0\n").unwrap_err();
        assert_eq!((err.line, err.column), (Some(2), Some(8)));
        assert_eq!(err.column_name.as_deref(), Some("qw"));
        let err = Trajectory::parse_tum("0 1 2 3 0 0 0 1 9\n").unwrap_err();
        assert_eq!((err.line, err.column), (Some(1), Some(9)));
        let err = Trajectory::parse_tum("0 1 2 3 0 0 0 1\n1 1 2 3 0 0 0 nan\n").unwrap_err();
        assert_eq!((err.line, err.column), (Some(2), Some(8)));
        assert!(matches!(err.kind, ParseErrorKind::NonFinite { .. }));
        let err = Trajectory::parse_tum("0 1 2 3 0 0 0 0\n").unwrap_err();
        assert_eq!((err.line, err.column), (Some(1), Some(5)));
        assert!(matches!(err.kind, ParseErrorKind::QuaternionNorm { norm } if norm == 0.0));
        let err = Trajectory::parse_tum("0 1 2 3 0 0 0 1\n# c\n-1 1 2 3 0 0 0 1\n").unwrap_err();
        assert_eq!((err.line, err.column), (Some(3), Some(1)));
        assert!(matches!(err.kind, ParseErrorKind::TimeNotIncreasing { .. }));
        let err = Trajectory::parse_tum("timestamp tx ty tz qx qy qz qw\n").unwrap_err();
        assert_eq!((err.line, err.column), (Some(1), Some(1)));
        assert_eq!(
            Trajectory::parse_tum("# nothing\n").unwrap_err().kind,
            ParseErrorKind::Empty
        );
        // Equal timestamps are allowed.
        assert!(Trajectory::parse_tum("0 1 2 3 0 0 0 1\n0 1 2 3 0 0 0 1\n").is_ok());
    }

    #[test]
    fn kitti_reads_rows_and_rejects_bad_rotations() {
        let t = Trajectory::parse_kitti("0 -1 0 10  1 0 0 20  0 0 1 30\n").unwrap();
        assert_eq!(t.position(0), Some(Point3::new(10.0, 20.0, 30.0)));
        let y = t.poses()[0].rotation * Vector3::x();
        assert!((y - Vector3::y()).norm() < 1e-15);
        let err = Trajectory::parse_kitti("1 0 0 0 0 1 0 0 0 0 1\n").unwrap_err();
        assert_eq!((err.line, err.column), (Some(1), Some(12)));
        let err = Trajectory::parse_kitti("2 0 0 0 0 1 0 0 0 0 1 0\n").unwrap_err();
        assert!(matches!(
            err.kind,
            ParseErrorKind::Pose {
                error: PoseError::NotRigid { .. }
            }
        ));
        assert_eq!(err.column, None);
        let err = Trajectory::parse_kitti("1 0 0 0 0 1 0 0 0 0 1 x\n").unwrap_err();
        assert_eq!(err.column_name.as_deref(), Some("tz"));
    }

    #[test]
    fn formats_by_name() {
        assert_eq!(
            "TUM".parse::<TrajectoryFormat>().unwrap(),
            TrajectoryFormat::Tum
        );
        assert_eq!(
            " kitti ".parse::<TrajectoryFormat>().unwrap(),
            TrajectoryFormat::Kitti
        );
        assert!("euroc".parse::<TrajectoryFormat>().is_err());
        assert_eq!(TrajectoryFormat::Kitti.to_string(), "kitti");
    }

    #[test]
    fn constructed_trajectories_are_checked() {
        let id = Isometry3::identity();
        assert!(matches!(
            Trajectory::from_stamped(vec![0.0], vec![id, id]),
            Err(AcquireError::InvalidParameter { .. })
        ));
        assert!(matches!(
            Trajectory::from_stamped(vec![0.0, f64::NAN], vec![id, id]),
            Err(AcquireError::NonFinite { index: 1, .. })
        ));
        let bad = Isometry3::translation(f64::INFINITY, 0.0, 0.0);
        assert!(matches!(
            Trajectory::from_poses(vec![id, bad]),
            Err(AcquireError::NonFinite { index: 1, .. })
        ));
    }

    #[test]
    fn serde_round_trip_validates() {
        let t = Trajectory::parse_tum("0 1 2 3 0 0 0 1\n1 4 5 6 0 0 0 1\n").unwrap();
        let json = serde_json::to_string(&t).unwrap();
        assert_eq!(serde_json::from_str::<Trajectory>(&json).unwrap(), t);
        let reversed = json.replacen("[0.0,1.0]", "[1.0,0.0]", 1);
        assert!(serde_json::from_str::<Trajectory>(&reversed).is_err());
    }
}
