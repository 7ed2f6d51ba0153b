//! # framereg-estimators
//!
//! The registration methods of framereg: each one estimates `target_from_source`
//! (the paper's `H(N←R)`, `world_from_robot`) from point pairs measured in two
//! frames, and each one is an [`Estimator`](framereg_core::Estimator), so they are
//! swapped freely as `Box<dyn Estimator>` or by name through the [`registry`].
//!
//! ## The methods
//!
//! | name | type | fits | min pairs | scale | when to use it |
//! |---|---|---|---|---|---|
//! | `three-point` | [`ThreePoint`] | the paper's exact frame on three points (Marvel & Van Wyk, NIST) | 3 | no | to reproduce the paper, or when exactly three points are known; trusts p1 and the direction p1→p2, extra pairs only verify |
//! | `kabsch` | [`Kabsch`] | weighted least squares over all pairs, by SVD (Kabsch 1976, Arun et al. 1987) | 3 | no | the default as soon as there are four or more noisy pairs |
//! | `umeyama` | [`Umeyama`] | weighted least squares with one uniform scale (Umeyama 1991) | 3 | yes | frames of unknown or mismatched scale (camera, SLAM, a units mix-up) |
//! | `horn` | [`Horn`] | weighted least squares by unit quaternion (Horn 1987) | 3 | no | an independent check on `kabsch` (same optimum, different algebra) |
//! | `ransac` | [`Ransac`] | MSAC consensus, local optimisation and a least-squares refit on the inliers (Fischler & Bolles 1981; Torr & Zisserman 2000; Chum et al. 2003) | 3 | no | gross outliers and a known noise level: finds the inlier set exactly, exhaustive for up to 32 pairs |
//! | `gnc` | [`Gnc`] | truncated least squares (or Geman–McClure) by graduated non-convexity (Yang et al. 2020) | 3 | no | gross outliers and a known noise bound, deterministically |
//! | `irls` | [`Irls`] | an M-estimator (Huber, Cauchy, Geman–McClure, Tukey, Welsch, L1) by iteratively reweighted least squares (Holland & Welsch 1977) | 3 | no | a minority of outliers and no known noise level |
//! | `clique` | [`robust::Clique`] | maximum-clique pruning of the pairs whose distances agree between the frames, then GNC-TLS and a least-squares refit (Yang, Shi & Carlone 2021, TEASER; Rossi et al. 2015, PMC) | 3 | no | most pairs wrong (automatic matching), up to 99 % outliers; no noise level needed |
//! | `minimax` | [`Minimax`] | the smallest worst residual, by second-order-cone programs (clarabel) | 3 | no | a tolerance cell: every seat within ±x mm |
//! | `l1` | [`L1`] | the smallest sum of distances, by second-order-cone programs | 3 | no | an independent check of `irls` with the L1 kernel |
//!
//! `minimax` and `l1` need the default-on `convex` feature (see
//! [Crate features](#crate-features)).
//!
//! ## Picking a method
//! - **Three points, or reproducing the paper:** `three-point`. It is exact on its
//!   three pairs and averages nothing: an error at p1 shows undiminished at p1,
//!   an error δ at p2 tilts the frame by about δ/‖p2 − p1‖, one at p3 rolls it
//!   by about δ/dist(p3, line p1p2). Teach p1→p2 along the longest side and p3
//!   far from that line. With more pairs, [`TripleChoice::BestConditioned`] picks
//!   the best-spread triple and the rest verify it.
//! - **Four or more pairs:** `kabsch`. Least squares averages the measurement
//!   noise over all pairs: with n pairs the error shrinks roughly as 1/√n, and a
//!   wider spread of points helps, as in the paper's Long Hand case.
//! - **The two frames may differ in scale:** `umeyama`. A rigid method reports a
//!   spread-mismatch warning (with a guess at the unit mix-up) instead.
//! - **Some pairs may be wrong** (a mis-docked seat, a typo, a lost tracker):
//!   `ransac` with `threshold` a few times the noise, or `gnc` with the same
//!   figure as `noise-bound`; both return the inlier mask and the least-squares
//!   fit on the inliers. Most pairs wrong (automatic matching): `clique`, or
//!   `prune=clique` on either. See [`robust`] for all six robust methods.
//! - **A tolerance to meet:** `minimax` minimises the worst residual instead of
//!   the RMS.
//! - **A second opinion:** `horn` reaches the same optimum as `kabsch` through a
//!   4×4 eigenproblem; a disagreement beyond rounding means a bug or a
//!   pathological input.
//!
//! Every method checks the input before fitting and says what is wrong (too few
//! pairs, a NaN and where, coincident or collinear points and in which frame),
//! warns about nearly collinear points, a pair whose distances disagree between
//! the frames, a unit mismatch, and a best fit that wanted a reflection (a
//! handedness or axis mistake), and reports per-pair residuals in input order.
//!
//! ## Two paths, and the solver seams
//! Each method implements the core trait's cheap
//! [`fit`](framereg_core::Estimator::fit) (validate and fit: no consistency check,
//! no residual vector); the rich [`estimate`](framereg_core::Estimator::estimate)
//! comes with the trait and runs the pre-fit diagnostics once. The robust methods
//! take their inner solvers through two object-safe seams in [`solver`]: RANSAC
//! draws hypotheses with a [`MinimalSolver`] and refits with a [`WeightedSolver`],
//! GNC and IRLS solve every iteration with a [`WeightedSolver`]. [`Kabsch`],
//! [`Umeyama`], [`Horn`] and [`ThreePoint`] implement both on their allocation-free
//! kernels ([`kernels`]: each returns its fit by value, validates nothing and
//! allocates nothing), and [`EstimatorSolver`] adapts any estimator, a user's own
//! included.
//!
//! ## The registry
//! [`registry::methods`] lists every method with its parameters and
//! [`registry::create`] builds one by its stable kebab-case name, e.g.
//! `create("three-point", &[("triple".into(), "best".into())])`.
//!
//! ## Crate features
//! - `convex` (on by default): the cone-program methods [`Minimax`] and [`L1`]
//!   (the modules `robust::minimax`, `robust::l1`, `robust::socp`, and the
//!   registry's `minimax` and `l1`) and their solver, clarabel. A user who wants
//!   Kabsch, the paper's method or the other robust methods and no solver turns
//!   it off:
//!
//!   ```toml
//!   framereg-estimators = { version = "0.1", default-features = false }
//!   ```
//!
//!   Everything else, the registry included, is the same without it.
//!
//! ## Teach pendants
//! [`userframe`] builds the user frame that FANUC, ABB, KUKA and UR pendants
//! build from three taught points, explains how it differs from the paper's
//! intermediate frame, and hands it to the core pose module for any vendor
//! convention.
//!
//! ## Example: swapping methods
//! ```
//! use framereg_core::{Estimator, Isometry3, PointPair, Problem, Vector3};
//! use framereg_estimators::{Horn, Kabsch, ThreePoint, TripleChoice, registry};
//!
//! let world_from_robot =
//!     Isometry3::new(Vector3::new(600.0, -400.0, 0.0), Vector3::z() * 45f64.to_radians());
//! let points_in_robot = [
//!     [0.0, 0.0, 0.0],
//!     [300.0, 0.0, 0.0],
//!     [0.0, 300.0, 0.0],
//!     [300.0, 300.0, 50.0],
//! ];
//! let pairs: Vec<PointPair> = points_in_robot
//!     .iter()
//!     .map(|&p| PointPair::new(p.into(), world_from_robot * nalgebra::Point3::from(p)))
//!     .collect();
//! let problem = Problem::new(&pairs);
//!
//! let methods: Vec<Box<dyn Estimator>> = vec![
//!     Box::new(ThreePoint::new()),
//!     Box::new(ThreePoint::new().with_triple(TripleChoice::BestConditioned)),
//!     Box::new(Kabsch::new()),
//!     Box::new(Horn::new()),
//!     registry::create("umeyama", &[])?,
//! ];
//! for method in &methods {
//!     let registration = method.estimate(&problem)?;
//!     let error = registration.target_from_source.inverse() * world_from_robot;
//!     assert!(error.translation.vector.norm() < 1e-9, "{}", method.name());
//!     assert!(registration.rms() < 1e-9);
//! }
//! # Ok::<(), framereg_core::RegistrationError>(())
//! ```

pub mod horn;
pub mod kabsch;
pub mod kernels;
pub mod parallel;
pub mod registry;
pub mod robust;
pub mod rotation;
pub mod solver;
pub mod three_point;
pub mod umeyama;
pub mod userframe;

pub use horn::Horn;
pub use kabsch::Kabsch;
pub use registry::{MethodInfo, ParamSpec, create, methods};
pub use robust::{Gnc, Irls, Ransac};
#[cfg(feature = "convex")]
pub use robust::{L1, Minimax};
pub use solver::{EstimatorSolver, Hypothesis, MinimalSolver, WeightedSolver};
pub use three_point::{ThreePoint, TripleChoice, three_point_transform};
pub use umeyama::Umeyama;
pub use userframe::{reference_from_user_frame, user_frame_for_world, user_from_intermediate};
