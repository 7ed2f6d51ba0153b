//! The force/torque log reader and the contact-point estimator of
//! `framereg cop`: Ok with finite samples, or a typed error; never a panic.
#![no_main]

use framereg_acquire::contact::CopEstimator;
use framereg_acquire::cop::CopSolver;
use framereg_acquire::noise::SensorNoise;
use framereg_acquire::plane::ContactPlane;
use framereg_acquire::wrench::parse_wrench_csv;
use framereg_fuzz::{Bytes, assert_finite};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut bytes = Bytes::new(data);
    let offset = bytes.finite_mostly();
    let text = bytes.text();
    let Ok(samples) = parse_wrench_csv(&text) else {
        return;
    };
    for sample in &samples {
        assert_finite(sample.time, "time");
        sample
            .wrench
            .force
            .iter()
            .chain(sample.wrench.moment.iter())
            .for_each(|c| assert_finite(*c, "wrench"));
    }
    let Ok(plane) = ContactPlane::new(framereg_core::Vector3::z(), offset) else {
        return;
    };
    let Ok(noise) = SensorNoise::new(0.1, 0.01) else {
        return;
    };
    let estimator = CopEstimator::new(CopSolver::new(plane), noise);
    let _ = estimator.estimate_all(&samples);
});
