//! The paper's 3-point method: hand-checked cases, what it trusts, the triple
//! choice, degeneracy, reflections and residuals.

use std::f64::consts::FRAC_1_SQRT_2;

use framereg_core::diagnostics::Warning;
use framereg_core::metrics::{rotation_error, translation_error};
use framereg_core::testkit::{pairs_through, random_isometry, random_points};
use framereg_core::{
    Degeneracy, Estimator, Frame, Isometry3, Matrix4, Point3, PointPair, Problem, ReflectionCause,
    RegistrationError, Translation3, UnitQuaternion, Vector3,
};
use framereg_estimators::three_point::{
    EXHAUSTIVE_TRIPLE_LIMIT, intermediate_frame, three_point_transform, triple_lever_arm,
};
use framereg_estimators::{ThreePoint, TripleChoice};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The paper's R2: base rotated 45° about Z, shifted in X and Y (the shifts are
/// illustrative; the paper does not give them).
fn r2_world_from_robot() -> Isometry3 {
    Isometry3::from_parts(
        Translation3::new(600.0, -400.0, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 45f64.to_radians()),
    )
}

/// Seats of the paper's hand-guided cases: an isosceles right triangle with legs
/// `leg` (150 mm Short Hand, 300 mm Long Hand), at seat height 10 mm.
fn seats(leg: f64) -> [Point3; 3] {
    [
        Point3::new(0.0, 0.0, 10.0),
        Point3::new(leg, 0.0, 10.0),
        Point3::new(0.0, leg, 10.0),
    ]
}

/// Pairs `(robot, world)` for world points seen by a robot at `world_from_robot`.
fn pairs_for(world_from_robot: &Isometry3, points_in_world: &[Point3]) -> Vec<PointPair> {
    points_in_world
        .iter()
        .map(|&world| PointPair::new(world_from_robot.inverse() * world, world))
        .collect()
}

fn estimate(method: ThreePoint, pairs: &[PointPair]) -> framereg_core::Registration {
    method
        .estimate(&Problem::new(pairs))
        .expect("a proper triangle")
}

#[test]
fn paper_short_and_long_hand_on_r2_are_recovered() {
    let truth = r2_world_from_robot();
    let (c, s) = (FRAC_1_SQRT_2, FRAC_1_SQRT_2);
    #[rustfmt::skip]
    let expected = Matrix4::new(
        c,  -s,  0.0,  600.0,
        s,   c,  0.0, -400.0,
        0.0, 0.0, 1.0,   0.0,
        0.0, 0.0, 0.0,   1.0,
    );
    for leg in [150.0, 300.0] {
        let registration = estimate(ThreePoint::new(), &pairs_for(&truth, &seats(leg)));
        let found = registration.target_from_source;
        assert!(rotation_error(&found, &truth) < 1e-15, "leg {leg}");
        assert!(translation_error(&found, &truth) < 1e-12, "leg {leg}");
        assert!(
            (registration.matrix() - expected).abs().max() < 1e-12,
            "{}",
            registration.matrix()
        );
        assert!(registration.max_residual() < 1e-12);
        let triangle = *registration.triangle().expect("the triangle is reported");
        assert_eq!(triangle.indices, [0, 1, 2]);
        assert!((triangle.smallest_angle_deg - 45.0).abs() < 1e-9);
        assert!((triangle.p3_distance_from_line - leg).abs() < 1e-9);
    }
}

#[test]
fn paper_r1_axis_aligned_is_bit_exact() {
    // R1: base axes aligned with the world, shifted in X and Y. Every step of the
    // construction is exact here, so the result is too.
    let truth = Isometry3::translation(600.0, -400.0, 0.0);
    let registration = estimate(ThreePoint::new(), &pairs_for(&truth, &seats(150.0)));
    assert_eq!(
        registration.target_from_source.translation.vector,
        Vector3::new(600.0, -400.0, 0.0)
    );
    assert_eq!(
        registration.target_from_source.rotation,
        UnitQuaternion::identity()
    );
    assert!(registration.residuals.iter().all(|&r| r == 0.0));
}

