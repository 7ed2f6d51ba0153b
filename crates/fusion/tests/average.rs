//! Averaging registrations: agreement, robustness, invariances, edge cases and
//! typed errors.

use std::f64::consts::PI;

use framereg_core::metrics::{orthogonality_defect, rotation_error};
use framereg_core::{Isometry3, Mapping, Point3, Translation3, UnitQuaternion, Vector3};
use framereg_fusion::average::{
    self, Average, Averager, BiInvariant, Chordal, Convergence, CovarianceFusion, ElementWise,
    GeodesicMedian, Karcher, Markley, Sample, Workspace, WorkspaceMean,
};
use framereg_fusion::se3::{Matrix6, Vector6, adjoint, se3_exp};
use framereg_fusion::{FusionError, FusionModel};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn all_methods() -> Vec<Box<dyn Averager>> {
    let mut methods: Vec<Box<dyn Averager>> = average::methods()
        .iter()
        .map(|m| average::create(&m.name, &[]).unwrap())
        .collect();
    methods.push(Box::new(WorkspaceMean::new(Workspace::from_box(
        Point3::new(0.0, -600.0, 0.0),
        Point3::new(1200.0, 600.0, 1000.0),
    ))));
    methods
}

fn unit_covariance() -> Matrix6 {
    Matrix6::from_diagonal(&Vector6::new(1e-4, 1e-4, 1e-4, 1.0, 1.0, 1.0))
}

/// `k` samples within `spread` radians and `reach` mm of `center`, with covariances.
fn scattered(seed: u64, k: usize, center: &Isometry3, spread: f64, reach: f64) -> Vec<Sample> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..k)
        .map(|_| {
            let xi = Vector6::from_fn(|i, _| {
                if i < 3 {
                    rng.random_range(-spread..spread)
                } else {
                    rng.random_range(-reach..reach)
                }
            });
            Sample::new(se3_exp(&xi) * center).with_covariance(unit_covariance())
        })
        .collect()
}

fn assert_proper(average: &Average) {
    let r = average
        .target_from_source
        .rotation
        .to_rotation_matrix()
        .into_inner();
    assert!(
        orthogonality_defect(&r) < 1e-12,
        "{}: defect {:e}",
        average.method,
        orthogonality_defect(&r)
    );
    assert!(
        (r.determinant() - 1.0).abs() < 1e-12,
        "{}: det {}",
        average.method,
        r.determinant()
    );
}

fn close(a: &Isometry3, b: &Isometry3, rotation: f64, translation: f64) -> bool {
    rotation_error(a, b) <= rotation
        && (a.translation.vector - b.translation.vector).norm() <= translation
}

#[test]
fn every_method_returns_identical_inputs_unchanged() {
    let t = Isometry3::new(
        Vector3::new(812.5, -301.25, 44.0),
        Vector3::new(0.4, -1.1, 2.2),
    );
    let samples = vec![Sample::new(t).with_covariance(unit_covariance()); 5];
    for method in all_methods() {
        let average = method.average(&samples, None).unwrap();
        assert!(
            close(&average.target_from_source, &t, 1e-13, 1e-10),
            "{}: {}",
            method.name(),
            average.target_from_source
        );
        assert_eq!(average.scale, 1.0, "{}", method.name());
        assert!(average.spread.max_rotation < 1e-13 && average.spread.max_translation < 1e-10);
        assert_proper(&average);
    }
}

#[test]
fn chordal_and_markley_agree() {
    for seed in 0..20 {
        let center = Isometry3::new(
            Vector3::new(100.0, 200.0, -50.0),
            Vector3::new(0.3 * seed as f64, 1.0, -0.5),
        );
        let samples = scattered(seed, 3 + seed as usize, &center, 0.3, 10.0);
        let weights: Vec<f64> = (0..samples.len()).map(|i| 0.5 + (i % 3) as f64).collect();
        let chordal = Chordal::new().average(&samples, Some(&weights)).unwrap();
        let markley = Markley::new().average(&samples, Some(&weights)).unwrap();
        let angle = rotation_error(&chordal.target_from_source, &markley.target_from_source);
        assert!(
            angle < 1e-13,
            "seed {seed}: chordal and markley differ by {angle:e} rad"
        );
        assert_eq!(
            chordal.target_from_source.translation,
            markley.target_from_source.translation
        );
    }
}

