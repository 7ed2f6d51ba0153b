//! `Minimax` and `L1`, the cone-program methods: conformance, a worst residual
//! never above Kabsch's on the accuracy sets, agreement with a brute-force
//! minimax search on small sets, the support multipliers, and the error paths.
#![cfg(feature = "convex")]

mod robust_support;

use framereg_core::testkit::{conformance, random_isometry};
use framereg_core::{
    Estimator, Isometry3, Point3, PointPair, Problem, RegistrationError, Rotation3, Vector3,
};
use framereg_estimators::Kabsch;
use framereg_estimators::registry::create;
use framereg_estimators::robust::{L1, Minimax, SocpParams};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use robust_support::Contaminated;

#[test]
fn conformance_of_both() {
    conformance(&Minimax::default());
    conformance(&L1::default());
}

#[test]
fn the_worst_residual_is_never_above_kabsch() {
    for (k, ratio) in [0.0, 0.1, 0.3, 0.5, 0.7].into_iter().enumerate() {
        for count in [32, 200] {
            let data = Contaminated::new(count, ratio, 400 + k as u64);
            let problem = data.problem();
            let minimax = Minimax::default().estimate(&problem).unwrap();
            let kabsch = Kabsch::new().estimate(&problem).unwrap();
            assert!(
                minimax.max_residual() <= kabsch.max_residual(),
                "{count} pairs, {ratio}: {} > {}",
                minimax.max_residual(),
                kabsch.max_residual()
            );
            let start = minimax.extra()["least_squares_worst_residual"];
            assert!(
                (start - kabsch.max_residual()).abs() <= 1e-12 * start,
                "{start}"
            );
            // The multipliers sum to one over the pairs that hold the worst residual.
            let support = minimax.weights.as_ref().unwrap();
            let total: f64 = support.iter().sum();
            assert!((total - 1.0).abs() < 1e-6, "{total}");
            for (i, &z) in support.iter().enumerate() {
                if z > 1e-3 {
                    let gap = minimax.max_residual() - minimax.residuals[i];
                    assert!(
                        gap < 1e-6 * minimax.max_residual(),
                        "pair {i} supports but is {gap} inside"
                    );
                }
            }
        }
    }
}

#[test]
fn the_thousand_pair_sets_too() {
    for (k, ratio) in [0.1, 0.3, 0.5, 0.7].into_iter().enumerate() {
        let data = Contaminated::new(1000, ratio, 100 + k as u64);
        let minimax = Minimax::default().estimate(&data.problem()).unwrap();
        let kabsch = Kabsch::new().estimate(&data.problem()).unwrap();
        assert!(minimax.max_residual() <= kabsch.max_residual(), "{ratio}");
        // Constraint generation kept the cone program small.
        let active = minimax.extra()["active_pairs"];
        assert!(active < 200.0, "{ratio}: {active} active pairs");
    }
}

/// The radius of the smallest ball enclosing `points` (at most six), by trying
/// every support set of one to four points.
fn enclosing_radius(points: &[Vector3]) -> f64 {
    let n = points.len();
    let mut best = f64::INFINITY;
    for subset in 1u32..(1 << n) {
        let chosen: Vec<Vector3> = (0..n)
            .filter(|i| subset & (1 << i) != 0)
            .map(|i| points[i])
            .collect();
        if chosen.len() > 4 {
            continue;
        }
        let anchor = chosen[0];
        let k = chosen.len() - 1;
        let centre = if k == 0 {
            anchor
        } else {
            let d: Vec<Vector3> = chosen[1..].iter().map(|p| p - anchor).collect();
            let gram = DMatrix::from_fn(k, k, |i, j| d[i].dot(&d[j]));
            let rhs = DVector::from_fn(k, |i, _| d[i].norm_squared() / 2.0);
            let Some(lambda) = gram.lu().solve(&rhs) else {
                continue;
            };
            anchor + (0..k).fold(Vector3::zeros(), |a, j| a + d[j] * lambda[j])
        };
        let radius = (chosen[0] - centre).norm();
        if points
            .iter()
            .all(|p| (p - centre).norm() <= radius * (1.0 + 1e-12) + 1e-12)
        {
            best = best.min(radius);
        }
    }
    best
}

/// The worst residual for rotation `rotation` with the best translation.
fn worst_for(rotation: &Rotation3, pairs: &[PointPair]) -> f64 {
    let points: Vec<Vector3> = pairs
        .iter()
        .map(|p| p.target.coords - rotation * p.source.coords)
        .collect();
    enclosing_radius(&points)
}

