//! One-pass moment accumulation, split across threads for large inputs, with the
//! same bits whatever the number of threads.
//!
//! [`accumulate_moments`] computes the same sums as
//! [`PairMoments::accumulate`] (about the first pair of positive weight, so that coordinates near 1e9
//! keep their digits: see [`framereg_core::moments`]) with a faster inner loop and,
//! above [`PARALLEL_CROSSOVER`] pairs, on the rayon thread pool.
//! [`accumulate_cross_moments`] gathers only what a fit needs (no scatter
//! matrices), for the allocation-free kernels
//! ([`kabsch`](crate::kernels::kabsch) and the other [`kernels`](crate::kernels)).
//!
//! # Reproducibility
//! The pairs are cut into blocks of [`BLOCK`] pairs at fixed positions, each block is
//! summed in input order, and the block sums are merged by a fixed binary tree (the
//! left half of the blocks, then the right half, recursively). Threads only decide
//! *who* sums a subtree, never the order of any addition, so the result is
//! bit-identical on one thread or many and whether or not the parallel path is
//! taken ([`Parallelism`]). The tree is also pairwise summation over blocks: the
//! rounding error grows like `ε (BLOCK + log₂(n / BLOCK))` rather than `ε n`.
//!
//! # The crossover
//! Below [`PARALLEL_CROSSOVER`] pairs the pass runs on the calling thread: handing
//! work to the pool costs as much as a sequential pass over a few thousand pairs
//! (more on a busy machine). Measured with the `crossover` group of
//! `benches/estimators.rs` (see the constant; the runs are in `BENCHMARKS.md`).
//!
//! # Speed
//! Each block is summed by one of two inner loops with the same bits (module
//! `block`): on CPUs with AVX2 (detected at run time, through the safe feature
//! tokens of the `pulp` crate that `faer` is built on) a loop on four `f64` at a
//! time that reads each pair as a vector of four and one of two, `[dx, dy, dz, ex]`
//! and `[ey, ez]` (about 15 instructions a pair for a rigid fit), with a
//! software prefetch 64 pairs ahead; elsewhere a loop on pairs of `f64` in the
//! memory order of the coordinates (about 25 SSE2 instructions a pair). On one
//! thread over 10⁶ pairs (48 MB, beyond the L2) the rigid fit keeps up with the
//! prefetching read of the same bytes (1.02–1.11× its time) and beats the plain
//! read, which keeps too few cache misses in flight; without the prefetch the
//! loop took about 3.5 times as long (`bandwidth` group of
//! `benches/estimators.rs`; the runs are in `BENCHMARKS.md`). From cache the loop
//! is bound by the floating-point ports: fused multiply-adds would save up to
//! 15 % there (less on a short input), and are not used, so that both loops give
//! the same bits.

use framereg_core::{Matrix3, PairMoments, Point3, PointPair, Vector3};
use serde::{Deserialize, Serialize};

use block::InnerLoop;

#[cfg(target_arch = "x86_64")]
mod avx2;
mod block;
mod portable;

/// Pairs per block: the unit of work whose sum is taken in input order. A block of
/// pairs is 12 KiB, well inside the L1 cache.
pub const BLOCK: usize = 256;

/// From this many pairs on, [`Parallelism::Auto`] splits the pass across the rayon
/// pool.
///
/// Measured with `cargo bench --bench estimators -- crossover` on the project's
/// shared 2-core machine (the runs are in `BENCHMARKS.md`): handing half of the
/// pass to a sleeping rayon worker costs there as much as a sequential pass over
/// thousands of pairs, so that the parallel pass lost below 65 536 pairs
/// (0.85–0.96×) and won from 131 072 on (1.1×, the second core being busy too).
/// On an idle machine the split pays from about 16 384 pairs; 65 536 is a
/// crossover that loses little in either situation. The result is the same bits
/// either way.
pub const PARALLEL_CROSSOVER: usize = 64 * 1024;

/// Below this many pairs a subtree is summed on the current thread even on the
/// parallel path (a rayon task should be worth tens of microseconds).
const MIN_TASK: usize = 16 * BLOCK;

