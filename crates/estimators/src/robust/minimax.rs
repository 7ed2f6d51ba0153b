//! [`Minimax`]: the rigid fit that minimises the worst residual.
//!
//! A tolerance-driven cell asks "is every seat within ±x mm?", and the transform
//! that answers it best is the one with the smallest *largest* residual, the
//! Chebyshev (L∞) fit, not the least-squares one:
//!
//! ```text
//! minimise over R ∈ SO(3), t:   maxᵢ √wᵢ |R pᵢ + t − qᵢ|
//! ```
//!
//! (`wᵢ` the problem's weights: with `wᵢ = 1/σᵢ²` this is the worst residual in
//! standard deviations; unweighted, the worst distance). It is solved as a
//! sequence of second-order-cone programs about the current rotation, from the
//! Kabsch solution, with a trust region on the rotation step ([`socp`](super::socp)
//! has the scheme and its literature). Every accepted step lowers the worst
//! residual, so the result is never worse than Kabsch's by that measure.
//!
//! The result's `weights` are the multipliers of the residual constraints in the
//! last cone program: they sum to 1 and are non-zero only for the pairs that hold
//! the worst residual (the *support* of the fit: move one of those and the fit
//! moves). Every pair with a positive weight is an inlier: minimax trusts them
//! all, which is why it belongs after outlier rejection, not instead of it.
//!
//! Size limit: at most [`MAX_PAIRS`](super::socp::MAX_PAIRS) pairs (50 000);
//! more is [`RegistrationError::TooManyPairs`], before any work is done.

use framereg_core::{Estimator, Fit, MethodReport, Problem, RegistrationError};
use serde::{Deserialize, Serialize};

use super::socp::{Objective, Refined, SocpParams, refine_problem};

/// The registry name of [`Minimax`].
pub const NAME: &str = "minimax";

/// The rigid fit minimising the largest (weighted) residual; see the [module
/// docs](self).
///
/// ```
/// use framereg_core::{Estimator, Isometry3, Point3, PointPair, Problem, Vector3};
/// use framereg_estimators::{Kabsch, robust::Minimax};
/// let truth = Isometry3::new(Vector3::new(10.0, 0.0, 5.0), Vector3::new(0.0, 0.0, 0.3));
/// let pairs: Vec<PointPair> = (0..12)
///     .map(|i| {
///         let f = i as f64;
///         let p = Point3::new(100.0 * f.cos(), 100.0 * f.sin(), 20.0 * (f % 3.0));
///         let error = Vector3::new((1.7 * f).sin(), (2.3 * f).cos(), (0.9 * f).sin()) * 0.2;
///         PointPair::new(p, truth * p + error)
///     })
///     .collect();
/// let problem = Problem::new(&pairs);
/// let worst = Minimax::default().estimate(&problem)?.max_residual();
/// let least_squares = Kabsch::new().estimate(&problem)?.max_residual();
/// assert!(worst <= least_squares);
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Minimax {
    params: SocpParams,
}

impl Minimax {
    /// The method with `params`.
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] when a parameter is out of range.
    ///
    /// ```
    /// use framereg_core::Estimator;
    /// use framereg_estimators::robust::{Minimax, SocpParams};
    /// let minimax = Minimax::new(SocpParams::default().with_max_iterations(10))?;
    /// assert_eq!((minimax.name(), minimax.params().max_iterations), ("minimax", 10));
    /// assert!(Minimax::new(SocpParams::default().with_max_iterations(0)).is_err());
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn new(params: SocpParams) -> Result<Self, RegistrationError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &SocpParams {
        &self.params
    }
}

impl Estimator for Minimax {
    fn name(&self) -> &str {
        NAME
    }

    fn min_pairs(&self) -> usize {
        3
    }

    fn fit(&self, problem: &Problem<'_>) -> Result<Fit, RegistrationError> {
        let Refined {
            fit,
            report,
            outcome,
            mask,
            ..
        } = refine_problem(problem, self.min_pairs(), Objective::Worst, &self.params)?;
        let support = outcome.multipliers.clone().unwrap_or_else(|| {
            // Solved nothing (an exact start): every pair holds the worst residual.
            let count = mask.iter().filter(|&&m| m).count().max(1) as f64;
            mask.iter()
                .map(|&m| if m { 1.0 / count } else { 0.0 })
                .collect()
        });
        let report = report
            .with_extra("worst_residual", outcome.objective)
            .with_extra("least_squares_worst_residual", outcome.start_objective)
            .with_extra("active_pairs", outcome.active as f64)
            .with_extra(
                "support",
                support.iter().filter(|&&z| z > 1e-6).count() as f64,
            );
        Ok(fit
            .with_report(MethodReport::Iterative(report))
            .with_inliers(mask)
            .with_weights(support))
    }
}
