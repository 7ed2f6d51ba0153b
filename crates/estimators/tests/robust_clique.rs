//! `Clique` and `prune=clique`: conformance, the evidence at 50–99 %
//! outliers (a smaller version of `examples/clique_outliers.rs`, which runs five
//! seeds at every rate in release), a second rigid motion among the outliers,
//! invariance to the unit, the graph's representations and bounds, and the
//! error paths.

mod robust_support;

use framereg_core::testkit::conformance;
use framereg_core::{
    Estimator, Isometry3, PointPair, Problem, RegistrationError, Vector3, Warning,
};
use framereg_estimators::registry::create;
use framereg_estimators::robust::consistency_graph::{
    ConsistencyGraph, PairBounds, Representation,
};
use framereg_estimators::robust::prune::{CliquePruning, CliqueSearch, NoiseBound};
use framereg_estimators::robust::{Clique, CliqueParams, Gnc, Irls, Prune, Ransac};
use robust_support::{Contaminated, distance};

fn given(list: &[(&str, &str)]) -> Vec<(String, String)> {
    list.iter()
        .map(|(name, value)| (name.to_string(), value.to_string()))
        .collect()
}

fn extra(registration: &framereg_core::Registration, name: &str) -> f64 {
    registration.report.iteration().unwrap().extra[name]
}

#[test]
fn conformance_of_clique_and_of_every_pruned_method() {
    conformance(&Clique::default());
    conformance(
        &Clique::new(CliqueParams::default().with_noise_bound(NoiseBound::Fixed(1.0))).unwrap(),
    );
    for name in ["ransac", "gnc", "irls"] {
        conformance(
            create(name, &given(&[("prune", "clique")]))
                .unwrap()
                .as_ref(),
        );
    }
}

/// The evidence in debug: 1 000 pairs, 0.1 mm noise, uniform outliers
/// at 50–99 %, two seeds per rate (the example runs five in release): the exact
/// inlier set, and within 1e-4 rad and 0.3 mm of Kabsch on the inliers, with
/// the full graph (the clique proven maximum) and with the default sampled
/// search (proven only where it fell back to the full graph).
#[test]
fn recovers_the_inlier_set_from_fifty_to_ninety_nine_percent() {
    let full = Clique::new(CliqueParams::default().with_search(CliqueSearch::Full)).unwrap();
    for (k, rate) in [0.5, 0.9, 0.95, 0.98, 0.99].into_iter().enumerate() {
        for seed in 0..2 {
            let data = Contaminated::new(1000, rate, 1000 * seed + k as u64);
            let reference = data.reference();
            let sampled = Clique::default().estimate(&data.problem()).unwrap();
            assert_eq!(
                sampled.inliers.as_deref(),
                Some(data.inliers.as_slice()),
                "sampled {rate} seed {seed}"
            );
            let (rotation, translation) =
                distance(&sampled.target_from_source, &reference.target_from_source);
            assert!(
                rotation < 1e-4 && translation < 0.3,
                "sampled {rate}: {rotation:e} rad, {translation:e} mm"
            );
            // The rotation returned is a rotation: orthonormal, det +1.
            let rotation = sampled.target_from_source.rotation.to_rotation_matrix();
            let m = rotation.matrix();
            assert!((m.transpose() * m - framereg_core::Matrix3::identity()).norm() < 1e-12);
            assert!((m.determinant() - 1.0).abs() < 1e-12);
            let sample_size = extra(&sampled, "clique_sample_size");
            assert_eq!(
                extra(&sampled, "clique_proven_maximum"),
                if sample_size == 0.0 { 1.0 } else { 0.0 },
                "sampled {rate}"
            );
            // The subgraph decides where the inliers are plentiful.
            if rate <= 0.9 {
                assert!(sample_size > 0.0, "{rate} seed {seed}");
            }
            let bound = extra(&sampled, "clique_noise_bound");
            assert!(
                (0.35..1.0).contains(&bound),
                "sampled {rate}: bound {bound}"
            );
            let registration = full.estimate(&data.problem()).unwrap();
            assert_eq!(extra(&registration, "clique_sample_size"), 0.0);
            assert_eq!(
                registration.inliers.as_deref(),
                Some(data.inliers.as_slice()),
                "{rate} seed {seed}"
            );
            let (rotation, translation) = distance(
                &registration.target_from_source,
                &reference.target_from_source,
            );
            assert!(
                rotation < 1e-4 && translation < 0.3,
                "{rate}: {rotation:e} rad, {translation:e} mm"
            );
            let inliers = data.inliers.iter().filter(|&&inlier| inlier).count();
            assert_eq!(extra(&registration, "clique_size"), inliers as f64);
            assert_eq!(extra(&registration, "clique_proven_maximum"), 1.0);
            assert_eq!(extra(&registration, "clique_bound_derived"), 1.0);
            // 6 sigma of 0.1 mm noise, from the data.
            let bound = extra(&registration, "clique_noise_bound");
            assert!((0.35..1.0).contains(&bound), "{rate}: bound {bound}");
            assert!(
                registration
                    .diagnostics
                    .warnings
                    .iter()
                    .all(|w| !matches!(w, Warning::AmbiguousConsensus { .. }))
            );
        }
    }
}

