//! [`Ransac`]: random sample consensus with MSAC scoring, local optimisation, a
//! final least-squares refit on the inliers, adaptive stopping, and exhaustive
//! enumeration for small sets.
//!
//! # The algorithm
//! 0. **The threshold**: the one given ([`RansacParams::threshold`]; one of a
//!    tenth of the points' spread or more gets a warning), else taken from the
//!    data ([`scale`](super::scale): ten robust σ from the best minimal-sample
//!    fits). Both are reported in `diagnostics.extra` as `threshold` and
//!    `robust_scale` (σ: the data's, or the median inlier residual's over
//!    1.538 when the threshold was given).
//! 1. **Check the input** like every estimator: [`Problem::validate`] and
//!    [`Diagnostics::prefit_robust`](framereg_core::Diagnostics::prefit_robust) on all pairs (collinear data is an error, not a
//!    consensus problem; a set that looks collinear only because of a few far
//!    points, a blunder such as a coordinate typed as 1e9, is a warning, and
//!    consensus rejects them).
//! 2. **Hypotheses** (Fischler & Bolles 1981, "Random sample consensus", CACM
//!    24(6)): hypothesis `h` draws three distinct pairs with its own generator,
//!    keyed by the seed and `h` ([`sampler`](super::sampler)); with at most
//!    [`RansacParams::exhaustive_limit`] triples it takes the `h`-th triple
//!    instead, and every triple is tried. Before any solve a sample is rejected
//!    when it is **degenerate** (in either frame, the triangle's smallest height
//!    is at most [`MIN_TRIANGLE_SHAPE`] of its
//!    longest side: a test of the triangle's shape, the same in every unit, see
//!    [`shape`](super::shape)) or fails the **rigid-invariant check** (a rigid motion
//!    keeps distances, so for three inliers `| |pᵢ − pⱼ| − |qᵢ − qⱼ| |` is at most
//!    the threshold for each of the three sides; the test of TEASER++'s
//!    `ScaleInliersSelector` and Open3D's edge-length checker). At 50 % outliers
//!    seven samples in eight contain an outlier and most are rejected here, for
//!    six square roots each.
//! 3. **Minimal solve** of a surviving sample: [`MinimalMethod::Kabsch`] on the
//!    three pairs (the default: symmetric in the three, the noise averaged) or the
//!    paper's [`MinimalMethod::ThreePoint`] frame construction, or any
//!    `dyn Estimator` ([`Ransac::with_minimal_estimator`]).
//! 4. **MSAC scoring** (Torr & Zisserman 2000): the cost `Σ min(rᵢ², τ²)`, lower
//!    is better; a hypothesis whose running cost exceeds the best so far stops
//!    early ([`scoring`](super::scoring)).
//! 5. **Local optimisation** (Chum, Matas & Kittler 2003, "Locally optimized
//!    RANSAC", DAGM; in COLMAP's form, up to ten refits): whenever a hypothesis
//!    beats the best so far, refit on its inliers, re-score, and repeat while the
//!    cost falls.
//! 6. **Adaptive stopping**: with `m` of `n` pairs inliers of the best model, a
//!    sample is all-inlier with probability `P = m(m−1)(m−2) / (n(n−1)(n−2))`
//!    (sampling without replacement), and `k = ⌈log(1 − p) / log(1 − P)⌉`
//!    hypotheses find one with confidence `p` (Fischler & Bolles 1981, §IV;
//!    Hartley & Zisserman 2004, §4.7.1). `p = 1` runs every allowed hypothesis.
//! 7. **Final model**: the (weighted) least-squares refit of the refit estimator
//!    (default [`Kabsch`]) on the best model's inliers, re-classified and refitted
//!    while the inlier set changes (at most [`RansacParams::local_iterations`]
//!    more times). The mask in the result is the set the final fit used.
//!
//! # Parallelism and reproducibility
//! Hypotheses are evaluated in fixed batches of [`BATCH`] indices, in parallel on
//! the rayon pool when it pays ([`RansacParams::parallelism`]). Within a batch the
//! winner is the lowest cost, ties going to the lowest index; local optimisation,
//! the stopping rule and the early-exit bound are updated between batches only.
//! Every decision depends on the hypothesis indices, never on which thread ran
//! them, so the result is the same bits on one thread or many.
//!
//! # Weights and known-good pairs
//! Pairs of zero weight are never sampled and never counted. Known-good pairs
//! ([`RansacParams::known_inliers`], e.g. reference seats) are always inliers:
//! their squared residual counts in full in the cost (so hypotheses that miss them
//! lose), and they are always in the refit. The refits are weighted by the
//! problem's weights.

use std::sync::Arc;

use framereg_core::{
    Estimator, Fit, Isometry3, IterationReport, MethodReport, PairMoments, PointPair, PrefitPolicy,
    Problem, RegistrationError, Termination,
};

