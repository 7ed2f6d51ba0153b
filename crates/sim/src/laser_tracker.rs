//! The `laser-tracker-m` scenario: a robot-calibration cell measured by a
//! laser tracker, written in **metres**.
//!
//! - **Frames.** The world frame is the tracker's: origin at its head, z up.
//!   Both robots stand [`BASE_FROM_TRACKER_M`] = (2.2, 0.6, −1.1) m from it
//!   (the head on a tripod, the arms on the floor), R1 (the LBR iiwa 14 on its
//!   nominal model, the paper's R1 budget) turned 180° about z to face the
//!   tracker, R2 (the UR10e, the paper's R2 budget) turned 135°.
//! - **Reference.** [`LaserTracker::AT960`]: a point is good to ±(15 µm +
//!   6 µm/m) MPE, the 6-DoF probe to ±0.01°, typical errors half that (see
//!   [`crate::acquisition::tracker`]); at these 1.7–3.1 m ranges a point's
//!   typical error is 13–17 µm RMS.
//! - **Stations.** As in a robot calibration, a `tracker_stations` case per
//!   robot of [`STATION_COUNT`] = 60 commanded poses (tool down, roll and pitch
//!   within ±10°, yaw within ±90°) spread over a 1.6 m × 1.6 m × 0.7 m volume
//!   0.2–0.9 m above the bases, 350–900 mm from them and reachable by both
//!   arms: `source` = the tool position the controller reports (nominal
//!   kinematics at the planned joints), `target` = where the tracker measures
//!   the reflector at the tool centre point (acquisition
//!   `laser_tracker_smr`).
//! - **Sites.** 32 more poses drawn the same way, commanded through the true
//!   registration and measured by the tracker's 6-DoF probe.
//! - **No verification seats** (a calibration cell has none):
//!   `verification.csv` holds its header only.
//!
//! The cell is simulated in millimetres like the others and converted at the
//! end: every coordinate is divided by 1000, the unit becomes `"m"`, and the
//! files carry nine decimals (still a nanometre). The error budgets keep their
//! own units (`link_std_mm`, …), as their names say.

use framereg_core::{Isometry3, Point3, Translation3, Vector3};
use serde_json::json;

use crate::acquisition::tracker::LaserTracker;
use crate::error::SimError;
use crate::layout::{CellLayout, RobotPlacement, SiteRegion};
use crate::paper::{PaperCell, draw_sites, r1_budget, r2_budget, rng};
use crate::robots::{iiwa14, ur10e};
use crate::scenario::{LabelledPair, RegistrationCase, Scenario};
use crate::true_robot::ErrorScales;

/// The robots' base origin in the tracker's frame, m.
pub const BASE_FROM_TRACKER_M: [f64; 3] = [2.2, 0.6, -1.1];
/// The robots' base rotations about the tracker's z, degrees: R1, R2.
pub const BASE_YAW_DEG: [f64; 2] = [180.0, 135.0];
/// Stations per robot.
pub const STATION_COUNT: usize = 60;
/// Draw stream of the stations' poses.
const STATION_STREAM: u64 = 40;
/// Draw streams of each robot's station moves and tracker readings (added to
/// the robot's index).
const STATION_MOVE_STREAM: u64 = 41;
/// Draw stream of the tracker's readings of the sites.
const SITE_TRACKER_STREAM: u64 = 50;

fn base_mm() -> [f64; 3] {
    BASE_FROM_TRACKER_M.map(|c| c * 1000.0)
}

fn region(count: usize) -> SiteRegion {
    let [x, y, z] = base_mm();
    SiteRegion {
        count,
        x: [x - 800.0, x + 800.0],
        y: [y - 800.0, y + 800.0],
        z: [z + 200.0, z + 900.0],
        centre: [x, y, z],
        distance: [350.0, 900.0],
    }
}

impl CellLayout {
    /// The `laser-tracker-m` cell in millimetres, before the conversion to
    /// metres (see [`crate::laser_tracker`]).
    ///
    /// ```
    /// let layout = framereg_sim::layout::CellLayout::laser_tracker();
    /// assert!(layout.seat_cases.is_empty() && layout.verification_seats.is_empty());
    /// ```
    pub fn laser_tracker() -> Self {
        let base = Vector3::from(base_mm());
        let placed = |yaw_deg: f64| Isometry3::new(base, Vector3::z() * yaw_deg.to_radians());
        Self {
            robots: vec![
                RobotPlacement {
                    id: "r1",
                    arm: iiwa14(),
                    budget: r1_budget(),
                    world_from_robot: placed(BASE_YAW_DEG[0]),
                },
                RobotPlacement {
                    id: "r2",
                    arm: ur10e(),
                    budget: r2_budget(),
                    world_from_robot: placed(BASE_YAW_DEG[1]),
                },
            ],
            seat_cases: Vec::new(),
            plate_in_world: None,
            sites: region(crate::paper::SITE_COUNT),
            verification_seats: Vec::new(),
            description: "A robot-calibration cell in metres, the world frame the laser \
                          tracker's (origin at its head, z up): R1 a 7-DoF LBR iiwa 14 on its \
                          nominal model and R2 a factory-calibrated 6-DoF UR10e, both at \
                          (2.2, 0.6, -1.1) m; a tracker_stations case of 60 commanded poses \
                          per robot measured by an AT960-class tracker (15 um + 6 um/m MPE); \
                          32 evaluation sites measured by its 6-DoF probe (0.01 deg MPE); no \
                          verification seats."
                .to_string(),
        }
    }
}

