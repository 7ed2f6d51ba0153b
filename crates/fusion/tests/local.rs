//! Local registrations and seat re-centring: continuity of the blend, jumps of the
//! nearest zone, merging, cross-validation, inverse maps, serde, typed errors.

mod common;

use framereg_core::metrics::{orthogonality_defect, rotation_error};
use framereg_core::{
    Estimator, Isometry3, Mapping, Point3, PointPair, Problem, RegistrationError, Vector3,
};
use framereg_estimators::{Kabsch, Umeyama};
use framereg_fusion::local::{
    Bandwidth, LocalConfig, LocalRegistrations, QueryMode, Seat, SeatAnchor, SeatConfig,
    SeatCorrections, SmallZones, ZoneCount,
};
use framereg_fusion::{FusionError, FusionModel, Warning};

fn fixed(k: usize) -> LocalConfig {
    LocalConfig::new()
        .with_zones(ZoneCount::Fixed(k))
        .with_bandwidth(Bandwidth::Relative(0.5))
}

/// The point on the segment between the centres of zones `a` and `b` where the
/// nearest zone changes, found by bisection.
fn border(model: &LocalRegistrations, a: usize, b: usize) -> Point3 {
    let (mut p, mut q) = (model.zones()[a].center, model.zones()[b].center);
    for _ in 0..200 {
        let mid = nalgebra::center(&p, &q);
        if model.zone_of(&mid) == model.zone_of(&p) {
            p = mid;
        } else {
            q = mid;
        }
    }
    nalgebra::center(&p, &q)
}

#[test]
fn the_blend_is_continuous_where_the_nearest_zone_jumps() {
    let pairs = common::registration_pairs(1, 400, 0.05);
    let model = LocalRegistrations::fit(&Problem::new(&pairs), &Kabsch::new(), &fixed(6)).unwrap();
    let blended = model.clone().with_mode(QueryMode::Blended);
    let (a, b) = (0, model.zone_of(&model.zones()[1].center));
    let at = border(&model, a, b);
    let direction = (model.zones()[b].center - model.zones()[a].center).normalize();
    let step = 1e-6;
    let before = at - direction * step;
    let after = at + direction * step;
    let jump = (model.map_point(&after) - model.map_point(&before)).norm();
    let blend_jump = (blended.map_point(&after) - blended.map_point(&before)).norm();
    assert!(
        jump > 0.05,
        "the nearest-zone map jumps at the border (by {jump} mm)"
    );
    // The blend moves by the step times its local stretch (≈ 1): no jump at all.
    assert!(
        blend_jump < 3.0 * 2.0 * step,
        "the blend moved {blend_jump} mm across the border"
    );

    // Continuity along a whole line through the volume: no step of the blend is
    // larger than a Lipschitz bound times the step length.
    let start = Point3::new(150.0, -550.0, -150.0);
    let end = Point3::new(1250.0, 550.0, 950.0);
    let n = 20_000;
    let h = (end - start).norm() / n as f64;
    let mut largest_blend: f64 = 0.0;
    let mut largest_nearest: f64 = 0.0;
    let mut previous = (blended.map_point(&start), model.map_point(&start));
    for i in 1..=n {
        let p = start + (end - start) * (i as f64 / n as f64);
        let now = (blended.map_point(&p), model.map_point(&p));
        largest_blend = largest_blend.max((now.0 - previous.0).norm() / h);
        largest_nearest = largest_nearest.max((now.1 - previous.1).norm() / h);
        previous = now;
    }
    assert!(largest_blend < 1.2, "blend stretch {largest_blend}");
    assert!(
        largest_nearest > 2.0,
        "nearest-zone jumps show as a large stretch ({largest_nearest})"
    );
}

#[test]
fn zones_fit_their_regions_better_than_one_registration() {
    let pairs = common::registration_pairs(2, 600, 0.05);
    let problem = Problem::new(&pairs);
    let global = Kabsch::new().estimate(&problem).unwrap();
    let model = LocalRegistrations::fit(&problem, &Kabsch::new(), &fixed(8)).unwrap();
    assert_eq!(model.zones().len(), 8);
    assert_eq!(model.method(), "kabsch");
    let points: usize = model.zones().iter().map(|z| z.points).sum();
    assert_eq!(points, pairs.len());
    let rms = (model
        .zones()
        .iter()
        .map(|z| z.rms * z.rms * z.points as f64)
        .sum::<f64>()
        / points as f64)
        .sqrt();
    assert!(
        rms < 0.6 * global.rms(),
        "zones rms {rms} vs global {}",
        global.rms()
    );
    for zone in model.zones() {
        let r = zone
            .target_from_source
            .rotation
            .to_rotation_matrix()
            .into_inner();
        assert!(orthogonality_defect(&r) < 1e-12);
    }
}

