//! The block loop on four `f64` at a time (AVX2, x86-64-v3), run when the CPU has
//! it ([`InnerLoop::detect`](super::block::InnerLoop::detect)).
//!
//! Each pair is read as a vector of four and a vector of two of its six
//! coordinates less the reference point, `u = [dx, dy, dz, ex]` and
//! `c = [ey, ez]` (the 48 bytes of a pair as one 32-byte and one 16-byte load),
//! and every sum of [`PackedSums`] is a lane of one of these vector sums (`w` the
//! weight, 1 when unweighted, `e_x` etc. broadcast to every lane):
//!
//! | vector sum          | lanes read                                   |
//! |---------------------|----------------------------------------------|
//! | `Σ w u`, `Σ w c`    | `a`, `b`; `c`                                |
//! | `Σ (w u) e_x`       | `ex_d` (0, 1), `dz_ex` (2)                   |
//! | `Σ (w u) e_y`       | `ey_d` (0, 1), `dz_e[0]` (2)                 |
//! | `Σ (w u) e_z`       | `ez_d` (0, 1), `dz_e[1]` (2)                 |
//! | `Σ (w u) u`         | `aa` (0, 1), `bb` (2, 3)                     |
//! | `Σ (w u) d_y`       | `dx_dy` (0)                                  |
//! | `Σ (w u) d_z`       | `d_dz` (0, 1)                                |
//! | `Σ (w c) e_x`       | `ex_e`                                       |
//! | `Σ (w c) e_z`       | `ey_ez` (0)                                  |
//! | `Σ (w c) c`         | `cc`                                         |
//!
//! Each lane that [`PackedSums::cross`] and [`PackedSums::full`] read is the same
//! product, taken the same way round, as in the [portable](super::portable) loop,
//! and the pairs are summed in the same order, so both loops give the same bits.
//! (The three lanes documented as not read hold other products here.) The rigid
//! fit's loop keeps four running vectors of four and one of two, and costs about
//! 15 instructions a pair, against about 25 for the portable one.
//!
//! The two loads do not overlap on purpose. An earlier layout read
//! `v = [dz, ex, ey, ez]` beside `u`; the compiler then loaded only half of `u`
//! and took its upper half from `v` with a lane insert, a fourth lane-crossing
//! shuffle a pair beside the three broadcasts, on the port that also adds, which
//! made the rigid fit in cache about 4 % slower (`BENCHMARKS.md`).

use std::arch::x86_64::_MM_HINT_T0;

use framereg_core::PointPair;
use pulp::x86::V3;
use pulp::{NullaryFnOnce, cast, f64x2, f64x4};

use super::Pass;
use super::block::{PackedSums, weights_for_loop};

/// Pairs ahead of the current one whose cache line the loop asks for (a software
/// prefetch): 64 pairs, 3 KiB. Measured over 10⁶ pairs (48 MB, beyond the L2
/// cache) against the plain read of the same bytes: 16 pairs ahead 1.26×, 32
/// 1.10×, 64 1.01×, 128 no better. Without the prefetch the pass took about
/// 3.5 times as long: the loop's own work keeps too few cache misses in flight
/// (`BENCHMARKS.md`).
const PREFETCH_DISTANCE: usize = 64;

/// The sums of one block (see
/// [`portable::block`](super::portable::block) for the parameters), with the
/// body compiled for AVX2.
#[inline(always)]
pub(super) fn block<const WEIGHTED: bool, const NORM: bool, const SCATTER: bool>(
    simd: V3,
    pairs: &[PointPair],
    weights: &[f64],
    pass: &Pass,
) -> PackedSums {
    simd.vectorize(Block::<WEIGHTED, NORM, SCATTER> {
        simd,
        pairs,
        weights,
        pass,
    })
}

/// The loop as a value that [`V3::vectorize`] calls inside a function compiled
/// with the AVX2 target features.
struct Block<'a, const WEIGHTED: bool, const NORM: bool, const SCATTER: bool> {
    simd: V3,
    pairs: &'a [PointPair],
    weights: &'a [f64],
    pass: &'a Pass<'a>,
}

