//! Pruning by maximum clique: the pairs that a rigid motion could explain
//! together, found before any fit, and the front end that hands them to a robust
//! method (`--param prune=clique` on `ransac`, `gnc` and `irls`; always on in
//! [`Clique`](super::Clique)).
//!
//! 1. The [`ConsistencyGraph`] of the pairs under the noise bound `c̄`
//!    (tolerance `2 c̄` on every distance; Yang, Shi & Carlone 2021, TEASER).
//! 2. Its [`maximum_clique`] (exact within the node cap; PMC's method).
//! 3. The method runs on the clique: the other pairs get weight 0 (so masks,
//!    weights and residuals stay in input order), and the result says how many
//!    pairs the clique kept and under which bound (`diagnostics.extra`:
//!    `clique_size`, `clique_noise_bound`, `clique_proven_maximum`, …).
//! 4. **Ambiguity**: the largest clique disjoint from the one kept is searched
//!    too; when it has at least [`AMBIGUITY_RATIO`] of its size (and three
//!    pairs), the result carries [`Warning::AmbiguousConsensus`]. A second rigid
//!    motion shared by a cluster of pairs is the hard case for pairwise pruning:
//!    its pairs are as consistent with each other as the inliers are, and the
//!    largest of the two is kept whichever is true.
//!
//! # The noise bound from the data
//! Without a bound ([`NoiseBound::Auto`], the default of `prune=clique` and of
//! [`Clique`](super::Clique)), it is estimated in two passes, so that
//! multiplying every coordinate by 1 000 multiplies the bound by 1 000 and
//! leaves the clique unchanged:
//! 1. **A coarse bound** of [`COARSE_FRACTION`] (1 %) of the points' robust
//!    spread (the median distance of the points from their coordinate-wise
//!    median, the smaller of the two frames): 5 mm in a 1 m cell. It assumes
//!    the noise is below that, which any registration worth doing meets. The
//!    clique of this looser graph holds the inliers and perhaps a few chance
//!    members. It is the greedy clique (PMC's heuristic,
//!    [`max_clique`](super::max_clique) step 1) from the [`COARSE_STARTS`]
//!    pairs of highest degree, not a proven maximum: only its median residual
//!    is used, which a chance member or a missed inlier barely moves, and the
//!    inliers, consistent with each other besides their chance partners, have
//!    the highest degrees. An outlier is consistent with a given pair with a
//!    probability of about `4 c̄ / (the spread of the distances)` (a few
//!    percent at 5 mm in a 1 m cube), so chance cliques stay small while the
//!    inliers' grows with their number.
//! 2. **The scale of that clique**: the Kabsch fit of its pairs, the median of
//!    their residuals over 1.5382 (the median of a χ with three degrees of
//!    freedom, so that it estimates the per-axis σ of Gaussian noise), inflated
//!    by `√(3m / (3m − 6))` for the six parameters fitted to `m` pairs. A median
//!    ignores the chance members. The bound is
//!    [`NOISE_BOUND_SCALES`]` · σ` (6σ: a χ₃ beyond 6 has probability 1e-7,
//!    so no inlier of a million-pair set is cut, and heavy-tailed noise keeps
//!    some room), never below [`ROUNDING_FLOOR`] of the spread (noise-free data).
//! 3. **The graph at that bound**, a subgraph of the coarse one (the coarse
//!    rows' empty words are skipped, the rest re-checked and masked by them),
//!    and its maximum clique is the result. When the bound comes out above the
//!    coarse one (noise over 1 % of the spread), the graph is rebuilt at it
//!    instead.
//!
//! # Sampled or full
//! By default ([`CliqueSearch::Sampled`]) the clique is first grown from a
//! seeded random subgraph ([`progressive`]): when its
//! clique is too large for chance, every pair within the bound of that
//! clique's motion is kept (itself a clique of the graph, by the triangle
//! inequality), without the `n²/2` checks of the full graph; the result is then
//! not proven maximum ([`Pruned::proven_maximum`] `false`,
//! [`Pruned::sample_size`] the subgraph's pairs). When the subgraph cannot
//! decide (few inliers, a second motion, under [`progressive::FIRST_SAMPLE`]
//! `× 2` usable pairs) the full graph is built as below.
//! [`CliqueSearch::Full`] always builds it.
//!
//! Why not from the pairwise distance differences alone? At 99 % outliers the
//! inlier–inlier differences are one in ten thousand of them, below any robust
//! statistic's breakdown point; and minimal samples are all-inlier one time in a
//! million. The clique of a loose graph is the one robust estimate that survives
//! such rates.