#[test]
fn element_wise_defect_grows_with_spread_while_proper_means_stay_orthonormal() {
    let center = Isometry3::new(
        Vector3::new(600.0, -450.0, 20.0),
        Vector3::z() * 45f64.to_radians(),
    );
    let mut previous = 0.0;
    println!("| spread, deg | elementwise ‖AᵀA − I‖ | det A | worst proper-mean defect |");
    println!("|---|---|---|---|");
    for degrees in [0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0] {
        let samples = scattered(3, 10, &center, f64::to_radians(degrees), 5.0);
        let raw = ElementWise::new()
            .average(&samples, None)
            .unwrap()
            .element_wise
            .unwrap();
        assert!(
            raw.orthogonality_defect > previous,
            "the defect grows with the spread"
        );
        previous = raw.orthogonality_defect;
        let mut worst: f64 = 0.0;
        for method in all_methods() {
            let average = method.average(&samples, None).unwrap();
            assert_proper(&average);
            let r = average
                .target_from_source
                .rotation
                .to_rotation_matrix()
                .into_inner();
            worst = worst.max(orthogonality_defect(&r));
        }
        println!(
            "| {degrees} | {:.2e} | {:.6} | {worst:.1e} |",
            raw.orthogonality_defect, raw.determinant
        );
    }
}

#[test]
fn all_methods_agree_on_a_small_spread() {
    let center = Isometry3::new(
        Vector3::new(600.0, -450.0, 20.0),
        Vector3::new(0.1, 0.2, 0.8),
    );
    let samples = scattered(11, 8, &center, 0.002, 0.5);
    let reference = Chordal::new()
        .average(&samples, None)
        .unwrap()
        .target_from_source;
    for method in all_methods() {
        let average = method.average(&samples, None).unwrap();
        let (rotation, translation) = if method.name() == "median" {
            (1e-3, 0.5)
        } else {
            (2e-5, 0.05)
        };
        assert!(
            close(
                &average.target_from_source,
                &reference,
                rotation,
                translation
            ),
            "{}: {} vs {}",
            method.name(),
            average.target_from_source,
            reference
        );
    }
}

#[test]
fn median_resists_one_bad_registration() {
    let truth = Isometry3::new(Vector3::new(600.0, -450.0, 20.0), Vector3::z() * 0.7);
    let mut samples = scattered(5, 6, &truth, 0.002, 0.5);
    samples[2] = Sample::new(Isometry3::new(
        Vector3::new(640.0, -400.0, 60.0),
        Vector3::new(0.2, -0.3, 1.2),
    ));
    let median = GeodesicMedian::new().average(&samples, None).unwrap();
    let chordal = Chordal::new().average(&samples, None).unwrap();
    let median_error = rotation_error(&median.target_from_source, &truth);
    let chordal_error = rotation_error(&chordal.target_from_source, &truth);
    assert!(median_error < 0.004, "median {median_error}");
    assert!(
        chordal_error > 10.0 * median_error,
        "chordal {chordal_error} vs median {median_error}"
    );
    let offset = (median.target_from_source.translation.vector - truth.translation.vector).norm();
    assert!(offset < 1.0, "median translation off by {offset} mm");
}

#[test]
fn quaternion_signs_do_not_matter() {
    let center = Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.5, 0.5, -0.2));
    let samples = scattered(8, 7, &center, 0.2, 1.0);
    let flipped: Vec<Sample> = samples
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let mut s = *s;
            if i % 2 == 0 {
                s.target_from_source.rotation =
                    UnitQuaternion::new_unchecked(-s.target_from_source.rotation.into_inner());
            }
            s
        })
        .collect();
    for method in all_methods() {
        let a = method.average(&samples, None).unwrap();
        let b = method.average(&flipped, None).unwrap();
        assert!(
            close(&a.target_from_source, &b.target_from_source, 1e-12, 1e-9),
            "{}",
            method.name()
        );
    }
}

