//! Inputs the fuzzer (`fuzz/`, target `estimators`) found, kept as ordinary
//! tests: each once made a method return a non-finite or improper result.
//! RELIABILITY.md lists them.

use framereg_core::{Isometry3, PointPair, Problem, RegistrationError};
use framereg_estimators::registry::{create, methods};

/// Ok with a finite transform whose rotation is a unit quaternion, or an error.
fn assert_proper_or_error(result: Result<Isometry3, RegistrationError>, what: &str) {
    if let Ok(isometry) = result {
        assert!(
            isometry.translation.vector.iter().all(|c| c.is_finite()),
            "{what}: {isometry:?}"
        );
        let q = isometry.rotation.quaternion();
        assert!((q.norm() - 1.0).abs() < 1e-9, "{what}: {q:?}");
    }
}

/// Fifteen copies of one pair with a coordinate of `f64::MAX`: `minimax`'s
/// cheap `fit` returned a NaN translation (crash-26f7cf47).
#[test]
fn identical_pairs_at_the_top_of_the_range_are_an_error_not_nan() {
    let pairs = vec![PointPair::from_arrays([-47.0, -36.0, f64::MAX], [-33.0, -32.0, -28.0]); 15];
    let problem = Problem::new(&pairs);
    for method in methods() {
        let estimator = create(&method.name, &[]).unwrap();
        assert_proper_or_error(
            estimator.fit(&problem).map(|f| f.target_from_source),
            &method.name,
        );
        assert_proper_or_error(
            estimator.estimate(&problem).map(|r| r.target_from_source),
            &method.name,
        );
    }
    let minimax = create("minimax", &[]).unwrap();
    assert!(matches!(
        minimax.fit(&problem),
        Err(RegistrationError::Degenerate { .. })
    ));
}
