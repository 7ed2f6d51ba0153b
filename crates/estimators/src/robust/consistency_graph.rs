//! [`ConsistencyGraph`]: which pairs of point pairs a rigid motion could explain
//! together (Yang, Shi & Carlone, "TEASER: Fast and Certifiable Point Cloud
//! Registration", IEEE T-RO 37(2), 2021, §IV; Shi, Yang & Carlone, "ROBIN: a
//! graph-theoretic approach to reject outliers in robust estimation using
//! invariants", ICRA 2021).
//!
//! A rigid motion keeps distances: for two inliers `i`, `j` with noise at most
//! `c̄ᵢ`, `c̄ⱼ` on their measurements, `| |qᵢ − qⱼ| − |pᵢ − pⱼ| | ≤ c̄ᵢ + c̄ⱼ`
//! (the triangle inequality on the two noise vectors). The measurement is the
//! same whatever the rotation and translation, so it can be checked before any
//! fit. Two pairs are **consistent** (an edge of the graph) when it holds: with
//! one bound for every pair ([`PairBounds::Uniform`]) the tolerance is `2 c̄`,
//! with a bound per pair ([`PairBounds::PerPair`]) it is `c̄ᵢ + c̄ⱼ`. Inliers are
//! pairwise consistent, so they form a clique; outliers are consistent with a
//! pair only by chance.
//!
//! The check needs no square root. With `a = |pᵢ − pⱼ|²`, `b = |qᵢ − qⱼ|²` and
//! tolerance `e`, `|√a − √b| ≤ e ⟺ a + b − e² ≤ 2√(ab)`, which holds outright
//! when `a + b ≤ e²` and otherwise, squaring, exactly when
//! `(a − b)² ≤ e² (2(a + b) − e²)`. Both branches are evaluated and combined
//! without a branch, so the row loops vectorise. Coordinates are taken relative
//! to the coordinate-wise median of each frame, so far-away data keeps its digits.
//!
//! # Representation
//! Up to [`DENSE_LIMIT`] pairs the graph is a dense bit matrix, `n²/8` bytes
//! (32 MiB at the limit; 125 kB at 1 000 pairs): adjacency is one bit test and
//! candidate sets intersect a word at a time. Beyond it (or on request,
//! [`Representation::Sparse`]) each pair keeps the sorted list of its consistent
//! pairs (compressed rows), whose size is what the data gives: real and synthetic
//! outliers are consistent with a small fraction of the pairs. Either way the
//! rows are built in parallel on the rayon pool (from [`PARALLEL_ROWS`] pairs
//! on): the `n²/2` checks dominate the pruning, and each row is independent, so
//! the graph is the same bits on one thread or many.

use framereg_core::{PointPair, RegistrationError};
use rayon::prelude::*;

use super::common::median_references;
use super::consistency_screen::{Screen, pack};

/// Up to this many pairs the graph is a dense bit matrix (32 MiB at the limit);
/// beyond it, sorted adjacency lists.
pub const DENSE_LIMIT: usize = 16_384;

/// From this many pairs on the rows are built on the rayon pool.
pub const PARALLEL_ROWS: usize = 256;

/// A word of a row with at most this many columns to check is checked column by
/// column rather than by the vectorised run over its 64: the restriction of a
/// sparse looser graph (a 5 mm graph of 1 000 pairs at 99 % outliers has about
/// 22 neighbours a row) then costs about its edges, not a full build.
const FEW_COLUMNS: u32 = 6;

/// How far each pair's measurements may be from the truth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PairBounds<'a> {
    /// One noise bound `c̄` for every pair (the data's unit): tolerance `2 c̄`.
    Uniform(f64),
    /// A bound per pair, in input order: tolerance `c̄ᵢ + c̄ⱼ`.
    PerPair(&'a [f64]),
}

/// Which adjacency structure to build.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Representation {
    /// Dense up to [`DENSE_LIMIT`] pairs, sparse beyond.
    #[default]
    Auto,
    /// A bit matrix whatever the size.
    Dense,
    /// Sorted adjacency lists whatever the size.
    Sparse,
}

