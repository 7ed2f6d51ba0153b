//! [`Gnc`]: graduated non-convexity with the truncated-least-squares or
//! Geman–McClure surrogate (Yang, Antonante, Tzoumas & Carlone 2020, "Graduated
//! non-convexity for robust spatial perception: from non-minimal solvers to global
//! outlier rejection", IEEE RA-L 5(2), arXiv 1909.08605).
//!
//! A robust cost with a non-convex loss has many local minima; GNC starts from a
//! convex surrogate of it (controlled by `μ`) and deforms the surrogate step by step
//! into the real loss, following the minimum. Each step is a weighted least-squares
//! fit (the Kabsch kernel: the *non-minimal solver* of the paper) with weights in
//! closed form, by Black–Rangarajan duality. (The input is checked with
//! [`Diagnostics::prefit_robust`](framereg_core::Diagnostics::prefit_robust): a few
//! far points that make the set look collinear are a warning, and get rejected.)
//! With noise bound `c̄` (the largest
//! residual of an inlier, the data's unit) and residuals `rᵢ`:
//!
//! **Truncated least squares** (TLS, `ρ(r) = min(r², c̄²)`; the paper's Eq. 13–14
//! and TEASER++'s `GNCTLSRotationSolver`):
//! - `μ₀ = c̄² / (2 r²_max − c̄²)` from the start (the least-squares fit of
//!   every pair; with the noise bound from the data, the fit that gave it, and
//!   `r_max` at most [`START_CAP`] `c̄`) (when `μ₀ ≤ 0` every
//!   residual is already within `c̄/√2`: the least-squares fit is returned);
//! - `wᵢ = 1` when `rᵢ² ≤ μ/(μ+1) c̄²`, `wᵢ = 0` when `rᵢ² ≥ (μ+1)/μ c̄²`, else
//!   `wᵢ = c̄ √(μ(μ+1)) / rᵢ − μ`;
//! - `μ ← 1.4 μ` (the paper's and TEASER++'s factor) after every step.
//!
//! **Geman–McClure** (GM, `ρ(r) = c̄² r² / (c̄² + r²)`; Eq. 11–12, and GTSAM's
//! `GncOptimizer`):
//! - `μ₀ = 2 r²_max / c̄²`;
//! - `wᵢ = (μ c̄² / (rᵢ² + μ c̄²))²`;
//! - `μ ← max(1, μ / 1.4)`: the surrogate is the real GM loss once `μ = 1`.
//!
//! The iteration stops when the cost `Σ wᵢ rᵢ²` changes by less than
//! [`GncParams::cost_tolerance`] `· c̄²` (TEASER++'s test, made unit-free), or, for
//! TLS, when every weight is within [`GncParams::weight_tolerance`] of 0 or 1
//! (GTSAM's test), or, for GM, once `μ = 1` and the cost has settled. Not
//! stopping within [`GncParams::max_iterations`] is
//! [`RegistrationError::NotConverged`] with the last estimate inside.
//!
//! **The noise bound** is the one given ([`GncParams::noise_bound`]; one of a
//! tenth of the points' spread or more gets a warning), else taken from the
//! data: ten robust σ from the best minimal-sample fits ([`scale`](super::scale),
//! which says why ten and not a Gaussian quantile). `diagnostics.extra` reports
//! it as `noise_bound` and `threshold`, and σ as `robust_scale`. After the fit,
//! a fit that rests on a handful of pairs, or a least-squares fit of all pairs
//! that wants a reflection, is warned about
//! ([`contradiction`](super::contradiction)).
//!
//! A pair is an inlier when its final weight is at least 0.5 (TEASER++'s rule);
//! the returned transform is the (weighted) least-squares refit on the inliers,
//! so that it is exactly the fit an oracle would compute on the same set, and the
//! result's `weights` are the final GNC weights.

use framereg_core::{
    Estimator, Fit, IterationReport, MethodReport, PrefitPolicy, Problem, Registration,
    RegistrationError, Termination, estimate_by_fit,
};
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::solver::{PreparedPairs, WeightedSolver};

use super::common::{
    base_weight, fit_in_scaled_lengths, inlier_scale, require_at_least, require_positive,
    require_rigid, with_unitless_weights,
};
use super::contradiction::{contradiction, threshold_near_spread};
use super::prune::{CliquePruning, Prune, fit_pruned};
use super::scale::{data_scale, source_rms_spread};
use crate::kabsch::fit_moments;
use crate::parallel::{Parallelism, accumulate_moments_with};