#[test]
fn rotations_straddling_a_half_turn_average_to_the_half_turn() {
    // Rotations by π ± 0.01 about z: in the quaternion they sit on opposite sides
    // of w = 0, and the matrix log is ill-conditioned there.
    let axis = Vector3::z();
    let samples: Vec<Sample> = [PI - 0.01, -(PI - 0.01), PI - 0.005, -(PI - 0.005)]
        .iter()
        .map(|&a| {
            let rotation = UnitQuaternion::from_scaled_axis(axis * a);
            Sample::new(Isometry3::from_parts(
                Translation3::new(10.0, 0.0, 0.0),
                rotation,
            ))
            .with_covariance(unit_covariance())
        })
        .collect();
    let half_turn = Isometry3::from_parts(
        Translation3::new(10.0, 0.0, 0.0),
        UnitQuaternion::from_scaled_axis(axis * PI),
    );
    for method in all_methods() {
        let average = method.average(&samples, None).unwrap();
        assert!(
            rotation_error(&average.target_from_source, &half_turn) < 1e-9,
            "{}: {}",
            method.name(),
            average.target_from_source.rotation.angle()
        );
        assert_proper(&average);
    }
}

#[test]
fn rotations_within_rounding_of_the_identity_give_no_nan() {
    let samples: Vec<Sample> = [1e-17, -1e-16, 3e-15, 0.0]
        .iter()
        .map(|&a| {
            Sample::new(Isometry3::rotation(Vector3::new(a, -a, 0.5 * a)))
                .with_covariance(unit_covariance())
        })
        .collect();
    for method in all_methods() {
        let average = method.average(&samples, None).unwrap();
        let q = average.target_from_source.rotation.coords;
        assert!(q.iter().all(|c| c.is_finite()), "{}", method.name());
        assert!(
            average.spread.max_rotation.is_finite() && average.spread.max_rotation < 1e-14,
            "{}",
            method.name()
        );
    }
}

#[test]
fn weights_behave_like_repetition_and_zero_drops_an_input() {
    let center = Isometry3::new(Vector3::new(100.0, 0.0, 0.0), Vector3::new(0.0, 0.3, 0.0));
    let samples = scattered(21, 3, &center, 0.05, 5.0);
    let repeated = vec![
        samples[0], samples[1], samples[1], samples[2], samples[2], samples[2],
    ];
    let far = Sample::new(Isometry3::new(
        Vector3::new(5000.0, 0.0, 0.0),
        Vector3::x() * 2.0,
    ))
    .with_covariance(unit_covariance());
    let with_dropped = vec![samples[0], samples[1], far, samples[2]];
    for method in all_methods() {
        let weighted = method.average(&samples, Some(&[1.0, 2.0, 3.0])).unwrap();
        let plain = method.average(&repeated, None).unwrap();
        let name = method.name();
        // Covariance fusion counts weights as information, repetition too.
        assert!(
            close(
                &weighted.target_from_source,
                &plain.target_from_source,
                1e-9,
                1e-7
            ),
            "{name}"
        );
        let dropped = method
            .average(&with_dropped, Some(&[1.0, 1.0, 0.0, 1.0]))
            .unwrap();
        let without = method.average(&samples, None).unwrap();
        assert!(
            close(
                &dropped.target_from_source,
                &without.target_from_source,
                1e-12,
                1e-9
            ),
            "{name}"
        );
    }
}

#[test]
fn left_invariance_and_bi_invariance() {
    let center = Isometry3::new(
        Vector3::new(600.0, -450.0, 20.0),
        Vector3::new(0.1, 0.2, 0.8),
    );
    let samples = scattered(4, 6, &center, 0.05, 3.0);
    let g = Isometry3::new(
        Vector3::new(-300.0, 1200.0, 40.0),
        Vector3::new(0.7, -0.4, 1.9),
    );
    let h = Isometry3::new(
        Vector3::new(250.0, 80.0, -600.0),
        Vector3::new(-0.3, 0.5, 0.2),
    );
    let moved_left: Vec<Sample> = samples
        .iter()
        .map(|s| {
            let ad = adjoint(&g);
            Sample::new(g * s.target_from_source)
                .with_covariance(ad * s.covariance.unwrap() * ad.transpose())
        })
        .collect();
    for method in all_methods() {
        let mean = method.average(&samples, None).unwrap();
        let left = method.average(&moved_left, None).unwrap();
        assert!(
            close(
                &left.target_from_source,
                &(g * mean.target_from_source),
                1e-11,
                1e-8
            ),
            "{} is left-invariant",
            method.name()
        );
    }
    // Only the bi-invariant mean is also unchanged by a change of the source frame.
    let moved_right: Vec<Sample> = samples
        .iter()
        .map(|s| Sample::new(s.target_from_source * h))
        .collect();
    let mean = BiInvariant::new().average(&samples, None).unwrap();
    let right = BiInvariant::new().average(&moved_right, None).unwrap();
    assert!(close(
        &right.target_from_source,
        &(mean.target_from_source * h),
        1e-11,
        1e-8
    ));
    let chordal = Chordal::new().average(&samples, None).unwrap();
    let chordal_right = Chordal::new().average(&moved_right, None).unwrap();
    assert!(!close(
        &chordal_right.target_from_source,
        &(chordal.target_from_source * h),
        1e-11,
        1e-6
    ));
}

