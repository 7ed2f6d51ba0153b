//! Averaging registrations: one rigid transform from several estimates of it.
//!
//! The paper (Marvel & Van Wyk, NIST) fuses its Short Hand, Long Hand and CoP
//! registrations by averaging the three 4×4 matrices entry by entry. The result is
//! not a rigid transform: the mean of rotation matrices is shrunk (its determinant
//! is below 1) and its inverse is not its transpose. Every method here returns a
//! proper rotation instead; they differ in which distance they minimise, which is
//! the question a user should ask ("mean of what, measured how?").
//!
//! | method | type | minimises | iterative | robust | needs |
//! |---|---|---|---|---|---|
//! | `elementwise` | [`ElementWise`] | nothing (the paper's baseline: raw mean, then its nearest rigid transform) | no | no | — |
//! | `chordal` | [`Chordal`] | `Σ wₖ ‖R − Rₖ‖_F²` and `Σ wₖ ‖t − tₖ‖²` | no | no | — |
//! | `markley` | [`Markley`] | the same chordal cost, via quaternions | no | no | — |
//! | `karcher` | [`Karcher`] | `Σ wₖ d∠(R, Rₖ)²` (geodesic) and `Σ wₖ ‖t − tₖ‖²` | yes | no | — |
//! | `biinvariant` | [`BiInvariant`] | solves `Σ wₖ Log(M⁻¹Tₖ) = 0` on SE(3) | yes | no | — |
//! | `median` | [`GeodesicMedian`] | `Σ wₖ d∠(R, Rₖ)` and `Σ wₖ ‖t − tₖ‖` | yes | **yes** | — |
//! | `workspace` | [`WorkspaceMean`] | `Σₖ wₖ E‖T x − Tₖ x‖²` over the work volume | no | no | the work volume |
//! | `covariance` | [`CovarianceFusion`] | `Σₖ ‖Log(Tₖ T⁻¹)‖²_{Σₖ⁻¹}` (maximum likelihood) | yes | no | a covariance per input |
//!
//! Which to use:
//! - **Mapping points where the robot works** (the paper's use): [`WorkspaceMean`]
//!   — it minimises exactly the mapped-point disagreement over the work volume,
//!   in closed form.
//! - **One registration may be bad:** [`GeodesicMedian`].
//! - **Each registration carries its covariance** (from `framereg-uncertainty`):
//!   [`CovarianceFusion`], which also returns the fused covariance.
//! - **A frame-independent mean of poses:** [`BiInvariant`] (the only one that is
//!   unchanged when *both* frames move).
//! - **Anything else:** [`Chordal`] — closed form, and within a small fraction of
//!   the geodesic mean for spreads of a few degrees.
//!
//! All methods take one non-negative weight per registration (relative trust;
//! zero drops an input), agree exactly on identical inputs, and are
//! left-invariant: averaging `G Tₖ` gives `G T̄` (a change of the target frame
//! moves the mean with it). The geodesic methods and the bi-invariant mean are
//! unique when the rotations lie within π/2 of each other; beyond that a
//! [`Warning::WideSpread`](crate::Warning::WideSpread) is attached.
//!
//! A scale (from Umeyama) is averaged geometrically, `s̄ = exp(Σ ŵₖ ln sₖ)`, except
//! by `elementwise` and `workspace`, which fold it into the linear part.
//!
//! ```
//! use framereg_core::{Isometry3, Vector3};
//! use framereg_fusion::average::{self, Averager, Chordal, Sample};
//! let samples: Vec<Sample> = [0.01, -0.02, 0.015]
//!     .iter()
//!     .map(|&a| Sample::new(Isometry3::new(Vector3::new(500.0, 0.0, a * 100.0), Vector3::z() * a)))
//!     .collect();
//! let mean = Chordal::new().average(&samples, None)?;
//! assert!(mean.spread.max_rotation < 0.03);
//! // The same by name, as the command line builds it:
//! let by_name = average::create("chordal", &[])?.average(&samples, None)?;
//! assert_eq!(by_name.target_from_source, mean.target_from_source);
//! # Ok::<(), framereg_fusion::FusionError>(())
//! ```

mod atan2;
mod biinvariant;
mod chordal;
mod chordal_sums;
mod covariance;
mod covariance_serde;
mod element_wise;
mod karcher;
mod markley;
mod median;
mod prepared;
mod registry;
mod sample;
pub(crate) mod sample_file;
mod spread;
mod workspace;

pub use biinvariant::BiInvariant;
pub use chordal::{Chordal, ChordalFit};
pub use covariance::CovarianceFusion;
pub use element_wise::{AffineMap, ElementWise, ElementWiseReport};
pub use karcher::Karcher;
pub use markley::Markley;
pub use median::GeodesicMedian;
pub use registry::{AveragerDetails, MethodInfo, ParamSpec, create, methods};
pub use sample::{Average, Convergence, Sample, Spread};
pub use spread::spread;
pub use workspace::{Workspace, WorkspaceMean};

use crate::error::FusionError;

/// A way of averaging registrations. Object safe and `Send + Sync`, so the
/// evaluation swaps methods as `Box<dyn Averager>` like estimators.
///
/// # Contract
/// - `average` validates the input and returns a typed error for bad input
///   (no registrations, a weight list of the wrong length, a negative or
///   non-finite weight, all weights zero, a non-finite transform or scale, a
///   quaternion that is not unit): never a panic.
/// - The rotation returned is orthonormal to rounding (‖RᵀR − I‖ < 1e-12,
///   det R = +1): it is a unit quaternion.
/// - Identical inputs give that input back; the result does not depend on the
///   order of the inputs beyond rounding; the same input gives the same bits.
pub trait Averager: Send + Sync + std::fmt::Debug {
    /// The stable registry name, e.g. `"chordal"`.
    fn name(&self) -> &str;

    /// Averages `samples`, weighted by `weights` (one per sample, `None` for equal
    /// weights).
    ///
    /// # Errors
    /// See [`FusionError`]; iterative methods return
    /// [`FusionError::NotConverged`] with their best estimate.
    fn average(&self, samples: &[Sample], weights: Option<&[f64]>) -> Result<Average, FusionError>;
}

pub(crate) use prepared::Prepared;