use framereg_core::geometry::coordinate_median;
use framereg_core::{
    Fit, MethodReport, Point3, PointPair, Problem, RegistrationError, Warning,
    select::upper_median_in_place,
};
use serde::{Deserialize, Serialize};

use super::common::{CentredPairs, base_weight, require_positive};
use super::consistency_graph::{ConsistencyGraph, PairBounds};
use super::max_clique::{CliqueResult, DEFAULT_MAX_NODES, greedy_start, maximum_clique};
use super::progressive::{self, FirstPass, sampled_clique};

/// The coarse bound of the first pass, as a fraction of the robust spread.
pub const COARSE_FRACTION: f64 = 0.01;

/// The greedy clique of the coarse graph starts from at most this many of its
/// highest-degree pairs.
pub const COARSE_STARTS: usize = 64;

/// The derived noise bound in estimated per-axis noise σ.
pub const NOISE_BOUND_SCALES: f64 = 6.0;

/// The smallest derived bound, as a fraction of the robust spread (rounding).
pub const ROUNDING_FLOOR: f64 = 1e-9;

/// A disjoint clique of at least this fraction of the kept one's size is an
/// [`Warning::AmbiguousConsensus`].
pub const AMBIGUITY_RATIO: f64 = 0.75;

/// The median of a χ distribution with three degrees of freedom: the median
/// residual norm of Gaussian noise of σ = 1 per axis.
const CHI3_MEDIAN: f64 = 1.5382;

/// Whether a robust method prunes its pairs first.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Prune {
    /// Every pair goes to the method (the default).
    #[default]
    None,
    /// Only the maximum clique of the consistency graph, with the noise bound
    /// from the data ([`NoiseBound::Auto`]).
    Clique,
}

/// Where the clique is searched.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CliqueSearch {
    /// A seeded random subgraph first, the full graph when it cannot decide
    /// (the default; [`progressive`]): a sampled result is
    /// a clique of the graph but not proven maximum.
    #[default]
    Sampled,
    /// Always the full graph: the maximum clique, proven within the node cap.
    Full,
}

impl std::str::FromStr for CliqueSearch {
    type Err = RegistrationError;

    /// `sampled` or `full`.
    ///
    /// ```
    /// use framereg_estimators::robust::prune::CliqueSearch;
    /// assert_eq!("full".parse::<CliqueSearch>()?, CliqueSearch::Full);
    /// assert_eq!(" Sampled ".parse::<CliqueSearch>()?, CliqueSearch::Sampled);
    /// assert!("all".parse::<CliqueSearch>().is_err());
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let text = text.trim();
        if text.eq_ignore_ascii_case("sampled") {
            Ok(CliqueSearch::Sampled)
        } else if text.eq_ignore_ascii_case("full") {
            Ok(CliqueSearch::Full)
        } else {
            Err(RegistrationError::invalid_parameter(
                "search",
                format!("expected `sampled` or `full`, got `{text}`"),
            ))
        }
    }
}

/// The noise bound `c̄` of the pruning: given, or from the data.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NoiseBound {
    /// Estimated from the data; see the [module docs](self).
    #[default]
    Auto,
    /// The largest distance of an inlier's measurement from the truth, in the
    /// data's unit (> 0).
    Fixed(f64),
}

impl std::str::FromStr for NoiseBound {
    type Err = RegistrationError;

    /// `auto` or a positive length.
    ///
    /// ```
    /// use framereg_estimators::robust::prune::NoiseBound;
    /// assert_eq!("auto".parse::<NoiseBound>()?, NoiseBound::Auto);
    /// assert_eq!(" 0.5 ".parse::<NoiseBound>()?, NoiseBound::Fixed(0.5));
    /// assert!("-1".parse::<NoiseBound>().is_err());
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let text = text.trim();
        if text.eq_ignore_ascii_case("auto") {
            return Ok(NoiseBound::Auto);
        }
        match text.parse::<f64>() {
            Ok(value) => {
                require_positive("noise-bound", value, "the data's length unit")?;
                Ok(NoiseBound::Fixed(value))
            }
            Err(_) => Err(RegistrationError::invalid_parameter(
                "noise-bound",
                format!("expected `auto` or a length, got `{text}`"),
            )),
        }
    }
}

