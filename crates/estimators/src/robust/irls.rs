//! [`Irls`]: M-estimation of a rigid registration by iteratively reweighted least
//! squares.
//!
//! Minimises `Σ wᵢ ρ(rᵢ / s)` over rigid transforms, for a robust [`Kernel`] `ρ`,
//! residuals `rᵢ = |R pᵢ + t − qᵢ|`, the problem's weights `wᵢ` and a scale `s`
//! (Huber 1981, *Robust Statistics*, §7.8; Holland & Welsch 1977): from a start
//! (the problem's initial guess, else [`Kabsch`](crate::Kabsch) on every pair), each
//! iteration
//!
//! 1. computes the residuals of the current estimate and the scale `s` (the
//!    normalised median residual, re-estimated every iteration, or fixed:
//!    [`Scale`]);
//! 2. weights pair `i` by `wᵢ · w(rᵢ / s)` (the kernel's IRLS weight);
//! 3. solves the weighted least-squares problem in closed form (the Kabsch kernel);
//!
//! and stops when the estimate moves less than [`IrlsParams::tolerance`] (the
//! rotation angle in radians plus the displacement of the source centroid over the
//! source's RMS spread, so unit-free). With a fixed scale every step lowers the
//! robust cost (IRLS is a majorise–minimise method for these kernels); with the
//! median scale the scale follows the fit and convergence is observed, not
//! guaranteed. Not converging within [`IrlsParams::max_iterations`] is
//! [`RegistrationError::NotConverged`] with the last estimate inside. The input
//! is checked with [`Diagnostics::prefit_robust`](framereg_core::Diagnostics::prefit_robust): a few far points that make the
//! set look collinear are a warning, and get rejected.
//!
//! Convex kernels (Huber, L1) have one minimum; redescending ones (Cauchy,
//! Geman–McClure, Tukey, Welsch) reject gross outliers entirely but need a start
//! in the basin of the right minimum: from the least-squares start that holds up
//! to roughly a third of gross outliers (the accuracy table of the
//! `robust_outliers` example: Cauchy, Geman–McClure, Tukey and Welsch hold at
//! 30 % and fail at 50 %; L1 holds to 80 %).
//!
//! The result's `weights` are the kernel weights `w(rᵢ / s)` at the M-estimate
//! (in `[0, 1]` except for L1, whose weight `1/u` is not bounded), and its inlier
//! mask holds the pairs with `rᵢ ≤ inlier_bound · s`: by default ten scales, not
//! a Gaussian quantile, because real inlier errors are heavy-tailed (see
//! [`scale`](super::scale) for the measurements behind ten).
//!
//! **The reweighted least-squares step** ([`IrlsParams::refit`], on by
//! default): the returned transform is the (weighted) least-squares fit of the
//! pairs in the mask, the "reweighted least squares" that Rousseeuw & Leroy
//! (1987, *Robust Regression and Outlier Detection*, §1.2 and §5.1) put after a
//! robust fit. A redescending kernel also down-weights the good pairs of a
//! heavy tail, and the M-estimate then differs from the fit of every inlier
//! (1.2e-4 rad on fr2_desk ORB-SLAM with a tenth of its pairs displaced); the
//! refit is that fit. With `refit = false` the M-estimate is returned.
//! `diagnostics.extra` reports `robust_scale` (`s`) and `threshold`
//! (`inlier_bound · s`); a fit that rests on a handful of pairs, or a
//! least-squares fit of all pairs that wants a reflection, is warned about
//! ([`contradiction`](super::contradiction)), as is a fixed scale whose
//! threshold is a tenth of the points' spread or more.

use framereg_core::{
    Estimator, Fit, Isometry3, IterationReport, MethodReport, PointPair, PrefitPolicy, Problem,
    Registration, RegistrationError, Termination, estimate_by_fit,
};
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::solver::{PreparedPairs, WeightedSolver};

