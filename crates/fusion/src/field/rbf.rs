//! [`ThinPlateSpline`]: polyharmonic radial-basis-function regression of a 3-D
//! vector field, with a linear polynomial tail.
//!
//! ```text
//! f(x) = Σᵢ cᵢ φ(‖x̃ − x̃ᵢ‖) + d₀ + Σₐ dₐ (uₐ · x̃),     x̃ = (x − x̄)/s
//!
//! ⎡ Φ + λI   P ⎤ ⎡c⎤   ⎡y⎤         Φᵢⱼ = φ(‖x̃ᵢ − x̃ⱼ‖),  P = [1, x̃ uₐ]
//! ⎣ Pᵀ       0 ⎦ ⎣d⎦ = ⎣0⎦
//! ```
//!
//! (J. Duchon, "Splines minimizing rotation-invariant semi-norms in Sobolev
//! spaces", 1977; G. Wahba, *Spline Models for Observational Data*, SIAM 1990,
//! §2.4.) With `φ(r) = −r` in three dimensions this is the thin-plate spline: the
//! interpolant (λ = 0) or smoother (λ > 0) that minimises the bending energy
//! `∫ ‖∇²f‖²`; the linear tail is what the energy does not penalise, and the side
//! condition `Pᵀc = 0` makes the system uniquely solvable. Inputs are centred and
//! scaled by their RMS spread `s`, so `λ` is unit-free; the tail uses the principal
//! axes `uₐ` of the inputs that have spread (a planar set of registration points
//! keeps a rank-3 tail instead of a singular system). The system is solved by the
//! null-space method (a Householder QR of the tail): one Cholesky factorisation
//! of `Q₂ᵀ Φ Q₂ + λI`, which is positive definite for these kernels.
//!
//! # Smoothing by leave-one-out
//! `λ` is given, or chosen to minimise the closed-form leave-one-out error
//! (S. Rippa, "An algorithm for selecting a good value for the parameter c in
//! radial basis function interpolation", Adv. Comput. Math. 11, 1999):
//! `eᵢ = cᵢ / (A⁻¹)ᵢᵢ` for the system matrix `A`. With `Q₂` an orthonormal basis of
//! `null(Pᵀ)` and the eigendecomposition `Q₂ᵀ Φ Q₂ = V M Vᵀ`, the top-left block of
//! `A⁻¹` is `W (M + λI)⁻¹ Wᵀ` with `W = Q₂V`, so one eigendecomposition prices every
//! `λ` at O(n²): a grid over ten decades, then golden-section refinement.
//!
//! # Conditioning
//! A singular or badly conditioned system (duplicate points with λ = 0) gets a
//! growing jitter on λ (10⁻¹² … 10⁻⁵ of the reduced matrix's diagonal) and a
//! [`Warning::Jitter`].

use faer::Mat;
use framereg_core::{DEFAULT_SEED, Matrix3, Point3, Vector3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::dense::{
    cholesky_solve, cholesky_with_jitter, product, symmetric_eigen, symmetric_matrix,
};
use super::kernel::Polyharmonic;
use super::nullspace::Householder;
use super::{VectorField, check_training_data};
use crate::error::FusionError;
use crate::points::{rms_spread, seeded_subset};
use crate::warning::Warning;

/// Principal axes with less spread than this, relative to the largest, are left
/// out of the tail. Along such an axis the inputs' scatter is measurement noise
/// (a grid of seats on a table whose reported heights differ by a millimetre
/// over half a metre), and a linear tail fitted to it extrapolates the noise's
/// slope off the plane: on the digital twin's 16-seat grid (0.4 % relative
/// spread in z) the spline erred by 188 mm at the sites 400 mm above it, where
/// without that axis it stays with the Gaussian process at 1–3 mm.
const FLAT_AXIS: f64 = 1e-2;

/// How much the spline smooths.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename_all = "kebab-case")]
pub enum Smoothing {
    /// This λ (unit-free; 0 interpolates).
    Fixed(f64),
    /// λ by the closed-form leave-one-out error on a seeded subset of at most
    /// `max_points` inputs.
    LeaveOneOut {
        /// The most inputs the selection uses.
        max_points: usize,
    },
}

/// Settings of [`ThinPlateSpline::fit`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RbfConfig {
    /// The radial basis function.
    pub kernel: Polyharmonic,
    /// Given or chosen smoothing.
    pub smoothing: Smoothing,
    /// Seed of the subset the selection uses.
    pub seed: u64,
}

