//! The `f32` screen of the consistency test of
//! [`ConsistencyGraph`](super::consistency_graph::ConsistencyGraph): eight lanes
//! of `f32` decide every pair of pairs whose distance difference is clearly
//! inside or clearly outside the tolerance, and the few near it are decided by
//! the exact `f64` test. The graph is bit for bit the one of the `f64` test
//! alone.
//!
//! # The margin
//! The coordinates (already offsets from each frame's median) are scaled by
//! one power of two `s`, exactly, so that every one lies in `[−1, 1]`; the
//! half-widths are scaled alike and clamped at 4. In `f32` (unit roundoff
//! `u = 2⁻²⁴`), with `d = |pᵢ − pⱼ|`, `e = |qᵢ − qⱼ|`, `t` the tolerance and a
//! tilde for the computed value (Higham, *Accuracy and Stability of Numerical
//! Algorithms*, 2nd ed., §2.2 and §3.1):
//! - each rounded coordinate is within `u` of the exact one, so each computed
//!   difference of two is within `2u + u·(2 + 2u) ≤ 4.01u` of the exact one,
//!   and the difference vector within `√3 · 4.01u ≤ 6.95u` in norm;
//! - its computed norm (three squares, two sums, a correctly rounded square
//!   root) has a relative error of at most `γ₃/2 + u ≤ 2.51u`, on a norm of at
//!   most `2√3`: `8.7u`; squares below `f32`'s normal range add at most
//!   `√(3 · 2⁻¹⁴⁹) < 10⁻²²`;
//! - so `|d̃ − d| ≤ 15.7u` and `|ẽ − e| ≤ 15.7u`, and the computed
//!   `|d̃ − ẽ|` (at most `3.47` in magnitude) is within
//!   `2 · 15.7u + 3.5u ≤ 35u` of `|d − e|`;
//! - the tolerance, two rounded half-widths of at most 4 and their sum, is
//!   within `17u` of the exact one.
//!
//! The `f64` test itself is within `10⁻¹³` (in these units) of the exact
//! predicate `|d − e| ≤ t`. So whenever `|d̃ − ẽ| ≤ t̃ − 52u` the `f64` test
//! says consistent, and whenever `|d̃ − ẽ| > t̃ + 52u` it says not: the screen
//! decides those with the margin [`MARGIN`]` = 2⁻¹⁷ = 128u`, and leaves the
//! rest to the `f64` test. A half-width clamped at 4 makes the tolerance at
//! least 4, above any `|d − e|` of coordinates in `[−1, 1]`: consistent in both.
//! Data that cannot be scaled into `f32` (a zero or non-finite extent) is left
//! to the `f64` test throughout.

/// The screen's margin in the scaled units (module docs): `2⁻¹⁷`.
pub(crate) const MARGIN: f32 = 1.0 / 131_072.0;

/// The largest scaled half-width (module docs).
const HALF_WIDTH_CAP: f64 = 4.0;

/// The pairs' offsets and half-widths, scaled into `[−1, 1]` and rounded to
/// `f32`, one column per coordinate.
pub(crate) struct Screen {
    source: [Vec<f32>; 3],
    target: [Vec<f32>; 3],
    half_widths: Vec<f32>,
}

impl Screen {
    /// The screen of the `f64` offset columns and half-widths, or `None` when
    /// they cannot be scaled (every offset zero, or one not finite).
    pub(crate) fn new(
        source: &[Vec<f64>; 3],
        target: &[Vec<f64>; 3],
        half_widths: &[f64],
    ) -> Option<Self> {
        let extent = source
            .iter()
            .chain(target)
            .flat_map(|column| column.iter())
            .fold(0.0f64, |largest, &value| largest.max(value.abs()));
        if !(extent.is_finite() && extent > 0.0) {
            return None;
        }
        // The power of two s with extent · s in (1/2, 1]: exact scaling.
        let mut exponent = extent.log2().ceil() as i32;
        if !(-1000..=1000).contains(&exponent) {
            return None;
        }
        if extent * 2f64.powi(-exponent) > 1.0 {
            exponent += 1; // log2 rounded down just above a power of two
        }
        let scale = 2f64.powi(-exponent);
        let column = |values: &Vec<f64>| -> Vec<f32> {
            values.iter().map(|&value| (value * scale) as f32).collect()
        };
        Some(Self {
            source: [column(&source[0]), column(&source[1]), column(&source[2])],
            target: [column(&target[0]), column(&target[1]), column(&target[2])],
            half_widths: half_widths
                .iter()
                .map(|&h| (h * scale).min(HALF_WIDTH_CAP) as f32)
                .collect(),
        })
    }

