//! Hand-guided cells other than the paper's, on the same robots, budgets and
//! acquisition models ([`crate::paper`]), each a [`CellLayout`] built by
//! [`PaperCell::build_layout`]:
//!
//! - [`second_cell`] (`second-cell`): a second table, so that a study can check
//!   a method on more than one cell. At the same seed its robots as built are
//!   the paper's (the robots' draw stream depends only on the seed and the
//!   budgets), so the two cells differ in layout alone; another seed draws
//!   other robots. Both robots stand at
//!   [`SECOND_CELL_BASE_IN_WORLD`] = (450, 450, 0) mm (R1 aligned with the
//!   world, R2 turned [`SECOND_CELL_R2_YAW_DEG`] = −120° about Z); the Short
//!   Hand and Long Hand triangles keep their right angle (p1) at the world
//!   origin but lay their legs along world +X and +Y; the force plate is at
//!   (−80, 620, 0) mm; six verification seats lie 520–630 mm around the
//!   bases; 32 sites are drawn as in the paper (264–1223 mm from the origin).
//! - [`planar_floor`] (`planar-floor`): one floor-mounted UR10e (`r2`, the
//!   paper's R2 budget) at [`FLOOR_BASE_IN_WORLD`] = (1500, 1000, 0) mm,
//!   turned 30° about the world's z (up), on a floor whose slope tilts the
//!   base by [`FLOOR_TILT_DEG`] (0.02° about x, −0.03° about y: a slab level
//!   to about 0.5 mm/m). Its `floor_markers` case docks into eight markers on
//!   a 450 mm grid around the base, all at [`SEAT_HEIGHT_MM`] in the world, so
//!   the points are planar in the world and, up to the tilt and the robot's
//!   error, in the robot frame: the data for a planar (x, y, yaw)
//!   registration. `metadata.json` says so under `"planar"` with both
//!   frames' measured spread of z. Four verification seats 600 mm from the
//!   base; 32 sites 300–1000 mm from the base, up to 400 mm high.

use framereg_core::{Isometry3, Point3, UnitQuaternion, Vector3};
use serde_json::json;

use crate::error::SimError;
use crate::layout::{CellLayout, RobotPlacement, SeatCase, SiteRegion};
use crate::paper::{
    PaperCell, SEAT_HEIGHT_MM, SITE_COUNT, SITE_DISTANCE_MM, paper_arms, r2_budget,
};
use crate::robots::ur10e;
use crate::scenario::Scenario;
use crate::true_robot::ErrorScales;

/// Both robots' base origin in the second cell's world, mm.
pub const SECOND_CELL_BASE_IN_WORLD: [f64; 3] = [450.0, 450.0, 0.0];
/// R2's base rotation about world Z in the second cell, degrees.
pub const SECOND_CELL_R2_YAW_DEG: f64 = -120.0;
/// The floor robot's base origin in the world, mm.
pub const FLOOR_BASE_IN_WORLD: [f64; 3] = [1500.0, 1000.0, 0.0];
/// The floor robot's base rotation about the world's z, degrees.
pub const FLOOR_YAW_DEG: f64 = 30.0;
/// The floor's tilt of the base: about world x, then about world y, degrees.
pub const FLOOR_TILT_DEG: [f64; 2] = [0.02, -0.03];
/// Spacing of the floor markers, mm.
pub const FLOOR_MARKER_STEP_MM: f64 = 450.0;

fn seats_along_axes(leg_mm: f64) -> Vec<Point3> {
    vec![
        Point3::new(0.0, 0.0, SEAT_HEIGHT_MM),
        Point3::new(leg_mm, 0.0, SEAT_HEIGHT_MM),
        Point3::new(0.0, leg_mm, SEAT_HEIGHT_MM),
    ]
}

fn tool_down_seats(base: [f64; 3], offsets: &[[f64; 2]]) -> Vec<[f64; 6]> {
    offsets
        .iter()
        .map(|[dx, dy]| [base[0] + dx, base[1] + dy, SEAT_HEIGHT_MM, 180.0, 0.0, 0.0])
        .collect()
}

impl CellLayout {
    /// The `second-cell` layout (see the module docs).
    ///
    /// ```
    /// let layout = framereg_sim::layout::CellLayout::second_cell();
    /// assert_ne!(layout, framereg_sim::layout::CellLayout::paper());
    /// ```
    pub fn second_cell() -> Self {
        Self {
            robots: paper_arms(
                Vector3::from(SECOND_CELL_BASE_IN_WORLD),
                SECOND_CELL_R2_YAW_DEG,
            ),
            seat_cases: vec![
                SeatCase {
                    case: "short_hand",
                    seats: seats_along_axes(150.0),
                },
                SeatCase {
                    case: "long_hand",
                    seats: seats_along_axes(300.0),
                },
            ],
            plate_in_world: Some(Isometry3::translation(-80.0, 620.0, 0.0)),
            sites: SiteRegion {
                count: SITE_COUNT,
                x: [-300.0, 1300.0],
                y: [-300.0, 1300.0],
                z: [SEAT_HEIGHT_MM, 400.0],
                centre: [0.0; 3],
                distance: SITE_DISTANCE_MM,
            },
            verification_seats: tool_down_seats(
                SECOND_CELL_BASE_IN_WORLD,
                &[
                    [-400.0, -350.0],
                    [150.0, -500.0],
                    [550.0, -200.0],
                    [550.0, 300.0],
                    [100.0, 550.0],
                    [-400.0, 350.0],
                ],
            ),
            description: "A second two-arm cell: R1 a 7-DoF LBR iiwa 14 on its nominal model \
                          (base aligned with the world), R2 a factory-calibrated 6-DoF UR10e \
                          (base turned -120 deg about Z), both at (450, 450, 0) mm; Short Hand \
                          and Long Hand triangles with legs along world X and Y from the origin, \
                          a CoP plate at (-80, 620, 0) mm; 32 evaluation sites measured by \
                          motion capture; six verification seats around the bases."
                .to_string(),
        }
    }

