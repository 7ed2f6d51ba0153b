//! Durbin's matrix algorithm for the two-sided one-sample Kolmogorov–Smirnov
//! CDF `P(Dₙ ≤ d)`, in the form of Marsaglia, Tsang & Wang (2003)
//! (private; used by [`kstwo_sf`](super::kstwo_sf) where Simard &
//! L'Ecuyer (2011) recommend it: small `n·d²`).
//!
//! Write `d = (k − h)/n` with integer `k = ⌈n·d⌉` and `0 ≤ h < 1`. With the
//! `m × m` matrix `H` (`m = 2k − 1`) of Durbin (1968, eq. 2.9), `P(Dₙ ≤ d)
//! = n!/nⁿ · (Hⁿ)ₖₖ`. `Hⁿ` is formed by repeated squaring, rescaling by
//! `2^128` whenever the `(k, k)` entry grows past it, and the exponent is
//! restored at the end — as in SciPy's `_kolmogn_DMTW`
//! (`scipy/stats/_ksstats.py`), which this follows step by step.
//!
//! References:
//! - Durbin, J. (1968), "The probability that the sample distribution
//!   function lies between two parallel straight lines", *Ann. Math.
//!   Statist.* 39(2), 398–411.
//! - Marsaglia, G., Tsang, W. W. & Wang, J. (2003), "Evaluating Kolmogorov's
//!   distribution", *J. Stat. Softw.* 8(18), 1–4.

use super::dd::ldexp;

/// `2^128`, the rescaling step.
const E128: i64 = 128;

/// `P(Dₙ ≤ d)` by the Durbin / Marsaglia–Tsang–Wang matrix power.
pub(crate) fn kolmogorov_cdf_durbin(n: u64, d: f64) -> f64 {
    if d >= 1.0 {
        return 1.0;
    }
    let nd = n as f64 * d;
    if nd <= 0.5 {
        return 0.0;
    }
    let k = nd.ceil() as usize;
    let h = k as f64 - nd;
    let m = 2 * k - 1;

    // v[j] = (1 − h^(j+1)) / (j+1)!, w[j] = 1 / j!
    let mut v = vec![0.0; m];
    let mut w = vec![0.0; m];
    let mut fac = 1.0;
    for j in 1..=m {
        w[j - 1] = fac;
        fac /= j as f64; // may underflow; harmless
        v[j - 1] = (1.0 - h.powf(j as f64)) * fac;
    }
    let tt = (2.0 * h - 1.0).max(0.0).powf(m as f64) - 2.0 * h.powf(m as f64);
    v[m - 1] = (1.0 + tt) * fac;

    // Durbin's H: ones on the super-diagonal band scaled by 1/j!, first column
    // v, last row v reversed.
    let mut hm = Matrix::zeros(m);
    for i in 1..m {
        for r in (i - 1)..m {
            hm.set(r, i, w[r + 1 - i]);
        }
    }
    for r in 0..m {
        hm.set(r, 0, v[r]);
    }
    for c in 0..m {
        hm.set(m - 1, c, v[m - 1 - c]);
    }

    let mut power = Matrix::identity(m);
    let mut nn = n;
    let mut expnt: i64 = 0; // scaling of `power`
    let mut h_expnt: i64 = 0; // scaling of `hm`
    let big = ldexp(1.0, E128);
    while nn > 0 {
        if nn % 2 == 1 {
            power = power.mul(&hm);
            expnt += h_expnt;
        }
        hm = hm.mul(&hm);
        h_expnt *= 2;
        if hm.get(k - 1, k - 1).abs() > big {
            hm.scale(1.0 / big);
            h_expnt += E128;
        }
        nn /= 2;
    }

    let mut p = power.get(k - 1, k - 1);
    // Multiply by n!/nⁿ, rescaling to avoid underflow.
    let nf = n as f64;
    let small = ldexp(1.0, -E128);
    for i in 1..=n {
        p = i as f64 * p / nf;
        if p.abs() < small {
            p *= big;
            expnt -= E128;
        }
    }
    if expnt != 0 {
        p = ldexp(p, expnt);
    }
    p.clamp(0.0, 1.0)
}

/// A small dense row-major square matrix.
#[derive(Clone)]
struct Matrix {
    m: usize,
    a: Vec<f64>,
}

impl Matrix {
    fn zeros(m: usize) -> Self {
        Matrix {
            m,
            a: vec![0.0; m * m],
        }
    }

    fn identity(m: usize) -> Self {
        let mut out = Self::zeros(m);
        for i in 0..m {
            out.set(i, i, 1.0);
        }
        out
    }

    #[inline]
    fn get(&self, r: usize, c: usize) -> f64 {
        self.a[r * self.m + c]
    }

    #[inline]
    fn set(&mut self, r: usize, c: usize, x: f64) {
        self.a[r * self.m + c] = x;
    }

    fn scale(&mut self, s: f64) {
        for x in &mut self.a {
            *x *= s;
        }
    }

    fn mul(&self, other: &Matrix) -> Matrix {
        let m = self.m;
        let mut out = Matrix::zeros(m);
        for i in 0..m {
            for k in 0..m {
                let aik = self.a[i * m + k];
                if aik == 0.0 {
                    continue;
                }
                let row = &other.a[k * m..(k + 1) * m];
                let dst = &mut out.a[i * m..(i + 1) * m];
                for (d, &b) in dst.iter_mut().zip(row) {
                    *d += aik * b;
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ruben_gambino_region() {
        // For 1/(2n) < d <= 1/n, P(Dₙ ≤ d) = n!/nⁿ (2nd − 1)ⁿ.
        let n = 5_u64;
        let d = 0.15;
        let t: f64 = 2.0 * n as f64 * d - 1.0;
        let want = (1..=n).map(|i| i as f64 / n as f64 * t).product::<f64>();
        assert!((kolmogorov_cdf_durbin(n, d) - want).abs() < 1e-15);
    }

    #[test]
    fn limits() {
        assert_eq!(kolmogorov_cdf_durbin(10, 0.04), 0.0);
        assert_eq!(kolmogorov_cdf_durbin(10, 1.0), 1.0);
        // n = 1: P(D₁ ≤ d) = 2d − 1 for d in [1/2, 1].
        assert!((kolmogorov_cdf_durbin(1, 0.8) - 0.6).abs() < 1e-15);
    }
}
