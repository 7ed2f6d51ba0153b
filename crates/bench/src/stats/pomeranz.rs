//! Pomeranz's recursion for the two-sided one-sample Kolmogorov–Smirnov CDF
//! `P(Dₙ ≤ d)` (private; used by [`kstwo_sf`](super::kstwo_sf) for
//! `n ≤ 140` and `0.754693 < n·d² ≤ 4`, as Simard & L'Ecuyer (2011)
//! prescribe).
//!
//! Row `i` of Pomeranz's matrix is the convolution of row `i − 1` with a
//! truncated Poisson-like vector (`gᵐ/(nᵐ m!)`, `(2g)ᵐ/(nᵐ m!)` or
//! `(1 − 2g)ᵐ/(nᵐ m!)` with `g = min(f, 1 − f)`, `f` the fractional part of
//! `n·d`); only a sliding window of each row is non-zero. The answer is
//! `n!` times the last entry of the last row. Rows are rescaled by `2^128`
//! when they underflow. This follows SciPy's `_kolmogn_Pomeranz`
//! (`scipy/stats/_ksstats.py`) step by step.
//!
//! References:
//! - Pomeranz, J. (1974), "Exact cumulative distribution of the
//!   Kolmogorov–Smirnov statistic for small samples (Algorithm 487)",
//!   *Commun. ACM* 17(12), 703–704.
//! - Simard, R. & L'Ecuyer, P. (2011), "Computing the two-sided
//!   Kolmogorov–Smirnov distribution", *J. Stat. Softw.* 39(11), 1–18, §2.2.

use super::dd::ldexp;

const E128: i64 = 128;

/// Endpoints `[j1, j2]` of the non-zero window of row `i`.
fn window(i: i64, n: i64, ll: i64, ceilf: i64, roundf: i64) -> (i64, i64) {
    let (j1, j2) = if i == 0 {
        (-ll - ceilf - 1, ll + ceilf - 1)
    } else {
        let (half, odd) = ((i + 1) / 2, (i + 1) % 2);
        if odd == 0 {
            if half == n + 1 {
                (n - ll - ceilf - 1, n + ll + ceilf - 1)
            } else {
                (half - 1 - ll - roundf - 1, half + ll - 1 + ceilf - 1)
            }
        } else {
            (half - 1 - ll - 1, half + ll + roundf - 1)
        }
    };
    ((j1 + 2).max(0), j2.min(n))
}

/// `P(Dₙ ≤ d)` by Pomeranz's recursion.
pub(crate) fn kolmogorov_cdf_pomeranz(n: u64, d: f64) -> f64 {
    let ni = n as i64;
    let nf = n as f64;
    let t = nf * d;
    let ll = t.floor() as i64;
    let f = t - ll as f64;
    let g = f.min(1.0 - f);
    let ceilf = i64::from(f > 0.0);
    let roundf = i64::from(f > 0.5);
    let npwrs = (2 * (ll + 1)) as usize;

    // gpower[m] = (g/n)^m / m!, and likewise for 2g and 1 − 2g.
    let mut gpower = vec![1.0; npwrs];
    let mut twogpower = vec![1.0; npwrs];
    let mut onem2gpower = vec![1.0; npwrs];
    let (g_n, twog_n, onem2g_n) = (g / nf, 2.0 * g / nf, (1.0 - 2.0 * g) / nf);
    for m in 1..npwrs {
        let mf = m as f64;
        gpower[m] = gpower[m - 1] * g_n / mf;
        twogpower[m] = twogpower[m - 1] * twog_n / mf;
        onem2gpower[m] = onem2gpower[m - 1] * onem2g_n / mf;
    }

    let mut v0 = vec![0.0; npwrs];
    let mut v1 = vec![0.0; npwrs];
    v1[0] = 1.0;
    let (mut v0s, mut v1s) = (0_i64, 0_i64);
    let mut expnt: i64 = 0;
    let big = ldexp(1.0, E128);
    let small = ldexp(1.0, -E128);

    let (mut j1, _) = window(0, ni, ll, ceilf, roundf);
    for i in 1..(2 * ni + 2) {
        let k1 = j1;
        std::mem::swap(&mut v0, &mut v1);
        std::mem::swap(&mut v0s, &mut v1s);
        v1.fill(0.0);
        let (nj1, j2) = window(i, ni, ll, ceilf, roundf);
        j1 = nj1;
        let pwrs = if i == 1 || i == 2 * ni + 1 {
            &gpower
        } else if i % 2 == 1 {
            &twogpower
        } else {
            &onem2gpower
        };
        let ln2 = j2 - k1 + 1;
        if ln2 > 0 {
            let offset = k1 - v0s;
            let conv_start = j1 - k1;
            let conv_len = j2 - j1 + 1;
            // conv[c] = Σ_{a + b = c} v0[offset + a] · pwrs[b], a, b < ln2.
            for out in 0..conv_len.max(0) {
                let c = conv_start + out;
                let mut acc = 0.0;
                let lo = (c - (ln2 - 1)).max(0);
                let hi = c.min(ln2 - 1);
                for a in lo..=hi {
                    let idx = offset + a;
                    let b = c - a;
                    if idx < 0 || idx as usize >= npwrs || b as usize >= npwrs {
                        continue;
                    }
                    acc += v0[idx as usize] * pwrs[b as usize];
                }
                if (out as usize) < npwrs {
                    v1[out as usize] = acc;
                }
            }
            let vmax = v1.iter().fold(f64::NEG_INFINITY, |m, &x| m.max(x));
            if 0.0 < vmax && vmax < small {
                for x in &mut v1 {
                    *x *= big;
                }
                expnt -= E128;
            }
            v1s = v0s + j1 - k1;
        }
    }

    let idx = ni - v1s;
    let mut ans = if idx >= 0 && (idx as usize) < npwrs {
        v1[idx as usize]
    } else {
        0.0
    };
    for m in 1..=n {
        if ans.abs() > big {
            ans *= small;
            expnt += E128;
        }
        ans *= m as f64;
    }
    if expnt != 0 {
        ans = ldexp(ans, expnt);
    }
    ans.clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::super::durbin::kolmogorov_cdf_durbin;
    use super::*;

    #[test]
    fn agrees_with_durbin() {
        // Two exact algorithms for the same distribution.
        for &(n, d) in &[
            (5_u64, 0.3),
            (10, 0.25),
            (20, 0.2),
            (50, 0.15),
            (100, 0.12),
            (140, 0.1),
        ] {
            let p = kolmogorov_cdf_pomeranz(n, d);
            let q = kolmogorov_cdf_durbin(n, d);
            assert!((p - q).abs() < 1e-13, "n={n} d={d}: {p} vs {q}");
        }
    }
}