use super::contradiction::{contradiction, threshold_near_spread};
use super::scale::{data_scale, source_rms_spread};
use super::shape::{MIN_TRIANGLE_SHAPE, is_flat_sample};
use crate::kabsch::fit_moments;
use crate::parallel::accumulate_moments_with;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::common::{
    base_weight, fit_in_scaled_lengths, geometries_judged, inlier_scale, require_at_least,
    require_positive, require_rigid, subset,
};
use super::prune::{CliquePruning, Prune, fit_pruned};
use super::sampler::{Xoshiro256StarStar, sample_triple, triple_from_rank, triples};
use super::scoring::{CompactModel, MsacScore, Role, Scorer};
use crate::parallel::Parallelism;
use crate::solver::{EstimatorSolver, MinimalSolver, WeightedSolver};
use crate::{Kabsch, ThreePoint};

/// The registry name of [`Ransac`].
pub const NAME: &str = "ransac";

/// Hypotheses per batch: the unit of parallel work, and how often the best model,
/// the stopping rule and the early-exit bound are updated.
pub const BATCH: u64 = 16;

/// From this many pairs on, [`Parallelism::Auto`] evaluates a batch's hypotheses
/// on the rayon pool; below it handing out the work costs more than it saves (the
/// result is the same bits either way).
///
/// Most hypotheses are rejected by the sample checks for a few nanoseconds, so a
/// batch holds little work unless the pairs are many: on the 2-core VM of the
/// `ransac/parallelism` bench group the parallel path did not win at 1 000 to
/// 20 000 pairs (50 % outliers) and only broke even near 50 000 on clean data.
/// The same crossover as [`PARALLEL_CROSSOVER`](crate::parallel::PARALLEL_CROSSOVER).
pub const PARALLEL_PAIRS: usize = crate::parallel::PARALLEL_CROSSOVER;

/// The solver a hypothesis is computed with from its three pairs.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MinimalMethod {
    /// [`Kabsch`] on the three pairs: the least-squares fit, symmetric in them.
    #[default]
    Kabsch,
    /// The paper's exact 3-point frame ([`three_point_transform`](crate::three_point_transform)): exact at the
    /// first pair and along the first side.
    ThreePoint,
}

/// The parameters of [`Ransac`], each with its unit and default.
///
/// ```
/// use framereg_estimators::robust::RansacParams;
/// let params = RansacParams::default().with_threshold(0.5).with_confidence(0.99);
/// assert_eq!((params.threshold, params.confidence, params.max_iterations), (Some(0.5), 0.99, 10_000));
/// assert_eq!(RansacParams::default().threshold, None); // from the data
/// assert!(params.validate().is_ok());
/// assert!(RansacParams::default().with_threshold(-1.0).validate().is_err());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RansacParams {
    /// Inlier distance `τ` (the data's unit): a pair is an inlier when
    /// `|T p − q| ≤ τ`. Also the tolerance of the rigid-invariant sample check
    /// (the degeneracy check is unit-free). `None` (the default) takes it from
    /// the data: ten robust σ ([`scale`](super::scale), which says why ten).
    pub threshold: Option<f64>,
    /// The probability `p` with which the hypotheses tried include an all-inlier
    /// sample (0 < p ≤ 1; 1 runs [`max_iterations`](Self::max_iterations)
    /// hypotheses). Default 0.999.
    pub confidence: f64,
    /// The most hypotheses drawn (≥ 1). Default 10 000, enough for 90 %
    /// outliers at the default confidence.
    pub max_iterations: usize,
    /// The seed of the sampler; `None` (the default) takes the problem's
    /// [`seed`](Problem::seed).
    pub seed: Option<u64>,
    /// Local-optimisation refits per new best model, and extra rounds of the final
    /// refit (0 disables local optimisation). Default 10 (COLMAP's).
    pub local_iterations: usize,
    /// Fewest inliers a consensus needs (≥ 3), else
    /// [`RegistrationError::NoConsensus`]. Default 3.
    pub min_inliers: usize,
    /// With at most this many triples (`C(n, 3)` for `n` usable pairs), every
    /// triple is tried instead of sampling (0 never). Default 5000 (`n ≤ 32`).
    pub exhaustive_limit: u64,
    /// Indices of pairs known to be good (e.g. reference seats): always inliers,
    /// their residual counted in full. Default none.
    pub known_inliers: Vec<usize>,
    /// How hypotheses are solved. Default [`MinimalMethod::Kabsch`].
    pub minimal_solver: MinimalMethod,
    /// Whether hypotheses may be evaluated on the rayon pool (same bits either way).
    /// Default [`Parallelism::Auto`]: parallel from [`PARALLEL_PAIRS`] pairs.
    pub parallelism: Parallelism,
}

impl Default for RansacParams {
    fn default() -> Self {
        Self {
            threshold: None,
            confidence: 0.999,
            max_iterations: 10_000,
            seed: None,
            local_iterations: 10,
            min_inliers: 3,
            exhaustive_limit: 5000,
            known_inliers: Vec::new(),
            minimal_solver: MinimalMethod::Kabsch,
            parallelism: Parallelism::Auto,
        }
    }
}