/// The registry name of [`Gnc`].
pub const NAME: &str = "gnc";

/// From the data's own robust start ([`GncParams::noise_bound`] `None`), the
/// largest residual μ₀ is computed from is at most this many noise bounds.
pub const START_CAP: f64 = 1000.0;

/// The robust loss GNC anneals towards.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Surrogate {
    /// Truncated least squares: a pair is either in (quadratic) or out (constant
    /// cost `c̄²`). The default; the weights end binary.
    #[default]
    Tls,
    /// Geman–McClure: smooth and redescending; the weights stay fractional.
    #[serde(rename = "gm", alias = "geman-mcclure")]
    Gm,
}

/// The parameters of [`Gnc`], each with its unit and default.
///
/// ```
/// use framereg_estimators::robust::{GncParams, Surrogate};
/// let params = GncParams::default().with_noise_bound(0.5).with_surrogate(Surrogate::Gm);
/// assert_eq!((params.noise_bound, params.mu_factor), (Some(0.5), 1.4));
/// assert_eq!(GncParams::default().noise_bound, None); // from the data
/// assert!(params.validate().is_ok());
/// assert!(GncParams::default().with_mu_factor(1.0).validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GncParams {
    /// `c̄`, the largest residual of an inlier (the data's unit, > 0). `None`
    /// (the default) takes it from the data: ten robust σ
    /// ([`scale`](super::scale)).
    pub noise_bound: Option<f64>,
    /// The loss annealed towards. Default [`Surrogate::Tls`].
    pub surrogate: Surrogate,
    /// The factor `μ` changes by per step (> 1; TLS multiplies, GM divides).
    /// Default 1.4 (Yang et al. 2020; TEASER++; GTSAM).
    pub mu_factor: f64,
    /// The most steps (≥ 1). Default 100 (TEASER++'s and GTSAM's).
    pub max_iterations: usize,
    /// Stop when the cost `Σ wᵢ rᵢ²` changes by less than this times `c̄²`
    /// (unit-free, > 0). Default 1e-6.
    pub cost_tolerance: f64,
    /// TLS: stop when every weight is within this of 0 or 1 (in (0, 0.5)).
    /// Default 1e-4 (GTSAM's `weightsTol`).
    pub weight_tolerance: f64,
}

impl Default for GncParams {
    fn default() -> Self {
        Self {
            noise_bound: None,
            surrogate: Surrogate::Tls,
            mu_factor: 1.4,
            max_iterations: 100,
            cost_tolerance: 1e-6,
            weight_tolerance: 1e-4,
        }
    }
}

impl GncParams {
    /// The same parameters with another [`noise_bound`](Self::noise_bound).
    #[must_use]
    pub fn with_noise_bound(mut self, noise_bound: f64) -> Self {
        self.noise_bound = Some(noise_bound);
        self
    }

    /// The same parameters with the noise bound taken from the data (the
    /// default).
    #[must_use]
    pub fn with_noise_bound_from_data(mut self) -> Self {
        self.noise_bound = None;
        self
    }

    /// The same parameters with another [`surrogate`](Self::surrogate).
    #[must_use]
    pub fn with_surrogate(mut self, surrogate: Surrogate) -> Self {
        self.surrogate = surrogate;
        self
    }

    /// The same parameters with another [`mu_factor`](Self::mu_factor).
    #[must_use]
    pub fn with_mu_factor(mut self, mu_factor: f64) -> Self {
        self.mu_factor = mu_factor;
        self
    }

    /// The same parameters with another [`max_iterations`](Self::max_iterations).
    #[must_use]
    pub fn with_max_iterations(mut self, max_iterations: usize) -> Self {
        self.max_iterations = max_iterations;
        self
    }

    /// The same parameters with another [`cost_tolerance`](Self::cost_tolerance).
    #[must_use]
    pub fn with_cost_tolerance(mut self, cost_tolerance: f64) -> Self {
        self.cost_tolerance = cost_tolerance;
        self
    }

    /// The same parameters with another [`weight_tolerance`](Self::weight_tolerance).
    #[must_use]
    pub fn with_weight_tolerance(mut self, weight_tolerance: f64) -> Self {
        self.weight_tolerance = weight_tolerance;
        self
    }

