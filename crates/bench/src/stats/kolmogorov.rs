//! The two-sided one-sample Kolmogorov–Smirnov distribution for finite `n`:
//! the survival function of `Dₙ = sup |Fₙ − F|`, SciPy's `kstwo.sf`.
//!
//! [`kstwo_sf`] documents the method used in each region of `(n, d)`
//! (Simard & L'Ecuyer 2011, with SciPy's boundaries).
//!
//! References:
//! - Simard, R. & L'Ecuyer, P. (2011), "Computing the two-sided
//!   Kolmogorov–Smirnov distribution", *J. Stat. Softw.* 39(11), 1–18.
//! - Ruben, H. & Gambino, J. (1982), "The exact distribution of
//!   Kolmogorov's statistic Dₙ for n ≤ 10", *Ann. Inst. Stat. Math.* 34,
//!   167–173.
//! - Miller, L. H. (1956), "Table of percentage points of Kolmogorov
//!   statistics", *J. Am. Stat. Assoc.* 51(273), 111–121.

use super::StatsError;
use super::durbin::kolmogorov_cdf_durbin;
use super::input::check_statistic;
use super::pelz_good::kolmogorov_cdf_pelz_good;
use super::pomeranz::kolmogorov_cdf_pomeranz;
use super::smirnov::smirnov;

/// Survival function of the two-sided one-sample Kolmogorov–Smirnov
/// statistic, `P(Dₙ ≥ d)`, for a sample of size `n` from a continuous
/// distribution — SciPy's `scipy.stats.kstwo.sf(d, n)`.
///
/// It is also what [`ks_2samp`](super::ks_2samp) uses for its two-sided
/// asymptotic p-value, with `n = round(n_a·n_b / (n_a + n_b))`. `d ≤ 0`
/// gives 1 and `d ≥ 1` gives 0. Agrees with SciPy 1.17 to about 1e-15
/// relative where the survival function is computed directly, and to about
/// 1e-16 absolute where it is `1 − CDF`.
///
/// It picks, for each `(n, d)`, the method that Simard &
/// L'Ecuyer (2011, §3 and Fig. 6) found fastest at full double precision,
/// with the region boundaries SciPy's `_kolmogn` uses
/// (`scipy/stats/_ksstats.py`):
///
/// | region | method |
/// |---|---|
/// | `n·d ≤ 1` | Ruben & Gambino (1982) closed form `n!/nⁿ (2nd − 1)ⁿ` |
/// | `n·d ≥ n − 1` | Ruben & Gambino: `2(1 − d)ⁿ` |
/// | `d ≥ ½` | exact: `2 · P(D⁺ₙ ≥ d)` (one-sided [`smirnov_sf`](super::smirnov_sf)) |
/// | `n ≤ 140`, `n·d² ≤ 0.754693` | `1 −` Durbin's matrix (Marsaglia, Tsang & Wang 2003) |
/// | `n ≤ 140`, `n·d² ≤ 4` | `1 −` Pomeranz's recursion (1974) |
/// | `n ≤ 140`, otherwise | Miller's `2 · P(D⁺ₙ ≥ d)` (error < 1e-16 there) |
/// | `n > 140`, `n·d² ≥ 370` | 0 (underflows) |
/// | `n > 140`, `n·d² ≥ 2.2` | Miller's `2 · P(D⁺ₙ ≥ d)` |
/// | `n ≤ 100 000`, `n·d^{3/2} ≤ 1.4` | `1 −` Durbin's matrix |
/// | otherwise | `1 −` the Pelz–Good (1976) asymptotic series |
///
/// The rows marked `1 −` compute the CDF and subtract; they lie where the
/// survival function is not small (above about 7e-4 for `n ≤ 140`, 0.02
/// above), so small p-values always come from a direct, relatively accurate
/// formula.
///
/// References: Simard, R. & L'Ecuyer, P. (2011), "Computing the two-sided
/// Kolmogorov–Smirnov distribution", *J. Stat. Softw.* 39(11), 1–18; the
/// per-method references are in the source.
///
/// # Errors
///
/// [`StatsError::InvalidParameter`] when `n == 0` or `d` is NaN.
///
/// # Example
///
/// ```
/// use framereg_bench::stats::kstwo_sf;
///
/// // n = 1: D₁ = max(U, 1 − U) for uniform U, so P(D₁ ≥ d) = 2(1 − d).
/// assert!((kstwo_sf(1, 0.75)? - 0.5).abs() < 1e-15);
/// // scipy.stats.kstwo.sf(0.1, 100) = 0.2526927570063874
/// assert!((kstwo_sf(100, 0.1)? - 0.252_692_757_006_387_4).abs() < 1e-15);
/// # Ok::<(), framereg_bench::stats::StatsError>(())
/// ```
pub fn kstwo_sf(n: u64, d: f64) -> Result<f64, StatsError> {
    check_statistic(n, d)?;
    Ok(kolmogorov_sf(n, d))
}