#[test]
fn intermediate_frame_by_hand() {
    // p1 = (0,0,10), p2 = (150,0,10), p3 = (0,150,10): v1 = (150,0,0), v2 = (0,150,0),
    // x = (1,0,0), y = x × v2/|x × v2| = (0,0,1), z = x × y = (0,−1,0), all exact.
    let world_from_intermediate = intermediate_frame(seats(150.0)).unwrap();
    let h = world_from_intermediate.to_homogeneous();
    #[rustfmt::skip]
    let expected = Matrix4::new(
        1.0, 0.0,  0.0,  0.0,
        0.0, 0.0, -1.0,  0.0,
        0.0, 1.0,  0.0, 10.0,
        0.0, 0.0,  0.0,  1.0,
    );
    assert!((h - expected).abs().max() < 1e-15, "{h}");
}

#[test]
fn eq_11_is_the_product_of_the_two_intermediate_frames() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..20 {
        let robot: [Point3; 3] = random_points(&mut rng, 3, Point3::origin(), 800.0)
            .try_into()
            .unwrap();
        let world: [Point3; 3] = random_points(&mut rng, 3, Point3::new(500.0, 0.0, 0.0), 800.0)
            .try_into()
            .unwrap();
        // Not even congruent: Eq. 11 is defined for any two proper triangles.
        let world_from_intermediate = intermediate_frame(world).unwrap();
        let robot_from_intermediate = intermediate_frame(robot).unwrap();
        let product = world_from_intermediate * robot_from_intermediate.inverse();
        let kernel = three_point_transform(robot, world).unwrap();
        assert!(rotation_error(&kernel, &product) < 1e-14);
        assert!(translation_error(&kernel, &product) < 1e-10);
    }
}

#[test]
fn trusts_p1_then_the_direction_p1_p2_then_the_plane_of_p3() {
    let truth = r2_world_from_robot();
    let world = seats(300.0);
    let pairs = pairs_for(&truth, &world);
    let robot = [pairs[0].source, pairs[1].source, pairs[2].source];
    let exact = three_point_transform(robot, world).unwrap();

    // p3 moved within the plane, on the same side of the line p1p2: no change.
    for shift in [
        Vector3::new(40.0, 25.0, 0.0),
        Vector3::new(-120.0, -140.0, 0.0),
    ] {
        let moved = [world[0], world[1], world[2] + shift];
        let result = three_point_transform(robot, moved).unwrap();
        assert!(rotation_error(&result, &exact) < 1e-15, "{shift}");
        assert!(translation_error(&result, &exact) < 1e-12, "{shift}");
    }
    // p2 moved along the line p1p2: no change.
    let moved = [world[0], world[1] + Vector3::new(77.0, 0.0, 0.0), world[2]];
    let result = three_point_transform(robot, moved).unwrap();
    assert!(rotation_error(&result, &exact) < 1e-15);
    // p3 lifted out of the plane by δ: a roll of atan(δ / dist(p3, line)) about x.
    let delta = 3.0;
    let moved = [world[0], world[1], world[2] + Vector3::new(0.0, 0.0, delta)];
    let result = three_point_transform(robot, moved).unwrap();
    let roll = (delta / 300.0f64).atan();
    assert!((rotation_error(&result, &exact) - roll).abs() < 1e-13);
    // p2 moved across the line by δ: a tilt of atan(δ / |p2 − p1|).
    let moved = [world[0], world[1] + Vector3::new(0.0, delta, 0.0), world[2]];
    let result = three_point_transform(robot, moved).unwrap();
    assert!((rotation_error(&result, &exact) - (delta / 300.0f64).atan()).abs() < 1e-13);
}