#[test]
fn cross_validation_uses_one_zone_for_a_rigid_robot_and_many_for_a_distorted_one() {
    let truth = common::world_from_robot();
    let mut rng_points = common::held_out(3, 300);
    let rigid: Vec<PointPair> = rng_points
        .drain(..)
        .enumerate()
        .map(|(i, p)| {
            let noise = Vector3::new(
                ((i * 7) % 11) as f64 - 5.0,
                ((i * 3) % 7) as f64 - 3.0,
                ((i * 5) % 13) as f64 - 6.0,
            ) * 0.02;
            PointPair::new(p, truth * p + noise)
        })
        .collect();
    let model = LocalRegistrations::fit(&Problem::new(&rigid), &Kabsch::new(), &LocalConfig::new())
        .unwrap();
    let selection = model.selection().unwrap();
    assert!(
        model.zones().len() <= 2,
        "a rigid robot needs one zone, got {} ({selection:?})",
        model.zones().len()
    );

    let distorted = common::registration_pairs(4, 300, 0.05);
    let model = LocalRegistrations::fit(
        &Problem::new(&distorted),
        &Kabsch::new(),
        &LocalConfig::new(),
    )
    .unwrap();
    let selection = model.selection().unwrap();
    assert!(
        model.zones().len() >= 8,
        "a distorted robot wants many zones, got {}",
        model.zones().len()
    );
    assert_eq!(
        selection.zones,
        selection
            .scores
            .iter()
            .min_by(|a, b| a.nearest.total_cmp(&b.nearest))
            .unwrap()
            .zones
    );
}

#[test]
fn small_zones_are_merged_or_refused() {
    // Two big clusters and a far-away cluster of four points.
    let truth = common::world_from_robot();
    let mut points: Vec<Point3> = Vec::new();
    for i in 0..40 {
        let f = i as f64;
        points.push(Point3::new(f * 10.0, (f * 7.0) % 90.0, (f * 13.0) % 70.0));
        points.push(Point3::new(
            2000.0 + f * 10.0,
            (f * 11.0) % 80.0,
            (f * 3.0) % 60.0,
        ));
    }
    for i in 0..4 {
        points.push(Point3::new(
            1000.0 + i as f64,
            5000.0 + 3.0 * i as f64,
            (i * i) as f64,
        ));
    }
    let pairs: Vec<PointPair> = points
        .iter()
        .map(|p| PointPair::new(*p, truth * p))
        .collect();
    let problem = Problem::new(&pairs);
    let merged = LocalRegistrations::fit(&problem, &Kabsch::new(), &fixed(3)).unwrap();
    assert_eq!(merged.zones().len(), 2);
    assert!(
        merged
            .warnings()
            .iter()
            .any(|w| matches!(w, Warning::ZoneMerged { points: 4, .. })),
        "{:?}",
        merged.warnings()
    );
    let refused = LocalRegistrations::fit(
        &problem,
        &Kabsch::new(),
        &fixed(3).with_small_zones(SmallZones::Refuse),
    );
    assert!(
        matches!(
            refused,
            Err(FusionError::ZoneUnfit {
                points: 4,
                source: RegistrationError::TooFewPairs { .. },
                ..
            })
        ),
        "{refused:?}"
    );
}

#[test]
fn degenerate_zones_are_merged() {
    // One cluster is a line of points: its rotation about the line is undetermined.
    let truth = common::world_from_robot();
    let mut points: Vec<Point3> = (0..60)
        .map(|i| {
            Point3::new(
                (i % 6) as f64 * 40.0,
                (i / 6) as f64 * 30.0,
                ((i * 7) % 5) as f64 * 20.0,
            )
        })
        .collect();
    points.extend((0..20).map(|i| Point3::new(3000.0 + i as f64 * 10.0, 0.0, 0.0)));
    let pairs: Vec<PointPair> = points
        .iter()
        .map(|p| PointPair::new(*p, truth * p))
        .collect();
    let model = LocalRegistrations::fit(&Problem::new(&pairs), &Kabsch::new(), &fixed(2)).unwrap();
    assert_eq!(model.zones().len(), 1);
    assert!(
        matches!(&model.warnings()[0], Warning::ZoneMerged { points: 20, reason, .. } if reason.contains("collinear"))
    );
    // Without merging the fit is refused and says why.
    let refused = LocalRegistrations::fit(
        &Problem::new(&pairs),
        &Kabsch::new(),
        &fixed(2).with_small_zones(SmallZones::Refuse),
    );
    assert!(matches!(
        refused,
        Err(FusionError::ZoneUnfit {
            source: RegistrationError::Degenerate { .. },
            ..
        })
    ));
}

