//! [`GeodesicMedian`]: the geodesic L1 median (Weiszfeld), robust to a bad
//! registration.
//!
//! The rotation and the translation are each the weighted L1 median in their own
//! space (a product metric needs no length scale to trade degrees for
//! millimetres):
//!
//! ```text
//! R̄ = argmin_{R ∈ SO(3)} Σ ŵₖ d∠(R, Rₖ)        t̄ = argmin_t Σ ŵₖ ‖t − tₖ‖
//! ```
//!
//! Both are found by Weiszfeld's iteration (E. Weiszfeld, Tôhoku Math. J. 43, 1937;
//! on SO(3): R. Hartley, K. Aftab, J. Trumpf, "L1 rotation averaging using the
//! Weiszfeld algorithm", CVPR 2011), in the tangent space at the current estimate:
//!
//! ```text
//! vₖ = Log(Rᵀ Rₖ),   Δ = Σ ŵₖ vₖ/‖vₖ‖ / Σ ŵₖ/‖vₖ‖,   R ← R Exp(Δ)
//! ```
//!
//! When the estimate lands on an input (‖vₖ‖ ≈ 0) the plain step divides by zero;
//! the modification of Y. Vardi & C.-H. Zhang ("The multivariate L1-median and
//! associated data depth", PNAS 97(4), 2000) drops that term, shortens the step by
//! `η/r` (η the weight at the estimate, `r = ‖Σ ŵₖ vₖ/‖vₖ‖‖` over the others) and
//! stops when `r ≤ η`: the input itself is then the median.
//!
//! Robustness: the median has a breakdown point of 1/2 — one wildly wrong
//! registration among three or more moves it by at most the spread of the good
//! ones, where it drags the mean by 1/K of its error. Started from the chordal
//! mean. Plain Weiszfeld converges linearly, slowly near an input; each iteration
//! here also tries a Newton step and tests the nearest input for optimality, so a
//! few dozen iterations suffice (the default allows 1000).

use framereg_core::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::chordal::chordal_mean;
use super::{Average, Averager, Convergence, Prepared, Sample};
use crate::error::FusionError;
use crate::se3::{so3_exp, so3_log};

/// Tangent distances below this (relative to the length scale for translations)
/// count as "at the input".
const COINCIDENT: f64 = 1e-15;
/// Smallest over largest Hessian eigenvalue for a Newton step.
const WELL_CONDITIONED: f64 = 1e-6;

/// The geodesic L1 median of the rotations and the geometric median of the
/// translations.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeodesicMedian {
    convergence: Convergence,
}

impl Default for GeodesicMedian {
    fn default() -> Self {
        Self::new()
    }
}

impl GeodesicMedian {
    /// The registry name, `"median"`.
    pub const NAME: &'static str = "median";

    /// The median with 1000 iterations at most and tolerance 1e-12.
    ///
    /// ```
    /// use framereg_core::{Isometry3, Vector3};
    /// use framereg_fusion::average::{Averager, Chordal, GeodesicMedian, Sample};
    /// let good = [0.010, 0.011, 0.009, 0.0105]
    ///     .map(|a| Sample::new(Isometry3::new(Vector3::new(500.0, 0.0, 0.0), Vector3::z() * a)));
    /// let bad = Sample::new(Isometry3::new(Vector3::new(560.0, 0.0, 0.0), Vector3::z() * 0.5));
    /// let samples = [good[0], good[1], bad, good[2], good[3]];
    /// let median = GeodesicMedian::new().average(&samples, None)?;
    /// let mean = Chordal::new().average(&samples, None)?;
    /// assert!((median.target_from_source.rotation.angle() - 0.0103).abs() < 1e-3);
    /// assert!((median.target_from_source.translation.x - 500.0).abs() < 1e-6);
    /// assert!(mean.target_from_source.rotation.angle() > 0.1); // dragged by the bad one
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    pub fn new() -> Self {
        Self {
            convergence: Convergence::new().with_max_iterations(1000),
        }
    }

    /// The same with other stopping rules.
    #[must_use]
    pub fn with_convergence(mut self, convergence: Convergence) -> Self {
        self.convergence = convergence;
        self
    }
}

impl Averager for GeodesicMedian {
    fn name(&self) -> &str {
        Self::NAME
    }

    fn average(&self, samples: &[Sample], weights: Option<&[f64]>) -> Result<Average, FusionError> {
        self.convergence.validate()?;
        let prepared = Prepared::new(samples, weights)?;
        let start = chordal_mean(&prepared, Self::NAME)?.target_from_source;
        let scale = prepared.geometric_scale();
        let length = prepared.length_scale();
        let tolerance = self.convergence.tolerance;
        let max = self.convergence.max_iterations;

        let rotations: Vec<UnitQuaternion> =
            prepared.transforms.iter().map(|t| t.rotation).collect();
        let (rotation, rotation_iterations, rotation_step) = weiszfeld(
            start.rotation,
            &rotations,
            &prepared.weights,
            |from: &UnitQuaternion, to: &UnitQuaternion| so3_log(&(from.inverse() * to)),
            |current, step| current * so3_exp(step),
            COINCIDENT,
            tolerance,
            max,
        );
        let translations: Vec<Vector3> = prepared
            .transforms
            .iter()
            .map(|t| t.translation.vector)
            .collect();
        let (translation, translation_iterations, translation_step) = weiszfeld(
            start.translation.vector,
            &translations,
            &prepared.weights,
            |from: &Vector3, to: &Vector3| to - from,
            |current, step| current + step,
            COINCIDENT * length,
            tolerance * length,
            max,
        );
        let mean = Isometry3::from_parts(Translation3::from(translation), rotation);
        let iterations = rotation_iterations.max(translation_iterations);
        let average = prepared.finish(Self::NAME, mean, scale, iterations);
        match (rotation_step, translation_step) {
            (None, None) => Ok(average),
            (r, t) => Err(FusionError::NotConverged {
                method: Self::NAME.into(),
                iterations: max,
                last_step: r.unwrap_or(0.0).max(t.unwrap_or(0.0) / length),
                best: Box::new(average),
            }),
        }
    }
}