/// A brute-force minimax: random rotations about `start` at shrinking radii,
/// keeping any improvement.
fn brute_force(start: &Rotation3, pairs: &[PointPair], rng: &mut ChaCha8Rng) -> f64 {
    let mut best_rotation = *start;
    let mut best = worst_for(start, pairs);
    let mut radius = 2e-2;
    while radius > 1e-11 {
        for _ in 0..60 {
            let direction = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            let candidate = best_rotation * Rotation3::new(direction * radius);
            let value = worst_for(&candidate, pairs);
            if value < best {
                best = value;
                best_rotation = candidate;
            }
        }
        radius *= 0.5;
    }
    best
}

#[test]
fn matches_a_brute_force_search_on_small_sets() {
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    for trial in 0..6 {
        let truth: Isometry3 = random_isometry(&mut rng, 500.0);
        let count = 5 + trial % 2;
        let pairs: Vec<PointPair> = (0..count)
            .map(|_| {
                let p = Point3::new(
                    rng.random_range(-200.0..200.0),
                    rng.random_range(-200.0..200.0),
                    rng.random_range(-200.0..200.0),
                );
                let error = Vector3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                );
                PointPair::new(p, truth * p + error)
            })
            .collect();
        let minimax = Minimax::default().estimate(&Problem::new(&pairs)).unwrap();
        let ours = minimax.max_residual();
        let rotation = minimax.target_from_source.rotation.to_rotation_matrix();
        // The translation is optimal for the rotation found...
        let enclosing = worst_for(&rotation, &pairs);
        assert!(
            (ours - enclosing).abs() <= 1e-9 * ours,
            "trial {trial}: {ours} vs ball {enclosing}"
        );
        // ...and no rotation nearby does better, from our answer or from Kabsch's.
        let kabsch = Kabsch::new().estimate(&Problem::new(&pairs)).unwrap();
        for start in [
            rotation,
            kabsch.target_from_source.rotation.to_rotation_matrix(),
        ] {
            let searched = brute_force(&start, &pairs, &mut rng);
            assert!(
                searched >= ours * (1.0 - 1e-7),
                "trial {trial}: brute force {searched} < minimax {ours}"
            );
        }
    }
}

#[test]
fn weights_scale_the_residuals() {
    let data = Contaminated::new(40, 0.0, 12);
    let mut weights = vec![1.0; 40];
    weights[3] = 0.0; // excluded entirely
    weights[4] = 100.0; // held ten times tighter
    let problem = Problem::new(&data.pairs).with_weights(&weights);
    let registration = Minimax::default().estimate(&problem).unwrap();
    assert!(!registration.inliers.as_ref().unwrap()[3]);
    assert_eq!(registration.weights.as_ref().unwrap()[3], 0.0);
    let worst_weighted = (0..40)
        .filter(|&i| weights[i] > 0.0)
        .map(|i| weights[i].sqrt() * registration.residuals[i])
        .fold(0.0, f64::max);
    assert!((worst_weighted - registration.extra()["worst_residual"]).abs() < 1e-9);
    assert!(registration.residuals[4] * 10.0 <= worst_weighted * (1.0 + 1e-9));
}

#[test]
fn running_out_of_iterations_keeps_the_best_estimate() {
    let data = Contaminated::new(50, 0.2, 13);
    let short = Minimax::new(SocpParams::default().with_max_iterations(1)).unwrap();
    match short.estimate(&data.problem()) {
        Err(RegistrationError::NotConverged { iterations, best }) => {
            assert_eq!(iterations, 1);
            let kabsch = Kabsch::new().estimate(&data.problem()).unwrap();
            assert!(best.max_residual() <= kabsch.max_residual());
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
}

#[test]
fn parameters_are_checked_on_construction_and_in_the_registry() {
    for params in [
        SocpParams::default().with_max_iterations(0),
        SocpParams::default().with_tolerance(0.0),
        SocpParams::default().with_trust_radius(-0.1),
    ] {
        assert!(matches!(
            Minimax::new(params),
            Err(RegistrationError::InvalidParameter { .. })
        ));
        assert!(matches!(
            L1::new(params),
            Err(RegistrationError::InvalidParameter { .. })
        ));
    }
    let given = |list: &[(&str, &str)]| -> Vec<(String, String)> {
        list.iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    };
    for name in ["minimax", "l1"] {
        assert!(create(name, &given(&[("max_iterations", "20")])).is_ok());
        let error = create(name, &given(&[("max-iterations", "many")])).unwrap_err();
        assert!(
            matches!(error, RegistrationError::InvalidParameter { .. }),
            "{error}"
        );
    }
}