impl<const WEIGHTED: bool, const NORM: bool, const SCATTER: bool> NullaryFnOnce
    for Block<'_, WEIGHTED, NORM, SCATTER>
{
    type Output = PackedSums;

    #[inline(always)]
    fn call(self) -> PackedSums {
        let Self {
            simd,
            pairs,
            weights,
            pass,
        } = self;
        let add = |a, b| simd.add_f64x4(a, b);
        let mul = |a, b| simd.mul_f64x4(a, b);
        let add2 = |a: f64x2, b: f64x2| -> f64x2 { cast(simd.sse2._mm_add_pd(cast(a), cast(b))) };
        let mul2 = |a: f64x2, b: f64x2| -> f64x2 { cast(simd.sse2._mm_mul_pd(cast(a), cast(b))) };
        let sub2 = |a: f64x2, b: f64x2| -> f64x2 { cast(simd.sse2._mm_sub_pd(cast(a), cast(b))) };
        let lane = Lanes(simd);
        let r = &pass.references;
        let reference_u = f64x4(r.source.x, r.source.y, r.source.z, r.target.x);
        let reference_c = f64x2(r.target.y, r.target.z);
        let zero = simd.splat_f64x4(0.0);
        let zero2 = f64x2(0.0, 0.0);
        let (mut sum_u, mut sum_c) = (zero, zero2);
        let (mut u_ex, mut u_ey, mut u_ez) = (zero, zero, zero);
        let (mut u_u, mut u_dy, mut u_dz) = (zero, zero, zero);
        let (mut c_ex, mut c_ez, mut c_c) = (zero2, zero2, zero2);
        let mut w_sum = 0.0;
        let weights = weights_for_loop::<WEIGHTED>(weights, pairs.len());
        for index in 0..pairs.len() {
            let pair = &pairs[index];
            // A hint, never a read: an address past the end is harmless.
            let ahead = std::ptr::from_ref(pair).wrapping_add(PREFETCH_DISTANCE);
            simd.sse._mm_prefetch::<_MM_HINT_T0>(ahead.cast::<i8>());
            let (s, t) = (&pair.source, &pair.target);
            let u = simd.sub_f64x4(f64x4(s.x, s.y, s.z, t.x), reference_u);
            let c = sub2(f64x2(t.y, t.z), reference_c);
            let (wu, wc) = if WEIGHTED {
                let w = weights[index];
                w_sum += w;
                (mul(u, simd.splat_f64x4(w)), mul2(c, f64x2(w, w)))
            } else {
                (u, c)
            };
            sum_u = add(sum_u, wu);
            sum_c = add2(sum_c, wc);
            let (ex, ey, ez) = (
                lane.broadcast3(u),
                lane.broadcast_low(c),
                lane.broadcast_high(c),
            );
            u_ex = add(u_ex, mul(wu, ex));
            u_ey = add(u_ey, mul(wu, ey));
            u_ez = add(u_ez, mul(wu, ez));
            if NORM || SCATTER {
                u_u = add(u_u, mul(wu, u));
            }
            if SCATTER {
                let (dy, dz) = (lane.broadcast1(u), lane.broadcast2(u));
                u_dy = add(u_dy, mul(wu, dy));
                u_dz = add(u_dz, mul(wu, dz));
                c_ex = add2(c_ex, mul2(wc, lane.low(ex)));
                c_ez = add2(c_ez, mul2(wc, lane.low(ez)));
                c_c = add2(c_c, mul2(wc, c));
            }
        }
        let low = |x: f64x4| [x.0, x.1];
        let high = |x: f64x4| [x.2, x.3];
        let pair = |x: f64x2| [x.0, x.1];
        PackedSums {
            w: if WEIGHTED { w_sum } else { pairs.len() as f64 },
            a: low(sum_u),
            b: high(sum_u),
            c: pair(sum_c),
            ex_d: low(u_ex),
            ey_d: low(u_ey),
            ez_d: low(u_ez),
            dz_e: [u_ey.2, u_ez.2],
            dz_ex: high(u_ex),
            aa: low(u_u),
            bb: high(u_u),
            dx_dy: low(u_dy),
            d_dz: low(u_dz),
            ex_e: pair(c_ex),
            ey_ez: pair(c_ez),
            cc: pair(c_c),
        }
    }
}

/// Broadcasts of one lane to all four (one `vpermpd` each).
#[derive(Clone, Copy)]
struct Lanes(V3);

impl Lanes {
    /// Lane 1.
    #[inline(always)]
    fn broadcast1(self, x: f64x4) -> f64x4 {
        cast(self.0.avx2._mm256_permute4x64_pd::<0b01_01_01_01>(cast(x)))
    }

    /// Lane 2.
    #[inline(always)]
    fn broadcast2(self, x: f64x4) -> f64x4 {
        cast(self.0.avx2._mm256_permute4x64_pd::<0b10_10_10_10>(cast(x)))
    }

    /// Lane 3.
    #[inline(always)]
    fn broadcast3(self, x: f64x4) -> f64x4 {
        cast(self.0.avx2._mm256_permute4x64_pd::<0b11_11_11_11>(cast(x)))
    }

    /// Lane 0 of a pair in all four lanes.
    #[inline(always)]
    fn broadcast_low(self, x: f64x2) -> f64x4 {
        cast(self.0.avx2._mm256_broadcastsd_pd(cast(x)))
    }

    /// Lane 1 of a pair in all four lanes.
    #[inline(always)]
    fn broadcast_high(self, x: f64x2) -> f64x4 {
        let wide = self.0.avx._mm256_castpd128_pd256(cast(x));
        cast(self.0.avx2._mm256_permute4x64_pd::<0b01_01_01_01>(wide))
    }

    /// The lower two lanes (no instruction: the low half of the register).
    #[inline(always)]
    fn low(self, x: f64x4) -> f64x2 {
        cast(self.0.avx._mm256_castpd256_pd128(cast(x)))
    }
}