impl RansacParams {
    /// The same parameters with another inlier [`threshold`](Self::threshold).
    #[must_use]
    pub fn with_threshold(mut self, threshold: f64) -> Self {
        self.threshold = Some(threshold);
        self
    }

    /// The same parameters with the threshold taken from the data (the default).
    #[must_use]
    pub fn with_threshold_from_data(mut self) -> Self {
        self.threshold = None;
        self
    }

    /// The same parameters with another [`confidence`](Self::confidence).
    #[must_use]
    pub fn with_confidence(mut self, confidence: f64) -> Self {
        self.confidence = confidence;
        self
    }

    /// The same parameters with another [`max_iterations`](Self::max_iterations).
    #[must_use]
    pub fn with_max_iterations(mut self, max_iterations: usize) -> Self {
        self.max_iterations = max_iterations;
        self
    }

    /// The same parameters with a fixed [`seed`](Self::seed) (instead of the
    /// problem's).
    #[must_use]
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = Some(seed);
        self
    }

    /// The same parameters with another [`local_iterations`](Self::local_iterations).
    #[must_use]
    pub fn with_local_iterations(mut self, local_iterations: usize) -> Self {
        self.local_iterations = local_iterations;
        self
    }

    /// The same parameters with another [`min_inliers`](Self::min_inliers).
    #[must_use]
    pub fn with_min_inliers(mut self, min_inliers: usize) -> Self {
        self.min_inliers = min_inliers;
        self
    }

    /// The same parameters with another [`exhaustive_limit`](Self::exhaustive_limit).
    #[must_use]
    pub fn with_exhaustive_limit(mut self, exhaustive_limit: u64) -> Self {
        self.exhaustive_limit = exhaustive_limit;
        self
    }

    /// The same parameters with known-good pairs ([`known_inliers`](Self::known_inliers)).
    #[must_use]
    pub fn with_known_inliers(mut self, known_inliers: Vec<usize>) -> Self {
        self.known_inliers = known_inliers;
        self
    }

    /// The same parameters with another [`minimal_solver`](Self::minimal_solver).
    #[must_use]
    pub fn with_minimal_solver(mut self, minimal_solver: MinimalMethod) -> Self {
        self.minimal_solver = minimal_solver;
        self
    }

    /// The same parameters with another [`parallelism`](Self::parallelism).
    #[must_use]
    pub fn with_parallelism(mut self, parallelism: Parallelism) -> Self {
        self.parallelism = parallelism;
        self
    }

    /// Checks every range (the known inliers are checked against each problem).
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), RegistrationError> {
        if let Some(threshold) = self.threshold {
            require_positive("threshold", threshold, "the data's length unit")?;
        }
        if !(self.confidence > 0.0 && self.confidence <= 1.0) {
            return Err(RegistrationError::invalid_parameter(
                "confidence",
                format!("must be in (0, 1], got {}", self.confidence),
            ));
        }
        require_at_least("max-iterations", self.max_iterations, 1)?;
        require_at_least("min-inliers", self.min_inliers, 3)?;
        Ok(())
    }
}

/// Random sample consensus for rigid registration with MSAC scoring, local
/// optimisation and a least-squares refit on the inliers (see the [module
/// docs](self) for the algorithm and its literature).
///
/// ```
/// use framereg_core::{Estimator, Isometry3, Point3, PointPair, Problem, Vector3};
/// use framereg_estimators::robust::{Ransac, RansacParams};
/// let world_from_robot = Isometry3::new(Vector3::new(500.0, -200.0, 30.0), Vector3::new(0.1, -0.2, 0.9));
/// let mut pairs: Vec<PointPair> = (0..40)
///     .map(|i| {
///         let f = i as f64;
///         let p = Point3::new(300.0 * f.sin(), 200.0 * (1.3 * f).cos(), 10.0 * f);
///         PointPair::new(p, world_from_robot * p)
///     })
///     .collect();
/// pairs[7].target.x += 25.0; // a mis-docked seat
/// pairs[21].target.z -= 40.0; // a value typed wrong
/// let ransac = Ransac::new(RansacParams::default().with_threshold(0.5))?;
/// let registration = ransac.estimate(&Problem::new(&pairs))?;
/// let mask = registration.inliers.as_ref().unwrap();
/// assert!(!mask[7] && !mask[21] && registration.inlier_count() == 38);
/// let error = registration.target_from_source.inverse() * world_from_robot;
/// assert!(error.translation.vector.norm() < 1e-9);
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Ransac {
    params: RansacParams,
    minimal: Arc<dyn MinimalSolver>,
    refit: Arc<dyn WeightedSolver>,
    /// Whether the pairs are pruned by maximum clique first.
    prune: Prune,
}