impl RbfConfig {
    /// The 3-D thin-plate spline (`φ = −r`), λ by leave-one-out on at most 500
    /// points.
    ///
    /// ```
    /// use framereg_fusion::field::{Polyharmonic, RbfConfig, Smoothing};
    /// let interpolating = RbfConfig::new().with_smoothing(Smoothing::Fixed(0.0));
    /// let cubic = RbfConfig::new().with_kernel(Polyharmonic::Cubic);
    /// assert_eq!(cubic.smoothing, Smoothing::LeaveOneOut { max_points: 500 });
    /// ```
    pub fn new() -> Self {
        Self {
            kernel: Polyharmonic::ThinPlate,
            smoothing: Smoothing::LeaveOneOut { max_points: 500 },
            seed: DEFAULT_SEED,
        }
    }

    /// The same with another basis function.
    #[must_use]
    pub fn with_kernel(mut self, kernel: Polyharmonic) -> Self {
        self.kernel = kernel;
        self
    }

    /// The same with another smoothing rule.
    #[must_use]
    pub fn with_smoothing(mut self, smoothing: Smoothing) -> Self {
        self.smoothing = smoothing;
        self
    }

    /// The same with another seed.
    #[must_use]
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
}

impl Default for RbfConfig {
    fn default() -> Self {
        Self::new()
    }
}

/// How λ was chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SmoothingSelection {
    /// Inputs the selection used.
    pub points: usize,
    /// RMS leave-one-out error at the chosen λ (target length unit).
    pub loo_rms: f64,
}

/// A fitted thin-plate (polyharmonic) spline over the source frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThinPlateSpline {
    kernel: Polyharmonic,
    lambda: f64,
    center: Point3,
    scale: f64,
    axes: Vec<Vector3>,
    /// Normalised inputs `x̃ᵢ`.
    inputs: Vec<Point3>,
    coefficients: Vec<Vector3>,
    /// `d₀` then one per axis.
    tail: Vec<Vector3>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    selection: Option<SmoothingSelection>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    warnings: Vec<Warning>,
}

impl ThinPlateSpline {
    /// Fits the spline to `values` at `inputs`.
    ///
    /// # Errors
    /// [`FusionError::TooFewPoints`] below 5 points; [`FusionError::InvalidParameter`]
    /// for lists of different lengths, a negative λ, or inputs that coincide;
    /// [`FusionError::NonFinite`]; [`FusionError::Singular`] if the system stays
    /// singular.
    ///
    /// ```
    /// use framereg_core::{Point3, Vector3};
    /// use framereg_fusion::field::{RbfConfig, Smoothing, ThinPlateSpline, VectorField};
    /// let inputs: Vec<Point3> = (0..64)
    ///     .map(|i| Point3::new((i % 4) as f64 * 100.0, ((i / 4) % 4) as f64 * 100.0, (i / 16) as f64 * 100.0))
    ///     .collect();
    /// // A linear field is reproduced exactly by the tail.
    /// let field = |p: &Point3| Vector3::new(0.01 * p.x, -0.02 * p.z + 1.0, 0.5);
    /// let values: Vec<Vector3> = inputs.iter().map(field).collect();
    /// let spline = ThinPlateSpline::fit(&inputs, &values, &RbfConfig::new().with_smoothing(Smoothing::Fixed(0.0)))?;
    /// let x = Point3::new(150.0, 220.0, 35.0);
    /// assert!((spline.value(&x) - field(&x)).norm() < 1e-9);
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    pub fn fit(
        inputs: &[Point3],
        values: &[Vector3],
        config: &RbfConfig,
    ) -> Result<Self, FusionError> {
        check_training_data(inputs, values, 5, "a thin-plate spline")?;
        let n = inputs.len();
        let center = Point3::from(inputs.iter().map(|p| p.coords).sum::<Vector3>() / n as f64);
        let scale = rms_spread(inputs.iter().copied());
        if scale.is_nan() || scale <= 0.0 {
            return Err(FusionError::invalid_parameter(
                "inputs",
                "all training inputs coincide",
            ));
        }
        let normalised: Vec<Point3> = inputs
            .iter()
            .map(|p| Point3::from((p - center) / scale))
            .collect();
        let axes = principal_axes(&normalised);
        let kernel = config.kernel;
        let mut warnings = Vec::new();
        let (lambda, selection) = match config.smoothing {
            Smoothing::Fixed(lambda) => {
                if !(lambda.is_finite() && lambda >= 0.0) {
                    return Err(FusionError::invalid_parameter(
                        "smoothing",
                        format!("must be finite and >= 0, got {lambda}"),
                    ));
                }
                (lambda, None)
            }
            Smoothing::LeaveOneOut { max_points } => {
                let chosen = seeded_subset(n, max_points.max(axes.len() + 3), config.seed);
                let xs: Vec<Point3> = chosen.iter().map(|&i| normalised[i]).collect();
                let ys: Vec<Vector3> = chosen.iter().map(|&i| values[i]).collect();
                let (lambda, loo_rms, boundary) = select_lambda(kernel, &xs, &ys, &axes)?;
                warnings.extend(boundary);
                (
                    lambda,
                    Some(SmoothingSelection {
                        points: xs.len(),
                        loo_rms,
                    }),
                )
            }
        };
        let (coefficients, tail, used, relative_jitter) =
            solve(kernel, &normalised, values, &axes, lambda)?;
        if relative_jitter > 0.0 {
            warnings.push(Warning::Jitter {
                what: "thin-plate spline system".into(),
                relative_jitter,
            });
        }
        Ok(Self {
            kernel,
            lambda: used,
            center,
            scale,
            axes,
            inputs: normalised,
            coefficients,
            tail,
            selection,
            warnings,
        })
    }

