//! `Ransac`: conformance, the accuracy set of the issue (exact inlier sets up to
//! 70 % outliers, Kabsch-on-inliers to 1e-9), reproducibility across thread
//! counts, exhaustive mode, known-good pairs, weights and the error paths.

mod robust_support;

use std::sync::Arc;

use framereg_core::testkit::conformance;
use framereg_core::{Estimator, Problem, RegistrationError};
use framereg_estimators::parallel::Parallelism;
use framereg_estimators::registry::create;
use framereg_estimators::robust::{MinimalMethod, Ransac, RansacParams};
use framereg_estimators::{Horn, Kabsch};
use robust_support::{Contaminated, distance};

#[test]
fn conformance_with_each_minimal_solver() {
    conformance(&Ransac::default());
    conformance(
        &Ransac::new(RansacParams::default().with_minimal_solver(MinimalMethod::ThreePoint))
            .unwrap(),
    );
    conformance(&Ransac::new(RansacParams::default().with_exhaustive_limit(0)).unwrap());
    conformance(
        &Ransac::default()
            .with_minimal_estimator(Arc::new(Horn::new()))
            .unwrap(),
    );
}

#[test]
fn finds_the_true_inliers_up_to_seventy_percent() {
    for (k, ratio) in [0.1, 0.3, 0.5, 0.7].into_iter().enumerate() {
        let data = Contaminated::new(1000, ratio, 100 + k as u64);
        let reference = data.reference();
        let registration = Ransac::default().estimate(&data.problem()).unwrap();
        assert_eq!(
            registration.inliers.as_deref(),
            Some(data.inliers.as_slice()),
            "{ratio}"
        );
        let (rotation, translation) = distance(
            &registration.target_from_source,
            &reference.target_from_source,
        );
        assert!(
            rotation < 1e-9 && translation < 1e-9,
            "{ratio}: {rotation:e} rad, {translation:e} mm"
        );
        let hypotheses = registration.iteration().unwrap().hypotheses.unwrap() as f64;
        println!(
            "outliers {ratio}: {hypotheses} hypotheses, {}",
            registration.iteration().unwrap().detail
        );
    }
}

#[test]
fn same_bits_on_any_number_of_threads() {
    let data = Contaminated::new(1500, 0.5, 7);
    let problem = data.problem().with_seed(99);
    let sequential =
        Ransac::new(RansacParams::default().with_parallelism(Parallelism::Sequential)).unwrap();
    let parallel =
        Ransac::new(RansacParams::default().with_parallelism(Parallelism::Parallel)).unwrap();
    let expected = sequential.estimate(&problem).unwrap();
    for threads in [1, 2, 3, 8] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let got = pool.install(|| parallel.estimate(&problem).unwrap());
        assert_eq!(got, expected, "{threads} threads");
    }
    // Another seed draws other samples but finds the same consensus.
    let other = sequential.estimate(&data.problem().with_seed(100)).unwrap();
    assert_eq!(other.inliers, expected.inliers);
}

#[test]
fn small_sets_try_every_triple() {
    let data = Contaminated::new(20, 0.3, 21);
    let registration = Ransac::default().estimate(&data.problem()).unwrap();
    let extra = registration.extra();
    let hypotheses = registration.iteration().unwrap().hypotheses.unwrap();
    assert_eq!(extra["exhaustive"], 1.0);
    assert_eq!(hypotheses, 1140); // C(20, 3)
    assert_eq!(
        registration.inliers.as_deref(),
        Some(data.inliers.as_slice())
    );
    // Exhaustive search does not depend on the seed.
    let other = Ransac::default()
        .estimate(&data.problem().with_seed(12345))
        .unwrap();
    assert_eq!(other, registration);
    // With the limit below C(n, 3), it samples.
    let sampled = Ransac::new(RansacParams::default().with_exhaustive_limit(1000)).unwrap();
    let registration = sampled.estimate(&data.problem()).unwrap();
    assert_eq!(registration.extra()["exhaustive"], 0.0);
    assert_eq!(
        registration.inliers.as_deref(),
        Some(data.inliers.as_slice())
    );
}