impl Default for Ransac {
    fn default() -> Self {
        Self {
            params: RansacParams::default(),
            minimal: Arc::new(Kabsch::new()),
            refit: Arc::new(Kabsch::new()),
            prune: Prune::None,
        }
    }
}

/// The built-in minimal solver `method` names.
fn minimal_solver_for(method: MinimalMethod) -> Arc<dyn MinimalSolver> {
    match method {
        MinimalMethod::Kabsch => Arc::new(Kabsch::new()),
        MinimalMethod::ThreePoint => Arc::new(ThreePoint::new()),
    }
}

impl Ransac {
    /// The method with `params` (minimal solver as the params say, [`Kabsch`]
    /// refit).
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] when a parameter is out of range.
    ///
    /// ```
    /// use framereg_core::Estimator;
    /// use framereg_estimators::robust::{MinimalMethod, Ransac, RansacParams};
    /// let ransac = Ransac::new(RansacParams::default().with_minimal_solver(MinimalMethod::ThreePoint))?;
    /// assert_eq!((ransac.name(), ransac.min_pairs()), ("ransac", 3));
    /// assert_eq!(ransac.minimal_solver().name(), "three-point");
    /// assert!(Ransac::new(RansacParams::default().with_confidence(1.5)).is_err());
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn new(params: RansacParams) -> Result<Self, RegistrationError> {
        params.validate()?;
        Ok(Self {
            minimal: minimal_solver_for(params.minimal_solver),
            params,
            refit: Arc::new(Kabsch::new()),
            prune: Prune::None,
        })
    }

    /// The same method computing hypotheses with any estimator (called through
    /// [`EstimatorSolver`] on three pairs; a sample it rejects with an error is
    /// skipped).
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] when the estimator needs more than
    /// three pairs or estimates a scale.
    ///
    /// ```
    /// use std::sync::Arc;
    /// use framereg_estimators::{Horn, robust::Ransac};
    /// let ransac = Ransac::default().with_minimal_estimator(Arc::new(Horn::new()))?;
    /// assert_eq!(ransac.minimal_solver().name(), "horn");
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn with_minimal_estimator(
        self,
        estimator: Arc<dyn Estimator>,
    ) -> Result<Self, RegistrationError> {
        if estimator.min_pairs() > 3 {
            return Err(RegistrationError::invalid_parameter(
                "minimal",
                format!(
                    "`{}` needs {} pairs; a minimal solver works on three",
                    estimator.name(),
                    estimator.min_pairs()
                ),
            ));
        }
        self.with_minimal_solver(Arc::new(EstimatorSolver::new(estimator)))
    }

    /// The same method computing hypotheses with any [`MinimalSolver`]; it must be
    /// rigid.
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] when the solver estimates a scale.
    ///
    /// ```
    /// use std::sync::Arc;
    /// use framereg_estimators::{ThreePoint, Umeyama, robust::Ransac};
    /// let ransac = Ransac::default().with_minimal_solver(Arc::new(ThreePoint::new()))?;
    /// assert_eq!(ransac.minimal_solver().name(), "three-point");
    /// assert!(Ransac::default().with_minimal_solver(Arc::new(Umeyama::new())).is_err());
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn with_minimal_solver(
        mut self,
        solver: Arc<dyn MinimalSolver>,
    ) -> Result<Self, RegistrationError> {
        require_rigid("minimal", solver.name(), solver.estimates_scale(), "RANSAC")?;
        self.minimal = solver;
        Ok(self)
    }

    /// The same method with another estimator for the final (and local) refits on
    /// the inliers (called through [`EstimatorSolver`]); it must be rigid.
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] when the estimator estimates a scale.
    ///
    /// ```
    /// use std::sync::Arc;
    /// use framereg_estimators::{Horn, robust::Ransac};
    /// let ransac = Ransac::default().with_refit_estimator(Arc::new(Horn::new()))?;
    /// assert_eq!(ransac.refit_solver().name(), "horn");
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn with_refit_estimator(
        self,
        estimator: Arc<dyn Estimator>,
    ) -> Result<Self, RegistrationError> {
        self.with_refit_solver(Arc::new(EstimatorSolver::new(estimator)))
    }

    /// The same method with any [`WeightedSolver`] for the final (and local)
    /// refits on the inliers; it must be rigid.
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] when the solver estimates a scale.
    ///
    /// ```
    /// use std::sync::Arc;
    /// use framereg_estimators::{Horn, robust::Ransac};
    /// let ransac = Ransac::default().with_refit_solver(Arc::new(Horn::new()))?;
    /// assert_eq!(ransac.refit_solver().name(), "horn");
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn with_refit_solver(
        mut self,
        solver: Arc<dyn WeightedSolver>,
    ) -> Result<Self, RegistrationError> {
        require_rigid("refit", solver.name(), solver.estimates_scale(), "RANSAC")?;
        self.refit = solver;
        Ok(self)
    }

    /// The same method run on the maximum clique of the consistency graph
    /// ([`Prune::Clique`], the noise bound from the data; see
    /// [`prune`](super::prune)), or on every pair ([`Prune::None`], the default).
    ///
    /// ```
    /// use framereg_estimators::robust::{Ransac, Prune};
    /// let method = Ransac::default().with_prune(Prune::Clique);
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
    pub fn params(&self) -> &RansacParams {
        &self.params
    }

    /// The solver hypotheses are computed with.
    pub fn minimal_solver(&self) -> &dyn MinimalSolver {
        self.minimal.as_ref()
    }

    /// The solver of the refits on the inliers.
    pub fn refit_solver(&self) -> &dyn WeightedSolver {
        self.refit.as_ref()
    }
}

