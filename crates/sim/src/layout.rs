//! [`CellLayout`]: where a cell's robots, seats, force plate, evaluation sites
//! and verification seats are, so that one generator ([`crate::paper::PaperCell`])
//! builds every hand-guided cell: the paper's ([`CellLayout::paper`]) and the
//! others of [`crate::cells`].
//!
//! Lengths in millimetres, angles in degrees, world frame N with z up.

use framereg_core::{Isometry3, Point3, Vector3};

use crate::arm::SerialArm;
use crate::true_robot::ErrorBudget;

/// A robot of a layout: which arm, how it was built, where it stands.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotPlacement {
    /// Id used in the files (`"r1"`).
    pub id: &'static str,
    /// The nominal arm (from [`crate::robots`]).
    pub arm: SerialArm,
    /// The error budget its true kinematics are drawn from.
    pub budget: ErrorBudget,
    /// The truth `H(N←R)`.
    pub world_from_robot: Isometry3,
}

/// A registration case of hand-guided seats: the seats' world positions,
/// docked in order and labelled `seat_1`, `seat_2`, ….
#[derive(Debug, Clone, PartialEq)]
pub struct SeatCase {
    /// The case's name in `pairs.csv` (`"short_hand"`).
    pub case: &'static str,
    /// The seats, world frame.
    pub seats: Vec<Point3>,
}

/// Where the evaluation sites are drawn: positions uniform in a box, kept if
/// their distance from `centre` is within `distance` and every robot reaches
/// them with [`crate::paper::SITE_REACH_MARGIN_MM`]; orientation tool down,
/// roll and pitch within ±10°, yaw within ±90°.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SiteRegion {
    /// How many sites.
    pub count: usize,
    /// The box: `[low, high]` in x, y and z, world frame.
    pub x: [f64; 2],
    /// See `x`.
    pub y: [f64; 2],
    /// See `x`.
    pub z: [f64; 2],
    /// The point distances are measured from, world frame.
    pub centre: [f64; 3],
    /// The kept range of distance from `centre`.
    pub distance: [f64; 2],
}

/// A cell's layout (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct CellLayout {
    /// The robots, in the order their true kinematics are drawn.
    pub robots: Vec<RobotPlacement>,
    /// The hand-guided seat cases, in order.
    pub seat_cases: Vec<SeatCase>,
    /// The force plate's sensor frame in the world, if the cell has a `cop`
    /// case.
    pub plate_in_world: Option<Isometry3>,
    /// The evaluation sites.
    pub sites: SiteRegion,
    /// The verification seats: x, y, z (mm), roll, pitch, yaw (degrees).
    pub verification_seats: Vec<[f64; 6]>,
    /// One paragraph for the scenario's metadata.
    pub description: String,
}

impl SiteRegion {
    /// Whether `p` is at a kept distance from the centre.
    pub fn keeps(&self, p: &Vector3) -> bool {
        let distance = (p - Vector3::from(self.centre)).norm();
        (self.distance[0]..=self.distance[1]).contains(&distance)
    }
}
