//! The cells beyond the paper's: `second-cell`, `planar-floor`,
//! `laser-tracker-m`. Their layout and units, that the seed reproduces them,
//! and one physical property each.

use framereg_core::Vector3;
use framereg_sim::files::render;
use framereg_sim::paper;
use framereg_sim::scenario::Scenario;
use framereg_sim::scenarios::generate;

const SEED: u64 = 3;

fn mean_site_error(scenario: &Scenario, robot: &str) -> f64 {
    let errors: Vec<f64> = scenario
        .sites_of(robot)
        .map(|s| (s.true_in_world.translation.vector - s.target_in_world.translation.vector).norm())
        .collect();
    errors.iter().sum::<f64>() / errors.len() as f64
}

#[test]
fn every_new_scenario_is_reproduced_by_its_seed_and_only_by_it() {
    for name in ["second-cell", "planar-floor", "laser-tracker-m"] {
        let once = generate(name, SEED).unwrap();
        assert_eq!(once.name, name);
        assert_eq!(once, generate(name, SEED).unwrap(), "{name}");
        assert_ne!(once, generate(name, SEED + 1).unwrap(), "{name}");
    }
}

#[test]
fn second_cell_has_another_layout_and_the_papers_robot_ordering() {
    let second = generate("second-cell", SEED).unwrap();
    let first = paper::scenario(SEED).unwrap();
    for robot in ["r1", "r2"] {
        let here = second.robot(robot).unwrap().world_from_robot;
        let there = first.robot(robot).unwrap().world_from_robot;
        assert_eq!(here.translation.vector, Vector3::new(450.0, 450.0, 0.0));
        assert!((here.translation.vector - there.translation.vector).norm() > 400.0);
        // The same robots, budgets and cases as the paper's cell.
        assert_eq!(
            second.robot(robot).unwrap().model,
            first.robot(robot).unwrap().model
        );
        for case in ["short_hand", "long_hand", "cop"] {
            assert_eq!(second.case(robot, case).unwrap().pairs.len(), 3);
        }
        // The Long Hand legs lie along world X and Y from the origin.
        let long = second.case(robot, "long_hand").unwrap();
        let targets: Vec<_> = long.pairs.iter().map(|p| p.target.coords).collect();
        assert_eq!(targets[1] - targets[0], Vector3::new(300.0, 0.0, 0.0));
        assert_eq!(targets[2] - targets[0], Vector3::new(0.0, 300.0, 0.0));
    }
    let r2_yaw = second.robot("r2").unwrap().world_from_robot.rotation;
    let expected = (-120f64).to_radians();
    assert!((r2_yaw.angle() - expected.abs()).abs() < 1e-9);
    assert!((r2_yaw.axis().unwrap().z + 1.0).abs() < 1e-9, "about −Z");
    assert_eq!(second.sites.len(), 64);
    assert_eq!(second.verification.len(), 12);
}

#[test]
fn second_cell_keeps_the_papers_finding_that_r2_is_the_more_accurate_arm() {
    let scenario = generate("second-cell", SEED).unwrap();
    let (r1, r2) = (
        mean_site_error(&scenario, "r1"),
        mean_site_error(&scenario, "r2"),
    );
    assert!(r1 > 3.0 && r1 < 30.0, "R1 {r1} mm");
    assert!(r2 < r1 / 1.5, "R2 {r2} mm against R1 {r1} mm");
    // Every seat's reported point maps near its seat through the truth.
    for robot in ["r1", "r2"] {
        let truth = scenario.robot(robot).unwrap().world_from_robot;
        for case in scenario.cases.iter().filter(|c| c.robot == robot) {
            for pair in &case.pairs {
                let gap = (truth * pair.source - pair.target).norm();
                assert!(gap < 40.0, "{robot} {} {}: {gap} mm", case.case, pair.label);
            }
        }
    }
}