    /// For pair `i` against each pair of `start..end` (at most 64): `sure[k]`
    /// is 1 when the screen decides "consistent", `unsure[k]` 1 when it leaves
    /// the pair to the `f64` test. One straight loop over the columns, which
    /// the compiler vectorises (eight lanes under AVX2).
    #[inline(always)]
    pub(crate) fn run(
        &self,
        i: usize,
        start: usize,
        end: usize,
        sure: &mut [u8; 64],
        unsure: &mut [u8; 64],
    ) {
        let [sx, sy, sz] = &self.source;
        let [tx, ty, tz] = &self.target;
        let (pxi, pyi, pzi) = (sx[i], sy[i], sz[i]);
        let (qxi, qyi, qzi) = (tx[i], ty[i], tz[i]);
        let hi = self.half_widths[i];
        let len = end - start;
        let (sx, sy, sz) = (&sx[start..end], &sy[start..end], &sz[start..end]);
        let (tx, ty, tz) = (&tx[start..end], &ty[start..end], &tz[start..end]);
        let h = &self.half_widths[start..end];
        let (sure, unsure) = (&mut sure[..len], &mut unsure[..len]);
        for k in 0..len {
            let (dx, dy, dz) = (pxi - sx[k], pyi - sy[k], pzi - sz[k]);
            let (ex, ey, ez) = (qxi - tx[k], qyi - ty[k], qzi - tz[k]);
            let d = (dx * dx + dy * dy + dz * dz).sqrt();
            let e = (ex * ex + ey * ey + ez * ez).sqrt();
            let gap = (d - e).abs();
            let tolerance = hi + h[k];
            let inside = gap <= tolerance - MARGIN;
            let near = gap <= tolerance + MARGIN;
            sure[k] = u8::from(inside);
            unsure[k] = u8::from(near & !inside);
        }
    }
}

/// The bits of up to 64 flags of 0 or 1 (flag `k` to bit `k`), eight at a
/// time: `x · 0x0102_0408_1020_4080` moves byte `k`'s low bit to bit `56 + k`
/// and no two other products land on the same bit, so nothing carries into
/// the top byte.
#[inline(always)]
pub(crate) fn pack(flags: &[u8; 64], len: usize) -> u64 {
    let mut packed = 0u64;
    for (chunk, bytes) in flags.chunks_exact(8).enumerate() {
        if 8 * chunk >= len {
            break;
        }
        let word = u64::from_le_bytes(bytes.try_into().expect("eight bytes"));
        packed |= (word.wrapping_mul(0x0102_0408_1020_4080) >> 56) << (8 * chunk);
    }
    if len < 64 {
        packed &= (1u64 << len) - 1;
    }
    packed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packing_eight_at_a_time_agrees_with_bit_by_bit() {
        let mut state = 0x1234_5678_9ABC_DEF1u64;
        for len in [0usize, 1, 7, 8, 9, 33, 63, 64] {
            for _ in 0..200 {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                let mut flags = [0u8; 64];
                for (k, flag) in flags.iter_mut().enumerate() {
                    *flag = ((state >> k) & 1) as u8;
                }
                // Flags past `len` are garbage to be ignored.
                let expected = (0..len).fold(0u64, |bits, k| bits | (u64::from(flags[k]) << k));
                assert_eq!(pack(&flags, len), expected, "len {len}");
            }
        }
    }

    #[test]
    fn data_that_cannot_be_scaled_has_no_screen() {
        let zero = [vec![0.0; 3], vec![0.0; 3], vec![0.0; 3]];
        assert!(Screen::new(&zero, &zero, &[1.0; 3]).is_none());
        let huge = [vec![f64::INFINITY, 0.0, 0.0], vec![0.0; 3], vec![0.0; 3]];
        assert!(Screen::new(&huge, &zero, &[1.0; 3]).is_none());
        let fine = [vec![1e3, -2e3, 0.5], vec![0.0; 3], vec![0.0; 3]];
        let screen = Screen::new(&fine, &zero, &[1.0; 3]).unwrap();
        // 2000 scaled by 2^-11 is 0.9765625, within [-1, 1].
        assert_eq!(screen.source[0][1], -2e3 / 2048.0);
    }
}
