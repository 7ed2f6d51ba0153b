//! The two nominal arms of the NIST cell, from published parameters.
//!
//! - [`ur10e`]: Universal Robots UR10e, standard DH from Universal Robots,
//!   "Parameters for calculations of kinematics and dynamics" (e-Series), link
//!   masses from the same page; joint limits ±360° (UR10e technical
//!   specification).
//! - [`iiwa14`]: KUKA LBR iiwa 14 R820, standard DH with all `a_i = 0`; link
//!   offsets 360, 420, 400 and 126 mm (the joint origins of the iiwa14 URDF in
//!   IFL-CAMP/iiwa_stack, which match KUKA's specification), joint limits
//!   ±170/120/170/120/170/120/175°. The link masses are approximate (typical,
//!   unsourced: about 4, 4, 3, 2.7, 1.7, 1.8, 0.3 kg, some 17.5 kg of moving
//!   mass); they only set the size of the gravity sag, which the error budget
//!   scales anyway.
//!
//! Both carry the same tool: a straight 100 mm probe along the flange's z axis
//! (a choice of this simulator, not of the paper).
//!
//! ## Reference poses (checked by the tests)
//! - UR10e at `q = 0`: the arm lies horizontal along the base's −x, and the
//!   flange is at `(a2 + a3, −d4 − d6, d1 − d5) = (−1184.25, −290.70, 60.85)` mm.
//! - iiwa 14 at `q = 0`: the arm stands straight up, the flange at
//!   `z = 360 + 420 + 400 + 126 = 1306` mm with the base's orientation.

use std::f64::consts::FRAC_PI_2;

use framereg_core::Isometry3;

use crate::arm::{DhJoint, SerialArm};

/// Length of the probe tool along the flange z axis, mm.
pub const TOOL_LENGTH_MM: f64 = 100.0;

fn probe() -> Isometry3 {
    Isometry3::translation(0.0, 0.0, TOOL_LENGTH_MM)
}

fn deg(value: f64) -> f64 {
    value.to_radians()
}

/// The nominal UR10e with the probe tool (see the module docs for sources).
///
/// ```
/// let arm = framereg_sim::robots::ur10e();
/// assert_eq!(arm.dof(), 6);
/// ```
pub fn ur10e() -> SerialArm {
    let limit = deg(360.0);
    SerialArm::new(
        "UR10e",
        vec![
            DhJoint::new(0.0, FRAC_PI_2, 180.7, limit, 7.369),
            DhJoint::new(-612.7, 0.0, 0.0, limit, 13.051),
            DhJoint::new(-571.55, 0.0, 0.0, limit, 3.989),
            DhJoint::new(0.0, FRAC_PI_2, 174.15, limit, 2.1),
            DhJoint::new(0.0, -FRAC_PI_2, 119.85, limit, 1.98),
            DhJoint::new(0.0, 0.0, 116.55, limit, 0.615),
        ],
        probe(),
    )
}

/// The nominal LBR iiwa 14 R820 with the probe tool (see the module docs).
///
/// ```
/// let arm = framereg_sim::robots::iiwa14();
/// assert_eq!(arm.dof(), 7);
/// ```
pub fn iiwa14() -> SerialArm {
    let d = [360.0, 0.0, 420.0, 0.0, 400.0, 0.0, 126.0];
    let alpha = [
        -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, 0.0,
    ];
    let limits = [170.0, 120.0, 170.0, 120.0, 170.0, 120.0, 175.0];
    let masses = [4.0, 4.0, 3.0, 2.7, 1.7, 1.8, 0.3];
    SerialArm::new(
        "LBR iiwa 14 R820",
        (0..7)
            .map(|i| DhJoint::new(0.0, alpha[i], d[i], deg(limits[i]), masses[i]))
            .collect(),
        probe(),
    )
}

/// A joint vector near which each arm's inverse kinematics starts: the tool
/// pointing down in front of the base (+x), elbow up. For the iiwa, joint 3
/// (the redundant upper-arm roll) is 0 and stays there (see [`crate::ik`]).
///
/// ```
/// use framereg_sim::robots::{iiwa14, home};
/// assert_eq!(home(&iiwa14()).len(), 7);
/// ```
pub fn home(arm: &SerialArm) -> Vec<f64> {
    match arm.dof() {
        // UR: shoulder lifted, elbow bent, wrist down; the tool in front (+x)
        // needs the base turned by 180° (the UR zero pose points along −x).
        6 => vec![
            deg(180.0),
            deg(-110.0),
            deg(110.0),
            deg(-90.0),
            deg(-90.0),
            0.0,
        ],
        // iiwa: shoulder forward, elbow bent back, wrist pitched so the tool
        // points down.
        7 => vec![0.0, deg(45.0), 0.0, deg(90.0), 0.0, deg(45.0), 0.0],
        n => vec![0.0; n],
    }
}

/// [`home`] turned about the base axis (joint 1) to face the point `(x, y)`
/// of the base frame: a seed for the inverse kinematics of a pose there, so
/// that the solution keeps the home's elbow-up, wrist-down configuration.
///
/// For the 7-DoF iiwa, whose joint 1 stops at ±170° (a 20° gap behind the
/// base), a point behind the base (more than 90° from its +x axis) gets the
/// mirrored configuration instead: joint 1 turned by 180° less, and the pitch
/// joints 2, 4 and 6 negated, which leans the arm backwards over the base
/// toward the same point. Every point behind the base is thus reached the
/// same way, whatever its side.
///
/// ```
/// use framereg_sim::robots::{iiwa14, seed_towards};
/// let seed = seed_towards(&iiwa14(), 0.0, 500.0);
/// assert!((seed[0] - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
/// let behind = seed_towards(&iiwa14(), -500.0, 0.0);
/// assert!(behind[0].abs() < 1e-12 && behind[1] < 0.0);
/// ```
pub fn seed_towards(arm: &SerialArm, x: f64, y: f64) -> Vec<f64> {
    let mut seed = home(arm);
    let Some(&base) = seed.first() else {
        return seed;
    };
    let facing = crate::ik::wrap_angle(base + y.atan2(x));
    if facing.abs() <= FRAC_PI_2 || arm.dof() != 7 {
        seed[0] = facing;
    } else {
        seed[0] = crate::ik::wrap_angle(facing - std::f64::consts::PI);
        for pitch in [1, 3, 5] {
            seed[pitch] = -seed[pitch];
        }
    }
    seed
}

/// The joints the inverse kinematics holds fixed at their [`home`] value:
/// none for a 6-DoF arm, joint 3 (index 2) for the 7-DoF iiwa, which fixes its
/// redundancy so that every pose has a reproducible joint vector.
pub fn locked_joints(arm: &SerialArm) -> Vec<usize> {
    if arm.dof() == 7 { vec![2] } else { Vec::new() }
}

#[cfg(test)]
mod tests {
    use super::*;
    use framereg_core::Vector3;

    #[test]
    fn masses_are_positive() {
        for arm in [ur10e(), iiwa14()] {
            assert!(arm.joints.iter().all(|j| j.mass > 0.0));
            assert_eq!(
                arm.flange_from_tool.translation.vector,
                Vector3::new(0.0, 0.0, 100.0)
            );
        }
    }
}