fn metres(p: &Point3) -> Point3 {
    p / 1000.0
}

fn pose_in_metres(pose: &Isometry3) -> Isometry3 {
    Isometry3::from_parts(
        Translation3::from(pose.translation.vector / 1000.0),
        pose.rotation,
    )
}

/// `scenario` (in mm) with every coordinate in metres.
fn in_metres(mut scenario: Scenario) -> Scenario {
    scenario.unit = "m".to_string();
    for robot in &mut scenario.robots {
        robot.world_from_robot = pose_in_metres(&robot.world_from_robot);
    }
    for pair in scenario.cases.iter_mut().flat_map(|c| c.pairs.iter_mut()) {
        pair.source = metres(&pair.source);
        pair.target = metres(&pair.target);
    }
    for site in &mut scenario.sites {
        for pose in [
            &mut site.target_in_world,
            &mut site.commanded_in_robot,
            &mut site.true_in_world,
            &mut site.measured_in_world,
        ] {
            *pose = pose_in_metres(pose);
        }
    }
    for seat in &mut scenario.verification {
        seat.nominal_in_world = pose_in_metres(&seat.nominal_in_world);
        seat.reported_in_robot = pose_in_metres(&seat.reported_in_robot);
    }
    scenario
}

/// The `laser-tracker-m` scenario (see the module docs); the committed data
/// set uses [`crate::paper::DEFAULT_SEED`].
///
/// ```
/// let scenario = framereg_sim::laser_tracker::laser_tracker_m(1)?;
/// assert_eq!(scenario.unit, "m");
/// assert_eq!(scenario.case("r1", "tracker_stations").unwrap().pairs.len(), 60);
/// # Ok::<(), framereg_sim::SimError>(())
/// ```
///
/// # Errors
/// A station or site out of reach (a layout bug), or too few reachable poses.
pub fn laser_tracker_m(seed: u64) -> Result<Scenario, SimError> {
    let cell = PaperCell::build_layout(seed, ErrorScales::ALL, CellLayout::laser_tracker())?;
    let tracker = LaserTracker::AT960;
    let mut scenario = cell.scenario()?;
    // The sites' reference is the tracker, not the cell's motion capture.
    let mut site_readings = rng(seed, SITE_TRACKER_STREAM);
    for site in &mut scenario.sites {
        site.measured_in_world = tracker.measure(&site.true_in_world, &mut site_readings);
    }
    let stations = draw_sites(
        &cell.robots,
        &region(STATION_COUNT),
        &mut rng(seed, STATION_STREAM),
    )?;
    for (k, robot) in cell.robots.iter().enumerate() {
        let mut draws = rng(seed, STATION_MOVE_STREAM + k as u64);
        let robot_from_world = robot.world_from_robot.inverse();
        let mut pairs = Vec::with_capacity(stations.len());
        for (i, station) in stations.iter().enumerate() {
            let q = robot.plan(&(robot_from_world * station))?;
            let reported = robot.robot.reported_pose(&q)?;
            let reached = robot.world_from_robot * robot.robot.true_tool_pose(&q, &mut draws)?;
            let measured = tracker.measure(&reached, &mut draws);
            pairs.push(LabelledPair {
                label: format!("station_{}", i + 1),
                source: Point3::from(reported.translation.vector),
                target: Point3::from(measured.translation.vector),
            });
        }
        scenario.cases.push(RegistrationCase {
            robot: robot.id.clone(),
            case: "tracker_stations".to_string(),
            acquisition: "laser_tracker_smr".to_string(),
            pairs,
        });
    }
    scenario.name = "laser-tracker-m".to_string();
    scenario.extra_metadata.insert(
        "reference".to_string(),
        json!({
            "instrument": "laser tracker, Leica AT960 class, with a 6-DoF probe",
            "point_mpe": "15 um + 6 um/m of range",
            "orientation_mpe_deg": tracker.orientation_mpe_deg,
            "typical_error": "half the MPE, as RMS of the 3-D error",
            "world_frame": "the tracker's: origin at its head, z up",
        }),
    );
    Ok(in_metres(scenario))
}
