//! Issue 16: the robust methods with no parameters, on data in any unit.
//!
//! - On a trajectory-like set with heavy-tailed, drift-like inlier errors and
//!   every tenth pair displaced by about thirty times those errors (the
//!   character of `pairs_fr2_desk_ORB_outliers10pct`, generated here),
//!   `ransac`, `gnc` and `irls` reject every displaced pair, keep at least
//!   99.5 % of the others and land within 5e-5 rad and 1 mm of the
//!   inliers-only least-squares fit, in metres and in millimetres.
//! - Multiplying every coordinate by 1000 gives the same inlier mask and the
//!   translation × 1000.
//! - A threshold comparable to the spread is warned about; a mirrored frame is
//!   warned about by every robust method.

use framereg_core::{
    Estimator, Isometry3, Point3, PointPair, Problem, Registration, RegistrationError, Vector3,
    Warning,
};
use framereg_estimators::Kabsch;
use framereg_estimators::registry::create;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const ROBUST: [&str; 3] = ["ransac", "gnc", "irls"];

/// A standard normal draw (Box–Muller).
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u: f64 = rng.random_range(f64::EPSILON..1.0);
    let v: f64 = rng.random_range(0.0..1.0);
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

/// A hand-held camera's trajectory about a desk (metres): `count` positions
/// on a wobbly loop 2–3 m across with height changes, mapped by a fixed
/// transform into the reference frame, with drift-like errors: a slowly
/// varying bias (a random walk, smoothed) plus noise whose level changes
/// along the run by a factor of five, so that the errors are heavy-tailed.
/// Every tenth pair (index % 10 == 0) is then moved by `displacement`.
/// Returns the pairs and the mask of the undisplaced ones.
fn trajectory(count: usize, seed: u64, displacement: Vector3) -> (Vec<PointPair>, Vec<bool>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let world_from_camera = Isometry3::new(
        Vector3::new(1.09, -0.72, 1.46),
        Vector3::new(-1.9, 0.4, -1.2),
    );
    let mut bias = Vector3::zeros();
    let mut velocity = Vector3::zeros();
    let mut pairs = Vec::with_capacity(count);
    for i in 0..count {
        let t = i as f64 / count as f64 * std::f64::consts::TAU;
        let source = Point3::new(
            1.2 * t.cos() + 0.3 * (3.0 * t).sin(),
            0.9 * t.sin() + 0.2 * (5.0 * t).cos(),
            0.25 * (2.0 * t).sin() + 0.05 * (7.0 * t).cos(),
        );
        // Drift: a smoothed random walk of the bias (millimetres per step).
        velocity = 0.95 * velocity
            + Vector3::new(normal(&mut rng), normal(&mut rng), normal(&mut rng)) * 2.3e-5;
        bias = 0.99 * bias + velocity;
        // Noise whose level moves between 0.7 and 7.6 mm along the run.
        let level = 2.3e-3 * (1.2 * (1.7 * t).sin() * (0.6 * t).cos()).exp();
        let noise = Vector3::new(normal(&mut rng), normal(&mut rng), normal(&mut rng)) * level;
        pairs.push(PointPair::new(
            source,
            world_from_camera * source + bias + noise,
        ));
    }
    let mut clean = vec![true; count];
    for i in (0..count).step_by(10) {
        pairs[i].target += displacement;
        clean[i] = false;
    }
    (pairs, clean)
}

fn scaled(pairs: &[PointPair], factor: f64) -> Vec<PointPair> {
    pairs
        .iter()
        .map(|p| {
            PointPair::new(
                Point3::from(p.source.coords * factor),
                Point3::from(p.target.coords * factor),
            )
        })
        .collect()
}

fn kabsch_on(pairs: &[PointPair], mask: &[bool]) -> Registration {
    let chosen: Vec<PointPair> = pairs
        .iter()
        .zip(mask)
        .filter(|(_, keep)| **keep)
        .map(|(p, _)| *p)
        .collect();
    Kabsch::new().estimate(&Problem::new(&chosen)).unwrap()
}

