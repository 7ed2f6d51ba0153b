//! Robust estimators: registrations that survive outliers, each an
//! [`Estimator`](framereg_core::Estimator) that reports which pairs it trusted.
//!
//! A mis-docked seat, a pendant value typed wrong or a tracker that lost its target
//! turns a least-squares registration into garbage: one pair 100 mm off moves a
//! Kabsch fit of ten pairs by about 10 mm. The methods here bound or remove the
//! influence of such pairs.
//!
//! | name | type | what it minimises | breaks down at (accuracy set) | use it when |
//! |---|---|---|---|---|
//! | `ransac` | [`Ransac`] | MSAC `Σ min(rᵢ², τ²)`, then least squares on the inliers | 98 % outliers (τ given); 80 % (τ from the data) | contaminated data; the exact inlier set; exhaustive for up to 32 pairs |
//! | `gnc` | [`Gnc`] | truncated least squares (or Geman–McClure) by graduated non-convexity | 98 % (bound given); 80 % (from the data) | the same, deterministic once the bound is known |
//! | `clique` | [`Clique`] | truncated least squares (GNC-TLS) over the maximum clique of pairs whose distances agree between the frames, then least squares on the inliers | not reached at 99 % (nor is it for `ransac` and `gnc` with `prune=clique`) | most pairs wrong (automatic matching, a scan against a CAD model); no noise level needed (`noise-bound=auto`) |
//! | `irls` | [`Irls`] | `Σ ρ(rᵢ/s)` for a robust kernel, scale from the data, then least squares on the inliers | 50 % (redescending kernels); 90 % (L1) | a minority of outliers; soft weights |
//! | `minimax` | [`Minimax`] | `max rᵢ`, by second-order-cone programs | not robust: trusts every pair | a tolerance cell: the smallest worst-case residual ("every seat within ±x mm") |
//! | `l1` | [`L1`] | `Σ rᵢ`, by second-order-cone programs | 90 % | an independent check of `irls` with the L1 kernel |
//!
//! `minimax`, `l1` and [`socp`] need the default-on `convex` feature (the
//! cone-program solver, clarabel; see the crate's "Crate features").
//!
//! # No threshold to tune
//! With no parameters, every method takes its noise scale from the data and
//! reports it with the threshold it used (`robust_scale` and `threshold` in
//! `diagnostics.extra`): `ransac` and `gnc` ten robust σ from the best
//! minimal-sample fits ([`scale`], which says how and why ten: real inlier
//! errors are heavy-tailed, and a Gaussian quantile cuts into them), `irls`
//! ten of its median-residual scales. Multiplying every coordinate by 1000
//! keeps the inlier mask and multiplies the translation by 1000. The
//! minimal-sample degeneracy test is a triangle's shape ([`shape`]), the same
//! in every unit. A threshold or bound that the user gives and that is a tenth
//! of the points' spread or more is warned about
//! ([`Warning::ThresholdNearSpread`](framereg_core::Warning::ThresholdNearSpread)),
//! and so is a fit that rests on a handful of pairs the others contradict, or
//! a least-squares fit of all pairs that wants a reflection: a mirrored frame
//! ([`contradiction`]). The scale from the data breaks down above 80 %
//! outliers (the 20 % order statistic of [`scale`]; tested at 70 %): beyond
//! that, give the threshold.
//!
//! **Pruning.** A rigid motion keeps distances, so before any fit the pairs can
//! be cut to the largest set whose distances agree pairwise in the two frames
//! ([`consistency_graph`], [`max_clique`], [`prune`]; Yang, Shi & Carlone's
//! TEASER, 2021). `clique` always does this; `ransac`, `gnc` and `irls` do it
//! with `prune=clique` ([`Ransac::with_prune`], [`Gnc::with_prune`],
//! [`Irls::with_prune`]), which carries each of them to 99 % outliers. The
//! full graph costs `n²/2` distance checks (screened in `f32`, eight lanes);
//! where inliers are plentiful a seeded random subgraph decides instead
//! ([`progressive`]: a clique of the graph, not proven maximum), so that
//! pruning costs about a RANSAC run there (see the README's performance
//! table); `search=full` always searches the full graph. A second rigid motion shared by a
//! cluster of outliers is the hard case: the larger set is kept, and
//! [`Warning::AmbiguousConsensus`](framereg_core::Warning::AmbiguousConsensus)
//! says when the two are near the same size.
//!
//! The breakdown points are those of the `robust_outliers` example: 1 000 pairs
//! in a 1 m cube, 0.1 mm noise, outliers uniform in the work volume, from 10 %
//! to 99 %, "recovered" meaning the exact inlier set and Kabsch-on-inliers to
//! 1e-9 (`ransac`, `gnc`, `clique`) or within 1e-4 rad and 0.1 mm of it (the
//! others). Uniform outliers are the kind a
//! mis-docked seat or a typo produces; outliers that agree with each other (a
//! second, consistent transform) are harder for `gnc` and `irls`, whose early
//! iterations average over all pairs, than for `ransac`, which only ever fits
//! three.
//!
//! Every result carries the inlier mask ([`Registration::inliers`]) and the per-pair
//! weights ([`Registration::weights`]) in input order, the iterations and the reason
//! for stopping in its diagnostics, and method-specific figures in
//! `diagnostics.extra` (hypotheses tried, the scale, the worst residual, …). An
//! iterative method that runs out of iterations returns
//! [`RegistrationError::NotConverged`] with its best estimate inside; a consensus
//! that finds too few inliers returns [`RegistrationError::NoConsensus`]. Every
//! parameter is checked when the method is built
//! ([`RegistrationError::InvalidParameter`]).
//!
//! The modules underneath are public for composite methods and benchmarks:
//! [`sampler`] (a seeded, splittable PRNG and minimal samples), [`scoring`] (the
//! MSAC pass), [`kernels`] (the M-estimator losses), [`socp`] (the parameters
//! of the cone-program scheme), and [`consistency_graph`], [`max_clique`],
//! [`progressive`] and [`prune`] (the pruning).
//!
//! [`Registration::inliers`]: framereg_core::Registration::inliers
//! [`Registration::weights`]: framereg_core::Registration::weights
//! [`RegistrationError::NotConverged`]: framereg_core::RegistrationError::NotConverged
//! [`RegistrationError::NoConsensus`]: framereg_core::RegistrationError::NoConsensus
//! [`RegistrationError::InvalidParameter`]: framereg_core::RegistrationError::InvalidParameter
//!
//! # Example
//! ```
//! use framereg_core::{Estimator, Isometry3, Point3, PointPair, Problem, Vector3};
//! use framereg_estimators::robust::{Gnc, Irls, Ransac};
//! let world_from_robot = Isometry3::new(Vector3::new(800.0, 0.0, 0.0), Vector3::z() * 1.2);
//! let mut pairs: Vec<PointPair> = (0..60)
//!     .map(|i| {
//!         let f = i as f64;
//!         let p = Point3::new(500.0 * (0.3 * f).sin(), 500.0 * (0.7 * f).cos(), 6.0 * f);
//!         let noise = Vector3::new((2.1 * f).sin(), (3.7 * f).cos(), (5.3 * f).sin()) * 0.05;
//!         PointPair::new(p, world_from_robot * p + noise)
//!     })
//!     .collect();
//! for i in (0..60).step_by(6) {
//!     pairs[i].target += Vector3::new(0.0, 50.0 + i as f64, 0.0); // 10 of 60 wrong
//! }
//! let methods: [Box<dyn Estimator>; 3] =
//!     [Box::new(Ransac::default()), Box::new(Gnc::default()), Box::new(Irls::default())];
//! for method in &methods {
//!     let registration = method.estimate(&Problem::new(&pairs))?;
//!     let mask = registration.inliers.as_ref().unwrap();
//!     assert_eq!(mask.iter().filter(|&&inlier| !inlier).count(), 10, "{}", method.name());
//!     let error = registration.target_from_source.inverse() * world_from_robot;
//!     assert!(error.translation.vector.norm() < 0.05, "{}", method.name());
//! }
//! # Ok::<(), framereg_core::RegistrationError>(())
//! ```

pub mod clique;
pub(crate) mod common;
pub mod consistency_graph;
mod consistency_screen;
pub mod contradiction;
pub mod gnc;
pub mod irls;
pub mod kernels;
#[cfg(feature = "convex")]
pub mod l1;
pub mod max_clique;
#[cfg(feature = "convex")]
pub mod minimax;
pub mod progressive;
pub mod prune;
pub mod ransac;
pub mod sampler;
pub mod scale;
pub mod scoring;
pub mod shape;
#[cfg(feature = "convex")]
pub mod socp;

pub use clique::{Clique, CliqueParams};
pub use gnc::{Gnc, GncParams, Surrogate};
pub use irls::{Irls, IrlsParams, Scale};
pub use kernels::Kernel;
#[cfg(feature = "convex")]
pub use l1::L1;
#[cfg(feature = "convex")]
pub use minimax::Minimax;
pub use prune::{NoiseBound, Prune};
pub use ransac::{MinimalMethod, Ransac, RansacParams};
#[cfg(feature = "convex")]
pub use socp::SocpParams;