#[test]
fn residuals_at_p1_p2_p3_have_the_shape_of_what_is_trusted() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let truth = r2_world_from_robot();
    for _ in 0..20 {
        let mut pairs = pairs_for(&truth, &seats(300.0));
        for pair in &mut pairs {
            pair.target += Vector3::from_fn(|_, _| rng.random_range(-2.0..2.0));
        }
        let registration = estimate(ThreePoint::new(), &pairs);
        let map = |i: usize| registration.target_from_source * pairs[i].source - pairs[i].target;
        let (p1, p2, p3) = (pairs[0].target, pairs[1].target, pairs[2].target);
        let normal = (p2 - p1).cross(&(p3 - p1)).normalize();
        assert!(map(0).norm() < 1e-12, "p1 is fitted exactly");
        assert!(
            map(1).cross(&(p2 - p1).normalize()).norm() < 1e-10,
            "p2 is off only along p1p2"
        );
        assert!(
            map(2).dot(&normal).abs() < 1e-10,
            "p3 is off only within the plane"
        );
    }
}

#[test]
fn residuals_cover_every_pair_so_extra_pairs_verify() {
    let truth = r2_world_from_robot();
    let world = [
        Point3::new(0.0, 0.0, 10.0),
        Point3::new(300.0, 0.0, 10.0),
        Point3::new(0.0, 300.0, 10.0),
        Point3::new(500.0, 500.0, 200.0),
        Point3::new(-200.0, 400.0, 50.0),
    ];
    let mut pairs = pairs_for(&truth, &world);
    pairs[4].target.x += 2.0; // one mis-measured verification point
    let registration = estimate(ThreePoint::new(), &pairs);
    assert_eq!(registration.residuals.len(), 5);
    assert!(registration.residuals[..4].iter().all(|&r| r < 1e-12));
    assert!((registration.residuals[4] - 2.0).abs() < 1e-12);
    assert!((registration.max_residual() - 2.0).abs() < 1e-12);
}

#[test]
fn first_skips_zero_weight_pairs() {
    let truth = r2_world_from_robot();
    let world = [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1000.0, 1000.0, 1000.0), // weight 0: never used
        Point3::new(300.0, 0.0, 0.0),
        Point3::new(0.0, 300.0, 0.0),
    ];
    let mut pairs = pairs_for(&truth, &world);
    pairs[1].target.x += 50.0;
    let weights = [1.0, 0.0, 1.0, 1.0];
    let problem = Problem::new(&pairs).with_weights(&weights);
    assert_eq!(TripleChoice::First.select(&problem), Some([0, 2, 3]));
    let registration = ThreePoint::new().estimate(&problem).unwrap();
    assert_eq!(registration.triangle().copied().unwrap().indices, [0, 2, 3]);
    assert!(rotation_error(&registration.target_from_source, &truth) < 1e-14);
    assert!(
        (registration.residuals[1] - 50.0).abs() < 1e-9,
        "still reported"
    );
}

/// The lever arm of an ordered triple of pairs, the smaller over the two frames.
fn lever_arm(pairs: &[PointPair], [a, b, c]: [usize; 3]) -> f64 {
    let source = [pairs[a].source, pairs[b].source, pairs[c].source];
    let target = [pairs[a].target, pairs[b].target, pairs[c].target];
    triple_lever_arm(&source).min(triple_lever_arm(&target))
}

#[test]
fn best_conditioned_is_the_largest_lever_arm_of_all_ordered_triples() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for trial in 0..10 {
        let truth = random_isometry(&mut rng, 1000.0);
        let count = 5 + trial;
        let points = random_points(&mut rng, count, Point3::origin(), 1000.0);
        let pairs = pairs_through(&truth, 1.0, &points);
        let chosen = TripleChoice::BestConditioned
            .select(&Problem::new(&pairs))
            .unwrap();
        let mut best = 0.0f64;
        for a in 0..count {
            for b in 0..count {
                for c in 0..count {
                    if a != b && b != c && a != c {
                        best = best.max(lever_arm(&pairs, [a, b, c]));
                    }
                }
            }
        }
        assert_eq!(lever_arm(&pairs, chosen), best, "trial {trial}: {chosen:?}");
    }
}