#[test]
fn any_estimator_fits_the_zones() {
    let pairs = common::registration_pairs(5, 200, 0.0);
    let umeyama: &dyn Estimator = &Umeyama::new();
    let model = LocalRegistrations::fit(&Problem::new(&pairs), umeyama, &fixed(4)).unwrap();
    assert_eq!(model.method(), "umeyama");
    assert_eq!(model.zones().len(), 4);
    // The distortion stretches the far zones a little: Umeyama's scale takes it up.
    assert!(model.zones().iter().all(|z| (z.scale - 1.0).abs() < 0.02));
    assert!(model.zones().iter().any(|z| z.scale != 1.0));
    // The paper's own method, by name, as the command line builds it.
    let three_point = framereg_estimators::registry::create("three-point", &[]).unwrap();
    let model =
        LocalRegistrations::fit(&Problem::new(&pairs), three_point.as_ref(), &fixed(4)).unwrap();
    assert_eq!(model.method(), "three-point");
    assert_eq!(model.zones().len(), 4);
}

#[test]
fn inverse_maps_undo_the_forward_maps() {
    let pairs = common::registration_pairs(6, 300, 0.05);
    let model = LocalRegistrations::fit(&Problem::new(&pairs), &Kabsch::new(), &fixed(6)).unwrap();
    for mode in [QueryMode::Nearest, QueryMode::Blended] {
        let model = model.clone().with_mode(mode);
        for p in common::held_out(8, 200) {
            let y = model.map_point(&p);
            let back = model.inverse_map_point(&y).unwrap();
            // Near a border the nearest-zone map may have a gap or an overlap.
            if mode == QueryMode::Blended || model.zone_of(&back) == model.zone_of(&p) {
                assert!((back - p).norm() < 1e-6, "{mode:?}: {p} -> {y} -> {back}");
            }
            let pose = Isometry3::new(p.coords, Vector3::new(0.1, 0.2, 0.3));
            let mapped = model.map_pose(&pose);
            assert!((mapped.translation.vector - y.coords).norm() < 1e-9);
            let r = mapped.rotation.to_rotation_matrix().into_inner();
            assert!(orthogonality_defect(&r) < 1e-12);
            if mode == QueryMode::Blended {
                let back = model.inverse_map_pose(&mapped).unwrap();
                assert!(
                    rotation_error(&back, &pose) < 1e-6
                        && (back.translation.vector - pose.translation.vector).norm() < 1e-6
                );
            }
        }
    }
}

#[test]
fn the_model_round_trips_through_json() {
    let pairs = common::registration_pairs(7, 150, 0.05);
    let model = LocalRegistrations::fit(
        &Problem::new(&pairs),
        &Kabsch::new(),
        &LocalConfig::new().with_mode(QueryMode::Blended),
    )
    .unwrap();
    let json = serde_json::to_string_pretty(&model).unwrap();
    let back: LocalRegistrations = serde_json::from_str(&json).unwrap();
    assert_eq!(back, model);
    let tagged = FusionModel::from(model.clone()).to_json().unwrap();
    let loaded = FusionModel::from_json(&tagged).unwrap();
    assert_eq!(loaded.kind(), "local");
    for p in common::held_out(9, 100) {
        assert_eq!(back.map_point(&p), model.map_point(&p));
        assert_eq!(loaded.map_point(&p), model.map_point(&p));
    }
    // A hand-edited file with a bad bandwidth is refused, not loaded.
    let broken = json.replacen("\"bandwidth\": ", "\"bandwidth\": -", 1);
    assert!(serde_json::from_str::<LocalRegistrations>(&broken).is_err());
}