#[test]
fn pruning_rescues_ransac_gnc_and_irls_at_ninety_nine_percent() {
    let data = Contaminated::new(1000, 0.99, 77);
    let reference = data.reference();
    assert!(
        Ransac::default().estimate(&data.problem()).is_err() || {
            // Without pruning RANSAC may return something, but not the inlier set.
            let registration = Ransac::default().estimate(&data.problem()).unwrap();
            registration.inliers.as_deref() != Some(data.inliers.as_slice())
        }
    );
    let methods: [Box<dyn Estimator>; 3] = [
        Box::new(Ransac::default().with_prune(Prune::Clique)),
        Box::new(Gnc::default().with_prune(Prune::Clique)),
        Box::new(Irls::default().with_prune(Prune::Clique)),
    ];
    for method in &methods {
        let registration = method.estimate(&data.problem()).unwrap();
        let (rotation, translation) = distance(
            &registration.target_from_source,
            &reference.target_from_source,
        );
        assert!(
            rotation < 1e-4 && translation < 0.3,
            "{}: {rotation:e} rad, {translation:e} mm",
            method.name()
        );
        // Every outlier is out; the pruned methods keep only clique members.
        let mask = registration.inliers.as_ref().unwrap();
        for (i, &kept) in mask.iter().enumerate() {
            assert!(
                !kept || data.inliers[i],
                "{}: outlier {i} kept",
                method.name()
            );
        }
        assert_eq!(
            extra(&registration, "clique_size"),
            10.0,
            "{}",
            method.name()
        );
    }
}

/// `count` pairs following `motion` at sources spread over the cube.
fn following(motion: &Isometry3, count: usize, phase: f64) -> Vec<PointPair> {
    (0..count)
        .map(|i| {
            let f = i as f64 + phase;
            let p = framereg_core::Point3::new(
                500.0 + 480.0 * (0.91 * f).sin(),
                500.0 + 480.0 * (1.37 * f).cos(),
                500.0 + 480.0 * (0.53 * f).sin() * (0.29 * f).cos(),
            );
            // Noise of the inliers' size (about 0.1 mm per axis), deterministic.
            let noise = Vector3::new((7.1 * f).sin(), (5.3 * f).cos(), (3.7 * f).sin()) * 0.14;
            PointPair::new(p, motion * p + noise)
        })
        .collect()
}

/// The hard case for pairwise pruning: outliers that share a second rigid motion
/// are as consistent with each other as the inliers. The larger set wins, and
/// when the two are near the same size the result says so.
#[test]
fn a_second_rigid_motion_among_the_outliers() {
    let data = Contaminated::new(1000, 0.7, 5);
    let inliers: Vec<PointPair> = data.inlier_pairs();
    assert_eq!(inliers.len(), 300);
    let second = Isometry3::new(
        Vector3::new(120.0, -40.0, 300.0),
        Vector3::new(0.2, 1.1, -0.4),
    );
    for (cluster, ambiguous) in [(250, true), (120, false)] {
        let mut pairs = inliers.clone();
        pairs.extend(following(&(second * data.truth), cluster, 0.5));
        let registration = Clique::default().estimate(&Problem::new(&pairs)).unwrap();
        let mask = registration.inliers.as_ref().unwrap();
        assert!(mask[..300].iter().all(|&kept| kept), "cluster {cluster}");
        assert!(mask[300..].iter().all(|&kept| !kept), "cluster {cluster}");
        let warning = registration
            .diagnostics
            .warnings
            .iter()
            .find(|w| matches!(w, Warning::AmbiguousConsensus { .. }))
            .cloned();
        match &warning {
            Some(
                found @ Warning::AmbiguousConsensus {
                    kept,
                    runner_up,
                    runner_up_first,
                },
            ) => {
                assert!(ambiguous, "cluster {cluster}: {found:?}");
                assert_eq!((kept, runner_up, runner_up_first), (&300, &cluster, &300));
                assert!(found.to_string().contains("ambiguous consensus"));
            }
            _ => assert!(!ambiguous, "cluster {cluster}: no warning"),
        }
        assert_eq!(extra(&registration, "clique_runner_up"), cluster as f64);
    }
    // A cluster larger than the inliers is chosen instead, and still flagged.
    let mut pairs = inliers.clone();
    pairs.extend(following(&(second * data.truth), 320, 0.5));
    let registration = Clique::default().estimate(&Problem::new(&pairs)).unwrap();
    assert_eq!(registration.inlier_count(), 320);
    assert!(
        registration.inliers.as_ref().unwrap()[300..]
            .iter()
            .all(|&kept| kept)
    );
    assert!(registration.diagnostics.warnings.iter().any(|w| matches!(
        w,
        Warning::AmbiguousConsensus {
            kept: 320,
            runner_up: 300,
            ..
        }
    )));
}