/// Whether an accumulation may use the rayon pool. The result is the same bits in
/// every case; only the speed differs.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Parallelism {
    /// Parallel from [`PARALLEL_CROSSOVER`] pairs on.
    #[default]
    Auto,
    /// Always on the calling thread (e.g. inside an already parallel loop).
    Sequential,
    /// On the pool whenever there is more than one block.
    Parallel,
}

impl Parallelism {
    fn splits(self, pairs: usize) -> bool {
        match self {
            Parallelism::Auto => pairs >= PARALLEL_CROSSOVER,
            Parallelism::Sequential => false,
            Parallelism::Parallel => true,
        }
    }
}

/// The moments of `pairs` about the first pair of positive weight, as
/// [`PairMoments::accumulate`] computes them (to within rounding, ~1e-15
/// relative), in parallel from [`PARALLEL_CROSSOVER`] pairs on.
///
/// `weights`, when given, must have one entry per pair (as
/// [`Problem::validate`](framereg_core::Problem::validate) checks); extra entries
/// are ignored, missing ones leave their pairs out.
///
/// ```
/// use framereg_core::{PairMoments, PointPair};
/// use framereg_estimators::parallel::accumulate_moments;
/// let pairs: Vec<PointPair> = (0..1000)
///     .map(|i| {
///         let f = i as f64;
///         PointPair::from_arrays([f.sin(), f.cos(), 0.1 * f], [f.cos(), -f.sin(), 2.0 + 0.1 * f])
///     })
///     .collect();
/// let fast = accumulate_moments(&pairs, None);
/// let reference = PairMoments::accumulate(&pairs, None);
/// let (a, b) = (fast.cross_covariance(), reference.cross_covariance());
/// assert!((a - b).norm() <= 1e-14 * b.norm());
/// assert_eq!(fast.weight_sum, 1000.0);
/// ```
pub fn accumulate_moments(pairs: &[PointPair], weights: Option<&[f64]>) -> PairMoments {
    accumulate_moments_with(pairs, weights, Parallelism::Auto)
}

/// [`accumulate_moments`] with an explicit [`Parallelism`] (the same bits for every
/// choice).
///
/// ```
/// use framereg_core::PointPair;
/// use framereg_estimators::parallel::{accumulate_moments_with, Parallelism};
/// let pairs: Vec<PointPair> =
///     (0..5000).map(|i| PointPair::from_arrays([i as f64, 1.0, 0.0], [0.0, i as f64, 2.0])).collect();
/// let one = accumulate_moments_with(&pairs, None, Parallelism::Sequential);
/// let many = accumulate_moments_with(&pairs, None, Parallelism::Parallel);
/// assert_eq!(one, many);
/// ```
pub fn accumulate_moments_with(
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    parallelism: Parallelism,
) -> PairMoments {
    let (sums, source_reference, target_reference) =
        one_pass::<FullSums>(pairs, weights, parallelism);
    sums.into_moments(source_reference, target_reference)
}

/// The first moments and the cross term of a set of pairs about reference points:
/// what a closed-form fit needs, without the scatter matrices that only the
/// diagnostics read (so that a pass costs about half as much as
/// [`accumulate_moments`]).
///
/// With `d = source − source_reference` and `e = target − target_reference`:
/// `weight_sum = Σ w`, `sum_source = Σ w d`, `sum_target = Σ w e`,
/// `sum_target_source = Σ w e dᵀ`, `sum_source_squared_norm = Σ w |d|²`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrossMoments {
    /// The point the source sums are taken about.
    pub source_reference: Point3,
    /// The point the target sums are taken about.
    pub target_reference: Point3,
    /// `Σ w`.
    pub weight_sum: f64,
    /// `Σ w d`.
    pub sum_source: Vector3,
    /// `Σ w e`.
    pub sum_target: Vector3,
    /// `Σ w e dᵀ`.
    pub sum_target_source: Matrix3,
    /// `Σ w |d|²`.
    pub sum_source_squared_norm: f64,
}