#[test]
fn batch_queries_match_single_queries() {
    let pairs = common::registration_pairs(10, 300, 0.05);
    let model = LocalRegistrations::fit(&Problem::new(&pairs), &Kabsch::new(), &fixed(5)).unwrap();
    let queries = common::held_out(11, 5000);
    for mode in [QueryMode::Nearest, QueryMode::Blended] {
        let model = model.clone().with_mode(mode);
        let batch = model.map_points(&queries);
        for (p, y) in queries.iter().zip(&batch) {
            assert_eq!(*y, model.map_point(p));
        }
    }
}

#[test]
fn fitting_is_deterministic_and_seeded() {
    let pairs = common::registration_pairs(12, 150, 0.05);
    let config = LocalConfig::new().with_mode(QueryMode::Blended);
    let a = LocalRegistrations::fit(&Problem::new(&pairs), &Kabsch::new(), &config).unwrap();
    let b = LocalRegistrations::fit(&Problem::new(&pairs), &Kabsch::new(), &config).unwrap();
    assert_eq!(a, b);
}

#[test]
fn bad_input_and_configuration_give_typed_errors() {
    let mut pairs = common::registration_pairs(13, 50, 0.05);
    pairs[7].source.y = f64::NAN;
    let error =
        LocalRegistrations::fit(&Problem::new(&pairs), &Kabsch::new(), &fixed(2)).unwrap_err();
    assert!(
        matches!(
            error,
            FusionError::Registration(RegistrationError::NonFinite { index: 7, .. })
        ),
        "{error}"
    );
    let pairs = common::registration_pairs(13, 50, 0.05);
    let problem = Problem::new(&pairs);
    assert!(LocalRegistrations::fit(&problem, &Kabsch::new(), &fixed(0)).is_err());
    assert!(LocalRegistrations::fit(&problem, &Kabsch::new(), &fixed(2).with_folds(1)).is_err());
    assert!(
        LocalRegistrations::fit(
            &problem,
            &Kabsch::new(),
            &fixed(2).with_bandwidth(Bandwidth::Absolute(-1.0))
        )
        .is_err()
    );
    assert!(
        LocalRegistrations::fit(&Problem::new(&pairs[..2]), &Kabsch::new(), &fixed(1)).is_err()
    );
    assert!("many".parse::<ZoneCount>().is_err());
}

#[test]
fn zero_weight_pairs_are_left_out() {
    let mut pairs = common::registration_pairs(14, 120, 0.05);
    pairs.push(PointPair::new(
        Point3::new(700.0, 0.0, 400.0),
        Point3::new(1e6, 1e6, 1e6),
    ));
    let mut weights = vec![1.0; pairs.len()];
    *weights.last_mut().unwrap() = 0.0;
    let model = LocalRegistrations::fit(
        &Problem::new(&pairs).with_weights(&weights),
        &Kabsch::new(),
        &fixed(2),
    )
    .unwrap();
    assert_eq!(model.zones().iter().map(|z| z.points).sum::<usize>(), 120);
    assert!(model.zones().iter().all(|z| z.rms < 5.0));
}

/// The paper's six verification seats (Tables II–III), nominal world poses.
fn paper_seats() -> Vec<Isometry3> {
    [
        [50.0, -400.0],
        [575.0, -525.0],
        [1175.0, -400.0],
        [1175.0, 425.0],
        [575.0, 550.0],
        [50.0, 425.0],
    ]
    .iter()
    .map(|&[x, y]| {
        Isometry3::new(
            Vector3::new(x, y, 10.0),
            Vector3::x() * std::f64::consts::PI,
        )
    })
    .collect()
}

