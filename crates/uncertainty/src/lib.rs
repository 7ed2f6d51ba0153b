//! How wrong is this registration, and where; which measured pair is bad; and
//! where the points should go.
//!
//! # Three errors (Fitzpatrick, West & Maurer 1998)
//! - **FLE**, the fiducial localisation error: how far each measured point is from
//!   where it should be (the robot's positioning error, the tracker's noise). Here
//!   it is the RMS 3-D error of one pair, `FLE = √3 σ` for Gaussian noise of `σ`
//!   per axis ([`NoiseModel`]).
//! - **FRE**, the fiducial registration error: the residuals of the fit at the
//!   measured points themselves (what `framereg register` prints as RMS).
//! - **TRE**, the target registration error: how far a point where the robot will
//!   work is mapped from where it really is. This is the error that matters, and
//!   the one this crate predicts ([`RegistrationCovariance::target_error`],
//!   [`fitzpatrick_tre`]) and measures ([`MonteCarlo`], [`bootstrap`]).
//!
//! **FRE does not predict TRE.** For a given layout one registration's residual
//! and its error at a target are uncorrelated to first order (Fitzpatrick, "Fiducial
//! registration error and target registration error are uncorrelated", Proc. SPIE
//! 7261, 2009): a small RMS residual is no evidence of a small error where the
//! robot works. Only the *expected* FLE, estimated from the residuals over the
//! redundancy (`Σ‖eᵢ‖²/(3N − 6)`) or known from the instruments, together with the
//! layout, predicts TRE. TRE grows with the distance from the points
//! (quadratically in the RMS, along the principal axes of the layout), so a larger
//! triangle around the work region is better than a small one beside it — as the
//! paper measured with its 150 mm and 300 mm triangles.
//!
//! **A robot's error is mostly systematic.** These predictions treat the FLE as
//! random and independent from point to point. A robot's positioning error is
//! mostly systematic (kinematic parameter errors, joint offsets, compliance): it
//! varies smoothly over the work volume and does not average out with more points.
//! Where verification points exist, compare their measured error field
//! (framereg-fusion's error-field models) with the prediction: a measured error well
//! above the predicted TRE says the error is systematic, not noise.
//!
//! # What is here
//! - [`NoiseModel`]: the FLE from the residuals, given, or as per-point 3×3
//!   covariances in either frame (validated positive semi-definite).
//! - [`RegistrationCovariance`]: the registration's 6×6 covariance, ordered
//!   `[ω, ν]`, a left perturbation in the target frame about a stated origin (the
//!   convention of framereg-fusion's covariance averaging and of the registration
//!   file), and from it the TRE at any point: RMS, 3×3 covariance
//!   (`Σ_TRE(y) = J_y Σ_ξ J_yᵀ`) and a 95 % radius from the exact quantile of a
//!   weighted sum of χ²₁ variables ([`weighted_chi_square_quantile`]). For
//!   least squares over all pairs ([`RegistrationCovariance::first_order`]) and
//!   for the paper's 3-point construction, by its Jacobian with respect to the
//!   six points ([`RegistrationCovariance::three_point`]).
//! - [`MonteCarlo`] over any `&dyn Estimator` and [`bootstrap`] over the pairs:
//!   rayon-parallel, the same bits for a seed on any number of threads.
//! - [`leave_one_out`]: refit without each pair, and Baarda's w-test naming a
//!   blunder.
//! - [`ErrorMap`]: the predicted error over a [`Grid`] of the work volume, as CSV
//!   and as an SVG heat map of a slice ([`heat_map_svg`]).
//! - [`choose_layout`]: where to put the points (exhaustive or greedy plus
//!   exchange), against the paper's triangles ([`paper_triangle`]), on the
//!   closed-form isotropic TRE of [`IsotropicLayout`].
//!
//! ```
//! use framereg_core::{Isometry3, Point3, PointPair};
//! use framereg_uncertainty::{NoiseModel, RegistrationCovariance};
//! // The paper's 300 mm triangle, an FLE of 0.5 mm.
//! let seats: Vec<PointPair> = [[0.0, 0.0, 0.0], [300.0, 0.0, 0.0], [0.0, 300.0, 0.0]]
//!     .map(|p| PointPair::from_arrays(p, p))
//!     .to_vec();
//! let noise = NoiseModel::from_fle(0.5)?;
//! let covariance = RegistrationCovariance::first_order(&seats, None, &Isometry3::identity(), &noise)?;
//! let near = covariance.target_error(&Point3::new(100.0, 100.0, 0.0))?;
//! let far = covariance.target_error(&Point3::new(100.0, 100.0, 600.0))?;
//! assert!(far.rms > 3.0 * near.rms && far.radius_95 > far.rms);
//! # Ok::<(), framereg_uncertainty::UncertaintyError>(())
//! ```

mod chi_square_mixture;
mod error;
mod error_map;
mod heat_map;
mod isotropic_layout;
mod leave_one_out;
mod monte_carlo;
mod noise;
mod placement;
mod registration_covariance;
mod sampling;
mod target_error;
mod three_point_covariance;
mod trial_rng;

pub use chi_square_mixture::{radius_of, weighted_chi_square_cdf, weighted_chi_square_quantile};
pub use error::UncertaintyError;
pub use error_map::{ErrorMap, Grid};
pub use heat_map::heat_map_svg;
pub use isotropic_layout::{IsotropicLayout, RegionMoments};
pub use leave_one_out::{DEFAULT_ALPHA, LeaveOneOut, LeftOut, leave_one_out};
pub use monte_carlo::{MonteCarlo, bootstrap};
pub use noise::{FleSource, NoiseModel, PointCovariance};
pub use placement::{
    EXHAUSTIVE_BUDGET, Objective, Placement, RegionError, Search, choose_layout,
    choose_layout_within, paper_triangle, region_error,
};
pub use registration_covariance::{RegistrationCovariance, RmsField};
pub use sampling::{Sampled, SampledError};
pub use target_error::{RADIUS_PROBABILITY, TargetError, fitzpatrick_tre};

/// The 6×6 matrix type of [`RegistrationCovariance::covariance`].
pub type Matrix6 = nalgebra::Matrix6<f64>;