/// How to prune: the bound and the clique search's node cap.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CliquePruning {
    /// The noise bound. Default [`NoiseBound::Auto`].
    pub noise_bound: NoiseBound,
    /// The most branch-and-bound nodes of each clique search (≥ 1). Default
    /// [`DEFAULT_MAX_NODES`].
    pub max_nodes: u64,
    /// Sampled subgraph first, or the full graph. Default
    /// [`CliqueSearch::Sampled`].
    #[serde(default)]
    pub search: CliqueSearch,
}

impl Default for CliquePruning {
    fn default() -> Self {
        Self {
            noise_bound: NoiseBound::Auto,
            max_nodes: DEFAULT_MAX_NODES,
            search: CliqueSearch::Sampled,
        }
    }
}

/// What pruning found.
#[derive(Debug, Clone, PartialEq)]
pub struct Pruned {
    /// `true` for the pairs of the clique kept, in input order.
    pub kept: Vec<bool>,
    /// Pairs kept.
    pub clique_size: usize,
    /// The noise bound `c̄` of the graph (tolerance `2 c̄`), given or derived.
    pub noise_bound: f64,
    /// Whether [`noise_bound`](Self::noise_bound) was derived from the data.
    pub derived: bool,
    /// The coarse bound of the first pass (derived bounds only).
    pub coarse_bound: Option<f64>,
    /// Whether the clique is proven maximum (the full graph's search finished
    /// within its cap; never for a sampled result).
    pub proven_maximum: bool,
    /// Branch-and-bound nodes of the final clique search (of the full graph; 0
    /// for a sampled result).
    pub nodes: u64,
    /// The size of the largest clique disjoint from the one kept. For a sampled
    /// result it is exact when the subgraph shows a disjoint clique of more than
    /// [`progressive::CHANCE_RUNNER_UP`] pairs, and otherwise the subgraph's
    /// figure (chance size); [`progressive`], step 4.
    pub runner_up: usize,
    /// The pairs of the random subgraph a sampled result was grown from; `None`
    /// when the full graph was searched.
    pub sample_size: Option<usize>,
    /// [`Warning::AmbiguousConsensus`] when the runner-up is nearly as large.
    pub warning: Option<Warning>,
}

