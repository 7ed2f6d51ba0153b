//! Inverse kinematics by damped least squares on a nominal [`SerialArm`].
//!
//! ## Method
//! With the pose error `e = [log(R_target R(q)ᵀ); p_target − p(q)]` (rotation
//! vector, rad; position, mm) and the geometric Jacobian `J(q)` of the free
//! joints, each step is
//!
//! ```text
//! Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e
//! ```
//!
//! (Wampler 1986; Nakamura & Hanafusa 1986; Buss 2004, "Introduction to inverse
//! kinematics with Jacobian transpose, pseudoinverse and damped least squares
//! methods"). The rotation rows are scaled by [`IkSolver::rotation_scale_mm`] so
//! that both halves of `e` are lengths. The damping adapts like
//! Levenberg–Marquardt: a step that lowers `|e|` is kept and `λ` halves, one
//! that does not is undone and `λ` grows tenfold. The solve starts from the
//! caller's seed, so the same pose and seed always give the same joints.
//!
//! ## Redundancy
//! A 7-DoF arm has a one-parameter family of solutions per pose. The solver
//! takes a list of *locked* joints that keep their seed value
//! ([`crate::robots::locked_joints`]: joint 3 of the iiwa), which removes the
//! family and makes the joint vector reproducible.
//!
//! ## Failure
//! A pose not reached to [`IkSolver::tolerance_mm`] / [`IkSolver::tolerance_rad`]
//! is a [`SimError::Unreachable`] with the residual; a solution outside a
//! joint limit is a [`SimError::JointLimit`]. Angles are wrapped into
//! `(−π, π]` before the limit check.

use std::f64::consts::{PI, TAU};

use serde::{Deserialize, Serialize};

use framereg_core::{Isometry3, Vector3};
use nalgebra::{DMatrix, DVector, Matrix6, Vector6};

use crate::arm::SerialArm;
use crate::error::SimError;

/// Settings of the damped-least-squares solver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IkSolver {
    /// Position tolerance, mm.
    pub tolerance_mm: f64,
    /// Rotation tolerance, rad.
    pub tolerance_rad: f64,
    /// Length that turns a rotation error (rad) into mm in the error norm.
    pub rotation_scale_mm: f64,
    /// Initial damping `λ`, mm.
    pub initial_damping: f64,
    /// Iteration cap.
    pub max_iterations: usize,
}

impl Default for IkSolver {
    fn default() -> Self {
        Self {
            tolerance_mm: 1e-8,
            tolerance_rad: 1e-11,
            rotation_scale_mm: 500.0,
            initial_damping: 1.0,
            max_iterations: 300,
        }
    }
}

/// The rotation vector and translation taking `current` to `target`, both in
/// the base frame: `[log(R_t R_cᵀ), p_t − p_c]`.
pub fn pose_error(target: &Isometry3, current: &Isometry3) -> (Vector3, Vector3) {
    let rotation = (target.rotation * current.rotation.inverse()).scaled_axis();
    let translation = target.translation.vector - current.translation.vector;
    (rotation, translation)
}

/// Wraps an angle into `(−π, π]`.
pub fn wrap_angle(angle: f64) -> f64 {
    let wrapped = angle - TAU * ((angle + PI) / TAU).floor();
    if wrapped <= -PI {
        wrapped + TAU
    } else {
        wrapped
    }
}

impl IkSolver {
    /// The default solver: tolerances 1e-8 mm and 1e-11 rad, 300 iterations.
    ///
    /// ```
    /// use framereg_sim::ik::IkSolver;
    /// use framereg_sim::robots::{home, ur10e};
    /// let arm = ur10e();
    /// let target = arm.forward(&[3.0, -1.8, 1.7, -1.4, -1.6, 0.3])?;
    /// let q = IkSolver::new().solve(&arm, &target, &home(&arm), &[])?;
    /// let (dr, dp) = framereg_sim::ik::pose_error(&target, &arm.forward(&q)?);
    /// assert!(dr.norm() < 1e-9 && dp.norm() < 1e-6);
    /// # Ok::<(), framereg_sim::SimError>(())
    /// ```
    pub fn new() -> Self {
        Self::default()
    }