/// What one hypothesis came to.
#[derive(Debug, Clone, Copy)]
enum Outcome {
    /// The sample's triangle is too flat in one frame (a unit-free shape test).
    Degenerate,
    /// The sample's distances disagree between the frames.
    Inconsistent,
    /// The minimal solver returned an error or a non-finite transform.
    SolverFailed,
    /// The running cost passed the best cost so far.
    BailedOut,
    /// Scored in full.
    Scored(Isometry3, MsacScore),
}

/// A model with its score.
#[derive(Debug, Clone, Copy)]
struct Scored {
    target_from_source: Isometry3,
    score: MsacScore,
}

/// Counters for the diagnostics.
#[derive(Debug, Default, Clone, Copy)]
struct Counters {
    hypotheses: u64,
    degenerate: u64,
    inconsistent: u64,
    solver_failed: u64,
    bailed_out: u64,
    scored: u64,
    local_steps: u64,
    local_runs: u64,
}

/// Everything a hypothesis needs, shared by the threads.
struct Context<'a> {
    pairs: &'a [PointPair],
    usable: &'a [usize],
    scorer: Scorer<'a>,
    threshold: f64,
    seed: u64,
    exhaustive: bool,
}

impl Ransac {
    fn hypothesis(&self, context: &Context<'_>, index: u64, bail_out: f64) -> Outcome {
        let usable = context.usable;
        let [a, b, c] = if context.exhaustive {
            triple_from_rank(index)
        } else {
            let mut rng = Xoshiro256StarStar::for_stream(context.seed, index);
            sample_triple(&mut rng, usable.len())
        };
        let sample = [
            context.pairs[usable[a]],
            context.pairs[usable[b]],
            context.pairs[usable[c]],
        ];
        let tau = context.threshold;
        if is_flat_sample(&sample) {
            return Outcome::Degenerate;
        }
        if !is_rigidly_consistent(&sample, tau) {
            return Outcome::Inconsistent;
        }
        let Some(hypothesis) = self.minimal.solve_minimal(&sample) else {
            return Outcome::SolverFailed;
        };
        let target_from_source = hypothesis.target_from_source;
        match context
            .scorer
            .score(&CompactModel::new(&target_from_source), bail_out)
        {
            Some(score) => Outcome::Scored(target_from_source, score),
            None => Outcome::BailedOut,
        }
    }

    /// A least-squares refit on the inliers of `model` for local optimisation, or
    /// `None` when there is nothing to refit.
    fn local_refit(
        &self,
        context: &Context<'_>,
        weights: Option<&[f64]>,
        model: &Isometry3,
        mask: &mut Vec<bool>,
    ) -> Option<Isometry3> {
        let count = context.scorer.mask(&CompactModel::new(model), mask);
        if count < 3 {
            return None;
        }
        let masked: Vec<f64> = mask
            .iter()
            .enumerate()
            .map(|(i, &inlier)| if inlier { base_weight(weights, i) } else { 0.0 })
            .collect();
        self.refit
            .solve_weighted(context.pairs, Some(&masked))
            .map(|fit| fit.target_from_source)
    }

    /// Local optimisation from `start`: refit on the inliers and re-score while the
    /// cost falls (Chum, Matas & Kittler 2003).
    fn optimise_locally(
        &self,
        context: &Context<'_>,
        weights: Option<&[f64]>,
        start: Scored,
        counters: &mut Counters,
    ) -> Scored {
        let mut current = start;
        let mut mask = Vec::with_capacity(context.pairs.len());
        counters.local_runs += 1;
        for _ in 0..self.params.local_iterations {
            let Some(candidate) =
                self.local_refit(context, weights, &current.target_from_source, &mut mask)
            else {
                break;
            };
            let Some(score) = context
                .scorer
                .score(&CompactModel::new(&candidate), f64::INFINITY)
            else {
                break;
            };
            counters.local_steps += 1;
            if score.cost < current.score.cost {
                current = Scored {
                    target_from_source: candidate,
                    score,
                };
            } else {
                break;
            }
        }
        current
    }
}

