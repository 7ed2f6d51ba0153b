//! The TUM and KITTI trajectory readers of `framereg associate`: Ok with
//! finite timestamps and proper poses, or a typed error.
#![no_main]

use framereg_acquire::trajectory::{Trajectory, TrajectoryFormat};
use framereg_fuzz::{Bytes, assert_finite, assert_proper};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut bytes = Bytes::new(data);
    let format = if bytes.byte() % 2 == 0 {
        TrajectoryFormat::Tum
    } else {
        TrajectoryFormat::Kitti
    };
    let text = bytes.text();
    if let Ok(trajectory) = Trajectory::parse(format, &text) {
        for pose in trajectory.poses() {
            assert_proper(pose, "trajectory pose");
        }
        for t in trajectory.timestamps().unwrap_or(&[]) {
            assert_finite(*t, "timestamp");
        }
    }
});