    /// The `planar-floor` layout (see the module docs).
    ///
    /// ```
    /// let layout = framereg_sim::layout::CellLayout::planar_floor();
    /// assert!(layout.seat_cases[0].seats.iter().all(|s| s.z == 10.0));
    /// ```
    pub fn planar_floor() -> Self {
        let [x, y, z] = FLOOR_BASE_IN_WORLD;
        let tilt =
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), FLOOR_TILT_DEG[1].to_radians())
                * UnitQuaternion::from_axis_angle(
                    &Vector3::x_axis(),
                    FLOOR_TILT_DEG[0].to_radians(),
                );
        let heading =
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), FLOOR_YAW_DEG.to_radians());
        let step = FLOOR_MARKER_STEP_MM;
        let markers = (-1..=1)
            .flat_map(|i| (-1..=1).map(move |j| (i, j)))
            .filter(|&(i, j)| (i, j) != (0, 0))
            .map(|(i, j)| Point3::new(x + step * i as f64, y + step * j as f64, SEAT_HEIGHT_MM))
            .collect();
        Self {
            robots: vec![RobotPlacement {
                id: "r2",
                arm: ur10e(),
                budget: r2_budget(),
                world_from_robot: Isometry3::from_parts(
                    Vector3::new(x, y, z).into(),
                    tilt * heading,
                ),
            }],
            seat_cases: vec![SeatCase {
                case: "floor_markers",
                seats: markers,
            }],
            plate_in_world: None,
            sites: SiteRegion {
                count: SITE_COUNT,
                x: [x - 1000.0, x + 1000.0],
                y: [y - 1000.0, y + 1000.0],
                z: [SEAT_HEIGHT_MM, 400.0],
                centre: FLOOR_BASE_IN_WORLD,
                distance: [300.0, 1000.0],
            },
            verification_seats: tool_down_seats(
                FLOOR_BASE_IN_WORLD,
                &[[600.0, 0.0], [0.0, 600.0], [-600.0, 0.0], [0.0, -600.0]],
            ),
            description: "A floor-mounted 6-DoF UR10e (r2, factory-calibrated) at (1500, 1000, 0) \
                          mm, turned 30 deg about the world's z (up) and tilted 0.02 deg / -0.03 \
                          deg by the floor; a floor_markers case of eight hand-guided markers on \
                          a 450 mm grid, all at z = 10 mm: planar data for a planar (x, y, yaw) \
                          registration; 32 evaluation sites measured by motion capture; four \
                          verification seats on the floor."
                .to_string(),
        }
    }
}

/// The `second-cell` scenario (see the module docs).
///
/// ```
/// let scenario = framereg_sim::cells::second_cell(1)?;
/// assert_eq!(scenario.name, "second-cell");
/// assert_eq!(scenario.cases.len(), 6);
/// # Ok::<(), framereg_sim::SimError>(())
/// ```
///
/// # Errors
/// As [`crate::paper::scenario`].
pub fn second_cell(seed: u64) -> Result<Scenario, SimError> {
    let cell = PaperCell::build_layout(seed, ErrorScales::ALL, CellLayout::second_cell())?;
    let mut scenario = cell.scenario()?;
    scenario.name = "second-cell".to_string();
    Ok(scenario)
}

/// The spread (largest minus smallest) of the z coordinates, rounded to a
/// nanometre so that `metadata.json` is the same bytes everywhere.
fn z_spread<'a>(points: impl Iterator<Item = &'a Point3>) -> f64 {
    let (low, high) = points.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
        (lo.min(p.z), hi.max(p.z))
    });
    ((high - low) * 1e6).round() / 1e6
}

/// The `planar-floor` scenario (see the module docs).
///
/// ```
/// let scenario = framereg_sim::cells::planar_floor(1)?;
/// assert_eq!(scenario.extra_metadata["planar"]["world_z"], 10.0);
/// # Ok::<(), framereg_sim::SimError>(())
/// ```
///
/// # Errors
/// As [`crate::paper::scenario`].
pub fn planar_floor(seed: u64) -> Result<Scenario, SimError> {
    let cell = PaperCell::build_layout(seed, ErrorScales::ALL, CellLayout::planar_floor())?;
    let mut scenario = cell.scenario()?;
    scenario.name = "planar-floor".to_string();
    let markers: Vec<_> = scenario
        .cases
        .iter()
        .filter(|c| c.case == "floor_markers")
        .flat_map(|c| &c.pairs)
        .collect();
    let planar = json!({
        "case": "floor_markers",
        "world_normal": [0.0, 0.0, 1.0],
        "world_z": SEAT_HEIGHT_MM,
        "world_z_spread": z_spread(markers.iter().map(|p| &p.target)),
        "robot_z_spread": z_spread(markers.iter().map(|p| &p.source)),
        "note": "every registration point of floor_markers lies at one height: planar in \
                 the world frame, nearly planar in the robot frame (floor tilt, robot error)",
    });
    scenario.extra_metadata.insert("planar".to_string(), planar);
    Ok(scenario)
}
