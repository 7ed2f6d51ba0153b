//! The checks every estimator runs before fitting: input validation, degeneracy,
//! rigid consistency, unit mismatch and reflections.

use framereg_core::{
    Degeneracy, Diagnostics, Field, Frame, Isometry3, Matrix3, PairMoments, Point3, PointPair,
    Problem, ReflectionCause, ReflectionReport, RegistrationError, ScaleModel, Vector3, Warning,
};

fn world_from_robot() -> Isometry3 {
    Isometry3::new(
        Vector3::new(600.0, 150.0, 0.0),
        Vector3::z() * std::f64::consts::FRAC_PI_4,
    )
}

fn pairs_for(points: &[[f64; 3]]) -> Vec<PointPair> {
    let transform = world_from_robot();
    points
        .iter()
        .map(|&p| {
            let point_in_robot = Point3::from(p);
            PointPair::new(point_in_robot, transform * point_in_robot)
        })
        .collect()
}

fn spread_points() -> Vec<[f64; 3]> {
    vec![
        [0.0, 0.0, 0.0],
        [300.0, 0.0, 10.0],
        [0.0, 300.0, -20.0],
        [250.0, 250.0, 200.0],
        [-100.0, 150.0, 120.0],
        [80.0, -60.0, 300.0],
    ]
}

/// The strict and the robust prefit of the same unweighted pairs.
fn both_prefits(pairs: &[PointPair]) -> [Result<Diagnostics, RegistrationError>; 2] {
    let problem = Problem::new(pairs);
    let moments = PairMoments::accumulate(pairs, None);
    [
        Diagnostics::prefit(&problem, &moments, ScaleModel::Rigid),
        Diagnostics::prefit_robust(&problem, &moments, ScaleModel::Rigid),
    ]
}

/// Both prefits call `frame`'s points collinear.
fn assert_both_prefits_collinear(pairs: &[PointPair], frame: Frame) {
    for result in both_prefits(pairs) {
        assert!(
            matches!(
                result,
                Err(RegistrationError::Degenerate {
                    frame: found,
                    kind: Degeneracy::Collinear,
                    ..
                }) if found == frame
            ),
            "{result:?}"
        );
    }
}

fn prefit(pairs: &[PointPair]) -> Result<Diagnostics, RegistrationError> {
    let problem = Problem::new(pairs);
    problem.validate(3)?;
    Diagnostics::prefit(
        &problem,
        &PairMoments::accumulate(pairs, None),
        ScaleModel::Rigid,
    )
}

#[test]
fn too_few_pairs() {
    let pairs = pairs_for(&spread_points()[..2]);
    let error = Problem::new(&pairs).validate(3).unwrap_err();
    assert!(matches!(
        error,
        RegistrationError::TooFewPairs {
            required: 3,
            got: 2
        }
    ));
}

#[test]
fn mismatched_lengths() {
    let error = PointPair::zip(&[Point3::origin(); 4], &[Point3::origin(); 3]).unwrap_err();
    assert!(matches!(
        error,
        RegistrationError::LengthMismatch {
            source_len: 4,
            target_len: 3
        }
    ));
}

#[test]
fn infinity_names_the_pair_and_frame() {
    let mut pairs = pairs_for(&spread_points());
    pairs[4].source.x = f64::INFINITY;
    let error = Problem::new(&pairs).validate(3).unwrap_err();
    assert!(matches!(
        error,
        RegistrationError::NonFinite {
            index: 4,
            field: Field::Source
        }
    ));
    assert!(error.to_string().contains("pair 4"));
}

#[test]
fn weight_errors() {
    let pairs = pairs_for(&spread_points());
    let validate = |weights: &[f64]| Problem::new(&pairs).with_weights(weights).validate(3);
    assert!(matches!(
        validate(&[1.0, 1.0, -0.5, 1.0, 1.0, 1.0]),
        Err(RegistrationError::NegativeWeight { index: 2, .. })
    ));
    assert!(matches!(
        validate(&[1.0, f64::NAN, 1.0, 1.0, 1.0, 1.0]),
        Err(RegistrationError::NonFinite {
            index: 1,
            field: Field::Weight
        })
    ));
    assert!(matches!(
        validate(&[0.0; 6]),
        Err(RegistrationError::AllWeightsZero { pairs: 6 })
    ));
    assert!(matches!(
        validate(&[1.0, 1.0]),
        Err(RegistrationError::WeightLengthMismatch {
            weights: 2,
            pairs: 6
        })
    ));
    assert!(matches!(
        validate(&[1.0, 1.0, 0.0, 0.0, 0.0, 0.0]),
        Err(RegistrationError::TooFewPairs {
            required: 3,
            got: 2
        })
    ));
}

