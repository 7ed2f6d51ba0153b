//! Issue 16: the pre-fit distance-consistency check compares a disagreement
//! with what the noise explains. Clean sets with heavy-tailed, drift-like
//! errors (whose worst distance disagrees by well over 1 % of the spread) get
//! no "mis-measured" warning; a single gross blunder is still named, in both
//! the all-pairs and the anchor scheme.

use framereg_core::consistency::{ALL_PAIRS_LIMIT, NOISE_FACTOR};
use framereg_core::{
    Diagnostics, Isometry3, PairMoments, Point3, PointPair, Problem, ScaleModel, Vector3, Warning,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u: f64 = rng.random_range(f64::EPSILON..1.0);
    let v: f64 = rng.random_range(0.0..1.0);
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

/// A trajectory about 2 m across (metres) with drift-like errors: a smoothed
/// random-walk bias and noise whose level changes along the run tenfold.
fn trajectory(count: usize, seed: u64) -> Vec<PointPair> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let world_from_camera =
        Isometry3::new(Vector3::new(1.1, -0.7, 1.5), Vector3::new(-1.9, 0.4, -1.2));
    let (mut bias, mut velocity) = (Vector3::zeros(), Vector3::zeros());
    (0..count)
        .map(|i| {
            let t = i as f64 / count as f64 * std::f64::consts::TAU;
            let source = Point3::new(
                1.2 * t.cos() + 0.3 * (3.0 * t).sin(),
                0.9 * t.sin() + 0.2 * (5.0 * t).cos(),
                0.25 * (2.0 * t).sin(),
            );
            let step = Vector3::new(normal(&mut rng), normal(&mut rng), normal(&mut rng));
            velocity = 0.95 * velocity + step * 5e-5;
            bias = 0.99 * bias + velocity;
            let level = 3e-3 * (1.2 * (1.7 * t).sin() * (0.6 * t).cos()).exp();
            let noise = Vector3::new(normal(&mut rng), normal(&mut rng), normal(&mut rng)) * level;
            PointPair::new(source, world_from_camera * source + bias + noise)
        })
        .collect()
}

fn prefit(pairs: &[PointPair]) -> Diagnostics {
    let moments = PairMoments::accumulate(pairs, None);
    Diagnostics::prefit(&Problem::new(pairs), &moments, ScaleModel::Rigid).unwrap()
}

fn inconsistency(diagnostics: &Diagnostics) -> Option<&Warning> {
    diagnostics
        .warnings
        .iter()
        .find(|w| matches!(w, Warning::RigidInconsistency(_)))
}

#[test]
fn clean_heavy_tailed_sets_get_no_mismeasured_warning() {
    for (count, seed) in [
        (ALL_PAIRS_LIMIT / 2, 1),
        (ALL_PAIRS_LIMIT, 2),
        (800, 3),
        (3000, 4),
    ] {
        let diagnostics = prefit(&trajectory(count, seed));
        let consistency = diagnostics.consistency;
        let worst = consistency.worst.unwrap();
        // Over 1 % of the spread: the old check warned here.
        assert!(worst.relative > 0.01, "{count}: {worst:?}");
        let noise = consistency.noise_difference.unwrap();
        assert!(
            worst.difference < NOISE_FACTOR * noise,
            "{count}: {} vs noise {noise}",
            worst.difference
        );
        assert!(!consistency.beyond_noise());
        assert!(
            inconsistency(&diagnostics).is_none(),
            "{count}: {:?}",
            diagnostics.warnings
        );
    }
}

#[test]
fn a_single_gross_blunder_is_still_named() {
    for (count, seed, culprit) in [(40, 5, 17), (800, 6, 123), (800, 7, 0)] {
        let mut pairs = trajectory(count, seed);
        pairs[culprit].target += Vector3::new(0.0, 0.25, -0.2);
        let diagnostics = prefit(&pairs);
        assert!(diagnostics.consistency.beyond_noise(), "{count}");
        let Some(Warning::RigidInconsistency(worst)) = inconsistency(&diagnostics) else {
            panic!("{count}: {:?}", diagnostics.warnings)
        };
        assert_eq!(worst.likely_culprit, Some(culprit), "{count}: {worst:?}");
    }
}

/// A tenth of the pairs displaced, the first pair (an anchor of the O(n)
/// scheme) among them: the noise estimate is not taken in by them, and the
/// disagreement is still reported.
#[test]
fn a_tenth_of_the_pairs_displaced_is_still_reported() {
    let mut pairs = trajectory(2000, 8);
    for pair in pairs.iter_mut().step_by(10) {
        pair.target += Vector3::new(0.5, -0.3, 0.4);
    }
    let diagnostics = prefit(&pairs);
    let consistency = diagnostics.consistency;
    let noise = consistency.noise_difference.unwrap();
    assert!(noise < 0.05, "{noise}");
    assert!(consistency.beyond_noise());
    assert!(
        inconsistency(&diagnostics).is_some(),
        "{:?}",
        diagnostics.warnings
    );
}