impl CliquePruning {
    /// Checks the node cap (a fixed bound is checked when parsed or here).
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] naming the bad parameter.
    pub fn validate(&self) -> Result<(), RegistrationError> {
        if let NoiseBound::Fixed(bound) = self.noise_bound {
            require_positive("noise-bound", bound, "the data's length unit")?;
        }
        if self.max_nodes == 0 {
            return Err(RegistrationError::invalid_parameter(
                "max-nodes",
                "must be at least 1, got 0",
            ));
        }
        Ok(())
    }

    /// Prunes the pairs of `problem` (those of zero weight are never kept).
    ///
    /// # Errors
    /// [`RegistrationError::NoConsensus`] when the clique has fewer than three
    /// pairs; the errors of [`Problem::validate`].
    ///
    /// ```
    /// use framereg_core::{Isometry3, Point3, PointPair, Problem, Vector3};
    /// use framereg_estimators::robust::prune::CliquePruning;
    /// let truth = Isometry3::new(Vector3::new(5.0, -3.0, 2.0), Vector3::new(0.1, 0.2, 0.3));
    /// let mut pairs: Vec<PointPair> = (0..30)
    ///     .map(|i| {
    ///         let f = i as f64;
    ///         let p = Point3::new(100.0 * (0.9 * f).sin(), 80.0 * (0.4 * f).cos(), 3.0 * f);
    ///         PointPair::new(p, truth * p)
    ///     })
    ///     .collect();
    /// pairs[4].target.y += 40.0;
    /// pairs[11].target.z -= 25.0;
    /// let pruned = CliquePruning::default().prune(&Problem::new(&pairs))?;
    /// assert_eq!(pruned.clique_size, 28);
    /// assert!(!pruned.kept[4] && !pruned.kept[11] && pruned.derived && pruned.warning.is_none());
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn prune(&self, problem: &Problem<'_>) -> Result<Pruned, RegistrationError> {
        self.validate()?;
        problem.validate(3)?;
        let pairs = problem.pairs();
        let weights = problem.weights();
        let usable: Vec<bool> = (0..pairs.len())
            .map(|i| base_weight(weights, i) > 0.0)
            .collect();
        // The points' robust spread, for a derived bound (coincident points: any
        // positive bound; the diagnostics report the set).
        let spread = match self.noise_bound {
            NoiseBound::Auto => Some(robust_spread(pairs, &usable))
                .filter(|&s| s > 0.0)
                .unwrap_or(1.0),
            NoiseBound::Fixed(_) => 1.0,
        };
        if self.search == CliqueSearch::Sampled
            && let Some(pruned) = self.sampled(problem, &usable, spread)?
        {
            return Ok(pruned);
        }
        let (graph, clique, noise_bound, coarse_bound) = match self.noise_bound {
            NoiseBound::Fixed(bound) => {
                let graph =
                    ConsistencyGraph::build(pairs, PairBounds::Uniform(bound), Some(&usable))?;
                let clique = maximum_clique(&graph, None, self.max_nodes);
                (graph, clique, bound, None)
            }
            NoiseBound::Auto => self.derive(pairs, &usable, spread)?,
        };
        let size = clique.members.len();
        if size < 3 {
            return Err(RegistrationError::NoConsensus {
                best_inliers: size,
                required: 3,
            });
        }
        let mut kept = vec![false; pairs.len()];
        for &i in &clique.members {
            kept[i] = true;
        }
        let excluded: Vec<bool> = kept
            .iter()
            .zip(&usable)
            .map(|(&in_clique, &usable)| in_clique || !usable)
            .collect();
        let second = maximum_clique(&graph, Some(&excluded), self.max_nodes);
        let runner_up = second.members.len();
        let warning =
            (runner_up >= 3 && runner_up as f64 >= AMBIGUITY_RATIO * size as f64).then(|| {
                Warning::AmbiguousConsensus {
                    kept: size,
                    runner_up,
                    runner_up_first: second.members[0],
                }
            });
        Ok(Pruned {
            kept,
            clique_size: size,
            noise_bound,
            derived: coarse_bound.is_some(),
            coarse_bound,
            proven_maximum: clique.proven_maximum,
            nodes: clique.nodes,
            runner_up,
            warning,
            sample_size: None,
        })
    }

    /// The progressive subgraph's result ([`progressive`]),
    /// or `None` when the full graph must decide.
    fn sampled(
        &self,
        problem: &Problem<'_>,
        usable: &[bool],
        spread: f64,
    ) -> Result<Option<Pruned>, RegistrationError> {
        let pairs = problem.pairs();
        if 2 * progressive::FIRST_SAMPLE > usable.iter().filter(|&&u| u).count() {
            return Ok(None);
        }
        let (first_pass, floor) = match self.noise_bound {
            NoiseBound::Fixed(bound) => (FirstPass::Given(bound), 0.0),
            NoiseBound::Auto => (
                FirstPass::Derived {
                    coarse: COARSE_FRACTION * spread,
                },
                ROUNDING_FLOOR * spread,
            ),
        };
        let derive =
            |members: &[usize]| (NOISE_BOUND_SCALES * clique_sigma(pairs, members)).max(floor);
        let Some(found) = sampled_clique(
            pairs,
            usable,
            first_pass,
            problem.seed(),
            self.max_nodes,
            &derive,
        )?
        else {
            return Ok(None);
        };
        let mut kept = vec![false; pairs.len()];
        for &i in &found.members {
            kept[i] = true;
        }
        let coarse_bound = match first_pass {
            FirstPass::Derived { coarse } => Some(coarse),
            FirstPass::Given(_) => None,
        };
        Ok(Some(Pruned {
            kept,
            clique_size: found.members.len(),
            noise_bound: found.noise_bound,
            derived: coarse_bound.is_some(),
            coarse_bound,
            proven_maximum: false,
            nodes: 0,
            runner_up: found.runner_up,
            warning: None,
            sample_size: Some(found.sample_size),
        }))
    }

    /// The two passes of the derived bound (module docs): the graph, its clique,
    /// the bound and the coarse bound.
    fn derive(
        &self,
        pairs: &[PointPair],
        usable: &[bool],
        spread: f64,
    ) -> Result<(ConsistencyGraph, CliqueResult, f64, Option<f64>), RegistrationError> {
        let coarse = COARSE_FRACTION * spread;
        let coarse_graph =
            ConsistencyGraph::build(pairs, PairBounds::Uniform(coarse), Some(usable))?;
        // Only the clique's median residual is used: the greedy clique from the
        // highest-degree vertices is enough (module docs, step 1).
        let degree: Vec<usize> = (0..pairs.len()).map(|v| coarse_graph.degree(v)).collect();
        let coarse_clique = greedy_start(&coarse_graph, &|_| false, &degree, COARSE_STARTS);
        let sigma = clique_sigma(pairs, &coarse_clique);
        let bound = (NOISE_BOUND_SCALES * sigma).max(ROUNDING_FLOOR * spread);
        let graph = if bound <= coarse {
            coarse_graph.restricted(pairs, PairBounds::Uniform(bound))?
        } else {
            ConsistencyGraph::build(pairs, PairBounds::Uniform(bound), Some(usable))?
        };
        let clique = maximum_clique(&graph, None, self.max_nodes);
        Ok((graph, clique, bound, Some(coarse)))
    }
}

