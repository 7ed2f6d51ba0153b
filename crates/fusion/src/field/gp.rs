//! [`GaussianProcess`]: Gaussian-process regression of a 3-D vector field, with
//! predictive variance.
//!
//! The three components of the field share one kernel and are independent given
//! it (C. E. Rasmussen & C. K. I. Williams, *Gaussian Processes for Machine
//! Learning*, MIT Press 2006, Ch. 2; Alg. 2.1 for the computation):
//!
//! ```text
//! K = σ_f² C(ℓ) + σ_n² I,   Cᵢⱼ = k(‖xᵢ − xⱼ‖)/σ_f²      (n × n, Cholesky K = L Lᵀ)
//! α = K⁻¹ (Y − ȳ)                                            (n × 3)
//! mean   μ(x*) = ȳ + Σᵢ k(x*, xᵢ) αᵢ
//! var    σ²(x*) = σ_f² − vᵀv,   v = L⁻¹ k*                   (latent; add σ_n² for a new observation)
//! ```
//!
//! # Hyper-parameters
//! `ℓ`, `σ_f²` and `σ_n²` are given ([`Hyperparameters::Fixed`]) or chosen
//! ([`Hyperparameters::Optimized`]) by maximising either
//! - the **marginal likelihood** (R&W Eq. 5.8):
//!   `ln p(Y) = −½ Σ_d y_dᵀ K⁻¹ y_d − (3/2) ln|K| − (3n/2) ln 2π`, or
//! - the closed-form **leave-one-out** predictive likelihood (R&W Eqs. 5.10–5.12):
//!   `μ₋ᵢ = yᵢ − [K⁻¹y]ᵢ/[K⁻¹]ᵢᵢ`, `σ²₋ᵢ = 1/[K⁻¹]ᵢᵢ`, `Σᵢ ln N(yᵢ; μ₋ᵢ, σ²₋ᵢ)`,
//!
//! over `ln(ℓ/s)` (s the RMS spread of the inputs) and the noise ratio
//! `ln(σ_n²/σ_f²)`, with `σ_f²` profiled out in closed form (both objectives are
//! scale-equivariant in it). The search is a 6 × 5 grid then Nelder–Mead (Nelder
//! & Mead 1965) on a seeded subset of at most `max_points` inputs —
//! the hyper-parameters are intensive, so a few hundred points pin them down at a
//! fraction of the cost — and the final fit uses every point.
//!
//! # Conditioning
//! A kernel matrix that is not numerically positive definite (duplicated inputs,
//! a long length scale with tiny noise) — a Cholesky that fails, or a pivot `Lᵢᵢ²`
//! below 10⁻¹⁴ of the largest diagonal entry — gets a diagonal jitter of 10⁻¹²,
//! 10⁻¹¹, … up to 10⁻⁵ of that entry (`σ_f² + σ_n²`), the first that factorises
//! well, and a [`Warning::Jitter`] — never a panic. Beyond
//! that the fit fails with [`FusionError::Singular`]. The factorisations are
//! sequential faer calls; rayon parallelises the kernel evaluations and the
//! queries instead (see the `dense` module's note on why).

use std::sync::OnceLock;

use faer::Mat;
use framereg_core::{DEFAULT_SEED, Point3, Vector3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::dense::{
    cholesky, cholesky_solve, cholesky_with_jitter, inverse_diagonal, log_determinant, solve_lower,
    symmetric_matrix,
};
use super::kernel::KernelKind;
use super::search::minimise;
use super::{VectorField, check_training_data};
use crate::error::FusionError;
use crate::points::{rms_spread, seeded_subset};
use crate::warning::Warning;

/// Queries per block in the batched variance computation.
const VARIANCE_BLOCK: usize = 256;

/// The three hyper-parameters of the process.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GpHyperparameters {
    /// The length scale `ℓ` (source length unit).
    pub length_scale: f64,
    /// The signal variance `σ_f²` (target length unit squared).
    pub signal_variance: f64,
    /// The noise variance `σ_n²` (target length unit squared).
    pub noise_variance: f64,
}