#[test]
fn seats_report_errors_growing_with_distance_and_re_centre_the_registration() {
    // The robot's reported pose when seated is where it really is, seen through its
    // distorted kinematics; the global registration comes from points near the base.
    let world_from_robot = common::world_from_robot();
    let robot_from_world = world_from_robot.inverse();
    // Solve actual(p) = robot_from_world * nominal for the reported p (fixed point).
    let reported_of = |nominal: &Isometry3| {
        let target = robot_from_world * Point3::from(nominal.translation.vector);
        let mut p = target;
        for _ in 0..50 {
            p = target - (common::actual(&p) - p);
        }
        Isometry3::from_parts(
            p.coords.into(),
            robot_from_world.rotation * nominal.rotation,
        )
    };
    let seats: Vec<Seat> = paper_seats()
        .iter()
        .enumerate()
        .map(|(i, n)| Seat::new(*n, reported_of(n)).named(format!("seat {}", i + 1)))
        .collect();
    // Registered near the world origin, as the paper's hand-guided triangles were.
    let near_origin = robot_from_world * Point3::new(150.0, 0.0, 100.0);
    let near_base: Vec<PointPair> = (0..27)
        .map(|i| {
            let offset = Vector3::new(
                (i % 3) as f64 - 1.0,
                ((i / 3) % 3) as f64 - 1.0,
                (i / 9) as f64 - 1.0,
            ) * 150.0;
            let p = near_origin + offset;
            PointPair::new(p, common::truth(&p))
        })
        .collect();
    let global = Kabsch::new().estimate(&Problem::new(&near_base)).unwrap();
    let corrections = SeatCorrections::new(&global, &seats, &SeatConfig::new()).unwrap();
    // Tables II–III: the self-reported error is the registration's real error at
    // the seat, and it is larger at the seats far from where it was registered.
    for (seat, error) in seats.iter().zip(&corrections.errors) {
        let real = (global.map_point(&Point3::from(seat.reported_in_source.translation.vector))
            - Point3::from(seat.nominal_in_target.translation.vector))
        .norm();
        assert!((error.translation - real).abs() < 1e-9);
    }
    let near = corrections.errors[0]
        .translation
        .max(corrections.errors[5].translation);
    let far = corrections.errors[2]
        .translation
        .min(corrections.errors[3].translation);
    assert!(far > near, "near {near} mm, far {far} mm");
    assert!((corrections.errors[2].distance_from_origin - 1241.26).abs() < 0.01);
    // At every seat, in both modes and with both anchors, the seat's nominal pose.
    for anchor in [SeatAnchor::Position, SeatAnchor::Pose] {
        for mode in [QueryMode::Nearest, QueryMode::Blended] {
            let config = SeatConfig::new()
                .with_anchor(anchor)
                .with_mode(mode)
                .with_relative_bandwidth(0.2);
            let model = SeatCorrections::new(&global, &seats, &config).unwrap();
            for seat in &seats {
                let mapped = model.map_pose(&seat.reported_in_source);
                let error =
                    (mapped.translation.vector - seat.nominal_in_target.translation.vector).norm();
                // The nearest seat is exact; the blend leaks e^(-d²/2h²) of its neighbours.
                let tolerance = if mode == QueryMode::Nearest {
                    1e-9
                } else {
                    1e-4
                };
                assert!(error < tolerance, "{anchor:?} {mode:?}: {error}");
            }
        }
    }
    // Near a far seat, the re-centred registration beats the global one.
    let probe = reported_of(&Isometry3::translation(1150.0, -380.0, 40.0));
    let truth = common::truth(&Point3::from(probe.translation.vector));
    let p = Point3::from(probe.translation.vector);
    let before = (global.map_point(&p) - truth).norm();
    let after = (corrections.map_point(&p) - truth).norm();
    assert!(
        after < before / 3.0,
        "global {before} mm, seat-corrected {after} mm"
    );
    assert_eq!(corrections.seat_of(&p), 2);
    let json = FusionModel::from(corrections.clone()).to_json().unwrap();
    assert_eq!(
        FusionModel::from_json(&json).unwrap().map_point(&p),
        corrections.map_point(&p)
    );
    assert!(SeatCorrections::new(&global, &[], &SeatConfig::new()).is_err());
}

/// Issue 17: `local --zones 100000` ran for ever; a count the data cannot
/// support is refused at once, saying how many it can.
#[test]
fn more_zones_than_the_data_supports_are_refused_at_once() {
    let pairs = common::registration_pairs(15, 120, 0.05);
    let problem = Problem::new(&pairs);
    let started = std::time::Instant::now();
    let error = LocalRegistrations::fit(&problem, &Kabsch::new(), &fixed(100_000)).unwrap_err();
    assert!(started.elapsed().as_secs() < 5, "{:?}", started.elapsed());
    let message = error.to_string();
    assert!(message.contains("at most 20"), "{message}");
    assert!(matches!(error, FusionError::InvalidParameter { .. }));
    // The largest supported count still fits.
    assert!(LocalRegistrations::fit(&problem, &Kabsch::new(), &fixed(20)).is_ok());
    assert!(LocalRegistrations::fit(&problem, &Kabsch::new(), &fixed(21)).is_err());
}

