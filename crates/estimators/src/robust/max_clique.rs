//! The maximum clique of a [`ConsistencyGraph`]: exact branch and bound in the
//! manner of Rossi, Gleich & Gebremedhin's PMC ("Parallel maximum clique
//! algorithms with applications to network analysis", SIAM J. Sci. Comput.
//! 37(5), 2015), with a greedy start and a deterministic work cap.
//!
//! 1. **Greedy start** (PMC's heuristic, keyed by degree): from each vertex,
//!    highest degree first and only while its degree can beat the best, grow a
//!    clique by repeatedly adding the candidate of highest degree. On a
//!    consistency graph with a dominant inlier clique this already finds it.
//! 2. **Peeling**: a clique of `s + 1` vertices lies in the `s`-core, so every
//!    vertex with fewer than `|best|` neighbours among the survivors is removed,
//!    for the cost of its own edges. When no more than `|best|` vertices
//!    survive, the greedy clique is proven maximum without any search (at 50 %
//!    outliers of 1 000 pairs, the inliers are all that survive).
//! 3. **Degeneracy order** of the survivors (k-cores, Batagelj & Zaversnik,
//!    "An O(m) algorithm for cores decomposition of networks", 2003): vertices
//!    are peeled by smallest remaining degree; a vertex's *core number* `κ(v)`
//!    is its degree when peeled, and it has at most `κ(v)` neighbours peeled
//!    after it.
//! 4. **Branch and bound**: every clique is searched from its vertex peeled
//!    first, among that vertex's later neighbours of core number `≥ |best|`
//!    (at most `κ(v)` of them: the graph's *degeneracy* bounds every
//!    subproblem). Each subproblem is a dense bit matrix, searched as in
//!    Tomita & Seki's MCQ ("An efficient branch-and-bound algorithm for finding a
//!    maximum clique", DMTCS 2003) on bit sets (San Segundo, Rodríguez-Losada &
//!    Jiménez, "An exact bit-parallel algorithm for the maximum clique problem",
//!    Comput. Oper. Res. 38(2), 2011): a greedy colouring of the candidates
//!    bounds the clique they can add by the number of colours, and a branch is
//!    cut when the current clique plus that bound cannot beat the best.
//!
//! **The work cap** is a count of branch-and-bound nodes ([`DEFAULT_MAX_NODES`]
//! by default), not a time: the same input gives the same answer on every
//! machine. When it is reached the search stops with the best clique so far (at
//! least the greedy one) and [`CliqueResult::proven_maximum`] is `false`.
//! Vertices are searched one at a time in a fixed order and a clique replaces
//! the best only when strictly larger, so ties go the same way on every run.

use super::consistency_graph::ConsistencyGraph;

/// The default cap on branch-and-bound nodes: far above what the consistency
/// graphs of the robust tests need (a few thousand at 1 000 pairs), low
/// enough that an adversarial graph returns in about a second.
pub const DEFAULT_MAX_NODES: u64 = 1_000_000;

/// What [`maximum_clique`] found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CliqueResult {
    /// The clique's vertices (pair indices), ascending.
    pub members: Vec<usize>,
    /// Whether the search finished within the node cap, so that no larger
    /// clique exists.
    pub proven_maximum: bool,
    /// Branch-and-bound nodes visited.
    pub nodes: u64,
    /// The size of the greedy start.
    pub greedy_size: usize,
    /// The vertices left for branch and bound once those that cannot be in a
    /// clique larger than the greedy one were peeled (0 when the peeling alone
    /// proved the greedy clique maximum).
    pub searched: usize,
}

