//! The `paper` scenario: its layout, its determinism, and the paper's
//! magnitudes (Table I) when registered with the paper's three-point method.

use framereg_core::Isometry3;
use framereg_estimators::three_point_transform;
use framereg_sim::evaluate::{SiteError, command_sites, record_errors, summarise};
use framereg_sim::paper::{self, DEFAULT_SEED, PaperCell, SITE_COUNT};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn register(scenario: &framereg_sim::scenario::Scenario, robot: &str, case: &str) -> Isometry3 {
    let pairs = scenario.case(robot, case).unwrap().point_pairs();
    three_point_transform(
        [pairs[0].source, pairs[1].source, pairs[2].source],
        [pairs[0].target, pairs[1].target, pairs[2].target],
    )
    .unwrap()
}

fn correlation(errors: &[SiteError]) -> f64 {
    let n = errors.len() as f64;
    let mx = errors.iter().map(|e| e.distance_mm).sum::<f64>() / n;
    let my = errors.iter().map(|e| e.translation_mm).sum::<f64>() / n;
    let sxy: f64 = errors
        .iter()
        .map(|e| (e.distance_mm - mx) * (e.translation_mm - my))
        .sum();
    let sxx: f64 = errors.iter().map(|e| (e.distance_mm - mx).powi(2)).sum();
    let syy: f64 = errors.iter().map(|e| (e.translation_mm - my).powi(2)).sum();
    sxy / (sxx * syy).sqrt()
}

#[test]
fn the_scenario_has_the_papers_layout() {
    let scenario = paper::scenario(DEFAULT_SEED).unwrap();
    assert_eq!(scenario.unit, "mm");
    assert_eq!(scenario.seed, DEFAULT_SEED);
    assert_eq!(scenario.robots.len(), 2);
    let r1 = scenario.robot("r1").unwrap();
    let r2 = scenario.robot("r2").unwrap();
    // R1 aligned with the world, R2 turned 45° about Z, the same shift in X and Y.
    assert!(r1.world_from_robot.rotation.angle() < 1e-15);
    assert!((r2.world_from_robot.rotation.angle().to_degrees() - 45.0).abs() < 1e-9);
    assert_eq!(
        r1.world_from_robot.translation,
        r2.world_from_robot.translation
    );
    let shift = r1.world_from_robot.translation.vector;
    assert!(shift.x != 0.0 && shift.y != 0.0 && shift.z == 0.0);
    for robot in ["r1", "r2"] {
        for (case, leg) in [("short_hand", 150.0), ("long_hand", 300.0)] {
            let seats: Vec<_> = scenario
                .case(robot, case)
                .unwrap()
                .pairs
                .iter()
                .map(|p| p.target)
                .collect();
            // An isosceles right triangle: two legs, right angle at p1.
            assert!(((seats[1] - seats[0]).norm() - leg).abs() < 1e-9);
            assert!(((seats[2] - seats[0]).norm() - leg).abs() < 1e-9);
            assert!((seats[1] - seats[0]).dot(&(seats[2] - seats[0])).abs() < 1e-9);
        }
        assert_eq!(scenario.case(robot, "cop").unwrap().pairs.len(), 3);
        assert_eq!(scenario.sites_of(robot).count(), SITE_COUNT);
        assert_eq!(
            scenario
                .verification
                .iter()
                .filter(|v| v.robot == robot)
                .count(),
            6
        );
    }
    let mut distances: Vec<f64> = scenario
        .sites_of("r1")
        .map(|s| s.target_in_world.translation.vector.norm())
        .collect();
    distances.sort_by(f64::total_cmp);
    assert!(distances[0] >= 264.0 && distances[SITE_COUNT - 1] <= 1223.0);
    let median = (distances[15] + distances[16]) / 2.0;
    assert!(
        (700.0..=850.0).contains(&median),
        "median {median} mm (paper: 774)"
    );
}

#[test]
fn the_scenario_is_reproducible_from_its_seed() {
    assert_eq!(paper::scenario(7).unwrap(), paper::scenario(7).unwrap());
    assert_ne!(
        paper::scenario(7).unwrap().cases,
        paper::scenario(8).unwrap().cases
    );
}

#[test]
fn registration_points_carry_the_robots_error_not_the_truth() {
    let scenario = paper::scenario(DEFAULT_SEED).unwrap();
    for robot in ["r1", "r2"] {
        let truth = scenario.robot(robot).unwrap().world_from_robot;
        for pair in scenario.case(robot, "long_hand").unwrap().pairs.iter() {
            let gap = (truth * pair.source - pair.target).norm();
            // More than docking noise (0.15 mm), less than a gross error.
            assert!(gap > 0.2 && gap < 30.0, "{robot}: {gap} mm");
        }
    }
}