use super::common::{
    base_weight, fit_in_scaled_lengths, geometries_judged, motion, require_at_least,
    require_positive, require_rigid, with_unitless_weights,
};
use super::contradiction::{contradiction, threshold_near_spread};
use super::kernels::Kernel;
use super::prune::{CliquePruning, Prune, fit_pruned};
use super::scale::THRESHOLD_PER_SIGMA;
use super::scoring::CompactModel;
use crate::kabsch::fit_moments;
use crate::parallel::{Parallelism, accumulate_moments_with};

/// The weights IRLS reports are its kernel's, in `[0, 1]`: they do not scale
/// with the problem's weights.
const UNITLESS: bool = true;

/// The registry name of [`Irls`].
pub const NAME: &str = "irls";

/// The median of the χ distribution with three degrees of freedom: the median
/// residual norm of isotropic Gaussian noise of per-axis deviation 1
/// (`√(χ²₃ median) = √2.365974`). Dividing the median residual by it estimates the
/// per-axis deviation σ, as dividing a 1-D median absolute deviation by 0.6745
/// does (Huber 1981, §5.1).
pub const MEDIAN_RESIDUAL_PER_SIGMA: f64 = 1.538_172;

/// How the scale `s` of the residuals is found.
///
/// ```
/// use framereg_estimators::robust::Scale;
/// assert_eq!("mad".parse::<Scale>()?, Scale::Mad);
/// assert_eq!("0.25".parse::<Scale>()?, Scale::Fixed(0.25));
/// assert!("-1".parse::<Scale>().is_err());
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scale {
    /// The median residual over [`MEDIAN_RESIDUAL_PER_SIGMA`] (a median-absolute-
    /// deviation estimate of the per-axis noise σ, robust to up to half of the
    /// pairs being outliers), re-estimated at every iteration. The default.
    #[default]
    Mad,
    /// A fixed scale (the data's length unit), e.g. the known per-axis noise.
    Fixed(f64),
}

impl std::str::FromStr for Scale {
    type Err = RegistrationError;

    /// `mad` or a positive number (the fixed scale, the data's unit).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let text = s.trim();
        if text.eq_ignore_ascii_case("mad") {
            return Ok(Scale::Mad);
        }
        match text.parse::<f64>() {
            Ok(value) if value.is_finite() && value > 0.0 => Ok(Scale::Fixed(value)),
            _ => Err(RegistrationError::invalid_parameter(
                "scale",
                format!("expected `mad` or a positive length, got `{s}`"),
            )),
        }
    }
}

/// The parameters of [`Irls`], each with its unit and default.
///
/// ```
/// use framereg_estimators::robust::{IrlsParams, Kernel, Scale};
/// let params = IrlsParams::default().with_kernel(Kernel::Tukey).with_scale(Scale::Fixed(0.1));
/// assert_eq!(params.constant(), 4.6851);
/// assert!(params.validate().is_ok());
/// assert!(IrlsParams::default().with_scale(Scale::Fixed(0.0)).validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IrlsParams {
    /// The robust loss. Default [`Kernel::Cauchy`].
    pub kernel: Kernel,
    /// The kernel's tuning constant `c` in scale units; `None` (the default) takes
    /// [`Kernel::default_constant`].
    pub kernel_constant: Option<f64>,
    /// How the scale is found. Default [`Scale::Mad`].
    pub scale: Scale,
    /// The most reweighting iterations (≥ 1). Default 100.
    pub max_iterations: usize,
    /// Convergence: the estimate moved less than this (radians plus centroid
    /// displacement over the source RMS spread; unit-free, > 0). Default 1e-10.
    pub tolerance: f64,
    /// A pair is reported as an inlier when its residual is at most this many
    /// scales (> 0). Default 10 ([`THRESHOLD_PER_SIGMA`]): heavy-tailed inlier
    /// errors reach five (`√χ²₃(0.99)` = 3.368 would cut into them; see
    /// [`scale`](super::scale)).
    pub inlier_bound: f64,
    /// Whether the transform returned is the least-squares refit on the inlier
    /// mask (Rousseeuw & Leroy's reweighted least squares) rather than the
    /// M-estimate. Default `true`.
    pub refit: bool,
}

