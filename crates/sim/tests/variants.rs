//! The scenarios beyond the paper: what each adds, and that its outliers are
//! outliers against the truth.

use framereg_sim::variants::{dense_grid, many_points, outliers};

#[test]
fn many_points_adds_a_seat_grid_that_fits_the_truth_within_the_robot_error() {
    let scenario = many_points(3).unwrap();
    for robot in ["r1", "r2"] {
        let truth = scenario.robot(robot).unwrap().world_from_robot;
        let grid = scenario.case(robot, "seat_grid").unwrap();
        assert!(grid.pairs.len() >= 12, "{}", grid.pairs.len());
        for pair in &grid.pairs {
            let gap = (truth * pair.source - pair.target).norm();
            assert!(gap < 40.0, "{robot} {}: {gap} mm", pair.label);
        }
        // The paper's cases are still there.
        assert!(scenario.case(robot, "short_hand").is_some());
    }
}

#[test]
fn outliers_are_gross_errors_and_labelled() {
    let scenario = outliers(3).unwrap();
    for robot in ["r1", "r2"] {
        let truth = scenario.robot(robot).unwrap().world_from_robot;
        let grid = scenario.case(robot, "seat_grid").unwrap();
        let mut labelled = 0;
        for pair in &grid.pairs {
            let gap = (truth * pair.source - pair.target).norm();
            if pair.label.ends_with("_misdocked") || pair.label.ends_with("_typo") {
                labelled += 1;
                assert!(gap > 60.0, "{robot} {}: only {gap} mm", pair.label);
            } else {
                assert!(gap < 40.0, "{robot} {}: {gap} mm", pair.label);
            }
        }
        assert_eq!(labelled, 2);
    }
}

#[test]
fn dense_grid_replaces_the_sites_with_a_regular_grid() {
    let scenario = dense_grid(3).unwrap();
    let sites: Vec<_> = scenario.sites_of("r1").collect();
    assert!(sites.len() > 60, "{}", sites.len());
    for site in &sites {
        let p = site.target_in_world.translation.vector;
        assert_eq!(p.z, 100.0);
        assert!((p.x / 100.0).fract().abs() < 1e-9 && (p.y / 100.0).fract().abs() < 1e-9);
    }
    assert_eq!(scenario.sites_of("r2").count(), sites.len());
}