/// A sampled result is a clique of the graph at its bound (every pair within
/// `c̄` of one rigid motion: the triangle inequality), holds every inlier, and
/// is not claimed to be maximum; the full search over the same pairs proves a
/// clique of the same size.
#[test]
fn a_sampled_set_is_a_clique_of_the_graph_at_its_bound() {
    for (rate, seed) in [(0.5, 3), (0.8, 4)] {
        let data = Contaminated::new(600, rate, seed);
        let pruned = CliquePruning::default().prune(&data.problem()).unwrap();
        assert!(pruned.sample_size.is_some_and(|m| m < 300), "{rate}");
        assert!(!pruned.proven_maximum && pruned.derived);
        assert_eq!(pruned.kept, data.inliers, "{rate}");
        let graph =
            ConsistencyGraph::build(&data.pairs, PairBounds::Uniform(pruned.noise_bound), None)
                .unwrap();
        let members: Vec<usize> = (0..600).filter(|&i| pruned.kept[i]).collect();
        for (a, &i) in members.iter().enumerate() {
            for &j in &members[a + 1..] {
                assert!(graph.is_adjacent(i, j), "{rate}: {i} {j}");
            }
        }
        let full = CliquePruning {
            search: CliqueSearch::Full,
            ..CliquePruning::default()
        }
        .prune(&data.problem())
        .unwrap();
        assert!(full.proven_maximum && full.sample_size.is_none());
        assert_eq!(full.clique_size, pruned.clique_size, "{rate}");
    }
}

#[test]
fn the_unit_does_not_change_the_clique() {
    let data = Contaminated::new(400, 0.9, 21);
    let in_metres: Vec<PointPair> = data
        .pairs
        .iter()
        .map(|p| {
            PointPair::new(
                (p.source.coords / 1000.0).into(),
                (p.target.coords / 1000.0).into(),
            )
        })
        .collect();
    let millimetres = Clique::default().estimate(&data.problem()).unwrap();
    let metres = Clique::default()
        .estimate(&Problem::new(&in_metres))
        .unwrap();
    assert_eq!(millimetres.inliers, metres.inliers);
    assert_eq!(
        millimetres.inliers.as_deref(),
        Some(data.inliers.as_slice())
    );
    let ratio = extra(&millimetres, "clique_noise_bound") / extra(&metres, "clique_noise_bound");
    assert!((ratio / 1000.0 - 1.0).abs() < 1e-6, "{ratio}");
    let shift = (millimetres.target_from_source.translation.vector
        - metres.target_from_source.translation.vector * 1000.0)
        .norm();
    assert!(shift < 1e-6, "{shift}");
}

#[test]
fn a_given_noise_bound_is_used_as_given() {
    let data = Contaminated::new(300, 0.8, 8);
    let method = create("clique", &given(&[("noise-bound", "1")])).unwrap();
    let registration = method.estimate(&data.problem()).unwrap();
    assert_eq!(
        registration.inliers.as_deref(),
        Some(data.inliers.as_slice())
    );
    assert_eq!(extra(&registration, "clique_noise_bound"), 1.0);
    assert_eq!(extra(&registration, "clique_bound_derived"), 0.0);
}

