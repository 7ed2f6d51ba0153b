//! The allocation-free kernels, together: what composite methods call in their
//! inner loops when even the cheap [`Estimator::fit`](framereg_core::Estimator::fit)
//! is more than they need.
//!
//! Each takes pairs (and optional weights `≥ 0`) or their moments and returns its
//! fit **by value**; none validates its input or allocates. Validate once, with
//! [`Problem::validate`](framereg_core::Problem::validate) and the pre-fit
//! [`Diagnostics`](framereg_core::Diagnostics), before a loop of them; a kernel
//! given no pair, zero weight or non-finite values returns a fit that is not
//! finite (check `is_finite`), never a panic.
//!
//! | kernel | fits | literature |
//! |---|---|---|
//! | [`kabsch`], [`kabsch_with`] | the weighted least-squares rotation and translation | Kabsch 1976/1978; Arun, Huang & Blostein 1987 |
//! | [`kabsch_from_moments`], [`kabsch_from_cross_moments`] | the same from [`PairMoments`](framereg_core::PairMoments) or [`CrossMoments`] | |
//! | [`umeyama`], [`umeyama_with`] | the same with one uniform scale | Umeyama 1991, Eqs. 39–42 |
//! | [`three_point_transform`] | the paper's exact frame on three points | Marvel & Van Wyk (NIST), Eqs. 1–11 |
//! | [`best_rotation`] | the rotation maximising `tr(Rᵀ H)` for a cross-covariance, with its singular values | one-sided Jacobi SVD |
//!
//! ```
//! use framereg_core::{Isometry3, Point3, PointPair, Vector3};
//! use framereg_estimators::kernels::{kabsch, three_point_transform};
//! let truth = Isometry3::new(Vector3::new(5.0, 0.0, 1.0), Vector3::new(0.0, 0.0, 0.4));
//! let points = [[0.0, 0.0, 0.0], [150.0, 0.0, 0.0], [0.0, 150.0, 0.0]].map(Point3::from);
//! let pairs = points.map(|p| PointPair::new(p, truth * p));
//! let least_squares = kabsch(&pairs, None);
//! let exact = three_point_transform(points, points.map(|p| truth * p))?;
//! assert!((least_squares.target_from_source.inverse() * exact).rotation.angle() < 1e-14);
//! # Ok::<(), framereg_core::RegistrationError>(())
//! ```

pub use crate::kabsch::{
    RigidFit, fit_cross_moments as kabsch_from_cross_moments, fit_moments as kabsch_from_moments,
    kabsch, kabsch_with,
};
pub use crate::parallel::CrossMoments;
pub use crate::rotation::{RotationFit, best_rotation};
pub use crate::three_point::three_point_transform;
pub use crate::umeyama::{SimilarityFit, umeyama, umeyama_with};