    /// The basis function.
    pub fn kernel(&self) -> Polyharmonic {
        self.kernel
    }

    /// The smoothing λ used (unit-free).
    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    /// How λ was chosen, when it was.
    pub fn selection(&self) -> Option<&SmoothingSelection> {
        self.selection.as_ref()
    }

    /// Jitter added, a selection that ended at its boundary.
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// The field at many points, in parallel.
    pub fn predict_many(&self, points: &[Point3]) -> Vec<Vector3> {
        points.par_iter().map(|p| self.value(p)).collect()
    }
}

impl VectorField for ThinPlateSpline {
    fn value(&self, point: &Point3) -> Vector3 {
        let x = Point3::from((point - self.center) / self.scale);
        let mut sum = self.tail[0];
        for (a, d) in self.axes.iter().zip(&self.tail[1..]) {
            sum += d * a.dot(&x.coords);
        }
        for (xi, c) in self.inputs.iter().zip(&self.coefficients) {
            sum += c * self.kernel.phi((x - xi).norm_squared());
        }
        sum
    }
}

/// The principal axes of (centred) points with relative spread above [`FLAT_AXIS`].
fn principal_axes(points: &[Point3]) -> Vec<Vector3> {
    let mut scatter = Matrix3::zeros();
    for p in points {
        scatter += p.coords * p.coords.transpose();
    }
    let eigen = scatter.symmetric_eigen();
    let largest = eigen.eigenvalues.max().max(0.0);
    (0..3)
        .filter(|&i| eigen.eigenvalues[i] > FLAT_AXIS * FLAT_AXIS * largest)
        .map(|i| eigen.eigenvectors.column(i).into_owned())
        .collect()
}

/// The polynomial tail matrix `P = [1, x̃ uₐ]` (m × (1 + axes)).
fn tail_matrix(points: &[Point3], axes: &[Vector3]) -> Mat<f64> {
    Mat::from_fn(points.len(), 1 + axes.len(), |i, j| {
        if j == 0 {
            1.0
        } else {
            axes[j - 1].dot(&points[i].coords)
        }
    })
}

/// The spline system of one point set in null-space form: `Φ`, the QR of the tail,
/// `B = Q₂ᵀ Φ Q₂` and `Q₂ᵀ y`.
struct NullSpaceSystem {
    phi: Mat<f64>,
    qr: Householder,
    /// `Q₂ᵀ Φ Q₂`, (m − q) × (m − q).
    reduced: Mat<f64>,
    /// `Q₂ᵀ y`, (m − q) × 3.
    reduced_values: Mat<f64>,
}

