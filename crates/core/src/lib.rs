//! # framereg-core
//!
//! The vocabulary of framereg: point pairs, the [`Estimator`] trait and its rich
//! [`Registration`] result, the one [`RegistrationError`], the checks every
//! estimator runs before fitting ([`Diagnostics`]), poses in the robot vendors'
//! conventions ([`pose`]) and error metrics ([`metrics`]). The methods
//! themselves live in `framereg-estimators`; whatever compares methods (the
//! statistics such as the two-sample KS test, seeded scenarios, timers) lives in
//! `framereg-bench`. The one order statistic the pre-fit checks need, the upper
//! median, is plain selection ([`select`]).
//!
//! ## Frames: `b_from_a`
//! A transform is named for what it does: `target_from_source` maps source-frame
//! coordinates into the target frame, `target ≈ target_from_source * source`.
//! Products cancel visibly:
//! `world_from_tool = world_from_robot * robot_from_tool`.
//! In the paper's notation (Marvel & Van Wyk, NIST) the source is the robot frame R
//! and the target the world frame N, so `world_from_robot` is `H(N←R)`; mapping a
//! pose is their Eq. 12, `pose_N = H(N←R) · pose_R`, and back Eq. 13,
//! `pose_R = H(N←R)⁻¹ · pose_N` (the [`Mapping`] trait).
//!
//! ## Units
//! Lengths are in the caller's unit (the paper and its data sets use
//! millimetres); nothing here assumes one, and every degeneracy test is unit-free.
//! A data set may declare its unit ([`LengthUnit`]); undeclared, reports say
//! "input units".
//! Angles are radians in the API and degrees in files and reports (pose files say
//! which per convention: the UR rotation vector is in radians, as the controller
//! writes it).
//!
//! ## Tangent order
//! Any 6-vector or 6×6 matrix in framereg is ordered `[rotation ω, translation ν]`.
//!
//! ## Types
//! Rigid transforms are `nalgebra::Isometry3<f64>` ([`Isometry3`]); with scale,
//! [`Similarity3`]. Everything public that is data derives serde.
//!
//! ## Two paths: `fit` and `estimate`
//! Every method implements [`Estimator::fit`]: validate and fit, no pairwise
//! consistency check and no residual vector, returning a [`Fit`] (transform, scale,
//! singular values, inlier mask, the method's [`MethodReport`]). The provided
//! [`Estimator::estimate`] ([`estimate_by_fit`]) runs the pre-fit [`Diagnostics`]
//! once, fits, and returns the rich [`Registration`] with the same transform to the
//! bit. Composite methods call `fit` in their inner loops.
//!
//! ## Files
//! A registration on disk is a [`RegistrationFile`]: one versioned JSON schema
//! that every framereg command and crate reads and writes
//! ([`registration_file`]).
//!
//! ## Errors and panics
//! Anything that depends on the caller's data is a [`RegistrationError`] carrying
//! the numbers (which pair, which frame, how degenerate). Functions panic only on
//! programming errors, documented under `# Panics`.
//!
//! ## Example
//! ```
//! use framereg_core::{PointPair, Problem, Isometry3, Vector3, Mapping};
//! let world_from_robot = Isometry3::new(Vector3::new(500.0, 250.0, 0.0), Vector3::z() * 0.7);
//! let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [150.0, 0.0, 0.0], [0.0, 150.0, 10.0]]
//!     .iter()
//!     .map(|&p| {
//!         let point_in_robot = p.into();
//!         PointPair::new(point_in_robot, world_from_robot * point_in_robot)
//!     })
//!     .collect();
//! let problem = Problem::new(&pairs);
//! assert!(problem.validate(3).is_ok());
//! ```
//!
//! ## Crate features
//! - `testkit`: `testkit::conformance`, the suite every estimator runs (DESIGN.md §4).

pub mod consistency;
pub mod diagnostics;
pub mod error;
pub mod estimator;
pub mod far_points;
pub mod fit;
pub mod geometry;
pub mod mapping;
pub mod math;
pub mod matrix_to_quaternion;
pub mod method_info;
pub mod metrics;
pub mod moments;
pub mod pair;
pub mod pose;
pub mod problem;
pub mod quote;
pub mod reflection;
pub mod registration;
pub mod registration_file;
pub mod residual_stats;
pub mod scaling;
pub mod select;
#[cfg(feature = "testkit")]
pub mod testkit;
pub mod triangle;
pub mod unit;
pub mod warning_text;

pub use consistency::{CulpritSearch, DistanceDisagreement, RigidConsistency};
pub use diagnostics::{Diagnostics, PrefitPolicy, ScaleModel, Warning};
pub use error::{AlsoFar, Degeneracy, Field, Frame, RegistrationError};
pub use estimator::{Estimator, estimate_by_fit};
pub use fit::{Fit, IterationReport, MethodReport, Termination};
pub use geometry::PointSetGeometry;
pub use mapping::Mapping;
pub use math::{
    Isometry3, Matrix3, Matrix4, Point3, Rotation3, Similarity3, Translation3, UnitQuaternion,
    Vector3,
};
pub use matrix_to_quaternion::quaternion_of_rotation;
pub use method_info::{MethodInfo, ParamDeclaration, ParamKind, ParamSpec};
pub use moments::PairMoments;
pub use pair::PointPair;
pub use problem::{DEFAULT_SEED, Problem};
pub use reflection::{ReflectionCause, ReflectionReport};
pub use registration::Registration;
pub use registration_file::{RegistrationFile, RegistrationFileError, RigidTransform};
pub use residual_stats::ResidualStats;
pub use triangle::TriangleGeometry;
pub use unit::{LengthUnit, UNDECLARED, UnitMixUp, unit_label};

/// Compile-time check that the public data types can cross threads.
const _: () = {
    const fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<Registration>();
    assert_send_sync::<Fit>();
    assert_send_sync::<RegistrationError>();
    assert_send_sync::<Problem<'static>>();
    assert_send_sync::<Box<dyn Estimator>>();
};