#[test]
fn best_conditioned_keeps_the_paper_order_on_the_paper_triangle() {
    // Legs 150 (base 0→1 and 0→2 tie at lever arm 150, the hypotenuse gives 106):
    // base 0→1 wins the tie, and p1 is the right-angle corner, nearer to p3.
    let pairs = pairs_for(&r2_world_from_robot(), &seats(150.0));
    assert_eq!(
        TripleChoice::BestConditioned.select(&Problem::new(&pairs)),
        Some([0, 1, 2])
    );
    // Listed hypotenuse first, it still starts at the right-angle corner.
    let reordered = [pairs[1], pairs[2], pairs[0]];
    assert_eq!(
        TripleChoice::BestConditioned.select(&Problem::new(&reordered)),
        Some([2, 0, 1])
    );
}

#[test]
fn best_conditioned_beats_first_on_a_poor_first_triple() {
    // The first three pairs are 5 mm from a line; the fourth spreads the set.
    let world = [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(300.0, 0.0, 0.0),
        Point3::new(150.0, 5.0, 0.0),
        Point3::new(0.0, 300.0, 0.0),
        Point3::new(300.0, 300.0, 0.0),
    ];
    let truth = r2_world_from_robot();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (mut first_error, mut best_error) = (0.0, 0.0);
    for _ in 0..50 {
        let mut pairs = pairs_for(&truth, &world);
        for pair in &mut pairs {
            pair.target += Vector3::from_fn(|_, _| rng.random_range(-0.5..0.5));
        }
        let first = estimate(ThreePoint::new(), &pairs);
        let best = estimate(
            ThreePoint::new().with_triple(TripleChoice::BestConditioned),
            &pairs,
        );
        first_error += rotation_error(&first.target_from_source, &truth);
        best_error += rotation_error(&best.target_from_source, &truth);
        let indices = best.triangle().copied().unwrap().indices;
        assert!(
            !indices.contains(&2),
            "the 5 mm point is never chosen: {indices:?}"
        );
        // The poor triple is flagged even though the whole set is well spread.
        assert!(first.diagnostics.warnings.iter().any(|w| matches!(
            w,
            Warning::NearlyCollinear {
                frame: Frame::Source,
                ..
            }
        )));
        assert!(
            best.diagnostics.warnings.is_empty(),
            "{:?}",
            best.diagnostics.warnings
        );
    }
    assert!(
        best_error * 10.0 < first_error,
        "best {best_error} vs first {first_error}"
    );
}

#[test]
fn farthest_point_heuristic_for_many_pairs_finds_the_outer_triangle() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let corners = [
        Point3::new(-500.0, -400.0, 0.0),
        Point3::new(900.0, -300.0, 50.0),
        Point3::new(0.0, 800.0, -20.0),
    ];
    // Many points inside the triangle (convex combinations), the corners in between.
    let mut world: Vec<Point3> = (0..200)
        .map(|_| {
            let (a, b) = (rng.random_range(0.05..0.9), rng.random_range(0.05..0.9));
            let (a, b) = if a + b > 0.95 {
                (0.95 - b, 0.95 - a)
            } else {
                (a, b)
            };
            corners[0] + (corners[1] - corners[0]) * a + (corners[2] - corners[0]) * b
        })
        .collect();
    world.insert(17, corners[0]);
    world.insert(80, corners[1]);
    world.insert(150, corners[2]);
    assert!(world.len() > EXHAUSTIVE_TRIPLE_LIMIT);
    let pairs = pairs_for(&r2_world_from_robot(), &world);
    let chosen = TripleChoice::BestConditioned
        .select(&Problem::new(&pairs))
        .unwrap();
    let mut sorted = chosen;
    sorted.sort_unstable();
    assert_eq!(sorted, [17, 80, 150]);
    let registration = estimate(
        ThreePoint::new().with_triple(TripleChoice::BestConditioned),
        &pairs,
    );
    assert!(registration.max_residual() < 1e-9);
}

