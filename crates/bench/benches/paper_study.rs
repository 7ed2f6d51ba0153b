//! The whole `paper` study, as `framereg demo` runs it, beside what it cannot
//! avoid: drawing the paper's cell and scenario.
//!
//! - `paper_study/generate`: `PaperCell::build` and its scenario (the baseline);
//! - `paper_study/paper-cases`: the study of the paper's four cases (build,
//!   register, command the robots to every site through every registration,
//!   statistics, error maps);
//! - `paper_study/demo`: the study `framereg demo` runs (the paper's cases and
//!   the project's six more methods);
//! - `paper_study/report`: writing the demo's report folder (Markdown, JSON,
//!   CSV, SVG).
//!
//! Target: `framereg demo` in under 10 s in release, report included.
//!
//! Run: `cargo bench -p framereg-bench --bench paper_study` (about a minute).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use framereg_bench::evaluation::{StudyConfig, report, run_builtin};
use framereg_sim::paper::{DEFAULT_SEED, PaperCell};

fn paper_study(c: &mut Criterion) {
    let mut group = c.benchmark_group("paper_study");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(8));
    group.bench_function("generate", |b| {
        b.iter(|| PaperCell::build(black_box(DEFAULT_SEED)).and_then(|cell| cell.scenario()))
    });
    let paper = StudyConfig::paper();
    group.bench_function("paper-cases", |b| {
        b.iter(|| run_builtin("paper", black_box(DEFAULT_SEED), &paper))
    });
    let demo = StudyConfig::demo();
    group.bench_function("demo", |b| {
        b.iter(|| run_builtin("paper", black_box(DEFAULT_SEED), &demo))
    });
    let results = run_builtin("paper", DEFAULT_SEED, &demo).expect("the paper study runs");
    let folder = std::env::temp_dir().join(format!("framereg-bench-report-{}", std::process::id()));
    group.bench_function("report", |b| {
        b.iter(|| report::write(black_box(&results), &folder))
    });
    let _ = std::fs::remove_dir_all(&folder);
    group.finish();
}

criterion_group!(benches, paper_study);
criterion_main!(benches);
