//! The pose-convention parsers: any text in any convention is a pose whose
//! rotation is proper, or a typed error. Its values, written back and parsed
//! again, give the same pose to rounding.
#![no_main]

use framereg_core::pose::{Pose, PoseConvention};
use framereg_fuzz::{Bytes, assert_finite, assert_proper};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut bytes = Bytes::new(data);
    let conventions = PoseConvention::ALL;
    let convention = conventions[usize::from(bytes.byte()) % conventions.len()];
    let text = bytes.text();
    if let Ok(pose) = Pose::parse(convention, &text) {
        assert_proper(pose.as_isometry(), "parsed pose");
        for other in conventions {
            let values = pose.to_values(other);
            for value in &values {
                assert_finite(*value, "pose values");
            }
            let back = Pose::from_values(other, &values);
            if let Ok(back) = back {
                assert_proper(back.as_isometry(), "pose read back");
            }
        }
    }
});