/// The adjacency structure itself.
#[derive(Debug, Clone, PartialEq)]
enum Adjacency {
    /// Row `i` is `words` consecutive words; bit `j % 64` of word `j / 64` is the
    /// edge `{i, j}`.
    Dense { words: usize, bits: Vec<u64> },
    /// The neighbours of `i` are `neighbours[offsets[i]..offsets[i + 1]]`,
    /// ascending.
    Sparse {
        offsets: Vec<usize>,
        neighbours: Vec<u32>,
    },
}

/// The pairwise-consistency graph of a set of point pairs; see the
/// [module docs](self).
#[derive(Debug, Clone, PartialEq)]
pub struct ConsistencyGraph {
    vertices: usize,
    adjacency: Adjacency,
}

/// The pairs as offsets from each frame's median, one column per coordinate.
pub(super) struct Columns {
    source: [Vec<f64>; 3],
    target: [Vec<f64>; 3],
}

impl Columns {
    fn new(pairs: &[PointPair]) -> Self {
        let (source_reference, target_reference) = median_references(pairs, None);
        let column = |f: &dyn Fn(&PointPair) -> f64| pairs.iter().map(f).collect::<Vec<f64>>();
        let (s, t) = (source_reference, target_reference);
        Self {
            source: [
                column(&|p| p.source.x - s.x),
                column(&|p| p.source.y - s.y),
                column(&|p| p.source.z - s.z),
            ],
            target: [
                column(&|p| p.target.x - t.x),
                column(&|p| p.target.y - t.y),
                column(&|p| p.target.z - t.z),
            ],
        }
    }

    /// Whether pairs `i` and `j` are consistent within `tolerance`, from the
    /// squared distances (no square root; see the module docs).
    #[inline(always)]
    fn consistent(&self, i: usize, j: usize, tolerance: f64) -> bool {
        let [sx, sy, sz] = &self.source;
        let [tx, ty, tz] = &self.target;
        let (dx, dy, dz) = (sx[i] - sx[j], sy[i] - sy[j], sz[i] - sz[j]);
        let (ex, ey, ez) = (tx[i] - tx[j], ty[i] - ty[j], tz[i] - tz[j]);
        let a = dx * dx + dy * dy + dz * dz;
        let b = ex * ex + ey * ey + ez * ez;
        within(a, b, tolerance * tolerance)
    }
}

impl Columns {
    /// Whether pair `i` is consistent with each pair of `start..end` (at most
    /// 64) under the tolerances `half_widths[i] + half_widths[j]`, as 0 or 1 in
    /// `flags`: one straight loop over the columns, which the compiler
    /// vectorises.
    #[inline(always)]
    fn consistent_run(
        &self,
        i: usize,
        start: usize,
        end: usize,
        half_widths: &[f64],
        flags: &mut [u8; 64],
    ) {
        let [sx, sy, sz] = &self.source;
        let [tx, ty, tz] = &self.target;
        let (pxi, pyi, pzi) = (sx[i], sy[i], sz[i]);
        let (qxi, qyi, qzi) = (tx[i], ty[i], tz[i]);
        let hi = half_widths[i];
        let len = end - start;
        let (sx, sy, sz) = (&sx[start..end], &sy[start..end], &sz[start..end]);
        let (tx, ty, tz) = (&tx[start..end], &ty[start..end], &tz[start..end]);
        let h = &half_widths[start..end];
        for k in 0..len {
            let (dx, dy, dz) = (pxi - sx[k], pyi - sy[k], pzi - sz[k]);
            let (ex, ey, ez) = (qxi - tx[k], qyi - ty[k], qzi - tz[k]);
            let a = dx * dx + dy * dy + dz * dz;
            let b = ex * ex + ey * ey + ez * ez;
            let e = hi + h[k];
            flags[k] = u8::from(within(a, b, e * e));
        }
    }
}