    /// Checks every range.
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), RegistrationError> {
        if let Some(noise_bound) = self.noise_bound {
            require_positive("noise-bound", noise_bound, "the data's length unit")?;
        }
        if !(self.mu_factor > 1.0 && self.mu_factor.is_finite()) {
            return Err(RegistrationError::invalid_parameter(
                "mu-factor",
                format!("must be a finite number > 1, got {}", self.mu_factor),
            ));
        }
        require_at_least("max-iterations", self.max_iterations, 1)?;
        require_positive("cost-tolerance", self.cost_tolerance, "unit-free")?;
        if !(self.weight_tolerance > 0.0 && self.weight_tolerance < 0.5) {
            return Err(RegistrationError::invalid_parameter(
                "weight-tolerance",
                format!("must be in (0, 0.5), got {}", self.weight_tolerance),
            ));
        }
        Ok(())
    }
}

/// Graduated non-convexity (Yang, Antonante, Tzoumas & Carlone 2020) around the
/// weighted Kabsch fit; see the [module docs](self).
///
/// ```
/// use framereg_core::{Estimator, Isometry3, Point3, PointPair, Problem, Vector3};
/// use framereg_estimators::robust::{Gnc, GncParams};
/// let truth = Isometry3::new(Vector3::new(-50.0, 300.0, 12.0), Vector3::new(0.4, 0.0, -0.2));
/// let mut pairs: Vec<PointPair> = (0..50)
///     .map(|i| {
///         let f = i as f64;
///         let p = Point3::new(400.0 * (0.9 * f).sin(), 250.0 * (0.4 * f).cos(), 8.0 * f);
///         PointPair::new(p, truth * p)
///     })
///     .collect();
/// for i in [3, 17, 18, 40] {
///     pairs[i].target.x += 100.0 + i as f64; // four gross outliers
/// }
/// let gnc = Gnc::new(GncParams::default().with_noise_bound(0.5))?;
/// let registration = gnc.estimate(&Problem::new(&pairs))?;
/// assert_eq!(registration.inlier_count(), 46);
/// let error = registration.target_from_source.inverse() * truth;
/// assert!(error.rotation.angle() < 1e-12 && error.translation.vector.norm() < 1e-9);
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Gnc {
    params: GncParams,
    /// The weighted least-squares solve of every iteration (default [`Kabsch`](crate::Kabsch)).
    solver: Arc<dyn WeightedSolver>,
    /// Whether the pairs are pruned by maximum clique first.
    prune: Prune,
}

impl Default for Gnc {
    fn default() -> Self {
        Self {
            params: GncParams::default(),
            solver: Arc::new(crate::Kabsch::new()),
            prune: Prune::None,
        }
    }
}

impl Gnc {
    /// The method with `params`.
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] when a parameter is out of range.
    ///
    /// ```
    /// use framereg_core::Estimator;
    /// use framereg_estimators::robust::{Gnc, GncParams, Surrogate};
    /// let gnc = Gnc::new(GncParams::default().with_surrogate(Surrogate::Gm))?;
    /// assert_eq!((gnc.name(), gnc.params().surrogate), ("gnc", Surrogate::Gm));
    /// assert!(Gnc::new(GncParams::default().with_noise_bound(f64::NAN)).is_err());
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn new(params: GncParams) -> Result<Self, RegistrationError> {
        params.validate()?;
        Ok(Self {
            params,
            ..Self::default()
        })
    }

    /// The same method with another weighted solver for its iterations and the
    /// final refit on the inliers; it must be rigid. The start is
    /// the least-squares Kabsch fit of every pair either way.
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] when the solver estimates a scale.
    ///
    /// ```
    /// use std::sync::Arc;
    /// use framereg_estimators::{Horn, Umeyama, robust::Gnc};
    /// let method = Gnc::default().with_solver(Arc::new(Horn::new()))?;
    /// assert_eq!(method.solver().name(), "horn");
    /// assert!(Gnc::default().with_solver(Arc::new(Umeyama::new())).is_err());
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn with_solver(
        mut self,
        solver: Arc<dyn WeightedSolver>,
    ) -> Result<Self, RegistrationError> {
        require_rigid("solver", solver.name(), solver.estimates_scale(), "gnc")?;
        self.solver = solver;
        Ok(self)
    }

    /// The weighted solver of the iterations.
    pub fn solver(&self) -> &dyn WeightedSolver {
        self.solver.as_ref()
    }

    /// The same method run on the maximum clique of the consistency graph
    /// ([`Prune::Clique`], the noise bound from the data; see
    /// [`prune`](super::prune)), or on every pair ([`Prune::None`], the default).
    ///
    /// ```
    /// use framereg_estimators::robust::{Gnc, Prune};
    /// let method = Gnc::default().with_prune(Prune::Clique);
    /// assert_eq!(method.prune(), Prune::Clique);
    /// ```
    #[must_use]
    pub fn with_prune(mut self, prune: Prune) -> Self {
        self.prune = prune;
        self
    }

    /// Whether the pairs are pruned first.
    pub fn prune(&self) -> Prune {
        self.prune
    }

    /// The parameters.
    pub fn params(&self) -> &GncParams {
        &self.params
    }
}

