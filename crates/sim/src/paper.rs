//! The `paper` scenario: the NIST cell of Marvel & Van Wyk, as a digital twin.
//!
//! ## Layout (world frame N, mm)
//! - **R1**, a 7-DoF LBR iiwa 14: base axes aligned with the world, at
//!   [`BASE_IN_WORLD`] = (612.5, 12.5, 0), the centre of the six verification
//!   seats of Tables II–III (the paper says only "shifted in X and Y"; the
//!   centre is where one arm reaches all six).
//! - **R2**, a 6-DoF UR10e: the same shift, base rotated 45° about Z.
//! - **Short Hand / Long Hand**: isosceles right triangles of seats with 150 /
//!   300 mm legs, right angle (p1) at the world origin on the table (z = 10),
//!   legs at ±45° from world X toward the robot ([`short_hand_seats`],
//!   [`long_hand_seats`]). The paper gives no positions; the origin is where
//!   the paper's R1 error grows from.
//! - **CoP plate**: sensor at [`PLATE_IN_WORLD`] = (250, −250, 0), plate 12 mm
//!   thick, three presses at (−100, −100), (100, −100), (−100, 100) mm on it.
//! - **Sites**: 32 random tool poses (tool down, roll and pitch within ±10°,
//!   yaw within ±90°), 264–1223 mm from the world origin, on the table up to
//!   400 mm high, kept only if both arms' nominal models reach them and
//!   every point 30 mm away along a world axis (so that an imperfect
//!   registration still sends the tool somewhere reachable).
//! - **Verification seats**: the six seats of Tables II–III, tool down.
//!
//! ## Error parameters (one cell for every method)
//! Chosen from the workcell note's Monte Carlo (§4) so that the paper's
//! magnitudes come out; nothing depends on the registration method.
//!
//! | | R1 (iiwa 14, nominal model) | R2 (UR10e, factory-calibrated) |
//! |---|---|---|
//! | link lengths/offsets σ | 0.5 mm | 0.2 mm |
//! | twists σ | 0.05° | 0.02° |
//! | joint zeros σ | 0.7° every joint | 0.1° (joints 1–3), 0.3° (wrist joints 4–6) |
//! | stiffness | 6e3 N·m/rad | 5e4 N·m/rad |
//! | payload | 1 kg | 1 kg |
//! | encoder | 20 bit | 20 bit |
//! | repeatability | 0.15 mm | 0.05 mm |
//!
//! Why: an iiwa running its nominal model is ~10 mm off (MUKCa,
//! arXiv:2503.12584), which the workcell note's Monte Carlo reaches at
//! σθ ≈ 0.6°; the paper's 1.5° orientation error asks for a little more
//! (0.7°: seven joints' zero errors add up in the tool's orientation), and the
//! soft joints (the iiwa has a torque sensor in each) make the error grow with
//! reach through gravity sag. A factory-calibrated UR is 1–2 mm off its nominal
//! DH (ur-analytic-ik issue 14), plus ~1 mm of sag; the paper's R2 shows 0.8°
//! of orientation error at only ~3 mm, which is what zero errors on the wrist
//! joints give (short levers: orientation without much position). The
//! parameters were chosen on the mean over nine seeds, not on the committed
//! seed. Acquisition: docking clearance 0.15 mm with a seating bias of up to
//! 0.1 mm over 10 mm of engagement; the operator's push along the travel into
//! each hand-guided seat reports the tip 0.8 mm beyond it (the collar's
//! 0.15 mm clearance taken up on the far side, plus 0.65 mm of probe bending:
//! a 100 mm steel probe of 5 mm diameter is a cantilever of compliance
//! `l³/(3EI)` = 0.052 mm/N, pushed with about 12.5 N); the seats of a case
//! are visited in order p1, p2, p3, starting from over the robot's base, the
//! same way in both hand-guided cases, so the push is shared by them (and the
//! verification seats, inserted under force control along their axis, get
//! none); CoP presses of 20 N with 4 N·mm and 0.05 N of noise on the averaged
//! reading, a 0.1 mm plate tolerance, and the plate placed within 0.5 mm per
//! axis and 0.2° about its normal of where the drawing puts it (an error of
//! its own, independent of the seats'); motion capture 0.5 mm and 0.5° (the
//! paper).
//!
//! ## Randomness
//! One [`ChaCha8Rng`] stream per purpose, all from the one seed, so a change
//! in one draw does not move the others.

use std::f64::consts::FRAC_1_SQRT_2;