impl NullSpaceSystem {
    fn new(
        kernel: Polyharmonic,
        points: &[Point3],
        values: &[Vector3],
        axes: &[Vector3],
    ) -> Result<Self, FusionError> {
        let m = points.len();
        let qr = Householder::new(&tail_matrix(points, axes)).ok_or_else(|| FusionError::Singular {
            what: "thin-plate spline".into(),
            reason: "the linear tail is rank-deficient (the points do not span their principal axes)".into(),
        })?;
        let q = qr.columns();
        let phi = symmetric_matrix(m, true, |i, j| {
            kernel.phi((points[i] - points[j]).norm_squared())
        });
        let mut transformed = phi.clone();
        qr.transform_symmetric(&mut transformed);
        let reduced = Mat::from_fn(m - q, m - q, |i, j| transformed[(i + q, j + q)]);
        let mut reduced_values = Mat::<f64>::zeros(m - q, 3);
        for d in 0..3 {
            let mut column: Vec<f64> = values.iter().map(|v| v[d]).collect();
            qr.apply_transpose(&mut column);
            for i in 0..m - q {
                reduced_values[(i, d)] = column[i + q];
            }
        }
        Ok(Self {
            phi,
            qr,
            reduced,
            reduced_values,
        })
    }

    /// `Q₂ z` for one column `z` of length m − q.
    fn lift(&self, z: impl Iterator<Item = f64>) -> Vec<f64> {
        let q = self.qr.columns();
        let mut x: Vec<f64> = std::iter::repeat_n(0.0, q).chain(z).collect();
        self.qr.apply(&mut x);
        x
    }
}

/// Solves the spline system at `lambda` (plus any jitter the reduced matrix needs
/// to factorise). Returns the coefficients, the tail, the λ used and the jitter
/// relative to the reduced matrix's largest diagonal entry.
fn solve(
    kernel: Polyharmonic,
    points: &[Point3],
    values: &[Vector3],
    axes: &[Vector3],
    lambda: f64,
) -> Result<(Vec<Vector3>, Vec<Vector3>, f64, f64), FusionError> {
    let n = points.len();
    let system = NullSpaceSystem::new(kernel, points, values, axes)?;
    let mut shifted = system.reduced.clone();
    for i in 0..shifted.nrows() {
        shifted[(i, i)] += lambda;
    }
    let (l, jitter) = cholesky_with_jitter(&shifted).ok_or_else(|| FusionError::Singular {
        what: "thin-plate spline".into(),
        reason:
            "the reduced system stayed singular with a smoothing jitter of 1e-5 of its diagonal"
                .into(),
    })?;
    let used = lambda + jitter;
    let largest = (0..shifted.nrows())
        .map(|i| shifted[(i, i)].abs())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let mut z = system.reduced_values.clone();
    cholesky_solve(l.as_ref(), z.as_mut());
    let columns: Vec<Vec<f64>> = (0..3)
        .map(|d| system.lift((0..z.nrows()).map(|i| z[(i, d)])))
        .collect();
    let coefficients: Vec<Vector3> = (0..n)
        .map(|i| Vector3::new(columns[0][i], columns[1][i], columns[2][i]))
        .collect();
    // R d = Q₁ᵀ (y − (Φ + λI) c).
    let mut tail = vec![Vector3::zeros(); system.qr.columns()];
    for d in 0..3 {
        let mut residual: Vec<f64> = (0..n)
            .map(|i| {
                let fitted: f64 = (0..n)
                    .map(|j| system.phi[(i, j)] * columns[d][j])
                    .sum::<f64>()
                    + used * columns[d][i];
                values[i][d] - fitted
            })
            .collect();
        system.qr.apply_transpose(&mut residual);
        for (t, value) in tail.iter_mut().zip(system.qr.solve_r(&residual)) {
            t[d] = value;
        }
    }
    let finite = coefficients
        .iter()
        .chain(&tail)
        .all(|c| c.iter().all(|v| v.is_finite()));
    if !finite {
        return Err(FusionError::Singular {
            what: "thin-plate spline".into(),
            reason: "the solve is not finite".into(),
        });
    }
    Ok((coefficients, tail, used, jitter / largest))
}