impl GpHyperparameters {
    /// Hyper-parameters from their values.
    ///
    /// ```
    /// use framereg_fusion::field::GpHyperparameters;
    /// let h = GpHyperparameters::new(300.0, 4.0, 0.01);
    /// assert_eq!(h.length_scale, 300.0);
    /// ```
    pub fn new(length_scale: f64, signal_variance: f64, noise_variance: f64) -> Self {
        Self {
            length_scale,
            signal_variance,
            noise_variance,
        }
    }

    fn validate(&self) -> Result<(), FusionError> {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        let noise_ok = self.noise_variance.is_finite() && self.noise_variance >= 0.0;
        if !(ok(self.length_scale) && ok(self.signal_variance) && noise_ok) {
            return Err(FusionError::invalid_parameter(
                "hyperparameters",
                format!(
                    "length scale and signal variance must be finite and > 0, noise variance finite and >= 0; got {:?}",
                    self
                ),
            ));
        }
        Ok(())
    }
}

/// What the hyper-parameter search maximises.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    /// The log marginal likelihood (type-II maximum likelihood).
    #[default]
    MarginalLikelihood,
    /// The closed-form leave-one-out log predictive probability.
    LeaveOneOut,
}

/// Given or chosen hyper-parameters.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename_all = "kebab-case")]
pub enum Hyperparameters {
    /// Use these.
    Fixed(GpHyperparameters),
    /// Choose them by `objective` on a seeded subset of at most `max_points`.
    Optimized {
        /// What to maximise.
        objective: Objective,
        /// The most inputs the search uses.
        max_points: usize,
    },
}

/// Settings of [`GaussianProcess::fit`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GpConfig {
    /// The covariance function.
    pub kernel: KernelKind,
    /// Given or chosen hyper-parameters.
    pub hyperparameters: Hyperparameters,
    /// Seed of the subset the search uses.
    pub seed: u64,
}

impl GpConfig {
    /// Squared-exponential kernel, hyper-parameters by marginal likelihood on at
    /// most 256 points.
    ///
    /// ```
    /// use framereg_fusion::field::{GpConfig, GpHyperparameters, Hyperparameters, KernelKind, Objective};
    /// let config = GpConfig::new().with_kernel(KernelKind::Matern52).with_objective(Objective::LeaveOneOut);
    /// let fixed = GpConfig::new().with_hyperparameters(GpHyperparameters::new(250.0, 9.0, 0.01));
    /// assert!(matches!(fixed.hyperparameters, Hyperparameters::Fixed(_)));
    /// ```
    pub fn new() -> Self {
        Self {
            kernel: KernelKind::SquaredExponential,
            hyperparameters: Hyperparameters::Optimized {
                objective: Objective::MarginalLikelihood,
                max_points: 256,
            },
            seed: DEFAULT_SEED,
        }
    }

    /// The same with another kernel.
    #[must_use]
    pub fn with_kernel(mut self, kernel: KernelKind) -> Self {
        self.kernel = kernel;
        self
    }

    /// The same with fixed hyper-parameters (no search).
    #[must_use]
    pub fn with_hyperparameters(mut self, hyperparameters: GpHyperparameters) -> Self {
        self.hyperparameters = Hyperparameters::Fixed(hyperparameters);
        self
    }

    /// The same, choosing the hyper-parameters by `objective`.
    #[must_use]
    pub fn with_objective(mut self, objective: Objective) -> Self {
        let max_points = match self.hyperparameters {
            Hyperparameters::Optimized { max_points, .. } => max_points,
            Hyperparameters::Fixed(_) => 256,
        };
        self.hyperparameters = Hyperparameters::Optimized {
            objective,
            max_points,
        };
        self
    }

    /// The same with another search subset size.
    #[must_use]
    pub fn with_search_points(mut self, max_points: usize) -> Self {
        let objective = match self.hyperparameters {
            Hyperparameters::Optimized { objective, .. } => objective,
            Hyperparameters::Fixed(_) => Objective::MarginalLikelihood,
        };
        self.hyperparameters = Hyperparameters::Optimized {
            objective,
            max_points,
        };
        self
    }

