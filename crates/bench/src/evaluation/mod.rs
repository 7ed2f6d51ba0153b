//! The evaluation harness: the paper's test method run over any set of
//! registration methods on a scenario of the digital twin, with its tables,
//! statistics and figures.
//!
//! Marvel & Van Wyk evaluate a registration by what it does: for each robot
//! and each registration case, register, command the robot to 32 evaluation
//! sites through the registration, measure where the tool went with a motion
//! capture system, and take the translation error (L2) and the rotation error
//! (geodesic angle) per site (`../shared/PAPER.md`, "The experiment"). A
//! [`Study`] does the same for any methods — every estimator of the registry,
//! every averager, local registrations, error-field models, seat re-centring —
//! configured by name in a [`StudyConfig`] (TOML or JSON), on a built-in
//! scenario of `framereg-sim` or one read from files.
//!
//! | step | where |
//! |---|---|
//! | which methods, by name and parameters | [`config`] |
//! | each method as a trait object that registers a robot's cases | [`method`] |
//! | the error at a site, commanded on the simulated cell or from the records | [`measure`] |
//! | per case: mean, sample std (n − 1), max; Pearson and Spearman correlation of the error with distance | [`results`] |
//! | two-sample Kolmogorov–Smirnov tests between every pair of a robot's results, α = 0.05 | [`study`] |
//! | the paper's Table I, to print beside the reproduction | [`paper_table`] |
//! | the report folder: `index.md`, JSON, per-site CSV, SVG figures | [`report`] |
//!
//! ```
//! use framereg_bench::evaluation::{Study, StudyConfig};
//!
//! let study = Study::builtin("paper", framereg_sim::paper::DEFAULT_SEED, &StudyConfig::paper())?;
//! let results = study.run(&|_, _| {});
//! let r2_long = results.find("R2", "long-hand", "three-point").unwrap();
//! assert_eq!(r2_long.n_sites, 32);
//! assert!(r2_long.translation.mean > 0.0 && r2_long.translation.std > 0.0);
//! // Every pair of R2's four cases is tested.
//! assert_eq!(results.ks.iter().filter(|k| k.robot == "R2").count(), 6);
//! # Ok::<(), framereg_bench::evaluation::EvaluationError>(())
//! ```
//!
//! Everything is seeded: the same scenario, seed and configuration give the
//! same numbers, on any number of threads (each robot, case and method draws
//! from its own random stream).
//!
//! Statistics: the standard deviations are sample ones (n − 1), as the paper's
//! Table I; the KS p-values are SciPy's `ks_2samp` (exact for 32 sites); the
//! correlations are SciPy's `pearsonr` and `spearmanr` coefficients.

pub mod config;
pub mod error;
pub mod measure;
pub mod method;
pub mod paper_table;
pub mod report;
pub mod results;
pub mod study;

pub use config::{MethodKind, MethodSpec, ParamValue, StudyConfig};
pub use error::EvaluationError;
pub use measure::{Measurement, SeatCheck, SiteError};
pub use method::{Outcome, RobotInputs, StudyMethod, build_method};
pub use results::{
    CaseResult, Correlation, ErrorMap, ErrorStats, Failure, KsComparison, StudyResults,
};
pub use study::{ALPHA, Study, run_builtin};
