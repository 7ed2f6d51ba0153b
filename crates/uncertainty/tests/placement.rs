//! Placement and the paper's layouts: the predicted error grows with distance
//! from the triangle, the 300 mm triangle beats the 150 mm one, the closed form
//! agrees with the general first-order covariance, and the chosen layout beats
//! the naive ones.

use framereg_core::{Isometry3, Point3, PointPair};
use framereg_uncertainty::{
    IsotropicLayout, NoiseModel, Objective, RegistrationCovariance, Search, choose_layout,
    choose_layout_within, paper_triangle, region_error,
};

/// The paper's evaluation volume: poses 264–1223 mm from the world origin; here
/// a grid of points at those distances above the table.
fn region() -> Vec<Point3> {
    let mut points = Vec::new();
    for i in 0..6 {
        for j in 0..6 {
            for k in 0..3 {
                points.push(Point3::new(
                    200.0 + 150.0 * i as f64,
                    -400.0 + 150.0 * j as f64,
                    100.0 + 200.0 * k as f64,
                ));
            }
        }
    }
    points
}

#[test]
fn on_the_paper_s_layouts_error_grows_with_distance_and_the_long_triangle_wins() {
    for leg in [150.0, 300.0] {
        let layout = IsotropicLayout::new(&paper_triangle(leg), 0.5).unwrap();
        let distances = [0.0, 200.0, 500.0, 1000.0, 1500.0];
        let errors: Vec<f64> = distances
            .iter()
            .map(|&d| layout.rms(&Point3::new(leg / 3.0 + d, leg / 3.0 + d, 0.5 * d)))
            .collect();
        assert!(errors.windows(2).all(|w| w[1] > w[0]), "{leg}: {errors:?}");
    }
    let region = region();
    let short = region_error(&paper_triangle(150.0), 0.5, &region).unwrap();
    let long = region_error(&paper_triangle(300.0), 0.5, &region).unwrap();
    assert!(
        long.mean < short.mean && long.worst < short.worst,
        "{short:?} {long:?}"
    );
    // Twice the legs, about half the rotation-driven error far away.
    assert!(long.worst < 0.6 * short.worst);
}

#[test]
fn the_closed_form_is_the_general_first_order_prediction() {
    let seats = [
        Point3::new(10.0, 20.0, 0.0),
        Point3::new(400.0, -30.0, 50.0),
        Point3::new(-50.0, 350.0, 20.0),
        Point3::new(300.0, 300.0, 200.0),
    ];
    let layout = IsotropicLayout::new(&seats, 0.4).unwrap();
    let pairs: Vec<PointPair> = seats.iter().map(|p| PointPair::new(*p, *p)).collect();
    let general = RegistrationCovariance::first_order(
        &pairs,
        None,
        &Isometry3::identity(),
        &NoiseModel::from_fle(0.4).unwrap(),
    )
    .unwrap();
    for y in region() {
        let (a, b) = (layout.rms(&y), general.target_rms(&y));
        assert!((a / b - 1.0).abs() < 1e-9, "{y:?}: {a} vs {b}");
    }
}

/// Candidates on the table: a 7 × 7 grid of 150 mm, 900 mm square.
fn table_grid() -> Vec<Point3> {
    (0..7)
        .flat_map(|i| {
            (0..7).map(move |j| Point3::new(150.0 * i as f64, -450.0 + 150.0 * j as f64, 0.0))
        })
        .collect()
}

#[test]
fn the_chosen_layout_beats_the_paper_s_triangles() {
    let candidates = table_grid();
    let region = region();
    for objective in [Objective::Mean, Objective::Worst] {
        let placement = choose_layout(&candidates, 3, 0.5, &region, objective).unwrap();
        assert_eq!(placement.search, Search::Exhaustive);
        assert_eq!(placement.layouts_scored, 18_424);
        let long = region_error(&paper_triangle(300.0), 0.5, &region).unwrap();
        let (chosen, naive) = match objective {
            Objective::Mean => (placement.error.mean, long.mean),
            Objective::Worst => (placement.error.worst, long.worst),
        };
        assert!(chosen < 0.7 * naive, "{objective:?}: {chosen} vs {naive}");
        // Exhaustive means no other triple does better: check a few by hand.
        for triple in [[0, 6, 42], [0, 48, 6], [3, 21, 45]] {
            let points: Vec<Point3> = triple.iter().map(|&i| candidates[i]).collect();
            let other = region_error(&points, 0.5, &region).unwrap();
            let other = match objective {
                Objective::Mean => other.mean,
                Objective::Worst => other.worst,
            };
            assert!(chosen <= other + 1e-12, "{triple:?}");
        }
    }
}

#[test]
fn greedy_exchange_ends_at_a_local_optimum_near_the_exhaustive_one_on_any_thread_count() {
    let candidates: Vec<Point3> = table_grid().into_iter().step_by(2).collect();
    let region = region();
    let exhaustive = choose_layout_within(
        &candidates,
        4,
        0.5,
        &region,
        Objective::Worst,
        f64::INFINITY,
    )
    .unwrap();
    assert_eq!(exhaustive.search, Search::Exhaustive);
    let run = || choose_layout_within(&candidates, 4, 0.5, &region, Objective::Worst, 0.0).unwrap();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(run);
    let four = rayon::ThreadPoolBuilder::new()
        .num_threads(4)
        .build()
        .unwrap()
        .install(run);
    assert_eq!(one, four);
    assert_eq!(one.search, Search::GreedyExchange);
    assert!(one.error.worst >= exhaustive.error.worst - 1e-12);
    assert!(
        one.error.worst <= 1.05 * exhaustive.error.worst,
        "greedy {} vs exhaustive {}",
        one.error.worst,
        exhaustive.error.worst
    );
    // No single exchange improves the greedy layout.
    for slot in 0..4 {
        for replacement in 0..candidates.len() {
            if one.chosen.contains(&replacement) {
                continue;
            }
            let mut layout = one.chosen.clone();
            layout[slot] = replacement;
            let points: Vec<Point3> = layout.iter().map(|&i| candidates[i]).collect();
            if let Some(other) = region_error(&points, 0.5, &region) {
                assert!(other.worst >= one.error.worst * (1.0 - 1e-12), "{layout:?}");
            }
        }
    }
}

#[test]
fn bad_requests_are_refused() {
    let candidates = table_grid();
    let region = region();
    assert!(choose_layout(&candidates, 2, 0.5, &region, Objective::Mean).is_err());
    assert!(choose_layout(&candidates, 11, 0.5, &region, Objective::Mean).is_err());
    assert!(choose_layout(&candidates[..2], 3, 0.5, &region, Objective::Mean).is_err());
    assert!(choose_layout(&candidates, 3, 0.5, &[], Objective::Mean).is_err());
    assert!(choose_layout(&candidates, 3, f64::NAN, &region, Objective::Mean).is_err());
    let line: Vec<Point3> = (0..5).map(|i| Point3::new(i as f64, 0.0, 0.0)).collect();
    let error = choose_layout(&line, 3, 0.5, &region, Objective::Mean).unwrap_err();
    assert!(error.to_string().contains("line"), "{error}");
}