/// One row's upper triangle: what [`UpperRow::fill`] writes.
struct UpperRow<'a> {
    columns: &'a Columns,
    /// The `f32` screen of the same columns, when they could be scaled.
    screen: Option<&'a Screen>,
    half_widths: &'a [f64],
    /// The columns that may be set (the usable pairs, or the row of a looser
    /// graph): the result is masked by them, and their zero words skipped.
    usable_words: &'a [u64],
    i: usize,
    n: usize,
}

impl UpperRow<'_> {
    /// The words of row `i` for the columns after `i`. A word with at most
    /// [`FEW_COLUMNS`] columns to check (the row of a sparse looser graph) is
    /// checked column by column, the others by the vectorised run: the same
    /// arithmetic either way, so the same bits.
    #[inline(always)]
    fn fill(&self, row: &mut [u64]) {
        let (i, n) = (self.i, self.n);
        let mut flags = [0u8; 64];
        let mut doubtful = [0u8; 64];
        for w in (i + 1) / 64..row.len() {
            if self.usable_words[w] == 0 {
                row[w] = 0;
                continue;
            }
            let start = (64 * w).max(i + 1);
            let end = (64 * (w + 1)).min(n);
            let wanted = self.usable_words[w] & (u64::MAX << (start - 64 * w));
            if wanted.count_ones() <= FEW_COLUMNS {
                let mut word = 0u64;
                let mut remaining = wanted;
                while remaining != 0 {
                    let bit = remaining.trailing_zeros() as usize;
                    remaining &= remaining - 1;
                    let j = 64 * w + bit;
                    let tolerance = self.half_widths[i] + self.half_widths[j];
                    word |= u64::from(self.columns.consistent(i, j, tolerance)) << bit;
                }
                row[w] = word;
                continue;
            }
            let len = end - start;
            let packed = match self.screen {
                Some(screen) => {
                    screen.run(i, start, end, &mut flags, &mut doubtful);
                    let mut packed = pack(&flags, len);
                    let mut left = pack(&doubtful, len);
                    // The pairs near the bound: the exact test.
                    while left != 0 {
                        let bit = left.trailing_zeros() as usize;
                        left &= left - 1;
                        let j = start + bit;
                        let tolerance = self.half_widths[i] + self.half_widths[j];
                        packed |= u64::from(self.columns.consistent(i, j, tolerance)) << bit;
                    }
                    packed
                }
                None => {
                    self.columns
                        .consistent_run(i, start, end, self.half_widths, &mut flags);
                    pack(&flags, len)
                }
            };
            row[w] = (packed << (start - 64 * w)) & self.usable_words[w];
        }
    }
}

/// Where the row loop runs: compiled for AVX2 when the CPU has it (through
/// pulp's safe feature tokens, as [`crate::parallel`] does: four `f64` a lane
/// instead of two), else the portable build. Without fused multiply–adds
/// (Rust never contracts them on its own), so both give the same bits.
#[derive(Clone, Copy)]
enum RowSimd {
    Portable,
    #[cfg(target_arch = "x86_64")]
    Avx2(pulp::x86::V3),
}

impl RowSimd {
    fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        if let Some(simd) = pulp::x86::V3::try_new() {
            return RowSimd::Avx2(simd);
        }
        RowSimd::Portable
    }

    fn fill(self, row: &UpperRow<'_>, words: &mut [u64]) {
        match self {
            RowSimd::Portable => row.fill(words),
            #[cfg(target_arch = "x86_64")]
            RowSimd::Avx2(simd) => simd.vectorize(FillTask { row, words }),
        }
    }
}

/// [`UpperRow::fill`] as a value that `V3::vectorize` calls inside a function
/// compiled with the AVX2 target features.
#[cfg(target_arch = "x86_64")]
struct FillTask<'a, 'b> {
    row: &'a UpperRow<'b>,
    words: &'a mut [u64],
}