/// What the hypothesis search found.
struct Search {
    /// The best model after local optimisation, if any sample was scored.
    best: Option<Scored>,
    counters: Counters,
    /// Hypotheses needed for the confidence (`u64::MAX` while unknown).
    required: u64,
}

/// The final refit and the inlier set it used.
struct Refit {
    fitted: Fit,
    mask: Vec<bool>,
    rounds: usize,
}

impl Ransac {
    /// Evaluates hypotheses batch by batch until the confidence is reached or the
    /// budget is spent (see the module docs for why the result does not depend on
    /// the threads).
    fn search(
        &self,
        context: &Context<'_>,
        weights: Option<&[f64]>,
        budget: u64,
        parallel: bool,
    ) -> Search {
        let params = &self.params;
        let usable = context.usable.len();
        let exhaustive = context.exhaustive;
        let mut counters = Counters::default();
        let mut best: Option<Scored> = None;
        // Hypotheses needed for the confidence (unbounded until a model is found).
        let mut required = u64::MAX;
        let mut start = 0;
        while start < budget && counters.hypotheses < required {
            let end = (start + BATCH).min(budget);
            let bail_out = best.map_or(f64::INFINITY, |b| b.score.cost);
            let outcomes: Vec<Outcome> = if parallel {
                (start..end)
                    .into_par_iter()
                    .map(|h| self.hypothesis(context, h, bail_out))
                    .collect()
            } else {
                (start..end)
                    .map(|h| self.hypothesis(context, h, bail_out))
                    .collect()
            };
            counters.hypotheses += end - start;
            let mut batch_best: Option<Scored> = None;
            for outcome in outcomes {
                match outcome {
                    Outcome::Degenerate => counters.degenerate += 1,
                    Outcome::Inconsistent => counters.inconsistent += 1,
                    Outcome::SolverFailed => counters.solver_failed += 1,
                    Outcome::BailedOut => counters.bailed_out += 1,
                    Outcome::Scored(target_from_source, score) => {
                        counters.scored += 1;
                        if batch_best.is_none_or(|b| score.cost < b.score.cost) {
                            batch_best = Some(Scored {
                                target_from_source,
                                score,
                            });
                        }
                    }
                }
            }
            if let Some(candidate) = batch_best
                && best.is_none_or(|b| candidate.score.cost < b.score.cost)
            {
                best = Some(self.optimise_locally(context, weights, candidate, &mut counters));
                if !exhaustive {
                    let inliers = best.map_or(0, |b| b.score.inliers);
                    required = required_hypotheses(inliers, usable, params.confidence, u64::MAX);
                }
            }
            start = end;
        }
        Search {
            best,
            counters,
            required,
        }
    }

    /// The least-squares refit on the inliers of `model`, re-classified and
    /// refitted while the inlier set changes (at most `local_iterations` more
    /// times); the mask returned is the one the last fit used.
    fn final_refit(
        &self,
        problem: &Problem<'_>,
        context: &Context<'_>,
        model: &Isometry3,
    ) -> Result<Refit, RegistrationError> {
        let params = &self.params;
        let (pairs, weights) = (problem.pairs(), problem.weights());
        let required_inliers = params.min_inliers;
        let mut mask = Vec::with_capacity(pairs.len());
        let mut count = context.scorer.mask(&CompactModel::new(model), &mut mask);
        let mut rounds = 0;
        loop {
            if count < required_inliers {
                return Err(RegistrationError::NoConsensus {
                    best_inliers: count,
                    required: required_inliers,
                });
            }
            let (chosen, chosen_weights) = subset(pairs, weights, &mask);
            let refit_problem = problem.with_pairs(&chosen, chosen_weights.as_deref());
            // The inliers alone may be coincident or collinear although the whole
            // set is not: that is an error, not a fit.
            // Judged with floored weights: one huge weight among the inliers does
            // not make the others' points coincident.
            let moments = PairMoments::accumulate(&chosen, chosen_weights.as_deref());
            geometries_judged(&refit_problem, &moments, PrefitPolicy::Strict)?;
            let fitted = self
                .refit
                .solve_weighted(&chosen, chosen_weights.as_deref())
                .ok_or(RegistrationError::NoConsensus {
                    best_inliers: count,
                    required: required_inliers,
                })?;
            rounds += 1;
            let fitted_mask = mask.clone();
            count = context
                .scorer
                .mask(&CompactModel::new(&fitted.target_from_source), &mut mask);
            if mask == fitted_mask || rounds > params.local_iterations {
                return Ok(Refit {
                    fitted,
                    mask: fitted_mask,
                    rounds,
                });
            }
        }
    }
}

/// Whether the three side lengths agree between the frames to within `tolerance`.
fn is_rigidly_consistent(sample: &[PointPair; 3], tolerance: f64) -> bool {
    let side = |i: usize, j: usize| {
        let source = (sample[i].source - sample[j].source).norm();
        let target = (sample[i].target - sample[j].target).norm();
        (source - target).abs() <= tolerance
    };
    side(0, 1) && side(0, 2) && side(1, 2)
}

