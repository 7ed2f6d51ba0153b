//! The sums over one block of pairs, as the inner loop leaves them, and the choice
//! of inner loop.
//!
//! Two loops compute the same sums: [`portable`](super::portable), on pairs of
//! `f64` that map onto the 128-bit registers every x86-64 (and aarch64) CPU has,
//! and [`avx2`](super::avx2), on four `f64` at a time, which runs when the CPU has
//! AVX2 (x86-64-v3: Intel since Haswell, AMD since Excavator), detected once at
//! run time. For every sum that [`PackedSums::cross`] and [`PackedSums::full`]
//! read, both perform the same IEEE operations in the same order (a product
//! `(w·a)·b` is taken the same way round, no fused multiply-add), so that the
//! result is the same bits whichever loop runs — on any machine, as on any number
//! of threads (see the [module docs](super)).

use framereg_core::PointPair;

use super::{CrossSums, FullSums, Pass};

/// Two `f64` side by side (a lane pair of the packed layout).
pub(super) type F2 = [f64; 2];

/// The sums of one block in the packed layout. With the offsets
/// `a = [dx, dy]`, `b = [dz, ex]`, `c = [ey, ez]` of each pair
/// (`d = p − p_ref`, `e = q − q_ref`) and its weight `w`, each is a sum over the
/// pairs of the products named, each taken as `(w · first) · second`:
#[derive(Debug, Clone, Copy)]
pub(super) struct PackedSums {
    /// `Σ w` (the count when unweighted).
    pub w: f64,
    /// `w [dx, dy]`, `w [dz, ex]`, `w [ey, ez]`.
    pub a: F2,
    pub b: F2,
    pub c: F2,
    /// `[dx, dy] ex`, `[dx, dy] ey`, `[dx, dy] ez`, `dz [ey, ez]`, and in lane 0
    /// `dz ex` (lane 1 is not read).
    pub ex_d: F2,
    pub ey_d: F2,
    pub ez_d: F2,
    pub dz_e: F2,
    pub dz_ex: F2,
    /// `[dx dx, dy dy]`, `[dz dz, ex ex]` (the squared norm and the scatters).
    pub aa: F2,
    pub bb: F2,
    /// The rest of the scatters: lane 0 of `dx dy`, `[dx dz, dy dz]`,
    /// `[ey ex, ez ex]`, lane 0 of `ey ez`, `[ey ey, ez ez]` (lanes not named are
    /// not read).
    pub dx_dy: F2,
    pub d_dz: F2,
    pub ex_e: F2,
    pub ey_ez: F2,
    pub cc: F2,
}

/// The weights cut to the `pairs` pairs of a block (the caller cut both to the same
/// length already; saying so inside the loop's function, with the loops indexing
/// pairs and weights by one counter, lets the compiler drop the bounds checks of
/// `pairs[index]` and `weights[index]`: checked in the disassembly, an iterator
/// over the pairs beside an index into the weights had kept one on every pair).
/// Unweighted, as given.
#[inline(always)]
pub(super) fn weights_for_loop<const WEIGHTED: bool>(weights: &[f64], pairs: usize) -> &[f64] {
    if WEIGHTED { &weights[..pairs] } else { weights }
}

/// Which inner loop sums a block.
#[derive(Debug, Clone, Copy)]
pub(super) enum InnerLoop {
    /// The 128-bit loop, on every CPU.
    Portable,
    /// The 256-bit loop, when the CPU has AVX2.
    #[cfg(target_arch = "x86_64")]
    Avx2(pulp::x86::V3),
}

impl InnerLoop {
    /// The fastest loop this CPU runs (the CPU is asked once per process).
    #[inline(always)]
    pub(super) fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        if let Some(simd) = pulp::x86::V3::try_new() {
            return InnerLoop::Avx2(simd);
        }
        InnerLoop::Portable
    }

    /// The sums of one block, in input order: the cross terms always, `aa` and
    /// `bb` with `NORM`, the rest of the scatters with `SCATTER`; weighted when
    /// `weights` is given (the pairs are then cut to the weights, as `zip` would).
    #[inline(always)]
    pub(super) fn sums<const NORM: bool, const SCATTER: bool>(
        self,
        pairs: &[PointPair],
        weights: Option<&[f64]>,
        pass: &Pass,
    ) -> PackedSums {
        match weights {
            None => self.block::<false, NORM, SCATTER>(pairs, &[], pass),
            Some(weights) => {
                let n = pairs.len().min(weights.len());
                self.block::<true, NORM, SCATTER>(&pairs[..n], &weights[..n], pass)
            }
        }
    }

    #[inline(always)]
    fn block<const WEIGHTED: bool, const NORM: bool, const SCATTER: bool>(
        self,
        pairs: &[PointPair],
        weights: &[f64],
        pass: &Pass,
    ) -> PackedSums {
        match self {
            InnerLoop::Portable => {
                super::portable::block::<WEIGHTED, NORM, SCATTER>(pairs, weights, pass)
            }
            #[cfg(target_arch = "x86_64")]
            InnerLoop::Avx2(simd) => {
                super::avx2::block::<WEIGHTED, NORM, SCATTER>(simd, pairs, weights, pass)
            }
        }
    }
}

impl PackedSums {
    pub(super) fn cross(&self) -> CrossSums {
        CrossSums {
            w: self.w,
            s: [self.a[0], self.a[1], self.b[0]],
            t: [self.b[1], self.c[0], self.c[1]],
            ts: [
                self.ex_d[0],
                self.ex_d[1],
                self.dz_ex[0],
                self.ey_d[0],
                self.ey_d[1],
                self.dz_e[0],
                self.ez_d[0],
                self.ez_d[1],
                self.dz_e[1],
            ],
            dd: self.aa[0] + self.aa[1] + self.bb[0],
        }
    }

    pub(super) fn full(&self) -> FullSums {
        FullSums {
            cross: self.cross(),
            ss: [
                self.aa[0],
                self.dx_dy[0],
                self.d_dz[0],
                self.aa[1],
                self.d_dz[1],
                self.bb[0],
            ],
            tt: [
                self.bb[1],
                self.ex_e[0],
                self.ex_e[1],
                self.cc[0],
                self.ey_ez[0],
                self.cc[1],
            ],
        }
    }
}
