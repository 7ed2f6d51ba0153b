//! The linearised-rotation second-order-cone scheme shared by
//! [`Minimax`](super::Minimax) and [`L1`](super::L1).
//!
//! Both minimise a convex function of the residual *vectors*
//! `eᵢ = R pᵢ + t − qᵢ` — the largest norm (`max ‖eᵢ‖`) or the sum of norms
//! (`Σ ‖eᵢ‖`) — over rigid transforms. For a fixed rotation either is a
//! second-order-cone program (SOCP) in the translation; the rotation is not
//! linear, so it is linearised about the current estimate `R₀` on the right,
//! `R = R₀ exp([ω]×) ≈ R₀ (I + [ω]×)`, which makes `eᵢ` affine in `(ω, t)`:
//!
//! ```text
//! eᵢ(ω, t) = R₀ pᵢ + t − qᵢ − R₀ [pᵢ]× ω.
//! ```
//!
//! One step solves
//!
//! ```text
//! minimise u            subject to ‖eᵢ(ω, t)‖ ≤ u for every i,  ‖ω‖ ≤ Δ      (worst)
//! minimise Σ wᵢ uᵢ      subject to ‖eᵢ(ω, t)‖ ≤ uᵢ for every i, ‖ω‖ ≤ Δ      (sum)
//! ```
//!
//! with clarabel (Goulart & Chen 2024, "Clarabel: an interior-point solver for
//! conic programs with quadratic objectives", arXiv 2405.12762; its pure-Rust
//! second-order cones and QDLDL factorisation, no BLAS, console output off), then
//! *re-projects* exactly, `R ← R₀ exp([ω]×)`, and evaluates the true objective.
//! The trust region `‖ω‖ ≤ Δ` (a second-order cone too) keeps the linearisation
//! honest: a step is accepted only when the true objective falls, and `Δ` grows
//! after steps the model predicted well and shrinks after poor ones (the classic
//! trust-region rule, Nocedal & Wright 2006, Alg. 4.1, with ratio thresholds 1/4
//! and 3/4). The scheme starts from the Kabsch solution, so the result is never
//! worse than least squares by its own measure, and stops when the linearised
//! problem predicts a relative decrease below the tolerance (a first-order
//! stationary point) or a full, unconstrained step gains less than that.
//!
//! The worst residual depends on a handful of pairs only (at most seven support a
//! generic Chebyshev fit in six unknowns), so the minimax program starts from the
//! pairs within 80 % of the worst residual (at least the 24 largest) and adds a
//! left-out pair whenever the linearised step would push it above the model's
//! worst residual, re-solving until none is (constraint generation; the step is
//! then that of the full program). A thousand pairs cost about what fifty do.
//!
//! For conditioning the problem is centred (source and target centroids) and
//! scaled (lengths over the source RMS spread, and the step variables over the
//! current objective), so that every number clarabel sees is of order one whatever
//! the unit and the noise level.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use framereg_core::{Isometry3, Matrix3, Point3, PointPair, Rotation3, Translation3, Vector3};

use super::common::base_weight;

/// The most pairs [`Minimax`](super::Minimax) and [`L1`](super::L1) accept;
/// more is [`RegistrationError::TooManyPairs`](framereg_core::RegistrationError::TooManyPairs).
///
/// The sum-of-distances program has one cone per pair, and clarabel's interior
/// point iterations factorise its KKT system each step: measured on this
/// project's 2-core machine (RELIABILITY.md), `l1` on 10⁶ pairs ran over a minute
/// and took 4 GB. At this limit both methods finish in seconds within a few
/// hundred megabytes. For the same L1 optimum on more pairs use
/// [`Irls`](super::Irls) with [`Kernel::L1`](super::Kernel::L1), which
/// reweights least squares in linear time.
pub const MAX_PAIRS: usize = 50_000;

/// The parameters of [`Minimax`](super::Minimax) and [`L1`](super::L1), each with
/// its unit and default.
///
/// ```
/// use framereg_estimators::robust::SocpParams;
/// let params = SocpParams::default().with_max_iterations(20);
/// assert_eq!((params.max_iterations, params.tolerance, params.trust_radius), (20, 1e-9, 0.1));
/// assert!(params.validate().is_ok());
/// assert!(SocpParams::default().with_trust_radius(0.0).validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SocpParams {
    /// The most linearised steps (≥ 1), each one cone program, or a few when the
    /// worst-residual program's active set grows. Default 50.
    pub max_iterations: usize,
    /// Stop when the objective (or the linearised problem's prediction of it)
    /// falls by less than this fraction (unit-free, > 0). Default 1e-9.
    pub tolerance: f64,
    /// The initial trust radius on the rotation step `‖ω‖` (radians, > 0).
    /// Default 0.1.
    pub trust_radius: f64,
}