impl Default for IrlsParams {
    fn default() -> Self {
        Self {
            kernel: Kernel::Cauchy,
            kernel_constant: None,
            scale: Scale::Mad,
            max_iterations: 100,
            tolerance: 1e-10,
            inlier_bound: THRESHOLD_PER_SIGMA,
            refit: true,
        }
    }
}

impl IrlsParams {
    /// The same parameters with another [`kernel`](Self::kernel).
    #[must_use]
    pub fn with_kernel(mut self, kernel: Kernel) -> Self {
        self.kernel = kernel;
        self
    }

    /// The same parameters with a tuning constant (scale units).
    #[must_use]
    pub fn with_kernel_constant(mut self, constant: f64) -> Self {
        self.kernel_constant = Some(constant);
        self
    }

    /// The same parameters with another [`scale`](Self::scale).
    #[must_use]
    pub fn with_scale(mut self, scale: Scale) -> Self {
        self.scale = scale;
        self
    }

    /// The same parameters with another [`max_iterations`](Self::max_iterations).
    #[must_use]
    pub fn with_max_iterations(mut self, max_iterations: usize) -> Self {
        self.max_iterations = max_iterations;
        self
    }

    /// The same parameters with another [`tolerance`](Self::tolerance).
    #[must_use]
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }

    /// The same parameters with or without the final [`refit`](Self::refit).
    #[must_use]
    pub fn with_refit(mut self, refit: bool) -> Self {
        self.refit = refit;
        self
    }

    /// The same parameters with another [`inlier_bound`](Self::inlier_bound).
    #[must_use]
    pub fn with_inlier_bound(mut self, inlier_bound: f64) -> Self {
        self.inlier_bound = inlier_bound;
        self
    }

    /// The tuning constant in use.
    pub fn constant(&self) -> f64 {
        self.kernel_constant
            .unwrap_or(self.kernel.default_constant())
    }

    /// Checks every range.
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), RegistrationError> {
        if let Some(constant) = self.kernel_constant {
            require_positive("kernel-constant", constant, "scale units")?;
        }
        if let Scale::Fixed(scale) = self.scale {
            require_positive("scale", scale, "the data's length unit")?;
        }
        require_at_least("max-iterations", self.max_iterations, 1)?;
        require_positive("tolerance", self.tolerance, "unit-free")?;
        require_positive("inlier-bound", self.inlier_bound, "scale units")?;
        Ok(())
    }
}

/// Iteratively reweighted least squares with a robust [`Kernel`] (see the [module
/// docs](self)).
///
/// ```
/// use framereg_core::{Estimator, Isometry3, Point3, PointPair, Problem, Vector3};
/// use framereg_estimators::robust::{Irls, IrlsParams, Kernel};
/// let truth = Isometry3::new(Vector3::new(100.0, 20.0, -5.0), Vector3::new(0.0, 0.3, 0.1));
/// let mut pairs: Vec<PointPair> = (0..30)
///     .map(|i| {
///         let f = i as f64;
///         let p = Point3::new(200.0 * f.sin(), 150.0 * (0.7 * f).cos(), 5.0 * f);
///         let noise = Vector3::new((3.1 * f).sin(), (5.3 * f).cos(), (7.7 * f).sin()) * 0.05;
///         PointPair::new(p, truth * p + noise)
///     })
///     .collect();
/// pairs[4].target.y += 80.0;
/// let irls = Irls::new(IrlsParams::default().with_kernel(Kernel::Tukey))?;
/// let registration = irls.estimate(&Problem::new(&pairs))?;
/// assert!(!registration.inliers.as_ref().unwrap()[4]);
/// assert!(registration.weights.as_ref().unwrap()[4] < 1e-6);
/// let error = registration.target_from_source.inverse() * truth;
/// assert!(error.rotation.angle() < 1e-3 && error.translation.vector.norm() < 0.2);
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Irls {
    params: IrlsParams,
    /// The weighted least-squares solve of every iteration (default [`Kabsch`](crate::Kabsch)).
    solver: Arc<dyn WeightedSolver>,
    /// Whether the pairs are pruned by maximum clique first.
    prune: Prune,
}

