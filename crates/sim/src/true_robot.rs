//! [`TrueRobot`]: where the tool really goes, for a robot whose controller
//! plans with the nominal model.
//!
//! ## The chain of errors (workcell note §4)
//! For a commanded joint vector `q` (what the controller servos its encoders
//! to):
//!
//! 1. **Encoder resolution**: the encoder reads `q`, the joint is anywhere in
//!    the count, `q + u`, `u` uniform in `±step/2` with `step = 2π / 2^bits`.
//! 2. **Repeatability**: a further normal joint error per move, sized so that
//!    the tool's spread at 1 m reach is the datasheet repeatability.
//! 3. **Joint zero offsets**: the physical angle is `q + u + δθ0` (the
//!    encoder's zero is off by a fixed `δθ0` per joint).
//! 4. **Compliance**: the joints give under the torque of gravity on the links
//!    and payload, `Δq = τ_g / K` (N·m over N·m/rad).
//! 5. **Geometry**: the true DH table differs from the nominal one by normal
//!    link length/offset errors (`a`, `d`) and twist errors (`α`).
//!
//! The tool is at `true_arm.forward(q + u + δθ0 + Δq)`; the controller reports
//! `nominal.forward(q)`.
//!
//! ## Switching and scaling
//! [`ErrorBudget`] holds the size of each source (the workcell note's sigmas);
//! [`ErrorScales`] multiplies each one (0 switches it off). The random numbers
//! are drawn as standard normals *before* scaling and in a fixed order, so a
//! study that scales one source sees the same robot otherwise.

use serde::{Deserialize, Serialize};

use framereg_core::Isometry3;
use rand::Rng;

use crate::arm::SerialArm;
use crate::error::{SimError, require_non_negative, require_positive};
use crate::ik::{IkSolver, pose_error};
use crate::sampling::{standard_normal, uniform};

/// The sizes of a robot's error sources.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ErrorBudget {
    /// Standard deviation of each link length `a_i` and offset `d_i`, mm.
    pub link_std_mm: f64,
    /// Standard deviation of each twist `α_i`, degrees.
    pub twist_std_deg: f64,
    /// Standard deviation of each joint zero offset, degrees, per joint (the
    /// list is cycled if shorter than the arm).
    pub joint_zero_std_deg: Vec<f64>,
    /// Joint stiffness, N·m/rad, per joint (cycled like `joint_zero_std_deg`).
    pub stiffness_nm_per_rad: Vec<f64>,
    /// Payload at the tool point, kg.
    pub payload_kg: f64,
    /// Encoder resolution, bits per revolution.
    pub encoder_bits: u32,
    /// Datasheet pose repeatability (ISO 9283), mm.
    pub repeatability_mm: f64,
}

impl ErrorBudget {
    /// A budget, checked: every size finite and `>= 0`, stiffnesses `> 0`,
    /// encoder bits in 8..=32.
    ///
    /// ```
    /// use framereg_sim::true_robot::ErrorBudget;
    /// let budget = ErrorBudget::new(0.3, 0.03, vec![0.2], vec![1e5], 1.0, 20, 0.05)?;
    /// assert_eq!(budget.encoder_bits, 20);
    /// assert!(ErrorBudget::new(-1.0, 0.03, vec![0.2], vec![1e5], 1.0, 20, 0.05).is_err());
    /// # Ok::<(), framereg_sim::SimError>(())
    /// ```
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        link_std_mm: f64,
        twist_std_deg: f64,
        joint_zero_std_deg: Vec<f64>,
        stiffness_nm_per_rad: Vec<f64>,
        payload_kg: f64,
        encoder_bits: u32,
        repeatability_mm: f64,
    ) -> Result<Self, SimError> {
        require_non_negative("link_std_mm", link_std_mm)?;
        require_non_negative("twist_std_deg", twist_std_deg)?;
        if joint_zero_std_deg.is_empty() || stiffness_nm_per_rad.is_empty() {
            return Err(SimError::InvalidParameter {
                name: "joint_zero_std_deg / stiffness_nm_per_rad",
                value: 0.0,
                requirement: "need at least one value",
            });
        }
        for &s in &joint_zero_std_deg {
            require_non_negative("joint_zero_std_deg", s)?;
        }
        for &k in &stiffness_nm_per_rad {
            require_positive("stiffness_nm_per_rad", k)?;
        }
        require_non_negative("payload_kg", payload_kg)?;
        require_non_negative("repeatability_mm", repeatability_mm)?;
        if !(8..=32).contains(&encoder_bits) {
            return Err(SimError::InvalidParameter {
                name: "encoder_bits",
                value: f64::from(encoder_bits),
                requirement: "must be in 8..=32",
            });
        }
        Ok(Self {
            link_std_mm,
            twist_std_deg,
            joint_zero_std_deg,
            stiffness_nm_per_rad,
            payload_kg,
            encoder_bits,
            repeatability_mm,
        })
    }

    /// The encoder step, rad.
    pub fn encoder_step(&self) -> f64 {
        std::f64::consts::TAU / 2f64.powi(self.encoder_bits as i32)
    }
}

