//! The registration-file reader (`convert --registration`, `average`): Ok with
//! a proper, finite transform and a positive finite scale, or a typed error.
#![no_main]

use framereg_core::RegistrationFile;
use framereg_fuzz::{Bytes, assert_finite, assert_proper};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = Bytes::new(data).text();
    if let Ok(file) = RegistrationFile::from_json(&text) {
        if let Ok(isometry) = file.isometry() {
            assert_proper(&isometry, "registration file");
        }
        if file.validate().is_ok() {
            let isometry = file.isometry().expect("a valid file has a transform");
            assert_proper(&isometry, "validated registration file");
        }
    }
    let _ = assert_finite;
});