    /// The same with another seed.
    #[must_use]
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
}

impl Default for GpConfig {
    fn default() -> Self {
        Self::new()
    }
}

/// How the hyper-parameters were chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HyperparameterSearch {
    /// The objective maximised.
    pub objective: Objective,
    /// Inputs the search used.
    pub points: usize,
    /// Objective evaluations (one Cholesky each).
    pub evaluations: usize,
    /// The objective at the optimum, as a negative log likelihood per point and
    /// component (lower is better; constants dropped).
    pub value: f64,
}

/// A fitted Gaussian process over the source frame, predicting a 3-vector.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(try_from = "GpData", into = "GpData")]
pub struct GaussianProcess {
    data: GpData,
    /// Structure-of-arrays copies of the inputs and weights, for fast prediction.
    columns: [Vec<f64>; 6],
    /// The Cholesky factor `L`, rebuilt on demand for variances.
    factor: OnceLock<Option<Mat<f64>>>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct GpData {
    kernel: KernelKind,
    hyperparameters: GpHyperparameters,
    /// Extra diagonal jitter added to `K` (absolute).
    jitter: f64,
    mean: Vector3,
    inputs: Vec<Point3>,
    alpha: Vec<Vector3>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    search: Option<HyperparameterSearch>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    warnings: Vec<Warning>,
}

impl TryFrom<GpData> for GaussianProcess {
    type Error = FusionError;

    fn try_from(data: GpData) -> Result<Self, FusionError> {
        data.hyperparameters.validate()?;
        if data.inputs.len() != data.alpha.len() {
            return Err(FusionError::invalid_parameter(
                "alpha",
                "one weight vector per input is required",
            ));
        }
        Ok(Self::from_data(data))
    }
}

impl From<GaussianProcess> for GpData {
    fn from(gp: GaussianProcess) -> Self {
        gp.data
    }
}

impl GaussianProcess {
    /// Fits the process to `values` at `inputs`.
    ///
    /// # Errors
    /// [`FusionError::TooFewPoints`] below two points;
    /// [`FusionError::InvalidParameter`] for lists of different lengths or bad
    /// hyper-parameters; [`FusionError::NonFinite`] naming a bad point or value;
    /// [`FusionError::Singular`] when even the largest jitter does not help.
    ///
    /// ```
    /// use framereg_core::{Point3, Vector3};
    /// use framereg_fusion::field::{GaussianProcess, GpConfig, VectorField};
    /// let inputs: Vec<Point3> = (0..50).map(|i| Point3::new(i as f64 * 20.0, 0.0, 0.0)).collect();
    /// let field = |p: &Point3| Vector3::new((p.x / 300.0).sin(), 0.0, 0.0);
    /// let values: Vec<Vector3> = inputs.iter().map(field).collect();
    /// let gp = GaussianProcess::fit(&inputs, &values, &GpConfig::new())?;
    /// let x = Point3::new(505.0, 0.0, 0.0);
    /// assert!((gp.value(&x) - field(&x)).norm() < 1e-3);
    /// let (_, variance) = gp.predict_with_variance(&x);
    /// assert!(variance < 1e-3 * gp.hyperparameters().signal_variance);
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    pub fn fit(
        inputs: &[Point3],
        values: &[Vector3],
        config: &GpConfig,
    ) -> Result<Self, FusionError> {
        check_training_data(inputs, values, 2, "a Gaussian process")?;
        let n = inputs.len() as f64;
        let mean = values.iter().sum::<Vector3>() / n;
        let centred: Vec<Vector3> = values.iter().map(|v| v - mean).collect();
        let mut warnings = Vec::new();
        let (hyperparameters, search) = match config.hyperparameters {
            Hyperparameters::Fixed(h) => {
                h.validate()?;
                (h, None)
            }
            Hyperparameters::Optimized {
                objective,
                max_points,
            } => {
                if max_points < 2 {
                    return Err(FusionError::invalid_parameter(
                        "max-points",
                        "the search needs at least 2 points",
                    ));
                }
                let (h, search, boundary) = optimise(
                    config.kernel,
                    inputs,
                    &centred,
                    objective,
                    max_points,
                    config.seed,
                )?;
                warnings.extend(boundary);
                (h, Some(search))
            }
        };
        let kernel = config.kernel;
        let h = hyperparameters;
        let k = symmetric_matrix(inputs.len(), false, |i, j| {
            let c = kernel.correlation((inputs[i] - inputs[j]).norm_squared(), h.length_scale)
                * h.signal_variance;
            if i == j { c + h.noise_variance } else { c }
        });
        let (l, jitter) = cholesky_with_jitter(&k).ok_or_else(|| FusionError::Singular {
            what: "gaussian-process kernel".into(),
            reason: format!(
                "not positive definite even with a jitter of 1e-5 of the signal variance ({h:?})"
            ),
        })?;
        if jitter > 0.0 {
            warnings.push(Warning::Jitter {
                what: "gaussian-process kernel".into(),
                relative_jitter: jitter
                    / (h.signal_variance + h.noise_variance).max(f64::MIN_POSITIVE),
            });
        }
        let mut alpha = Mat::<f64>::from_fn(inputs.len(), 3, |i, d| centred[i][d]);
        cholesky_solve(l.as_ref(), alpha.as_mut());
        let alpha: Vec<Vector3> = (0..inputs.len())
            .map(|i| Vector3::new(alpha[(i, 0)], alpha[(i, 1)], alpha[(i, 2)]))
            .collect();
        if alpha.iter().any(|a| !a.iter().all(|c| c.is_finite())) {
            return Err(FusionError::Singular {
                what: "gaussian-process kernel".into(),
                reason: "the solve is not finite".into(),
            });
        }
        let gp = Self::from_data(GpData {
            kernel,
            hyperparameters,
            jitter,
            mean,
            inputs: inputs.to_vec(),
            alpha,
            search,
            warnings,
        });
        let _ = gp.factor.set(Some(l));
        Ok(gp)
    }