/// The maximum clique of `graph` among the vertices not `excluded`, within
/// `max_nodes` branch-and-bound nodes; see the [module docs](self).
///
/// ```
/// use framereg_core::PointPair;
/// use framereg_estimators::robust::consistency_graph::{ConsistencyGraph, PairBounds};
/// use framereg_estimators::robust::max_clique::{DEFAULT_MAX_NODES, maximum_clique};
/// // Four pairs moved by one translation; pair 2's target is off by 7.
/// let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [50.0, 0.0, 0.0], [0.0, 50.0, 0.0], [0.0, 0.0, 50.0], [30.0, 30.0, 0.0]]
///     .iter()
///     .enumerate()
///     .map(|(i, &p)| {
///         let miss = if i == 2 { 7.0 } else { 0.0 };
///         PointPair::from_arrays(p, [p[0] + 5.0 + miss, p[1], p[2]])
///     })
///     .collect();
/// let graph = ConsistencyGraph::build(&pairs, PairBounds::Uniform(0.1), None)?;
/// let clique = maximum_clique(&graph, None, DEFAULT_MAX_NODES);
/// assert_eq!(clique.members, [0, 1, 3, 4]);
/// assert!(clique.proven_maximum);
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
pub fn maximum_clique(
    graph: &ConsistencyGraph,
    excluded: Option<&[bool]>,
    max_nodes: u64,
) -> CliqueResult {
    let n = graph.len();
    let excluded_any = excluded.is_some_and(|excluded| excluded.iter().any(|&x| x));
    let skip =
        |v: usize| excluded.is_some_and(|excluded| excluded.get(v).copied().unwrap_or(false));
    let degree: Vec<usize> = (0..n)
        .map(|v| {
            if skip(v) {
                0
            } else if !excluded_any {
                graph.degree(v)
            } else {
                graph.neighbours(v).filter(|&u| !skip(u)).count()
            }
        })
        .collect();

    let mut best = greedy_start(graph, &skip, &degree, usize::MAX);
    let greedy_size = best.len();

    // Only the |best|-core can hold a larger clique: peel the rest (each peeled
    // vertex costs its degree, so a dominant clique costs nothing here). When
    // no more than |best| vertices remain, the greedy clique is maximum.
    let alive = peel_below(graph, &skip, &degree, best.len());
    let remaining = alive.iter().filter(|&&alive| alive).count();
    if remaining <= best.len() {
        best.sort_unstable();
        return CliqueResult {
            members: best,
            proven_maximum: true,
            nodes: 0,
            greedy_size,
            searched: 0,
        };
    }
    let searched = |v: usize| !skip(v) && alive[v];
    let Cores { core, order } = cores(graph, &|v| !searched(v));
    let mut position = vec![0usize; n];
    for (k, &v) in order.iter().enumerate() {
        position[v] = k;
    }

    // Branch and bound from every vertex, among its later neighbours.
    let mut search = Search {
        best_size: best.len(),
        best_local: Vec::new(),
        nodes: 0,
        max_nodes,
        aborted: false,
    };
    let mut local: Vec<usize> = Vec::new();
    let mut clique: Vec<usize> = Vec::new();
    for (k, &v) in order.iter().enumerate() {
        if search.aborted {
            break;
        }
        if core[v] < search.best_size {
            continue;
        }
        local.clear();
        local.extend(
            graph
                .neighbours(v)
                .filter(|&u| !skip(u) && position[u] > k && core[u] >= search.best_size),
        );
        if local.len() < search.best_size {
            continue;
        }
        let found_before = search.best_size;
        clique.clear();
        if local.len() <= 64 {
            // One word a row, on the stack: the same search without allocation.
            let rows = induced_word_rows(graph, &local);
            let all = u64::MAX >> (64 - local.len());
            search.expand_word(&rows, 1, &mut clique, all);
        } else {
            let subgraph = BitGraph::induced(graph, &local);
            let mut all = subgraph.full();
            search.expand(&subgraph, 1, &mut clique, &mut all);
        }
        if search.best_size > found_before {
            best = std::iter::once(v)
                .chain(search.best_local.iter().map(|&i| local[i]))
                .collect();
        }
    }
    best.sort_unstable();
    CliqueResult {
        members: best,
        proven_maximum: !search.aborted,
        nodes: search.nodes,
        greedy_size,
        searched: remaining,
    }
}

