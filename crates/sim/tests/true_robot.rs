//! The true robot: its error sources switch off, scale, and behave physically.

use framereg_sim::ik::pose_error;
use framereg_sim::robots::{home, iiwa14, locked_joints, ur10e};
use framereg_sim::true_robot::{ErrorBudget, ErrorScales, TrueRobot};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn budget() -> ErrorBudget {
    ErrorBudget::new(0.3, 0.03, vec![0.3], vec![2e4], 2.0, 20, 0.05).unwrap()
}

fn error_mm(robot: &TrueRobot, q: &[f64], seed: u64) -> f64 {
    let truth = robot
        .true_tool_pose(q, &mut ChaCha8Rng::seed_from_u64(seed))
        .unwrap();
    let reported = robot.reported_pose(q).unwrap();
    (truth.translation.vector - reported.translation.vector).norm()
}

#[test]
fn with_every_source_off_the_true_robot_is_the_nominal_one() {
    for arm in [ur10e(), iiwa14()] {
        let robot = TrueRobot::sample(
            arm,
            &budget(),
            ErrorScales::NONE,
            &mut ChaCha8Rng::seed_from_u64(1),
        );
        assert_eq!(robot.actual, robot.nominal);
        assert!(robot.joint_zero_offsets.iter().all(|&z| z == 0.0));
        assert_eq!(error_mm(&robot, &home(&robot.nominal), 2), 0.0);
    }
}

#[test]
fn each_source_alone_moves_the_tool_and_scales_linearly() {
    let q = home(&iiwa14());
    let sources: [fn(f64) -> ErrorScales; 3] = [
        |s| ErrorScales {
            geometry: s,
            ..ErrorScales::NONE
        },
        |s| ErrorScales {
            joint_zero: s,
            ..ErrorScales::NONE
        },
        |s| ErrorScales {
            compliance: s,
            ..ErrorScales::NONE
        },
    ];
    for (i, scales) in sources.iter().enumerate() {
        let one = TrueRobot::sample(
            iiwa14(),
            &budget(),
            scales(1.0),
            &mut ChaCha8Rng::seed_from_u64(5),
        );
        let half = TrueRobot::sample(
            iiwa14(),
            &budget(),
            scales(0.5),
            &mut ChaCha8Rng::seed_from_u64(5),
        );
        let (e1, e_half) = (error_mm(&one, &q, 9), error_mm(&half, &q, 9));
        assert!(e1 > 0.05, "source {i}: {e1} mm");
        // Small errors: half the size, about half the tool error.
        assert!(
            (e_half / e1 - 0.5).abs() < 0.05,
            "source {i}: {e_half} vs {e1}"
        );
    }
}

#[test]
fn gravity_makes_a_reaching_arm_sag_and_more_so_further_out() {
    let scales = ErrorScales {
        compliance: 1.0,
        ..ErrorScales::NONE
    };
    let robot = TrueRobot::sample(
        ur10e(),
        &budget(),
        scales,
        &mut ChaCha8Rng::seed_from_u64(3),
    );
    let sag = |q: &[f64]| {
        let truth = robot
            .true_tool_pose(q, &mut ChaCha8Rng::seed_from_u64(0))
            .unwrap();
        truth.translation.z - robot.reported_pose(q).unwrap().translation.z
    };
    // UR10e zero pose: fully stretched horizontally; folded: home.
    let stretched = sag(&[0.0; 6]);
    let folded = sag(&home(&ur10e()));
    assert!(stretched < -1.0, "{stretched}");
    assert!(
        folded < 0.0 && folded > stretched,
        "{folded} vs {stretched}"
    );
}

#[test]
fn repeatability_and_encoder_spread_are_small_and_centred() {
    let scales = ErrorScales {
        repeatability: 1.0,
        encoder: 1.0,
        ..ErrorScales::NONE
    };
    let robot = TrueRobot::sample(
        ur10e(),
        &budget(),
        scales,
        &mut ChaCha8Rng::seed_from_u64(4),
    );
    let q = home(&ur10e());
    let reported = robot.reported_pose(&q).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let errors: Vec<f64> = (0..2000)
        .map(|_| {
            (robot
                .true_tool_pose(&q, &mut rng)
                .unwrap()
                .translation
                .vector
                - reported.translation.vector)
                .norm()
        })
        .collect();
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    // 0.05 mm per joint at 1 m over six joints at well under 1 m of lever each.
    assert!(mean > 0.01 && mean < 0.2, "{mean}");
}

#[test]
fn joints_for_a_true_pose_put_the_true_tool_there() {
    for arm in [ur10e(), iiwa14()] {
        let robot = TrueRobot::sample(
            arm,
            &budget(),
            ErrorScales {
                encoder: 0.0,
                repeatability: 0.0,
                ..ErrorScales::ALL
            },
            &mut ChaCha8Rng::seed_from_u64(6),
        );
        let seed = home(&robot.nominal);
        let locked = locked_joints(&robot.nominal);
        let target = robot.nominal.forward(&seed).unwrap()
            * framereg_core::Isometry3::translation(30.0, -20.0, 10.0);
        let q = robot.joints_for_true_pose(&target, &seed, &locked).unwrap();
        let reached = robot
            .true_tool_pose(&q, &mut ChaCha8Rng::seed_from_u64(0))
            .unwrap();
        let (dr, dp) = pose_error(&target, &reached);
        assert!(
            dp.norm() < 1e-5 && dr.norm() < 1e-8,
            "{}: {dp} {dr}",
            robot.nominal.name
        );
        // The controller then reports something else: the calibration error.
        let (_, reported) = pose_error(&target, &robot.reported_pose(&q).unwrap());
        assert!(reported.norm() > 0.1);
    }
}