/// λ minimising the closed-form leave-one-out error (Rippa 1999), on normalised
/// points. Returns λ, the RMS LOO error there, and boundary warnings.
fn select_lambda(
    kernel: Polyharmonic,
    points: &[Point3],
    values: &[Vector3],
    axes: &[Vector3],
) -> Result<(f64, f64, Vec<Warning>), FusionError> {
    let m = points.len();
    let system = NullSpaceSystem::new(kernel, points, values, axes)?;
    let q = system.qr.columns();
    let (mu, v) =
        symmetric_eigen(system.reduced.as_ref()).ok_or_else(|| FusionError::Singular {
            what: "thin-plate spline smoothing selection".into(),
            reason: "the eigendecomposition did not converge".into(),
        })?;
    // W = Q₂ V (m × (m − q)) and z = Vᵀ Q₂ᵀ y ((m − q) × 3).
    let w_columns: Vec<Vec<f64>> = (0..m - q)
        .map(|j| system.lift((0..m - q).map(|i| v[(i, j)])))
        .collect();
    let z = product(v.transpose(), system.reduced_values.as_ref());
    let mean_mu = mu.iter().map(|x| x.abs()).sum::<f64>() / mu.len().max(1) as f64;
    let floor = (-mu.iter().copied().fold(f64::INFINITY, f64::min)).max(0.0) * 10.0;
    let loo = |log_lambda: f64| -> f64 {
        let lambda = log_lambda.exp();
        if lambda <= floor {
            return f64::INFINITY;
        }
        let inv: Vec<f64> = mu.iter().map(|u| 1.0 / (u + lambda)).collect();
        let scaled: Vec<Vector3> = (0..m - q)
            .map(|j| Vector3::new(z[(j, 0)], z[(j, 1)], z[(j, 2)]) * inv[j])
            .collect();
        let mut coefficients = vec![Vector3::zeros(); m];
        let mut diagonal = vec![0.0; m];
        for (j, w) in w_columns.iter().enumerate() {
            for i in 0..m {
                coefficients[i] += scaled[j] * w[i];
                diagonal[i] += w[i] * w[i] * inv[j];
            }
        }
        let mut total = 0.0;
        for (c, d) in coefficients.iter().zip(&diagonal) {
            if d.is_nan() || *d <= 0.0 {
                return f64::INFINITY;
            }
            total += (c / *d).norm_squared();
        }
        total / m as f64
    };
    let (low, high) = ((1e-10 * mean_mu).ln(), (1e1 * mean_mu).ln());
    let grid: Vec<f64> = (0..=33)
        .map(|k| low + (high - low) * k as f64 / 33.0)
        .collect();
    let scores: Vec<f64> = grid.par_iter().map(|&g| loo(g)).collect();
    let (best, _) = scores
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .filter(|(_, s)| s.is_finite())
        .ok_or_else(|| FusionError::Singular {
            what: "thin-plate spline smoothing selection".into(),
            reason: "no smoothing value gave a finite leave-one-out error".into(),
        })?;
    // Golden-section refinement between the grid neighbours.
    let (mut a, mut b) = (
        grid[best.saturating_sub(1)],
        grid[(best + 1).min(grid.len() - 1)],
    );
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (b - ratio * (b - a), a + ratio * (b - a));
    let (mut fc, mut fd) = (loo(c), loo(d));
    for _ in 0..30 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - ratio * (b - a);
            fc = loo(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + ratio * (b - a);
            fd = loo(d);
        }
    }
    let (log_lambda, score) = if fc < fd { (c, fc) } else { (d, fd) };
    let (log_lambda, score) = if score <= scores[best] {
        (log_lambda, score)
    } else {
        (grid[best], scores[best])
    };
    let mut warnings = Vec::new();
    if best == grid.len() - 1 {
        warnings.push(Warning::AtSearchBoundary {
            parameter: "smoothing".into(),
            value: log_lambda.exp(),
        });
    }
    Ok((log_lambda.exp(), score.sqrt(), warnings))
}