/// A factor per error source; 1 is the budget, 0 switches the source off.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ErrorScales {
    /// Link lengths, offsets and twists.
    pub geometry: f64,
    /// Joint zero offsets.
    pub joint_zero: f64,
    /// Gravity compliance.
    pub compliance: f64,
    /// Encoder quantisation.
    pub encoder: f64,
    /// Repeatability.
    pub repeatability: f64,
}

impl ErrorScales {
    /// Every source at its budget.
    pub const ALL: Self = Self {
        geometry: 1.0,
        joint_zero: 1.0,
        compliance: 1.0,
        encoder: 1.0,
        repeatability: 1.0,
    };
    /// Every source off: the true robot is the nominal one.
    pub const NONE: Self = Self {
        geometry: 0.0,
        joint_zero: 0.0,
        compliance: 0.0,
        encoder: 0.0,
        repeatability: 0.0,
    };
}

impl Default for ErrorScales {
    fn default() -> Self {
        Self::ALL
    }
}

/// A robot as built: the nominal model its controller plans with, the true
/// geometry, and the per-move error sources.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrueRobot {
    /// What the controller believes.
    pub nominal: SerialArm,
    /// The true geometry (link errors applied; joint zeros kept apart).
    pub actual: SerialArm,
    /// The fixed zero offset of each joint, rad.
    pub joint_zero_offsets: Vec<f64>,
    /// Stiffness per joint, N·m/rad.
    pub stiffness: Vec<f64>,
    /// Payload, kg.
    pub payload_kg: f64,
    /// Compliance factor (0 = rigid).
    pub compliance_scale: f64,
    /// Encoder step, rad (0 = perfect).
    pub encoder_step: f64,
    /// Per-joint repeatability standard deviation, rad (0 = perfect).
    pub repeatability_rad: f64,
}

/// Rounds of the fixed-point iteration in [`TrueRobot::joints_for_true_pose`].
const FIXED_POINT_ITERATIONS: usize = 30;

/// Reach at which the datasheet repeatability is quoted, mm.
const REPEATABILITY_REACH_MM: f64 = 1000.0;

impl TrueRobot {
    /// Draws a robot from a nominal model, a budget and the scales.
    ///
    /// ```
    /// use framereg_sim::robots::{home, ur10e};
    /// use framereg_sim::true_robot::{ErrorBudget, ErrorScales, TrueRobot};
    /// use rand::SeedableRng;
    ///
    /// let budget = ErrorBudget::new(0.3, 0.03, vec![0.2], vec![1e5], 1.0, 20, 0.05)?;
    /// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    /// let robot = TrueRobot::sample(ur10e(), &budget, ErrorScales::NONE, &mut rng);
    /// let q = home(&robot.nominal);
    /// // With every source off the tool goes exactly where the controller says.
    /// let truth = robot.true_tool_pose(&q, &mut rng)?;
    /// assert!((truth.translation.vector - robot.nominal.forward(&q)?.translation.vector).norm() < 1e-9);
    /// # Ok::<(), framereg_sim::SimError>(())
    /// ```
    pub fn sample<R: Rng + ?Sized>(
        nominal: SerialArm,
        budget: &ErrorBudget,
        scales: ErrorScales,
        rng: &mut R,
    ) -> Self {
        let mut actual = nominal.clone();
        let link = budget.link_std_mm * scales.geometry;
        let twist = budget.twist_std_deg.to_radians() * scales.geometry;
        for joint in &mut actual.joints {
            joint.a += link * standard_normal(rng);
            joint.d += link * standard_normal(rng);
            joint.alpha += twist * standard_normal(rng);
        }
        let n = nominal.dof();
        let cycle = |values: &[f64], i: usize| values[i % values.len()];
        let joint_zero_offsets = (0..n)
            .map(|i| {
                cycle(&budget.joint_zero_std_deg, i).to_radians()
                    * scales.joint_zero
                    * standard_normal(rng)
            })
            .collect();
        let stiffness = (0..n)
            .map(|i| cycle(&budget.stiffness_nm_per_rad, i))
            .collect();
        Self {
            nominal,
            actual,
            joint_zero_offsets,
            stiffness,
            payload_kg: budget.payload_kg,
            compliance_scale: scales.compliance,
            encoder_step: budget.encoder_step() * scales.encoder,
            repeatability_rad: budget.repeatability_mm / REPEATABILITY_REACH_MM
                * scales.repeatability,
        }
    }