#[test]
fn workspace_mean_minimises_the_disagreement_over_the_workspace() {
    let center = Isometry3::new(Vector3::new(600.0, -450.0, 20.0), Vector3::z() * 0.8);
    let samples = scattered(6, 5, &center, 0.03, 4.0);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let points: Vec<Point3> = (0..400)
        .map(|_| {
            Point3::new(
                rng.random_range(200.0..1200.0),
                rng.random_range(-500.0..500.0),
                rng.random_range(0.0..300.0),
            )
        })
        .collect();
    let workspace = Workspace::from_points(&points).unwrap();
    let mean = WorkspaceMean::new(workspace)
        .average(&samples, None)
        .unwrap();
    let cost = |t: &Isometry3| {
        let mut total = 0.0;
        for s in &samples {
            for p in &points {
                total += (t * p - s.target_from_source * p).norm_squared();
            }
        }
        total / (samples.len() * points.len()) as f64
    };
    let optimum = cost(&mean.target_from_source);
    assert!((optimum.sqrt() - mean.extra["workspace-rms"]).abs() < 1e-6 * optimum.sqrt());
    for method in all_methods() {
        let other = method.average(&samples, None).unwrap();
        assert!(
            cost(&other.target_from_source) >= optimum * (1.0 - 1e-12),
            "{} beats the workspace mean",
            method.name()
        );
    }
    for i in 0..6 {
        let mut xi = Vector6::zeros();
        xi[i] = if i < 3 { 1e-5 } else { 1e-3 };
        assert!(cost(&(se3_exp(&xi) * mean.target_from_source)) > optimum);
    }
    // Moving the robot base moves the workspace mean with it, when the workspace moves too.
    let h = Isometry3::new(
        Vector3::new(250.0, 80.0, -600.0),
        Vector3::new(-0.3, 0.5, 0.2),
    );
    let moved: Vec<Sample> = samples
        .iter()
        .map(|s| Sample::new(s.target_from_source * h))
        .collect();
    let moved_points: Vec<Point3> = points.iter().map(|p| h.inverse() * p).collect();
    let moved_mean = WorkspaceMean::new(Workspace::from_points(&moved_points).unwrap())
        .average(&moved, None)
        .unwrap();
    assert!(close(
        &moved_mean.target_from_source,
        &(mean.target_from_source * h),
        1e-11,
        1e-8
    ));
}

#[test]
fn workspace_mean_about_the_origin_is_the_chordal_mean() {
    let center = Isometry3::new(Vector3::new(60.0, -45.0, 2.0), Vector3::new(0.3, 0.1, -0.4));
    let samples = scattered(9, 4, &center, 0.1, 3.0);
    let workspace = WorkspaceMean::new(Workspace::ball(Point3::origin(), 500.0))
        .average(&samples, None)
        .unwrap();
    let chordal = Chordal::new().average(&samples, None).unwrap();
    assert!(close(
        &workspace.target_from_source,
        &chordal.target_from_source,
        1e-13,
        1e-11
    ));
}