/// The greedy clique of the module docs (step 1), from at most `max_starts`
/// vertices (highest degree first, skipping members of the best so far).
pub(crate) fn greedy_start(
    graph: &ConsistencyGraph,
    skip: &dyn Fn(usize) -> bool,
    degree: &[usize],
    max_starts: usize,
) -> Vec<usize> {
    let n = graph.len();
    // Highest degree first, from vertices not already in the best clique (from
    // a member it would mostly find the same one again).
    let mut by_degree: Vec<usize> = (0..n).filter(|&v| !skip(v)).collect();
    by_degree.sort_by(|&a, &b| degree[b].cmp(&degree[a]).then(a.cmp(&b)));
    let mut best: Vec<usize> = by_degree.first().map(|&v| vec![v]).unwrap_or_default();
    let mut in_best = vec![false; n];
    let mut candidates: Vec<usize> = Vec::new();
    let mut starts = 0;
    for &v in &by_degree {
        if degree[v] < best.len() {
            break; // Sorted by degree: no later vertex is in a larger clique.
        }
        if in_best[v] {
            continue;
        }

        if starts == max_starts {
            break;
        }
        starts += 1;
        candidates.clear();
        candidates.extend(
            graph
                .neighbours(v)
                .filter(|&u| !skip(u) && degree[u] >= best.len()),
        );
        let mut clique = vec![v];
        while !candidates.is_empty() {
            let (at, &u) = candidates
                .iter()
                .enumerate()
                .max_by(|(ia, a), (ib, b)| degree[**a].cmp(&degree[**b]).then(ib.cmp(ia)))
                .expect("not empty");
            candidates.swap_remove(at);
            clique.push(u);
            candidates.retain(|&w| graph.is_adjacent(u, w));
        }
        if clique.len() > best.len() {
            in_best.iter_mut().for_each(|x| *x = false);
            for &u in &clique {
                in_best[u] = true;
            }
            best = clique;
        }
    }
    best
}

/// Which vertices survive peeling every vertex with fewer than `threshold`
/// surviving neighbours (the `threshold`-core), from the starting `degree`s.
fn peel_below(
    graph: &ConsistencyGraph,
    skip: &dyn Fn(usize) -> bool,
    degree: &[usize],
    threshold: usize,
) -> Vec<bool> {
    let n = graph.len();
    let mut remaining = degree.to_vec();
    let mut alive: Vec<bool> = (0..n).map(|v| !skip(v)).collect();
    let mut stack: Vec<usize> = (0..n)
        .filter(|&v| alive[v] && remaining[v] < threshold)
        .collect();
    for &v in &stack {
        alive[v] = false;
    }
    while let Some(v) = stack.pop() {
        for u in graph.neighbours(v) {
            if alive[u] {
                remaining[u] -= 1;
                if remaining[u] < threshold {
                    alive[u] = false;
                    stack.push(u);
                }
            }
        }
    }
    alive
}

/// Core numbers and the peeling (degeneracy) order of the vertices not skipped.
struct Cores {
    /// `κ(v)` (0 for skipped vertices).
    core: Vec<usize>,
    /// The vertices not skipped, in the order they were peeled (ascending core).
    order: Vec<usize>,
}