impl CrossMoments {
    /// The reduced moments of full ones (no pass over the pairs).
    ///
    /// ```
    /// use framereg_core::{PairMoments, PointPair};
    /// use framereg_estimators::parallel::CrossMoments;
    /// let pairs = [
    ///     PointPair::from_arrays([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
    ///     PointPair::from_arrays([2.0, 0.0, 0.0], [3.0, 0.0, 0.0]),
    /// ];
    /// let cross = CrossMoments::from_moments(&PairMoments::accumulate(&pairs, None));
    /// assert_eq!(cross.source_variance_sum(), 2.0);
    /// ```
    pub fn from_moments(moments: &PairMoments) -> Self {
        Self {
            source_reference: moments.source_reference,
            target_reference: moments.target_reference,
            weight_sum: moments.weight_sum,
            sum_source: moments.sum_source,
            sum_target: moments.sum_target,
            sum_target_source: moments.sum_target_source,
            sum_source_squared_norm: moments.sum_source_source.trace(),
        }
    }

    /// The weighted centroid of the source points.
    pub fn source_centroid(&self) -> Point3 {
        self.source_reference + self.sum_source / self.weight_sum
    }

    /// The weighted centroid of the target points.
    pub fn target_centroid(&self) -> Point3 {
        self.target_reference + self.sum_target / self.weight_sum
    }

    /// The centred cross-covariance `H = Σ w (q − c_q)(p − c_p)ᵀ`.
    pub fn cross_covariance(&self) -> Matrix3 {
        let mean_source = self.sum_source / self.weight_sum;
        self.sum_target_source - self.sum_target * mean_source.transpose()
    }

    /// The two centroids and the cross-covariance with one division (what the fits
    /// read).
    ///
    /// (`W H = W Σ w e dᵀ − (Σ w e)(Σ w d)ᵀ` would need no division, and made
    /// the 32-pair kernel about 1 % faster, but it squares the range of the
    /// weights: uniform weights of 1e-170, which validation accepts, made it
    /// underflow, and 1e160 overflow. Found by review; `H` is formed as before.)
    #[inline(always)]
    pub(crate) fn centred(&self) -> (Point3, Point3, Matrix3) {
        let inverse_weight = 1.0 / self.weight_sum;
        let mean_source = self.sum_source * inverse_weight;
        let mean_target = self.sum_target * inverse_weight;
        (
            self.source_reference + mean_source,
            self.target_reference + mean_target,
            self.sum_target_source - self.sum_target * mean_source.transpose(),
        )
    }

    /// `Σ w |p − c_p|²`: the trace of the source scatter, `W σ²_p` in Umeyama's
    /// (1991) Eq. 36.
    pub fn source_variance_sum(&self) -> f64 {
        let mean_source = self.sum_source / self.weight_sum;
        (self.sum_source_squared_norm - self.sum_source.dot(&mean_source)).max(0.0)
    }
}

/// The [`CrossMoments`] of `pairs` about the first pair of positive weight, in one pass (parallel from
/// [`PARALLEL_CROSSOVER`] pairs on), without allocating.
///
/// ```
/// use framereg_core::{PairMoments, PointPair};
/// use framereg_estimators::parallel::accumulate_cross_moments;
/// let pairs: Vec<PointPair> = (0..100)
///     .map(|i| PointPair::from_arrays([i as f64, (i * i) as f64, 1.0], [1.0, i as f64, 0.5]))
///     .collect();
/// let cross = accumulate_cross_moments(&pairs, None);
/// let full = PairMoments::accumulate(&pairs, None);
/// assert!((cross.cross_covariance() - full.cross_covariance()).norm() < 1e-6);
/// ```
pub fn accumulate_cross_moments(pairs: &[PointPair], weights: Option<&[f64]>) -> CrossMoments {
    accumulate_cross_moments_with(pairs, weights, Parallelism::Auto)
}

/// [`accumulate_cross_moments`] with an explicit [`Parallelism`] (the same bits for
/// every choice).
pub fn accumulate_cross_moments_with(
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    parallelism: Parallelism,
) -> CrossMoments {
    let (sums, source_reference, target_reference) =
        one_pass::<CrossSums>(pairs, weights, parallelism);
    sums.into_moments(source_reference, target_reference)
}

/// The sums `S` of `pairs` about the first pair of positive weight, with the two
/// reference points.
#[inline(always)]
fn one_pass<S: BlockSums>(
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    parallelism: Parallelism,
) -> (S, Point3, Point3) {
    let pass = Pass::new(PairMoments::default_reference_pair(pairs, weights));
    let sums = reduce(pairs, weights, &pass, parallelism.splits(pairs.len()));
    (sums, pass.references.source, pass.references.target)
}

