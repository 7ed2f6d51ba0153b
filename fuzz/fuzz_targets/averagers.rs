//! Every averager on hostile registrations and weights (quaternions of any
//! norm, NaN, infinities, subnormals, ±1e300 translations and scales, 0 to
//! 10 000 inputs): Ok with a proper, finite transform and a positive finite
//! scale, or a typed error.
#![no_main]

use framereg_core::{Isometry3, Vector3};
use framereg_fusion::average::{self, Sample};
use framereg_fuzz::{Bytes, assert_finite, assert_proper};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut bytes = Bytes::new(data);
    let methods = average::methods();
    let method = &methods[usize::from(bytes.byte()) % methods.len()];
    let length = usize::from(bytes.u16()) % 10_001;
    let length = if bytes.byte() % 4 == 0 {
        length
    } else {
        length % 12
    };
    let numbers: Vec<f64> = (0..32).map(|_| bytes.number()).collect();
    let cycle = |i: usize| numbers[i % numbers.len()];
    let normalise = bytes.byte() % 2 == 0;
    let samples: Vec<Sample> = (0..length)
        .map(|i| {
            let k = 9 * i;
            let raw = nalgebra::Quaternion::new(cycle(k), cycle(k + 1), cycle(k + 2), cycle(k + 3));
            let rotation = if normalise {
                framereg_core::UnitQuaternion::new_normalize(raw)
            } else {
                framereg_core::UnitQuaternion::new_unchecked(raw)
            };
            let translation = Vector3::new(cycle(k + 4), cycle(k + 5), cycle(k + 6));
            let mut sample = Sample::new(Isometry3::from_parts(translation.into(), rotation));
            if cycle(k + 7) > 0.0 {
                sample = sample.with_scale(cycle(k + 8));
            }
            sample
        })
        .collect();
    let weights: Option<Vec<f64>> = match bytes.byte() % 3 {
        0 => None,
        1 => Some(vec![cycle(30).abs(); length]),
        _ => Some((0..length).map(|i| cycle(i + 3)).collect()),
    };
    let params: Vec<(String, String)> = if method.name == "workspace" {
        vec![
            (
                "center".into(),
                format!("{},{},{}", cycle(1), cycle(2), cycle(3)),
            ),
            (
                "size".into(),
                format!("{},{},{}", cycle(4).abs(), cycle(5).abs(), cycle(6).abs()),
            ),
        ]
    } else {
        Vec::new()
    };
    let Ok(averager) = average::create(&method.name, &params) else {
        return;
    };
    let what = method.name.as_str();
    if let Ok(mean) = averager.average(&samples, weights.as_deref()) {
        assert_proper(&mean.target_from_source, what);
        assert_finite(mean.scale, what);
        assert!(mean.scale > 0.0, "{what}: scale {}", mean.scale);
    }
});
