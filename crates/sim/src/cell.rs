//! [`SimulatedRobot`]: a [`TrueRobot`] placed in the world, and what the cell's
//! procedures do with it: command a pose, dock into a seat, press on a plate.
//!
//! The controller always plans with the nominal model: commanding
//! `robot_from_tool` solves the nominal inverse kinematics (seeded facing the
//! target, see [`crate::robots::seed_towards`]) and the tool goes where the
//! true robot puts those joints. Hand-guiding does the opposite: the tool is
//! physically in the seat, and the controller reports the nominal pose of the
//! joints that put it there ([`TrueRobot::joints_for_true_pose`]).

use serde::{Deserialize, Serialize};

use framereg_core::{Isometry3, Point3, UnitQuaternion, Vector3};
use rand::Rng;

use crate::acquisition::docking::SeatDocking;
use crate::error::SimError;
use crate::ik::IkSolver;
use crate::robots::{locked_joints, seed_towards};
use crate::true_robot::TrueRobot;

/// A robot in the cell: an id, its true placement, its true self.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulatedRobot {
    /// Short id used in files (`"r1"`).
    pub id: String,
    /// The truth the registration estimates, `H(N←R)`.
    pub world_from_robot: Isometry3,
    /// The robot as built.
    pub robot: TrueRobot,
}

/// What a hand-guided docking or a press gives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Guided {
    /// The tool pose the controller reports, robot base frame.
    pub reported_in_robot: Isometry3,
    /// Where the tool really is, world frame.
    pub true_in_world: Isometry3,
}

impl SimulatedRobot {
    /// A robot placed at `world_from_robot`.
    ///
    /// ```
    /// use framereg_core::Isometry3;
    /// use framereg_sim::cell::SimulatedRobot;
    /// use framereg_sim::robots::ur10e;
    /// use framereg_sim::true_robot::{ErrorBudget, ErrorScales, TrueRobot};
    /// use rand::SeedableRng;
    /// let budget = ErrorBudget::new(0.3, 0.03, vec![0.2], vec![1e5], 1.0, 20, 0.05)?;
    /// let robot = TrueRobot::sample(ur10e(), &budget, ErrorScales::ALL, &mut rand_chacha::ChaCha8Rng::seed_from_u64(1));
    /// let r2 = SimulatedRobot::new("r2", Isometry3::translation(600.0, 0.0, 0.0), robot);
    /// assert_eq!(r2.id, "r2");
    /// # Ok::<(), framereg_sim::SimError>(())
    /// ```
    pub fn new(id: &str, world_from_robot: Isometry3, robot: TrueRobot) -> Self {
        Self {
            id: id.to_string(),
            world_from_robot,
            robot,
        }
    }

    /// The nominal joints for a commanded `robot_from_tool`.
    ///
    /// # Errors
    /// The pose is unreachable or outside a joint limit.
    pub fn plan(&self, robot_from_tool: &Isometry3) -> Result<Vec<f64>, SimError> {
        let arm = &self.robot.nominal;
        let p = robot_from_tool.translation.vector;
        IkSolver::new().solve(
            arm,
            robot_from_tool,
            &seed_towards(arm, p.x, p.y),
            &locked_joints(arm),
        )
    }

    /// Commands `robot_from_tool` (robot base frame); returns where the tool
    /// really goes, world frame (this move's encoder and repeatability errors
    /// drawn from `rng`).
    ///
    /// # Errors
    /// As [`plan`](Self::plan).
    pub fn command<R: Rng + ?Sized>(
        &self,
        robot_from_tool: &Isometry3,
        rng: &mut R,
    ) -> Result<Isometry3, SimError> {
        let q = self.plan(robot_from_tool)?;
        Ok(self.world_from_robot * self.robot.true_tool_pose(&q, rng)?)
    }

    /// The tool guided by hand to the true world pose `world_from_tool`: what
    /// the controller reports (robot frame).
    ///
    /// # Errors
    /// The pose is out of reach.
    pub fn guide_to(&self, world_from_tool: &Isometry3) -> Result<Guided, SimError> {
        let arm = &self.robot.nominal;
        let robot_from_tool = self.world_from_robot.inverse() * world_from_tool;
        let p = robot_from_tool.translation.vector;
        let q = self.robot.joints_for_true_pose(
            &robot_from_tool,
            &seed_towards(arm, p.x, p.y),
            &locked_joints(arm),
        )?;
        Ok(Guided {
            reported_in_robot: self.robot.reported_pose(&q)?,
            true_in_world: *world_from_tool,
        })
    }

    /// The tool pointing straight down at `point_in_world`, turned about its
    /// axis the way the arm's seed configuration for that point turns it: the
    /// pose an operator guides a round probe into a round seat with, since the
    /// seat leaves that rotation free.
    pub fn natural_tool_down_at(&self, point_in_world: &Point3) -> Isometry3 {
        let arm = &self.robot.nominal;
        let in_robot = self.world_from_robot.inverse() * point_in_world;
        let seed = seed_towards(arm, in_robot.x, in_robot.y);
        let seed_pose = arm.forward_unchecked(&seed);
        let down = tool_down_at(&in_robot);
        // Keep the seed's heading about the vertical, and its exact tool-down tilt.
        let heading = seed_pose.rotation * Vector3::x();
        let yaw = heading.y.atan2(heading.x);
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * down.rotation;
        self.world_from_robot * Isometry3::from_parts(down.translation, rotation)
    }

    /// Hand-guided docking into the seat at `world_from_seat`.
    ///
    /// # Errors
    /// The seat is out of reach.
    pub fn dock<R: Rng + ?Sized>(
        &self,
        world_from_seat: &Isometry3,
        docking: &SeatDocking,
        rng: &mut R,
    ) -> Result<Guided, SimError> {
        self.guide_to(&(world_from_seat * docking.sample(rng)))
    }

    /// Hand-guided docking into the seat at `world_from_seat`, the operator
    /// coming from `from_in_world` (the previous seat, or the robot's base for
    /// a case's first seat): [`dock`](Self::dock) with the push along that
    /// travel ([`SeatDocking::sample_travelling`]).
    ///
    /// # Errors
    /// The seat is out of reach.
    pub fn dock_from<R: Rng + ?Sized>(
        &self,
        world_from_seat: &Isometry3,
        from_in_world: &Point3,
        docking: &SeatDocking,
        rng: &mut R,
    ) -> Result<Guided, SimError> {
        let travel_in_world = world_from_seat.translation.vector - from_in_world.coords;
        let travel_in_seat = world_from_seat.rotation.inverse() * travel_in_world;
        self.guide_to(&(world_from_seat * docking.sample_travelling(&travel_in_seat, rng)))
    }

    /// Where the operator starts a case from: the robot's base origin, world
    /// frame.
    pub fn base_in_world(&self) -> Point3 {
        Point3::from(self.world_from_robot.translation.vector)
    }
}

/// The tool pointing straight down (roll 180°) at a world point.
pub fn tool_down_at(point: &Point3) -> Isometry3 {
    framereg_core::pose::Pose::from_xyz_rpy_deg([point.x, point.y, point.z], [180.0, 0.0, 0.0])
        .as_isometry()
        .to_owned()
}
