//! [`SerialArm`]: a revolute serial arm in standard (distal) Denavit–Hartenberg
//! form, its forward kinematics, geometric Jacobian and gravity torques.
//!
//! ## Convention
//! Joint `i` (1-based) moves frame `i` relative to frame `i − 1` by
//!
//! ```text
//! A_i(q_i) = Rz(θ_i) · Tz(d_i) · Tx(a_i) · Rx(α_i),   θ_i = q_i + θ0_i
//! ```
//!
//! (Denavit & Hartenberg 1955; Spong, Hutchinson & Vidyasagar, *Robot Modeling
//! and Control*, §3.2), so `base_from_flange = A_1 ⋯ A_n` and then the tool
//! offset: `base_from_tool = base_from_flange · flange_from_tool`. Joint `i`
//! turns about the z axis of frame `i − 1`. Lengths are millimetres, angles
//! radians.
//!
//! ## Jacobian
//! The geometric Jacobian in the base frame, columns per joint, rows in
//! framereg's tangent order `[ω, ν]`: for a revolute joint about the unit axis
//! `z` through the point `o`, `ω = z` and `ν = z × (p_tool − o)`
//! (Spong et al. §4.6).
//!
//! ## Gravity
//! Each link is a point mass at the midpoint of its two frame origins (a crude
//! but monotone stand-in for the published centres of mass), the payload a
//! point mass at the tool point. The torque gravity exerts about joint `i` is
//! `τ_i = z_{i−1} · Σ_{j ≥ i} (c_j − o_{i−1}) × m_j g` with `g = (0, 0, −9.81)`
//! m/s² in the base frame (the arm stands upright).

use serde::{Deserialize, Serialize};

use framereg_core::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use nalgebra::Matrix6xX;

use crate::error::SimError;

/// Standard gravity, m/s².
pub const GRAVITY: f64 = 9.81;

/// One revolute joint and the link after it, standard DH (mm, rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DhJoint {
    /// Link length `a_i` along `x_i`, mm.
    pub a: f64,
    /// Link twist `α_i` about `x_i`, rad.
    pub alpha: f64,
    /// Link offset `d_i` along `z_{i−1}`, mm.
    pub d: f64,
    /// Joint zero `θ0_i`, rad: the DH angle when the joint reads 0.
    pub theta_offset: f64,
    /// Symmetric joint limit, rad: the joint may move in `[−limit, limit]`.
    pub limit: f64,
    /// Mass of the link this joint moves, kg (a point at the link's midpoint).
    pub mass: f64,
}

impl DhJoint {
    /// A joint from its DH numbers (mm, rad), limit (rad) and link mass (kg),
    /// with a zero joint offset.
    ///
    /// ```
    /// use framereg_sim::arm::DhJoint;
    /// let j = DhJoint::new(-612.7, 0.0, 0.0, std::f64::consts::TAU, 13.051);
    /// assert_eq!(j.theta_offset, 0.0);
    /// ```
    pub fn new(a: f64, alpha: f64, d: f64, limit: f64, mass: f64) -> Self {
        Self {
            a,
            alpha,
            d,
            theta_offset: 0.0,
            limit,
            mass,
        }
    }

    /// `A_i(q) = Rz(q + θ0) Tz(d) Tx(a) Rx(α)` as an isometry.
    pub fn transform(&self, q: f64) -> Isometry3 {
        let theta = q + self.theta_offset;
        let (st, ct) = theta.sin_cos();
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta)
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), self.alpha);
        Isometry3::from_parts(
            Translation3::new(self.a * ct, self.a * st, self.d),
            rotation,
        )
    }
}

/// A revolute serial arm: its joints, its tool, its name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SerialArm {
    /// A name for messages and files (`"UR10e"`).
    pub name: String,
    /// The joints, base to flange.
    pub joints: Vec<DhJoint>,
    /// The tool centre point in the flange frame.
    pub flange_from_tool: Isometry3,
}