impl Default for Irls {
    fn default() -> Self {
        Self {
            params: IrlsParams::default(),
            solver: Arc::new(crate::Kabsch::new()),
            prune: Prune::None,
        }
    }
}

impl Irls {
    /// The method with `params`.
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] when a parameter is out of range.
    ///
    /// ```
    /// use framereg_core::Estimator;
    /// use framereg_estimators::robust::{Irls, IrlsParams, Kernel};
    /// let irls = Irls::new(IrlsParams::default().with_kernel(Kernel::Huber))?;
    /// assert_eq!((irls.name(), irls.params().kernel), ("irls", Kernel::Huber));
    /// assert!(Irls::new(IrlsParams::default().with_max_iterations(0)).is_err());
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn new(params: IrlsParams) -> Result<Self, RegistrationError> {
        params.validate()?;
        Ok(Self {
            params,
            ..Self::default()
        })
    }

    /// The same method with another weighted solver for its iterations; it must
    /// be rigid. The start is
    /// the least-squares Kabsch fit of every pair either way.
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] when the solver estimates a scale.
    ///
    /// ```
    /// use std::sync::Arc;
    /// use framereg_estimators::{Horn, Umeyama, robust::Irls};
    /// let method = Irls::default().with_solver(Arc::new(Horn::new()))?;
    /// assert_eq!(method.solver().name(), "horn");
    /// assert!(Irls::default().with_solver(Arc::new(Umeyama::new())).is_err());
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn with_solver(
        mut self,
        solver: Arc<dyn WeightedSolver>,
    ) -> Result<Self, RegistrationError> {
        require_rigid("solver", solver.name(), solver.estimates_scale(), "irls")?;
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
    /// use framereg_estimators::robust::{Irls, Prune};
    /// let method = Irls::default().with_prune(Prune::Clique);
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
    pub fn params(&self) -> &IrlsParams {
        &self.params
    }
}

/// The scale of `residuals` (of the pairs with a positive weight): the median
/// over [`MEDIAN_RESIDUAL_PER_SIGMA`], floored at `floor`. `scratch` is reused.
pub(crate) fn median_scale(
    residuals: &[f64],
    weights: Option<&[f64]>,
    floor: f64,
    scratch: &mut Vec<f64>,
) -> f64 {
    scratch.clear();
    scratch.extend(
        residuals
            .iter()
            .enumerate()
            .filter(|(i, _)| base_weight(weights, *i) > 0.0)
            .map(|(_, r)| *r),
    );
    if scratch.is_empty() {
        return floor;
    }
    let middle = scratch.len() / 2;
    let (_, upper, _) = scratch.select_nth_unstable_by(middle, f64::total_cmp);
    let mut median = *upper;
    if scratch.len().is_multiple_of(2) {
        let lower = scratch[..middle]
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        median = 0.5 * (median + lower);
    }
    (median / MEDIAN_RESIDUAL_PER_SIGMA).max(floor)
}

/// `|T pᵢ − qᵢ|` into `out`.
pub(crate) fn residuals_into(
    target_from_source: &Isometry3,
    pairs: &[PointPair],
    out: &mut Vec<f64>,
) {
    let model = CompactModel::new(target_from_source);
    out.clear();
    out.extend(pairs.iter().map(|p| model.squared_residual(p).sqrt()));
}