#[cfg(target_arch = "x86_64")]
impl pulp::NullaryFnOnce for FillTask<'_, '_> {
    type Output = ();

    #[inline(always)]
    fn call(self) {
        self.row.fill(self.words);
    }
}

/// Each pair's share of the tolerance: `c̄` for a uniform bound (tolerance
/// `2 c̄`), its own bound otherwise (tolerance `c̄ᵢ + c̄ⱼ`).
fn half_widths(n: usize, bounds: PairBounds<'_>) -> Vec<f64> {
    match bounds {
        PairBounds::Uniform(bound) => vec![bound; n],
        PairBounds::PerPair(per_pair) => per_pair.to_vec(),
    }
}

/// `|√a − √b| ≤ √e2` without a square root.
#[inline(always)]
fn within(a: f64, b: f64, e2: f64) -> bool {
    let sum = a + b;
    let difference = a - b;
    (sum <= e2) | (difference * difference <= e2 * (2.0 * sum - e2))
}

impl ConsistencyGraph {
    /// The graph of `pairs` under `bounds`, in the [`Representation::Auto`]
    /// structure. Pairs with `usable[i] == false` (e.g. of zero weight) get no
    /// edges.
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] (`noise-bound`) when a bound is not
    /// finite and `≥ 0`, or a per-pair list or `usable` has the wrong length.
    ///
    /// ```
    /// use framereg_core::PointPair;
    /// use framereg_estimators::robust::consistency_graph::{ConsistencyGraph, PairBounds};
    /// // Three pairs moved by one translation, and one whose target is 5 off.
    /// let pairs = [
    ///     PointPair::from_arrays([0.0, 0.0, 0.0], [10.0, 0.0, 0.0]),
    ///     PointPair::from_arrays([100.0, 0.0, 0.0], [110.0, 0.0, 0.0]),
    ///     PointPair::from_arrays([0.0, 100.0, 0.0], [10.0, 100.0, 0.0]),
    ///     PointPair::from_arrays([0.0, 0.0, 100.0], [10.0, 0.0, 105.0]),
    /// ];
    /// let graph = ConsistencyGraph::build(&pairs, PairBounds::Uniform(0.5), None)?;
    /// assert!(graph.is_adjacent(0, 1) && graph.is_adjacent(1, 2));
    /// assert!(!graph.is_adjacent(0, 3) && graph.degree(3) == 0);
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn build(
        pairs: &[PointPair],
        bounds: PairBounds<'_>,
        usable: Option<&[bool]>,
    ) -> Result<Self, RegistrationError> {
        Self::build_as(pairs, bounds, usable, Representation::Auto)
    }

    /// [`build`](Self::build) in a chosen structure.
    ///
    /// # Errors
    /// As [`build`](Self::build).
    ///
    /// ```
    /// use framereg_core::PointPair;
    /// use framereg_estimators::robust::consistency_graph::{
    ///     ConsistencyGraph, PairBounds, Representation,
    /// };
    /// let pairs: Vec<PointPair> = (0..5)
    ///     .map(|i| {
    ///         let p = [i as f64, (i * i) as f64, 1.0];
    ///         PointPair::from_arrays(p, p)
    ///     })
    ///     .collect();
    /// let dense = ConsistencyGraph::build_as(&pairs, PairBounds::Uniform(0.1), None, Representation::Dense)?;
    /// let sparse = ConsistencyGraph::build_as(&pairs, PairBounds::Uniform(0.1), None, Representation::Sparse)?;
    /// assert!(dense.is_dense() && !sparse.is_dense());
    /// assert_eq!((dense.edge_count(), sparse.edge_count()), (10, 10));
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn build_as(
        pairs: &[PointPair],
        bounds: PairBounds<'_>,
        usable: Option<&[bool]>,
        representation: Representation,
    ) -> Result<Self, RegistrationError> {
        Self::build_screened(pairs, bounds, usable, representation, true)
    }

    /// [`build_as`](Self::build_as), the dense rows through the `f32` screen
    /// ([`consistency_screen`](super::consistency_screen)) or by the `f64` test
    /// alone: the same graph either way.
    fn build_screened(
        pairs: &[PointPair],
        bounds: PairBounds<'_>,
        usable: Option<&[bool]>,
        representation: Representation,
        screened: bool,
    ) -> Result<Self, RegistrationError> {
        let n = pairs.len();
        check_bounds(n, bounds, usable)?;
        let columns = Columns::new(pairs);
        let half_widths = half_widths(n, bounds);
        let screen = screened
            .then(|| Screen::new(&columns.source, &columns.target, &half_widths))
            .flatten();
        let tolerance = |i: usize, j: usize| half_widths[i] + half_widths[j];
        let counts = |i: usize| usable.is_none_or(|usable| usable[i]);
        let dense = match representation {
            Representation::Auto => n <= DENSE_LIMIT,
            Representation::Dense => true,
            Representation::Sparse => false,
        };
        let parallel = n >= PARALLEL_ROWS;
        let adjacency = if dense {
            let words = n.div_ceil(64);
            let mut usable_words = vec![0u64; words];
            for j in (0..n).filter(|&j| counts(j)) {
                usable_words[j / 64] |= 1 << (j % 64);
            }
            let mut bits = vec![0u64; n * words];
            // The upper triangle (j > i) row by row, then mirrored: half the checks.
            let simd = RowSimd::detect();
            let fill = |(i, row): (usize, &mut [u64])| {
                if counts(i) {
                    simd.fill(
                        &UpperRow {
                            columns: &columns,
                            screen: screen.as_ref(),
                            half_widths: &half_widths,
                            usable_words: &usable_words,
                            i,
                            n,
                        },
                        row,
                    );
                }
            };
            if words > 0 {
                if parallel {
                    bits.par_chunks_mut(words).enumerate().for_each(fill);
                } else {
                    bits.chunks_mut(words).enumerate().for_each(fill);
                }
            }
            mirror_upper_triangle(&mut bits, n, words);
            Adjacency::Dense { words, bits }
        } else {
            let row = |i: usize| -> Vec<u32> {
                if !counts(i) {
                    return Vec::new();
                }
                (0..n)
                    .filter(|&j| j != i && counts(j) && columns.consistent(i, j, tolerance(i, j)))
                    .map(|j| j as u32)
                    .collect()
            };
            let rows: Vec<Vec<u32>> = if parallel {
                (0..n).into_par_iter().map(row).collect()
            } else {
                (0..n).map(row).collect()
            };
            compress(rows)
        };
        Ok(Self {
            vertices: n,
            adjacency,
        })
    }

    /// The subgraph of the edges that are still consistent under a tighter
    /// `bounds` (the same pairs): `O(edges)` instead of `O(n²)`. An edge the
    /// tighter bound would admit but this graph lacks stays absent, so `bounds`
    /// must be at most the graph's own.
    ///
    /// # Errors
    /// As [`build`](Self::build), and `InvalidParameter` when `pairs` is not the
    /// graph's size.
    ///
    /// ```
    /// use framereg_core::PointPair;
    /// use framereg_estimators::robust::consistency_graph::{ConsistencyGraph, PairBounds};
    /// let pairs = [
    ///     PointPair::from_arrays([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
    ///     PointPair::from_arrays([10.0, 0.0, 0.0], [10.3, 0.0, 0.0]),
    ///     PointPair::from_arrays([0.0, 10.0, 0.0], [0.0, 10.0, 0.0]),
    /// ];
    /// let loose = ConsistencyGraph::build(&pairs, PairBounds::Uniform(1.0), None)?;
    /// let tight = loose.restricted(&pairs, PairBounds::Uniform(0.1))?;
    /// assert!(loose.is_adjacent(0, 1) && !tight.is_adjacent(0, 1) && tight.is_adjacent(0, 2));
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn restricted(
        &self,
        pairs: &[PointPair],
        bounds: PairBounds<'_>,
    ) -> Result<Self, RegistrationError> {
        let n = self.vertices;
        if pairs.len() != n {
            return Err(RegistrationError::invalid_parameter(
                "pairs",
                format!(
                    "the graph has {n} vertices but {} pairs were given",
                    pairs.len()
                ),
            ));
        }
        check_bounds(n, bounds, None)?;
        let columns = Columns::new(pairs);
        let half_widths = half_widths(n, bounds);
        let screen = Screen::new(&columns.source, &columns.target, &half_widths);
        let tolerance = |i: usize, j: usize| half_widths[i] + half_widths[j];
        let adjacency = match &self.adjacency {
            Adjacency::Dense { words, bits } => {
                // The upper triangle under the tighter bound, masked by the old
                // row (its zero words skipped), then mirrored.
                let words = *words;
                let mut kept = vec![0u64; bits.len()];
                let simd = RowSimd::detect();
                let filter = |(i, row): (usize, &mut [u64])| {
                    simd.fill(
                        &UpperRow {
                            columns: &columns,
                            screen: screen.as_ref(),
                            half_widths: &half_widths,
                            usable_words: &bits[i * words..(i + 1) * words],
                            i,
                            n,
                        },
                        row,
                    );
                };
                if words > 0 {
                    if n >= PARALLEL_ROWS {
                        kept.par_chunks_mut(words).enumerate().for_each(filter);
                    } else {
                        kept.chunks_mut(words).enumerate().for_each(filter);
                    }
                }
                mirror_upper_triangle(&mut kept, n, words);
                Adjacency::Dense { words, bits: kept }
            }
            Adjacency::Sparse { .. } => {
                let row = |i: usize| -> Vec<u32> {
                    self.neighbours(i)
                        .filter(|&j| columns.consistent(i, j, tolerance(i, j)))
                        .map(|j| j as u32)
                        .collect()
                };
                let rows: Vec<Vec<u32>> = if n >= PARALLEL_ROWS {
                    (0..n).into_par_iter().map(row).collect()
                } else {
                    (0..n).map(row).collect()
                };
                compress(rows)
            }
        };
        Ok(Self {
            vertices: n,
            adjacency,
        })
    }

    /// The number of vertices (pairs).
    pub fn len(&self) -> usize {
        self.vertices
    }

    /// Whether the graph has no vertices.
    pub fn is_empty(&self) -> bool {
        self.vertices == 0
    }

    /// Whether the graph is a dense bit matrix (else sorted adjacency lists).
    pub fn is_dense(&self) -> bool {
        matches!(self.adjacency, Adjacency::Dense { .. })
    }

    /// Whether pairs `i` and `j` are consistent (never a pair with itself).
    ///
    /// # Panics
    /// When `i` or `j` is out of range.
    pub fn is_adjacent(&self, i: usize, j: usize) -> bool {
        assert!(
            i < self.vertices && j < self.vertices,
            "vertex out of range"
        );
        match &self.adjacency {
            Adjacency::Dense { words, bits } => bits[i * words + j / 64] >> (j % 64) & 1 == 1,
            Adjacency::Sparse { .. } => self.sparse_row(i).binary_search(&(j as u32)).is_ok(),
        }
    }

    /// The number of pairs consistent with pair `i`.
    pub fn degree(&self, i: usize) -> usize {
        match &self.adjacency {
            Adjacency::Dense { words, bits } => bits[i * words..(i + 1) * words]
                .iter()
                .map(|word| word.count_ones() as usize)
                .sum(),
            Adjacency::Sparse { offsets, .. } => offsets[i + 1] - offsets[i],
        }
    }

    /// The number of edges.
    pub fn edge_count(&self) -> usize {
        (0..self.vertices).map(|i| self.degree(i)).sum::<usize>() / 2
    }

    /// The pairs consistent with pair `i`, ascending.
    pub fn neighbours(&self, i: usize) -> Neighbours<'_> {
        match &self.adjacency {
            Adjacency::Dense { words, bits } => Neighbours::Dense {
                row: &bits[i * words..(i + 1) * words],
                word: 0,
                remaining: bits.get(i * words).copied().unwrap_or(0),
            },
            Adjacency::Sparse { .. } => Neighbours::Sparse(self.sparse_row(i).iter()),
        }
    }

    fn sparse_row(&self, i: usize) -> &[u32] {
        match &self.adjacency {
            Adjacency::Sparse {
                offsets,
                neighbours,
            } => &neighbours[offsets[i]..offsets[i + 1]],
            Adjacency::Dense { .. } => &[],
        }
    }
}