#[test]
fn coincident_source_and_target() {
    let pairs = vec![PointPair::from_arrays([5.0, 5.0, 5.0], [1.0, 2.0, 3.0]); 4];
    let error = prefit(&pairs).unwrap_err();
    assert!(matches!(
        error,
        RegistrationError::Degenerate {
            frame: Frame::Source,
            kind: Degeneracy::Coincident,
            ..
        }
    ));

    let mut pairs = pairs_for(&spread_points());
    for pair in &mut pairs {
        pair.target = Point3::new(7.0, 7.0, 7.0);
    }
    let error = prefit(&pairs).unwrap_err();
    assert!(matches!(
        error,
        RegistrationError::Degenerate {
            frame: Frame::Target,
            kind: Degeneracy::Coincident,
            ..
        }
    ));
}

#[test]
fn collinear_in_either_frame() {
    let line = [
        [0.0, 0.0, 0.0],
        [100.0, 50.0, 0.0],
        [200.0, 100.0, 0.0],
        [-50.0, -25.0, 0.0],
    ];
    let pairs = pairs_for(&line);
    let error = prefit(&pairs).unwrap_err();
    assert!(matches!(
        error,
        RegistrationError::Degenerate {
            frame: Frame::Source,
            kind: Degeneracy::Collinear,
            ..
        }
    ));

    let mut pairs = pairs_for(&spread_points()[..4]);
    for (i, pair) in pairs.iter_mut().enumerate() {
        pair.target = Point3::new(10.0 * i as f64, 0.0, 3.0);
    }
    let error = prefit(&pairs).unwrap_err();
    assert!(matches!(
        error,
        RegistrationError::Degenerate {
            frame: Frame::Target,
            kind: Degeneracy::Collinear,
            ..
        }
    ));
    assert!(error.to_string().contains("target points are collinear"));
}

#[test]
fn nearly_collinear_warns() {
    let pairs = pairs_for(&[[0.0, 0.0, 0.0], [300.0, 0.0, 0.0], [600.0, 3.0, 0.0]]);
    let diagnostics = prefit(&pairs).unwrap();
    assert!(diagnostics.warnings.iter().any(
        |w| matches!(w, Warning::NearlyCollinear { frame: Frame::Source, ratio } if *ratio < 0.05)
    ));
}

#[test]
fn consistent_data_has_no_warnings() {
    let diagnostics = prefit(&pairs_for(&spread_points())).unwrap();
    assert!(
        diagnostics.warnings.is_empty(),
        "{:?}",
        diagnostics.warnings
    );
    let worst = diagnostics.consistency.worst.unwrap();
    assert!(worst.difference < 1e-9);
    assert!((diagnostics.consistency.spread_ratio - 1.0).abs() < 1e-12);
}

#[test]
fn a_mismeasured_pair_is_named() {
    let mut pairs = pairs_for(&spread_points());
    pairs[3].target += Vector3::new(0.0, 0.0, 25.0);
    let diagnostics = prefit(&pairs).unwrap();
    let worst = diagnostics.consistency.worst.unwrap();
    assert!(worst.first == 3 || worst.second == Some(3), "{worst:?}");
    assert!(worst.difference > 10.0 && worst.difference <= 25.0 + 1e-9);
    let warning = diagnostics
        .warnings
        .iter()
        .find(|w| matches!(w, Warning::RigidInconsistency(_)))
        .expect("an inconsistency warning");
    assert!(warning.to_string().contains("pair 3"), "{warning}");
    // Every distance from pair 3 disagrees, each other pair's only in one: pair 3
    // is named as the culprit, whichever end of the worst distance it is.
    assert_eq!(worst.likely_culprit, Some(3), "{worst:?}");
    assert!(worst.culprit_median_difference > 5.0, "{worst:?}");
    assert!(
        warning
            .to_string()
            .contains("pair 3 is likely mis-measured"),
        "{warning}"
    );
    // With two pairs off no single one stands out (or it is one of them), and
    // with three pairs a median cannot tell the bad point from its neighbours.
    pairs[1].target += Vector3::new(0.0, 25.0, 0.0);
    let two = prefit(&pairs).unwrap().consistency.worst.unwrap();
    assert!(
        matches!(two.likely_culprit, None | Some(1) | Some(3)),
        "{two:?}"
    );
    let three = prefit(&pairs[..3]).unwrap().consistency.worst.unwrap();
    assert_eq!(three.likely_culprit, None, "{three:?}");
}

