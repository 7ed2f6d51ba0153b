//! # framereg-bench
//!
//! Everything that compares registration methods (DESIGN.md §1): given two or
//! more methods, how do their errors differ, on which data, and how much faster
//! is one than the other? `framereg-core` holds the vocabulary and
//! `framereg-estimators` the methods; this crate holds the yardsticks, so that
//! the benches, the tests and the examples measure with the same ones.
//!
//! | module | what | used by |
//! |---|---|---|
//! | [`evaluation`] | the evaluation harness: the paper's test method (register, command each robot to each site through the registration, measure) over any set of methods configured by name, its statistics, and its report folder | `framereg evaluate`, `framereg demo`, `benches/paper_study.rs` |
//! | [`ratio_timer`] | [`RatioTimer`](ratio_timer::RatioTimer): two pieces of code timed in interleaved rounds, so that a ratio comes from one run on one machine | `benches/robust.rs` |
//! | [`scenario`] | seeded synthetic problems: a noisy cube, a cube with a fraction of gross outliers (shuffled or leading), a work cell whose robot errs with reach, registrations scattered about one transform | `benches/`, the robust-estimator tests, `examples/robust_outliers.rs` |
//! | [`stats`] | summaries (both standard deviations), percentiles, Pearson and Spearman correlation, the two-sample Kolmogorov–Smirnov test and its exact and asymptotic null distributions, each agreeing with the SciPy / NumPy function its docs name | `framereg ks`, the facade's `framereg::stats` |
//!
//! ## Comparing two methods
//!
//! Two methods' translation errors at the same sites: are they from the same
//! distribution? The KS test answers with SciPy's statistic and p-value.
//!
//! ```
//! use framereg_bench::stats::{Alternative, KsMode, Summary, ks_2samp};
//!
//! let three_point = [8.1, 9.7, 4.2, 12.5, 7.7, 15.0, 6.3, 9.9];
//! let least_squares = [2.9, 3.1, 2.2, 4.0, 2.6, 3.3, 1.9, 2.8];
//! let summary = Summary::of(&least_squares)?;
//! assert!(summary.max < Summary::of(&three_point)?.median);
//! let ks = ks_2samp(&three_point, &least_squares, Alternative::TwoSided, KsMode::Auto)?;
//! assert!(ks.pvalue < 0.05);
//! # Ok::<(), framereg_bench::stats::StatsError>(())
//! ```
//!
//! ## Errors
//! A statistic that cannot be computed (an empty or non-finite sample, a
//! constant one for a correlation) is a typed [`stats::StatsError`] naming the
//! sample and the index, never a NaN.
//!
//! ## Crate features
//! - `scenario` (default): the seeded scenario generators. It pulls in `rand`
//!   and `framereg-core`'s `testkit`.
//! - `evaluation` (default): the evaluation harness. It pulls in the
//!   estimators, the fusion methods, the digital twin (`framereg-sim`), rayon,
//!   TOML and plotters (SVG only, no system fonts).
//!
//! Turn both off (`default-features = false`) for the statistics alone.

#[cfg(feature = "evaluation")]
pub mod evaluation;
pub mod ratio_timer;
#[cfg(feature = "scenario")]
pub mod scenario;
pub mod stats;
