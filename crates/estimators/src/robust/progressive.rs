//! The progressive subgraph: the clique of the pruning ([`prune`](super::prune))
//! found without the full graph when the inliers are plentiful.
//!
//! The consistency graph costs `n²/2` distance checks whatever the outlier
//! rate. At 50 % outliers of 1 000 pairs that is many times a RANSAC run, which
//! needs a few dozen hypotheses; yet a random 64 of the pairs already hold
//! about 32 inliers, a clique no chance can produce. So:
//!
//! 1. **A seeded random subgraph.** `m` of the usable pairs (first
//!    [`FIRST_SAMPLE`]), drawn by a partial Fisher–Yates shuffle from the
//!    problem's seed, so that each larger sample holds the smaller; the
//!    consistency graph of those `m` pairs at the first-pass bound (the coarse
//!    bound of a derived noise bound, the bound itself when given) and its
//!    maximum clique, of `k` pairs.
//! 2. **Is the clique a chance one?** Outliers are consistent with a pair by
//!    chance with some probability `p`, estimated from the subgraph's edges
//!    outside the clique (an upper estimate: the count plus three of its
//!    Poisson standard deviations and three). Were the `m` pairs a random graph
//!    `G(m, p)`, the expected number of cliques of `k` vertices would be
//!    `C(m, k) p^(k(k−1)/2)`; the clique is taken as the inliers' when that is
//!    below [`CHANCE_LIMIT`] (1e-9) and `k ≥` [`MIN_SAMPLE_CLIQUE`]. Otherwise
//!    the sample grows: to twice its size, or to what the clique's excess over
//!    the size of a chance clique (the smallest with an expected count below
//!    one), taken as the sample's inliers, says is needed, whichever is larger; and once that is over half the usable pairs, the full graph is
//!    built instead (the search returns no set). The bound assumes
//!    outliers independent of each other; outliers that share a motion are
//!    caught by step 4.
//! 3. **From the subgraph's clique to all the pairs.** The Kabsch fit `T` of
//!    the clique, and every usable pair within the first-pass bound of it. For
//!    a derived bound, the noise bound is then taken from those pairs exactly
//!    as the full search takes it from the coarse graph's clique (6 σ of their
//!    Kabsch residuals; [`prune`](super::prune)). Then, up to
//!    [`REFINEMENTS`] times until it no longer changes: `T` the Kabsch fit of
//!    the set, the set every usable pair within the bound `c̄` of `T`.
//!
//!    **The set is a clique of the graph of bound `c̄`.** Write
//!    `qᵢ = T pᵢ + uᵢ` with `|uᵢ| ≤ c̄`. A rigid `T` keeps distances,
//!    `|T pᵢ − T pⱼ| = |pᵢ − pⱼ|`, so by the triangle inequality
//!    `| |qᵢ − qⱼ| − |pᵢ − pⱼ| | ≤ |uᵢ − uⱼ| ≤ 2 c̄`: every two of its pairs
//!    are consistent under the tolerance `2 c̄` of the graph (up to the rounding
//!    of the two computations, at the bound itself).
//! 4. **A second motion.** The largest clique of the subgraph (at the bound
//!    `c̄`) disjoint from the set's members in it: when it has three pairs and
//!    at least [`RUNNER_UP_FALLBACK`] (a quarter) of the set's share of the
//!    subgraph, the full graph decides instead, so that its exact runner-up
//!    and [`Warning::AmbiguousConsensus`](framereg_core::Warning::AmbiguousConsensus)
//!    hold (a disjoint clique three quarters the size of the kept one, the
//!    warning's threshold, shows in a random subgraph at under a quarter only
//!    by a tail of the hypergeometric distribution). When it has more than
//!    [`CHANCE_RUNNER_UP`] pairs but less than that share, the runner-up is
//!    made exact: the maximum clique of the graph of the pairs outside the set
//!    (and should that reach the warning's share after all, the full graph
//!    decides). Otherwise the subgraph's figure, of chance size, is reported.
//!
//! **What is and is not proven.** The set is a clique of the graph of bound
//! `c̄` and holds every pair within `c̄` of its own least-squares motion; it is
//! not proven to be the *maximum* clique, which only the full search can say:
//! [`Pruned::proven_maximum`](super::prune::Pruned::proven_maximum) is `false`
//! for a sampled result and
//! [`Pruned::sample_size`](super::prune::Pruned::sample_size) says how many
//! pairs the subgraph had. [`CliqueSearch::Full`](super::prune::CliqueSearch::Full)
//! always searches the full graph.

use framereg_core::{PointPair, RegistrationError};

use super::common::CentredPairs;
use super::consistency_graph::{ConsistencyGraph, PairBounds};
use super::max_clique::maximum_clique;
use super::prune::AMBIGUITY_RATIO;
use super::sampler::Xoshiro256StarStar;

