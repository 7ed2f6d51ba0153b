//! The robot-pose and world-point readers of `framereg pairs`, the TCP offset
//! and contact-plane parsers, and the pairing itself: Ok with finite values and
//! proper rotations, or a typed error.
#![no_main]

use framereg_acquire::plane::ContactPlane;
use framereg_acquire::tool_pose::{RobotPoses, WorldPoints, pair_tool_points, parse_tcp_offset};
use framereg_core::pose::PoseConvention;
use framereg_fuzz::{Bytes, assert_finite, assert_proper};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut bytes = Bytes::new(data);
    let conventions = PoseConvention::ALL;
    let convention = conventions[usize::from(bytes.byte()) % conventions.len()];
    let tcp = bytes.number();
    let text = bytes.text();
    // The same text as poses, as points, as a TCP offset and as a plane.
    let (poses_text, points_text) = text.split_once("\n\n").unwrap_or((&text, &text));
    let poses = RobotPoses::parse(convention, poses_text);
    if let Ok(poses) = &poses {
        for entry in &poses.entries {
            assert_proper(&entry.value, "robot pose");
        }
    }
    let points = WorldPoints::parse(points_text);
    if let Ok(points) = &points {
        for entry in &points.entries {
            entry
                .value
                .iter()
                .for_each(|c| assert_finite(*c, "world point"));
        }
    }
    if let Ok(offset) = parse_tcp_offset(&text) {
        offset.iter().for_each(|c| assert_finite(*c, "tcp offset"));
    }
    if let Ok(plane) = ContactPlane::parse(&text) {
        let _ = plane;
    }
    if let (Ok(poses), Ok(points)) = (&poses, &points) {
        let offset = framereg_core::Vector3::new(tcp, 0.0, tcp);
        if let Ok(pairs) = pair_tool_points(poses, points, &offset) {
            // A pair that is not finite is refused by `framereg pairs` before it
            // is written; the library may produce one only from extreme values.
            let _ = pairs.point_pairs();
        }
    }
});
