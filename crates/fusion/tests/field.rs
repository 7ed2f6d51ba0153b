//! Error-field models: Gaussian process and thin-plate spline on the synthetic
//! robot, predictive variance, conditioning, serde, inverse maps, typed errors.

mod common;

use framereg_core::{
    Estimator, Isometry3, Mapping, Point3, PointPair, Problem, RegistrationError, Vector3,
};
use framereg_estimators::Kabsch;
use framereg_fusion::field::{
    ErrorFieldModel, GaussianProcess, GpConfig, GpHyperparameters, GpModel, KernelKind, Objective,
    Polyharmonic, RbfConfig, Smoothing, ThinPlateSpline, VectorField,
};
use framereg_fusion::{FusionError, FusionModel, Warning};

fn residuals(pairs: &[PointPair]) -> (Vec<Point3>, Vec<Vector3>) {
    let global = Kabsch::new().estimate(&Problem::new(pairs)).unwrap();
    (
        pairs.iter().map(|p| p.source).collect(),
        pairs
            .iter()
            .map(|p| p.target - global.map_point(&p.source))
            .collect(),
    )
}

#[test]
fn every_kernel_and_objective_learns_the_field() {
    let pairs = common::registration_pairs(20, 200, 0.05);
    let problem = Problem::new(&pairs);
    let queries = common::held_out(21, 500);
    let global = Kabsch::new().estimate(&problem).unwrap();
    let baseline = common::mean_error(&queries, |p| global.map_point(p));
    for kernel in [
        KernelKind::SquaredExponential,
        KernelKind::Matern32,
        KernelKind::Matern52,
    ] {
        for objective in [Objective::MarginalLikelihood, Objective::LeaveOneOut] {
            let config = GpConfig::new()
                .with_kernel(kernel)
                .with_objective(objective);
            let model = ErrorFieldModel::fit(&problem, &Kabsch::new(), &config).unwrap();
            let error = common::mean_error(&queries, |p| model.map_point(p));
            assert!(
                error < baseline / 5.0,
                "{kernel:?} {objective:?}: {error} vs global {baseline}"
            );
            let search = model.field.search().unwrap();
            assert_eq!(search.objective, objective);
            assert!(search.points <= 256);
        }
    }
    for kernel in [
        Polyharmonic::ThinPlate,
        Polyharmonic::Cubic,
        Polyharmonic::ThinPlateLog,
    ] {
        let model = ErrorFieldModel::fit(
            &problem,
            &Kabsch::new(),
            &RbfConfig::new().with_kernel(kernel),
        )
        .unwrap();
        let error = common::mean_error(&queries, |p| model.map_point(p));
        assert!(
            error < baseline / 5.0,
            "{kernel:?}: {error} vs global {baseline}"
        );
        assert!(model.field.selection().unwrap().loo_rms < 1.0);
    }
}

#[test]
fn predictive_variance_is_small_at_the_data_and_the_prior_far_away() {
    let pairs = common::registration_pairs(22, 200, 0.05);
    let (inputs, values) = residuals(&pairs);
    let gp = GaussianProcess::fit(
        &inputs,
        &values,
        &GpConfig::new().with_kernel(KernelKind::Matern52),
    )
    .unwrap();
    let h = gp.hyperparameters();
    let (_, at_data) = gp.predict_with_variance(&inputs[0]);
    assert!(
        at_data < 10.0 * h.noise_variance + 1e-3 * h.signal_variance,
        "{at_data} vs noise {}",
        h.noise_variance
    );
    let far = Point3::new(1e6, 1e6, 1e6);
    let (mean, prior) = gp.predict_with_variance(&far);
    assert!((prior - h.signal_variance).abs() < 1e-9 * h.signal_variance);
    let average = values.iter().sum::<Vector3>() / values.len() as f64;
    assert!(
        (mean - average).norm() < 1e-9,
        "far away the prediction reverts to the mean"
    );
    // Batched and single variances agree; so do the means.
    let queries = common::held_out(23, 700);
    let batch = gp.predict_many_with_variance(&queries);
    for (q, (m, v)) in queries.iter().zip(&batch).step_by(97) {
        let (m1, v1) = gp.predict_with_variance(q);
        assert!((m - m1).norm() < 1e-9 && (v - v1).abs() < 1e-9);
        assert!((gp.value(q) - m).norm() < 1e-9);
    }
    // Away from the data the variance rises towards the prior.
    let (_, outside) = gp.predict_with_variance(&Point3::new(3000.0, 3000.0, -2000.0));
    assert!(
        outside > 100.0 * at_data && outside <= prior * (1.0 + 1e-12),
        "{outside} vs {at_data}, prior {prior}"
    );
}