impl Default for SocpParams {
    fn default() -> Self {
        Self {
            max_iterations: 50,
            tolerance: 1e-9,
            trust_radius: 0.1,
        }
    }
}

impl SocpParams {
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

    /// The same parameters with another [`trust_radius`](Self::trust_radius).
    #[must_use]
    pub fn with_trust_radius(mut self, trust_radius: f64) -> Self {
        self.trust_radius = trust_radius;
        self
    }

    /// Checks every range.
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`](framereg_core::RegistrationError)
    /// naming the first bad parameter.
    pub fn validate(&self) -> Result<(), framereg_core::RegistrationError> {
        super::common::require_at_least("max-iterations", self.max_iterations, 1)?;
        super::common::require_positive("tolerance", self.tolerance, "unit-free")?;
        super::common::require_positive("trust-radius", self.trust_radius, "radians")?;
        Ok(())
    }
}

/// Which function of the residual norms is minimised.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Objective {
    /// `max √wᵢ ‖eᵢ‖` (minimax, Chebyshev).
    Worst,
    /// `Σ wᵢ ‖eᵢ‖` (least absolute deviations of the distances).
    Sum,
}

/// What the scheme found.
#[derive(Debug, Clone)]
pub(crate) struct Outcome {
    pub target_from_source: Isometry3,
    /// The objective at `target_from_source`, the data's unit.
    pub objective: f64,
    /// The objective at the start, the data's unit.
    pub start_objective: f64,
    /// Linearised steps (each one or more cone programs).
    pub steps: usize,
    /// Cone programs solved.
    pub solves: usize,
    /// Pairs in the worst-residual program's active set at the end (all pairs for
    /// the sum).
    pub active: usize,
    /// Steps accepted.
    pub accepted: usize,
    /// Solves clarabel did not finish (`Solved` or `AlmostSolved`).
    pub solver_failures: usize,
    /// Why the scheme stopped.
    pub stop: framereg_core::Termination,
    /// The same in words, with the numbers.
    pub termination: String,
    /// The final trust radius (radians).
    pub trust_radius: f64,
    /// Per pair (input order) the multiplier of its cone in the last solved SOCP
    /// (worst objective only; sums to 1 over the pairs that hold the worst residual).
    pub multipliers: Option<Vec<f64>>,
}

/// The data in centred, scaled coordinates.
struct Scaled {
    source: Vec<Vector3>,
    target: Vec<Vector3>,
    /// The factor of each pair: `√wᵢ` (worst) or `wᵢ / Σw` (sum).
    factor: Vec<f64>,
    /// Index into the input of each kept pair (those with a positive weight).
    index: Vec<usize>,
    source_centroid: Point3,
    target_centroid: Point3,
    spread: f64,
    objective: Objective,
}

impl Scaled {
    fn new(pairs: &[PointPair], weights: Option<&[f64]>, objective: Objective) -> Self {
        let index: Vec<usize> = (0..pairs.len())
            .filter(|&i| base_weight(weights, i) > 0.0)
            .collect();
        let count = index.len().max(1) as f64;
        let source_centroid = Point3::from(
            index
                .iter()
                .fold(Vector3::zeros(), |a, &i| a + pairs[i].source.coords)
                / count,
        );
        let target_centroid = Point3::from(
            index
                .iter()
                .fold(Vector3::zeros(), |a, &i| a + pairs[i].target.coords)
                / count,
        );
        let spread = (index
            .iter()
            .map(|&i| (pairs[i].source - source_centroid).norm_squared())
            .sum::<f64>()
            / count)
            .sqrt();
        let spread = if spread > 0.0 && spread.is_finite() {
            spread
        } else {
            1.0
        };
        let weight_sum: f64 = index.iter().map(|&i| base_weight(weights, i)).sum();
        let factor = index
            .iter()
            .map(|&i| match objective {
                Objective::Worst => base_weight(weights, i).sqrt(),
                Objective::Sum => base_weight(weights, i) / weight_sum,
            })
            .collect();
        Self {
            source: index
                .iter()
                .map(|&i| (pairs[i].source - source_centroid) / spread)
                .collect(),
            target: index
                .iter()
                .map(|&i| (pairs[i].target - target_centroid) / spread)
                .collect(),
            factor,
            index,
            source_centroid,
            target_centroid,
            spread,
            objective,
        }
    }

    /// `(R, τ)` in scaled coordinates of a transform: `τ = (R c_p + t − c_q) / S`.
    fn to_scaled(&self, isometry: &Isometry3) -> (Rotation3, Vector3) {
        let rotation = isometry.rotation.to_rotation_matrix();
        let tau = (rotation * self.source_centroid.coords + isometry.translation.vector
            - self.target_centroid.coords)
            / self.spread;
        (rotation, tau)
    }

    /// The transform of scaled `(R, τ)`: `t = S τ + c_q − R c_p`.
    fn unscaled(&self, rotation: &Rotation3, tau: &Vector3) -> Isometry3 {
        let translation = self.spread * tau + self.target_centroid.coords
            - rotation * self.source_centroid.coords;
        Isometry3::from_parts(
            Translation3::from(translation),
            framereg_core::quaternion_of_rotation(rotation.matrix()),
        )
    }

    /// The weighted residual `gₖ |eₖ(ω, δ)|` of pair `k` in the linearised model
    /// about `(R₀, τ₀)` (scaled units).
    fn linearised(
        &self,
        k: usize,
        rotation: &Rotation3,
        tau: &Vector3,
        omega: &Vector3,
        delta: &Vector3,
    ) -> f64 {
        let p = &self.source[k];
        // R₀ p + τ₀ − q + δ − R₀ [p]× ω = R₀ (p + ω × p) + τ₀ + δ − q.
        let moved = rotation * (p + omega.cross(p));
        self.factor[k] * (moved + tau + delta - self.target[k]).norm()
    }

    /// The pairs the worst-residual cone program starts with: those within 80 % of
    /// the worst weighted residual, and at least the [`ACTIVE_MINIMUM`] largest.
    fn initial_active(&self, rotation: &Rotation3, tau: &Vector3) -> Vec<usize> {
        let m = self.source.len();
        let residual =
            |k: usize| self.factor[k] * (rotation * self.source[k] + tau - self.target[k]).norm();
        let values: Vec<f64> = (0..m).map(residual).collect();
        let mut order: Vec<usize> = (0..m).collect();
        order.sort_by(|&a, &b| values[b].total_cmp(&values[a]).then(a.cmp(&b)));
        let worst = values.iter().copied().fold(0.0, f64::max);
        let mut active: Vec<usize> = order
            .iter()
            .enumerate()
            .take_while(|(rank, k)| *rank < ACTIVE_MINIMUM || values[**k] >= 0.8 * worst)
            .map(|(_, k)| *k)
            .collect();
        active.sort_unstable();
        active
    }

    /// The objective of scaled `(R, τ)`, in scaled units.
    fn evaluate(&self, rotation: &Rotation3, tau: &Vector3) -> f64 {
        let residual = |k: usize| (rotation * self.source[k] + tau - self.target[k]).norm();
        match self.objective {
            Objective::Worst => (0..self.source.len())
                .map(|k| self.factor[k] * residual(k))
                .fold(0.0, f64::max),
            Objective::Sum => (0..self.source.len())
                .map(|k| self.factor[k] * residual(k))
                .sum(),
        }
    }
}

/// The solution of one linearised step, in scaled units.
struct Step {
    omega: Vector3,
    delta: Vector3,
    /// The model's objective at the step.
    model: f64,
    /// The cone multipliers of the pairs (worst objective).
    multipliers: Option<Vec<f64>>,
}

/// Builds and solves the SOCP at `(R₀, τ₀)` with step scaling `length` and trust
/// radius `radius`; `None` when clarabel does not return a solution.
fn solve_step(
    scaled: &Scaled,
    subset: &[usize],
    rotation: &Rotation3,
    tau: &Vector3,
    length: f64,
    radius: f64,
) -> Option<Step> {
    let m = subset.len();
    let worst = scaled.objective == Objective::Worst;
    // Variables: ω′ (0..3), δ′ (3..6), then u′ (one, or one per pair).
    let variables = 6 + if worst { 1 } else { m };
    let rows = 4 * m + 4;
    let mut row_index = Vec::with_capacity(16 * m + 3);
    let mut column_index = Vec::with_capacity(16 * m + 3);
    let mut values = Vec::with_capacity(16 * m + 3);
    let mut b = vec![0.0; rows];
    let mut cones = Vec::with_capacity(m + 1);
    let r0 = rotation.matrix();
    let inverse_length = 1.0 / length;
    for (slot, &k) in subset.iter().enumerate() {
        let row = 4 * slot;
        let (g, u_column) = if worst {
            (scaled.factor[k], 6)
        } else {
            (1.0, 6 + slot)
        };
        // s₀ = u′.
        row_index.push(row);
        column_index.push(u_column);
        values.push(-1.0);
        // s₁..₃ = g (r⁰/L + δ′ + M ω′), M = −R₀ [p]×.
        let p = &scaled.source[k];
        let residual = r0 * p + tau - scaled.target[k];
        let skew = Matrix3::new(0.0, -p.z, p.y, p.z, 0.0, -p.x, -p.y, p.x, 0.0);
        let jacobian = -(r0 * skew);
        for r in 0..3 {
            b[row + 1 + r] = g * residual[r] * inverse_length;
            for c in 0..3 {
                let value = jacobian[(r, c)];
                if value != 0.0 {
                    row_index.push(row + 1 + r);
                    column_index.push(c);
                    values.push(-g * value);
                }
            }
            row_index.push(row + 1 + r);
            column_index.push(3 + r);
            values.push(-g);
        }
        cones.push(SupportedConeT::SecondOrderConeT(4));
    }
    // The trust region ‖ω′‖ ≤ Δ / L.
    let row = 4 * m;
    b[row] = radius * inverse_length;
    for r in 0..3 {
        row_index.push(row + 1 + r);
        column_index.push(r);
        values.push(-1.0);
    }
    cones.push(SupportedConeT::SecondOrderConeT(4));

    let a = CscMatrix::new_from_triplets(rows, variables, row_index, column_index, values);
    let p = CscMatrix::zeros((variables, variables));
    let mut q = vec![0.0; variables];
    if worst {
        q[6] = 1.0;
    } else {
        for (slot, &k) in subset.iter().enumerate() {
            q[6 + slot] = scaled.factor[k];
        }
    }
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(100)
        .tol_gap_abs(1e-11)
        .tol_gap_rel(1e-11)
        .tol_feas(1e-11)
        .build()
        .ok()?;
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).ok()?;
    solver.solve();
    let solution = &solver.solution;
    if !matches!(
        solution.status,
        SolverStatus::Solved | SolverStatus::AlmostSolved
    ) {
        return None;
    }
    let x = &solution.x;
    if !x.iter().all(|v| v.is_finite()) {
        return None;
    }
    let model = if worst {
        x[6]
    } else {
        subset
            .iter()
            .enumerate()
            .map(|(slot, &k)| scaled.factor[k] * x[6 + slot])
            .sum()
    };
    let multipliers = worst.then(|| (0..m).map(|k| solution.z[4 * k]).collect());
    Some(Step {
        omega: Vector3::new(x[0], x[1], x[2]) * length,
        delta: Vector3::new(x[3], x[4], x[5]) * length,
        model: model * length,
        multipliers,
    })
}

/// Below this objective (scaled units: relative to the source spread) the start
/// fits to rounding and nothing is solved.
const EXACT: f64 = 1e-14;
/// The worst-residual program keeps at least this many pairs (the largest
/// residuals) in its active set; pairs are added whenever the linearised step
/// would push one of the others above the model's worst residual.
const ACTIVE_MINIMUM: usize = 24;
/// The trust radius below which the loop gives up shrinking it (radians).
const SMALLEST_RADIUS: f64 = 1e-14;

/// Minimises `objective` over rigid transforms from `start` (see the module docs).
pub(crate) fn refine(
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    start: Isometry3,
    objective: Objective,
    settings: &SocpParams,
) -> Outcome {
    let scaled = Scaled::new(pairs, weights, objective);
    let (mut rotation, mut tau) = scaled.to_scaled(&start);
    let mut value = scaled.evaluate(&rotation, &tau);
    let start_value = value;
    let mut radius = settings.trust_radius;
    let mut solves = 0;
    let mut accepted = 0;
    let mut solver_failures = 0;
    let mut multipliers: Option<Vec<f64>> = None;
    let mut converged = false;
    let mut termination = String::new();
    let mut stop = framereg_core::Termination::IterationCap;
    if value <= EXACT {
        converged = true;
        stop = framereg_core::Termination::AlreadyOptimal;
        termination = "the start fits every pair to rounding".into();
    }
    let mut active: Vec<usize> = match objective {
        Objective::Worst => scaled.initial_active(&rotation, &tau),
        Objective::Sum => (0..scaled.source.len()).collect(),
    };
    let mut steps = 0;
    while !converged && steps < settings.max_iterations {
        solves += 1;
        // The objective (the worst, or the weighted mean, residual) sets the
        // scale of the step variables.
        let length = value;
        let Some(step) = solve_step(&scaled, &active, &rotation, &tau, length, radius) else {
            steps += 1;
            solver_failures += 1;
            radius *= 0.25;
            if radius < SMALLEST_RADIUS {
                converged = true;
                stop = framereg_core::Termination::Stalled;
                termination = "the cone solver could not improve the estimate further".into();
            }
            continue;
        };
        if objective == Objective::Worst && active.len() < scaled.source.len() {
            // Constraint generation: the step is that of the full program unless it
            // pushes a left-out pair above the model's worst residual.
            let bound = step.model * (1.0 + 1e-9) + EXACT;
            let violated: Vec<usize> = (0..scaled.source.len())
                .filter(|k| active.binary_search(k).is_err())
                .filter(|&k| {
                    scaled.linearised(k, &rotation, &tau, &step.omega, &step.delta) > bound
                })
                .collect();
            if !violated.is_empty() {
                active.extend(violated);
                active.sort_unstable();
                continue;
            }
        }
        steps += 1;
        let step_multipliers = step.multipliers.as_ref().map(|slots| {
            let mut all = vec![0.0; scaled.source.len()];
            for (slot, &k) in active.iter().enumerate() {
                all[k] = slots[slot];
            }
            all
        });
        let predicted = value - step.model;
        if predicted <= settings.tolerance * value {
            converged = true;
            stop = framereg_core::Termination::Converged;
            termination = format!(
                "the linearised problem predicts a relative decrease of {:.2e} (tolerance {:e})",
                (predicted / value).max(0.0),
                settings.tolerance
            );
            multipliers = step_multipliers.or(multipliers);
            break;
        }
        let candidate_rotation = rotation * Rotation3::new(step.omega);
        let candidate_tau = tau + step.delta;
        let candidate = scaled.evaluate(&candidate_rotation, &candidate_tau);
        let actual = value - candidate;
        let ratio = actual / predicted;
        let step_length = step.omega.norm();
        let bounded = step_length >= 0.9 * radius;
        if actual > 0.0 {
            accepted += 1;
            let previous = value;
            rotation = candidate_rotation;
            tau = candidate_tau;
            value = candidate;
            multipliers = step_multipliers;
            if actual <= settings.tolerance * previous && !bounded {
                converged = true;
                stop = framereg_core::Termination::Converged;
                termination = format!(
                    "the objective fell by a relative {:.2e} (tolerance {:e})",
                    actual / previous,
                    settings.tolerance
                );
            }
        }
        if ratio < 0.25 {
            radius = 0.25 * step_length.max(radius * 1e-3).min(radius);
        } else if ratio > 0.75 && bounded {
            radius *= 2.0;
        }
        if !converged && radius < SMALLEST_RADIUS {
            converged = true;
            stop = framereg_core::Termination::Stalled;
            termination = "the trust region collapsed: no step improves the objective".into();
        }
    }
    if !converged {
        termination = format!("max_iterations {} reached", settings.max_iterations);
    }
    let full_multipliers = multipliers.map(|kept| {
        let mut all = vec![0.0; pairs.len()];
        for (k, &i) in scaled.index.iter().enumerate() {
            all[i] = kept[k].max(0.0);
        }
        all
    });
    Outcome {
        target_from_source: scaled.unscaled(&rotation, &tau),
        objective: value * scaled.spread,
        start_objective: start_value * scaled.spread,
        steps,
        solves,
        active: active.len(),
        accepted,
        solver_failures,
        stop,
        termination,
        trust_radius: radius,
        multipliers: full_multipliers,
    }
}

/// What [`Minimax`](super::Minimax) and [`L1`](super::L1) share around [`refine`]:
/// validation, the Kabsch start, the scheme, and the report every SOCP fit carries.
pub(crate) struct Refined {
    /// The Kabsch start's moments, reflection and the figures common to both
    /// methods (the fit still to be given its inliers and weights).
    pub fit: framereg_core::Fit,
    /// The report of the scheme, to which each method adds its figures.
    pub report: framereg_core::IterationReport,
    /// What the scheme found.
    pub outcome: Outcome,
    /// The pairs that took part (positive weight), input order.
    pub mask: Vec<bool>,
    /// The source points' RMS spread (of the pairs that take part).
    pub source_spread: f64,
}

/// [`RegistrationError::TooManyPairs`](framereg_core::RegistrationError::TooManyPairs)
/// above [`MAX_PAIRS`].
fn check_size(pairs: usize, objective: Objective) -> Result<(), framereg_core::RegistrationError> {
    if pairs <= MAX_PAIRS {
        return Ok(());
    }
    let (method, alternative) = match objective {
        Objective::Sum => (
            super::l1::NAME,
            "irls with kernel=l1 reaches the same optimum by reweighting, in linear time",
        ),
        Objective::Worst => (
            super::minimax::NAME,
            "fit a subset (the worst residual of a tolerance check rarely needs them all), \
             or use kabsch",
        ),
    };
    Err(framereg_core::RegistrationError::TooManyPairs {
        method: method.to_string(),
        limit: MAX_PAIRS,
        got: pairs,
        alternative: alternative.to_string(),
    })
}

/// The largest ratio of positive weights the cone-program methods accept. The
/// solver works to a relative tolerance (about 1e-8): a pair lighter than
/// that fraction of the heaviest would not move its optimum.
pub const WEIGHT_RATIO_LIMIT: f64 = 1e8;

/// [`RegistrationError::WeightRange`](framereg_core::RegistrationError::WeightRange)
/// when the positive weights span more than [`WEIGHT_RATIO_LIMIT`].
fn check_weight_range(weights: &[f64]) -> Result<(), framereg_core::RegistrationError> {
    let positive = || weights.iter().enumerate().filter(|(_, w)| **w > 0.0);
    let heaviest = positive().max_by(|a, b| a.1.total_cmp(b.1));
    let lightest = positive().min_by(|a, b| a.1.total_cmp(b.1));
    if let (Some((heaviest, &high)), Some((lightest, &low))) = (heaviest, lightest) {
        let ratio = high / low;
        if ratio > WEIGHT_RATIO_LIMIT {
            return Err(framereg_core::RegistrationError::WeightRange {
                heaviest,
                lightest,
                ratio,
                limit: WEIGHT_RATIO_LIMIT,
            });
        }
    }
    Ok(())
}

/// Validates `problem`, checks its size against [`MAX_PAIRS`] and the range of
/// its weights, starts from Kabsch and runs [`refine`] for `objective`.
pub(crate) fn refine_problem(
    problem: &framereg_core::Problem<'_>,
    min_pairs: usize,
    objective: Objective,
    settings: &SocpParams,
) -> Result<Refined, framereg_core::RegistrationError> {
    use crate::kabsch::fit_moments;
    use crate::parallel::{Parallelism, accumulate_moments_with};
    use framereg_core::{Fit, IterationReport, PointSetGeometry};

    problem.validate(min_pairs)?;
    check_size(problem.len(), objective)?;
    let (pairs, weights) = (problem.pairs(), problem.weights());
    if let Some(weights) = weights {
        check_weight_range(weights)?;
    }
    let moments = accumulate_moments_with(pairs, weights, Parallelism::Auto);
    let start = fit_moments(&moments);
    let outcome = refine(
        pairs,
        weights,
        start.target_from_source,
        objective,
        settings,
    );
    let mask = (0..pairs.len())
        .map(|i| base_weight(weights, i) > 0.0)
        .collect();
    let report = IterationReport::new(outcome.stop, outcome.termination.clone(), outcome.steps)
        .with_extra("cone_programs", outcome.solves as f64)
        .with_extra("accepted_steps", outcome.accepted as f64)
        .with_extra("solver_failures", outcome.solver_failures as f64)
        .with_extra("trust_radius", outcome.trust_radius);
    let source_spread = PointSetGeometry::from_scatter(
        moments.source_centroid(),
        &moments.source_scatter(),
        moments.weight_sum,
    )
    .rms_spread;
    let fit = Fit::new(outcome.target_from_source, 1.0)
        .with_reflection(start.rotation.reflection())
        .with_moments(moments);
    // Coincident points, or finite values whose products overflow, give a
    // fit that is not finite: the typed error instead (found by fuzzing).
    let fit = framereg_core::scaling::finite_fit_or_error(
        fit,
        problem,
        framereg_core::ScaleModel::Rigid,
    )?;
    Ok(Refined {
        fit,
        report,
        outcome,
        mask,
        source_spread,
    })
}