/// Batagelj & Zaversnik's bucket algorithm: `O(n + edges)`.
fn cores(graph: &ConsistencyGraph, skip: &dyn Fn(usize) -> bool) -> Cores {
    let n = graph.len();
    let any_skipped = (0..n).any(skip);
    let mut degree: Vec<usize> = (0..n)
        .map(|v| {
            if skip(v) {
                0
            } else if !any_skipped {
                graph.degree(v)
            } else {
                graph.neighbours(v).filter(|&u| !skip(u)).count()
            }
        })
        .collect();
    let alive: Vec<usize> = (0..n).filter(|&v| !skip(v)).collect();
    let max_degree = alive.iter().map(|&v| degree[v]).max().unwrap_or(0);
    // Bucket sort by degree: `start[d]` is where degree d begins in `vertices`.
    let mut start = vec![0usize; max_degree + 2];
    for &v in &alive {
        start[degree[v] + 1] += 1;
    }
    for d in 1..start.len() {
        start[d] += start[d - 1];
    }
    let mut vertices = vec![0usize; alive.len()];
    let mut position = vec![usize::MAX; n];
    {
        let mut next = start.clone();
        for &v in &alive {
            position[v] = next[degree[v]];
            vertices[position[v]] = v;
            next[degree[v]] += 1;
        }
    }
    for k in 0..vertices.len() {
        let v = vertices[k];
        for u in graph.neighbours(v) {
            if skip(u) || degree[u] <= degree[v] {
                continue;
            }
            // Move u to the front of its bucket, then shrink the bucket by one.
            let du = degree[u];
            let front = start[du];
            let w = vertices[front];
            if u != w {
                vertices.swap(position[u], front);
                position[w] = position[u];
                position[u] = front;
            }
            start[du] += 1;
            degree[u] -= 1;
        }
    }
    Cores {
        core: degree,
        order: vertices,
    }
}

/// A small dense graph: the subproblem of one vertex.
struct BitGraph {
    size: usize,
    words: usize,
    rows: Vec<u64>,
}

impl BitGraph {
    /// The subgraph of `graph` induced by `vertices` (local index = position).
    fn induced(graph: &ConsistencyGraph, vertices: &[usize]) -> Self {
        let size = vertices.len();
        let words = size.div_ceil(64).max(1);
        let mut rows = vec![0u64; size * words];
        for a in 0..size {
            for b in (a + 1)..size {
                if graph.is_adjacent(vertices[a], vertices[b]) {
                    rows[a * words + b / 64] |= 1 << (b % 64);
                    rows[b * words + a / 64] |= 1 << (a % 64);
                }
            }
        }
        Self { size, words, rows }
    }

    fn row(&self, v: usize) -> &[u64] {
        &self.rows[v * self.words..(v + 1) * self.words]
    }

    /// Every vertex.
    fn full(&self) -> Vec<u64> {
        let mut set = vec![0u64; self.words];
        for v in 0..self.size {
            set[v / 64] |= 1 << (v % 64);
        }
        set
    }
}

/// The branch-and-bound state across the subproblems.
struct Search {
    best_size: usize,
    /// The best clique of the current subproblem (local indices), when it
    /// improved on `best_size`.
    best_local: Vec<usize>,
    nodes: u64,
    max_nodes: u64,
    aborted: bool,
}

impl Search {
    /// Extends `clique` (of `size` vertices counting the subproblem's root) by
    /// vertices of `candidates`.
    fn expand(
        &mut self,
        graph: &BitGraph,
        size: usize,
        clique: &mut Vec<usize>,
        candidates: &mut [u64],
    ) {
        if self.nodes >= self.max_nodes {
            self.aborted = true;
            return;
        }
        self.nodes += 1;
        let (order, colours) = colour(graph, candidates);
        for k in (0..order.len()).rev() {
            if size + colours[k] <= self.best_size {
                return;
            }
            let v = order[k];
            clique.push(v);
            let mut next: Vec<u64> = candidates
                .iter()
                .zip(graph.row(v))
                .map(|(a, b)| a & b)
                .collect();
            if next.iter().all(|&word| word == 0) {
                if size + 1 > self.best_size {
                    self.best_size = size + 1;
                    self.best_local = clique.clone();
                }
            } else {
                self.expand(graph, size + 1, clique, &mut next);
                if self.aborted {
                    return;
                }
            }
            clique.pop();
            candidates[v / 64] &= !(1 << (v % 64));
        }
    }
}