/// The TLS weight of a squared residual under `μ` (Yang et al. 2020, Eq. 14);
/// [`weigh`] computes it branch-free.
#[cfg(test)]
fn tls_weight(r2: f64, mu: f64, c2: f64) -> f64 {
    if r2 <= mu / (mu + 1.0) * c2 {
        1.0
    } else if r2 >= (mu + 1.0) / mu * c2 {
        0.0
    } else {
        ((c2 * mu * (mu + 1.0) / r2).sqrt() - mu).clamp(0.0, 1.0)
    }
}

/// The GM weight of a squared residual under `μ` (Yang et al. 2020, Eq. 12).
#[cfg(test)]
fn gm_weight(r2: f64, mu: f64, c2: f64) -> f64 {
    let d = mu * c2 / (r2 + mu * c2);
    d * d
}

/// What one weighting pass gathers.
struct Pass {
    /// `Σ wᵢ rᵢ²` (with the problem's weights).
    cost: f64,
    /// Weights strictly between `tolerance` and `1 − tolerance`.
    undecided: usize,
    /// Weights of at least `1 − tolerance`.
    ones: usize,
}

/// Weighs every pair by `weight(rᵢ²)` (0 for pairs of zero base weight), writing
/// the GNC weights and the fit weights (times the base weights), in one loop
/// without branches.
#[inline(always)]
fn weigh(
    r2: &[f64],
    base: &[f64],
    tolerance: f64,
    gnc_weights: &mut [f64],
    fit_weights: &mut [f64],
    weight: impl Fn(f64) -> f64,
) -> Pass {
    let n = r2.len();
    let (base, gnc_weights, fit_weights) =
        (&base[..n], &mut gnc_weights[..n], &mut fit_weights[..n]);
    let mut cost = 0.0;
    let mut undecided = 0;
    let mut ones = 0;
    for i in 0..n {
        let w = if base[i] > 0.0 { weight(r2[i]) } else { 0.0 };
        let fit_weight = w * base[i];
        cost += fit_weight * r2[i];
        undecided += usize::from(w > tolerance && w < 1.0 - tolerance);
        ones += usize::from(w >= 1.0 - tolerance);
        gnc_weights[i] = w;
        fit_weights[i] = fit_weight;
    }
    Pass {
        cost,
        undecided,
        ones,
    }
}

impl Estimator for Gnc {
    fn name(&self) -> &str {
        NAME
    }

    fn min_pairs(&self) -> usize {
        3
    }

    fn prefit_policy(&self) -> PrefitPolicy {
        PrefitPolicy::Robust
    }

    fn fit(&self, problem: &Problem<'_>) -> Result<Fit, RegistrationError> {
        if self.prune == Prune::Clique {
            let unpruned = Self {
                prune: Prune::None,
                ..self.clone()
            };
            return fit_pruned(&CliquePruning::default(), problem, &[], |pruned| {
                unpruned.fit(pruned)
            });
        }
        // Scaled lengths (common::fit_in_scaled_lengths): a given noise bound is
        // scaled with the coordinates.
        // Its weights are the GNC weights, in [0, 1].
        fit_in_scaled_lengths(problem, self.min_pairs(), true, |scaled, length| {
            if length == 1.0 {
                return self.fit_as_given(scaled);
            }
            let params = GncParams {
                noise_bound: self.params.noise_bound.map(|bound| bound * length),
                ..self.params
            };
            Self {
                params,
                ..self.clone()
            }
            .fit_as_given(scaled)
        })
    }

    fn estimate(&self, problem: &Problem<'_>) -> Result<Registration, RegistrationError> {
        with_unitless_weights(problem, estimate_by_fit(self, problem))
    }
}

