//! Benchmarks of framereg-sim, each group with its baseline:
//!
//! - `paper/generate`: building the `paper` cell and drawing its scenario
//!   (target: well under a second);
//! - `forward_kinematics/*`: one arm's forward kinematics through
//!   `SerialArm::forward` against a hand-written product of the same 4×4 DH
//!   matrices (target: within 3× of it).
//!
//! Run: `cargo bench -p framereg-sim --bench sim` (under a minute).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use framereg_core::Matrix4;
use framereg_sim::arm::SerialArm;
use framereg_sim::paper::{DEFAULT_SEED, PaperCell};
use framereg_sim::robots::{home, iiwa14, ur10e};

/// `A_i = Rz(θ) Tz(d) Tx(a) Rx(α)` written out as a 4×4 matrix.
fn dh_matrix(theta: f64, d: f64, a: f64, alpha: f64) -> Matrix4 {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    Matrix4::new(
        ct,
        -st * ca,
        st * sa,
        a * ct, //
        st,
        ct * ca,
        -ct * sa,
        a * st, //
        0.0,
        sa,
        ca,
        d, //
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// The baseline: the product of the arm's DH matrices and the tool's.
fn hand_written_forward(arm: &SerialArm, tool: &Matrix4, q: &[f64]) -> Matrix4 {
    let mut pose = Matrix4::identity();
    for (joint, &angle) in arm.joints.iter().zip(q) {
        pose *= dh_matrix(angle + joint.theta_offset, joint.d, joint.a, joint.alpha);
    }
    pose * tool
}

fn forward_kinematics(c: &mut Criterion) {
    let mut group = c.benchmark_group("forward_kinematics");
    group.measurement_time(Duration::from_secs(2));
    for arm in [ur10e(), iiwa14()] {
        let q = home(&arm);
        let tool = arm.flange_from_tool.to_homogeneous();
        // The two agree (checked once, outside the timing).
        let difference =
            arm.forward(&q).unwrap().to_homogeneous() - hand_written_forward(&arm, &tool, &q);
        assert!(difference.norm() < 1e-9);
        let name = if arm.dof() == 6 { "ur10e" } else { "iiwa14" };
        group.bench_function(format!("{name}/serial_arm"), |b| {
            b.iter(|| black_box(&arm).forward(black_box(&q)).unwrap())
        });
        group.bench_function(format!("{name}/hand_written_4x4"), |b| {
            b.iter(|| hand_written_forward(black_box(&arm), black_box(&tool), black_box(&q)))
        });
    }
    group.finish();
}

fn paper(c: &mut Criterion) {
    let mut group = c.benchmark_group("paper");
    group.sample_size(10);
    group.bench_function("generate", |b| {
        b.iter(|| {
            PaperCell::build(black_box(DEFAULT_SEED))
                .unwrap()
                .scenario()
                .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, forward_kinematics, paper);
criterion_main!(benches);