impl Search {
    /// [`expand`](Self::expand) for a subproblem of at most 64 vertices, whose
    /// rows and candidate sets are single words: the same nodes in the same
    /// order, so the same clique and node count.
    fn expand_word(
        &mut self,
        rows: &[u64; 64],
        size: usize,
        clique: &mut Vec<usize>,
        mut candidates: u64,
    ) {
        if self.nodes >= self.max_nodes {
            self.aborted = true;
            return;
        }
        self.nodes += 1;
        let mut order = [0u8; 64];
        let mut colours = [0u8; 64];
        let count = colour_word(rows, candidates, &mut order, &mut colours);
        for k in (0..count).rev() {
            if size + colours[k] as usize <= self.best_size {
                return;
            }
            let v = order[k] as usize;
            clique.push(v);
            let next = candidates & rows[v];
            if next == 0 {
                if size + 1 > self.best_size {
                    self.best_size = size + 1;
                    self.best_local = clique.clone();
                }
            } else {
                self.expand_word(rows, size + 1, clique, next);
                if self.aborted {
                    return;
                }
            }
            clique.pop();
            candidates &= !(1 << v);
        }
    }
}

/// The rows of the subgraph induced by `vertices` (at most 64), one word each.
fn induced_word_rows(graph: &ConsistencyGraph, vertices: &[usize]) -> [u64; 64] {
    let mut rows = [0u64; 64];
    for a in 0..vertices.len() {
        for b in (a + 1)..vertices.len() {
            if graph.is_adjacent(vertices[a], vertices[b]) {
                rows[a] |= 1 << b;
                rows[b] |= 1 << a;
            }
        }
    }
    rows
}

/// [`colour`] of a one-word candidate set into `order` and `colours`; returns
/// how many were coloured.
fn colour_word(
    rows: &[u64; 64],
    candidates: u64,
    order: &mut [u8; 64],
    colours: &mut [u8; 64],
) -> usize {
    let mut uncoloured = candidates;
    let mut colour = 0u8;
    let mut count = 0;
    while uncoloured != 0 {
        colour += 1;
        let mut class = uncoloured;
        while class != 0 {
            let v = class.trailing_zeros() as usize;
            class &= class - 1;
            uncoloured &= !(1 << v);
            class &= !rows[v];
            order[count] = v as u8;
            colours[count] = colour;
            count += 1;
        }
    }
    count
}