#[test]
fn farthest_point_heuristic_is_close_to_the_exhaustive_optimum_on_random_clouds() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    for _ in 0..5 {
        let points = random_points(&mut rng, 60, Point3::origin(), 1000.0);
        let pairs = pairs_through(&random_isometry(&mut rng, 500.0), 1.0, &points);
        let heuristic = TripleChoice::BestConditioned
            .select(&Problem::new(&pairs))
            .unwrap();
        let mut best = 0.0f64;
        for a in 0..60 {
            for b in a + 1..60 {
                for c in b + 1..60 {
                    for order in [[a, b, c], [a, c, b], [b, c, a]] {
                        best = best.max(lever_arm(&pairs, order));
                    }
                }
            }
        }
        let found = lever_arm(&pairs, heuristic);
        assert!(found > 0.5 * best, "heuristic {found} vs optimum {best}");
    }
}

#[test]
fn best_conditioned_is_permutation_invariant() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let points = random_points(&mut rng, 10, Point3::origin(), 1000.0);
    let mut pairs = pairs_through(&random_isometry(&mut rng, 500.0), 1.0, &points);
    for pair in &mut pairs {
        pair.target += Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
    }
    let method = ThreePoint::new().with_triple(TripleChoice::BestConditioned);
    let original = estimate(method, &pairs);
    let reversed: Vec<PointPair> = pairs.iter().rev().copied().collect();
    let permuted = estimate(method, &reversed);
    let map = |[a, b, c]: [usize; 3]| [9 - a, 9 - b, 9 - c];
    assert_eq!(
        map(permuted.triangle().copied().unwrap().indices),
        original.triangle().copied().unwrap().indices
    );
    assert!(rotation_error(&permuted.target_from_source, &original.target_from_source) < 1e-14);
}

#[test]
fn select_needs_three_usable_pairs() {
    let pairs = pairs_for(&Isometry3::identity(), &seats(100.0));
    let weights = [1.0, 0.0, 1.0];
    let problem = Problem::new(&pairs).with_weights(&weights);
    assert_eq!(TripleChoice::First.select(&problem), None);
    assert_eq!(TripleChoice::BestConditioned.select(&problem), None);
}

#[test]
fn a_degenerate_first_triple_is_an_error_naming_the_frame() {
    let truth = r2_world_from_robot();
    // The whole set is a fine triangle; the first three pairs are collinear.
    let world = [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(100.0, 0.0, 0.0),
        Point3::new(200.0, 0.0, 0.0),
        Point3::new(0.0, 300.0, 0.0),
    ];
    let pairs = pairs_for(&truth, &world);
    let error = ThreePoint::new()
        .estimate(&Problem::new(&pairs))
        .unwrap_err();
    assert!(
        matches!(
            error,
            RegistrationError::Degenerate {
                frame: Frame::Source,
                kind: Degeneracy::Collinear,
                ..
            }
        ),
        "{error:?}"
    );
    // The best-conditioned triple avoids it.
    let best = ThreePoint::new().with_triple(TripleChoice::BestConditioned);
    assert!(best.estimate(&Problem::new(&pairs)).is_ok());

    // Only the target triple collinear (an inconsistent measurement): the target is named.
    let mut pairs = pairs_for(&truth, &seats(150.0));
    pairs.push(PointPair::new(
        Point3::new(0.0, 0.0, 500.0),
        Point3::new(1.0, 1.0, 600.0),
    ));
    pairs[2].target = Point3::new(75.0, 0.0, 10.0);
    let error = ThreePoint::new()
        .estimate(&Problem::new(&pairs))
        .unwrap_err();
    assert!(
        matches!(
            error,
            RegistrationError::Degenerate {
                frame: Frame::Target,
                ..
            }
        ),
        "{error:?}"
    );

    // A coincident first triple in a well-spread set.
    let world = [Point3::new(5.0, 5.0, 5.0); 3]
        .into_iter()
        .chain([Point3::new(300.0, 0.0, 0.0), Point3::new(0.0, 300.0, 0.0)])
        .collect::<Vec<_>>();
    let error = ThreePoint::new()
        .estimate(&Problem::new(&pairs_for(&truth, &world)))
        .unwrap_err();
    assert!(
        matches!(
            error,
            RegistrationError::Degenerate {
                frame: Frame::Source,
                kind: Degeneracy::Coincident,
                ..
            }
        ),
        "{error:?}"
    );
}

