//! Exact null distribution of the two-sample Kolmogorov–Smirnov statistic
//! (private; used by [`ks_2samp`](super::ks_2samp)).
//!
//! Under the null hypothesis every interleaving of the two sorted samples is
//! equally likely, so `P(D ≥ d)` is the fraction of monotone lattice paths
//! from `(0, 0)` to `(m, n)` that reach the boundary `|x/m − y/n| ≥ d`
//! (Gnedenko & Korolyuk 1951; Drion 1952). With `g = gcd(m, n)` and
//! `ℓ = lcm(m, n)`, the statistic takes the values `h/ℓ` for integer `h`,
//! and each function below receives that `h`.
//!
//! The three cases mirror SciPy's `ks_2samp` (`scipy/stats/_stats_py.py`
//! and `_stats_pythran.py`), whose floating-point operations are reproduced
//! in the same order:
//!
//! - two-sided, `m = n`: the reflection-principle sum of Hodges (1958) in a
//!   Horner form free of cancellation ([`prob_outside_square`]);
//! - two-sided, `m ≠ n`: the "inside" recursion of Hodges (1958), rewritten
//!   by Viehmann (2021) to carry `1 − p` directly, so small p-values keep
//!   their relative accuracy ([`prob_outside_band`]);
//! - one-sided: the closed form `C(2n, n−h)/C(2n, n)` for `m = n`
//!   ([`prob_one_sided_square`]) and otherwise Hodges' (1958) count of paths
//!   that cross one diagonal ([`count_paths_outside`]); this count grows
//!   like `C(m+n, n)` and overflows `f64` once `m + n` exceeds about 1030
//!   (for `m ≈ n`), in which case the exact computation *fails* and the
//!   caller falls back to the asymptotic p-value, as SciPy does.
//!
//! References:
//! - Hodges, J. L. Jr. (1958), "The significance probability of the Smirnov
//!   two-sample test", *Arkiv för Matematik* 3(5), 469–486.
//! - Gnedenko, B. V. & Korolyuk, V. S. (1951), "On the maximum discrepancy
//!   between two empirical distributions", *Dokl. Akad. Nauk SSSR* 80,
//!   525–528.
//! - Viehmann, T. (2021), "Numerically more stable computation of the
//!   p-values for the two-sample Kolmogorov–Smirnov test",
//!   arXiv:2102.08037.

use super::binomial::Binomials;
use super::ks::Alternative;

/// Why [`exact_pvalue`] gave up (SciPy's `_attempt_exact_2kssamp`
/// returning `success = False`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum ExactFailure {
    /// One-sided, unequal sizes: the lattice-path count `C(m + n, n)` (or
    /// an intermediate count) overflows `f64` — SciPy's floating-point
    /// overflow error.
    Overflow,
    /// The computed probability (the value carried) rounded outside
    /// `[0, 1]`, or is NaN.
    OutOfRange(f64),
}

/// The exact `P(D ≥ h/ℓ)` for samples of sizes `n1`, `n2` with
/// `g = gcd(n1, n2)`, or why it cannot be computed: it over- or underflows
/// or leaves `[0, 1]` (SciPy's `_attempt_exact_2kssamp`).
pub(crate) fn exact_pvalue(
    n1: u64,
    n2: u64,
    g: u64,
    h: u64,
    alternative: Alternative,
) -> Result<f64, ExactFailure> {
    if h == 0 {
        return Ok(1.0);
    }
    let p = match alternative {
        Alternative::TwoSided if n1 == n2 => prob_outside_square(n1, h),
        Alternative::TwoSided => prob_outside_band(n1, n2, g, h),
        Alternative::Less | Alternative::Greater if n1 == n2 => prob_one_sided_square(n1, h),
        Alternative::Less | Alternative::Greater => {
            let (m, n) = (n1.max(n2), n1.min(n2));
            let binomials = Binomials::up_to(m + n);
            let total = binomials.get((m + n) as i64, n as i64);
            if !total.is_finite() {
                return Err(ExactFailure::Overflow);
            }
            let paths =
                count_paths_outside(m, n, g, h, &binomials).ok_or(ExactFailure::Overflow)?;
            if paths > total {
                return Err(ExactFailure::OutOfRange(paths / total));
            }
            paths / total
        }
    };
    if (0.0..=1.0).contains(&p) {
        Ok(p)
    } else {
        Err(ExactFailure::OutOfRange(p))
    }
}

