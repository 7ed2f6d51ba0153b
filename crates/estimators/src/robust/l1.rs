//! [`L1`]: the rigid fit that minimises the sum of distances.
//!
//! ```text
//! minimise over R ∈ SO(3), t:   Σᵢ wᵢ |R pᵢ + t − qᵢ|
//! ```
//!
//! The least-absolute-deviations fit of the residual *norms* (a geometric median
//! over transforms): robust to a minority of gross outliers, whose pull is bounded
//! by their weight rather than growing with their distance. It is solved by the
//! same linearised-rotation cone programs as [`Minimax`](super::Minimax)
//! ([`socp`](super::socp)), from the Kabsch solution, and so gives an independent
//! check of [`Irls`](super::Irls) with [`Kernel::L1`](super::Kernel::L1), which
//! reaches the same optimum by reweighting.
//!
//! The result's `weights` are the reweighting that makes the L1 optimum a weighted
//! least-squares fit, `wᵢ / max(rᵢ, ε)`, scaled so that the largest is 1: pairs far
//! from the fit have small weights. Every pair with a positive weight is an inlier.
//!
//! Size limit: at most [`MAX_PAIRS`](super::socp::MAX_PAIRS) pairs (50 000);
//! more is [`RegistrationError::TooManyPairs`], before any work is done.

use framereg_core::metrics::residuals;
use framereg_core::{Estimator, Fit, MethodReport, Problem, RegistrationError};
use serde::{Deserialize, Serialize};

use super::common::base_weight;
use super::socp::{Objective, Refined, SocpParams, refine_problem};

/// The registry name of [`L1`].
pub const NAME: &str = "l1";

/// The rigid fit minimising the sum of (weighted) residual distances; see the
/// [module docs](self).
///
/// ```
/// use framereg_core::{Estimator, Isometry3, Point3, PointPair, Problem, Vector3};
/// use framereg_estimators::robust::L1;
/// let truth = Isometry3::new(Vector3::new(0.0, 40.0, 0.0), Vector3::new(0.2, 0.1, 0.0));
/// let mut pairs: Vec<PointPair> = (0..20)
///     .map(|i| {
///         let f = i as f64;
///         let p = Point3::new(150.0 * (0.8 * f).cos(), 150.0 * (1.1 * f).sin(), 10.0 * f);
///         PointPair::new(p, truth * p)
///     })
///     .collect();
/// pairs[5].target.z += 60.0; // one gross outlier
/// let registration = L1::default().estimate(&Problem::new(&pairs))?;
/// let error = registration.target_from_source.inverse() * truth;
/// assert!(error.translation.vector.norm() < 1e-3);
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct L1 {
    params: SocpParams,
}

impl L1 {
    /// The method with `params`.
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] when a parameter is out of range.
    ///
    /// ```
    /// use framereg_core::Estimator;
    /// use framereg_estimators::robust::{L1, SocpParams};
    /// let l1 = L1::new(SocpParams::default().with_tolerance(1e-7))?;
    /// assert_eq!((l1.name(), l1.params().tolerance), ("l1", 1e-7));
    /// assert!(L1::new(SocpParams::default().with_tolerance(-1.0)).is_err());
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

impl Estimator for L1 {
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
            source_spread,
        } = refine_problem(problem, self.min_pairs(), Objective::Sum, &self.params)?;
        let (pairs, weights) = (problem.pairs(), problem.weights());
        let floor = source_spread * 1e-9;
        let report = report
            .with_extra("mean_residual", outcome.objective)
            .with_extra("least_squares_mean_residual", outcome.start_objective);
        // The IRLS weights whose weighted least squares has this fit as its fixed
        // point: wᵢ / ‖eᵢ‖, scaled to a largest weight of 1.
        let mut reweighting: Vec<f64> = residuals(&fit.target_from_source, 1.0, pairs)
            .iter()
            .enumerate()
            .map(|(i, &r)| base_weight(weights, i) / r.max(floor))
            .collect();
        let largest = reweighting.iter().copied().fold(0.0, f64::max);
        if largest > 0.0 {
            reweighting.iter_mut().for_each(|w| *w /= largest);
        }
        Ok(fit
            .with_report(MethodReport::Iterative(report))
            .with_inliers(mask)
            .with_weights(reweighting))
    }
}