/// A greedy sequential colouring of `candidates` (MCQ's bound): the vertices in
/// colour order and, for each, the number of colours used up to it.
fn colour(graph: &BitGraph, candidates: &[u64]) -> (Vec<usize>, Vec<usize>) {
    let mut uncoloured = candidates.to_vec();
    let mut order = Vec::new();
    let mut colours = Vec::new();
    let mut colour = 0;
    let mut class = vec![0u64; candidates.len()];
    while uncoloured.iter().any(|&word| word != 0) {
        colour += 1;
        class.copy_from_slice(&uncoloured);
        for w in 0..class.len() {
            while class[w] != 0 {
                let v = 64 * w + class[w].trailing_zeros() as usize;
                class[w] &= class[w] - 1;
                uncoloured[w] &= !(1 << (v % 64));
                for (c, adjacent) in class.iter_mut().zip(graph.row(v)) {
                    *c &= !adjacent;
                }
                order.push(v);
                colours.push(colour);
            }
        }
    }
    (order, colours)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robust::consistency_graph::{PairBounds, Representation};
    use framereg_core::PointPair;

    /// The size of the largest clique, by trying every subset.
    fn brute_force(graph: &ConsistencyGraph) -> usize {
        let n = graph.len();
        let mut best = 0;
        for mask in 0u32..(1 << n) {
            let members: Vec<usize> = (0..n).filter(|&i| mask >> i & 1 == 1).collect();
            let clique = members
                .iter()
                .enumerate()
                .all(|(a, &i)| members[a + 1..].iter().all(|&j| graph.is_adjacent(i, j)));
            if clique {
                best = best.max(members.len());
            }
        }
        best
    }

    #[test]
    fn agrees_with_brute_force_on_random_sets() {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for trial in 0..40 {
            let n = 8 + trial % 7;
            let pairs: Vec<PointPair> = (0..n)
                .map(|_| {
                    let p = [next() * 10.0, next() * 10.0, next() * 10.0];
                    let q = [next() * 10.0, next() * 10.0, next() * 10.0];
                    PointPair::from_arrays(p, q)
                })
                .collect();
            // A bound that makes the random graph moderately dense.
            let bound = 0.5 + next() * 2.0;
            for representation in [Representation::Dense, Representation::Sparse] {
                let graph = ConsistencyGraph::build_as(
                    &pairs,
                    PairBounds::Uniform(bound),
                    None,
                    representation,
                )
                .unwrap();
                let found = maximum_clique(&graph, None, DEFAULT_MAX_NODES);
                assert!(found.proven_maximum);
                assert_eq!(found.members.len(), brute_force(&graph), "trial {trial}");
                for (a, &i) in found.members.iter().enumerate() {
                    for &j in &found.members[a + 1..] {
                        assert!(graph.is_adjacent(i, j));
                    }
                }
            }
        }
    }

    /// The one-word search visits the same nodes as the general one and finds
    /// the same clique.
    #[test]
    fn the_word_search_is_the_general_search() {
        let mut state = 0xD1B5_4A32_D192_ED03u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for trial in 0..60 {
            let size = 5 + trial % 60;
            let density = 20 + (trial * 7) % 70; // percent
            let mut word_rows = [0u64; 64];
            for a in 0..size {
                for b in (a + 1)..size {
                    if next() % 100 < density as u64 {
                        word_rows[a] |= 1 << b;
                        word_rows[b] |= 1 << a;
                    }
                }
            }
            let general = BitGraph {
                size,
                words: 1,
                rows: word_rows[..size].to_vec(),
            };
            let run = |word: bool| {
                let mut search = Search {
                    best_size: 1,
                    best_local: Vec::new(),
                    nodes: 0,
                    max_nodes: DEFAULT_MAX_NODES,
                    aborted: false,
                };
                let mut clique = Vec::new();
                if word {
                    search.expand_word(&word_rows, 1, &mut clique, u64::MAX >> (64 - size));
                } else {
                    let mut all = general.full();
                    search.expand(&general, 1, &mut clique, &mut all);
                }
                (search.best_size, search.best_local, search.nodes)
            };
            assert_eq!(run(true), run(false), "trial {trial}");
        }
    }

    #[test]
    fn a_tiny_cap_is_reported_as_not_proven() {
        let pairs: Vec<PointPair> = (0..40)
            .map(|i| {
                let f = i as f64;
                PointPair::from_arrays([f, (f * 0.7).sin() * 5.0, 0.0], [f, 0.0, (f * 1.3).cos()])
            })
            .collect();
        let graph = ConsistencyGraph::build(&pairs, PairBounds::Uniform(1.0), None).unwrap();
        let capped = maximum_clique(&graph, None, 1);
        let full = maximum_clique(&graph, None, DEFAULT_MAX_NODES);
        assert!(full.proven_maximum);
        assert!(capped.members.len() <= full.members.len());
        if full.nodes > 1 {
            assert!(!capped.proven_maximum);
        }
    }

    #[test]
    fn excluded_vertices_are_never_chosen() {
        let pairs: Vec<PointPair> = (0..10)
            .map(|i| {
                let f = i as f64;
                let p = [f * 3.0, (f * f) % 7.0, f.sin() * 4.0];
                PointPair::from_arrays(p, p)
            })
            .collect();
        let graph = ConsistencyGraph::build(&pairs, PairBounds::Uniform(0.01), None).unwrap();
        let mut excluded = vec![false; 10];
        excluded[3] = true;
        excluded[7] = true;
        let found = maximum_clique(&graph, Some(&excluded), DEFAULT_MAX_NODES);
        assert_eq!(found.members, [0, 1, 2, 4, 5, 6, 8, 9]);
    }
}