/// The pairs of the first subgraph.
pub const FIRST_SAMPLE: usize = 64;

/// The largest expected number of chance cliques of the subgraph's clique size
/// at which that clique is taken as the inliers'.
pub const CHANCE_LIMIT: f64 = 1e-9;

/// The smallest subgraph clique taken as the inliers'.
pub const MIN_SAMPLE_CLIQUE: usize = 8;

/// The most refits of the set on its own least-squares motion.
pub const REFINEMENTS: usize = 5;

/// A disjoint clique of the subgraph of at least this share of the set's pairs
/// in it sends the search to the full graph.
pub const RUNNER_UP_FALLBACK: f64 = 0.25;

/// The largest disjoint clique of the subgraph taken as chance (uniform
/// outliers of 1 000 pairs form disjoint cliques of three at the derived
/// bound); beyond it the runner-up is computed exactly on the pairs outside
/// the set.
pub const CHANCE_RUNNER_UP: usize = 3;

/// The random stream of the subgraph's draw (the problem's seed picks the
/// sequence; this keeps it apart from RANSAC's hypotheses).
const SAMPLE_STREAM: u64 = 0x636c_6971_7565;

/// What the progressive subgraph found.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SampledClique {
    /// The set's pairs, ascending.
    pub members: Vec<usize>,
    /// The bound `c̄` of the set.
    pub noise_bound: f64,
    /// The pairs of the subgraph.
    pub sample_size: usize,
    /// The largest clique of the subgraph disjoint from the set.
    pub runner_up: usize,
}

/// How the noise bound of the search is chosen.
#[derive(Debug, Clone, Copy)]
pub(crate) enum FirstPass {
    /// A bound given by the user: the graph's and the set's.
    Given(f64),
    /// A derived bound: the coarse first-pass bound, then `c̄` from the set
    /// by `derive(members)`.
    Derived { coarse: f64 },
}

/// The set of the module docs, or `None` when the full graph must decide (too
/// few usable pairs, no convincing subgraph clique below half of them, or a
/// second motion).
///
/// `derive` turns the pairs within the coarse bound into the noise bound (the
/// full search's own rule, [`prune`](super::prune)).
pub(crate) fn sampled_clique(
    pairs: &[PointPair],
    usable: &[bool],
    first_pass: FirstPass,
    seed: u64,
    max_nodes: u64,
    derive: &dyn Fn(&[usize]) -> f64,
) -> Result<Option<SampledClique>, RegistrationError> {
    let mut order: Vec<usize> = (0..pairs.len()).filter(|&i| usable[i]).collect();
    let available = order.len();
    let first_bound = match first_pass {
        FirstPass::Given(bound) => bound,
        FirstPass::Derived { coarse } => coarse,
    };
    let mut rng = Xoshiro256StarStar::for_stream(seed, SAMPLE_STREAM);
    let mut shuffled = 0;
    let mut size = FIRST_SAMPLE;
    let (sample, chosen, graph, clique) = loop {
        if 2 * size > available {
            return Ok(None);
        }
        // Extend the partial Fisher–Yates shuffle: the first `size` are a
        // uniform sample, and they hold the previous sample.
        for k in shuffled..size {
            let pick = k + rng.below((available - k) as u64) as usize;
            order.swap(k, pick);
        }
        shuffled = size;
        let mut sample = order[..size].to_vec();
        sample.sort_unstable();
        let chosen: Vec<PointPair> = sample.iter().map(|&i| pairs[i]).collect();
        let graph = ConsistencyGraph::build(&chosen, PairBounds::Uniform(first_bound), None)?;
        let clique = maximum_clique(&graph, None, max_nodes);
        let k = clique.members.len();
        if k >= MIN_SAMPLE_CLIQUE && expected_chance_cliques(&graph, k) <= CHANCE_LIMIT {
            break (sample, chosen, graph, clique.members);
        }
        // The clique's excess over the size chance alone gives (at least one)
        // estimates the sample's inliers, so this many pairs would be needed
        // for a clique of the smallest accepted size (with a margin of a
        // quarter). It only sets the next size: the full graph is exact.
        let chance = (1..=size)
            .find(|&c| expected_chance_cliques(&graph, c) < 1.0)
            .unwrap_or(size);
        let excess = k.saturating_sub(chance).max(1);
        let needed = (size as f64 * (MIN_SAMPLE_CLIQUE as f64 / excess as f64) * 1.25).ceil();
        size = (2 * size).max(needed.min(available as f64) as usize);
    };
    let centred = CentredPairs::new(pairs, None);
    let within = |members: &[usize], bound: f64| -> Option<Vec<usize>> {
        let mut weights = vec![0.0; pairs.len()];
        for &i in members {
            weights[i] = 1.0;
        }
        let fit = centred.fit(&weights)?;
        let mut squared = Vec::with_capacity(pairs.len());
        centred.squared_residuals(&fit.target_from_source, &mut squared);
        let limit = bound * bound;
        Some(
            (0..pairs.len())
                .filter(|&i| usable[i] && squared[i] <= limit)
                .collect(),
        )
    };
    let seeds: Vec<usize> = clique.iter().map(|&local| sample[local]).collect();
    let Some(mut members) = within(&seeds, first_bound) else {
        return Ok(None);
    };
    let noise_bound = match first_pass {
        FirstPass::Given(bound) => bound,
        FirstPass::Derived { .. } => derive(&members),
    };
    for _ in 0..REFINEMENTS {
        let Some(next) = within(&members, noise_bound) else {
            return Ok(None);
        };
        let settled = next == members;
        members = next;
        if settled {
            break;
        }
    }
    if members.len() < 3 {
        return Ok(None);
    }
    // A second motion among the sample: the largest clique at the bound c̄
    // disjoint from the set.
    let tight = if noise_bound <= first_bound {
        graph.restricted(&chosen, PairBounds::Uniform(noise_bound))?
    } else {
        ConsistencyGraph::build(&chosen, PairBounds::Uniform(noise_bound), None)?
    };
    let excluded: Vec<bool> = sample
        .iter()
        .map(|i| members.binary_search(i).is_ok())
        .collect();
    let in_sample = excluded.iter().filter(|&&x| x).count();
    let mut runner_up = maximum_clique(&tight, Some(&excluded), max_nodes)
        .members
        .len();
    if runner_up >= 3 && runner_up as f64 >= RUNNER_UP_FALLBACK * in_sample as f64 {
        return Ok(None);
    }
    if runner_up > CHANCE_RUNNER_UP {
        // More than chance gives: the exact largest clique disjoint from the
        // set, from the graph of the pairs outside it (the full search's own
        // definition, at a fraction of its cost).
        let outside: Vec<PointPair> = (0..pairs.len())
            .filter(|&i| usable[i] && members.binary_search(&i).is_err())
            .map(|i| pairs[i])
            .collect();
        let rest = ConsistencyGraph::build(&outside, PairBounds::Uniform(noise_bound), None)?;
        runner_up = maximum_clique(&rest, None, max_nodes).members.len();
        if runner_up as f64 >= AMBIGUITY_RATIO * members.len() as f64 {
            return Ok(None);
        }
    }
    Ok(Some(SampledClique {
        members,
        noise_bound,
        sample_size: sample.len(),
        runner_up,
    }))
}

