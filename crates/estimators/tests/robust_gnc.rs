//! `Gnc`: conformance with both surrogates, the accuracy set of the issue (exact
//! inlier sets up to 70 % outliers, Kabsch-on-inliers to 1e-9), the early exit on
//! clean data, and the error paths.

mod robust_support;

use framereg_core::testkit::conformance;
use framereg_core::{Estimator, Problem, RegistrationError};
use framereg_estimators::registry::create;
use framereg_estimators::robust::{Gnc, GncParams, Surrogate};
use robust_support::{Contaminated, distance};

fn gnc(surrogate: Surrogate) -> Gnc {
    Gnc::new(GncParams::default().with_surrogate(surrogate)).unwrap()
}

#[test]
fn conformance_with_each_surrogate() {
    conformance(&gnc(Surrogate::Tls));
    conformance(&gnc(Surrogate::Gm));
}

#[test]
fn finds_the_true_inliers_up_to_seventy_percent() {
    for (k, ratio) in [0.1, 0.3, 0.5, 0.7].into_iter().enumerate() {
        let data = Contaminated::new(1000, ratio, 300 + k as u64);
        let reference = data.reference();
        for surrogate in [Surrogate::Tls, Surrogate::Gm] {
            let registration = gnc(surrogate).estimate(&data.problem()).unwrap();
            assert_eq!(
                registration.inliers.as_deref(),
                Some(data.inliers.as_slice()),
                "{surrogate:?} at {ratio}"
            );
            let (rotation, translation) = distance(
                &registration.target_from_source,
                &reference.target_from_source,
            );
            assert!(
                rotation < 1e-9 && translation < 1e-9,
                "{surrogate:?} at {ratio}: {rotation:e} rad, {translation:e} mm"
            );
            let weights = registration.weights.as_ref().unwrap();
            if surrogate == Surrogate::Tls {
                assert!(
                    weights.iter().all(|&w| w == 0.0 || w == 1.0),
                    "TLS weights end binary"
                );
            }
        }
    }
}

#[test]
fn clean_data_exits_before_the_first_step() {
    let data = Contaminated::new(200, 0.0, 9);
    let registration = Gnc::default().estimate(&data.problem()).unwrap();
    assert_eq!(registration.iterations(), Some(0));
    assert_eq!(registration.inlier_count(), 200);
    let (rotation, _) = distance(
        &registration.target_from_source,
        &data.reference().target_from_source,
    );
    assert!(rotation < 1e-12);
}

#[test]
fn zero_weight_pairs_are_never_inliers() {
    let data = Contaminated::new(100, 0.2, 4);
    let mut weights = vec![1.0; 100];
    weights[10] = 0.0;
    weights[11] = 0.0;
    let registration = Gnc::default()
        .estimate(&Problem::new(&data.pairs).with_weights(&weights))
        .unwrap();
    let mask = registration.inliers.as_ref().unwrap();
    assert!(!mask[10] && !mask[11]);
    for i in (0..100).filter(|&i| i != 10 && i != 11) {
        assert_eq!(mask[i], data.inliers[i], "pair {i}");
    }
}

#[test]
fn running_out_of_iterations_keeps_the_best_estimate() {
    let data = Contaminated::new(300, 0.5, 8);
    let short = Gnc::new(GncParams::default().with_max_iterations(3)).unwrap();
    match short.estimate(&data.problem()) {
        Err(RegistrationError::NotConverged { iterations, best }) => {
            assert_eq!(iterations, 3);
            assert_eq!(best.weights.as_ref().map(Vec::len), Some(300));
            assert!(best.iteration().unwrap().detail.contains("max_iterations"));
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
}

#[test]
fn parameters_are_checked_on_construction_and_in_the_registry() {
    for params in [
        GncParams::default().with_noise_bound(0.0),
        GncParams::default().with_mu_factor(0.9),
        GncParams::default().with_max_iterations(0),
        GncParams::default().with_cost_tolerance(-1.0),
        GncParams::default().with_weight_tolerance(0.5),
    ] {
        assert!(
            matches!(
                Gnc::new(params),
                Err(RegistrationError::InvalidParameter { .. })
            ),
            "{params:?}"
        );
    }
    let given = |list: &[(&str, &str)]| -> Vec<(String, String)> {
        list.iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    };
    assert!(
        create(
            "gnc",
            &given(&[("noise_bound", "0.5"), ("surrogate", "gm")])
        )
        .is_ok()
    );
    assert!(create("gnc", &given(&[("surrogate", "tls")])).is_ok());
    for (name, value) in [
        ("surrogate", "huber"),
        ("noise-bound", "-2"),
        ("noise-bound", "wide"),
    ] {
        let error = create("gnc", &given(&[(name, value)])).unwrap_err();
        assert!(
            matches!(error, RegistrationError::InvalidParameter { .. }),
            "{name}={value}: {error}"
        );
    }
}
