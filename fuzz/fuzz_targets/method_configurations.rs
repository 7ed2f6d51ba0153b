//! Method configurations: any name and parameters build an estimator or an
//! averager, or give a typed error (unknown method, invalid parameter).
#![no_main]

use framereg_estimators::registry;
use framereg_fusion::average;
use framereg_fuzz::Bytes;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = Bytes::new(data).text();
    // name;key=value;key=value...
    let mut parts = text.split(';');
    let name = parts.next().unwrap_or_default();
    let params: Vec<(String, String)> = parts
        .map(|part| {
            let (key, value) = part.split_once('=').unwrap_or((part, ""));
            (key.to_string(), value.to_string())
        })
        .collect();
    if let Ok(estimator) = registry::create(name, &params) {
        assert!(!estimator.name().is_empty());
    }
    for method in registry::methods() {
        let _ = registry::create(&method.name, &params);
    }
    if let Ok(averager) = average::create(name, &params) {
        assert!(!averager.name().is_empty());
    }
    for method in average::methods() {
        let _ = average::create(&method.name, &params);
    }
});