#[test]
fn kernel_errors_name_the_point_and_the_frame() {
    let good = seats(150.0);
    let mut bad = good;
    bad[2].y = f64::NAN;
    assert!(matches!(
        three_point_transform(good, bad),
        Err(RegistrationError::NonFinite {
            index: 2,
            field: framereg_core::Field::Target
        })
    ));
    bad[1].x = f64::INFINITY;
    assert!(matches!(
        three_point_transform(bad, good),
        Err(RegistrationError::NonFinite {
            index: 1,
            field: framereg_core::Field::Source
        })
    ));
    let collinear = [
        Point3::origin(),
        Point3::new(1.0, 1.0, 1.0),
        Point3::new(3.0, 3.0, 3.0),
    ];
    assert!(matches!(
        three_point_transform(collinear, good),
        Err(RegistrationError::Degenerate {
            frame: Frame::Source,
            kind: Degeneracy::Collinear,
            ..
        })
    ));
    // Coincident far from the origin: a 1e-7 triangle at 1e6 is below rounding.
    let far = Point3::new(1e6, 1e6, 1e6);
    let tiny = [
        far,
        far + Vector3::new(1e-7, 0.0, 0.0),
        far + Vector3::new(0.0, 1e-7, 0.0),
    ];
    assert!(matches!(
        three_point_transform(good, tiny),
        Err(RegistrationError::Degenerate {
            frame: Frame::Target,
            kind: Degeneracy::Coincident,
            ..
        })
    ));
    // Overflowing coordinates are refused rather than turned into garbage.
    let huge = [
        Point3::origin(),
        Point3::new(1e200, 0.0, 0.0),
        Point3::new(0.0, 1e200, 0.0),
    ];
    assert!(three_point_transform(huge, good).is_err());
    assert!(intermediate_frame(huge).is_none());
}

#[test]
fn the_triangle_test_agrees_with_the_whole_set_test_on_three_points() {
    // Nearly collinear triangles just above and below the collinear threshold:
    // the kernel and `Diagnostics::prefit` (via the estimator) decide alike.
    // σ₂/σ₁ = height · √(1/7500): the threshold 1e-6 sits at height 8.66e-5.
    let mut verdicts = Vec::new();
    for height in [1e-3, 1e-4, 9e-5, 8.5e-5, 5e-5, 1e-5] {
        let world = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(100.0, 0.0, 0.0),
            Point3::new(50.0, height, 0.0),
        ];
        let pairs = pairs_for(&Isometry3::identity(), &world);
        let kernel = three_point_transform(world, world).is_ok();
        let estimator = ThreePoint::new().estimate(&Problem::new(&pairs)).is_ok();
        assert_eq!(kernel, estimator, "height {height}");
        verdicts.push(kernel);
    }
    assert_eq!(verdicts, [true, true, true, false, false, false]);
}

#[test]
fn a_mirrored_triangle_cannot_be_detected_but_more_pairs_can() {
    let mirror = |p: Point3| Point3::new(p.x, p.y, -p.z);
    let world = [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(300.0, 0.0, 50.0),
        Point3::new(0.0, 300.0, 100.0),
        Point3::new(200.0, 200.0, 400.0),
        Point3::new(-100.0, 250.0, -300.0),
    ];
    let pairs: Vec<PointPair> = world
        .iter()
        .map(|&p| PointPair::new(mirror(p), p))
        .collect();
    // Three points: the mirror image is congruent, fitted exactly, nothing to report.
    let three = estimate(ThreePoint::new(), &pairs[..3]);
    assert!(three.max_residual() < 1e-9);
    assert!(three.diagnostics.reflection.is_none());
    // Five well-spread points: the reflection is reported, the residuals show it.
    let five = estimate(ThreePoint::new(), &pairs);
    let report = five.diagnostics.reflection.expect("a reflection is wanted");
    assert_eq!(report.cause, ReflectionCause::MirrorImage);
    assert!(five.max_residual() > 100.0);
    assert!(
        five.diagnostics
            .warnings
            .iter()
            .any(|w| matches!(w, Warning::Reflection(_)))
    );
}