#[test]
fn ill_conditioned_kernels_get_jitter_and_a_warning() {
    // Every input twice, no noise, a long length scale: singular without jitter.
    let base = common::held_out(24, 40);
    let inputs: Vec<Point3> = base.iter().chain(base.iter()).copied().collect();
    let values: Vec<Vector3> = inputs
        .iter()
        .map(|p| Vector3::new(p.x * 1e-3, 0.0, p.z * 1e-3))
        .collect();
    let config = GpConfig::new().with_hyperparameters(GpHyperparameters::new(5000.0, 1.0, 0.0));
    let gp = GaussianProcess::fit(&inputs, &values, &config).unwrap();
    assert!(gp.jitter() > 0.0);
    assert!(
        gp.warnings()
            .iter()
            .any(|w| matches!(w, Warning::Jitter { .. }))
    );
    assert!(gp.value(&inputs[3]).iter().all(|c| c.is_finite()));

    let spline = ThinPlateSpline::fit(
        &inputs,
        &values,
        &RbfConfig::new().with_smoothing(Smoothing::Fixed(0.0)),
    )
    .unwrap();
    assert!(spline.lambda() > 0.0);
    assert!(
        spline
            .warnings()
            .iter()
            .any(|w| matches!(w, Warning::Jitter { .. }))
    );
    assert!((spline.value(&inputs[5]) - values[5]).norm() < 1e-3);
}

#[test]
fn the_spline_copes_with_planar_registration_points() {
    // All registration points on a table (z = 0): a rank-3 tail instead of a
    // singular system.
    let inputs: Vec<Point3> = (0..100)
        .map(|i| Point3::new((i % 10) as f64 * 80.0, (i / 10) as f64 * 80.0, 0.0))
        .collect();
    let field = |p: &Point3| Vector3::new(1e-6 * p.x * p.y, 2e-3 * p.x, -1e-6 * p.y * p.y);
    let values: Vec<Vector3> = inputs.iter().map(field).collect();
    let spline = ThinPlateSpline::fit(&inputs, &values, &RbfConfig::new()).unwrap();
    let q = Point3::new(333.0, 444.0, 0.0);
    assert!(
        (spline.value(&q) - field(&q)).norm() < 0.05,
        "{}",
        (spline.value(&q) - field(&q)).norm()
    );
    let gp = GaussianProcess::fit(&inputs, &values, &GpConfig::new()).unwrap();
    assert!((gp.value(&q) - field(&q)).norm() < 0.05);
}

#[test]
fn models_round_trip_through_json() {
    let pairs = common::registration_pairs(25, 150, 0.05);
    let problem = Problem::new(&pairs);
    let gp = ErrorFieldModel::fit(&problem, &Kabsch::new(), &GpConfig::new()).unwrap();
    let json = serde_json::to_string(&gp).unwrap();
    let back: GpModel = serde_json::from_str(&json).unwrap();
    let rbf = ErrorFieldModel::fit(&problem, &Kabsch::new(), &RbfConfig::new()).unwrap();
    let rbf_back: FusionModel =
        FusionModel::from_json(&FusionModel::from(rbf.clone()).to_json().unwrap()).unwrap();
    assert_eq!(rbf_back.kind(), "thin-plate-spline");
    for p in common::held_out(26, 50) {
        assert_eq!(back.map_point(&p), gp.map_point(&p));
        let (a, va) = back.map_point_with_variance(&p);
        let (b, vb) = gp.map_point_with_variance(&p);
        assert!((a - b).norm() < 1e-9 && (va - vb).abs() < 1e-9 * vb.max(1e-12));
        assert_eq!(rbf_back.map_point(&p), rbf.map_point(&p));
    }
}