impl SerialArm {
    /// An arm from its joints and tool.
    ///
    /// ```
    /// use framereg_core::Isometry3;
    /// use framereg_sim::arm::{DhJoint, SerialArm};
    /// // A planar two-link arm, 300 mm + 200 mm.
    /// let arm = SerialArm::new(
    ///     "planar",
    ///     vec![DhJoint::new(300.0, 0.0, 0.0, 3.0, 1.0), DhJoint::new(200.0, 0.0, 0.0, 3.0, 1.0)],
    ///     Isometry3::identity(),
    /// );
    /// let tool = arm.forward(&[0.0, std::f64::consts::FRAC_PI_2])?;
    /// assert!((tool.translation.vector - nalgebra::Vector3::new(300.0, 200.0, 0.0)).norm() < 1e-9);
    /// # Ok::<(), framereg_sim::SimError>(())
    /// ```
    pub fn new(name: &str, joints: Vec<DhJoint>, flange_from_tool: Isometry3) -> Self {
        Self {
            name: name.to_string(),
            joints,
            flange_from_tool,
        }
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Checks the length and finiteness of a joint vector.
    ///
    /// # Errors
    /// [`SimError::JointCount`] or [`SimError::NonFiniteJoint`].
    pub fn check(&self, q: &[f64]) -> Result<(), SimError> {
        if q.len() != self.dof() {
            return Err(SimError::JointCount {
                arm: self.name.clone(),
                expected: self.dof(),
                found: q.len(),
            });
        }
        if let Some((i, &value)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(SimError::NonFiniteJoint {
                arm: self.name.clone(),
                joint: i + 1,
                value,
            });
        }
        Ok(())
    }

    /// `base_from_tool` at the joint vector `q` (rad).
    ///
    /// # Errors
    /// A joint vector of the wrong length or with a non-finite entry.
    pub fn forward(&self, q: &[f64]) -> Result<Isometry3, SimError> {
        self.check(q)?;
        Ok(self.forward_unchecked(q))
    }

    /// `base_from_flange · flange_from_tool` without checking `q` (the caller
    /// has; used in the inner loops).
    pub(crate) fn forward_unchecked(&self, q: &[f64]) -> Isometry3 {
        let mut pose = Isometry3::identity();
        for (joint, &angle) in self.joints.iter().zip(q) {
            pose *= joint.transform(angle);
        }
        pose * self.flange_from_tool
    }

    /// `base_from_frame_i` for `i = 0..=n` (frame 0 is the base, frame n the
    /// flange), then the tool as the last entry: `n + 2` poses.
    pub(crate) fn frames_unchecked(&self, q: &[f64]) -> Vec<Isometry3> {
        let mut frames = Vec::with_capacity(self.dof() + 2);
        let mut pose = Isometry3::identity();
        frames.push(pose);
        for (joint, &angle) in self.joints.iter().zip(q) {
            pose *= joint.transform(angle);
            frames.push(pose);
        }
        frames.push(pose * self.flange_from_tool);
        frames
    }

    /// The geometric Jacobian of the tool in the base frame (6 × n, rows
    /// `[ω, ν]`, ν in mm/rad).
    ///
    /// # Errors
    /// A bad joint vector, as [`forward`](Self::forward).
    pub fn jacobian(&self, q: &[f64]) -> Result<Matrix6xX<f64>, SimError> {
        self.check(q)?;
        Ok(self.jacobian_unchecked(q))
    }

    pub(crate) fn jacobian_unchecked(&self, q: &[f64]) -> Matrix6xX<f64> {
        let frames = self.frames_unchecked(q);
        let tool = frames[self.dof() + 1].translation.vector;
        let mut jacobian = Matrix6xX::zeros(self.dof());
        for i in 0..self.dof() {
            let axis = frames[i].rotation * Vector3::z();
            let lever = tool - frames[i].translation.vector;
            let linear = axis.cross(&lever);
            for r in 0..3 {
                jacobian[(r, i)] = axis[r];
                jacobian[(r + 3, i)] = linear[r];
            }
        }
        jacobian
    }

    /// The torque gravity exerts about each joint, N·m, with a payload of
    /// `payload_kg` at the tool point (see the module docs for the lumped-mass
    /// model).
    ///
    /// # Errors
    /// A bad joint vector, as [`forward`](Self::forward).
    pub fn gravity_torques(&self, q: &[f64], payload_kg: f64) -> Result<Vec<f64>, SimError> {
        self.check(q)?;
        Ok(self.gravity_torques_unchecked(q, payload_kg))
    }

    pub(crate) fn gravity_torques_unchecked(&self, q: &[f64], payload_kg: f64) -> Vec<f64> {
        let frames = self.frames_unchecked(q);
        let n = self.dof();
        // Point masses: link j between origins j and j + 1 (0-based), payload at the tool.
        let mut masses: Vec<(Point3, f64)> = (0..n)
            .map(|j| {
                let mid = (frames[j].translation.vector + frames[j + 1].translation.vector) / 2.0;
                (Point3::from(mid), self.joints[j].mass)
            })
            .collect();
        masses.push((Point3::from(frames[n + 1].translation.vector), payload_kg));
        let weight = |m: f64| Vector3::new(0.0, 0.0, -m * GRAVITY);
        (0..n)
            .map(|i| {
                let axis = frames[i].rotation * Vector3::z();
                let origin = frames[i].translation.vector;
                // Link i (0-based) and everything after it hang on joint i;
                // the payload is the last entry.
                let moment: Vector3 = masses[i..]
                    .iter()
                    .map(|(c, m)| (c.coords - origin).cross(&weight(*m)))
                    .sum();
                // mm · N = N·mm; to N·m.
                axis.dot(&moment) / 1000.0
            })
            .collect()
    }
}
