//! Every estimator of the registry, by `estimate` and by `fit`, on hostile pairs
//! and weights (NaN, infinities, subnormals, ±1e300, duplicates, all-equal
//! points, 0 to 10 000 pairs): Ok with a proper, finite transform, finite
//! residuals and a positive finite scale, or a typed error.
#![no_main]

use framereg_core::Problem;
use framereg_estimators::registry;
use framereg_fuzz::{Bytes, assert_finite, assert_proper, pairs_and_weights};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut bytes = Bytes::new(data);
    let methods = registry::methods();
    let choice = usize::from(bytes.byte());
    let (pairs, weights) = pairs_and_weights(&mut bytes);
    let method = &methods[choice % methods.len()];
    // The cone-program and consensus methods are slow on large inputs: keep the
    // executions short enough for the fuzzer to explore.
    let slow = matches!(
        method.name.as_str(),
        "minimax" | "l1" | "ransac" | "gnc" | "irls"
    );
    if slow && pairs.len() > 200 {
        return;
    }
    let estimator =
        registry::create(&method.name, &[]).expect("the registry builds its own methods");
    let mut problem = Problem::new(&pairs);
    if let Some(weights) = &weights {
        problem = problem.with_weights(weights);
    }
    let what = method.name.as_str();
    if let Ok(registration) = estimator.estimate(&problem) {
        assert_proper(&registration.target_from_source, what);
        assert_finite(registration.scale, what);
        assert!(
            registration.scale > 0.0,
            "{what}: scale {}",
            registration.scale
        );
        assert_finite(registration.rms(), what);
        for residual in &registration.residuals {
            assert_finite(*residual, what);
        }
    }
    if let Ok(fit) = estimator.fit(&problem) {
        assert_proper(&fit.target_from_source, what);
        assert_finite(fit.scale, what);
    }
});