#[test]
fn coincident_and_nearly_coincident_sources_do_not_panic() {
    let truth = common::world_from_robot();
    let same: Vec<PointPair> = (0..30)
        .map(|_| {
            PointPair::new(
                Point3::new(1.0, 2.0, 3.0),
                truth * Point3::new(1.0, 2.0, 3.0),
            )
        })
        .collect();
    for k in [1, 2, 5] {
        let result = LocalRegistrations::fit(&Problem::new(&same), &Kabsch::new(), &fixed(k));
        assert!(
            result.is_err(),
            "k = {k}: coincident points cannot be registered"
        );
    }
    let auto = LocalRegistrations::fit(&Problem::new(&same), &Kabsch::new(), &LocalConfig::new());
    assert!(auto.is_err());
    // Two distinct places only, asked for more zones than places.
    let two: Vec<PointPair> = (0..40)
        .map(|i| {
            let p = if i % 2 == 0 {
                Point3::new(0.0, 0.0, 0.0)
            } else {
                Point3::new(100.0, 50.0, 20.0)
            };
            PointPair::new(p, truth * p)
        })
        .collect();
    assert!(LocalRegistrations::fit(&Problem::new(&two), &Kabsch::new(), &fixed(4)).is_err());
}

/// Issue 16: `--zones auto` says when the count it chose is the top of its
/// search range, and not otherwise.
#[test]
fn a_zone_count_at_the_top_of_the_search_is_warned_about() {
    let at_top = |model: &LocalRegistrations| {
        model
            .warnings()
            .iter()
            .any(|w| matches!(w, framereg_fusion::Warning::ZoneCountAtTop { .. }))
    };
    let distorted = common::registration_pairs(4, 300, 0.05);
    let capped = LocalConfig::new().with_zones(ZoneCount::Auto { max: 3 });
    let model =
        LocalRegistrations::fit(&Problem::new(&distorted), &Kabsch::new(), &capped).unwrap();
    assert_eq!(model.selection().unwrap().zones, 3);
    assert!(at_top(&model), "{:?}", model.warnings());
    let model =
        LocalRegistrations::fit(&Problem::new(&distorted), &Kabsch::new(), &fixed(3)).unwrap();
    assert!(!at_top(&model), "a fixed count is no search");
    let rigid: Vec<PointPair> = common::held_out(3, 300)
        .into_iter()
        .map(|p| PointPair::new(p, common::world_from_robot() * p))
        .collect();
    let model = LocalRegistrations::fit(&Problem::new(&rigid), &Kabsch::new(), &LocalConfig::new())
        .unwrap();
    assert!(!at_top(&model), "{:?}", model.warnings());
}