/// Two-sided, equal sizes: `P(D_{n,n} ≥ h/n)` (SciPy's
/// `_compute_prob_outside_square`).
///
/// By reflection, `P = 2 Σ_{k≥1} (−1)^{k+1} C(2n, n − kh) / C(2n, n)`. Each
/// ratio `Aₖ = C(2n, n−kh)/C(2n, n−(k−1)h)` is a product of `h` factors,
/// and the alternating sum is evaluated as `2A₁(1 − A₂(1 − A₃(…)))`.
pub(crate) fn prob_outside_square(n: u64, h: u64) -> f64 {
    let (n, h) = (n as i64, h as i64);
    let mut p = 0.0;
    let mut k = n / h;
    while k >= 0 {
        let mut p1 = 1.0;
        for j in 0..h {
            p1 = (n - k * h - j) as f64 * p1 / (n + k * h + j + 1) as f64;
        }
        p = p1 * (1.0 - p);
        k -= 1;
    }
    2.0 * p
}

/// One-sided, equal sizes: `P(D⁺_{n,n} ≥ h/n) = C(2n, n−h)/C(2n, n) =
/// Π_{j<h} (n − j)/(n + j + 1)`.
pub(crate) fn prob_one_sided_square(n: u64, h: u64) -> f64 {
    let n = n as f64;
    (0..h).fold(1.0, |p, j| {
        let j = j as f64;
        p * ((n - j) / (n + j + 1.0))
    })
}

/// Two-sided, unequal sizes: the fraction of lattice paths from `(0, 0)` to
/// `(m, n)` that leave the band `|n·x/g − m·y/g| < h` (SciPy's
/// `_compute_outer_prob_inside_method`).
///
/// Column by column, `Q(x, y)` — the probability that a uniformly random
/// path to `(x, y)` has left the band — obeys
/// `Q(x, y) = (x·Q(x−1, y) + y·Q(x, y−1)) / (x + y)` inside the band and is
/// 1 outside it (Viehmann 2021, eq. 5). Only the band is visited.
pub(crate) fn prob_outside_band(m: u64, n: u64, g: u64, h: u64) -> f64 {
    let (m, n) = if m < n { (n, m) } else { (m, n) };
    let (m, n, g, h) = (m as i64, n as i64, g as i64, h as i64);
    let (mg, ng) = (m / g, n / g);
    // col[j] = Q(i, j); entries never reached stay 1 (outside the band).
    let mut col = vec![1.0_f64; (n + 1) as usize];
    let maxj0 = ceil_div(h, mg).min(n + 1);
    for c in col.iter_mut().take(maxj0 as usize) {
        *c = 0.0;
    }
    let mut maxj = maxj0;
    for i in 1..=m {
        let minj = ((ng * i - h).div_euclid(mg) + 1).max(0).min(n);
        maxj = ceil_div(ng * i + h, mg).min(n + 1);
        if maxj <= minj {
            return 1.0;
        }
        let fi = i as f64;
        // Q(i, minj − 1) is outside the band (1), except below the axis.
        let mut val = if minj == 0 { 0.0 } else { 1.0 };
        for j in minj..maxj {
            let fj = j as f64;
            val = (col[j as usize] * fi + val * fj) / (fi + fj);
            col[j as usize] = val;
        }
    }
    col[(maxj - 1) as usize]
}