/// The hypotheses needed to draw an all-inlier sample with confidence `p` when
/// `inliers` of `usable` pairs are inliers (sampling three without replacement),
/// at most `cap`.
///
/// ```
/// use framereg_estimators::robust::ransac::required_hypotheses;
/// // Half inliers among many pairs: log(0.001) / log(1 − 1/8) ≈ 51.7.
/// assert_eq!(required_hypotheses(500_000, 1_000_000, 0.999, u64::MAX), 52);
/// assert_eq!(required_hypotheses(10, 10, 0.999, 100), 1);
/// assert_eq!(required_hypotheses(2, 10, 0.999, 100), 100);
/// assert_eq!(required_hypotheses(9, 10, 1.0, 100), 100);
/// ```
pub fn required_hypotheses(inliers: usize, usable: usize, confidence: f64, cap: u64) -> u64 {
    if confidence >= 1.0 {
        return cap;
    }
    if inliers < 3 || usable < 3 {
        return cap;
    }
    let (m, n) = (inliers.min(usable) as f64, usable as f64);
    let all_inliers = (m / n) * ((m - 1.0) / (n - 1.0)) * ((m - 2.0) / (n - 2.0));
    if all_inliers >= 1.0 {
        return 1.min(cap);
    }
    let needed = (1.0 - confidence).ln() / (-all_inliers).ln_1p();
    if !needed.is_finite() || needed >= cap as f64 {
        cap
    } else {
        (needed.ceil() as u64).clamp(1, cap)
    }
}

impl Estimator for Ransac {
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
            return fit_pruned(
                &CliquePruning::default(),
                problem,
                &self.params.known_inliers,
                |pruned| unpruned.fit(pruned),
            );
        }
        // Scaled lengths (common::fit_in_scaled_lengths): a given threshold is
        // scaled with the coordinates.
        // Its weights are the problem's, masked: they scale with them.
        fit_in_scaled_lengths(problem, self.min_pairs(), false, |scaled, length| {
            if length == 1.0 {
                return self.fit_as_given(scaled);
            }
            let params = RansacParams {
                threshold: self.params.threshold.map(|threshold| threshold * length),
                ..self.params.clone()
            };
            Self {
                params,
                ..self.clone()
            }
            .fit_as_given(scaled)
        })
    }
}