#[test]
fn planar_floor_points_lie_at_one_height_in_both_frames_and_the_metadata_says_so() {
    let scenario = generate("planar-floor", SEED).unwrap();
    assert_eq!(scenario.robots.len(), 1);
    let truth = scenario.robot("r2").unwrap().world_from_robot;
    // The base stands on the floor, its z axis within the floor's tilt of the world's.
    assert_eq!(truth.translation.vector.z, 0.0);
    let tilt = (truth.rotation * Vector3::z())
        .angle(&Vector3::z())
        .to_degrees();
    assert!(tilt > 0.01 && tilt < 0.05, "{tilt}°");
    let markers = scenario.case("r2", "floor_markers").unwrap();
    assert_eq!(markers.pairs.len(), 8);
    assert!(markers.pairs.iter().all(|p| p.target.z == 10.0));
    let source_z: Vec<f64> = markers.pairs.iter().map(|p| p.source.z).collect();
    let spread = source_z.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - source_z.iter().cloned().fold(f64::INFINITY, f64::min);
    let extent = markers
        .pairs
        .iter()
        .flat_map(|a| {
            markers
                .pairs
                .iter()
                .map(move |b| (a.source - b.source).norm())
        })
        .fold(0.0, f64::max);
    // Nearly planar in the robot frame: a few mm of height over a metre.
    assert!(extent > 1000.0, "{extent} mm");
    assert!(
        spread < 5.0 && spread / extent < 5e-3,
        "{spread} mm over {extent} mm"
    );
    assert!(scenario.cases.iter().all(|c| c.case == "floor_markers"));

    let planar = &scenario.extra_metadata["planar"];
    assert_eq!(planar["world_z"], 10.0);
    assert_eq!(planar["world_z_spread"], 0.0);
    let reported = planar["robot_z_spread"].as_f64().unwrap();
    assert!((reported - spread).abs() < 1e-6, "{reported} vs {spread}");
    let metadata = &render(&scenario)[4].1;
    assert!(metadata.contains("\"planar\"") && metadata.contains("\"robot_z_spread\""));
}

#[test]
fn laser_tracker_cell_is_in_metres_with_tracker_class_measurements() {
    let scenario = generate("laser-tracker-m", SEED).unwrap();
    assert_eq!(scenario.unit, "m");
    let files = render(&scenario);
    assert!(files[4].1.contains("\"unit\": \"m\""));
    assert!(files[0].1.lines().nth(1).unwrap().contains("0.") && files[0].1.contains("station_60"));
    assert_eq!(files[2].1.lines().count(), 1, "no verification seats");
    for robot in ["r1", "r2"] {
        let truth = scenario.robot(robot).unwrap().world_from_robot;
        // Metres: the base 2.2 m from the tracker, every point within a few metres.
        assert!((truth.translation.vector - Vector3::new(2.2, 0.6, -1.1)).norm() < 1e-12);
        let stations = scenario.case(robot, "tracker_stations").unwrap();
        assert_eq!(stations.pairs.len(), 60);
        assert_eq!(stations.acquisition, "laser_tracker_smr");
        for pair in &stations.pairs {
            assert!(pair.target.coords.norm() < 4.0 && pair.source.coords.norm() < 1.5);
            // The robot's error, in metres: millimetres to a few centimetres.
            let gap = (truth * pair.source - pair.target).norm();
            assert!(gap > 1e-5 && gap < 0.04, "{robot} {}: {gap} m", pair.label);
        }
    }
    // The tracker's error, in metres: 15 µm + 6 µm/m MPE, typical half that as RMS.
    let squared: Vec<f64> = scenario
        .sites
        .iter()
        .map(|s| {
            (s.measured_in_world.translation.vector - s.true_in_world.translation.vector)
                .norm_squared()
        })
        .collect();
    let rms = (squared.iter().sum::<f64>() / squared.len() as f64).sqrt();
    assert!(rms > 8e-6 && rms < 2.5e-5, "{rms} m");
    let angles: Vec<f64> = scenario
        .sites
        .iter()
        .map(|s| {
            (s.measured_in_world.rotation * s.true_in_world.rotation.inverse())
                .angle()
                .to_degrees()
        })
        .collect();
    assert!(angles.iter().all(|a| *a < 0.03), "{angles:?}");
}
