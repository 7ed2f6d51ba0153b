//! The evidence of issue 15: the first-order predictions agree with Monte Carlo
//! within 5 %, for isotropic and anisotropic noise, N from 3 to 50, targets near
//! and far from the points; and for isotropic noise the general first-order TRE is
//! the Fitzpatrick–West–Maurer formula. The paper's 3-point method has its own
//! first-order covariance (its Jacobian), held to the same 5 % against the
//! Monte Carlo of `ThreePoint` itself.

mod common;

use common::*;
use framereg_core::Point3;
use framereg_estimators::{Kabsch, ThreePoint};
use framereg_uncertainty::{MonteCarlo, NoiseModel, RegistrationCovariance, fitzpatrick_tre};

/// Trials per configuration: the RMS of a χ²₁-like error is then known to about
/// 1.1 % (one σ), the 95 % quantile to about 2 %.
const TRIALS: usize = 4000;

/// Relative agreement required.
const TOLERANCE: f64 = 0.05;

/// Near (inside the layout) and far (about three extents away) targets.
fn targets() -> Vec<Point3> {
    vec![
        Point3::new(40.0, -30.0, 20.0),
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(900.0, 300.0, 0.0),
        Point3::new(-200.0, 400.0, 1200.0),
    ]
}

fn check(n: usize, seed: u64, anisotropic: bool) {
    let mut rng = rng(seed);
    let points = layout(&mut rng, n, [0.0, 0.0, 0.0], [300.0, 250.0, 120.0]);
    let transform = cell_transform();
    let pairs = exact_pairs(&points, &transform);
    let noise = if anisotropic {
        NoiseModel::per_point(anisotropic_covariances(&mut rng, n))
    } else {
        NoiseModel::from_fle(0.5).unwrap()
    };
    let predicted = RegistrationCovariance::first_order(&pairs, None, &transform, &noise).unwrap();
    let targets = targets();
    let sampled = MonteCarlo::new(TRIALS)
        .with_seed(seed)
        .run(
            &Kabsch::new(),
            &pairs,
            None,
            &transform,
            &noise,
            &targets,
            None,
        )
        .unwrap();
    assert_eq!(sampled.failed_trials, 0);
    for (target, measured) in targets.iter().zip(&sampled.targets) {
        let prediction = predicted.target_error(target).unwrap();
        let rms_ratio = prediction.rms / measured.rms;
        let radius_ratio = prediction.radius_95 / measured.radius_95;
        assert!(
            (rms_ratio - 1.0).abs() < TOLERANCE && (radius_ratio - 1.0).abs() < TOLERANCE,
            "N = {n}, anisotropic {anisotropic}, target {target:?}: predicted rms {} r95 {}, \
             Monte Carlo rms {} r95 {}",
            prediction.rms,
            prediction.radius_95,
            measured.rms,
            measured.radius_95
        );
    }
}

#[test]
fn isotropic_predictions_agree_with_monte_carlo() {
    for (n, seed) in [(3, 11), (4, 12), (10, 13), (50, 14)] {
        check(n, seed, false);
    }
}

#[test]
fn anisotropic_predictions_agree_with_monte_carlo() {
    for (n, seed) in [(3, 21), (4, 22), (10, 23), (50, 24)] {
        check(n, seed, true);
    }
}

#[test]
fn isotropic_first_order_tre_is_the_fitzpatrick_formula() {
    for (n, seed) in [(3, 31), (5, 32), (20, 33)] {
        let mut rng = rng(seed);
        let points = layout(&mut rng, n, [100.0, -50.0, 300.0], [200.0, 150.0, 60.0]);
        let transform = cell_transform();
        let pairs = exact_pairs(&points, &transform);
        let noise = NoiseModel::from_fle(0.3).unwrap();
        let predicted =
            RegistrationCovariance::first_order(&pairs, None, &transform, &noise).unwrap();
        for target in targets() {
            let general = predicted.target_rms(&target);
            let closed_form = fitzpatrick_tre(0.3, &points, &target).unwrap();
            assert!(
                (general / closed_form - 1.0).abs() < 1e-9,
                "N = {n}: {general} vs {closed_form}"
            );
        }
    }
}

#[test]
fn the_rms_field_of_error_maps_is_the_per_point_prediction() {
    let mut rng = rng(41);
    let points = layout(&mut rng, 8, [0.0, 0.0, 0.0], [300.0, 250.0, 120.0]);
    let transform = cell_transform();
    let pairs = exact_pairs(&points, &transform);
    let noise = NoiseModel::per_point(anisotropic_covariances(&mut rng, 8));
    let predicted = RegistrationCovariance::first_order(&pairs, None, &transform, &noise).unwrap();
    let field = predicted.rms_field();
    for target in layout(&mut rng, 50, [0.0, 0.0, 0.0], [2000.0, 2000.0, 1000.0]) {
        let (fast, full) = (field.rms(&target), predicted.target_rms(&target));
        assert!(
            (fast / full - 1.0).abs() < 1e-10,
            "{target:?}: {fast} vs {full}"
        );
    }
}

fn check_three_point(n: usize, seed: u64, anisotropic: bool) {
    let mut rng = rng(seed);
    let points = layout(&mut rng, n, [0.0, 0.0, 0.0], [300.0, 250.0, 120.0]);
    let transform = cell_transform();
    let pairs = exact_pairs(&points, &transform);
    let noise = if anisotropic {
        NoiseModel::per_point(anisotropic_covariances(&mut rng, n))
    } else {
        NoiseModel::from_fle(0.5).unwrap()
    };
    // The paper's method uses the first three pairs; the others only verify.
    let predicted =
        RegistrationCovariance::three_point(&pairs, None, &transform, &noise, [0, 1, 2]).unwrap();
    let targets = targets();
    let sampled = MonteCarlo::new(TRIALS)
        .with_seed(seed)
        .run(
            &ThreePoint::new(),
            &pairs,
            None,
            &transform,
            &noise,
            &targets,
            None,
        )
        .unwrap();
    assert_eq!(sampled.failed_trials, 0);
    let least_squares =
        RegistrationCovariance::first_order(&pairs, None, &transform, &noise).unwrap();
    for (target, measured) in targets.iter().zip(&sampled.targets) {
        let prediction = predicted.target_error(target).unwrap();
        let rms_ratio = prediction.rms / measured.rms;
        let radius_ratio = prediction.radius_95 / measured.radius_95;
        assert!(
            (rms_ratio - 1.0).abs() < TOLERANCE && (radius_ratio - 1.0).abs() < TOLERANCE,
            "three-point, N = {n}, anisotropic {anisotropic}, target {target:?}: predicted rms \
             {} r95 {}, Monte Carlo rms {} r95 {}",
            prediction.rms,
            prediction.radius_95,
            measured.rms,
            measured.radius_95
        );
        // With more pairs than three, least squares over all of them is better
        // than the construction on three: the two predictions differ.
        if n > 3 {
            assert!(
                least_squares.target_rms(target) < prediction.rms,
                "{target:?}"
            );
        }
    }
}

#[test]
fn three_point_predictions_agree_with_monte_carlo() {
    for (n, seed, anisotropic) in [(3, 51, false), (3, 52, true), (6, 53, false), (6, 54, true)] {
        check_three_point(n, seed, anisotropic);
    }
}