    /// Joint angles (rad) with `arm.forward(q) = base_from_tool`, starting at
    /// `seed`, holding the joints listed in `locked` (0-based) at their seed
    /// value.
    ///
    /// # Errors
    /// A seed of the wrong length or not finite; [`SimError::Unreachable`];
    /// [`SimError::JointLimit`].
    pub fn solve(
        &self,
        arm: &SerialArm,
        base_from_tool: &Isometry3,
        seed: &[f64],
        locked: &[usize],
    ) -> Result<Vec<f64>, SimError> {
        arm.check(seed)?;
        let free: Vec<usize> = (0..arm.dof()).filter(|i| !locked.contains(i)).collect();
        let mut q = seed.to_vec();
        let mut error = self.error_vector(arm, base_from_tool, &q);
        let mut damping = self.initial_damping;
        let mut iterations = 0;
        while iterations < self.max_iterations && !self.converged(&error) {
            iterations += 1;
            let full = arm.jacobian_unchecked(&q);
            let mut jacobian = DMatrix::zeros(6, free.len());
            for (c, &joint) in free.iter().enumerate() {
                for r in 0..6 {
                    let scale = if r < 3 { self.rotation_scale_mm } else { 1.0 };
                    jacobian[(r, c)] = full[(r, joint)] * scale;
                }
            }
            let jjt: Matrix6<f64> = (&jacobian * jacobian.transpose())
                .fixed_view::<6, 6>(0, 0)
                .into_owned()
                + Matrix6::identity() * (damping * damping);
            let Some(y) = jjt.cholesky().map(|c| c.solve(&error)) else {
                damping *= 10.0;
                continue;
            };
            let step: DVector<f64> =
                jacobian.transpose() * DVector::from_column_slice(y.as_slice());
            let mut trial = q.clone();
            for (c, &joint) in free.iter().enumerate() {
                trial[joint] += step[c];
            }
            let trial_error = self.error_vector(arm, base_from_tool, &trial);
            if trial_error.norm() < error.norm() {
                q = trial;
                error = trial_error;
                damping = (damping * 0.5).max(1e-9);
            } else {
                damping *= 10.0;
                if damping > 1e9 {
                    break;
                }
            }
        }
        if !self.converged(&error) {
            let p = base_from_tool.translation.vector;
            return Err(SimError::Unreachable {
                arm: arm.name.clone(),
                x: p.x,
                y: p.y,
                z: p.z,
                residual_mm: error.fixed_rows::<3>(3).norm(),
                residual_deg: (error.fixed_rows::<3>(0).norm() / self.rotation_scale_mm)
                    .to_degrees(),
                iterations,
            });
        }
        for (i, angle) in q.iter_mut().enumerate() {
            *angle = wrap_angle(*angle);
            let limit = arm.joints[i].limit;
            if angle.abs() > limit + 1e-12 {
                return Err(SimError::JointLimit {
                    arm: arm.name.clone(),
                    joint: i + 1,
                    angle_deg: angle.to_degrees(),
                    limit_deg: limit.to_degrees(),
                });
            }
        }
        Ok(q)
    }

    fn error_vector(&self, arm: &SerialArm, target: &Isometry3, q: &[f64]) -> Vector6<f64> {
        let (rotation, translation) = pose_error(target, &arm.forward_unchecked(q));
        let r = rotation * self.rotation_scale_mm;
        Vector6::new(r.x, r.y, r.z, translation.x, translation.y, translation.z)
    }

    fn converged(&self, error: &Vector6<f64>) -> bool {
        error.fixed_rows::<3>(3).norm() < self.tolerance_mm
            && error.fixed_rows::<3>(0).norm() / self.rotation_scale_mm < self.tolerance_rad
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_wrap_into_the_half_open_interval() {
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(0.5 - TAU) - 0.5).abs() < 1e-12);
    }
}
