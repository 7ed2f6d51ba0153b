//! The one-sided one-sample Kolmogorov–Smirnov distribution: the survival
//! function of `D⁺ₙ = sup (Fₙ − F)` for a sample of size `n`, exact.
//!
//! [`smirnov_sf`] evaluates the Smirnov (1944) / Birnbaum–Tingey (1951)
//! sum
//!
//! ```text
//! P(D⁺ₙ ≥ d) = d · Σ_{v=0}^{⌊n(1−d)⌋} C(n, v) · (d + v/n)^(v−1) · (1 − d − v/n)^(n−v)
//! ```
//!
//! whose terms are all positive, in double-double arithmetic with binomial
//! coefficients and powers kept as (significand, binary exponent) so that
//! nothing over- or underflows. It follows SciPy's `scipy.special.smirnov`
//! (`xsf/cephes/kolmogorov.h`, after van Mulbregt 2018) step by step — its
//! special cases, its exact `⌊n·d⌋`, its early stop — and agrees with it to
//! about 1e-15 relative.
//!
//! References:
//! - Smirnov, N. V. (1944), "Approximate laws of distribution of random
//!   variables from empirical data", *Uspekhi Mat. Nauk* 10, 179–206.
//! - Birnbaum, Z. W. & Tingey, F. H. (1951), "One-sided confidence contours
//!   for probability distribution functions", *Ann. Math. Statist.* 22(4),
//!   592–596.
//! - van Mulbregt, P. (2018), "Computing the cumulative distribution function
//!   and quantiles of the one-sided Kolmogorov–Smirnov statistic",
//!   arXiv:1802.06966.

use super::StatsError;
use super::dd::Dd;
use super::input::check_statistic;

/// `log(2^-1075)`: `exp` of anything below is zero (cephes `MINLOG`).
const MIN_LOG: f64 = -7.451_332_191_019_412e2;
/// Beyond this `n` the sum would take too long; SciPy then uses the
/// approximation `exp(−(6nd + 1)² / 18n)` and so do we.
const MAX_COMPUTE_N: u64 = 1_000_000;

/// Survival function of the one-sided Kolmogorov–Smirnov statistic,
/// `P(D⁺ₙ ≥ d)`, for a sample of size `n` from a continuous distribution —
/// SciPy's `scipy.special.smirnov(n, d)` (= `scipy.stats.ksone.sf(d, n)`).
///
/// Evaluates the Smirnov (1944) / Birnbaum–Tingey (1951) sum
///
/// ```text
/// P(D⁺ₙ ≥ d) = d · Σ_{v=0}^{⌊n(1−d)⌋} C(n, v) · (d + v/n)^(v−1) · (1 − d − v/n)^(n−v)
/// ```
///
/// in double-double arithmetic, following SciPy's algorithm (van Mulbregt
/// 2018) and agreeing with it to about 1e-15 relative, for `n ≤ 1 000 000`;
/// above that, SciPy's approximation `exp(−(6nd + 1)² / 18n)`. `d ≤ 0`
/// gives 1 and `d ≥ 1` gives 0. The time is `O(n)` in the worst case.
///
/// # Errors
///
/// [`StatsError::InvalidParameter`] when `n == 0` or `d` is NaN.
///
/// # Example
///
/// ```
/// use framereg_bench::stats::smirnov_sf;
///
/// // n = 1: P(D⁺ ≥ d) = 1 − d.
/// assert_eq!(smirnov_sf(1, 0.25)?, 0.75);
/// // scipy.special.smirnov(5, 0.3) = 0.34282
/// assert!((smirnov_sf(5, 0.3)? - 0.34282).abs() < 1e-15);
/// # Ok::<(), framereg_bench::stats::StatsError>(())
/// ```
pub fn smirnov_sf(n: u64, d: f64) -> Result<f64, StatsError> {
    check_statistic(n, d)?;
    Ok(smirnov(n, d.clamp(0.0, 1.0)))
}