#[test]
fn samples_are_screened_before_solving() {
    let data = Contaminated::new(1000, 0.5, 22);
    let registration = Ransac::default().estimate(&data.problem()).unwrap();
    let extra = registration.extra();
    let hypotheses = registration.iteration().unwrap().hypotheses.unwrap() as f64;
    let screened = extra["rejected_degenerate"] + extra["rejected_inconsistent"];
    // Seven samples in eight hold an outlier; nearly all of them fail the
    // rigid-invariant check.
    assert!(screened >= 0.75 * hypotheses, "{extra:?}");
    assert_eq!(
        hypotheses,
        screened + extra["scored_hypotheses"] + extra["bailed_out"] + extra["rejected_by_solver"]
    );
    assert!(extra["local_optimisations"] >= 1.0);
    assert!(extra["required_hypotheses"] <= hypotheses);
}

#[test]
fn known_good_pairs_are_always_in() {
    let mut data = Contaminated::new(200, 0.2, 23);
    // Pair 0 is a reference seat, slightly worse than the threshold.
    data.pairs[0].target.x += 1.5;
    let plain = Ransac::default().estimate(&data.problem()).unwrap();
    assert!(!plain.inliers.as_ref().unwrap()[0]);
    let known = Ransac::new(RansacParams::default().with_known_inliers(vec![0])).unwrap();
    let registration = known.estimate(&data.problem()).unwrap();
    let mask = registration.inliers.as_ref().unwrap();
    assert!(mask[0]);
    assert_eq!(registration.weights.as_ref().unwrap()[0], 1.0);
    for i in 1..200 {
        assert_eq!(mask[i], data.inliers[i], "pair {i}");
    }
    let error = known.estimate(&Problem::new(&data.pairs[..0]));
    assert!(matches!(error, Err(RegistrationError::TooFewPairs { .. })));
    let out_of_range = Ransac::new(RansacParams::default().with_known_inliers(vec![500])).unwrap();
    assert!(matches!(
        out_of_range.estimate(&data.problem()),
        Err(RegistrationError::InvalidParameter { .. })
    ));
}

#[test]
fn weights_refit_and_zero_weights_are_ignored() {
    let data = Contaminated::new(300, 0.3, 24);
    let mut weights: Vec<f64> = (0..300).map(|i| 1.0 + (i % 3) as f64).collect();
    weights[5] = 0.0;
    let problem = Problem::new(&data.pairs).with_weights(&weights);
    let registration = Ransac::default().estimate(&problem).unwrap();
    let mask = registration.inliers.as_ref().unwrap();
    assert!(!mask[5]);
    let reported = registration.weights.as_ref().unwrap();
    for i in 0..300 {
        let expected = if i != 5 && data.inliers[i] {
            weights[i]
        } else {
            0.0
        };
        assert_eq!(reported[i], expected, "pair {i}");
    }
    // The refit is the weighted least-squares fit on the inliers.
    let chosen: Vec<_> = (0..300).filter(|&i| mask[i]).collect();
    let pairs: Vec<_> = chosen.iter().map(|&i| data.pairs[i]).collect();
    let chosen_weights: Vec<f64> = chosen.iter().map(|&i| weights[i]).collect();
    let reference = Kabsch::new()
        .estimate(&Problem::new(&pairs).with_weights(&chosen_weights))
        .unwrap();
    let (rotation, translation) = distance(
        &registration.target_from_source,
        &reference.target_from_source,
    );
    assert!(rotation < 1e-12 && translation < 1e-9);
}

