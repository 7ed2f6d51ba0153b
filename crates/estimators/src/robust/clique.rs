//! [`Clique`]: pairwise-invariant pruning by maximum clique, then GNC-TLS, then
//! the least-squares refit on the inliers: the pipeline of TEASER++ (Yang, Shi
//! & Carlone, "TEASER: Fast and Certifiable Point Cloud Registration", IEEE
//! T-RO 37(2), 2021) without its scale and certification stages, for rigid
//! point pairs.
//!
//! 1. **Prune** ([`prune`](super::prune)): the consistency graph of the pairs
//!    (two pairs are consistent when their distances in the two frames agree to
//!    `2 c̄`) and its maximum clique ([`max_clique`](super::max_clique); exact
//!    within a node cap, PMC's branch and bound). Every pair outside the clique
//!    is an outlier; the bound `c̄` is `noise-bound`, or from the data
//!    ([`NoiseBound::Auto`], the default; see [`prune`](super::prune)). By
//!    default (`search=sampled`) a seeded random subgraph is tried first
//!    ([`progressive`](super::progressive)): when its clique is beyond chance,
//!    the pairs within `c̄` of that clique's motion are kept (a clique of the
//!    graph, not proven maximum), and the full graph is built only when the
//!    subgraph cannot decide; `search=full` always builds it.
//! 2. **GNC-TLS** ([`Gnc`]) with the same `c̄` on the clique: a chance member
//!    of the clique (an outlier whose distances to every inlier happen to agree
//!    within `2 c̄`) is not consistent with the inliers' motion and is dropped.
//! 3. **Refit**: GNC's own least-squares refit on its inliers, so the transform
//!    is exactly Kabsch on the set kept.
//!
//! The clique removes outliers at rates no sampling survives: at 99 % outliers
//! of 1 000 pairs a minimal sample is all-inlier once in a million draws, but
//! the ten inliers form a clique of ten while no clique disjoint from it has
//! more than three pairs (the `clique_outliers` example, five seeds; the
//! result reports it as `clique_runner_up`).
//! The result reports the clique (`clique_size`, `clique_noise_bound`,
//! `clique_proven_maximum`, `clique_runner_up`, … in `diagnostics.extra`), the
//! inlier mask and GNC's weights in input order, and
//! [`Warning::AmbiguousConsensus`](framereg_core::Warning::AmbiguousConsensus)
//! when a second, disjoint clique is nearly as large (a second rigid motion in
//! the data).

use framereg_core::{Estimator, Fit, PrefitPolicy, Problem, RegistrationError};
use serde::{Deserialize, Serialize};

use super::gnc::{Gnc, GncParams};
use super::max_clique::DEFAULT_MAX_NODES;
use super::prune::{CliquePruning, CliqueSearch, NoiseBound, annotate};

/// The registry name of [`Clique`].
pub const NAME: &str = "clique";

/// The parameters of [`Clique`].
///
/// ```
/// use framereg_estimators::robust::CliqueParams;
/// use framereg_estimators::robust::prune::NoiseBound;
/// let params = CliqueParams::default().with_noise_bound(NoiseBound::Fixed(0.5));
/// assert!(params.validate().is_ok());
/// assert!(CliqueParams::default().with_max_nodes(0).validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CliqueParams {
    /// The noise bound `c̄` of the graph and of GNC-TLS. Default
    /// [`NoiseBound::Auto`].
    pub noise_bound: NoiseBound,
    /// The most branch-and-bound nodes per clique search (≥ 1). Default
    /// [`DEFAULT_MAX_NODES`].
    pub max_nodes: u64,
    /// A sampled subgraph first, or always the full graph (proven maximum).
    /// Default [`CliqueSearch::Sampled`].
    #[serde(default)]
    pub search: CliqueSearch,
}

impl Default for CliqueParams {
    fn default() -> Self {
        Self {
            noise_bound: NoiseBound::Auto,
            max_nodes: DEFAULT_MAX_NODES,
            search: CliqueSearch::Sampled,
        }
    }
}