#[test]
fn many_pairs_use_the_linear_check_and_still_find_the_bad_one() {
    let points: Vec<[f64; 3]> = (0..200)
        .map(|i| {
            let f = i as f64;
            [
                500.0 * (0.37 * f).sin(),
                400.0 * (0.11 * f).cos(),
                300.0 * (0.23 * f).sin(),
            ]
        })
        .collect();
    let mut pairs = pairs_for(&points);
    pairs[123].target += Vector3::new(40.0, 0.0, 0.0);
    let diagnostics = prefit(&pairs).unwrap();
    assert!(!diagnostics.consistency.all_pairs);
    let worst = diagnostics.consistency.worst.unwrap();
    assert_eq!(worst.first, 123, "{worst:?}");
    assert_eq!(worst.likely_culprit, Some(123), "{worst:?}");
}

#[test]
fn metres_against_millimetres_is_flagged() {
    let mut pairs = pairs_for(&spread_points());
    for pair in &mut pairs {
        pair.source = Point3::from(pair.source.coords / 1000.0);
    }
    let diagnostics = prefit(&pairs).unwrap();
    let warning = diagnostics
        .warnings
        .iter()
        .find(|w| matches!(w, Warning::SpreadMismatch { .. }))
        .expect("a spread warning");
    assert!(warning.to_string().contains("metres"), "{warning}");
    // Every distance is off by the same factor: no pair to blame, and no
    // inconsistency warning beside the spread's.
    assert!(!diagnostics.consistency.has_culprit());
    assert_eq!(diagnostics.warnings.len(), 1, "{:?}", diagnostics.warnings);
    // A similarity method expects unequal spreads and compares scaled distances.
    let problem = Problem::new(&pairs);
    let moments = PairMoments::accumulate(&pairs, None);
    let similarity = Diagnostics::prefit(&problem, &moments, ScaleModel::Similarity).unwrap();
    assert!(similarity.warnings.is_empty(), "{:?}", similarity.warnings);
}

#[test]
fn reflections_are_classified() {
    // A well-spread set and its mirror image in z.
    let points = spread_points();
    let pairs: Vec<PointPair> = points
        .iter()
        .map(|&[x, y, z]| PointPair::from_arrays([x, y, z], [x, y, -z]))
        .collect();
    let moments = PairMoments::accumulate(&pairs, None);
    let report = ReflectionReport::check(&moments.cross_covariance()).expect("a reflection");
    assert_eq!(report.cause, ReflectionCause::MirrorImage);
    assert!(report.to_string().contains("mirrored"));

    // A flat set with a little noise out of the plane, mirrored: put down to noise.
    let flat: Vec<PointPair> = points
        .iter()
        .enumerate()
        .map(|(i, &[x, y, _])| {
            let wobble = if i % 2 == 0 { 0.5 } else { -0.5 };
            PointPair::from_arrays([x, y, wobble], [x, y, -wobble])
        })
        .collect();
    let moments = PairMoments::accumulate(&flat, None);
    let report = ReflectionReport::check(&moments.cross_covariance()).expect("a reflection");
    assert_eq!(report.cause, ReflectionCause::NearlyPlanar);

    // Exactly planar data (three points) can never be told from its mirror image.
    assert!(ReflectionReport::check(&Matrix3::from_diagonal(&[2.0, 1.0, 0.0].into())).is_none());
}

#[test]
fn diagnostics_serialize() {
    let diagnostics = prefit(&pairs_for(&spread_points())).unwrap();
    let json = serde_json::to_string(&diagnostics).unwrap();
    let back: Diagnostics = serde_json::from_str(&json).unwrap();
    assert_eq!(back, diagnostics);
}