#[test]
fn covariance_fusion_weights_by_information() {
    let t = Isometry3::new(Vector3::new(10.0, 20.0, 30.0), Vector3::new(0.1, 0.0, 0.2));
    let samples = vec![Sample::new(t).with_covariance(unit_covariance()); 4];
    let fused = CovarianceFusion::new().average(&samples, None).unwrap();
    let covariance = fused.covariance.unwrap();
    assert!(
        (covariance - unit_covariance() / 4.0).norm() < 1e-12,
        "{covariance}"
    );

    // A precise and a vague estimate: the fusion sits next to the precise one.
    let precise = Sample::new(Isometry3::translation(0.0, 0.0, 0.0))
        .with_covariance(unit_covariance() * 0.01);
    let vague = Sample::new(Isometry3::new(
        Vector3::new(10.0, 0.0, 0.0),
        Vector3::z() * 0.05,
    ))
    .with_covariance(unit_covariance());
    let fused = CovarianceFusion::new()
        .average(&[precise, vague], None)
        .unwrap();
    assert!(fused.target_from_source.translation.vector.norm() < 0.2);
    assert!(
        fused.iterations <= 6,
        "converged in {} iterations",
        fused.iterations
    );
}

#[test]
fn the_average_maps_like_a_registration_and_round_trips_through_json() {
    let center = Isometry3::new(Vector3::new(600.0, -450.0, 20.0), Vector3::z() * 0.8);
    let samples: Vec<Sample> = scattered(12, 3, &center, 0.01, 1.0)
        .into_iter()
        .map(|s| s.with_scale(1.001))
        .collect();
    let fused = CovarianceFusion::new().average(&samples, None).unwrap();
    let json = serde_json::to_string(&fused).unwrap();
    let back: Average = serde_json::from_str(&json).unwrap();
    assert_eq!(back, fused);
    let as_sample: Sample = serde_json::from_str(&json).unwrap();
    assert_eq!(as_sample, fused.to_sample());
    assert!((fused.scale - 1.001).abs() < 1e-12);
    let p = Point3::new(100.0, 200.0, 300.0);
    let y = fused.map_point(&p);
    assert!((fused.inverse_map_point(&y).unwrap() - p).norm() < 1e-9);
}

#[test]
fn samples_read_the_registration_layout() {
    // Only `target_from_source` is required; other registration fields are ignored.
    let text = r#"{
        "method": "kabsch",
        "target_from_source": { "rotation": [0.0, 0.0, 0.0, 1.0], "translation": [1.0, 2.0, 3.0] },
        "residuals": [0.1, 0.2, 0.3],
        "diagnostics": { "rms": 0.2 }
    }"#;
    let sample: Sample = serde_json::from_str(text).unwrap();
    assert_eq!(sample.scale, 1.0);
    assert_eq!(
        sample.target_from_source.translation.vector,
        Vector3::new(1.0, 2.0, 3.0)
    );
    assert!(sample.covariance.is_none());
    let with_covariance = r#"{
        "target_from_source": { "rotation": [0.0, 0.0, 0.0, 1.0], "translation": [0.0, 0.0, 0.0] },
        "scale": 2.0,
        "covariance": [[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,2,0,0],[0,0,0,0,2,0],[0,0,0,0,0,2]]
    }"#;
    let sample: Sample = serde_json::from_str(with_covariance).unwrap();
    assert_eq!(sample.scale, 2.0);
    assert_eq!(sample.covariance.unwrap()[(4, 4)], 2.0);
    let bad = r#"{ "target_from_source": { "rotation": [0,0,0,1], "translation": [0,0,0] }, "covariance": [[1,2]] }"#;
    assert!(serde_json::from_str::<Sample>(bad).is_err());
}