impl CliqueParams {
    /// The same parameters with another [`noise_bound`](Self::noise_bound).
    #[must_use]
    pub fn with_noise_bound(mut self, noise_bound: NoiseBound) -> Self {
        self.noise_bound = noise_bound;
        self
    }

    /// The same parameters with another [`max_nodes`](Self::max_nodes).
    #[must_use]
    pub fn with_max_nodes(mut self, max_nodes: u64) -> Self {
        self.max_nodes = max_nodes;
        self
    }

    /// The same parameters with another [`search`](Self::search).
    ///
    /// ```
    /// use framereg_estimators::robust::CliqueParams;
    /// use framereg_estimators::robust::prune::CliqueSearch;
    /// let full = CliqueParams::default().with_search(CliqueSearch::Full);
    /// assert_eq!(full.search, CliqueSearch::Full);
    /// ```
    #[must_use]
    pub fn with_search(mut self, search: CliqueSearch) -> Self {
        self.search = search;
        self
    }

    fn pruning(&self) -> CliquePruning {
        CliquePruning {
            noise_bound: self.noise_bound,
            max_nodes: self.max_nodes,
            search: self.search,
        }
    }

    /// Checks every range.
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), RegistrationError> {
        self.pruning().validate()
    }
}

/// Maximum-clique pruning, GNC-TLS and a least-squares refit; see the
/// [module docs](self).
///
/// ```
/// use framereg_core::{Estimator, Isometry3, Point3, PointPair, Problem, Vector3};
/// use framereg_estimators::robust::{Clique, CliqueParams};
/// let truth = Isometry3::new(Vector3::new(40.0, -20.0, 5.0), Vector3::new(0.3, -0.1, 0.8));
/// // 12 good pairs among 48 whose targets are unrelated points.
/// let pairs: Vec<PointPair> = (0..60)
///     .map(|i| {
///         let f = i as f64;
///         let p = Point3::new(300.0 * (0.9 * f).sin(), 200.0 * (1.7 * f).cos(), 250.0 * (0.3 * f).sin());
///         let q = if i % 5 == 0 {
///             truth * p
///         } else {
///             Point3::new(280.0 * (2.3 * f).cos(), 310.0 * (0.7 * f).sin(), 190.0 * (1.1 * f).cos())
///         };
///         PointPair::new(p, q)
///     })
///     .collect();
/// let registration = Clique::new(CliqueParams::default())?.estimate(&Problem::new(&pairs))?;
/// assert_eq!(registration.inlier_count(), 12);
/// let error = registration.target_from_source.inverse() * truth;
/// assert!(error.rotation.angle() < 1e-9 && error.translation.vector.norm() < 1e-9);
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
#[derive(Debug, Clone, Default)]
pub struct Clique {
    params: CliqueParams,
}

impl Clique {
    /// The method with `params`.
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] when a parameter is out of range.
    ///
    /// ```
    /// use framereg_core::Estimator;
    /// use framereg_estimators::robust::{Clique, CliqueParams};
    /// use framereg_estimators::robust::prune::NoiseBound;
    /// let clique = Clique::new(CliqueParams::default())?;
    /// assert_eq!(clique.name(), "clique");
    /// assert!(Clique::new(CliqueParams::default().with_noise_bound(NoiseBound::Fixed(-1.0))).is_err());
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn new(params: CliqueParams) -> Result<Self, RegistrationError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &CliqueParams {
        &self.params
    }
}

impl Estimator for Clique {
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
        problem.validate(self.min_pairs())?;
        let pruned = self.params.pruning().prune(problem)?;
        let weights: Vec<f64> = (0..problem.len())
            .map(|i| {
                if pruned.kept[i] {
                    problem.weight(i)
                } else {
                    0.0
                }
            })
            .collect();
        let on_clique = Problem::new(problem.pairs())
            .with_weights(&weights)
            .with_seed(problem.seed());
        let gnc = Gnc::new(GncParams::default().with_noise_bound(pruned.noise_bound))?;
        let fit = gnc.fit(&on_clique)?;
        Ok(annotate(fit, &pruned))
    }
}
