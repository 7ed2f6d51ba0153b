//! The block loop on four `f64` at a time (AVX2, x86-64-v3), run when the CPU has
//! it ([`InnerLoop::detect`](super::block::InnerLoop::detect)).
//!
//! Each pair is read as two overlapping vectors of its six coordinates less the
//! reference point, `u = [dx, dy, dz, ex]` and `v = [dz, ex, ey, ez]`, and every
//! sum of [`PackedSums`] is a lane of one of these vector sums (`w` the weight,
//! 1 when unweighted, `e_x` etc. broadcast to all four lanes):
//!
//! | vector sum          | lanes read                                   |
//! |---------------------|----------------------------------------------|
//! | `Σ w u`, `Σ w v`    | `a`, `b`; `c` (lanes 2, 3)                   |
//! | `Σ (w u) e_x`       | `ex_d` (0, 1), `dz_ex` (2)                   |
//! | `Σ (w u) e_y`       | `ey_d` (0, 1), `dz_e[0]` (2)                 |
//! | `Σ (w u) e_z`       | `ez_d` (0, 1), `dz_e[1]` (2)                 |
//! | `Σ (w u) u`         | `aa` (0, 1), `bb` (2, 3)                     |
//! | `Σ (w u) d_y`       | `dx_dy` (0)                                  |
//! | `Σ (w u) d_z`       | `d_dz` (0, 1)                                |
//! | `Σ (w v) e_x`       | `ex_e` (2, 3)                                |
//! | `Σ (w v) e_z`       | `ey_ez` (2)                                  |
//! | `Σ (w v) v`         | `cc` (2, 3)                                  |
//!
//! Each lane that [`PackedSums::cross`] and [`PackedSums::full`] read is the same
//! product, taken the same way round, as in the [portable](super::portable) loop,
//! and the pairs are summed in the same order, so both loops give the same bits.
//! (The three lanes documented as not read hold other products here.) The rigid fit's loop keeps five running
//! vectors and costs about 15 instructions a pair, against about 25 for the
//! portable one.

use std::arch::x86_64::_MM_HINT_T0;

use framereg_core::PointPair;
use pulp::x86::V3;
use pulp::{NullaryFnOnce, cast, f64x4};

use super::Pass;
use super::block::{PackedSums, weights_for_loop};

/// Pairs ahead of the current one whose cache line the loop asks for (a software
/// prefetch): 64 pairs, 3 KiB. Measured over 10⁶ pairs (48 MB, beyond the L2
/// cache) against the plain read of the same bytes: 16 pairs ahead 1.26×, 32
/// 1.10×, 64 1.01×, 128 no better. Without the prefetch the pass took 7.0 ms
/// instead of 2.0 ms: the loop's own work keeps too few cache misses in flight.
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
    pass: &'a Pass,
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
        let lane = Lanes(simd);
        let r = &pass.references;
        let reference_u = f64x4(r.source.x, r.source.y, r.source.z, r.target.x);
        let reference_v = f64x4(r.source.z, r.target.x, r.target.y, r.target.z);
        let zero = simd.splat_f64x4(0.0);
        let (mut sum_u, mut sum_v) = (zero, zero);
        let (mut u_ex, mut u_ey, mut u_ez) = (zero, zero, zero);
        let (mut u_u, mut u_dy, mut u_dz) = (zero, zero, zero);
        let (mut v_ex, mut v_ez, mut v_v) = (zero, zero, zero);
        let mut w_sum = 0.0;
        let weights = weights_for_loop::<WEIGHTED>(weights, pairs.len());
        for (index, pair) in pairs.iter().enumerate() {
            // A hint, never a read: an address past the end is harmless.
            let ahead = std::ptr::from_ref(pair).wrapping_add(PREFETCH_DISTANCE);
            simd.sse._mm_prefetch::<_MM_HINT_T0>(ahead.cast::<i8>());
            let (s, t) = (&pair.source, &pair.target);
            let u = simd.sub_f64x4(f64x4(s.x, s.y, s.z, t.x), reference_u);
            let v = simd.sub_f64x4(f64x4(s.z, t.x, t.y, t.z), reference_v);
            let (wu, wv) = if WEIGHTED {
                let w = weights[index];
                w_sum += w;
                let w = simd.splat_f64x4(w);
                (mul(u, w), mul(v, w))
            } else {
                (u, v)
            };
            sum_u = add(sum_u, wu);
            sum_v = add(sum_v, wv);
            let (ex, ey, ez) = (lane.broadcast3(u), lane.broadcast2(v), lane.broadcast3(v));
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
                v_ex = add(v_ex, mul(wv, ex));
                v_ez = add(v_ez, mul(wv, ez));
                v_v = add(v_v, mul(wv, v));
            }
        }
        let low = |x: f64x4| [x.0, x.1];
        let high = |x: f64x4| [x.2, x.3];
        PackedSums {
            w: if WEIGHTED { w_sum } else { pairs.len() as f64 },
            a: low(sum_u),
            b: high(sum_u),
            c: high(sum_v),
            ex_d: low(u_ex),
            ey_d: low(u_ey),
            ez_d: low(u_ez),
            dz_e: [u_ey.2, u_ez.2],
            dz_ex: high(u_ex),
            aa: low(u_u),
            bb: high(u_u),
            dx_dy: low(u_dy),
            d_dz: low(u_dz),
            ex_e: high(v_ex),
            ey_ez: high(v_ez),
            cc: high(v_v),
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
}