#[test]
fn bad_input_gives_typed_errors() {
    let good = Sample::new(Isometry3::identity());
    for method in all_methods() {
        let name = method.name().to_string();
        assert!(
            matches!(method.average(&[], None), Err(FusionError::Empty { .. })),
            "{name}"
        );
        assert!(
            matches!(
                method.average(&[good, good], Some(&[1.0])),
                Err(FusionError::WeightCount {
                    weights: 1,
                    inputs: 2
                })
            ),
            "{name}"
        );
        assert!(
            matches!(
                method.average(&[good, good], Some(&[1.0, -1.0])),
                Err(FusionError::BadWeight { index: 1, .. })
            ),
            "{name}"
        );
        assert!(
            matches!(
                method.average(&[good, good], Some(&[f64::NAN, 1.0])),
                Err(FusionError::BadWeight { index: 0, .. })
            ),
            "{name}"
        );
        assert!(
            matches!(
                method.average(&[good, good], Some(&[0.0, 0.0])),
                Err(FusionError::AllWeightsZero { inputs: 2 })
            ),
            "{name}"
        );
        let mut nan = good;
        nan.target_from_source.translation.vector.y = f64::NAN;
        assert!(
            matches!(
                method.average(&[good, nan], None),
                Err(FusionError::NonFinite { index: 1, .. })
            ),
            "{name}"
        );
        let scaled = good.with_scale(-1.0);
        assert!(
            matches!(
                method.average(&[scaled], None),
                Err(FusionError::BadScale { index: 0, .. })
            ),
            "{name}"
        );
        let mut not_unit = good;
        not_unit.target_from_source.rotation =
            UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(2.0, 0.0, 0.0, 0.0));
        assert!(
            matches!(
                method.average(&[not_unit], None),
                Err(FusionError::InvalidParameter { .. })
            ),
            "{name}"
        );
    }
    let covariance = CovarianceFusion::new();
    assert!(matches!(
        covariance.average(&[good], None),
        Err(FusionError::MissingCovariance { index: 0 })
    ));
    let mut indefinite = unit_covariance();
    indefinite[(3, 3)] = -1.0;
    let bad = good.with_covariance(indefinite);
    assert!(matches!(
        covariance.average(&[good.with_covariance(unit_covariance()), bad], None),
        Err(FusionError::BadCovariance { index: 1, .. })
    ));
    let mut asymmetric = unit_covariance();
    asymmetric[(0, 4)] = 0.5;
    let bad = good.with_covariance(asymmetric);
    assert!(matches!(
        covariance.average(&[bad], None),
        Err(FusionError::BadCovariance { index: 0, .. })
    ));
}

#[test]
fn non_convergence_returns_the_best_estimate() {
    let center = Isometry3::new(Vector3::new(600.0, -450.0, 20.0), Vector3::z() * 0.8);
    let samples = scattered(13, 6, &center, 0.3, 30.0);
    let stingy = Convergence::new()
        .with_max_iterations(1)
        .with_tolerance(1e-300);
    let methods: Vec<Box<dyn Averager>> = vec![
        Box::new(Karcher::new().with_convergence(stingy)),
        Box::new(BiInvariant::new().with_convergence(stingy)),
        Box::new(GeodesicMedian::new().with_convergence(stingy)),
        Box::new(CovarianceFusion::new().with_convergence(stingy)),
    ];
    for method in methods {
        match method.average(&samples, None) {
            Err(FusionError::NotConverged {
                iterations: 1,
                best,
                method: name,
                ..
            }) => {
                assert_eq!(name, method.name());
                assert_proper(&best);
                assert!(rotation_error(&best.target_from_source, &center) < 0.3);
            }
            other => panic!("{}: expected NotConverged, got {other:?}", method.name()),
        }
    }
    assert!(
        Karcher::new()
            .with_convergence(Convergence::new().with_max_iterations(0))
            .average(&samples, None)
            .is_err()
    );
}

#[test]
fn wide_spreads_are_flagged() {
    let samples: Vec<Sample> = [0.0, 2.0]
        .iter()
        .map(|&a| Sample::new(Isometry3::rotation(Vector3::x() * a)))
        .collect();
    let mean = Karcher::new().average(&samples, None).unwrap();
    assert!((mean.target_from_source.rotation.angle() - 1.0).abs() < 1e-12);
    let far = [0.0, 2.0, 2.9].map(|a| Sample::new(Isometry3::rotation(Vector3::x() * a)));
    let mean = Chordal::new().average(&far, None).unwrap();
    assert!(
        mean.warnings
            .iter()
            .any(|w| matches!(w, framereg_fusion::Warning::WideSpread { .. })),
        "{:?}",
        mean.warnings
    );
}

#[test]
fn registry_knows_every_method_and_rejects_bad_parameters() {
    for info in average::methods() {
        let method = average::create(&info.name, &[]).unwrap();
        assert_eq!(method.name(), info.name);
        let upper = average::create(&format!("  {}  ", info.name.to_uppercase()), &[]).unwrap();
        assert_eq!(upper.name(), info.name);
    }
    assert!(matches!(
        average::create("nope", &[]),
        Err(FusionError::UnknownMethod { .. })
    ));
    let twice = [
        ("tolerance".to_string(), "1e-9".to_string()),
        ("tolerance".to_string(), "1e-9".to_string()),
    ];
    assert!(average::create("karcher", &twice).is_err());
    assert!(average::create("karcher", &[("max-iterations".into(), "2.5".into())]).is_err());
    assert!(average::create("karcher", &[("tolerance".into(), "-1".into())]).is_err());
    assert!(average::create("workspace", &[("center".into(), "1,2".into())]).is_err());
    assert!(average::create("workspace", &[("size".into(), "0,0,0".into())]).is_err());
}