/// `P(Dₙ ≥ x)` for `n ≥ 1`, any non-NaN `x` (SciPy's `_kolmogn(n, x,
/// cdf=False)`).
pub(crate) fn kolmogorov_sf(n: u64, x: f64) -> f64 {
    let clip = |p: f64| p.clamp(0.0, 1.0);
    if x >= 1.0 {
        return 0.0;
    }
    if x <= 0.0 {
        return 1.0;
    }
    let nf = n as f64;
    let t = nf * x;
    if t <= 1.0 {
        // Ruben & Gambino: for 1/(2n) < x <= 1/n, P(Dₙ ≤ x) = n!/nⁿ (2t − 1)ⁿ.
        if t <= 0.5 {
            return 1.0;
        }
        let cdf = if n <= 140 {
            let (inv_n, base) = (1.0 / nf, 2.0 * t - 1.0);
            (1..=n).fold(1.0, |p, i| p * (i as f64 * inv_n * base))
        } else {
            (log_factorial_over_power(n) + nf * (2.0 * t - 1.0).ln()).exp()
        };
        return clip(1.0 - cdf);
    }
    if t >= nf - 1.0 {
        // Ruben & Gambino: for x >= 1 − 1/n, P(Dₙ ≥ x) = 2(1 − x)ⁿ.
        return clip(2.0 * (1.0 - x).powf(nf));
    }
    if x >= 0.5 {
        // D⁺ ≥ x and D⁻ ≥ x are disjoint for x > 1/2: exactly twice the
        // one-sided tail.
        return clip(2.0 * smirnov(n, x));
    }
    let nxx = t * x;
    if n <= 140 {
        if nxx <= 0.754693 {
            return clip(1.0 - kolmogorov_cdf_durbin(n, x));
        }
        if nxx <= 4.0 {
            return clip(1.0 - kolmogorov_cdf_pomeranz(n, x));
        }
        // Miller (1956): the intersection term is negligible here.
        return clip(2.0 * smirnov(n, x));
    }
    if nxx >= 370.0 {
        return 0.0;
    }
    if nxx >= 2.2 {
        return clip(2.0 * smirnov(n, x));
    }
    let cdf = if n <= 100_000 && nf * x.powf(1.5) <= 1.4 {
        kolmogorov_cdf_durbin(n, x)
    } else {
        kolmogorov_cdf_pelz_good(n, x)
    };
    clip(1.0 - cdf)
}

/// `log(n! / nⁿ)` by Stirling's series with the `n·log n` removed up front
/// (SciPy's `_log_nfactorial_div_n_pow_n`): `log(n)/2 − n + log(2π)/2 +
/// Σⱼ B₂ⱼ / (2j (2j − 1) n^{2j−1})`.
fn log_factorial_over_power(n: u64) -> f64 {
    // B_{2j} / (2j (2j − 1)) for j = 8, …, 1 (highest power first).
    const STIRLING: [f64; 8] = [
        -0.029_550_653_594_771_242,   // −3617/122400
        0.006_410_256_410_256_41,     // 1/156
        -0.001_917_526_917_526_917_6, // −691/360360
        0.000_841_750_841_750_841_7,  // 1/1188
        -0.000_595_238_095_238_095_3, // −1/1680
        0.000_793_650_793_650_793_7,  // 1/1260
        -0.002_777_777_777_777_778,   // −1/360
        0.083_333_333_333_333_33,     // 1/12
    ];
    let nf = n as f64;
    let rn = 1.0 / nf;
    let x = rn / nf;
    let series = STIRLING.iter().fold(0.0, |acc, &c| acc * x + c);
    nf.ln() / 2.0 - nf + (2.0 * std::f64::consts::PI).ln() / 2.0 + rn * series
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_forms_for_n_1_and_2() {
        // n = 1: P(D₁ ≥ d) = 2(1 − d) for d in [1/2, 1].
        for &d in &[0.5, 0.6, 0.9] {
            assert!((kolmogorov_sf(1, d) - 2.0 * (1.0 - d)).abs() < 1e-15, "{d}");
        }
        assert_eq!(kolmogorov_sf(1, 0.4), 1.0);
        assert_eq!(kolmogorov_sf(7, 0.0), 1.0);
        assert_eq!(kolmogorov_sf(7, 1.0), 0.0);
        assert_eq!(kolmogorov_sf(7, -3.0), 1.0);
    }

    #[test]
    fn stirling_matches_direct_log_factorial() {
        for n in [141_u64, 500, 5000] {
            let direct: f64 = (1..=n).map(|i| (i as f64 / n as f64).ln()).sum();
            let got = log_factorial_over_power(n);
            assert!((got - direct).abs() < 1e-9 * direct.abs(), "{n}");
        }
    }

    #[test]
    fn validation() {
        assert!(kstwo_sf(0, 0.5).is_err());
        assert!(kstwo_sf(5, f64::NAN).is_err());
        assert_eq!(kstwo_sf(5, f64::INFINITY).unwrap(), 0.0);
    }

    #[test]
    fn monotone_in_d_across_method_boundaries() {
        for n in [3_u64, 40, 140, 141, 1000, 20_000, 200_000] {
            let mut last = 1.0;
            for i in 0..=400 {
                let d = f64::from(i) / 400.0;
                let p = kolmogorov_sf(n, d);
                assert!((0.0..=1.0).contains(&p));
                assert!(p <= last + 1e-12, "n={n} d={d}: {p} > {last}");
                last = p;
            }
        }
    }
}