/// What every block of one pass shares: the reference points (as a pair) and the
/// inner loop, chosen once for the pass.
///
/// The references are borrowed from the input, not copied: the inner loop reads
/// them as one 32-byte and one 16-byte load, which a copy just written as 16- and
/// 8-byte pieces cannot serve (a load that spans two stores waits for them to
/// reach the cache), and every product of the loop waits on them (the copy made
/// the 32-pair kernel about 9 % slower and a 4-pair pass nearly twice as
/// slow: `BENCHMARKS.md`).
struct Pass<'a> {
    references: &'a PointPair,
    inner_loop: InnerLoop,
}

impl<'a> Pass<'a> {
    #[inline(always)]
    fn new(references: &'a PointPair) -> Self {
        Self {
            references,
            inner_loop: InnerLoop::detect(),
        }
    }
}

/// Running sums that can be taken over a block and merged.
trait BlockSums: Send + Sized {
    /// The sums over one block, in input order.
    fn block(pairs: &[PointPair], weights: Option<&[f64]>, pass: &Pass) -> Self;
    /// The sums of two adjacent ranges.
    fn merge(self, right: Self) -> Self;
}

/// Sums `pairs` block by block, merging by a fixed tree (see the module docs).
#[inline(always)]
fn reduce<S: BlockSums>(
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    pass: &Pass,
    parallel: bool,
) -> S {
    if pairs.len() <= BLOCK {
        return S::block(pairs, weights, pass);
    }
    reduce_blocks(pairs, weights, pass, parallel)
}

/// [`reduce`] above one block.
fn reduce_blocks<S: BlockSums>(
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    pass: &Pass,
    parallel: bool,
) -> S {
    if pairs.len() <= BLOCK {
        return S::block(pairs, weights, pass);
    }
    let blocks = pairs.len().div_ceil(BLOCK);
    let middle = (blocks / 2) * BLOCK;
    let (left_pairs, right_pairs) = pairs.split_at(middle);
    let (left_weights, right_weights) = match weights {
        Some(weights) => {
            let (left, right) = weights.split_at(middle.min(weights.len()));
            (Some(left), Some(right))
        }
        None => (None, None),
    };
    let (left, right) = if parallel && pairs.len() >= 2 * MIN_TASK {
        rayon::join(
            || reduce::<S>(left_pairs, left_weights, pass, parallel),
            || reduce::<S>(right_pairs, right_weights, pass, parallel),
        )
    } else {
        (
            reduce::<S>(left_pairs, left_weights, pass, false),
            reduce::<S>(right_pairs, right_weights, pass, false),
        )
    };
    left.merge(right)
}

/// The sums of [`CrossMoments`] in plain arrays (`dd` is 0 unless the pass took
/// the squared norm).
#[derive(Default, Clone, Copy)]
pub(crate) struct CrossSums {
    w: f64,
    s: [f64; 3],
    t: [f64; 3],
    /// `Σ w e dᵀ`, row-major.
    ts: [f64; 9],
    /// `Σ w |d|²`.
    dd: f64,
}

impl CrossSums {
    fn merge_into(&mut self, right: &Self) {
        self.w += right.w;
        self.dd += right.dd;
        for k in 0..3 {
            self.s[k] += right.s[k];
            self.t[k] += right.t[k];
        }
        for k in 0..9 {
            self.ts[k] += right.ts[k];
        }
    }

    fn into_moments(self, source_reference: Point3, target_reference: Point3) -> CrossMoments {
        CrossMoments {
            source_reference,
            target_reference,
            weight_sum: self.w,
            sum_source: Vector3::from(self.s),
            sum_target: Vector3::from(self.t),
            sum_target_source: Matrix3::from_row_slice(&self.ts),
            sum_source_squared_norm: self.dd,
        }
    }
}

impl BlockSums for CrossSums {
    fn block(pairs: &[PointPair], weights: Option<&[f64]>, pass: &Pass) -> Self {
        pass.inner_loop
            .sums::<true, false>(pairs, weights, pass)
            .cross()
    }