/// One-sided, unequal sizes: the number of lattice paths from `(0, 0)` to
/// `(m, n)` that reach `m·y ≤ n·x − h·g` somewhere (SciPy's
/// `_count_paths_outside_method`, after Hodges 1958, §4).
///
/// With `xⱼ` the first abscissa at height `j` on or beyond the boundary,
/// `B(j)` — the paths to `(xⱼ, j)` that touch the boundary there first — is
/// `C(xⱼ + j, j) − Σ_{i<j} C(xⱼ − xᵢ + j − i, j − i)·B(i)`, and the count is
/// `Σⱼ B(j)·C(m − xⱼ + n − j, n − j)`. Returns `None` on overflow.
pub(crate) fn count_paths_outside(
    m: u64,
    n: u64,
    g: u64,
    h: u64,
    binomials: &Binomials,
) -> Option<f64> {
    let (m, n) = if m < n { (n, m) } else { (m, n) };
    let (m, n, g, h) = (m as i64, n as i64, g as i64, h as i64);
    let (mg, ng) = (m / g, n / g);
    let lxj = n + (mg - h).div_euclid(mg);
    if lxj <= 0 {
        return Some(binomials.get(m + n, n));
    }
    let xj: Vec<i64> = (0..lxj)
        .map(|j| (h + mg * j + ng - 1).div_euclid(ng))
        .collect();
    let mut b = vec![0.0_f64; lxj as usize];
    b[0] = 1.0;
    for j in 1..lxj as usize {
        let ji = j as i64;
        let mut bj = binomials.get(xj[j] + ji, ji);
        for i in 0..j {
            let ii = i as i64;
            bj -= binomials.get(xj[j] - xj[i] + ji - ii, ji - ii) * b[i];
        }
        if !bj.is_finite() {
            return None;
        }
        b[j] = bj;
    }
    let mut total = 0.0;
    for j in 0..lxj as usize {
        let ji = j as i64;
        total += b[j] * binomials.get((m - xj[j]) + (n - ji), n - ji);
    }
    total.is_finite().then_some(total)
}

/// `⌈a / b⌉` for `b > 0`.
fn ceil_div(a: i64, b: i64) -> i64 {
    -((-a).div_euclid(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force over all C(m+n, n) interleavings, for tiny sizes.
    fn brute_force(m: u64, n: u64, h: u64, two_sided: bool) -> f64 {
        let (m, n) = (m as i64, n as i64);
        let g = gcd(m, n);
        let lcm = m / g * n;
        let mut hits = 0_u64;
        let mut total = 0_u64;
        let steps = (m + n) as u32;
        for mask in 0_u64..(1 << steps) {
            if mask.count_ones() as i64 != n {
                continue;
            }
            total += 1;
            let (mut x, mut y) = (0_i64, 0_i64);
            let mut reached = false;
            for s in 0..steps {
                if mask >> s & 1 == 1 {
                    y += 1;
                } else {
                    x += 1;
                }
                // D⁺ direction: x/m − y/n, in units of 1/lcm.
                let diff = x * (lcm / m) - y * (lcm / n);
                let hit = if two_sided {
                    diff.abs() >= h as i64
                } else {
                    diff >= h as i64
                };
                reached |= hit;
            }
            hits += u64::from(reached);
        }
        hits as f64 / total as f64
    }

    fn gcd(a: i64, b: i64) -> i64 {
        if b == 0 { a } else { gcd(b, a % b) }
    }

    #[test]
    fn all_four_methods_match_brute_force() {
        for &(m, n) in &[
            (3_u64, 3_u64),
            (4, 4),
            (5, 3),
            (6, 4),
            (7, 2),
            (8, 5),
            (6, 6),
        ] {
            let g = gcd(m as i64, n as i64) as u64;
            let lcm = m / g * n;
            for h in 1..=lcm {
                let two = exact_pvalue(m, n, g, h, Alternative::TwoSided).unwrap();
                let one = exact_pvalue(m, n, g, h, Alternative::Greater).unwrap();
                let want_two = brute_force(m, n, h, true);
                let want_one = brute_force(m, n, h, false);
                assert!(
                    (two - want_two).abs() < 1e-14,
                    "{m},{n},{h}: {two} vs {want_two}"
                );
                assert!(
                    (one - want_one).abs() < 1e-14,
                    "{m},{n},{h}: {one} vs {want_one}"
                );
            }
        }
    }

    #[test]
    fn one_sided_overflow_is_a_failure_not_a_number() {
        // C(2100, 1050) overflows f64: the exact one-sided method gives up.
        assert_eq!(
            exact_pvalue(1050, 1049, 1, 1000, Alternative::Less),
            Err(ExactFailure::Overflow)
        );
        // Equal sizes never overflow.
        assert!(exact_pvalue(5000, 5000, 5000, 100, Alternative::Less).is_ok());
    }
}