#[test]
fn choice_names_parse_and_deserialize() {
    use serde::Deserialize;
    use serde::de::IntoDeserializer;
    use serde::de::value::Error;
    for choice in [TripleChoice::First, TripleChoice::BestConditioned] {
        assert_eq!(choice.name().parse::<TripleChoice>().unwrap(), choice);
        let from_serde = TripleChoice::deserialize(choice.name().into_deserializer());
        assert_eq!(from_serde, Ok::<_, Error>(choice));
    }
    assert_eq!(
        "BEST-conditioned".parse::<TripleChoice>().unwrap(),
        TripleChoice::BestConditioned
    );
    let error = "worst".parse::<TripleChoice>().unwrap_err();
    assert!(matches!(&error, RegistrationError::InvalidParameter { name, .. } if name == "triple"));
    assert!(
        TripleChoice::deserialize("worst".into_deserializer())
            .map_err(|e: Error| e)
            .is_err()
    );
}

fn triangle_strategy() -> impl Strategy<Value = [Point3; 3]> {
    let point = || prop::array::uniform3(-1000.0..1000.0f64).prop_map(Point3::from);
    [point(), point(), point()].prop_filter("a proper triangle", |[a, b, c]| {
        let twice_area = (b - a).cross(&(c - a)).norm();
        let longest = (b - a).norm().max((c - a).norm()).max((c - b).norm());
        twice_area > 1e-2 * longest * longest
    })
}

proptest! {
    #[test]
    fn recovers_any_transform_from_any_proper_triangle(
        triangle in triangle_strategy(),
        axis_angle in prop::array::uniform3(-3.0..3.0f64),
        shift in prop::array::uniform3(-5000.0..5000.0f64),
    ) {
        let truth = Isometry3::new(Vector3::from(shift), Vector3::from(axis_angle));
        let world = triangle.map(|p| truth * p);
        let found = three_point_transform(triangle, world).unwrap();
        prop_assert!(rotation_error(&found, &truth) < 1e-9);
        prop_assert!(translation_error(&found, &truth) < 1e-9 * 5000.0);
        // Swapping the frames gives the inverse.
        let back = three_point_transform(world, triangle).unwrap();
        prop_assert!(rotation_error(&back, &found.inverse()) < 1e-12);
    }
}

#[test]
fn exact_from_micrometres_to_gigametres() {
    // The bad-input range of the issue: coordinates from 1e-6 to 1e9, noiseless,
    // exact to relative 1e-12.
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for scale in [1e-6, 1e-3, 1.0, 1e3, 1e6, 1e9] {
        for _ in 0..10 {
            let unit = random_isometry(&mut rng, 1.0);
            let truth = Isometry3::from_parts(
                Translation3::from(unit.translation.vector * scale),
                unit.rotation,
            );
            let points: Vec<Point3> = random_points(&mut rng, 5, Point3::origin(), 1.0)
                .into_iter()
                .map(|p| p * scale)
                .collect();
            let pairs = pairs_through(&truth, 1.0, &points);
            for method in [
                ThreePoint::new(),
                ThreePoint::new().with_triple(TripleChoice::BestConditioned),
            ] {
                let registration = estimate(method, &pairs);
                let found = registration.target_from_source;
                assert!(rotation_error(&found, &truth) < 1e-12, "scale {scale:e}");
                assert!(
                    translation_error(&found, &truth) < 1e-12 * scale,
                    "scale {scale:e}"
                );
                assert!(
                    registration.max_residual() < 1e-12 * scale,
                    "scale {scale:e}"
                );
            }
        }
    }
}