fn run(name: &str, pairs: &[PointPair], params: &[(&str, &str)]) -> Registration {
    let params: Vec<(String, String)> = params
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    create(name, &params)
        .unwrap()
        .estimate(&Problem::new(pairs))
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn the_inlier_errors_are_heavy_tailed_and_the_displacement_thirty_times_them() {
    // The generated set has the character the tests below rely on.
    let (pairs, clean) = trajectory(2000, 16, Vector3::zeros());
    let fit = kabsch_on(&pairs, &clean);
    let mut residuals = fit.residuals.clone();
    residuals.sort_by(f64::total_cmp);
    let median = residuals[residuals.len() / 2];
    let largest = *residuals.last().unwrap();
    let sigma = median / framereg_estimators::robust::irls::MEDIAN_RESIDUAL_PER_SIGMA;
    // Past the Gaussian 99.9 % point (4.03 σ), as on fr2_desk (5.0 σ).
    println!("largest residual {largest} m = {} sigma", largest / sigma);
    assert!(
        largest > 4.3 * sigma,
        "largest {largest} = {} sigma",
        largest / sigma
    );
    // The displacement used below, 0.77 m, is about thirty times the largest.
    let displacement = Vector3::new(0.5, -0.3, 0.4).norm();
    assert!(
        displacement > 20.0 * largest && displacement < 60.0 * largest,
        "{largest}"
    );
}

#[test]
fn no_parameters_reject_every_displaced_pair_in_metres_and_millimetres() {
    let (metres, clean) = trajectory(2000, 16, Vector3::new(0.5, -0.3, 0.4));
    for (unit, factor) in [("m", 1.0), ("mm", 1000.0)] {
        let pairs = scaled(&metres, factor);
        let reference = kabsch_on(&pairs, &clean);
        for name in ROBUST {
            let registration = run(name, &pairs, &[]);
            let mask = registration.inliers.as_deref().unwrap();
            let displaced_kept = (0..mask.len()).filter(|&i| !clean[i] && mask[i]).count();
            let good_kept = (0..mask.len()).filter(|&i| clean[i] && mask[i]).count();
            let good = clean.iter().filter(|&&c| c).count();
            assert_eq!(displaced_kept, 0, "{name} ({unit})");
            assert!(
                good_kept as f64 >= 0.995 * good as f64,
                "{name} ({unit}): kept {good_kept} of {good}"
            );
            let error = registration.target_from_source.inverse() * reference.target_from_source;
            let angle = error.rotation.angle();
            let shift = (registration.target_from_source.translation.vector
                - reference.target_from_source.translation.vector)
                .norm()
                / factor;
            assert!(angle < 5e-5, "{name} ({unit}): {angle:e} rad");
            assert!(shift < 1e-3, "{name} ({unit}): {shift:e} m");
            // The scale and the threshold it used, in the data's unit.
            let extra = registration.extra();
            let (scale, threshold) = (extra["robust_scale"], extra["threshold"]);
            assert!(
                scale > 1e-3 * factor && scale < 2e-2 * factor,
                "{name} ({unit}): scale {scale}"
            );
            assert!(
                threshold > 5.0 * scale && threshold.is_finite(),
                "{name} ({unit}): threshold {threshold}"
            );
        }
    }
}

#[test]
fn scaling_every_coordinate_by_a_thousand_keeps_the_mask_and_scales_the_translation() {
    let (metres, _) = trajectory(600, 17, Vector3::new(0.5, -0.3, 0.4));
    let millimetres = scaled(&metres, 1000.0);
    for name in ROBUST {
        let small = run(name, &metres, &[]);
        let large = run(name, &millimetres, &[]);
        assert_eq!(small.inliers, large.inliers, "{name}");
        let t_small = small.target_from_source.translation.vector * 1000.0;
        let t_large = large.target_from_source.translation.vector;
        assert!(
            (t_small - t_large).norm() <= 1e-9 * t_large.norm(),
            "{name}: {t_small} vs {t_large}"
        );
        let angle = small
            .target_from_source
            .rotation
            .angle_to(&large.target_from_source.rotation);
        assert!(angle < 1e-12, "{name}: {angle:e}");
        let ratio = large.extra()["threshold"] / small.extra()["threshold"];
        assert!((ratio - 1000.0).abs() < 1e-6, "{name}: {ratio}");
    }
}

#[test]
fn a_threshold_comparable_to_the_spread_is_warned_about() {
    let (metres, _) = trajectory(400, 18, Vector3::new(0.5, -0.3, 0.4));
    for (name, parameter, value) in [
        ("ransac", "threshold", "1"),
        ("gnc", "noise-bound", "1"),
        ("irls", "scale", "0.1"),
    ] {
        let registration = run(name, &metres, &[(parameter, value)]);
        let warned = registration.diagnostics.warnings.iter().any(
            |w| matches!(w, Warning::ThresholdNearSpread { parameter: p, .. } if p == parameter),
        );
        assert!(warned, "{name}: {:?}", registration.diagnostics.warnings);
        // The default is not warned about.
        let default = run(name, &metres, &[]);
        assert!(
            !default
                .diagnostics
                .warnings
                .iter()
                .any(|w| matches!(w, Warning::ThresholdNearSpread { .. })),
            "{name}"
        );
    }
}

/// A well-spread cell (millimetres) seen through a mirror: the target's x
/// negated, as a left-handed frame or a sign typo would give.
fn mirrored_cell(count: usize) -> Vec<PointPair> {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let truth = Isometry3::new(
        Vector3::new(300.0, -100.0, 50.0),
        Vector3::new(0.2, 0.5, -0.3),
    );
    (0..count)
        .map(|_| {
            let p = Point3::new(
                rng.random_range(-500.0..500.0),
                rng.random_range(-400.0..400.0),
                rng.random_range(-300.0..300.0),
            );
            let mut q = truth * p
                + Vector3::new(normal(&mut rng), normal(&mut rng), normal(&mut rng)) * 0.05;
            q.x = -q.x;
            PointPair::new(p, q)
        })
        .collect()
}

#[test]
fn a_mirrored_frame_is_warned_about_by_every_robust_method() {
    let pairs = mirrored_cell(40);
    for name in ROBUST {
        let params: &[(&str, &str)] = match name {
            // With a threshold given too: the warning does not depend on it.
            "ransac" => &[("threshold", "0.5")],
            _ => &[],
        };
        for params in [params, &[]] {
            let result = create(
                name,
                &params
                    .iter()
                    .map(|(k, v)| (k.to_string(), v.to_string()))
                    .collect::<Vec<_>>(),
            )
            .unwrap()
            .estimate(&Problem::new(&pairs));
            let registration = match result {
                Ok(registration) => registration,
                Err(RegistrationError::NotConverged { best, .. }) => *best,
                Err(other) => panic!("{name}: {other}"),
            };
            // Either the fit rests on a handful of pairs and says that the
            // least-squares fit of all of them is a reflection, or (when the
            // scale from the data takes every pair in) the fit itself is the
            // reflection, reported as the least-squares methods report it.
            let warning = registration
                .diagnostics
                .warnings
                .iter()
                .find(|w| matches!(w, Warning::ContradictedFit { .. } | Warning::Reflection(_)))
                .unwrap_or_else(|| {
                    panic!("{name} {params:?}: {:?}", registration.diagnostics.warnings)
                });
            match warning {
                Warning::ContradictedFit {
                    usable,
                    all_pairs_reflection: Some(_),
                    ..
                } => assert_eq!(*usable, 40),
                Warning::Reflection(report) => assert_eq!(
                    report.cause,
                    framereg_core::ReflectionCause::MirrorImage,
                    "{name}"
                ),
                other => panic!("{name}: {other:?}"),
            }
            assert!(warning.to_string().contains("mirrored"), "{warning}");
        }
    }
    // The same cell unmirrored: no such warning.
    let mut proper = pairs.clone();
    proper.iter_mut().for_each(|p| p.target.x = -p.target.x);
    for name in ROBUST {
        let registration = run(name, &proper, &[]);
        assert!(
            !registration
                .diagnostics
                .warnings
                .iter()
                .any(|w| matches!(w, Warning::ContradictedFit { .. } | Warning::Reflection(_))),
            "{name}: {:?}",
            registration.diagnostics.warnings
        );
    }
}

#[test]
fn the_degeneracy_test_is_unit_free() {
    // Once, the inlier threshold was the degeneracy tolerance: a threshold of 1
    // on a set 2 m across threw away every sample. Now a given threshold only
    // decides inliers: 1e3 "mm" on metres still scores samples (and is warned
    // about), and the same data in micrometres with the default works as in
    // metres.
    let (metres, clean) = trajectory(300, 19, Vector3::new(0.5, -0.3, 0.4));
    let registration = run("ransac", &metres, &[("threshold", "1000")]);
    assert!(registration.extra()["scored_hypotheses"] > 0.0);
    let micrometres = scaled(&metres, 1e6);
    let in_metres = run("ransac", &metres, &[]);
    let in_micrometres = run("ransac", &micrometres, &[]);
    assert_eq!(in_metres.inliers, in_micrometres.inliers);
    assert_eq!(
        in_metres.extra()["rejected_degenerate"],
        in_micrometres.extra()["rejected_degenerate"]
    );
    let mask = in_metres.inliers.unwrap();
    assert!((0..mask.len()).all(|i| mask[i] == clean[i]));
}