/// Spreads whose squares under- or overflow are not called coincident: a typed
/// error names the frame and the extent. Points that really coincide still are.
#[test]
fn spreads_beyond_the_computable_range_are_out_of_range_not_coincident() {
    for scale in [1e-200, 1e160] {
        let points: Vec<[f64; 3]> = spread_points()
            .iter()
            .map(|p| p.map(|x| x / 300.0 * scale))
            .collect();
        let error = prefit(&pairs_for(&points)).unwrap_err();
        assert!(
            matches!(error, RegistrationError::OutOfRange { frame: Frame::Source, extent }
                if extent > 0.5 * scale && extent < 2.0 * scale),
            "{scale:e}: {error:?}"
        );
    }
    let same = vec![[1e-200, 2e-200, 0.0]; 4];
    let error = prefit(&pairs_for(&same)).unwrap_err();
    assert!(
        matches!(
            error,
            RegistrationError::Degenerate {
                kind: Degeneracy::Coincident,
                ..
            }
        ),
        "{error:?}"
    );
}

/// One source point typed a million times too far makes the whole set look
/// collinear; the error names that pair and the frame, not a line. Strict or
/// robust, a set that *is* a line (with a far point on it) stays collinear.
#[test]
fn a_far_point_is_named_and_a_real_line_stays_collinear() {
    let mut points = spread_points();
    points.push([100.0, 100.0, 100.0]);
    points[2] = [3e8, 1e8, -2e8];
    // The far point lies in the source frame only: pairs_for maps it rigidly,
    // so make it far in the source and leave its target where the others are.
    let mut pairs = pairs_for(&points);
    pairs[2].target = world_from_robot() * Point3::new(50.0, 60.0, 70.0);
    match prefit(&pairs) {
        Err(RegistrationError::FarPoints {
            frame: Frame::Source,
            pair: 2,
            count: 1,
            ratio,
            also: None,
        }) => assert!(ratio > 1e5, "{ratio:e}"),
        other => panic!("{other:?}"),
    }

    let mut line: Vec<[f64; 3]> = (0..8).map(|i| [10.0 * i as f64, 0.0, 0.0]).collect();
    line.push([1e9, 0.0, 0.0]);
    let pairs = pairs_for(&line);
    assert_both_prefits_collinear(&pairs, Frame::Source);
}

/// A blunder in each frame, on different pairs (each alone would make its set
/// look collinear): the strict error names both (it named the source's alone),
/// and the robust prefit warns of both.
#[test]
fn blunders_in_both_frames_are_both_named() {
    let mut points = spread_points();
    points.push([100.0, 100.0, 100.0]);
    points.push([-50.0, 40.0, 60.0]);
    let mut pairs = pairs_for(&points);
    pairs[1].source = Point3::new(2e8, -1e8, 3e8);
    pairs[5].target = Point3::new(-4e8, 1e8, 2e8);
    let [strict, robust] = both_prefits(&pairs);
    match strict {
        Err(RegistrationError::FarPoints {
            frame: Frame::Source,
            pair: 1,
            count: 1,
            ratio,
            also: Some(also),
        }) => {
            assert!(ratio > 1e5, "{ratio:e}");
            assert_eq!((also.frame, also.pair, also.count), (Frame::Target, 5, 1));
            assert!(also.ratio > 1e5, "{also:?}");
        }
        other => panic!("{other:?}"),
    }
    let message = prefit(&pairs).unwrap_err().to_string();
    assert!(message.contains("source point of pair 1"), "{message}");
    assert!(
        message.contains("so does the target point of pair"),
        "{message}"
    );
    assert!(message.contains("of pair 5 ("), "{message}");
    assert!(message.contains("1 such far pair there"), "{message}");
    assert!(message.contains("check them"), "{message}");
    let warnings = robust.unwrap().warnings;
    let far: Vec<(Frame, usize)> = warnings
        .iter()
        .filter_map(|warning| match warning {
            Warning::FarPoints { frame, count, .. } => Some((*frame, *count)),
            _ => None,
        })
        .collect();
    assert_eq!(
        far,
        [(Frame::Source, 1), (Frame::Target, 1)],
        "{warnings:?}"
    );
}