/// `P(D⁺ₙ ≥ x)` for `n ≥ 1` and `x` in `[0, 1]`.
pub(crate) fn smirnov(n: u64, x: f64) -> f64 {
    if n == 1 {
        return 1.0 - x;
    }
    if x <= 0.0 {
        return 1.0;
    }
    if x >= 1.0 {
        return 0.0;
    }
    let (nx_floor, alpha) = floor_and_fraction(n, x);
    let ni = n as i64;

    // x <= 1/n: P(D⁺ < x) = x (1 + x)^(n−1).
    if nx_floor == 0 || (nx_floor == 1 && alpha == 0.0) {
        let t = pow_dd(Dd::from_f64(1.0) + x, ni - 1).to_f64();
        return 1.0 - x * t;
    }
    // So small that it underflows.
    if -2.0 * n as f64 * x * x < MIN_LOG {
        return 0.0;
    }
    // x >= 1 − 1/n: only the v = 0 term remains.
    if nx_floor >= ni - 1 {
        return pow_dd(Dd::from_f64(1.0) - x, ni).to_f64();
    }
    if n > MAX_COMPUTE_N {
        let log_p = -(6.0 * n as f64 * x + 1.0).powi(2) / 18.0 / n as f64;
        return if log_p < -std::f64::consts::LN_2 {
            log_p.exp()
        } else {
            1.0 + log_p.exp_m1()
        };
    }

    // Last index of the lower sum: ⌊n(1 − x)⌋, without the zero term at
    // x + v/n = 1 when n·x is an integer.
    let mut last = ni - nx_floor - if alpha == 0.0 { 0 } else { 1 };
    if alpha == 0.0 {
        last -= 1;
    }
    let n_terms = last + 1;
    let vmid = ni / 2;

    // v = 0 term: (1 − x)^n / x.
    let first = pow_dd(Dd::from_f64(1.0) - x, ni) / x;
    let mut sum = first;
    // C(n, v) as significand · 2^exponent.
    let mut binom = (Dd::from_f64(1.0), 0_i64);
    update_binomial(&mut binom, ni, 0);
    for v in 1..n_terms {
        let term = term_av(ni, x, v, binom);
        if term.is_finite() && term.hi != 0.0 {
            sum = sum + term;
        }
        if term.hi != 0.0 {
            let remaining = (n_terms - v) as f64;
            if 4.0 * remaining * term.hi.abs() < f64::EPSILON * sum.hi && v != n_terms - 1 {
                break;
            }
        } else if v > vmid {
            break;
        }
        update_binomial(&mut binom, ni, v);
    }
    (sum * x).to_f64().clamp(0.0, 1.0)
}

/// `⌊n·x⌋` and the fractional part, from the exact product `n·x`
/// (double-double), as SciPy's `modNX`.
fn floor_and_fraction(n: u64, x: f64) -> (i64, f64) {
    let nx = Dd::mul_f64s(n as f64, x);
    let hi_floor = nx.hi.floor();
    let floor = if hi_floor == nx.hi {
        Dd::from_f64(hi_floor) + nx.lo.floor()
    } else {
        Dd::from_f64(hi_floor)
    };
    let alpha = (nx - floor).hi;
    let mut whole = floor.to_f64() as i64;
    if alpha >= 1.0 {
        whole += 1;
        return (whole, 0.0);
    }
    (whole, alpha.max(0.0))
}

/// `C(n, j + 1) = C(n, j) · (n − j) / (j + 1)`, renormalised.
fn update_binomial(c: &mut (Dd, i64), n: i64, j: i64) {
    let ratio = Dd::from_f64((n - j) as f64) / ((j + 1) as f64);
    let (m, e) = (c.0 * ratio).frexp();
    *c = (m, c.1 + e);
}

/// One term `C(n, v) · (1 − x − v/n)^(n−v) · (x + v/n)^(v−1)` (SciPy's
/// `computeAv`).
fn term_av(n: i64, x: f64, v: i64, binom: (Dd, i64)) -> Dd {
    let nf = n as f64;
    let base2 = Dd::from_f64((n - v) as f64) / nf - x;
    let (t2, e2) = pow_scaled(base2, n - v);
    let base1 = Dd::from_f64(v as f64) / nf + x;
    let (t1, e1) = pow_scaled(base1, v - 1);
    (t1 * t2 * binom.0).ldexp(binom.1 + e1 + e2)
}