    fn merge(mut self, right: Self) -> Self {
        self.merge_into(&right);
        self
    }
}

/// [`CrossSums`] without the squared norm: what a rigid fit needs, and nothing
/// else.
#[derive(Default, Clone, Copy)]
struct RigidSums(CrossSums);

impl BlockSums for RigidSums {
    #[inline(always)]
    fn block(pairs: &[PointPair], weights: Option<&[f64]>, pass: &Pass) -> Self {
        Self(
            pass.inner_loop
                .sums::<false, false>(pairs, weights, pass)
                .cross(),
        )
    }

    fn merge(mut self, right: Self) -> Self {
        self.0.merge_into(&right.0);
        self
    }
}

/// The cross moments of `pairs` without the squared source norm (left at 0), for
/// the rigid hot path.
#[inline(always)]
pub(crate) fn accumulate_rigid_moments(
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    parallelism: Parallelism,
) -> CrossMoments {
    let (sums, source_reference, target_reference) =
        one_pass::<RigidSums>(pairs, weights, parallelism);
    sums.0.into_moments(source_reference, target_reference)
}

/// The sums of [`PairMoments`] in plain arrays: the cross sums and the two
/// scatters.
#[derive(Default, Clone, Copy)]
struct FullSums {
    cross: CrossSums,
    /// Upper triangle of `Σ w d dᵀ`: xx, xy, xz, yy, yz, zz.
    ss: [f64; 6],
    /// Upper triangle of `Σ w e eᵀ`.
    tt: [f64; 6],
}

impl FullSums {
    fn into_moments(self, source_reference: Point3, target_reference: Point3) -> PairMoments {
        let symmetric =
            |m: [f64; 6]| Matrix3::new(m[0], m[1], m[2], m[1], m[3], m[4], m[2], m[4], m[5]);
        let cross = self.cross;
        PairMoments {
            source_reference,
            target_reference,
            weight_sum: cross.w,
            sum_source: Vector3::from(cross.s),
            sum_target: Vector3::from(cross.t),
            sum_source_source: symmetric(self.ss),
            sum_target_target: symmetric(self.tt),
            sum_target_source: Matrix3::from_row_slice(&cross.ts),
        }
    }
}

impl BlockSums for FullSums {
    fn block(pairs: &[PointPair], weights: Option<&[f64]>, pass: &Pass) -> Self {
        pass.inner_loop
            .sums::<true, true>(pairs, weights, pass)
            .full()
    }