/// The robust prefit goes on past far points, and judges its other warnings on
/// the points without them: the far target alone would make the target set look
/// nearly collinear and spread 1e5 times as far as the source.
#[test]
fn the_robust_prefit_warns_of_far_points_and_judges_the_rest_without_them() {
    let mut points = spread_points();
    points.push([100.0, 100.0, 100.0]);
    let mut pairs = pairs_for(&points);
    pairs[4].target = Point3::new(2e9, -1e9, 5e8);
    let problem = Problem::new(&pairs);
    let moments = PairMoments::accumulate(&pairs, None);
    let diagnostics = Diagnostics::prefit_robust(&problem, &moments, ScaleModel::Rigid).unwrap();
    let warnings = &diagnostics.warnings;
    assert!(
        matches!(
            warnings[0],
            Warning::FarPoints {
                frame: Frame::Target,
                pair: 4,
                count: 1,
                ..
            }
        ),
        "{warnings:?}"
    );
    // The inconsistency is measured against the spread of the good points; no
    // culprit is looked for (the robust method's inlier mask names it).
    let Some(Warning::RigidInconsistency(worst)) = warnings.get(1) else {
        panic!("{warnings:?}")
    };
    assert!(worst.relative > 1e5, "{worst:?}");
    assert_eq!(worst.likely_culprit, None, "{worst:?}");
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    // A far point switched off with weight 0 is no far point at all.
    let weights: Vec<f64> = (0..pairs.len()).map(|i| f64::from(i != 4)).collect();
    let problem = problem.with_weights(&weights);
    let moments = PairMoments::accumulate(&pairs, Some(&weights));
    let diagnostics = Diagnostics::prefit(&problem, &moments, ScaleModel::Rigid).unwrap();
    assert!(
        diagnostics.warnings.is_empty(),
        "{:?}",
        diagnostics.warnings
    );
}

/// Found by review. A point far out in *both* frames is a real measurement, not a
/// blunder: nine jittered reads of one point and one more a unit away are two
/// locations — degenerate, whichever prefit. And when the source's blunder
/// explains the source but the target is a line of its own, the target's error
/// is the one given.
#[test]
fn only_a_point_far_in_one_frame_is_a_blunder_and_the_frame_it_cannot_explain_is_named() {
    let jitter = [-1e-7, 0.0, 1e-7];
    let mut points: Vec<[f64; 3]> = (0..9)
        .map(|k| {
            [
                1.0 + jitter[k % 3],
                1.0 + jitter[(k / 3) % 3],
                1.0 + jitter[(k + 1) % 3],
            ]
        })
        .collect();
    points.push([2.0, 1.0, 1.0]);
    let pairs: Vec<PointPair> = points
        .iter()
        .map(|&p| PointPair::from_arrays(p, p))
        .collect();
    for result in both_prefits(&pairs) {
        assert!(
            matches!(result, Err(RegistrationError::Degenerate { .. })),
            "{result:?}"
        );
    }

    // A cube with one source typed as 1e9, against targets on a line.
    let mut pairs: Vec<PointPair> = (0..8)
        .map(|i| {
            let corner = [(i & 1) as f64, ((i >> 1) & 1) as f64, (i >> 2) as f64];
            PointPair::from_arrays(corner, [i as f64, 0.0, 0.0])
        })
        .collect();
    pairs[5].source.x = 1e9;
    assert_both_prefits_collinear(&pairs, Frame::Target);
}

/// Found by review: the robust prefit looks for no culprit, so it cannot tell a
/// unit mismatch from one bad pair, and keeps the inconsistency warning beside
/// the spread warning instead of letting the spread explain it away.
#[test]
fn the_robust_prefit_keeps_the_inconsistency_beside_a_spread_mismatch() {
    let mut points = spread_points();
    points.push([100.0, 100.0, 100.0]);
    let mut pairs = pairs_for(&points);
    pairs[1].target.x += 500.0;
    let problem = Problem::new(&pairs);
    let moments = PairMoments::accumulate(&pairs, None);
    let robust = Diagnostics::prefit_robust(&problem, &moments, ScaleModel::Rigid).unwrap();
    let kinds: Vec<&str> = robust
        .warnings
        .iter()
        .map(|w| match w {
            Warning::SpreadMismatch { .. } => "spread",
            Warning::RigidInconsistency(_) => "inconsistency",
            _ => "other",
        })
        .collect();
    assert_eq!(kinds, ["spread", "inconsistency"], "{:?}", robust.warnings);
    // The strict prefit names the culprit, and so keeps the warning too.
    let strict = Diagnostics::prefit(&problem, &moments, ScaleModel::Rigid).unwrap();
    assert!(strict.consistency.has_culprit(), "{:?}", strict.consistency);
}