    /// The physical joint angles before compliance for the commanded `q`:
    /// `q + u + δθ0` with this move's encoder and repeatability draws.
    fn physical_joints<R: Rng + ?Sized>(&self, q: &[f64], rng: &mut R) -> Vec<f64> {
        q.iter()
            .zip(&self.joint_zero_offsets)
            .map(|(&angle, &zero)| {
                let quantisation = uniform(rng, -0.5, 0.5) * self.encoder_step;
                let repeat = self.repeatability_rad * standard_normal(rng);
                angle + quantisation + repeat + zero
            })
            .collect()
    }

    /// The deflection of each joint under gravity at the physical angles, rad.
    pub fn compliance_deflection(&self, physical: &[f64]) -> Vec<f64> {
        if self.compliance_scale == 0.0 {
            return vec![0.0; physical.len()];
        }
        self.actual
            .gravity_torques_unchecked(physical, self.payload_kg)
            .iter()
            .zip(&self.stiffness)
            .map(|(tau, k)| self.compliance_scale * tau / k)
            .collect()
    }

    /// Where the tool really is (robot base frame) when the controller holds
    /// the commanded joints `q`; each call draws this move's encoder and
    /// repeatability errors.
    ///
    /// # Errors
    /// A bad joint vector.
    pub fn true_tool_pose<R: Rng + ?Sized>(
        &self,
        q: &[f64],
        rng: &mut R,
    ) -> Result<Isometry3, SimError> {
        self.nominal.check(q)?;
        let physical = self.physical_joints(q, rng);
        Ok(self.deflected_pose(&physical))
    }

    fn deflected_pose(&self, physical: &[f64]) -> Isometry3 {
        let deflection = self.compliance_deflection(physical);
        let loaded: Vec<f64> = physical
            .iter()
            .zip(&deflection)
            .map(|(q, d)| q + d)
            .collect();
        self.actual.forward_unchecked(&loaded)
    }

    /// The tool pose the controller reports at the commanded joints (the
    /// nominal model), robot base frame.
    ///
    /// # Errors
    /// A bad joint vector.
    pub fn reported_pose(&self, q: &[f64]) -> Result<Isometry3, SimError> {
        self.nominal.forward(q)
    }

    /// The commanded joints that put the *true* tool at `base_from_tool`
    /// (without the per-move encoder and repeatability draws): what the
    /// encoders read when the tool is guided by hand into a seat at that pose.
    /// Found from the nominal inverse kinematics by the fixed-point iteration
    /// `q ← q + IK_N(target) − IK_N(true(q))`, carried out with the nominal
    /// Jacobian.
    ///
    /// # Errors
    /// The nominal inverse kinematics fails, or the iteration does not settle
    /// to 1e-6 mm.
    pub fn joints_for_true_pose(
        &self,
        base_from_tool: &Isometry3,
        seed: &[f64],
        locked: &[usize],
    ) -> Result<Vec<f64>, SimError> {
        let solver = IkSolver::new();
        let mut q = solver.solve(&self.nominal, base_from_tool, seed, locked)?;
        let mut residual = (f64::INFINITY, f64::INFINITY);
        for _ in 0..FIXED_POINT_ITERATIONS {
            let physical: Vec<f64> = q
                .iter()
                .zip(&self.joint_zero_offsets)
                .map(|(a, z)| a + z)
                .collect();
            let reached = self.deflected_pose(&physical);
            let (dr, dp) = pose_error(base_from_tool, &reached);
            residual = (dp.norm(), dr.norm().to_degrees());
            if dp.norm() < 1e-6 && dr.norm() < 1e-9 {
                return Ok(q);
            }
            // Where the nominal model is after the correction: its pose times
            // the remaining error.
            let nominal_now = self.nominal.forward_unchecked(&q);
            let corrected = Isometry3::from_parts(
                (nominal_now.translation.vector + dp).into(),
                framereg_core::UnitQuaternion::from_scaled_axis(dr) * nominal_now.rotation,
            );
            q = solver.solve(&self.nominal, &corrected, &q, locked)?;
        }
        let p = base_from_tool.translation.vector;
        Err(SimError::Unreachable {
            arm: self.nominal.name.clone(),
            x: p.x,
            y: p.y,
            z: p.z,
            residual_mm: residual.0,
            residual_deg: residual.1,
            iterations: FIXED_POINT_ITERATIONS,
        })
    }
}