#[test]
fn inverse_maps_undo_the_corrected_maps() {
    let pairs = common::registration_pairs(27, 200, 0.05);
    let problem = Problem::new(&pairs);
    let gp = ErrorFieldModel::fit(&problem, &Kabsch::new(), &GpConfig::new()).unwrap();
    let rbf = ErrorFieldModel::fit(&problem, &Kabsch::new(), &RbfConfig::new()).unwrap();
    for p in common::held_out(28, 100) {
        for model in [&gp as &dyn Mapping, &rbf as &dyn Mapping] {
            let y = model.map_point(&p);
            assert!((model.inverse_map_point(&y).unwrap() - p).norm() < 1e-6);
            let pose = Isometry3::new(p.coords, Vector3::new(0.3, -0.1, 0.2));
            let back = model.inverse_map_pose(&model.map_pose(&pose)).unwrap();
            assert!((back.translation.vector - pose.translation.vector).norm() < 1e-6);
            assert!(back.rotation.angle_to(&pose.rotation) < 1e-12);
        }
    }
}

#[test]
fn fitting_is_deterministic() {
    let pairs = common::registration_pairs(29, 400, 0.05);
    let (inputs, values) = residuals(&pairs);
    let config = GpConfig::new().with_search_points(100).with_seed(3);
    let a = GaussianProcess::fit(&inputs, &values, &config).unwrap();
    let b = GaussianProcess::fit(&inputs, &values, &config).unwrap();
    assert_eq!(a.hyperparameters(), b.hyperparameters());
    let q = Point3::new(500.0, 100.0, 200.0);
    assert_eq!(a.value(&q), b.value(&q));
}

#[test]
fn bad_input_gives_typed_errors() {
    let inputs = vec![
        Point3::origin(),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(0.0, 1.0, 0.0),
    ];
    let values = vec![Vector3::zeros(); 3];
    let gp = GpConfig::new();
    assert!(matches!(
        GaussianProcess::fit(&inputs[..1], &values[..1], &gp),
        Err(FusionError::TooFewPoints {
            required: 2,
            got: 1,
            ..
        })
    ));
    assert!(matches!(
        GaussianProcess::fit(&inputs, &values[..2], &gp),
        Err(FusionError::InvalidParameter { .. })
    ));
    let mut nan = inputs.clone();
    nan[2].x = f64::NAN;
    assert!(matches!(
        GaussianProcess::fit(&nan, &values, &gp),
        Err(FusionError::NonFinite { index: 2, .. })
    ));
    let mut bad_value = values.clone();
    bad_value[1].z = f64::INFINITY;
    assert!(matches!(
        GaussianProcess::fit(&inputs, &bad_value, &gp),
        Err(FusionError::NonFinite { index: 1, .. })
    ));
    let bad_hyper = GpConfig::new().with_hyperparameters(GpHyperparameters::new(-1.0, 1.0, 0.0));
    assert!(matches!(
        GaussianProcess::fit(&inputs, &values, &bad_hyper),
        Err(FusionError::InvalidParameter { .. })
    ));
    let same = vec![Point3::new(1.0, 2.0, 3.0); 6];
    assert!(GaussianProcess::fit(&same, &[Vector3::x(); 6], &gp).is_err());
    assert!(matches!(
        ThinPlateSpline::fit(&inputs, &values, &RbfConfig::new()),
        Err(FusionError::TooFewPoints { required: 5, .. })
    ));
    assert!(ThinPlateSpline::fit(&same, &[Vector3::x(); 6], &RbfConfig::new()).is_err());
    let pts: Vec<Point3> = (0..10)
        .map(|i| Point3::new(i as f64, (i * i) as f64, 0.0))
        .collect();
    let bad_lambda = RbfConfig::new().with_smoothing(Smoothing::Fixed(-1.0));
    assert!(ThinPlateSpline::fit(&pts, &vec![Vector3::x(); 10], &bad_lambda).is_err());
    // A zero field fits (and predicts zero) without fuss.
    let zero = GaussianProcess::fit(&pts, &vec![Vector3::zeros(); 10], &gp).unwrap();
    assert_eq!(zero.value(&Point3::new(3.0, 3.0, 3.0)), Vector3::zeros());
}