/// The median distance of the usable points from their coordinate-wise median,
/// the smaller of the two frames.
fn robust_spread(pairs: &[PointPair], usable: &[bool]) -> f64 {
    let frame = |point: fn(&PointPair) -> Point3| -> f64 {
        let points: Vec<Point3> = pairs
            .iter()
            .zip(usable)
            .filter(|(_, usable)| **usable)
            .map(|(pair, _)| point(pair))
            .collect();
        let Some(middle) = coordinate_median(&points) else {
            return 0.0;
        };
        let mut distances: Vec<f64> = points.iter().map(|p| (p - middle).norm()).collect();
        upper_median_in_place(&mut distances).unwrap_or(0.0)
    };
    frame(|pair| pair.source).min(frame(|pair| pair.target))
}

/// The per-axis noise σ of the pairs `members` (module docs, step 2); 0 with
/// fewer than three or a failed fit.
fn clique_sigma(pairs: &[PointPair], members: &[usize]) -> f64 {
    let m = members.len();
    if m < 3 {
        return 0.0;
    }
    let chosen: Vec<PointPair> = members.iter().map(|&i| pairs[i]).collect();
    let centred = CentredPairs::new(&chosen, None);
    let Some(fit) = centred.fit(&vec![1.0; m]) else {
        return 0.0;
    };
    let mut squared = Vec::with_capacity(m);
    centred.squared_residuals(&fit.target_from_source, &mut squared);
    let mut norms: Vec<f64> = squared.iter().map(|r2| r2.sqrt()).collect();
    let median = upper_median_in_place(&mut norms).unwrap_or(0.0);
    let dof = if 3 * m > 6 {
        (3.0 * m as f64 / (3.0 * m as f64 - 6.0)).sqrt()
    } else {
        1.0
    };
    median / CHI3_MEDIAN * dof
}

/// Runs `inner` on the clique of `problem`: the pairs outside it (except those
/// in `keep`, e.g. RANSAC's known inliers) get weight 0, and the result gets the
/// clique's figures in its report and the ambiguity warning. The fit's moments
/// are dropped (they were of the pruned weights; the rich path recomputes them
/// on the problem as given).
pub(crate) fn fit_pruned(
    pruning: &CliquePruning,
    problem: &Problem<'_>,
    keep: &[usize],
    inner: impl FnOnce(&Problem<'_>) -> Result<Fit, RegistrationError>,
) -> Result<Fit, RegistrationError> {
    let pruned = pruning.prune(problem)?;
    let weights: Vec<f64> = (0..problem.len())
        .map(|i| {
            if pruned.kept[i] || keep.contains(&i) {
                problem.weight(i)
            } else {
                0.0
            }
        })
        .collect();
    let mut inner_problem = Problem::new(problem.pairs())
        .with_weights(&weights)
        .with_seed(problem.seed());
    if let Some(guess) = problem.initial_guess() {
        inner_problem = inner_problem.with_initial_guess(guess);
    }
    let fit = inner(&inner_problem)?;
    Ok(annotate(fit, &pruned))
}

/// `fit` with the pruning's figures in its report and its warning.
pub(crate) fn annotate(mut fit: Fit, pruned: &Pruned) -> Fit {
    fit.moments = None;
    if let MethodReport::Iterative(report) = &mut fit.report {
        let extra = &mut report.extra;
        extra.insert("clique_size".into(), pruned.clique_size as f64);
        extra.insert("clique_noise_bound".into(), pruned.noise_bound);
        extra.insert(
            "clique_bound_derived".into(),
            f64::from(u8::from(pruned.derived)),
        );
        extra.insert(
            "clique_proven_maximum".into(),
            f64::from(u8::from(pruned.proven_maximum)),
        );
        extra.insert("clique_nodes".into(), pruned.nodes as f64);
        extra.insert("clique_runner_up".into(), pruned.runner_up as f64);
        if let Some(coarse) = pruned.coarse_bound {
            extra.insert("clique_coarse_bound".into(), coarse);
        }
        extra.insert(
            "clique_sample_size".into(),
            pruned.sample_size.unwrap_or(0) as f64,
        );
    }
    if let Some(warning) = &pruned.warning {
        fit.warnings.push(warning.clone());
    }
    fit
}