/// The neighbours of one vertex, ascending: [`ConsistencyGraph::neighbours`].
#[derive(Debug, Clone)]
pub enum Neighbours<'a> {
    /// The set bits of a dense row.
    Dense {
        /// The row's words.
        row: &'a [u64],
        /// The word being read.
        word: usize,
        /// Its bits not yet returned.
        remaining: u64,
    },
    /// A sorted adjacency list.
    Sparse(std::slice::Iter<'a, u32>),
}

impl Iterator for Neighbours<'_> {
    type Item = usize;

    fn next(&mut self) -> Option<usize> {
        match self {
            Neighbours::Dense {
                row,
                word,
                remaining,
            } => loop {
                if *remaining != 0 {
                    let bit = remaining.trailing_zeros() as usize;
                    *remaining &= *remaining - 1;
                    return Some(64 * *word + bit);
                }
                *word += 1;
                *remaining = *row.get(*word)?;
            },
            Neighbours::Sparse(iter) => iter.next().map(|&j| j as usize),
        }
    }
}

/// Sets bit `(j, i)` for every set bit `(i, j)` with `j > i` of a dense matrix.
fn mirror_upper_triangle(bits: &mut [u64], n: usize, words: usize) {
    for i in 0..n {
        for w in (i + 1) / 64..words {
            // Only the columns after i: the word holding i may already carry
            // mirrored bits of earlier rows.
            let after_i = if w == i / 64 {
                u64::MAX.checked_shl((i % 64) as u32 + 1).unwrap_or(0)
            } else {
                u64::MAX
            };
            let mut remaining = bits[i * words + w] & after_i;
            while remaining != 0 {
                let j = 64 * w + remaining.trailing_zeros() as usize;
                remaining &= remaining - 1;
                bits[j * words + i / 64] |= 1 << (i % 64);
            }
        }
    }
}

