//! The solver seams inside the robust methods: a minimal solver (three pairs → a
//! hypothesis) and a weighted solver (pairs and weights → a fit).
//!
//! A consensus method is three parts (the split of rust-cv's `sample-consensus`
//! and `arrsac` crates): the *model* (a rigid transform), the *minimal solver*
//! that makes one from a sample, and the *consensus* loop that scores and refines.
//! [`Ransac`](crate::Ransac) draws hypotheses with any [`MinimalSolver`] and
//! refits on the inliers with any [`WeightedSolver`]; both traits are object safe,
//! so solvers are swapped as `Arc<dyn …>`.
//!
//! [`Kabsch`], [`Umeyama`], [`Horn`] and [`ThreePoint`] implement both, on the
//! allocation-free kernels (no validation, no diagnostics: the consensus loop
//! validated the problem once). [`EstimatorSolver`] adapts any [`Estimator`],
//! a user's own included, through its cheap [`Estimator::fit`].
//!
//! ```
//! use std::sync::Arc;
//! use framereg_core::{Isometry3, Point3, PointPair, Vector3};
//! use framereg_estimators::solver::{EstimatorSolver, MinimalSolver, WeightedSolver};
//! use framereg_estimators::{Horn, Kabsch, ThreePoint};
//! let truth = Isometry3::new(Vector3::new(10.0, -4.0, 2.0), Vector3::new(0.3, 0.1, -0.2));
//! let sample = [[0.0, 0.0, 0.0], [150.0, 0.0, 0.0], [0.0, 150.0, 0.0]]
//!     .map(|p| PointPair::new(Point3::from(p), truth * Point3::from(p)));
//! let solvers: [Arc<dyn MinimalSolver>; 3] = [
//!     Arc::new(Kabsch::new()),
//!     Arc::new(ThreePoint::new()),
//!     Arc::new(EstimatorSolver::new(Arc::new(Horn::new()))),
//! ];
//! for solver in &solvers {
//!     let hypothesis = solver.solve_minimal(&sample).expect("a proper triangle");
//!     let error = hypothesis.target_from_source.inverse() * truth;
//!     assert!(error.translation.vector.norm() < 1e-12, "{}", solver.name());
//! }
//! let fit = Kabsch::new().solve_weighted(&sample, Some(&[1.0, 2.0, 1.0])).unwrap();
//! assert!((fit.target_from_source.inverse() * truth).rotation.angle() < 1e-14);
//! ```

use std::sync::Arc;

use framereg_core::{Estimator, Fit, Isometry3, PointPair, Problem};
use serde::{Deserialize, Serialize};

use crate::horn::Horn;
use crate::kabsch::{Kabsch, kabsch_with};
use crate::parallel::Parallelism;
use crate::robust::common::CentredPairs;
use crate::three_point::{ThreePoint, three_point_transform};
use crate::umeyama::{Umeyama, umeyama_with};

/// What a minimal solver makes of three pairs: `target ≈ scale · target_from_source
/// * source` (scale exactly 1 for rigid solvers).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Hypothesis {
    /// The rigid part.
    pub target_from_source: Isometry3,
    /// The uniform scale.
    pub scale: f64,
}

impl Hypothesis {
    /// A rigid hypothesis, or `None` when it is not finite.
    ///
    /// ```
    /// use framereg_core::Isometry3;
    /// use framereg_estimators::solver::Hypothesis;
    /// assert!(Hypothesis::rigid(Isometry3::identity()).is_some());
    /// ```
    pub fn rigid(target_from_source: Isometry3) -> Option<Self> {
        Self::similarity(target_from_source, 1.0)
    }

    /// A hypothesis with a scale, or `None` when anything in it is not finite.
    ///
    /// ```
    /// use framereg_core::Isometry3;
    /// use framereg_estimators::solver::Hypothesis;
    /// assert!(Hypothesis::similarity(Isometry3::identity(), f64::NAN).is_none());
    /// ```
    pub fn similarity(target_from_source: Isometry3, scale: f64) -> Option<Self> {
        let finite = scale.is_finite()
            && target_from_source
                .translation
                .vector
                .iter()
                .all(|x| x.is_finite())
            && target_from_source
                .rotation
                .coords
                .iter()
                .all(|x| x.is_finite());
        finite.then_some(Self {
            target_from_source,
            scale,
        })
    }
}

/// Three pairs → a transform: what a consensus method draws hypotheses with.
///
/// The sample is not validated beyond what the consensus loop did (finite
/// values); a solver returns `None` for a sample it cannot solve (degenerate for
/// it, or a non-finite result), and the loop skips it.
pub trait MinimalSolver: Send + Sync + std::fmt::Debug {
    /// The solver's name, as the registry spells the method (e.g. `"kabsch"`).
    fn name(&self) -> &str;