#[test]
fn a_nearly_planar_grid_does_not_tilt_the_spline_off_its_plane() {
    // Seats on a table, their reported heights scattered by about a millimetre
    // over half a metre: a linear tail along z would be fitted to that noise.
    let inputs: Vec<Point3> = (0..16)
        .map(|i| {
            let wobble = [0.7, -1.1, 0.4, 1.3, -0.6, -0.9, 1.0, -0.2][i % 8];
            Point3::new(
                (i % 4) as f64 * 150.0,
                (i / 4) as f64 * 150.0,
                10.0 + wobble,
            )
        })
        .collect();
    // A smooth error that does not depend on z, plus noise of the size of the
    // height scatter.
    let field = |p: &Point3| Vector3::new(2e-3 * p.x, -1e-3 * p.y, 0.5 + 1e-6 * p.x * p.y);
    let noise = [0.3, -0.2, 0.1, -0.3, 0.2, 0.0, -0.1, 0.25];
    let values: Vec<Vector3> = inputs
        .iter()
        .enumerate()
        .map(|(i, p)| field(p) + Vector3::repeat(noise[i % 8]))
        .collect();
    let spline = ThinPlateSpline::fit(&inputs, &values, &RbfConfig::new()).unwrap();
    for height in [10.0, 200.0, 400.0] {
        let q = Point3::new(225.0, 300.0, height);
        let error = (spline.value(&q) - field(&q)).norm();
        assert!(error < 1.0, "{height} mm: the spline is off by {error}");
    }
}

/// Issue 12: the global registration of an error field is fitted on the cheap
/// path, with the transform, the RMS and the refusals of `estimate`.
#[test]
fn the_global_fit_is_the_estimate_on_the_cheap_path() {
    let pairs = common::registration_pairs(29, 120, 0.05);
    let weights: Vec<f64> = (0..120)
        .map(|i| if i % 9 == 0 { 0.0 } else { 1.0 })
        .collect();
    let kabsch = Kabsch::new();
    for problem in [
        Problem::new(&pairs),
        Problem::new(&pairs).with_weights(&weights),
    ] {
        let rich = common::WrappedEstimator::through_estimate(&kabsch);
        let old = ErrorFieldModel::fit(&problem, &rich, &RbfConfig::new()).unwrap();
        let new = ErrorFieldModel::fit(&problem, &kabsch, &RbfConfig::new()).unwrap();
        let registration = kabsch.estimate(&problem).unwrap();
        assert_eq!(
            new.global.target_from_source,
            registration.target_from_source
        );
        assert_eq!(new.global_rms.to_bits(), registration.rms().to_bits());
        assert_eq!(new.global, old.global);
        assert_eq!(new.global_rms.to_bits(), old.global_rms.to_bits());
        assert_eq!(new.method, "kabsch");
    }
    let line: Vec<PointPair> = (0..30)
        .map(|i| PointPair::from_arrays([i as f64 * 10.0, 0.0, 0.0], [i as f64 * 10.0, 1.0, 0.0]))
        .collect();
    let error = ErrorFieldModel::fit(&Problem::new(&line), &kabsch, &GpConfig::new()).unwrap_err();
    assert!(
        matches!(
            error,
            FusionError::Registration(RegistrationError::Degenerate { .. })
        ),
        "{error:?}"
    );
}

/// Issue 17: an error-field model file with a key its kind does not have is
/// refused, naming the key, at the top, in the global registration and in the
/// field.
#[test]
fn field_models_refuse_unknown_keys_by_name() {
    let pairs = common::registration_pairs(30, 60, 0.05);
    let problem = Problem::new(&pairs);
    let gp = ErrorFieldModel::fit(&problem, &Kabsch::new(), &GpConfig::new()).unwrap();
    let rbf = ErrorFieldModel::fit(&problem, &Kabsch::new(), &RbfConfig::new()).unwrap();
    for model in [FusionModel::from(gp), FusionModel::from(rbf)] {
        let text = model.to_json().unwrap();
        assert!(FusionModel::from_json(&text).is_ok());
        for (path, key) in [
            (None, "globl_rms"),
            (Some("global"), "sclae"),
            (Some("field"), "noise"),
        ] {
            let mut value: serde_json::Value = serde_json::from_str(&text).unwrap();
            let place = match path {
                Some(step) => &mut value[step],
                None => &mut value,
            };
            place
                .as_object_mut()
                .unwrap()
                .insert(key.to_string(), serde_json::json!(0.5));
            match FusionModel::from_json(&value.to_string()) {
                Err(FusionError::UnknownKey { key: named, .. }) => assert_eq!(named, key),
                other => panic!("{}: {key}: {other:?}", model.kind()),
            }
        }
    }
}