/// `out[i] = base[i] · w(residuals[i] / scale)` for the kernel, with the kernel
/// chosen once outside the loop (one tight loop per kernel).
fn kernel_weights_into(
    kernel: Kernel,
    constant: f64,
    scale: f64,
    residuals: &[f64],
    base: &[f64],
    out: &mut [f64],
) {
    #[inline(always)]
    fn fill(
        residuals: &[f64],
        base: &[f64],
        out: &mut [f64],
        scale: f64,
        weight: impl Fn(f64) -> f64,
    ) {
        let n = residuals.len();
        let (base, out) = (&base[..n], &mut out[..n]);
        let inverse = 1.0 / scale;
        for i in 0..n {
            out[i] = base[i] * weight(residuals[i] * inverse);
        }
    }
    let c = constant;
    match kernel {
        Kernel::Huber => fill(residuals, base, out, scale, |u| Kernel::Huber.weight(u, c)),
        Kernel::Cauchy => fill(residuals, base, out, scale, |u| Kernel::Cauchy.weight(u, c)),
        Kernel::GemanMcClure => fill(residuals, base, out, scale, |u| {
            Kernel::GemanMcClure.weight(u, c)
        }),
        Kernel::Tukey => fill(residuals, base, out, scale, |u| Kernel::Tukey.weight(u, c)),
        Kernel::Welsch => fill(residuals, base, out, scale, |u| Kernel::Welsch.weight(u, c)),
        Kernel::L1 => fill(residuals, base, out, scale, |u| Kernel::L1.weight(u, c)),
    }
}

impl Estimator for Irls {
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
        // Scaled lengths (common::fit_in_scaled_lengths): a fixed scale is
        // scaled with the coordinates.
        fit_in_scaled_lengths(problem, self.min_pairs(), UNITLESS, |scaled, length| {
            if length == 1.0 {
                return self.fit_as_given(scaled);
            }
            let scale = match self.params.scale {
                Scale::Fixed(scale) => Scale::Fixed(scale * length),
                Scale::Mad => Scale::Mad,
            };
            Self {
                params: IrlsParams {
                    scale,
                    ..self.params
                },
                ..self.clone()
            }
            .fit_as_given(scaled)
        })
    }

    fn estimate(&self, problem: &Problem<'_>) -> Result<Registration, RegistrationError> {
        with_unitless_weights(problem, estimate_by_fit(self, problem))
    }
}