/// Compressed rows from one list per vertex.
fn compress(rows: Vec<Vec<u32>>) -> Adjacency {
    let mut offsets = Vec::with_capacity(rows.len() + 1);
    offsets.push(0);
    for row in &rows {
        offsets.push(offsets[offsets.len() - 1] + row.len());
    }
    let neighbours = rows.into_iter().flatten().collect();
    Adjacency::Sparse {
        offsets,
        neighbours,
    }
}

/// Every bound finite and `≥ 0`, and every list of the pairs' length.
fn check_bounds(
    n: usize,
    bounds: PairBounds<'_>,
    usable: Option<&[bool]>,
) -> Result<(), RegistrationError> {
    let bad = |value: f64| !(value.is_finite() && value >= 0.0);
    match bounds {
        PairBounds::Uniform(bound) if bad(bound) => {
            return Err(RegistrationError::invalid_parameter(
                "noise-bound",
                format!("must be a finite length >= 0, got {bound}"),
            ));
        }
        PairBounds::PerPair(per_pair) => {
            if per_pair.len() != n {
                return Err(RegistrationError::invalid_parameter(
                    "noise-bound",
                    format!("{} per-pair bounds for {n} pairs", per_pair.len()),
                ));
            }
            if let Some(index) = per_pair.iter().position(|&bound| bad(bound)) {
                return Err(RegistrationError::invalid_parameter(
                    "noise-bound",
                    format!(
                        "the bound of pair {index} must be a finite length >= 0, got {}",
                        per_pair[index]
                    ),
                ));
            }
        }
        PairBounds::Uniform(_) => {}
    }
    if let Some(usable) = usable
        && usable.len() != n
    {
        return Err(RegistrationError::invalid_parameter(
            "usable",
            format!("{} usable flags for {n} pairs", usable.len()),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The `f32` screen gives the graph of the `f64` test alone, bit for bit,
    /// on data whose distance differences sit on the bound (to 1e-9 of it and
    /// exactly), at the scale of a work cell and far from it.
    #[test]
    fn the_screened_graph_is_the_exact_one_even_at_the_bound() {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for (trial, scale) in [1.0, 1e3, 1e-6, 3e9].into_iter().enumerate() {
            let n = 300;
            let bound = 0.7 * scale;
            let mut pairs: Vec<PointPair> = Vec::with_capacity(n);
            for i in 0..n {
                let p = [
                    next() * scale * 1e3,
                    next() * scale * 1e3,
                    next() * scale * 1e3,
                ];
                let q = if i % 3 == 0 || pairs.is_empty() {
                    // Moved by a translation: consistent with the others like it.
                    [p[0] + 5.0 * scale, p[1], p[2]]
                } else {
                    // Stretched away from pair 0 so that the distance to it
                    // differs by exactly 2·bound, or by it ± 1e-9 of it.
                    let anchor = pairs[0];
                    let offset = [
                        p[0] - anchor.source.x,
                        p[1] - anchor.source.y,
                        p[2] - anchor.source.z,
                    ];
                    let length = (offset[0].powi(2) + offset[1].powi(2) + offset[2].powi(2)).sqrt();
                    let wiggle = [0.0, 1e-9, -1e-9][i % 3] * bound;
                    let stretch = (length + 2.0 * bound + wiggle) / length;
                    [
                        anchor.target.x + offset[0] * stretch,
                        anchor.target.y + offset[1] * stretch,
                        anchor.target.z + offset[2] * stretch,
                    ]
                };
                pairs.push(PointPair::from_arrays(p, q));
            }
            let per_pair: Vec<f64> = (0..n)
                .map(|i| bound * (0.5 + (i % 7) as f64 / 7.0))
                .collect();
            for bounds in [PairBounds::Uniform(bound), PairBounds::PerPair(&per_pair)] {
                let exact = ConsistencyGraph::build_screened(
                    &pairs,
                    bounds,
                    None,
                    Representation::Dense,
                    false,
                )
                .unwrap();
                let screened = ConsistencyGraph::build_screened(
                    &pairs,
                    bounds,
                    None,
                    Representation::Dense,
                    true,
                )
                .unwrap();
                assert_eq!(screened, exact, "trial {trial}");
                let sparse =
                    ConsistencyGraph::build_as(&pairs, bounds, None, Representation::Sparse)
                        .unwrap();
                assert_eq!(screened.edge_count(), sparse.edge_count(), "trial {trial}");
                assert!(exact.edge_count() > 0, "trial {trial}");
                // The restriction goes through the screen too.
                let loose = ConsistencyGraph::build(&pairs, PairBounds::Uniform(3.0 * bound), None)
                    .unwrap();
                if let PairBounds::Uniform(_) = bounds {
                    assert_eq!(
                        loose.restricted(&pairs, bounds).unwrap(),
                        exact,
                        "trial {trial}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_squared_test_agrees_with_the_square_roots() {
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..100_000 {
            let a = (next() * 10.0).powi(2);
            let b = (next() * 10.0).powi(2);
            let e = next() * 3.0;
            let exact = (a.sqrt() - b.sqrt()).abs();
            // Away from the boundary (rounding decides on it), both agree.
            if (exact - e).abs() > 1e-9 {
                assert_eq!(within(a, b, e * e), exact <= e, "{a} {b} {e}");
            }
        }
        assert!(within(0.0, 0.0, 0.0));
        assert!(!within(1.0, 0.0, 0.0));
    }
}