#[test]
fn averagers_work_from_many_threads() {
    let center = Isometry3::new(Vector3::new(6.0, -4.0, 2.0), Vector3::z() * 0.8);
    let samples = scattered(14, 9, &center, 0.05, 1.0);
    let methods: Vec<Box<dyn Averager>> = all_methods();
    std::thread::scope(|scope| {
        for method in &methods {
            let first = method.average(&samples, None).unwrap();
            let handles: Vec<_> = (0..3)
                .map(|_| scope.spawn(|| method.average(&samples, None).unwrap()))
                .collect();
            for handle in handles {
                assert_eq!(
                    handle.join().unwrap(),
                    first,
                    "{}: same bits on every thread",
                    method.name()
                );
            }
        }
    });
}

#[test]
fn the_raw_element_wise_map_shrinks_points_as_the_paper_does() {
    let a = Sample::new(Isometry3::rotation(Vector3::z() * 0.1));
    let b = Sample::new(Isometry3::rotation(Vector3::z() * -0.1));
    let average = ElementWise::new().average(&[a, b], None).unwrap();
    let raw = average.element_wise.unwrap().mapping();
    let p = Point3::new(1000.0, 0.0, 0.0);
    let shrunk = raw.map_point(&p);
    assert!((shrunk.x - 1000.0 * 0.1f64.cos()).abs() < 1e-9, "{shrunk}");
    assert!((average.map_point(&p) - p).norm() < 1e-9);
    assert!((raw.inverse_map_point(&shrunk).unwrap() - p).norm() < 1e-9);
}

/// Issue 17: a sample file with a key framereg never writes is refused by name
/// (a misspelt `scale` once passed as a rigid registration), at the top and in
/// the transform, in both layouts; the report keys
/// `register` and `average` write, and an average's own fields, still load.
#[test]
fn samples_refuse_unknown_keys_by_name() {
    let schema = r#"{"schema": "framereg-registration", "version": 1,
        "target_from_source": {"rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "translation": [1, 2, 3]},
        "n_pairs": 4, "rms": 0.1, "residual_stats": null, "names": null, "KEY": 2.0}"#;
    let quaternion = r#"{"target_from_source": {"rotation": [0, 0, 0, 1], "translation": [1, 2, 3]},
        "iterations": 3, "spread": {}, "KEY": 2.0}"#;
    let nested = r#"{"target_from_source": {"rotation": [0, 0, 0, 1], "translation": [1, 2, 3], "KEY": 2.0}}"#;
    for (text, key) in [
        (schema, "scael"),
        (quaternion, "covarience"),
        (nested, "scale"),
    ] {
        let text = text.replace("KEY", key);
        let error = serde_json::from_str::<Sample>(&text).unwrap_err();
        assert!(
            error
                .to_string()
                .contains(&format!("unknown field `{key}`")),
            "{error}"
        );
        let kept = text.replace(&format!(", \"{key}\": 2.0"), "");
        let sample: Sample = serde_json::from_str(&kept).unwrap_or_else(|e| panic!("{kept}: {e}"));
        assert_eq!(
            sample.target_from_source.translation.vector,
            Vector3::new(1.0, 2.0, 3.0)
        );
    }
    // An average model with a misspelt key.
    let samples = scattered(5, 3, &Isometry3::identity(), 0.01, 1.0);
    let mean = Chordal::new().average(&samples, None).unwrap();
    let text = FusionModel::from(mean).to_json().unwrap();
    let misspelt = text.replacen("\"iterations\"", "\"iteration\"", 1);
    assert!(matches!(
        FusionModel::from_json(&misspelt),
        Err(FusionError::UnknownKey { ref key, .. }) if key == "iteration"
    ));
    assert!(FusionModel::from_json(&text).is_ok());
}
