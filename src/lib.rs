//! # framereg
//!
//! Registers the coordinate frames of robots, sensors and work-cells to each
//! other: from three or more points measured in two frames it estimates the rigid
//! transform between them and says how wrong that transform is likely to be. It
//! implements the NIST 3-point framework (Marvel & Van Wyk, "Simplified Framework
//! for Robot Coordinate Registration for Manufacturing Applications") and goes
//! past it with least-squares estimators over any number of points.
//!
//! This crate is the facade: it re-exports the workspace crates by topic, holds
//! and ships the `framereg` command-line tool.
//!
//! | module | what |
//! |---|---|
//! | [`estimate`] | point pairs, problems, the `Estimator` trait, registrations, errors, the estimators and their registry |
//! | [`pose`] | poses in the robot vendors' conventions (`xyzrpy`, `ur`, `kuka`, `fanuc`, `abb`, `matrix`) |
//! | [`stats`] | summaries, correlation, the two-sample Kolmogorov–Smirnov test (`framereg-bench`) |
//! | [`metrics`] | rotation and translation errors between transforms, residuals |
//! | [`bench`](mod@bench) | the evaluation harness behind `framereg evaluate` and `framereg demo` (the paper's test method over any methods), and the statistics (`framereg-bench`) |
//! | [`sim`] | the digital twin of the paper's work cell and its scenarios (`framereg-sim`) |
//! | [`acquire`] | point pairs from force/torque contacts, repeated readings, pose streams, pendant transcriptions (`framereg-acquire`) |
//! | [`uncertainty`] | how wrong a registration is and where: FLE, predicted TRE and its 95 % radius, the 6×6 covariance, Monte Carlo, leave-one-out blunder tests, point placement (`framereg-uncertainty`) |
//! | [`fuse`] | SE(3) averaging of registrations, local registrations, error-field models (`framereg-fusion`) |
//! | [`core`], [`estimators`] | the underlying crates, whole |
//!
//! ## Conventions
//! Transforms are named `b_from_a`: a registration `target_from_source` maps
//! source points into the target frame, `target ≈ target_from_source * source`.
//! The paper's robot frame R is the source and the world frame N the target, so
//! `world_from_robot` is `H(N←R)`. Lengths are in the caller's unit (millimetres
//! in the paper, the data sets and the reports); angles are radians in the API and
//! degrees in files and reports. See [`framereg_core`]'s crate docs for the rest.
//!
//! ## Example
//! ```
//! use framereg::estimate::{registry, PointPair, Problem};
//! use framereg::core::{Isometry3, Vector3};
//!
//! let world_from_robot = Isometry3::new(Vector3::new(600.0, 150.0, 0.0), Vector3::z() * 0.5);
//! let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [150.0, 0.0, 0.0], [0.0, 150.0, 0.0], [0.0, 0.0, 90.0]]
//!     .iter()
//!     .map(|&p| {
//!         let point_in_robot = p.into();
//!         PointPair::new(point_in_robot, world_from_robot * point_in_robot)
//!     })
//!     .collect();
//! let kabsch = registry::create("kabsch", &[])?;
//! let registration = kabsch.estimate(&Problem::new(&pairs))?;
//! assert!(registration.rms() < 1e-9);
//! # Ok::<(), framereg::estimate::RegistrationError>(())
//! ```
//!
//! ## The command-line tool
//! `framereg register PAIRS.csv` estimates a registration from a CSV file with the
//! header `src_x,src_y,src_z,dst_x,dst_y,dst_z[,weight]`; `framereg convert` maps
//! poses with it (or with a local-registration model); `associate`, `cop` and
//! `pairs` make pair files from pose streams, force/torque logs and pendant
//! transcriptions; `average` and `local` combine registrations; `methods`,
//! `userframe`, `ks` and `demo` do what their names say. Every subcommand has
//! `--help` with examples.

pub use framereg_acquire as acquire;
pub use framereg_bench as bench;
pub use framereg_core as core;
pub use framereg_estimators as estimators;
pub use framereg_fusion as fuse;
pub use framereg_sim as sim;
pub use framereg_uncertainty as uncertainty;

/// Estimating a registration: the data, the trait, the result, the errors and
/// the estimators.
pub mod estimate {
    pub use framereg_core::{
        Degeneracy, Diagnostics, Estimator, Field, Frame, Mapping, PointPair, Problem,
        Registration, RegistrationError, ScaleModel, Warning,
    };
    pub use framereg_estimators::{
        Horn, Kabsch, ThreePoint, TripleChoice, Umeyama, registry, three_point_transform, userframe,
    };
}

/// Poses in the robot vendors' conventions (re-exported from
/// [`framereg_core::pose`]).
pub mod pose {
    pub use framereg_core::pose::*;
}

/// Statistics: summaries, correlation, the two-sample Kolmogorov–Smirnov test
/// (re-exported from [`framereg_bench::stats`]).
pub mod stats {
    pub use framereg_bench::stats::*;
}

/// Error metrics between transforms (re-exported from [`framereg_core::metrics`]).
pub mod metrics {
    pub use framereg_core::metrics::*;
}

/// The README's Rust examples, compiled and run as doc tests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
