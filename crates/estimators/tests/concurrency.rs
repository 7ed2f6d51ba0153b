//! Issue 17, concurrency: one `Arc<dyn Estimator>` of every registry method
//! used from 16 threads at once gives the bits one thread gives, and the
//! rayon-parallel passes give the same bits with 1, 2 and 8 threads.
//!
//! Results are compared through their `Debug` text, which prints every `f64` in
//! its shortest round-trip form (so equal text is equal bits, `-0.0` included)
//! and covers errors as well as registrations.

use std::sync::{Arc, Barrier};

use framereg_core::{Estimator, Isometry3, Point3, PointPair, Problem, Vector3};
use framereg_estimators::registry;

/// `n` noisy pairs under a fixed transform, a few of them gross outliers, from a
/// fixed sequence (no random generator: the same on every platform).
fn pairs(n: usize) -> Vec<PointPair> {
    let world_from_robot = Isometry3::new(
        Vector3::new(600.0, -450.0, 20.0),
        Vector3::new(0.1, -0.2, 0.8),
    );
    (0..n)
        .map(|i| {
            let f = i as f64;
            let p = Point3::new(
                700.0 + 500.0 * (0.37 * f).sin(),
                400.0 * (0.91 * f).cos(),
                300.0 + 200.0 * (1.73 * f).sin(),
            );
            let noise = Vector3::new((2.1 * f).sin(), (3.7 * f).cos(), (5.3 * f).sin()) * 0.05;
            let blunder = if i % 23 == 7 {
                Vector3::new(0.0, 0.0, 40.0)
            } else {
                Vector3::zeros()
            };
            PointPair::new(p, world_from_robot * p + noise + blunder)
        })
        .collect()
}

fn weights(n: usize) -> Vec<f64> {
    (0..n).map(|i| 0.5 + (i % 5) as f64 * 0.25).collect()
}

fn every_estimator(extra: &[(String, String)]) -> Vec<Arc<dyn Estimator>> {
    registry::methods()
        .into_iter()
        .map(|info| {
            let params: Vec<(String, String)> = extra
                .iter()
                .filter(|(key, _)| info.params.iter().any(|p| &p.name == key))
                .cloned()
                .collect();
            Arc::from(registry::create(&info.name, &params).unwrap())
        })
        .collect()
}

fn run(estimator: &dyn Estimator, pairs: &[PointPair], weights: Option<&[f64]>) -> String {
    let problem = match weights {
        Some(w) => Problem::new(pairs).with_weights(w),
        None => Problem::new(pairs),
    };
    format!("{:?}", estimator.estimate(&problem))
}

#[test]
fn one_shared_estimator_gives_the_same_bits_on_sixteen_threads() {
    let pairs = pairs(60);
    let weights = weights(pairs.len());
    for estimator in every_estimator(&[]) {
        for w in [None, Some(weights.as_slice())] {
            let single = run(estimator.as_ref(), &pairs, w);
            assert!(
                single.starts_with("Ok("),
                "{}: {single:.300}",
                estimator.name()
            );
            let start = Barrier::new(16);
            let results: Vec<String> = std::thread::scope(|scope| {
                let handles: Vec<_> = (0..16)
                    .map(|_| {
                        let (estimator, pairs, start) = (Arc::clone(&estimator), &pairs, &start);
                        scope.spawn(move || {
                            start.wait();
                            run(estimator.as_ref(), pairs, w)
                        })
                    })
                    .collect();
                handles.into_iter().map(|h| h.join().unwrap()).collect()
            });
            for (thread, result) in results.iter().enumerate() {
                assert_eq!(
                    result,
                    &single,
                    "{} (weighted: {}) differs on thread {thread}",
                    estimator.name(),
                    w.is_some()
                );
            }
        }
    }
}

fn in_pool<T: Send>(threads: usize, work: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(work)
}

#[test]
fn every_estimator_gives_the_same_bits_with_one_two_and_eight_rayon_threads() {
    // Enough pairs that the moment passes split into blocks and RANSAC's
    // hypotheses spread over the pool; `parallelism=parallel` forces the split
    // where a method has the option.
    let pairs = pairs(2_500);
    let forced = [("parallelism".to_string(), "parallel".to_string())];
    for estimator in every_estimator(&forced) {
        if matches!(estimator.name(), "l1" | "minimax") {
            // Sequential cone programs (no rayon inside); 2 500 pairs would only
            // slow the test down. Covered with 16 OS threads above.
            continue;
        }
        let one = in_pool(1, || run(estimator.as_ref(), &pairs, None));
        assert!(one.starts_with("Ok("), "{}: {one:.300}", estimator.name());
        for threads in [2, 8] {
            let many = in_pool(threads, || run(estimator.as_ref(), &pairs, None));
            assert_eq!(
                many,
                one,
                "{} with {threads} rayon threads",
                estimator.name()
            );
        }
    }
}