/// Weiszfeld's iteration with the Vardi–Zhang step at an input, in the tangent
/// space given by `log(from, to)` (the tangent at `from` pointing to `to`) and
/// `retract(current, step)`, safeguarded-Newton accelerated.
///
/// Each iteration
/// 1. takes the Vardi–Zhang-modified Weiszfeld step, which always lowers the cost
///    `Σ ŵₖ ‖vₖ‖` (in R³; on SO(3) within the convexity ball);
/// 2. also tries the Newton step `H⁻¹ Σ ŵₖ uₖ` with the Hessian
///    `H = Σ ŵₖ (I − uₖuₖᵀ)/‖vₖ‖` (`uₖ = vₖ/‖vₖ‖`) and keeps whichever point has the
///    lower cost — Weiszfeld's linear convergence becomes quadratic near the
///    median;
/// 3. tests the input nearest the estimate for optimality (the Vardi–Zhang
///    condition `‖Σ_{k≠j} ŵₖ vₖ/‖vₖ‖‖ ≤ ŵⱼ` evaluated *at* input `j`): a median that
///    is an input — common with few inputs and one outlier — is reached exactly
///    instead of approached at a crawl.
///
/// Returns the estimate, the iterations done, and `Some(last step)` when it did
/// not converge.
#[allow(clippy::too_many_arguments)]
fn weiszfeld<P: Copy>(
    start: P,
    samples: &[P],
    weights: &[f64],
    log: impl Fn(&P, &P) -> Vector3,
    retract: impl Fn(&P, &Vector3) -> P,
    coincident: f64,
    tolerance: f64,
    max_iterations: usize,
) -> (P, usize, Option<f64>) {
    let cost = |point: &P| {
        samples
            .iter()
            .zip(weights)
            .map(|(s, w)| w * log(point, s).norm())
            .sum::<f64>()
    };
    let mut current = start;
    let mut last_step = f64::INFINITY;
    for iteration in 1..=max_iterations {
        let vectors: Vec<Vector3> = samples.iter().map(|s| log(&current, s)).collect();
        let (mut step, optimal) = weiszfeld_step(&vectors, weights, coincident);
        if optimal {
            return (current, iteration, None);
        }
        let mut next = retract(&current, &step);
        let mut next_cost = cost(&next);
        if let Some(newton) = newton_step(&vectors, weights, coincident) {
            let candidate = retract(&current, &newton);
            let candidate_cost = cost(&candidate);
            if candidate_cost < next_cost {
                (step, next, next_cost) = (newton, candidate, candidate_cost);
            }
        }
        last_step = step.norm();
        if last_step < tolerance {
            return (next, iteration, None);
        }
        // Is the nearest input the median?
        let nearest = (0..samples.len())
            .min_by(|&a, &b| {
                vectors[a]
                    .norm_squared()
                    .total_cmp(&vectors[b].norm_squared())
            })
            .expect("at least one sample");
        let at_input: Vec<Vector3> = samples.iter().map(|s| log(&samples[nearest], s)).collect();
        if weiszfeld_step(&at_input, weights, coincident).1 {
            return (samples[nearest], iteration, None);
        }
        current = next;
    }
    (current, max_iterations, Some(last_step))
}

/// The Newton step `H⁻¹ Σ ŵₖ uₖ` of the L1 cost, `None` when `H` is singular.
fn newton_step(vectors: &[Vector3], weights: &[f64], coincident: f64) -> Option<Vector3> {
    let (mut hessian, mut gradient) = (nalgebra::Matrix3::zeros(), Vector3::zeros());
    for (v, w) in vectors.iter().zip(weights) {
        let distance = v.norm();
        if distance > coincident {
            let u = v / distance;
            hessian += (nalgebra::Matrix3::identity() - u * u.transpose()) * (w / distance);
            gradient += u * *w;
        }
    }
    // Inputs on one line (two inputs, or a collinear set) leave the cost flat
    // along it and the median not unique: no Newton step there.
    let eigenvalues = hessian.symmetric_eigenvalues();
    let well_conditioned = eigenvalues.min() > WELL_CONDITIONED * eigenvalues.max();
    if !well_conditioned {
        return None;
    }
    let step = hessian.cholesky()?.solve(&gradient);
    step.iter().all(|c| c.is_finite()).then_some(step)
}

/// The Vardi–Zhang-modified Weiszfeld step from the tangent vectors to the inputs,
/// and whether the point they are taken at is already the median.
fn weiszfeld_step(vectors: &[Vector3], weights: &[f64], coincident: f64) -> (Vector3, bool) {
    let (mut numerator, mut denominator, mut at_input) = (Vector3::zeros(), 0.0, 0.0);
    for (v, w) in vectors.iter().zip(weights) {
        let distance = v.norm();
        if distance <= coincident {
            at_input += w;
        } else {
            numerator += v * (w / distance);
            denominator += w / distance;
        }
    }
    if denominator == 0.0 {
        // Every input sits at the point.
        return (Vector3::zeros(), true);
    }
    let mut step = numerator / denominator;
    if at_input > 0.0 {
        let pull = numerator.norm();
        if pull <= at_input {
            // The input under the point is the median (Vardi & Zhang 2000, Thm 1).
            return (Vector3::zeros(), true);
        }
        step *= 1.0 - at_input / pull;
    }
    (step, false)
}
