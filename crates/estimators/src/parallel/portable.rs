//! The block loop on pairs of `f64`: the 128-bit SSE2 registers every x86-64 CPU
//! has (and NEON on aarch64).
//!
//! The arithmetic is written on [`F2`] in the memory order of a pair's six
//! coordinates (`[dx, dy]`, `[dz, ex]`, `[ey, ez]`), so that it maps onto vector
//! registers with plain loads and a few broadcasts: about 25 vector instructions a
//! pair for a rigid fit.

use framereg_core::PointPair;

use super::Pass;
use super::block::{F2, PackedSums, weights_for_loop};

#[inline(always)]
fn add(a: F2, b: F2) -> F2 {
    [a[0] + b[0], a[1] + b[1]]
}

#[inline(always)]
fn sub(a: F2, b: F2) -> F2 {
    [a[0] - b[0], a[1] - b[1]]
}

#[inline(always)]
fn mul(a: F2, b: F2) -> F2 {
    [a[0] * b[0], a[1] * b[1]]
}

#[inline(always)]
fn splat(x: f64) -> F2 {
    [x, x]
}

#[inline(always)]
fn swap(a: F2) -> F2 {
    [a[1], a[0]]
}

/// One pass over a block, in input order: the cross terms always, `aa` and `bb`
/// with `NORM`, the rest of the scatters with `SCATTER`, weighted with `WEIGHTED`
/// (then `weights` is as long as `pairs`).
///
/// The running sums are locals (the compiler keeps them in registers) and the
/// arithmetic is on [`F2`] in the memory order of the coordinates. (Not
/// inlined: the vectoriser then packs the lanes as written, which it does not
/// always do once the lanes are summed in the same function.)
#[inline(never)]
pub(super) fn block<const WEIGHTED: bool, const NORM: bool, const SCATTER: bool>(
    pairs: &[PointPair],
    weights: &[f64],
    pass: &Pass,
) -> PackedSums {
    let r = &pass.references;
    let (ra, rb, rc) = (
        [r.source.x, r.source.y],
        [r.source.z, r.target.x],
        [r.target.y, r.target.z],
    );
    let z = [0.0; 2];
    let (mut sa, mut sb, mut sc) = (z, z, z);
    let (mut ex_d, mut ey_d, mut ez_d, mut dz_e, mut dz_ex) = (z, z, z, z, z);
    let (mut aa, mut bb, mut dx_dy, mut d_dz, mut ex_e, mut ey_ez, mut cc) = (z, z, z, z, z, z, z);
    let mut w_sum = 0.0;
    let weights = weights_for_loop::<WEIGHTED>(weights, pairs.len());
    for index in 0..pairs.len() {
        let pair = &pairs[index];
        let a = sub([pair.source.x, pair.source.y], ra);
        let b = sub([pair.source.z, pair.target.x], rb);
        let c = sub([pair.target.y, pair.target.z], rc);
        let (wa, wb, wc) = if WEIGHTED {
            let w = weights[index];
            w_sum += w;
            (mul(a, splat(w)), mul(b, splat(w)), mul(c, splat(w)))
        } else {
            (a, b, c)
        };
        sa = add(sa, wa);
        sb = add(sb, wb);
        sc = add(sc, wc);
        ex_d = add(ex_d, mul(wa, splat(b[1])));
        ey_d = add(ey_d, mul(wa, splat(c[0])));
        ez_d = add(ez_d, mul(wa, splat(c[1])));
        dz_e = add(dz_e, mul(splat(wb[0]), c));
        dz_ex = add(dz_ex, mul(wb, swap(b)));
        if NORM || SCATTER {
            aa = add(aa, mul(wa, a));
            bb = add(bb, mul(wb, b));
        }
        if SCATTER {
            dx_dy = add(dx_dy, mul(wa, swap(a)));
            d_dz = add(d_dz, mul(wa, splat(b[0])));
            ex_e = add(ex_e, mul(wc, splat(b[1])));
            ey_ez = add(ey_ez, mul(wc, swap(c)));
            cc = add(cc, mul(wc, c));
        }
    }
    PackedSums {
        w: if WEIGHTED { w_sum } else { pairs.len() as f64 },
        a: sa,
        b: sb,
        c: sc,
        ex_d,
        ey_d,
        ez_d,
        dz_e,
        dz_ex,
        aa,
        bb,
        dx_dy,
        d_dz,
        ex_e,
        ey_ez,
        cc,
    }
}
