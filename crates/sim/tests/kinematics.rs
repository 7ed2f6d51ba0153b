//! Forward kinematics against reference poses, inverse kinematics round trips,
//! and rotations that stay rotations.

use std::f64::consts::FRAC_PI_2;

use framereg_core::{Isometry3, Vector3};
use framereg_sim::SimError;
use framereg_sim::ik::{IkSolver, pose_error};
use framereg_sim::robots::{TOOL_LENGTH_MM, home, iiwa14, locked_joints, ur10e};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn assert_orthonormal(pose: &Isometry3) {
    let r = pose.rotation.to_rotation_matrix().into_inner();
    let gram = r.transpose() * r;
    assert!(
        (gram - framereg_core::Matrix3::identity()).norm() < 1e-12,
        "{gram}"
    );
    assert!((r.determinant() - 1.0).abs() < 1e-12);
}

#[test]
fn ur10e_zero_pose_matches_the_dh_table() {
    let arm = ur10e();
    let tool = arm.forward(&[0.0; 6]).unwrap();
    // UR's zero pose: the arm horizontal along −x, the flange at
    // (a2 + a3, −d4 − d6, d1 − d5); the tool's z axis is the flange's, −y.
    let flange = Vector3::new(-612.7 - 571.55, -174.15 - 116.55, 180.7 - 119.85);
    let tool_axis = tool.rotation * Vector3::z();
    assert!(
        (tool_axis - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-12,
        "{tool_axis}"
    );
    let expected = flange + tool_axis * TOOL_LENGTH_MM;
    assert!(
        (tool.translation.vector - expected).norm() < 1e-9,
        "{}",
        tool.translation.vector
    );
    assert_orthonormal(&tool);
}

#[test]
fn ur10e_shoulder_up_points_the_arm_at_the_ceiling() {
    // q2 = −90°: upper arm and forearm vertical, so joint 4 sits at height
    // d1 + |a2| + |a3|; the wrist offsets d5 (along −x) and d4 + d6 (along −y)
    // stay horizontal, and the tool points along −y.
    let arm = ur10e();
    let tool = arm.forward(&[0.0, -FRAC_PI_2, 0.0, 0.0, 0.0, 0.0]).unwrap();
    let expected = Vector3::new(
        -119.85,
        -174.15 - 116.55 - TOOL_LENGTH_MM,
        180.7 + 612.7 + 571.55,
    );
    assert!(
        (tool.translation.vector - expected).norm() < 1e-9,
        "{}",
        tool.translation.vector
    );
    assert!((tool.rotation * Vector3::z() - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-12);
    assert_orthonormal(&tool);
}

#[test]
fn iiwa_zero_pose_stands_straight_up() {
    let arm = iiwa14();
    let tool = arm.forward(&[0.0; 7]).unwrap();
    let expected = Vector3::new(0.0, 0.0, 360.0 + 420.0 + 400.0 + 126.0 + TOOL_LENGTH_MM);
    assert!(
        (tool.translation.vector - expected).norm() < 1e-9,
        "{}",
        tool.translation.vector
    );
    assert!(tool.rotation.angle() < 1e-12);
}

#[test]
fn iiwa_shoulder_at_ninety_degrees_reaches_out_horizontally() {
    let arm = iiwa14();
    // Joint 2 at 90°: everything above the shoulder (at 360 mm) lies along one
    // horizontal line, 420 + 400 + 126 + tool from it.
    let tool = arm
        .forward(&[0.0, FRAC_PI_2, 0.0, 0.0, 0.0, 0.0, 0.0])
        .unwrap();
    let p = tool.translation.vector;
    assert!((p.z - 360.0).abs() < 1e-9, "{p}");
    let reach = 420.0 + 400.0 + 126.0 + TOOL_LENGTH_MM;
    assert!((p.x.hypot(p.y) - reach).abs() < 1e-9, "{p}");
    assert_orthonormal(&tool);
}

#[test]
fn home_poses_point_the_tool_down_in_front_of_the_base() {
    for arm in [ur10e(), iiwa14()] {
        let tool = arm.forward(&home(&arm)).unwrap();
        let axis = tool.rotation * Vector3::z();
        assert!(axis.z < -0.99, "{}: tool axis {axis}", arm.name);
        assert!(
            tool.translation.vector.x > 200.0,
            "{}: {}",
            arm.name,
            tool.translation.vector
        );
    }
}

#[test]
fn inverse_kinematics_round_trips_random_reachable_poses() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let solver = IkSolver::new();
    for arm in [ur10e(), iiwa14()] {
        let locked = locked_joints(&arm);
        let start = home(&arm);
        for _ in 0..40 {
            // A pose the arm reaches: home plus a random joint move of up to
            // ±0.4 rad (locked joints stay).
            let mut q = start.clone();
            for (i, angle) in q.iter_mut().enumerate() {
                if !locked.contains(&i) {
                    *angle += framereg_sim::sampling::uniform(&mut rng, -0.4, 0.4);
                }
            }
            let target = arm.forward(&q).unwrap();
            let solved = solver.solve(&arm, &target, &start, &locked).unwrap();
            let reached = arm.forward(&solved).unwrap();
            let (dr, dp) = pose_error(&target, &reached);
            assert!(
                dp.norm() < 1e-7 && dr.norm() < 1e-10,
                "{}: {dp} {dr}",
                arm.name
            );
            assert_orthonormal(&reached);
            for &i in &locked {
                assert_eq!(solved[i], start[i]);
            }
            // Seeded: the same call gives the same joints.
            assert_eq!(
                solved,
                solver.solve(&arm, &target, &start, &locked).unwrap()
            );
        }
    }
}

#[test]
fn unreachable_poses_are_typed_errors() {
    let arm = iiwa14();
    let far = Isometry3::translation(3000.0, 0.0, 300.0);
    let error = IkSolver::new()
        .solve(&arm, &far, &home(&arm), &locked_joints(&arm))
        .unwrap_err();
    match &error {
        SimError::Unreachable { residual_mm, .. } => assert!(*residual_mm > 1000.0),
        other => panic!("{other:?}"),
    }
    assert!(error.to_string().contains("cannot reach"), "{error}");
    assert!(matches!(
        arm.forward(&[0.0; 6]),
        Err(SimError::JointCount {
            expected: 7,
            found: 6,
            ..
        })
    ));
    assert!(matches!(
        arm.forward(&[0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0]),
        Err(SimError::NonFiniteJoint { joint: 2, .. })
    ));
}

#[test]
fn jacobian_matches_finite_differences() {
    for arm in [ur10e(), iiwa14()] {
        let q = home(&arm);
        let jacobian = arm.jacobian(&q).unwrap();
        let base = arm.forward(&q).unwrap();
        for i in 0..arm.dof() {
            let h = 1e-6;
            let mut moved = q.clone();
            moved[i] += h;
            let (dr, dp) = pose_error(&arm.forward(&moved).unwrap(), &base);
            for r in 0..3 {
                assert!((jacobian[(r, i)] - dr[r] / h).abs() < 1e-5);
                assert!(
                    (jacobian[(r + 3, i)] - dp[r] / h).abs() < 1e-3,
                    "{} joint {i}",
                    arm.name
                );
            }
        }
    }
}