    /// Whether the solver estimates a scale (a rigid consensus refuses it).
    fn estimates_scale(&self) -> bool {
        false
    }

    /// The transform the three pairs give, or `None`.
    fn solve_minimal(&self, sample: &[PointPair; 3]) -> Option<Hypothesis>;
}

/// Pairs and weights → a fit: the non-minimal solver of a consensus refit and of
/// the reweighting methods.
///
/// `weights` holds one weight `≥ 0` per pair (`None`: all ones); pairs of weight 0
/// take no part. The input is not validated: a solver returns `None` when fewer
/// than three pairs have a positive weight, when it fails, or when the result is
/// not finite.
pub trait WeightedSolver: Send + Sync + std::fmt::Debug {
    /// The solver's name, as the registry spells the method (e.g. `"kabsch"`).
    fn name(&self) -> &str;

    /// Whether the solver estimates a scale (a rigid method refuses it).
    fn estimates_scale(&self) -> bool {
        false
    }

    /// The weighted fit, or `None`.
    fn solve_weighted(&self, pairs: &[PointPair], weights: Option<&[f64]>) -> Option<Fit>;

    /// The same fit on pairs prepared once for the repeated solves of a
    /// reweighting method ([`PreparedPairs`]), one weight per pair. The default
    /// solves [`PreparedPairs::pairs`]; [`Kabsch`] overrides it with a pass over
    /// the prepared columns.
    fn solve_prepared(&self, prepared: &PreparedPairs<'_>, weights: &[f64]) -> Option<Fit> {
        self.solve_weighted(prepared.pairs(), Some(weights))
    }
}

/// Pairs prepared once for the many weighted solves of IRLS and GNC: the offsets
/// of every point from the coordinate-wise median of its frame, by coordinate,
/// so that far-away coordinates keep their digits and a blunder in the first
/// pair (which the one-pass kernels sum about) cannot spoil them.
#[derive(Debug, Clone)]
pub struct PreparedPairs<'a> {
    pairs: &'a [PointPair],
    pub(crate) centred: CentredPairs,
}

impl<'a> PreparedPairs<'a> {
    /// Prepares `pairs`; the medians are taken over the pairs of positive weight.
    ///
    /// ```
    /// use framereg_core::PointPair;
    /// use framereg_estimators::solver::PreparedPairs;
    /// let pairs = [PointPair::from_arrays([0.0; 3], [1.0; 3]); 4];
    /// assert_eq!(PreparedPairs::new(&pairs, None).pairs().len(), 4);
    /// ```
    pub fn new(pairs: &'a [PointPair], weights: Option<&[f64]>) -> Self {
        Self {
            pairs,
            centred: CentredPairs::new(pairs, weights),
        }
    }

    /// The pairs as given.
    pub fn pairs(&self) -> &'a [PointPair] {
        self.pairs
    }
}

/// Whether at least three pairs take part.
fn enough_weight(pairs: &[PointPair], weights: Option<&[f64]>) -> bool {
    match weights {
        Some(weights) => weights.iter().filter(|&&w| w > 0.0).count() >= 3,
        None => pairs.len() >= 3,
    }
}

impl MinimalSolver for Kabsch {
    fn name(&self) -> &str {
        crate::kabsch::NAME
    }

    fn solve_minimal(&self, sample: &[PointPair; 3]) -> Option<Hypothesis> {
        let fit = kabsch_with(sample, None, Parallelism::Sequential);
        Hypothesis::rigid(fit.target_from_source)
    }
}

impl WeightedSolver for Kabsch {
    fn name(&self) -> &str {
        crate::kabsch::NAME
    }

    fn solve_weighted(&self, pairs: &[PointPair], weights: Option<&[f64]>) -> Option<Fit> {
        if !enough_weight(pairs, weights) {
            return None;
        }
        let fit = kabsch_with(pairs, weights, self.parallelism);
        fit.is_finite().then(|| fit.to_fit())
    }

    fn solve_prepared(&self, prepared: &PreparedPairs<'_>, weights: &[f64]) -> Option<Fit> {
        prepared.centred.fit(weights).map(|fit| fit.to_fit())
    }
}

impl MinimalSolver for Umeyama {
    fn name(&self) -> &str {
        crate::umeyama::NAME
    }

    fn estimates_scale(&self) -> bool {
        true
    }

    fn solve_minimal(&self, sample: &[PointPair; 3]) -> Option<Hypothesis> {
        let fit = umeyama_with(sample, None, Parallelism::Sequential);
        Hypothesis::similarity(fit.target_from_source, fit.scale)
    }
}

impl WeightedSolver for Umeyama {
    fn name(&self) -> &str {
        crate::umeyama::NAME
    }

    fn estimates_scale(&self) -> bool {
        true
    }