use framereg_core::pose::Pose;
use framereg_core::{Isometry3, Point3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::acquisition::cop::{BuiltPlate, CopPlate};
use crate::acquisition::docking::SeatDocking;
use crate::acquisition::mocap::MotionCapture;
use crate::cell::SimulatedRobot;
use crate::error::SimError;
use crate::layout::{CellLayout, RobotPlacement, SeatCase, SiteRegion};
use crate::robots::{iiwa14, ur10e};
use crate::sampling::uniform;
use crate::scenario::{
    LabelledPair, RegistrationCase, RobotRecord, Scenario, SiteRecord, VerificationRecord,
};
use crate::true_robot::{ErrorBudget, ErrorScales, TrueRobot};

/// The seed of the committed `paper` data set.
pub const DEFAULT_SEED: u64 = 20_240_601;
/// Both robots' base origin in the world, mm.
pub const BASE_IN_WORLD: [f64; 3] = [612.5, 12.5, 0.0];
/// R2's base rotation about world Z, degrees.
pub const R2_YAW_DEG: f64 = 45.0;
/// The force plate's sensor origin in the world, mm (axes aligned).
pub const PLATE_IN_WORLD: [f64; 3] = [250.0, -250.0, 0.0];
/// The three presses on the plate, sensor frame (x, y), mm: p1 at the right
/// angle.
pub const PLATE_PRESSES: [[f64; 2]; 3] = [[-100.0, -100.0], [100.0, -100.0], [-100.0, 100.0]];
/// Seat height above the table, mm.
pub const SEAT_HEIGHT_MM: f64 = 10.0;
/// Number of evaluation sites.
pub const SITE_COUNT: usize = 32;
/// The sites' range of distance from the world origin, mm.
pub const SITE_DISTANCE_MM: [f64; 2] = [264.0, 1223.0];
/// The six verification seats of Tables II–III: x, y, z (mm), roll, pitch,
/// yaw (degrees).
pub const VERIFICATION_SEATS: [[f64; 6]; 6] = [
    [50.0, -400.0, 10.0, 180.0, 0.0, 0.0],
    [575.0, -525.0, 10.0, 180.0, 0.0, 0.0],
    [1175.0, -400.0, 10.0, 180.0, 0.0, 0.0],
    [1175.0, 425.0, 10.0, 180.0, 0.0, 0.0],
    [575.0, 550.0, 10.0, 180.0, 0.0, 0.0],
    [50.0, 425.0, 10.0, 180.0, 0.0, 0.0],
];

/// Draw streams (one per purpose).
mod stream {
    pub const ROBOT: u64 = 1;
    pub const PLATE: u64 = 3;
    pub const SITES: u64 = 4;
    pub const ACQUIRE: u64 = 10;
    pub const MEASURE: u64 = 20;
}

/// The draw stream `stream` of `seed`.
pub(crate) fn rng(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
}

fn triangle(leg_mm: f64) -> [Point3; 3] {
    let d = leg_mm * FRAC_1_SQRT_2;
    [
        Point3::new(0.0, 0.0, SEAT_HEIGHT_MM),
        Point3::new(d, d, SEAT_HEIGHT_MM),
        Point3::new(d, -d, SEAT_HEIGHT_MM),
    ]
}

/// The Short Hand seats (150 mm legs), world frame: p1 at the right angle.
pub fn short_hand_seats() -> [Point3; 3] {
    triangle(150.0)
}

/// The Long Hand seats (300 mm legs), world frame: p1 at the right angle.
pub fn long_hand_seats() -> [Point3; 3] {
    triangle(300.0)
}

/// R1's error budget (see the module docs).
pub fn r1_budget() -> ErrorBudget {
    ErrorBudget {
        link_std_mm: 0.5,
        twist_std_deg: 0.05,
        joint_zero_std_deg: vec![0.7],
        stiffness_nm_per_rad: vec![6e3],
        payload_kg: 1.0,
        encoder_bits: 20,
        repeatability_mm: 0.15,
    }
}

/// R2's error budget (see the module docs).
pub fn r2_budget() -> ErrorBudget {
    ErrorBudget {
        link_std_mm: 0.2,
        twist_std_deg: 0.02,
        joint_zero_std_deg: vec![0.1, 0.1, 0.1, 0.3, 0.3, 0.3],
        stiffness_nm_per_rad: vec![5e4],
        payload_kg: 1.0,
        encoder_bits: 20,
        repeatability_mm: 0.05,
    }
}

/// The docking model of the seats.
pub fn docking() -> SeatDocking {
    SeatDocking {
        radial_clearance_mm: 0.15,
        seating_bias_mm: 0.1,
        engagement_mm: 10.0,
        push_bias_mm: 0.8,
    }
}

/// The force plate.
pub fn plate() -> CopPlate {
    CopPlate {
        world_from_sensor: Isometry3::translation(
            PLATE_IN_WORLD[0],
            PLATE_IN_WORLD[1],
            PLATE_IN_WORLD[2],
        ),
        thickness_mm: 12.0,
        thickness_std_mm: 0.1,
        press_force_n: 20.0,
        force_std_n: 0.05,
        moment_std_nmm: 4.0,
        placement_std_mm: 0.5,
        placement_std_deg: 0.2,
    }
}

/// The paper's two arms on one base position: R1 (the 7-DoF iiwa) aligned with
/// the world, R2 (the 6-DoF UR10e) turned `r2_yaw_deg` about world Z, each with
/// its error budget.
pub(crate) fn paper_arms(base: Vector3, r2_yaw_deg: f64) -> Vec<RobotPlacement> {
    vec![
        RobotPlacement {
            id: "r1",
            arm: iiwa14(),
            budget: r1_budget(),
            world_from_robot: Isometry3::from_parts(base.into(), UnitQuaternion::identity()),
        },
        RobotPlacement {
            id: "r2",
            arm: ur10e(),
            budget: r2_budget(),
            world_from_robot: Isometry3::new(base, Vector3::z() * r2_yaw_deg.to_radians()),
        },
    ]
}

impl CellLayout {
    /// The paper's cell (see the module docs).
    ///
    /// ```
    /// let layout = framereg_sim::layout::CellLayout::paper();
    /// assert_eq!(layout.robots[1].id, "r2");
    /// assert_eq!(layout.seat_cases[0].case, "short_hand");
    /// ```
    pub fn paper() -> Self {
        Self {
            robots: paper_arms(Vector3::from(BASE_IN_WORLD), R2_YAW_DEG),
            seat_cases: vec![
                SeatCase {
                    case: "short_hand",
                    seats: short_hand_seats().to_vec(),
                },
                SeatCase {
                    case: "long_hand",
                    seats: long_hand_seats().to_vec(),
                },
            ],
            plate_in_world: Some(plate().world_from_sensor),
            sites: SiteRegion {
                count: SITE_COUNT,
                x: [-300.0, 1300.0],
                y: [-900.0, 900.0],
                z: [SEAT_HEIGHT_MM, 400.0],
                centre: [0.0; 3],
                distance: SITE_DISTANCE_MM,
            },
            verification_seats: VERIFICATION_SEATS.to_vec(),
            description: "The NIST two-arm cell (Marvel & Van Wyk): R1 a 7-DoF LBR iiwa 14 on \
                          its nominal model, R2 a factory-calibrated 6-DoF UR10e; Short Hand, \
                          Long Hand and CoP registrations; 32 evaluation sites measured by \
                          motion capture; the six verification seats of Tables II-III."
                .to_string(),
        }
    }
}

/// A hand-guided cell as built for one seed: the robots, the plate, the
/// sites. The paper's by [`build`](Self::build), any [`CellLayout`] by
/// [`build_layout`](Self::build_layout).
#[derive(Debug, Clone, PartialEq)]
pub struct PaperCell {
    /// The seed.
    pub seed: u64,
    /// The layout it was built from.
    pub layout: CellLayout,
    /// The robots in layout order (the paper's: R1 (iiwa), R2 (UR10e)).
    pub robots: Vec<SimulatedRobot>,
    /// The seat docking model.
    pub docking: SeatDocking,
    /// The force plate as built.
    pub plate: BuiltPlate,
    /// The motion capture system.
    pub mocap: MotionCapture,
    /// The evaluation sites' world poses.
    pub site_targets: Vec<Isometry3>,
}

impl PaperCell {
    /// Builds the cell for `seed`: draws both robots, the plate and the sites.
    ///
    /// ```
    /// let cell = framereg_sim::paper::PaperCell::build(1)?;
    /// assert_eq!(cell.site_targets.len(), 32);
    /// # Ok::<(), framereg_sim::SimError>(())
    /// ```
    ///
    /// # Errors
    /// Not enough reachable sites (a layout bug, not a seed's bad luck).
    pub fn build(seed: u64) -> Result<Self, SimError> {
        Self::build_with(seed, ErrorScales::ALL)
    }

    /// As [`build`](Self::build) with every robot error source scaled.
    ///
    /// # Errors
    /// As [`build`](Self::build).
    pub fn build_with(seed: u64, scales: ErrorScales) -> Result<Self, SimError> {
        Self::build_layout(seed, scales, CellLayout::paper())
    }

    /// Builds the cell `layout` for `seed`, every robot error source scaled
    /// by `scales`: draws the robots (in layout order), the plate and the
    /// sites.
    ///
    /// ```
    /// use framereg_sim::layout::CellLayout;
    /// use framereg_sim::paper::PaperCell;
    /// use framereg_sim::true_robot::ErrorScales;
    /// let cell = PaperCell::build_layout(1, ErrorScales::ALL, CellLayout::paper())?;
    /// assert_eq!(cell, PaperCell::build(1)?);
    /// # Ok::<(), framereg_sim::SimError>(())
    /// ```
    ///
    /// # Errors
    /// As [`build`](Self::build).
    pub fn build_layout(
        seed: u64,
        scales: ErrorScales,
        layout: CellLayout,
    ) -> Result<Self, SimError> {
        let mut robot_rng = rng(seed, stream::ROBOT);
        let robots: Vec<SimulatedRobot> = layout
            .robots
            .iter()
            .map(|p| {
                SimulatedRobot::new(
                    p.id,
                    p.world_from_robot,
                    TrueRobot::sample(p.arm.clone(), &p.budget, scales, &mut robot_rng),
                )
            })
            .collect();
        let mut plate_model = plate();
        if let Some(world_from_sensor) = layout.plate_in_world {
            plate_model.world_from_sensor = world_from_sensor;
        }
        let plate = plate_model.build(&mut rng(seed, stream::PLATE));
        let site_targets = draw_sites(&robots, &layout.sites, &mut rng(seed, stream::SITES))?;
        Ok(Self {
            seed,
            layout,
            robots,
            docking: docking(),
            plate,
            mocap: MotionCapture::PAPER,
            site_targets,
        })
    }

    /// The three presses on the plate, as robot `robot`'s `cop` case.
    fn push_cop_case(
        &self,
        robot: &SimulatedRobot,
        acquire: &mut ChaCha8Rng,
        cases: &mut Vec<RegistrationCase>,
    ) -> Result<(), SimError> {
        let mut pairs = Vec::new();
        for (i, [x, y]) in PLATE_PRESSES.iter().enumerate() {
            let contact = self.plate.contact_in_world(*x, *y);
            let guided = robot.guide_to(&robot.natural_tool_down_at(&contact))?;
            let press = self.plate.press(*x, *y, acquire)?;
            pairs.push(LabelledPair {
                label: format!("press_{}", i + 1),
                source: Point3::from(guided.reported_in_robot.translation.vector),
                target: press.measured_point_in_world,
            });
        }
        cases.push(RegistrationCase {
            robot: robot.id.clone(),
            case: "cop".to_string(),
            acquisition: "force_plate_cop".to_string(),
            pairs,
        });
        Ok(())
    }

    /// The scenario: every acquisition and measurement drawn.
    ///
    /// # Errors
    /// A seat or press out of reach (a layout bug).
    pub fn scenario(&self) -> Result<Scenario, SimError> {
        let mut robots = Vec::new();
        let mut cases = Vec::new();
        let mut sites = Vec::new();
        let mut verification = Vec::new();
        for (k, robot) in self.robots.iter().enumerate() {
            let mut acquire = rng(self.seed, stream::ACQUIRE + k as u64);
            let mut measure = rng(self.seed, stream::MEASURE + k as u64);
            robots.push(RobotRecord {
                id: robot.id.clone(),
                model: robot.robot.nominal.name.clone(),
                world_from_robot: robot.world_from_robot,
                budget: self.layout.robots[k].budget.clone(),
            });
            for SeatCase { case, seats } in &self.layout.seat_cases {
                let mut pairs = Vec::new();
                let mut from = robot.base_in_world();
                for (i, seat) in seats.iter().enumerate() {
                    let docked = robot.dock_from(
                        &robot.natural_tool_down_at(seat),
                        &from,
                        &self.docking,
                        &mut acquire,
                    )?;
                    from = *seat;
                    pairs.push(LabelledPair {
                        label: format!("seat_{}", i + 1),
                        source: Point3::from(docked.reported_in_robot.translation.vector),
                        target: *seat,
                    });
                }
                cases.push(RegistrationCase {
                    robot: robot.id.clone(),
                    case: (*case).to_string(),
                    acquisition: "hand_guided_seat".to_string(),
                    pairs,
                });
            }
            if self.layout.plate_in_world.is_some() {
                self.push_cop_case(robot, &mut acquire, &mut cases)?;
            }
            let robot_from_world = robot.world_from_robot.inverse();
            for (i, target) in self.site_targets.iter().enumerate() {
                let commanded = robot_from_world * target;
                let reached = robot.command(&commanded, &mut measure)?;
                sites.push(SiteRecord {
                    robot: robot.id.clone(),
                    index: i + 1,
                    target_in_world: *target,
                    commanded_in_robot: commanded,
                    true_in_world: reached,
                    measured_in_world: self.mocap.measure(&reached, &mut measure),
                });
            }
            for (i, seat) in self.layout.verification_seats.iter().enumerate() {
                let nominal = *Pose::from_xyz_rpy_deg(
                    [seat[0], seat[1], seat[2]],
                    [seat[3], seat[4], seat[5]],
                )
                .as_isometry();
                // Inserted under force control along the seat's axis (the
                // paper), not hand-guided: no push across it.
                let docked = robot.dock(&nominal, &self.docking, &mut acquire)?;
                verification.push(VerificationRecord {
                    robot: robot.id.clone(),
                    index: i + 1,
                    nominal_in_world: nominal,
                    reported_in_robot: docked.reported_in_robot,
                });
            }
        }
        Ok(Scenario {
            name: "paper".to_string(),
            description: self.layout.description.clone(),
            seed: self.seed,
            unit: "mm".to_string(),
            robots,
            cases,
            sites,
            verification,
            extra_metadata: serde_json::Map::new(),
        })
    }
}

/// The `paper` scenario for `seed` (the committed data set uses
/// [`DEFAULT_SEED`]).
///
/// ```
/// let scenario = framereg_sim::paper::scenario(framereg_sim::paper::DEFAULT_SEED)?;
/// assert_eq!(scenario.cases.len(), 6);
/// assert_eq!(scenario.sites.len(), 64);
/// # Ok::<(), framereg_sim::SimError>(())
/// ```
///
/// # Errors
/// As [`PaperCell::build`] and [`PaperCell::scenario`].
pub fn scenario(seed: u64) -> Result<Scenario, SimError> {
    PaperCell::build(seed)?.scenario()
}

/// How far every site may move and stay reachable by both arms, mm.
pub const SITE_REACH_MARGIN_MM: f64 = 30.0;

/// Most candidate poses drawn for the sites.
const MAX_SITE_DRAWS: usize = 20_000;

pub(crate) fn draw_sites(
    robots: &[SimulatedRobot],
    region: &SiteRegion,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<Isometry3>, SimError> {
    let mut sites = Vec::with_capacity(region.count);
    let mut tries = 0;
    while sites.len() < region.count {
        if tries == MAX_SITE_DRAWS {
            return Err(SimError::TooFewSites {
                found: sites.len(),
                wanted: region.count,
                tries,
            });
        }
        tries += 1;
        let p = [
            uniform(rng, region.x[0], region.x[1]),
            uniform(rng, region.y[0], region.y[1]),
            uniform(rng, region.z[0], region.z[1]),
        ];
        let rpy = [
            180.0 + uniform(rng, -10.0, 10.0),
            uniform(rng, -10.0, 10.0),
            uniform(rng, -90.0, 90.0),
        ];
        if !region.keeps(&Vector3::from(p)) {
            continue;
        }
        let target = *Pose::from_xyz_rpy_deg(p, rpy).as_isometry();
        let reachable = reachable_with_margin(robots, &target);
        if reachable {
            sites.push(target);
        }
    }
    Ok(sites)
}

/// Whether every robot's nominal model reaches `target` and every pose
/// [`SITE_REACH_MARGIN_MM`] away from it along a world axis, so that an
/// imperfect registration still sends the tool somewhere reachable.
pub fn reachable_with_margin(robots: &[SimulatedRobot], target: &Isometry3) -> bool {
    robots.iter().all(|r| {
        let robot_from_world = r.world_from_robot.inverse();
        std::iter::once(Vector3::zeros())
            .chain((0..3).flat_map(|axis| {
                [-1.0, 1.0].map(|sign| Vector3::ith(axis, sign * SITE_REACH_MARGIN_MM))
            }))
            .all(|shift| {
                let moved = Isometry3::from_parts(
                    (target.translation.vector + shift).into(),
                    target.rotation,
                );
                r.plan(&(robot_from_world * moved)).is_ok()
            })
    })
}