impl Irls {
    /// [`Estimator::fit`] on the problem as given (no pruning, no scaling).
    fn fit_as_given(&self, problem: &Problem<'_>) -> Result<Fit, RegistrationError> {
        let params = &self.params;
        problem.validate(self.min_pairs())?;
        let pairs = problem.pairs();
        let weights = problem.weights();
        let moments = accumulate_moments_with(pairs, weights, Parallelism::Auto);
        // The source's spread and centroid, without any blunders that the robust
        // prefit goes past (a source typed as 1e9 would make the motion test
        // 1e5 times too lenient).
        // (Judged with floored weights: one weight of 1e300 among ones does not
        // make the other points coincident.)
        let (source, _) = geometries_judged(problem, &moments, PrefitPolicy::Robust)?;
        let spread = source.rms_spread;
        let anchor = source.centroid;
        let floor = spread * f64::EPSILON;
        let kernel = params.kernel;
        let constant = params.constant();

        let start = fit_moments(&moments);
        let mut current = problem.initial_guess().unwrap_or(start.target_from_source);
        let mut reflection = start.rotation.reflection();
        let prepared = PreparedPairs::new(pairs, weights);
        let base: Vec<f64> = (0..pairs.len()).map(|i| base_weight(weights, i)).collect();
        let mut residuals = Vec::with_capacity(pairs.len());
        let mut fit_weights = vec![0.0; pairs.len()];
        let mut scratch = Vec::with_capacity(pairs.len());
        let mut iterations = 0;
        let mut converged = false;
        let mut last_motion = f64::NAN;
        while iterations < params.max_iterations {
            // Residuals, the scale, the weights and the next fit: tight loops over
            // the pairs.
            prepared.centred.squared_residuals(&current, &mut residuals);
            residuals.iter_mut().for_each(|r| *r = r.sqrt());
            let scale = match params.scale {
                Scale::Mad => median_scale(&residuals, weights, floor, &mut scratch),
                Scale::Fixed(scale) => scale,
            };
            kernel_weights_into(kernel, constant, scale, &residuals, &base, &mut fit_weights);
            let Some(fit) = self.solver.solve_prepared(&prepared, &fit_weights) else {
                let positive = fit_weights.iter().filter(|&&w| w > 0.0).count();
                return Err(RegistrationError::NoConsensus {
                    best_inliers: positive,
                    required: 3,
                });
            };
            iterations += 1;
            last_motion = motion(&current, &fit.target_from_source, &anchor, spread);
            current = fit.target_from_source;
            reflection = fit.reflection;
            if last_motion < params.tolerance {
                converged = true;
                break;
            }
        }

        residuals_into(&current, pairs, &mut residuals);
        let scale = match params.scale {
            Scale::Mad => median_scale(&residuals, weights, floor, &mut scratch),
            Scale::Fixed(scale) => scale,
        };
        let kernel_weights: Vec<f64> = residuals
            .iter()
            .enumerate()
            .map(|(i, &r)| {
                if base_weight(weights, i) > 0.0 {
                    kernel.weight(r / scale, constant)
                } else {
                    0.0
                }
            })
            .collect();
        let mask: Vec<bool> = residuals
            .iter()
            .enumerate()
            .map(|(i, &r)| base_weight(weights, i) > 0.0 && r <= params.inlier_bound * scale)
            .collect();
        let cost: f64 = residuals
            .iter()
            .enumerate()
            .map(|(i, &r)| base_weight(weights, i) * kernel.loss(r / scale, constant))
            .sum();
        let (termination, detail) = if converged {
            (
                Termination::Converged,
                format!(
                    "estimate moved {last_motion:.3e} < tolerance {:e}",
                    params.tolerance
                ),
            )
        } else {
            (
                Termination::IterationCap,
                format!(
                    "max_iterations {} reached; last move {last_motion:.3e} (tolerance {:e})",
                    params.max_iterations, params.tolerance
                ),
            )
        };
        let inliers = mask.iter().filter(|&&inlier| inlier).count();
        let usable = (0..pairs.len())
            .filter(|&i| base_weight(weights, i) > 0.0)
            .count();
        let mut warnings = Vec::new();
        if let Scale::Fixed(fixed) = params.scale {
            warnings.extend(threshold_near_spread(
                "scale",
                params.inlier_bound * fixed,
                spread,
            ));
        }
        warnings.extend(contradiction(
            inliers,
            usable,
            start.rotation.reflection(),
            reflection,
        ));
        // Reweighted least squares (Rousseeuw & Leroy 1987): the fit of the
        // pairs in the mask.
        let mut refitted = false;
        if params.refit && inliers >= 3 {
            let refit_weights: Vec<f64> = (0..pairs.len())
                .map(|i| {
                    if mask[i] {
                        base_weight(weights, i)
                    } else {
                        0.0
                    }
                })
                .collect();
            if let Some(fit) = self.solver.solve_weighted(pairs, Some(&refit_weights)) {
                current = fit.target_from_source;
                reflection = fit.reflection;
                refitted = true;
            }
        }
        let report = IterationReport::new(termination, detail, iterations)
            .with_inliers(inliers)
            .with_extra("scale", scale)
            .with_extra("robust_scale", scale)
            .with_extra("threshold", params.inlier_bound * scale)
            .with_extra("refit", f64::from(u8::from(refitted)))
            .with_extra("kernel_constant", constant)
            .with_extra("robust_cost", cost)
            .with_extra("last_motion", last_motion);
        let fit = Fit::new(current, 1.0)
            .with_reflection(reflection)
            .with_report(MethodReport::Iterative(report))
            .with_inliers(mask)
            .with_weights(kernel_weights)
            .with_moments(moments);
        Ok(warnings.into_iter().fold(fit, Fit::with_warning))
    }
}
