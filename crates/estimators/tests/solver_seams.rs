//! The solver seams: a user's own estimator plugs into RANSAC through
//! `EstimatorSolver`, and the built-in solvers agree with their estimators.

mod robust_support;

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use framereg_core::testkit::conformance;
use framereg_core::{Estimator, Fit, Isometry3, PointPair, Problem, RegistrationError};
use framereg_estimators::robust::Ransac;
use framereg_estimators::solver::{MinimalSolver, WeightedSolver};
use framereg_estimators::{Horn, Kabsch, ThreePoint, Umeyama};
use robust_support::{Contaminated, distance};

/// A user's own method: Horn's quaternion fit written against the public trait
/// only, counting its calls.
#[derive(Debug, Default)]
struct CountingHorn {
    calls: AtomicUsize,
}

impl Estimator for CountingHorn {
    fn name(&self) -> &str {
        "counting-horn"
    }

    fn min_pairs(&self) -> usize {
        3
    }

    fn fit(&self, problem: &Problem<'_>) -> Result<Fit, RegistrationError> {
        self.calls.fetch_add(1, Ordering::Relaxed);
        Horn::new().fit(problem)
    }
}

#[test]
fn a_users_own_estimator_plugs_into_ransac_as_minimal_and_refit_solver() {
    let data = Contaminated::new(200, 0.4, 31);
    let user = Arc::new(CountingHorn::default());
    let ransac = Ransac::default()
        .with_minimal_estimator(user.clone())
        .unwrap()
        .with_refit_estimator(user.clone())
        .unwrap();
    assert_eq!(ransac.minimal_solver().name(), "counting-horn");
    assert_eq!(ransac.refit_solver().name(), "counting-horn");
    let registration = ransac.estimate(&data.problem()).unwrap();
    assert!(
        user.calls.load(Ordering::Relaxed) > 10,
        "the user's method solved the hypotheses and refits"
    );
    assert_eq!(
        registration.inliers.as_deref(),
        Some(data.inliers.as_slice())
    );
    let (angle, shift) = distance(
        &registration.target_from_source,
        &data.reference().target_from_source,
    );
    assert!(angle < 1e-9 && shift < 1e-7, "{angle} {shift}");
    // The same bits as the built-in Horn solvers, through the trait.
    let builtin = Ransac::default()
        .with_minimal_solver(Arc::new(Horn::new()))
        .unwrap()
        .with_refit_solver(Arc::new(Horn::new()))
        .unwrap()
        .estimate(&data.problem())
        .unwrap();
    assert_eq!(builtin.inliers, registration.inliers);
    conformance(&ransac);
}

#[test]
fn a_scale_estimator_is_refused_by_rigid_ransac() {
    assert!(
        Ransac::default()
            .with_minimal_estimator(Arc::new(Umeyama::new()))
            .is_err()
    );
    assert!(
        Ransac::default()
            .with_refit_solver(Arc::new(Umeyama::new()))
            .is_err()
    );
}

#[test]
fn built_in_solvers_agree_with_their_estimators() {
    let data = Contaminated::new(50, 0.0, 32);
    let pairs = data.pairs.as_slice();
    let sample: [PointPair; 3] = [pairs[0], pairs[1], pairs[2]];
    let sample_problem = Problem::new(&sample);
    let methods: [(&dyn MinimalSolver, &dyn WeightedSolver, &dyn Estimator); 4] = [
        (&Kabsch::new(), &Kabsch::new(), &Kabsch::new()),
        (&Horn::new(), &Horn::new(), &Horn::new()),
        (&ThreePoint::new(), &ThreePoint::new(), &ThreePoint::new()),
        (&Umeyama::new(), &Umeyama::new(), &Umeyama::new()),
    ];
    for (minimal, weighted, estimator) in methods {
        // The solvers run the allocation-free kernels (for Kabsch and Umeyama a
        // reduced moment pass), so they agree with `fit` to rounding.
        let hypothesis = minimal.solve_minimal(&sample).unwrap();
        let expected = estimator.fit(&sample_problem).unwrap();
        let (angle, shift) = distance(&hypothesis.target_from_source, &expected.target_from_source);
        assert!(
            angle < 1e-14 && shift < 1e-11,
            "{}: minimal solve and fit agree ({angle:e} rad, {shift:e})",
            estimator.name()
        );
        assert!((hypothesis.scale - expected.scale).abs() < 1e-14);
        let weights: Vec<f64> = (0..pairs.len()).map(|i| (i % 3) as f64).collect();
        let solved = weighted.solve_weighted(pairs, Some(&weights)).unwrap();
        let fitted = estimator
            .fit(&Problem::new(pairs).with_weights(&weights))
            .unwrap();
        let (angle, shift) = distance(&solved.target_from_source, &fitted.target_from_source);
        assert!(
            angle < 1e-14 && shift < 1e-11,
            "{}: weighted solve and fit agree ({angle:e} rad, {shift:e})",
            estimator.name()
        );
        // Too few pairs of positive weight: nothing to solve, not a panic.
        let few = vec![0.0; pairs.len()];
        assert!(weighted.solve_weighted(pairs, Some(&few)).is_none());
        let rotation = solved.target_from_source.rotation.to_rotation_matrix();
        let defect = (rotation.matrix().transpose() * rotation.matrix()
            - nalgebra::Matrix3::identity())
        .amax();
        assert!(defect < 1e-14 && rotation.matrix().determinant() > 0.0);
    }
    let _: Isometry3 = data.truth;
}

#[test]
fn a_users_own_estimator_plugs_into_gnc_and_irls() {
    use framereg_estimators::robust::{Gnc, Irls};
    use framereg_estimators::solver::EstimatorSolver;
    let data = Contaminated::new(300, 0.3, 33);
    let reference = data.reference().target_from_source;
    let user = Arc::new(CountingHorn::default());
    let solver = Arc::new(EstimatorSolver::new(user.clone()));
    let gnc = Gnc::default().with_solver(solver.clone()).unwrap();
    let irls = Irls::default().with_solver(solver).unwrap();
    assert_eq!(gnc.solver().name(), "counting-horn");
    let by_gnc = gnc.estimate(&data.problem()).unwrap();
    assert_eq!(by_gnc.inliers.as_deref(), Some(data.inliers.as_slice()));
    let (angle, shift) = distance(&by_gnc.target_from_source, &reference);
    assert!(angle < 1e-9 && shift < 1e-7, "gnc: {angle} {shift}");
    let calls_by_gnc = user.calls.load(Ordering::Relaxed);
    assert!(
        calls_by_gnc > 3,
        "GNC solved its iterations with the user's method"
    );
    // IRLS with the default Cauchy kernel down-weights rather than rejects: it
    // lands near the inliers' fit, and the user's method did the solves.
    let by_irls = irls.estimate(&data.problem()).unwrap();
    assert!(user.calls.load(Ordering::Relaxed) > calls_by_gnc);
    let by_default = Irls::default().estimate(&data.problem()).unwrap();
    let (angle, shift) = distance(&by_irls.target_from_source, &by_default.target_from_source);
    assert!(angle < 1e-9 && shift < 1e-6, "irls: {angle} {shift}");
}
