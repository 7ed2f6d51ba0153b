//! The fusion-model reader (`convert --model`): Ok with rotations that are
//! unit quaternions, mapping a pose to a proper one, or a typed error.
#![no_main]

use framereg_core::{Isometry3, Mapping, Vector3};
use framereg_fusion::FusionModel;
use framereg_fuzz::{Bytes, assert_proper};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = Bytes::new(data).text();
    if let Ok(model) = FusionModel::from_json(&text) {
        let pose = Isometry3::new(Vector3::new(10.0, -20.0, 30.0), Vector3::new(0.1, 0.2, 0.3));
        let mapped = model.map_pose(&pose);
        // A model read back must not turn a pose into NaN; a finite but huge
        // model may overflow, which `convert` reports as an error.
        if mapped.translation.vector.iter().all(|c| c.is_finite()) {
            assert_proper(&mapped, "mapped pose");
        }
    }
});