/// Table I: the same cell serves every case; the three-point method on each
/// case must land in the paper's range on both robots.
#[test]
fn three_point_registrations_show_the_papers_magnitudes() {
    let cell = PaperCell::build(DEFAULT_SEED).unwrap();
    let scenario = cell.scenario().unwrap();
    let mut r2_means = Vec::new();
    for (k, robot) in cell.robots.iter().enumerate() {
        for case in ["short_hand", "long_hand", "cop"] {
            let estimate = register(&scenario, &robot.id, case);
            let mut rng = ChaCha8Rng::seed_from_u64(100 + k as u64);
            let errors =
                command_sites(robot, &estimate, &cell.site_targets, &cell.mocap, &mut rng).unwrap();
            let s = summarise(&errors);
            let (t, r) = (s.translation_mean_mm, s.rotation_mean_deg);
            if robot.id == "r1" {
                // Paper: 8.8–11.5 mm, 1.5–1.7°. The twin's CoP case also
                // carries the plate's placement error (0.5 mm, 0.2°) in R1's
                // error field: 16.2 mm at this seed, 11.6 mm over seeds 1–40.
                let top = if case == "cop" { 18.0 } else { 15.0 };
                assert!(
                    (7.0..=top).contains(&t) && (1.0..=2.5).contains(&r),
                    "r1 {case}: {t} mm {r}°"
                );
                assert!(
                    correlation(&errors) > 0.5,
                    "r1 {case}: error should grow with distance"
                );
            } else {
                // Paper: 2.7–4.6 mm, 0.74–0.89°.
                assert!(
                    (2.0..=5.0).contains(&t) && (0.4..=1.1).contains(&r),
                    "r2 {case}: {t} mm {r}°"
                );
                r2_means.push(t);
            }
            // The data-set form of the metric tells the same story.
            let from_records = summarise(&record_errors(scenario.sites_of(&robot.id), &estimate));
            assert!(
                (from_records.translation_mean_mm - t).abs() < 0.25 * t,
                "{case}: {from_records:?} vs {t}"
            );
        }
    }
    // A wider triangle registers R2 better (the paper's Long Hand finding).
    assert!(r2_means[1] < r2_means[0], "{r2_means:?}");
}

#[test]
fn every_reported_pose_is_a_rotation() {
    let scenario = paper::scenario(DEFAULT_SEED).unwrap();
    for site in &scenario.sites {
        for pose in [
            site.commanded_in_robot,
            site.true_in_world,
            site.measured_in_world,
        ] {
            let r = pose.rotation.to_rotation_matrix().into_inner();
            assert!((r.transpose() * r - framereg_core::Matrix3::identity()).norm() < 1e-12);
            assert!((r.determinant() - 1.0).abs() < 1e-12);
        }
    }
}

/// The operator's push (issue 14's calibration): each case's first seat is
/// pushed along the travel from over the robot's base, each later seat along
/// the travel from the one before, the same way in Short and Long Hand; the
/// verification seats (inserted under force control) and the presses get none.
#[test]
fn the_hand_guided_cases_share_the_operators_push() {
    let mut cell = PaperCell::build(DEFAULT_SEED).unwrap();
    let push = cell.docking.push_bias_mm;
    assert!(push > 0.0);
    let pushed = cell.scenario().unwrap();
    cell.docking.push_bias_mm = 0.0;
    let unpushed = cell.scenario().unwrap();
    for robot in &cell.robots {
        let robot_from_world = robot.world_from_robot.inverse();
        let base = robot.world_from_robot.translation.vector;
        let mut first_seat_shifts = Vec::new();
        for case in ["short_hand", "long_hand"] {
            let a = &pushed.case(&robot.id, case).unwrap().pairs;
            let b = &unpushed.case(&robot.id, case).unwrap().pairs;
            let mut from = base;
            for (p, q) in a.iter().zip(b) {
                let mut travel = p.target.coords - from;
                travel.z = 0.0;
                let expected = robot_from_world.rotation * (travel.normalize() * push);
                let shift = p.source - q.source;
                // The robot's own error changes by a few per cent of the
                // 0.8 mm push over it (R1's by up to 3 %).
                assert!(
                    (shift - expected).norm() < 0.05,
                    "{} {case} {}: {shift} vs {expected}",
                    robot.id,
                    p.label
                );
                from = p.target.coords;
            }
            first_seat_shifts.push(a[0].source - b[0].source);
        }
        // The same push at the shared right-angle seat (to the IK's 1e-6 mm).
        assert!((first_seat_shifts[0] - first_seat_shifts[1]).norm() < 1e-3);
        assert_eq!(
            pushed.case(&robot.id, "cop").unwrap(),
            unpushed.case(&robot.id, "cop").unwrap()
        );
    }
    assert_eq!(pushed.verification, unpushed.verification);
}