#[test]
fn dense_and_sparse_graphs_agree_and_per_pair_bounds_add() {
    let data = Contaminated::new(300, 0.5, 13);
    let bounds = PairBounds::Uniform(0.6);
    let dense =
        ConsistencyGraph::build_as(&data.pairs, bounds, None, Representation::Dense).unwrap();
    let sparse =
        ConsistencyGraph::build_as(&data.pairs, bounds, None, Representation::Sparse).unwrap();
    assert!(dense.is_dense() && !sparse.is_dense());
    assert_eq!(dense.edge_count(), sparse.edge_count());
    for i in 0..data.pairs.len() {
        assert!(dense.neighbours(i).eq(sparse.neighbours(i)), "row {i}");
    }
    // Inliers are pairwise consistent.
    for i in (0..300).filter(|&i| data.inliers[i]) {
        for j in (0..300).filter(|&j| j != i && data.inliers[j]) {
            assert!(dense.is_adjacent(i, j));
        }
    }
    // Per-pair bounds of 0.6 each are the uniform bound; a larger one only adds.
    let per_pair = vec![0.6; 300];
    let same = ConsistencyGraph::build(&data.pairs, PairBounds::PerPair(&per_pair), None).unwrap();
    assert_eq!(same, dense);
    let mut wider = per_pair.clone();
    wider[0] = 50.0;
    let more = ConsistencyGraph::build(&data.pairs, PairBounds::PerPair(&wider), None).unwrap();
    assert!(more.degree(0) > dense.degree(0));
    assert!(dense.neighbours(0).all(|j| more.is_adjacent(0, j)));
    // Restricting a loose graph gives the tight one.
    let loose = ConsistencyGraph::build(&data.pairs, PairBounds::Uniform(5.0), None).unwrap();
    assert_eq!(loose.restricted(&data.pairs, bounds).unwrap(), dense);
    let sparse_loose = ConsistencyGraph::build_as(
        &data.pairs,
        PairBounds::Uniform(5.0),
        None,
        Representation::Sparse,
    )
    .unwrap();
    assert_eq!(
        sparse_loose.restricted(&data.pairs, bounds).unwrap(),
        sparse
    );
}

#[test]
fn pairs_of_zero_weight_are_never_kept() {
    let data = Contaminated::new(200, 0.5, 4);
    let mut weights = vec![1.0; 200];
    let first_inlier = data.inliers.iter().position(|&inlier| inlier).unwrap();
    weights[first_inlier] = 0.0;
    let problem = data.problem().with_weights(&weights);
    let pruned = CliquePruning::default().prune(&problem).unwrap();
    assert!(!pruned.kept[first_inlier]);
    assert_eq!(pruned.clique_size, 99);
    let registration = Clique::default().estimate(&problem).unwrap();
    assert!(!registration.inliers.as_ref().unwrap()[first_inlier]);
    assert_eq!(registration.inlier_count(), 99);
}

#[test]
fn bad_parameters_and_no_consensus_are_typed_errors() {
    for (name, value) in [
        ("noise-bound", "-1"),
        ("noise-bound", "wide"),
        ("max-nodes", "0"),
    ] {
        let error = create("clique", &given(&[(name, value)])).unwrap_err();
        assert!(
            matches!(&error, RegistrationError::InvalidParameter { name: got, .. } if got == name),
            "{name}={value}: {error:?}"
        );
    }
    let error = create("gnc", &given(&[("prune", "maybe")])).unwrap_err();
    assert!(matches!(error, RegistrationError::InvalidParameter { .. }));
    // Unrelated pairs under a tiny bound: no three agree.
    let pairs: Vec<PointPair> = (0..20)
        .map(|i| {
            let f = i as f64;
            PointPair::from_arrays(
                [100.0 * (0.9 * f).sin(), 100.0 * (1.3 * f).cos(), 10.0 * f],
                [
                    90.0 * (2.1 * f).cos(),
                    80.0 * (0.7 * f).sin(),
                    50.0 * (1.9 * f).sin(),
                ],
            )
        })
        .collect();
    let method =
        Clique::new(CliqueParams::default().with_noise_bound(NoiseBound::Fixed(1e-6))).unwrap();
    let error = method.estimate(&Problem::new(&pairs)).unwrap_err();
    assert!(
        matches!(error, RegistrationError::NoConsensus { required: 3, best_inliers } if best_inliers < 3),
        "{error:?}"
    );
}