    fn from_data(data: GpData) -> Self {
        let columns = [
            data.inputs.iter().map(|p| p.x).collect(),
            data.inputs.iter().map(|p| p.y).collect(),
            data.inputs.iter().map(|p| p.z).collect(),
            data.alpha.iter().map(|a| a.x).collect(),
            data.alpha.iter().map(|a| a.y).collect(),
            data.alpha.iter().map(|a| a.z).collect(),
        ];
        Self {
            data,
            columns,
            factor: OnceLock::new(),
        }
    }

    /// The covariance function.
    pub fn kernel(&self) -> KernelKind {
        self.data.kernel
    }

    /// The hyper-parameters in use.
    pub fn hyperparameters(&self) -> GpHyperparameters {
        self.data.hyperparameters
    }

    /// The jitter added to the kernel's diagonal (absolute; 0 normally).
    pub fn jitter(&self) -> f64 {
        self.data.jitter
    }

    /// The training inputs.
    pub fn inputs(&self) -> &[Point3] {
        &self.data.inputs
    }

    /// How the hyper-parameters were chosen, when they were.
    pub fn search(&self) -> Option<&HyperparameterSearch> {
        self.data.search.as_ref()
    }

    /// Jitter added, a search that ended at its boundary.
    pub fn warnings(&self) -> &[Warning] {
        &self.data.warnings
    }

    /// The predictive mean and the latent predictive variance (the same for each
    /// component: they share the kernel). Add
    /// [`noise_variance`](GpHyperparameters::noise_variance) for the variance of a
    /// new measurement. Costs O(n²) per point (a triangular solve).
    pub fn predict_with_variance(&self, point: &Point3) -> (Vector3, f64) {
        let mut out = self.predict_many_with_variance(std::slice::from_ref(point));
        out.pop()
            .unwrap_or((self.data.mean, self.data.hyperparameters.signal_variance))
    }