impl Gnc {
    /// [`Estimator::fit`] on the problem as given (no pruning, no scaling).
    fn fit_as_given(&self, problem: &Problem<'_>) -> Result<Fit, RegistrationError> {
        let params = &self.params;
        problem.validate(self.min_pairs())?;
        let pairs = problem.pairs();
        let weights = problem.weights();
        let n = pairs.len();
        let moments = accumulate_moments_with(pairs, weights, Parallelism::Auto);
        let usable: Vec<usize> = (0..n).filter(|&i| base_weight(weights, i) > 0.0).collect();
        let mut warnings = Vec::new();
        let (noise_bound, robust_scale, robust_start) = match params.noise_bound {
            Some(bound) => {
                let spread = source_rms_spread(pairs, &usable);
                warnings.extend(threshold_near_spread("noise-bound", bound, spread));
                (bound, None, None)
            }
            None => {
                let found = data_scale(pairs, weights, problem.seed(), 0.999, 10_000, 5000)?;
                (found.threshold, Some(found.sigma), Some(found.model))
            }
        };
        let c2 = noise_bound * noise_bound;
        let counts = |i: usize| base_weight(weights, i) > 0.0;

        // The least-squares start and μ₀.
        let start = fit_moments(&moments);
        let mut current = robust_start.unwrap_or(start.target_from_source);
        let prepared = PreparedPairs::new(pairs, weights);
        let base: Vec<f64> = (0..n).map(|i| base_weight(weights, i)).collect();
        let mut r2 = Vec::with_capacity(n);
        prepared.centred.squared_residuals(&current, &mut r2);
        let r2_max = (0..n)
            .filter(|&i| counts(i))
            .map(|i| r2[i])
            .fold(0.0, f64::max);
        // From the robust start, residuals beyond START_CAP c̄ are outliers under
        // every surrogate the annealing passes through: they start at weight 0
        // rather than pinning μ₀ near 0 (a blunder at 1e9 among points a metre
        // apart gave μ₀ = 1e-32, and a hundred steps of 1.4 never decided a
        // weight).
        let r2_max = if robust_start.is_some() {
            r2_max.min(START_CAP * START_CAP * c2)
        } else {
            r2_max
        };
        let mut fit_weights = vec![0.0; n];
        let mut mu = match params.surrogate {
            Surrogate::Tls => c2 / (2.0 * r2_max - c2),
            Surrogate::Gm => 2.0 * r2_max / c2,
        };
        let mut gnc_weights: Vec<f64> = (0..n).map(|i| if counts(i) { 1.0 } else { 0.0 }).collect();
        let mut iterations = 0;
        let mut converged = false;
        let mut termination = String::new();
        let mut stop = Termination::IterationCap;
        let all_within = match params.surrogate {
            Surrogate::Tls => !(mu > 0.0 && mu.is_finite()),
            Surrogate::Gm => 2.0 * r2_max <= c2,
        };
        if all_within {
            converged = true;
            stop = Termination::AlreadyOptimal;
            termination =
                "every residual of the least-squares fit is within noise_bound/sqrt(2)".into();
        }
        let tolerance = params.weight_tolerance;
        let mut previous_cost = f64::INFINITY;
        while !converged && iterations < params.max_iterations {
            // Residuals of the current estimate, their weights under μ, the
            // weighted cost, and the next fit: three tight loops over the pairs.
            prepared.centred.squared_residuals(&current, &mut r2);
            let pass = match params.surrogate {
                Surrogate::Tls => {
                    let k = c2 * mu * (mu + 1.0);
                    // The piecewise weight of `tls_weight`, branch-free: the root is
                    // ≥ 1 inside the band and ≤ 0 beyond it.
                    weigh(
                        &r2,
                        &base,
                        tolerance,
                        &mut gnc_weights,
                        &mut fit_weights,
                        |r2| ((k / r2).sqrt() - mu).clamp(0.0, 1.0),
                    )
                }
                Surrogate::Gm => {
                    let k = mu * c2;
                    weigh(
                        &r2,
                        &base,
                        tolerance,
                        &mut gnc_weights,
                        &mut fit_weights,
                        |r2| {
                            let d = k / (r2 + k);
                            d * d
                        },
                    )
                }
            };
            let Pass {
                cost,
                undecided,
                ones,
            } = pass;
            let Some(fit) = self.solver.solve_prepared(&prepared, &fit_weights) else {
                let positive = fit_weights.iter().filter(|&&w| w > 0.0).count();
                return Err(RegistrationError::NoConsensus {
                    best_inliers: positive,
                    required: 3,
                });
            };
            iterations += 1;
            current = fit.target_from_source;
            let cost_settled = (cost - previous_cost).abs() < params.cost_tolerance * c2;
            previous_cost = cost;
            match params.surrogate {
                Surrogate::Tls => {
                    // Binary, with at least a minimal set of confirmed inliers (at a
                    // tiny μ every weight is near 0, which is not a decision).
                    if cost_settled && ones >= 3 {
                        converged = true;
                        stop = Termination::Converged;
                        termination = format!("cost settled at mu = {mu:.4e}");
                    } else if undecided == 0 && ones >= 3 {
                        converged = true;
                        stop = Termination::Converged;
                        termination = format!("weights binary at mu = {mu:.4e}");
                    }
                    mu *= params.mu_factor;
                }
                Surrogate::Gm => {
                    if mu <= 1.0 && cost_settled {
                        converged = true;
                        stop = Termination::Converged;
                        termination = "mu = 1 and the cost settled".into();
                    }
                    mu = (mu / params.mu_factor).max(1.0);
                }
            }
        }
        if !converged {
            termination = format!(
                "max_iterations {} reached at mu = {mu:.4e}",
                params.max_iterations
            );
        }

        // Inliers: final weight ≥ 0.5; the transform: the least-squares refit on them.
        let mask: Vec<bool> = gnc_weights.iter().map(|&w| w >= 0.5).collect();
        let refit_weights: Vec<f64> = (0..n)
            .map(|i| {
                if mask[i] {
                    base_weight(weights, i)
                } else {
                    0.0
                }
            })
            .collect();
        let mut reflection = start.rotation.reflection();
        if iterations > 0 {
            match self.solver.solve_weighted(pairs, Some(&refit_weights)) {
                Some(fit) => {
                    current = fit.target_from_source;
                    reflection = fit.reflection;
                }
                // Stopped early with too few decided inliers: the best estimate is
                // the last weighted fit, returned inside the error below.
                None if !converged => {}
                None => {
                    let inliers = mask.iter().filter(|&&inlier| inlier).count();
                    return Err(RegistrationError::NoConsensus {
                        best_inliers: inliers,
                        required: 3,
                    });
                }
            }
        }
        let inliers = mask.iter().filter(|&&inlier| inlier).count();
        warnings.extend(contradiction(
            inliers,
            usable.len(),
            start.rotation.reflection(),
            reflection,
        ));
        let report = IterationReport::new(stop, termination, iterations)
            .with_inliers(inliers)
            .with_extra("noise_bound", noise_bound)
            .with_extra("threshold", noise_bound)
            .with_extra(
                "robust_scale",
                robust_scale.unwrap_or_else(|| inlier_scale(&current, pairs, &mask)),
            )
            .with_extra(
                "threshold_from_data",
                f64::from(u8::from(params.noise_bound.is_none())),
            );
        let report = if mu.is_finite() && mu > 0.0 {
            report.with_extra("final_mu", mu)
        } else {
            report
        };
        let fit = Fit::new(current, 1.0)
            .with_reflection(reflection)
            .with_report(MethodReport::Iterative(report))
            .with_inliers(mask)
            .with_weights(gnc_weights)
            .with_moments(moments);
        Ok(warnings.into_iter().fold(fit, Fit::with_warning))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tls_weights_are_continuous_at_the_band_edges() {
        let (mu, c2) = (2.0, 1.0);
        let inner = mu / (mu + 1.0) * c2;
        let outer = (mu + 1.0) / mu * c2;
        assert!((tls_weight(inner * (1.0 + 1e-12), mu, c2) - 1.0).abs() < 1e-9);
        assert!(tls_weight(outer * (1.0 - 1e-12), mu, c2).abs() < 1e-9);
        assert_eq!(gm_weight(0.0, 3.0, 1.0), 1.0);
        // The branch-free form of `weigh` agrees with the piecewise one.
        for mu in [1e-6, 0.3, 2.0, 50.0] {
            let k = c2 * mu * (mu + 1.0);
            for step in 0..=400 {
                let r2 = step as f64 * 0.01;
                let branch_free = ((k / r2).sqrt() - mu).clamp(0.0, 1.0);
                assert!(
                    (branch_free - tls_weight(r2, mu, c2)).abs() < 1e-12,
                    "{mu} {r2}"
                );
            }
        }
    }
}