impl Ransac {
    /// [`Estimator::fit`] on the problem as given (no pruning, no scaling).
    fn fit_as_given(&self, problem: &Problem<'_>) -> Result<Fit, RegistrationError> {
        let params = &self.params;
        problem.validate(self.min_pairs())?;
        let pairs = problem.pairs();
        let weights = problem.weights();
        let n = pairs.len();
        for &index in &params.known_inliers {
            if index >= n {
                return Err(RegistrationError::invalid_parameter(
                    "known-inliers",
                    format!("pair {index} does not exist: the problem has {n} pairs"),
                ));
            }
            if base_weight(weights, index) <= 0.0 {
                return Err(RegistrationError::invalid_parameter(
                    "known-inliers",
                    format!("pair {index} is marked known-good but has weight 0"),
                ));
            }
        }
        let roles: Option<Vec<Role>> = (weights.is_some() || !params.known_inliers.is_empty())
            .then(|| {
                let mut roles: Vec<Role> = (0..n)
                    .map(|i| {
                        if base_weight(weights, i) > 0.0 {
                            Role::Normal
                        } else {
                            Role::Ignored
                        }
                    })
                    .collect();
                for &index in &params.known_inliers {
                    roles[index] = Role::Known;
                }
                roles
            });
        let usable: Vec<usize> = match &roles {
            Some(roles) => (0..n).filter(|&i| roles[i] != Role::Ignored).collect(),
            None => (0..n).collect(),
        };
        let seed = params.seed.unwrap_or(problem.seed());
        let spread = source_rms_spread(pairs, &usable);
        let mut warnings = Vec::new();
        let (threshold, data_sigma) = match params.threshold {
            Some(threshold) => {
                warnings.extend(threshold_near_spread("threshold", threshold, spread));
                (threshold, None)
            }
            None => {
                let found = data_scale(
                    pairs,
                    weights,
                    seed,
                    params.confidence,
                    params.max_iterations as u64,
                    params.exhaustive_limit,
                )?;
                (found.threshold, Some(found.sigma))
            }
        };
        let all_triples = triples(usable.len());
        let exhaustive = all_triples <= params.exhaustive_limit;
        let budget = if exhaustive {
            all_triples
        } else {
            params.max_iterations as u64
        };
        let context = Context {
            pairs,
            usable: &usable,
            scorer: Scorer::new(pairs, roles.as_deref(), threshold),
            threshold,
            seed,
            exhaustive,
        };
        let parallel = match params.parallelism {
            Parallelism::Auto => n >= PARALLEL_PAIRS,
            Parallelism::Sequential => false,
            Parallelism::Parallel => true,
        };

        let Search {
            best,
            counters,
            required,
        } = self.search(&context, weights, budget, parallel);

        let Some(best) = best else {
            return Err(RegistrationError::NoScoredHypothesis {
                hypotheses: counters.hypotheses,
                degenerate: counters.degenerate,
                inconsistent: counters.inconsistent,
                solver_failed: counters.solver_failed,
                shape_tolerance: MIN_TRIANGLE_SHAPE,
                threshold,
            });
        };

        // The final model: the least-squares refit on the inliers, re-classified
        // and refitted while the inlier set changes.
        let Refit {
            fitted,
            mask: fitted_mask,
            rounds: refit_rounds,
        } = self.final_refit(problem, &context, &best.target_from_source)?;

        let inlier_count = fitted_mask.iter().filter(|&&inlier| inlier).count();
        let reached = counters.hypotheses >= required;
        let (stop, termination) = if exhaustive {
            (
                Termination::Exhausted,
                format!(
                    "exhaustive: all {all_triples} triples of {} usable pairs tried",
                    usable.len()
                ),
            )
        } else if params.confidence >= 1.0 {
            (
                Termination::ConfidenceReached,
                format!("confidence 1: all {} hypotheses drawn", counters.hypotheses),
            )
        } else if reached {
            (
                Termination::ConfidenceReached,
                format!(
                    "confidence {} reached after {} hypotheses ({} needed for {} inliers of {})",
                    params.confidence,
                    counters.hypotheses,
                    required,
                    best.score.inliers,
                    usable.len()
                ),
            )
        } else {
            let needed = if required == u64::MAX {
                "more".to_string()
            } else {
                required.to_string()
            };
            (
                Termination::IterationCap,
                format!(
                    "max_iterations {} reached before confidence {} ({needed} hypotheses needed \
                     for {} inliers of {})",
                    params.max_iterations,
                    params.confidence,
                    best.score.inliers,
                    usable.len()
                ),
            )
        };
        // σ: the data's, or (with a given threshold) the inliers' median
        // residual over its Gaussian value.
        let robust_scale = data_sigma
            .unwrap_or_else(|| inlier_scale(&fitted.target_from_source, pairs, &fitted_mask));
        // A mirrored frame: a handful of pairs the rest contradict, or a
        // reflection in the least-squares fit of every pair.
        let moments = accumulate_moments_with(pairs, weights, Parallelism::Auto);
        let all_pairs_reflection = fit_moments(&moments).rotation.reflection();
        warnings.extend(contradiction(
            inlier_count,
            usable.len(),
            all_pairs_reflection,
            fitted.reflection,
        ));
        let final_weights: Vec<f64> = fitted_mask
            .iter()
            .enumerate()
            .map(|(i, &inlier)| if inlier { base_weight(weights, i) } else { 0.0 })
            .collect();
        let final_score = context
            .scorer
            .score(
                &CompactModel::new(&fitted.target_from_source),
                f64::INFINITY,
            )
            .map_or(f64::NAN, |s| s.cost);
        let report = IterationReport::new(stop, termination, counters.hypotheses as usize)
            .with_hypotheses(counters.hypotheses)
            .with_inliers(inlier_count)
            .with_extra("scored_hypotheses", counters.scored as f64)
            .with_extra("rejected_degenerate", counters.degenerate as f64)
            .with_extra("rejected_inconsistent", counters.inconsistent as f64)
            .with_extra("rejected_by_solver", counters.solver_failed as f64)
            .with_extra("bailed_out", counters.bailed_out as f64)
            .with_extra("local_optimisations", counters.local_runs as f64)
            .with_extra("local_refits", counters.local_steps as f64)
            .with_extra("refit_rounds", refit_rounds as f64)
            .with_extra("exhaustive", if exhaustive { 1.0 } else { 0.0 })
            .with_extra("threshold", threshold)
            .with_extra("robust_scale", robust_scale)
            .with_extra(
                "threshold_from_data",
                f64::from(u8::from(data_sigma.is_some())),
            )
            .with_extra("inlier_ratio", inlier_count as f64 / usable.len() as f64)
            .with_extra("msac_cost", final_score);
        // Unknown (no model with three inliers yet) is left out rather than infinite,
        // so that the report stays finite and round-trips through JSON.
        let report = match (exhaustive, required) {
            (true, _) => report.with_extra("required_hypotheses", all_triples as f64),
            (false, u64::MAX) => report,
            (false, required) => report.with_extra("required_hypotheses", required as f64),
        };
        let fit = Fit::new(fitted.target_from_source, 1.0)
            .with_reflection(fitted.reflection)
            .with_report(MethodReport::Iterative(report))
            .with_inliers(fitted_mask)
            .with_weights(final_weights)
            .with_moments(moments);
        Ok(warnings.into_iter().fold(fit, Fit::with_warning))
    }
}