    /// [`predict_with_variance`](Self::predict_with_variance) for many points, in
    /// blocks solved in parallel.
    pub fn predict_many_with_variance(&self, points: &[Point3]) -> Vec<(Vector3, f64)> {
        let h = self.data.hyperparameters;
        let Some(l) = self.factor() else {
            return points
                .iter()
                .map(|p| (self.value(p), h.signal_variance))
                .collect();
        };
        let n = self.data.inputs.len();
        points
            .par_chunks(VARIANCE_BLOCK)
            .flat_map_iter(|block| {
                let mut k = Mat::<f64>::from_fn(n, block.len(), |i, j| {
                    self.data.kernel.correlation(
                        (block[j] - self.data.inputs[i]).norm_squared(),
                        h.length_scale,
                    ) * h.signal_variance
                });
                // The same sums as `value`, so batched and single means agree to the bit.
                let means: Vec<Vector3> = block.iter().map(|p| self.value(p)).collect();
                solve_lower(l.as_ref(), k.as_mut());
                (0..block.len())
                    .map(|j| {
                        let explained: f64 = (0..n).map(|i| k[(i, j)] * k[(i, j)]).sum();
                        (means[j], (h.signal_variance - explained).max(0.0))
                    })
                    .collect::<Vec<_>>()
            })
            .collect()
    }

    /// The predictive means at many points, in parallel.
    pub fn predict_many(&self, points: &[Point3]) -> Vec<Vector3> {
        points.par_iter().map(|p| self.value(p)).collect()
    }