    fn solve_weighted(&self, pairs: &[PointPair], weights: Option<&[f64]>) -> Option<Fit> {
        if !enough_weight(pairs, weights) {
            return None;
        }
        let fit = umeyama_with(pairs, weights, self.parallelism);
        fit.is_finite().then(|| {
            Fit::new(fit.target_from_source, fit.scale)
                .with_rotation_figures(fit.rotation.singular_values, fit.rotation.reflection())
        })
    }
}

impl MinimalSolver for Horn {
    fn name(&self) -> &str {
        Horn::NAME
    }

    fn solve_minimal(&self, sample: &[PointPair; 3]) -> Option<Hypothesis> {
        let fit = self.solve_weighted(sample, None)?;
        Hypothesis::rigid(fit.target_from_source)
    }
}

impl WeightedSolver for Horn {
    fn name(&self) -> &str {
        Horn::NAME
    }

    fn solve_weighted(&self, pairs: &[PointPair], weights: Option<&[f64]>) -> Option<Fit> {
        if !enough_weight(pairs, weights) {
            return None;
        }
        let moments = framereg_core::PairMoments::accumulate(pairs, weights);
        let fit = crate::horn::fit_moments(&moments)?;
        fit.is_finite().then_some(fit)
    }
}

impl MinimalSolver for ThreePoint {
    fn name(&self) -> &str {
        ThreePoint::NAME
    }

    /// The paper's frame on the sample in its order (p1, p2, p3).
    fn solve_minimal(&self, sample: &[PointPair; 3]) -> Option<Hypothesis> {
        let transform =
            three_point_transform(sample.map(|p| p.source), sample.map(|p| p.target)).ok()?;
        Hypothesis::rigid(transform)
    }
}

impl WeightedSolver for ThreePoint {
    fn name(&self) -> &str {
        ThreePoint::NAME
    }

    /// The paper's frame on the triple this method's [`TripleChoice`](crate::TripleChoice)
    /// picks among the pairs of positive weight; the weights only select.
    fn solve_weighted(&self, pairs: &[PointPair], weights: Option<&[f64]>) -> Option<Fit> {
        if !enough_weight(pairs, weights) {
            return None;
        }
        let mut problem = Problem::new(pairs);
        if let Some(weights) = weights {
            problem = problem.with_weights(weights);
        }
        let fit = Estimator::fit(self, &problem).ok()?;
        fit.is_finite().then_some(fit)
    }
}

/// Any [`Estimator`] as a minimal and a weighted solver, through its cheap
/// [`Estimator::fit`]: how a user's own method plugs into
/// [`Ransac`](crate::Ransac).
///
/// Pairs of weight 0 are left out before the estimator sees them (a method need
/// not handle zero weights), and the problem keeps [`Problem`]'s default seed.
#[derive(Debug, Clone)]
pub struct EstimatorSolver {
    estimator: Arc<dyn Estimator>,
}

impl EstimatorSolver {
    /// Adapts `estimator`.
    ///
    /// ```
    /// use std::sync::Arc;
    /// use framereg_estimators::{Horn, solver::{EstimatorSolver, MinimalSolver}};
    /// let solver = EstimatorSolver::new(Arc::new(Horn::new()));
    /// assert_eq!(solver.name(), "horn");
    /// ```
    pub fn new(estimator: Arc<dyn Estimator>) -> Self {
        Self { estimator }
    }

    /// The estimator inside.
    pub fn estimator(&self) -> &dyn Estimator {
        self.estimator.as_ref()
    }
}

impl MinimalSolver for EstimatorSolver {
    fn name(&self) -> &str {
        self.estimator.name()
    }

    fn estimates_scale(&self) -> bool {
        self.estimator.estimates_scale()
    }

    fn solve_minimal(&self, sample: &[PointPair; 3]) -> Option<Hypothesis> {
        let fit = self.estimator.fit(&Problem::new(sample)).ok()?;
        Hypothesis::similarity(fit.target_from_source, fit.scale)
    }
}

impl WeightedSolver for EstimatorSolver {
    fn name(&self) -> &str {
        self.estimator.name()
    }

    fn estimates_scale(&self) -> bool {
        self.estimator.estimates_scale()
    }

    fn solve_weighted(&self, pairs: &[PointPair], weights: Option<&[f64]>) -> Option<Fit> {
        if !enough_weight(pairs, weights) {
            return None;
        }
        let fit = match weights {
            None => self.estimator.fit(&Problem::new(pairs)),
            Some(weights) => {
                let (chosen, chosen_weights): (Vec<PointPair>, Vec<f64>) = pairs
                    .iter()
                    .zip(weights)
                    .filter(|(_, w)| **w > 0.0)
                    .map(|(p, w)| (*p, *w))
                    .unzip();
                self.estimator
                    .fit(&Problem::new(&chosen).with_weights(&chosen_weights))
            }
        }
        .ok()?;
        fit.is_finite().then_some(fit)
    }
}