/// Issue 12: the zones and their cross-validation folds are fitted on the cheap
/// path (`fit` and the refusals of `estimate`). Through an estimator whose `fit`
/// is its own `estimate` — every inner call the old, rich way — the scores, the
/// chosen zone count and bandwidth, the zones and the merges are the same to the
/// bit on a few seeded sets (one with a degenerate cluster that is merged, one
/// weighted, one fitted by RANSAC); and the cheap path never calls `estimate`.
#[test]
fn the_cheap_path_chooses_as_the_rich_path_did() {
    let truth = common::world_from_robot();
    let mut with_line = common::registration_pairs(41, 160, 0.05);
    with_line.extend((0..20).map(|i| {
        let p = Point3::new(3000.0 + i as f64 * 10.0, 0.0, 0.0);
        PointPair::new(p, truth * p)
    }));
    let weights: Vec<f64> = (0..180).map(|i| 0.5 + (i % 7) as f64).collect();
    let ransac = framereg_estimators::registry::create("ransac", &[]).unwrap();
    let mut blunders = common::registration_pairs(43, 60, 0.05);
    for i in (0..60).step_by(17) {
        blunders[i].target.z += 40.0;
    }
    let kabsch = Kabsch::new();
    let umeyama = Umeyama::new();
    /// Pairs, their weights, the method, the most zones tried (few for RANSAC,
    /// which is slow in a debug build).
    type Case<'a> = (Vec<PointPair>, Option<Vec<f64>>, &'a dyn Estimator, usize);
    let cases: Vec<Case<'_>> = vec![
        (common::registration_pairs(31, 200, 0.05), None, &kabsch, 8),
        (common::registration_pairs(32, 120, 0.2), None, &umeyama, 6),
        (with_line.clone(), None, &kabsch, 6),
        (with_line, Some(weights), &kabsch, 6),
        (blunders, None, ransac.as_ref(), 2),
    ];
    for (case, (pairs, weights, estimator, most)) in cases.iter().enumerate() {
        let problem = match weights {
            Some(w) => Problem::new(pairs).with_weights(w),
            None => Problem::new(pairs),
        };
        let config = LocalConfig::new().with_zones(ZoneCount::Auto { max: *most });
        let rich = common::WrappedEstimator::through_estimate(*estimator);
        let old = LocalRegistrations::fit(&problem, &rich, &config).unwrap();
        let cheap = common::WrappedEstimator::counting(*estimator);
        let new = LocalRegistrations::fit(&problem, *estimator, &config).unwrap();
        let also_new = LocalRegistrations::fit(&problem, &cheap, &config).unwrap();
        assert_eq!(new.selection(), old.selection(), "case {case}");
        assert!(new.selection().is_some(), "case {case}");
        assert_eq!(new.warnings(), old.warnings(), "case {case}");
        assert_eq!(new.bandwidth().to_bits(), old.bandwidth().to_bits());
        assert_eq!(new.zones().len(), old.zones().len(), "case {case}");
        for (a, b) in new.zones().iter().zip(old.zones()) {
            assert_eq!(a.target_from_source, b.target_from_source, "case {case}");
            assert_eq!(
                (a.center, a.scale.to_bits(), a.points),
                (b.center, b.scale.to_bits(), b.points)
            );
            assert_eq!(a.rms.to_bits(), b.rms.to_bits(), "case {case}");
            assert_eq!(a.max_residual.to_bits(), b.max_residual.to_bits());
            let r = a.target_from_source.rotation.to_rotation_matrix();
            assert!(orthogonality_defect(r.matrix()) < 1e-14);
            assert!((r.matrix().determinant() - 1.0).abs() < 1e-14);
        }
        // The cheap path calls the method's `fit` only: its `estimate`, never.
        assert_eq!(also_new.selection(), new.selection(), "case {case}");
        let (fits, estimates) = (
            cheap.fits.load(std::sync::atomic::Ordering::Relaxed),
            cheap.estimates.load(std::sync::atomic::Ordering::Relaxed),
        );
        assert!(fits >= most * 5, "case {case}: {fits} fits");
        assert_eq!(estimates, 0, "case {case}");
    }
}

/// Issue 17: a model file with a key its kind does not have is refused, naming
/// the key, at the top and deep inside (a zone, its transform, a seat); the
/// file as written still loads.
#[test]
fn model_files_refuse_unknown_keys_by_name() {
    let pairs = common::registration_pairs(51, 120, 0.05);
    let local = LocalRegistrations::fit(&Problem::new(&pairs), &Kabsch::new(), &fixed(3)).unwrap();
    let global = Kabsch::new().estimate(&Problem::new(&pairs)).unwrap();
    let seats: Vec<Seat> = [[900.0, 100.0, 300.0], [500.0, -400.0, 200.0]]
        .iter()
        .map(|&[x, y, z]| {
            let reported = Isometry3::translation(x, y, z);
            Seat::new(global.target_from_source * reported, reported)
        })
        .collect();
    let seated = SeatCorrections::new(&global, &seats, &SeatConfig::new()).unwrap();
    let refused = |text: &str, key: &str| match FusionModel::from_json(text) {
        Err(FusionError::UnknownKey { key: named, .. }) => assert_eq!(named, key),
        other => panic!("{key}: {other:?}"),
    };
    let edits: [(FusionModel, &[&str], &str); 6] = [
        (local.clone().into(), &[], "bandwith"),
        (local.clone().into(), &["zones", "0"], "rms_spred"),
        (local.into(), &["zones", "1", "target_from_source"], "scale"),
        (seated.clone().into(), &[], "anchors"),
        (seated.clone().into(), &["seats", "0"], "label"),
        (seated.into(), &["global"], "covarience"),
    ];
    for (model, path, key) in edits {
        let text = model.to_json().unwrap();
        assert!(FusionModel::from_json(&text).is_ok());
        let mut value: serde_json::Value = serde_json::from_str(&text).unwrap();
        let mut place = &mut value;
        for step in path {
            place = match step.parse::<usize>() {
                Ok(index) => &mut place[index],
                Err(_) => &mut place[*step],
            };
        }
        place
            .as_object_mut()
            .unwrap()
            .insert(key.to_string(), serde_json::json!(1.0));
        refused(&serde_json::to_string_pretty(&value).unwrap(), key);
    }
}