    fn factor(&self) -> Option<&Mat<f64>> {
        self.factor
            .get_or_init(|| {
                let d = &self.data;
                let h = d.hyperparameters;
                let k = symmetric_matrix(d.inputs.len(), false, |i, j| {
                    let c = d
                        .kernel
                        .correlation((d.inputs[i] - d.inputs[j]).norm_squared(), h.length_scale)
                        * h.signal_variance;
                    if i == j {
                        c + h.noise_variance + d.jitter
                    } else {
                        c
                    }
                });
                cholesky(k)
            })
            .as_ref()
    }
}

impl VectorField for GaussianProcess {
    /// The predictive mean, O(n) per point.
    fn value(&self, point: &Point3) -> Vector3 {
        let [xs, ys, zs, ax, ay, az] = &self.columns;
        let h = self.data.hyperparameters;
        let kernel = self.data.kernel;
        let (mut sx, mut sy, mut sz) = (0.0, 0.0, 0.0);
        match kernel {
            KernelKind::SquaredExponential => {
                let scale = -0.5 / (h.length_scale * h.length_scale);
                for i in 0..xs.len() {
                    let (dx, dy, dz) = (point.x - xs[i], point.y - ys[i], point.z - zs[i]);
                    let k = ((dx * dx + dy * dy + dz * dz) * scale).exp();
                    sx += k * ax[i];
                    sy += k * ay[i];
                    sz += k * az[i];
                }
            }
            _ => {
                for i in 0..xs.len() {
                    let (dx, dy, dz) = (point.x - xs[i], point.y - ys[i], point.z - zs[i]);
                    let k = kernel.correlation(dx * dx + dy * dy + dz * dz, h.length_scale);
                    sx += k * ax[i];
                    sy += k * ay[i];
                    sz += k * az[i];
                }
            }
        }
        self.data.mean + Vector3::new(sx, sy, sz) * h.signal_variance
    }
}

/// Chooses the hyper-parameters on a subset; returns them, the search report and
/// any boundary warnings.
fn optimise(
    kernel: KernelKind,
    inputs: &[Point3],
    values: &[Vector3],
    objective: Objective,
    max_points: usize,
    seed: u64,
) -> Result<(GpHyperparameters, HyperparameterSearch, Vec<Warning>), FusionError> {
    let chosen = seeded_subset(inputs.len(), max_points, seed);
    let xs: Vec<Point3> = chosen.iter().map(|&i| inputs[i]).collect();
    let ys: Vec<Vector3> = chosen.iter().map(|&i| values[i]).collect();
    let m = xs.len();
    let spread = rms_spread(xs.iter().copied());
    if spread.is_nan() || spread <= 0.0 {
        return Err(FusionError::invalid_parameter(
            "inputs",
            "all training inputs coincide",
        ));
    }
    let y_var = ys.iter().map(|v| v.norm_squared()).sum::<f64>() / (3 * m) as f64;
    if y_var == 0.0 {
        // A field that is zero at every input: any hyper-parameters predict zero.
        let h = GpHyperparameters::new(spread, 1.0, 1e-6);
        let search = HyperparameterSearch {
            objective,
            points: m,
            evaluations: 0,
            value: 0.0,
        };
        return Ok((h, search, Vec::new()));
    }
    let y = Mat::<f64>::from_fn(m, 3, |i, d| ys[i][d]);
    // p = [ln(ℓ/s), ln(σ_n²/σ_f²)]; returns (objective, profiled σ_f²).
    let evaluate = |p: [f64; 2]| -> Option<(f64, f64)> {
        let length = spread * p[0].exp();
        let ratio = p[1].exp();
        let c = symmetric_matrix(m, false, |i, j| {
            let k = kernel.correlation((xs[i] - xs[j]).norm_squared(), length);
            if i == j { k + ratio } else { k }
        });
        let l = cholesky(c)?;
        let mut beta = y.clone();
        cholesky_solve(l.as_ref(), beta.as_mut());
        let mm = (3 * m) as f64;
        match objective {
            Objective::MarginalLikelihood => {
                let q: f64 = (0..m)
                    .flat_map(|i| (0..3).map(move |d| (i, d)))
                    .map(|(i, d)| y[(i, d)] * beta[(i, d)])
                    .sum();
                let variance = q / mm;
                (variance > 0.0).then(|| {
                    (
                        (mm * variance.ln() + 3.0 * log_determinant(l.as_ref())) / mm,
                        variance,
                    )
                })
            }
            Objective::LeaveOneOut => {
                let diagonal = inverse_diagonal(l.as_ref());
                let (mut weighted, mut log_diag) = (0.0, 0.0);
                for (i, &d) in diagonal.iter().enumerate() {
                    if d.is_nan() || d <= 0.0 {
                        return None;
                    }
                    log_diag += d.ln();
                    weighted += (0..3).map(|k| beta[(i, k)] * beta[(i, k)]).sum::<f64>() / d;
                }
                let variance = weighted / mm;
                (variance > 0.0).then(|| ((mm * variance.ln() - 3.0 * log_diag) / mm, variance))
            }
        }
    };
    // ℓ from 1/50 to 20 times the inputs' spread (robot error fields are often
    // polynomial-like: long length scales with a large signal variance), the noise
    // ratio from 10⁻¹⁰ to 1.
    let lower = [0.02f64.ln(), 1e-10f64.ln()];
    let upper = [20f64.ln(), 1f64.ln()];
    let found = minimise(
        |p| evaluate(p).map_or(f64::INFINITY, |(v, _)| v),
        lower,
        upper,
        [6, 5],
        2e-3,
        50,
    )
    .ok_or_else(|| FusionError::Singular {
        what: "gaussian-process hyper-parameter search".into(),
        reason: "no candidate kernel matrix could be factorised".into(),
    })?;
    let (value, variance) = evaluate(found.point).ok_or_else(|| FusionError::Singular {
        what: "gaussian-process hyper-parameter search".into(),
        reason: "the optimum could not be re-evaluated".into(),
    })?;
    let h = GpHyperparameters::new(
        spread * found.point[0].exp(),
        variance,
        variance * found.point[1].exp(),
    );
    let mut warnings = Vec::new();
    if found.at_bound[0] {
        warnings.push(Warning::AtSearchBoundary {
            parameter: "length-scale".into(),
            value: h.length_scale,
        });
    }
    if found.at_bound[1] && found.point[1] > lower[1] + 1.0 {
        // (The lower noise bound is a floor, not a finding: noise-free data sit there.)
        warnings.push(Warning::AtSearchBoundary {
            parameter: "noise-ratio".into(),
            value: found.point[1].exp(),
        });
    }
    let search = HyperparameterSearch {
        objective,
        points: m,
        evaluations: found.evaluations + 1,
        value,
    };
    Ok((h, search, warnings))
}
