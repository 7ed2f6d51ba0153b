//! # framereg-fusion
//!
//! Combining registrations, properly. The NIST paper behind framereg (Marvel & Van
//! Wyk) fuses its three registrations by averaging the 4×4 matrices entry by entry
//! — which does not give a rigid transform — and lists as future work local
//! ("re-centred") registrations and learned corrections for the error that grows
//! across the work volume. This crate does all three:
//!
//! | module | what | answers |
//! |---|---|---|
//! | [`average`] | eight ways to average registrations behind one [`Averager`](average::Averager) trait: the paper's element-wise mean (kept as the baseline), chordal, Markley's quaternion mean, Karcher, bi-invariant SE(3), the robust geodesic median, the workspace mean, covariance-weighted fusion | one rigid transform |
//! | [`local`] | local registrations: k-means zones, each fitted by any estimator, queried by nearest zone or a smooth blend; seat re-centring | a transform per place |
//! | [`field`] | a global registration plus a learned residual field (Gaussian process, thin-plate spline) | a corrected position anywhere |
//!
//! Every result is a [`Mapping`](framereg_core::Mapping) — "where is this robot
//! point in the world?" — and serialises with serde; [`FusionModel`] holds any of
//! them in one JSON-tagged type.
//!
//! ## Which to use
//! - A handful of registrations of the same robot (the paper's Short Hand, Long
//!   Hand, CoP): [`average::WorkspaceMean`] over the volume the robot works in, or
//!   [`average::GeodesicMedian`] if one of them may be bad,
//!   [`average::CovarianceFusion`] when each carries its covariance.
//! - Many registration points spread over the cell, and an error that grows with
//!   reach: [`local::LocalRegistrations`] (blended) or, better still,
//!   [`field::ErrorFieldModel`] with a [`GpConfig`](field::GpConfig) — on the
//!   crate's synthetic robot they cut the held-out error of one global Kabsch fit
//!   by 5× and 100× (see the README).
//! - Verification seats at known poses: [`local::SeatCorrections`].
//!
//! ## Conventions
//! Those of `framereg_core`: transforms are `target_from_source` (the robot is the
//! source, the world the target), lengths in the caller's unit, angles in radians.
//! **Every 6-vector and 6×6 matrix is ordered `[rotation ω, translation ν]`**; a
//! covariance is that of the left perturbation `T = Exp(ξ) T̄` in the target frame
//! (see [`se3`]). Randomness is seeded: local registrations by the problem's seed,
//! field searches by their config's seed; the same input gives the same bits on
//! any number of threads.
//!
//! ## Errors
//! One [`FusionError`] with the numbers in its fields (which registration, which
//! weight, which zone); an iterative method that runs out of iterations returns its
//! best estimate inside [`FusionError::NotConverged`]. Nothing panics on user data;
//! ill-conditioned systems get jitter and a [`Warning`], not a panic.
//!
//! ## Example: the paper's average, and a proper one
//! ```
//! use framereg_core::{Isometry3, Mapping, Point3, Vector3};
//! use framereg_fusion::average::{self, Averager, Sample, Workspace, WorkspaceMean};
//! // Three registrations of one robot, a degree or so apart (Short Hand, Long Hand, CoP).
//! let registrations: Vec<Sample> = [(0.010, 1.0), (-0.015, -2.0), (0.02, 0.5)]
//!     .iter()
//!     .map(|&(angle, shift)| Sample::new(Isometry3::new(Vector3::new(500.0 + shift, 250.0, 0.0), Vector3::z() * (0.7 + angle))))
//!     .collect();
//! let paper = average::create("elementwise", &[])?.average(&registrations, None)?;
//! let raw = paper.element_wise.as_ref().unwrap();
//! assert!(raw.determinant < 1.0); // not a rotation
//! let cell = Workspace::from_box(Point3::new(200.0, -600.0, 0.0), Point3::new(1400.0, 600.0, 800.0));
//! let proper = WorkspaceMean::new(cell).average(&registrations, None)?;
//! let r = proper.target_from_source.rotation.to_rotation_matrix();
//! assert!((r.matrix().determinant() - 1.0).abs() < 1e-12);
//! // Both map a point to nearly the same place; only one is a rigid transform.
//! let p = Point3::new(800.0, 0.0, 400.0);
//! assert!((proper.map_point(&p) - raw.mapping().map_point(&p)).norm() < 0.1);
//! # Ok::<(), framereg_fusion::FusionError>(())
//! ```

pub mod average;
mod checked_fit;
pub mod error;
pub mod field;
pub mod local;
pub mod model;
pub mod model_check;
pub mod points;
pub mod projection;
pub mod region;
pub mod se3;
mod strict_isometry;
pub mod warning;

pub use error::FusionError;
pub use model::FusionModel;
pub use warning::Warning;

/// Compile-time check that the public models can cross threads.
const _: () = {
    const fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<average::Average>();
    assert_send_sync::<Box<dyn average::Averager>>();
    assert_send_sync::<local::LocalRegistrations>();
    assert_send_sync::<local::SeatCorrections>();
    assert_send_sync::<field::GpModel>();
    assert_send_sync::<field::RbfModel>();
    assert_send_sync::<FusionModel>();
    assert_send_sync::<FusionError>();
};