/// `a^m` for a double-double `a` (SciPy's `pow_D`): `pow(a.hi, m)` from the
/// platform's correctly-rounded-in-practice `pow`, corrected for `a.lo`.
pub(crate) fn pow_dd(a: Dd, m: i64) -> Dd {
    if m <= 0 {
        if m == 0 {
            return Dd::from_f64(1.0);
        }
        return Dd::from_f64(1.0) / pow_dd(a, -m);
    }
    if a.hi == 0.0 {
        return Dd::from_f64(0.0);
    }
    let mf = m as f64;
    let ans = a.hi.powf(mf);
    let r = a.lo / a.hi;
    let mut adj = mf * r;
    if adj.abs() > 1e-8 {
        if adj.abs() < 1e-4 {
            // (1 + r)^m ≈ 1 + m r + m (m − 1) r² / 2
            adj += (mf * r) * ((mf - 1.0) / 2.0 * r);
        } else {
            adj = (mf * r.ln_1p()).exp_m1();
        }
    }
    Dd::from_f64(ans) + ans * adj
}

/// `a^m = significand · 2^exponent` without under- or overflow (SciPy's
/// `pow2Scaled_D`): the power is split into chunks whose partial results
/// stay in range, each renormalised.
fn pow_scaled(a: Dd, m: i64) -> (Dd, i64) {
    if m <= 0 {
        if m == 0 {
            return (Dd::from_f64(1.0), 0);
        }
        let (p, e1) = pow_scaled(a, -m);
        let (r, e2) = (Dd::from_f64(1.0) / p).frexp();
        return (r, e2 - e1);
    }
    let (y, ye) = a.frexp();
    if m == 1 || y.hi == 0.0 {
        return (y, ye);
    }
    // y^m stays above 2^-960 if m·log2(y) > -960.
    let lg2y = y.hi.abs().log2();
    if m as f64 * lg2y > -960.0 {
        let (p, pe) = pow_dd(y, m).frexp();
        return (p, pe + m * ye);
    }
    let chunk = ((-480.0 / lg2y).floor() as i64).max(1);
    let (q, r) = (m / chunk, m % chunk);
    let (yr, yre) = pow_scaled(y, r);
    let (yc, yce) = pow_scaled(y, chunk);
    let (ycq, ycqe) = pow_scaled(yc, q);
    let (p, pe) = (yr * ycq).frexp();
    (p, pe + ycqe + yce * q + yre + m * ye)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_forms() {
        // n = 1
        assert_eq!(smirnov(1, 0.3), 0.7);
        // n = 2: P(D⁺ ≥ d) = (1 − d)² for d ≥ 1/2.
        for &d in &[0.55, 0.7, 0.9] {
            let want: f64 = (1.0 - d) * (1.0 - d);
            assert!((smirnov(2, d) - want).abs() < 1e-16, "{d}");
        }
        // d <= 1/n: 1 − d (1 + d)^(n−1)
        let d: f64 = 0.05;
        let want = 1.0 - d * (1.0 + d).powi(9);
        assert!((smirnov(10, d) - want).abs() < 1e-15);
        assert_eq!(smirnov(10, 0.0), 1.0);
        assert_eq!(smirnov(10, 1.0), 0.0);
    }

    #[test]
    fn birnbaum_tingey_sum_small_n() {
        // Direct f64 evaluation of the sum for n = 7 (terms are O(1)).
        let n = 7;
        for &d in &[0.2, 0.31, 0.45, 0.6] {
            let nf = f64::from(n);
            let kmax = (nf * (1.0 - d)).floor() as i32;
            let mut s = 0.0;
            let mut c = 1.0;
            for v in 0..=kmax {
                let vf = f64::from(v);
                s += c * (d + vf / nf).powi(v - 1) * (1.0 - d - vf / nf).powi(n - v);
                c *= f64::from(n - v) / f64::from(v + 1);
            }
            let want = d * s;
            let got = smirnov(7, d);
            assert!((got - want).abs() < 1e-14, "d={d}: {got} vs {want}");
        }
    }

    #[test]
    fn validation() {
        assert!(matches!(
            smirnov_sf(0, 0.5),
            Err(StatsError::InvalidParameter { name: "n", .. })
        ));
        assert!(smirnov_sf(3, f64::NAN).is_err());
        assert_eq!(smirnov_sf(3, -1.0).unwrap(), 1.0);
        assert_eq!(smirnov_sf(3, 2.0).unwrap(), 0.0);
    }

    #[test]
    fn large_n_tail_does_not_underflow_early() {
        // P(D⁺ ≥ d) ≈ exp(−2 n d²) for large n.
        let n = 50_000;
        let d = 0.02;
        let p = smirnov(n, d);
        let rough = (-2.0 * n as f64 * d * d).exp();
        assert!(p > 0.5 * rough && p < 2.0 * rough, "{p} vs {rough}");
    }
}