/// `C(m, k) p^(k(k−1)/2)` for the subgraph's `m` vertices and an upper estimate
/// of its chance-edge probability `p` (module docs, step 2).
fn expected_chance_cliques(graph: &ConsistencyGraph, k: usize) -> f64 {
    let m = graph.len();
    let inside = (k * k.saturating_sub(1) / 2) as f64;
    let possible = (m * m.saturating_sub(1) / 2) as f64 - inside;
    if possible <= 0.0 {
        return f64::INFINITY;
    }
    let outside = (graph.edge_count() as f64 - inside).max(0.0);
    let p = ((outside + 3.0 * outside.sqrt() + 3.0) / possible).min(1.0);
    let log_choose: f64 = (0..k).map(|t| ((m - t) as f64 / (t + 1) as f64).ln()).sum();
    (log_choose + inside * p.ln()).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chance_cliques_of_a_sparse_graph_are_rare_and_of_a_full_one_certain() {
        // 64 points on a line, with a bound that makes only neighbours consistent
        // (distances agree within 0.1 only for the pair itself: sparse).
        let sparse: Vec<PointPair> = (0..64)
            .map(|i| {
                let f = i as f64;
                PointPair::from_arrays([f * f, 0.0, 0.0], [f * f * 1.5, 0.0, 0.0])
            })
            .collect();
        let graph = ConsistencyGraph::build(&sparse, PairBounds::Uniform(0.01), None).unwrap();
        assert!(expected_chance_cliques(&graph, 10) < 1e-9);
        // Every pair consistent (one motion): a clique of 10 among 64 is no
        // evidence against chance, since p = 1.
        let same: Vec<PointPair> = (0..64)
            .map(|i| {
                let p = [i as f64, (i * 7 % 11) as f64, (i * 3 % 5) as f64];
                PointPair::from_arrays(p, p)
            })
            .collect();
        let full = ConsistencyGraph::build(&same, PairBounds::Uniform(0.01), None).unwrap();
        assert!(expected_chance_cliques(&full, 10) > 1.0);
    }
}
