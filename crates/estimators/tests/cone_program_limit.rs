//! Issue 17: the cone-program methods state a size limit and refuse more pairs
//! at once with a typed error (they took minutes and gigabytes on 10⁶ pairs).
#![cfg(feature = "convex")]

use std::time::Instant;

use framereg_core::{Isometry3, Point3, PointPair, Problem, RegistrationError, Vector3};
use framereg_estimators::registry;
use framereg_estimators::robust::socp::MAX_PAIRS;

fn pairs(n: usize) -> Vec<PointPair> {
    let truth = Isometry3::new(Vector3::new(10.0, -5.0, 2.0), Vector3::new(0.1, 0.2, 0.3));
    (0..n)
        .map(|i| {
            let f = i as f64;
            let p = Point3::new(
                (0.37 * f).sin() * 500.0,
                (0.91 * f).cos() * 400.0,
                (1.73 * f).sin() * 200.0,
            );
            PointPair::new(p, truth * p)
        })
        .collect()
}

#[test]
fn one_pair_over_the_limit_is_refused_at_once() {
    let pairs = pairs(MAX_PAIRS + 1);
    for name in ["l1", "minimax"] {
        let estimator = registry::create(name, &[]).unwrap();
        let started = Instant::now();
        let error = estimator.estimate(&Problem::new(&pairs)).unwrap_err();
        assert!(
            started.elapsed().as_secs() < 5,
            "{name}: {:?}",
            started.elapsed()
        );
        match &error {
            RegistrationError::TooManyPairs {
                method, limit, got, ..
            } => {
                assert_eq!(
                    (method.as_str(), *limit, *got),
                    (name, MAX_PAIRS, MAX_PAIRS + 1)
                );
            }
            other => panic!("{name}: expected TooManyPairs, got {other}"),
        }
        let message = error.to_string();
        assert!(message.contains("at most 50000 point pairs"), "{message}");
    }
    let l1 = registry::create("l1", &[]).unwrap();
    let message = l1.estimate(&Problem::new(&pairs)).unwrap_err().to_string();
    assert!(message.contains("irls with kernel=l1"), "{message}");
}

#[test]
fn the_error_survives_a_json_round_trip() {
    let error = RegistrationError::TooManyPairs {
        method: "l1".into(),
        limit: MAX_PAIRS,
        got: 7,
        alternative: "irls".into(),
    };
    let json = serde_json::to_string(&error).unwrap();
    assert!(json.contains(r#""error":"too-many-pairs""#), "{json}");
    let back: RegistrationError = serde_json::from_str(&json).unwrap();
    assert_eq!(back.to_string(), error.to_string());
}