#[test]
fn consensus_failures_are_typed() {
    // Threshold far below the noise: no sample survives the checks.
    let data = Contaminated::new(100, 0.0, 25);
    let tight = Ransac::new(
        RansacParams::default()
            .with_threshold(1e-6)
            .with_exhaustive_limit(0),
    )
    .unwrap();
    // That is not "a consensus of 0 inliers": the error says that no sample
    // could be scored, and why.
    match tight.estimate(&data.problem()) {
        Err(RegistrationError::NoScoredHypothesis {
            hypotheses,
            degenerate,
            inconsistent,
            solver_failed,
            threshold,
            ..
        }) => {
            assert_eq!(hypotheses, degenerate + inconsistent + solver_failed);
            assert!(inconsistent > 0 && threshold == 1e-6);
        }
        other => panic!("expected NoScoredHypothesis, got {other:?}"),
    }
    // More inliers required than exist.
    let data = Contaminated::new(100, 0.5, 26);
    let greedy = Ransac::new(RansacParams::default().with_min_inliers(60)).unwrap();
    match greedy.estimate(&data.problem()) {
        Err(RegistrationError::NoConsensus {
            best_inliers,
            required,
        }) => {
            assert_eq!((best_inliers, required), (50, 60));
        }
        other => panic!("expected NoConsensus, got {other:?}"),
    }
    // Too few hypotheses for the confidence: the best model comes back inside.
    let data = Contaminated::new(1000, 0.7, 27);
    let hasty = Ransac::new(RansacParams::default().with_max_iterations(40)).unwrap();
    match hasty.estimate(&data.problem()) {
        Err(RegistrationError::NotConverged { iterations, best }) => {
            assert_eq!(iterations, 40);
            assert!(best.iteration().unwrap().detail.contains("max_iterations"));
            assert_eq!(best.inliers.as_ref().map(Vec::len), Some(1000));
        }
        Ok(registration) => panic!("converged after {:?}", registration.iterations()),
        Err(other) => panic!("expected NotConverged, got {other:?}"),
    }
    // Confidence 1 runs the whole budget and is not an error.
    let thorough = Ransac::new(
        RansacParams::default()
            .with_confidence(1.0)
            .with_max_iterations(100),
    )
    .unwrap();
    let registration = thorough.estimate(&data.problem()).unwrap();
    assert_eq!(registration.iterations(), Some(100));
}

#[test]
fn parameters_are_checked_on_construction_and_in_the_registry() {
    for params in [
        RansacParams::default().with_threshold(0.0),
        RansacParams::default().with_threshold(f64::NAN),
        RansacParams::default().with_confidence(0.0),
        RansacParams::default().with_confidence(1.01),
        RansacParams::default().with_max_iterations(0),
        RansacParams::default().with_min_inliers(2),
    ] {
        assert!(
            matches!(
                Ransac::new(params.clone()),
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
    let built = create(
        "ransac",
        &given(&[
            ("threshold", "0.5"),
            ("confidence", "0.99"),
            ("max_iterations", "500"),
            ("seed", "7"),
            ("known-inliers", "0, 3;5"),
            ("minimal", "three-point"),
        ]),
    )
    .unwrap();
    let debug = format!("{built:?}");
    assert!(
        debug.contains("threshold: Some(0.5)") && debug.contains("seed: Some(7)"),
        "{debug}"
    );
    assert!(
        debug.contains("known_inliers: [0, 3, 5]") && debug.contains("ThreePoint"),
        "{debug}"
    );
    for (name, value) in [
        ("threshold", "-1"),
        ("threshold", "one"),
        ("confidence", "2"),
        ("seed", "-3"),
        ("known-inliers", "a,b"),
        ("minimal", "horn"),
        ("max-iterations", "1.5"),
    ] {
        let error = create("ransac", &given(&[(name, value)])).unwrap_err();
        match error {
            RegistrationError::InvalidParameter { name: reported, .. } => {
                assert_eq!(reported.replace('_', "-"), name, "{value}")
            }
            other => panic!("{name}={value}: {other:?}"),
        }
    }
}