    fn merge(mut self, right: Self) -> Self {
        self.cross.merge_into(&right.cross);
        for k in 0..6 {
            self.ss[k] += right.ss[k];
            self.tt[k] += right.tt[k];
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(count: usize) -> Vec<PointPair> {
        (0..count)
            .map(|i| {
                let f = i as f64;
                PointPair::from_arrays(
                    [f.sin() * 3.0, (0.7 * f).cos(), 0.01 * f],
                    [f.cos() + 5.0, -(0.3 * f).sin(), 2.0 - 0.02 * f],
                )
            })
            .collect()
    }

    /// The moments of `pairs` with the given inner loop, on one thread.
    fn sums_with<S: BlockSums>(
        inner_loop: InnerLoop,
        pairs: &[PointPair],
        weights: Option<&[f64]>,
    ) -> S {
        let pass = Pass {
            references: PairMoments::default_reference_pair(pairs, weights),
            inner_loop,
        };
        reduce(pairs, weights, &pass, false)
    }

    /// Every `f64` of a set of moments, as bits (`==` on `f64` would let 0.0 and
    /// −0.0 pass as equal).
    fn moment_bits(m: &PairMoments) -> Vec<u64> {
        let mut all = vec![m.weight_sum];
        all.extend(m.sum_source.iter().chain(&m.sum_target));
        all.extend(m.sum_source_source.iter().chain(&m.sum_target_target));
        all.extend(m.sum_target_source.iter());
        all.into_iter().map(f64::to_bits).collect()
    }

    fn cross_bits(m: &CrossMoments) -> Vec<u64> {
        let mut all = vec![m.weight_sum, m.sum_source_squared_norm];
        all.extend(m.sum_source.iter().chain(&m.sum_target));
        all.extend(m.sum_target_source.iter());
        all.into_iter().map(f64::to_bits).collect()
    }

    /// On a CPU with AVX2 the AVX2 loop is the one chosen (so that the test below
    /// compares two different loops there).
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn avx2_is_chosen_where_the_cpu_has_it() {
        let has_avx2 =
            std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma");
        assert_eq!(matches!(InnerLoop::detect(), InnerLoop::Avx2(_)), has_avx2);
    }

    /// The AVX2 loop (where the CPU has it: elsewhere both sides are the portable
    /// loop, and `avx2_is_chosen_where_the_cpu_has_it` says which) gives the same
    /// bits as the portable one, weighted or not, for every kind of sum: on random
    /// points at scales from 1e-6 to 1e6 about offsets up to 1e9, with random
    /// weights (so that `(w a) b` and `(w b) a`, or `w (a b)`, would round
    /// differently in most lanes).
    #[test]
    fn every_inner_loop_gives_the_same_bits() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0xB175);
        let (portable, detected) = (InnerLoop::Portable, InnerLoop::detect());
        for (trial, count) in [1, 2, 3, 5, 31, 32, 33, 255, 256, 257, 1000, 4099]
            .into_iter()
            .enumerate()
        {
            let spread = 10f64.powi(-6 + (trial as i32 % 13));
            let offset = 10f64.powi(trial as i32 % 10);
            let point = |rng: &mut rand_chacha::ChaCha8Rng| {
                Point3::new(
                    offset + spread * rng.random_range(-1.0..1.0),
                    -offset + spread * rng.random_range(-1.0..1.0),
                    0.5 * offset + spread * rng.random_range(-1.0..1.0),
                )
            };
            let pairs: Vec<PointPair> = (0..count)
                .map(|_| {
                    let source = point(&mut rng);
                    PointPair::new(source, point(&mut rng))
                })
                .collect();
            let weights: Vec<f64> = (0..count).map(|_| rng.random_range(0.01..10.0)).collect();
            for w in [None, Some(weights.as_slice())] {
                let label = format!(
                    "{count} pairs, spread {spread:e}, weighted: {}",
                    w.is_some()
                );
                let PointPair {
                    source: s,
                    target: t,
                } = *PairMoments::default_reference_pair(&pairs, w);
                let full = |k| moment_bits(&sums_with::<FullSums>(k, &pairs, w).into_moments(s, t));
                let cross =
                    |k| cross_bits(&sums_with::<CrossSums>(k, &pairs, w).into_moments(s, t));
                let rigid =
                    |k| cross_bits(&sums_with::<RigidSums>(k, &pairs, w).0.into_moments(s, t));
                assert_eq!(full(portable), full(detected), "full, {label}");
                assert_eq!(cross(portable), cross(detected), "cross, {label}");
                assert_eq!(rigid(portable), rigid(detected), "rigid, {label}");
            }
        }
    }

    #[test]
    fn odd_counts_and_weights_match_core() {
        for count in [1, 2, 3, 5, 255, 256, 257, 1001] {
            let pairs = sample(count);
            let weights: Vec<f64> = (0..count).map(|i| 0.5 + (i % 7) as f64).collect();
            for w in [None, Some(weights.as_slice())] {
                let fast = accumulate_moments(&pairs, w);
                let core = PairMoments::accumulate(&pairs, w);
                let scale = core.sum_source_source.norm() + core.sum_target_target.norm();
                assert!((fast.sum_target_source - core.sum_target_source).norm() <= 1e-13 * scale);
                assert!((fast.sum_source_source - core.sum_source_source).norm() <= 1e-13 * scale);
                assert!((fast.sum_target_target - core.sum_target_target).norm() <= 1e-13 * scale);
                assert!((fast.weight_sum - core.weight_sum).abs() <= 1e-13 * core.weight_sum);
                let cross = accumulate_cross_moments(&pairs, w);
                assert!(
                    (cross.sum_source_squared_norm - core.sum_source_source.trace()).abs()
                        <= 1e-13 * scale
                );
                assert_eq!(cross.sum_target_source, fast.sum_target_source);
            }
        }
    }
}
