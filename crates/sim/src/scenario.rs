//! [`Scenario`]: a simulated experiment as plain data (serde), the layout of
//! the files under `datasets/`.
//!
//! A scenario holds, for every robot of the cell:
//!
//! - the **truth** `world_from_robot` and the error budget the robot was drawn
//!   from ([`RobotRecord`]);
//! - the **registration point pairs** of each case ([`RegistrationCase`]):
//!   `source` = the point the controller reports (robot frame), `target` = the
//!   point in the world (the seat's nominal position, or the CoP solver's
//!   contact point);
//! - the **evaluation sites** ([`SiteRecord`]): a world target pose, the pose
//!   commanded in the robot frame (through the true registration), the true
//!   tool pose and the motion-capture measurement. For a registration `H`, the
//!   paper's error at a site is the gap between `H · commanded_in_robot` (where
//!   the registration says the tool is) and `measured_in_world` (where the
//!   motion capture sees it);
//! - the **verification seats** ([`VerificationRecord`], Tables II–III): a
//!   seat's nominal world pose and the pose the robot reports once seated.
//!
//! Lengths are in [`Scenario::unit`] (millimetres, or metres for
//! `laser-tracker-m`).

use serde::{Deserialize, Serialize};

use framereg_core::{Isometry3, Point3, PointPair};

use crate::true_robot::ErrorBudget;

/// One simulated experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// The scenario's name (`"paper"`).
    pub name: String,
    /// One paragraph on what it is.
    pub description: String,
    /// The seed it was generated from.
    pub seed: u64,
    /// The length unit of every coordinate (`"mm"`).
    pub unit: String,
    /// The robots and their truth.
    pub robots: Vec<RobotRecord>,
    /// The registration cases.
    pub cases: Vec<RegistrationCase>,
    /// The evaluation sites, per robot.
    pub sites: Vec<SiteRecord>,
    /// The verification seats, per robot.
    pub verification: Vec<VerificationRecord>,
    /// What else the scenario's `metadata.json` says about it (the
    /// `planar-floor` scenario's `"planar"` entry, the laser tracker's
    /// `"reference"`); empty for most.
    #[serde(default)]
    pub extra_metadata: serde_json::Map<String, serde_json::Value>,
}

/// A robot of the cell and its truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotRecord {
    /// Id used in the other records (`"r1"`).
    pub id: String,
    /// The arm model (`"LBR iiwa 14 R820"`).
    pub model: String,
    /// The true registration `H(N←R)`.
    pub world_from_robot: Isometry3,
    /// The error budget its true kinematics were drawn from.
    pub budget: ErrorBudget,
}

/// The point pairs of one registration case of one robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegistrationCase {
    /// The robot's id.
    pub robot: String,
    /// The case (`"short_hand"`, `"long_hand"`, `"cop"`).
    pub case: String,
    /// How the points were acquired (`"hand_guided_seat"`, `"force_controlled_seat"`, `"force_plate_cop"`).
    pub acquisition: String,
    /// The pairs in order p1, p2, p3, …: source = robot frame, target = world.
    pub pairs: Vec<LabelledPair>,
}

/// A point pair with a label (`"seat_1"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LabelledPair {
    /// What the point is.
    pub label: String,
    /// The point in the robot frame (reported by the controller).
    pub source: Point3,
    /// The point in the world frame.
    pub target: Point3,
}

/// One evaluation site of one robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SiteRecord {
    /// The robot's id.
    pub robot: String,
    /// The site's index, 1-based, shared by every robot.
    pub index: usize,
    /// The world pose asked for.
    pub target_in_world: Isometry3,
    /// The pose commanded in the robot frame (`H_true⁻¹ · target`).
    pub commanded_in_robot: Isometry3,
    /// Where the tool really went.
    pub true_in_world: Isometry3,
    /// What the motion capture measured.
    pub measured_in_world: Isometry3,
}

/// One verification seat of one robot (Tables II–III).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VerificationRecord {
    /// The robot's id.
    pub robot: String,
    /// The seat's index, 1-based.
    pub index: usize,
    /// The seat's nominal pose in the world.
    pub nominal_in_world: Isometry3,
    /// The tool pose the robot reports once seated, robot frame.
    pub reported_in_robot: Isometry3,
}

impl RegistrationCase {
    /// The pairs without labels, for an estimator.
    pub fn point_pairs(&self) -> Vec<PointPair> {
        self.pairs
            .iter()
            .map(|p| PointPair::new(p.source, p.target))
            .collect()
    }
}

impl Scenario {
    /// The case `case` of robot `robot`, if there is one.
    pub fn case(&self, robot: &str, case: &str) -> Option<&RegistrationCase> {
        self.cases
            .iter()
            .find(|c| c.robot == robot && c.case == case)
    }

    /// The sites of robot `robot`, in index order.
    pub fn sites_of<'a>(&'a self, robot: &'a str) -> impl Iterator<Item = &'a SiteRecord> + 'a {
        self.sites.iter().filter(move |s| s.robot == robot)
    }

    /// The record of robot `robot`, if there is one.
    pub fn robot(&self, robot: &str) -> Option<&RobotRecord> {
        self.robots.iter().find(|r| r.id == robot)
    }
}
