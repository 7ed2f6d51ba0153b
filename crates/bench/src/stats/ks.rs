//! The two-sample Kolmogorov–Smirnov test, [`ks_2samp`] (public
//! definitions are in its docs), with its option types.
//!
//! Reference: Hodges, J. L. Jr. (1958), "The significance probability of
//! the Smirnov two-sample test", *Arkiv för Matematik* 3(5), 469–486.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::StatsError;
use super::input::{check_sample, sorted_copy};
use super::kolmogorov::kolmogorov_sf;
use super::ks_exact::{ExactFailure, exact_pvalue};

/// `auto` computes exact p-values when both samples have at most this many
/// values (SciPy's `MAX_AUTO_N`).
pub const KS_MAX_AUTO_N: usize = 10_000;

/// The alternative hypothesis of [`ks_2samp`], about the CDFs `F` (of `a`)
/// and `G` (of `b`). The null hypothesis is its complement.
///
/// Note that it speaks of the *CDFs*: `F > G` somewhere means that `a`
/// tends to take *smaller* values than `b`.
///
/// Names (for [`FromStr`], [`Display`](fmt::Display) and serde) are
/// SciPy's: `"two-sided"`, `"less"`, `"greater"`.
///
/// # Example
///
/// ```
/// use framereg_bench::stats::Alternative;
///
/// let alt: Alternative = "less".parse()?;
/// assert_eq!(alt, Alternative::Less);
/// assert_eq!(Alternative::TwoSided.to_string(), "two-sided");
/// assert_eq!(Alternative::default(), Alternative::TwoSided);
/// # Ok::<(), framereg_bench::stats::StatsError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Alternative {
    /// `F ≠ G`: the statistic is `D = sup |F_a − F_b|`.
    #[default]
    TwoSided,
    /// `F < G` somewhere (`a` tends to be larger): the statistic is
    /// `D⁻ = sup (F_b − F_a)`.
    Less,
    /// `F > G` somewhere (`a` tends to be smaller): the statistic is
    /// `D⁺ = sup (F_a − F_b)`.
    Greater,
}

impl Alternative {
    /// SciPy's name: `"two-sided"`, `"less"` or `"greater"`.
    ///
    /// # Example
    ///
    /// ```
    /// use framereg_bench::stats::Alternative;
    ///
    /// assert_eq!(Alternative::Greater.as_str(), "greater");
    /// ```
    pub const fn as_str(self) -> &'static str {
        match self {
            Alternative::TwoSided => "two-sided",
            Alternative::Less => "less",
            Alternative::Greater => "greater",
        }
    }
}

impl fmt::Display for Alternative {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Alternative {
    type Err = StatsError;

    /// Parses `"two-sided"`, `"less"` or `"greater"` (ASCII case-insensitive).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        [
            Alternative::TwoSided,
            Alternative::Less,
            Alternative::Greater,
        ]
        .into_iter()
        .find(|a| a.as_str().eq_ignore_ascii_case(s))
        .ok_or_else(|| StatsError::InvalidParameter {
            name: "alternative",
            reason: format!("expected \"two-sided\", \"less\" or \"greater\", got {s:?}"),
        })
    }
}

/// How [`ks_2samp`] computes its p-value.
///
/// Names (for [`FromStr`], [`Display`](fmt::Display) and serde) are
/// SciPy's `method` values: `"auto"`, `"exact"`, `"asymp"`.
///
/// # Example
///
/// ```
/// use framereg_bench::stats::KsMode;
///
/// assert_eq!("asymp".parse::<KsMode>()?, KsMode::Asymp);
/// assert_eq!(KsMode::default().to_string(), "auto");
/// # Ok::<(), framereg_bench::stats::StatsError>(())
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KsMode {
    /// Exact when both samples have at most [`KS_MAX_AUTO_N`] values,
    /// asymptotic otherwise.
    #[default]
    Auto,
    /// The exact null distribution (lattice-path counting). Falls back to
    /// [`Asymp`](KsMode::Asymp), exactly where SciPy does (and warns;
    /// [`KsResult::exact_fallback`] then says why): when
    /// `lcm(n_a, n_b)` is too large (`n_a/g ≥ (2³¹ − 1)/(n_b/g)`), when the
    /// path count overflows (one-sided tests with unequal sizes whose sum
    /// exceeds about 1030), or when the computed probability rounds outside
    /// `[0, 1]` (two-sided, equal sizes, `D` of a few `1/n`: the exact value
    /// is then within an ulp of 1, and so is the asymptotic one).
    Exact,
    /// The asymptotic distribution: Kolmogorov's finite-`n` distribution
    /// (two-sided) or Hodges' approximation (one-sided).
    Asymp,
}

impl KsMode {
    /// SciPy's name: `"auto"`, `"exact"` or `"asymp"`.
    ///
    /// # Example
    ///
    /// ```
    /// use framereg_bench::stats::KsMode;
    ///
    /// assert_eq!(KsMode::Exact.as_str(), "exact");
    /// ```
    pub const fn as_str(self) -> &'static str {
        match self {
            KsMode::Auto => "auto",
            KsMode::Exact => "exact",
            KsMode::Asymp => "asymp",
        }
    }
}

impl fmt::Display for KsMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for KsMode {
    type Err = StatsError;

    /// Parses `"auto"`, `"exact"` or `"asymp"` (ASCII case-insensitive).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        [KsMode::Auto, KsMode::Exact, KsMode::Asymp]
            .into_iter()
            .find(|m| m.as_str().eq_ignore_ascii_case(s))
            .ok_or_else(|| StatsError::InvalidParameter {
                name: "mode",
                reason: format!("expected \"auto\", \"exact\" or \"asymp\", got {s:?}"),
            })
    }
}

/// The outcome of [`ks_2samp`].
///
/// # Example
///
/// Whether an exact p-value was attempted but impossible, so that the
/// asymptotic one was returned (SciPy emits a `RuntimeWarning` then):
///
/// ```
/// use framereg_bench::stats::{Alternative, KsMode, ks_2samp};
///
/// // One-sided, unequal sizes: the lattice-path count C(1401, 700)
/// // overflows a double, so the exact computation fails.
/// let a: Vec<f64> = (0..700).map(f64::from).collect();
/// let b: Vec<f64> = (0..701).map(|i| f64::from(i) + 0.25).collect();
/// let r = ks_2samp(&a, &b, Alternative::Greater, KsMode::Exact)?;
/// assert_eq!(r.mode, KsMode::Asymp);
/// let reason = r.exact_fallback.as_deref().unwrap();
/// assert!(reason.contains("overflows"), "{reason}");
///
/// // Two-sided, the same samples: exact works, nothing fell back.
/// let r = ks_2samp(&a, &b, Alternative::TwoSided, KsMode::Exact)?;
/// assert_eq!((r.mode, r.exact_fallback), (KsMode::Exact, None));
/// # Ok::<(), framereg_bench::stats::StatsError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct KsResult {
    /// The KS statistic in `[0, 1]`: `D`, `D⁺` or `D⁻` according to
    /// [`alternative`](Self::alternative), bit for bit SciPy's `statistic`
    /// (see [`ks_2samp`] for its floating-point definition; it may be
    /// `-0.0` where SciPy's is).
    pub statistic: f64,
    /// The p-value, clipped to `[0, 1]` (SciPy's `pvalue`).
    pub pvalue: f64,
    /// The method actually used: [`KsMode::Exact`] or [`KsMode::Asymp`]
    /// (never `Auto`). `Asymp` after asking for `Exact` means the exact
    /// computation was impossible; [`exact_fallback`](Self::exact_fallback)
    /// then says why.
    pub mode: KsMode,
    /// Size of the first sample.
    pub n_a: usize,
    /// Size of the second sample.
    pub n_b: usize,
    /// The alternative hypothesis tested.
    pub alternative: Alternative,
    /// The observation at which the ECDF difference reaches the statistic
    /// (SciPy's `statistic_location`): as in SciPy, the first such value in
    /// the concatenation of sorted `a` and sorted `b` — the smallest such
    /// value of `a` if there is one, else the smallest of `b`.
    pub statistic_location: f64,
    /// `+1` if `F_a − F_b` is positive there, `−1` if negative (SciPy's
    /// `statistic_sign`).
    pub statistic_sign: i8,
    /// Why the exact p-value could not be computed, when it was attempted
    /// ([`KsMode::Exact`], or [`KsMode::Auto`] with both samples of at most
    /// [`KS_MAX_AUTO_N`] values) and [`mode`](Self::mode) is therefore
    /// [`KsMode::Asymp`]: a lowercase phrase with the numbers involved,
    /// such as `"lcm(50000, 49999) = 2499950000 is too large (the exact
    /// method needs it below 2^31 - 1)"`. These are exactly the cases where
    /// SciPy warns (`RuntimeWarning: ks_2samp: Exact calculation
    /// unsuccessful. Switching to method=asymp.`, or `Exact ks_2samp
    /// calculation not possible with samples sizes …`).
    ///
    /// `None` when the exact p-value was computed, or was never attempted
    /// (asked for [`KsMode::Asymp`], or `Auto` with a large sample). Absent
    /// from the serialized form when `None`, and read as `None` when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exact_fallback: Option<String>,
}

/// The two-sample Kolmogorov–Smirnov test of whether samples `a` and `b`
/// come from the same continuous distribution — `scipy.stats.ks_2samp(a, b,
/// alternative, method)`.
///
/// # Definitions
///
/// The statistic compares the empirical CDFs `F_a` and `F_b` evaluated at
/// every pooled observation `x` (right-continuous ECDFs, SciPy's
/// `searchsorted(…, side="right")`):
///
/// - `D⁺ = max (F_a − F_b)` for [`Alternative::Greater`];
/// - `D⁻ = max (F_b − F_a)` for [`Alternative::Less`];
/// - `D = max(D⁺, D⁻)` for [`Alternative::TwoSided`] (`D⁺` when they tie).
///
/// Its floating-point value is SciPy's, bit for bit (`ks_2samp` in
/// `scipy/stats/_stats_py.py`, SciPy 1.17): with `i = #{a ≤ x}` and
/// `j = #{b ≤ x}`, the differences are `cddiffs = fl(fl(i/n_a) −
/// fl(j/n_b))`; `D⁺ = max cddiffs`, `D⁻ = clip(−min cddiffs, 0, 1)` (so
/// `-0.0` when no difference is negative, as in SciPy), and the two-sided
/// choice compares these floats. That is the statistic reported in
/// asymptotic mode. Where the exact p-value is attempted, SciPy replaces it
/// by `fl(h/ℓ)`, `ℓ = lcm(n_a, n_b)`, with the lattice count
/// `h = round(D·ℓ)`; so does this function, with `h` counted exactly in
/// integers (`(n_b·i − n_a·j)/gcd(n_a, n_b)`, which is what SciPy's
/// rounding recovers), and the exact p-value is computed from that `h`.
/// The two values can differ in the last bits (`0.35000000000000003`
/// asymptotic, `0.35` exact).
///
/// The p-value is `P(statistic ≥ observed)` under the null hypothesis:
///
/// - [`KsMode::Exact`]: the exact permutation distribution, counting
///   lattice paths — Hodges' (1958) reflection sum (two-sided, equal
///   sizes), the Hodges inside-recursion in Viehmann's (2021) `1 − p` form
///   (two-sided, unequal sizes), `C(2n, n−h)/C(2n, n)` (one-sided, equal
///   sizes), and Hodges' boundary-crossing count (one-sided, unequal sizes;
///   it overflows once `n_a + n_b` exceeds about 1030, and then the
///   asymptotic p-value is returned, as SciPy does; see
///   [`KsResult::exact_fallback`]).
/// - [`KsMode::Asymp`], two-sided: [`kstwo_sf`](super::kstwo_sf)`(N, D)`,
///   the one-sample Kolmogorov distribution with
///   `N = round(n_a·n_b/(n_a + n_b))` (half to even, as NumPy).
/// - [`KsMode::Asymp`], one-sided: Hodges' (1958, eq. 5.3) refinement of
///   Smirnov's limit, `exp(−2z² − 2z(m + 2n)/(3√(mn(m+n))))` with
///   `z = D·√(mn/(m+n))` and `m ≥ n` the larger size.
/// - [`KsMode::Auto`] (SciPy's default): exact if `max(n_a, n_b) ≤ 10 000`
///   ([`KS_MAX_AUTO_N`]), asymptotic otherwise.
///
/// Ties are allowed (the ECDFs are evaluated exactly as SciPy does), but
/// the p-values assume continuous data, so with many ties they are
/// conservative.
///
/// References: Hodges, J. L. Jr. (1958), "The significance probability of
/// the Smirnov two-sample test", *Arkiv för Matematik* 3(5), 469–486;
/// Viehmann, T. (2021), arXiv:2102.08037; Simard, R. & L'Ecuyer, P. (2011),
/// *J. Stat. Softw.* 39(11).
///
/// # Agreement with SciPy
///
/// Checked against SciPy 1.17.1 (see `tests/stats_reference.rs`): the
/// statistic, its location and sign, and the mode used agree bit for bit in
/// every mode and alternative; exact two-sided p-values agree bit for bit;
/// one-sided exact p-values agree to about 1e-15 for equal sizes and 1e-11
/// for unequal sizes (where ours are within 1e-15 of exact rational
/// arithmetic and SciPy's are off by up to ~1e-11 from `special.binom`);
/// asymptotic p-values agree to about 1e-16 one-sided and, through
/// [`kstwo_sf`](super::kstwo_sf), 1e-12 two-sided.
///
/// Differences, all at the edges: infinite values are rejected (SciPy
/// accepts them); two-sided asymptotic with `n_a = n_b = 1` uses `N = 1`
/// where SciPy's `round(0.5) = 0` gives NaN.
///
/// # Errors
///
/// [`StatsError::Empty`] if either sample is empty and
/// [`StatsError::NonFinite`] (naming `"a"` or `"b"` and the index) for a NaN
/// or infinity.
///
/// # Example
///
/// ```
/// use framereg_bench::stats::{Alternative, KsMode, ks_2samp};
///
/// let a = [0.61, 0.29, 0.06, 0.59, -1.73, -0.74, 0.51, -0.56, 0.39, 1.64];
/// let b = [2.32, 1.08, 1.97, 1.45, 0.95, 3.28, 0.31, 2.05, 1.69, 1.76];
/// let r = ks_2samp(&a, &b, Alternative::TwoSided, KsMode::Auto)?;
/// assert_eq!(r.statistic, 0.8);
/// assert_eq!(r.mode, KsMode::Exact);
/// // scipy.stats.ks_2samp(a, b).pvalue = 0.002056766762649115
/// assert!((r.pvalue - 0.002_056_766_762_649_115).abs() < 1e-17);
/// assert!(r.pvalue < 0.05); // the distributions differ
/// // a tends to be smaller, i.e. its CDF is greater: "greater" rejects.
/// let g = ks_2samp(&a, &b, Alternative::Greater, KsMode::Auto)?;
/// assert!(g.pvalue < 0.01);
///
/// // D = 7/10, reached at x = 8 where F_a = 8/10 and F_b = 1/10. The
/// // asymptotic statistic is SciPy's float 0.8 − 0.1, the exact one 7/10
/// // (scipy.stats.ks_2samp(a, b, method="asymp" / "exact").statistic).
/// let a = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0];
/// let b = [0.5, 8.5, 9.5, 10.5, 11.5, 12.5, 13.5, 14.5, 15.5, 16.5];
/// let asymp = ks_2samp(&a, &b, Alternative::TwoSided, KsMode::Asymp)?;
/// assert_eq!(asymp.statistic, 0.700_000_000_000_000_1);
/// assert_eq!(asymp.statistic_location, 8.0);
/// let exact = ks_2samp(&a, &b, Alternative::TwoSided, KsMode::Exact)?;
/// assert_eq!(exact.statistic, 0.7);
/// # Ok::<(), framereg_bench::stats::StatsError>(())
/// ```
pub fn ks_2samp(
    a: &[f64],
    b: &[f64],
    alternative: Alternative,
    mode: KsMode,
) -> Result<KsResult, StatsError> {
    check_sample(a, "a")?;
    check_sample(b, "b")?;
    let (sa, sb) = (sorted_copy(a), sorted_copy(b));
    let (n1, n2) = (a.len() as u64, b.len() as u64);
    let ex = extremes(&sa, &sb);

    // SciPy: `minS = clip(-cddiffs[argminS], 0, 1)`, `maxS = cddiffs[argmaxS]`,
    // and `minS > maxS` picks the negative side.
    let min_s = (-ex.min).clamp(0.0, 1.0);
    let max_s = ex.max;
    let (d_float, location, sign, h) = if alternative == Alternative::Less
        || (alternative == Alternative::TwoSided && min_s > max_s)
    {
        (min_s, ex.min_at, -1, ex.minus)
    } else {
        (max_s, ex.max_at, 1, ex.plus)
    };

    // The statistic in units of 1/lcm: h = (n2·i − n1·j)/g.
    let g = gcd(n1, n2);
    let lcm = u128::from(n1 / g) * u128::from(n2);
    let h = h / u128::from(g);

    let (n1g, n2g) = ((n1 / g) as f64, (n2 / g) as f64);
    let mut exact_fallback = None;
    let mut used = match mode {
        KsMode::Auto if a.len().max(b.len()) <= KS_MAX_AUTO_N => KsMode::Exact,
        KsMode::Auto => KsMode::Asymp,
        // SciPy: lcm must fit in an int32.
        KsMode::Exact if n1g >= f64::from(i32::MAX) / n2g => {
            exact_fallback = Some(format!(
                "lcm({n1}, {n2}) = {lcm} is too large (the exact method needs it below 2^31 - 1)"
            ));
            KsMode::Asymp
        }
        m => m,
    };
    let mut statistic = d_float;
    let mut pvalue = f64::NAN;
    if used == KsMode::Exact {
        // SciPy's `_attempt_exact_2kssamp`: `h = round(d*lcm)`, `d = h/lcm`
        // (kept even when the attempt fails). Here lcm < 2³¹, so the float
        // `d` is within far less than 1/2 of h/lcm and the rounding gives
        // back the exact count.
        statistic = h as f64 / lcm as f64;
        debug_assert_eq!((d_float * lcm as f64).round_ties_even(), h as f64);
        let attempt = u64::try_from(h)
            .map_err(|_| ExactFailure::Overflow)
            .and_then(|h| exact_pvalue(n1, n2, g, h, alternative));
        match attempt {
            Ok(p) => pvalue = p,
            Err(failure) => {
                exact_fallback = Some(describe_failure(failure, n1, n2));
                used = KsMode::Asymp;
            }
        }
    }
    if used == KsMode::Asymp {
        pvalue = asymptotic_pvalue(statistic, n1, n2, alternative);
    }

    Ok(KsResult {
        statistic,
        pvalue: pvalue.clamp(0.0, 1.0),
        mode: used,
        n_a: a.len(),
        n_b: b.len(),
        alternative,
        statistic_location: location,
        statistic_sign: sign,
        exact_fallback,
    })
}

/// [`KsResult::exact_fallback`]'s phrase for a failed exact computation.
fn describe_failure(failure: ExactFailure, n1: u64, n2: u64) -> String {
    match failure {
        ExactFailure::Overflow => format!(
            "the count of lattice paths C({}, {}) overflows a double",
            n1 + n2,
            n1.min(n2)
        ),
        ExactFailure::OutOfRange(p) if p.is_nan() => {
            "the exact probability is not a number (its terms under- or overflow)".to_string()
        }
        ExactFailure::OutOfRange(p) => {
            format!("the exact probability rounds to {p}, outside [0, 1]")
        }
    }
}

/// The asymptotic p-value (SciPy's `_ks_2samp_prob`, `mode == "asymp"`).
fn asymptotic_pvalue(d: f64, n1: u64, n2: u64, alternative: Alternative) -> f64 {
    // m >= n: Hodges' one-sided formula is not symmetric in the sizes.
    let (m, n) = (n1.max(n2) as f64, n1.min(n2) as f64);
    let en = m * n / (m + n);
    match alternative {
        Alternative::TwoSided => {
            // NumPy's round is half-to-even; N = 0 (n1 = n2 = 1) is lifted to 1.
            let big_n = (en.round_ties_even() as u64).max(1);
            kolmogorov_sf(big_n, d)
        }
        Alternative::Less | Alternative::Greater => {
            // Hodges (1958), eq. 5.3.
            let z = en.sqrt() * d;
            let expt = -2.0 * (z * z) - 2.0 * z * (m + 2.0 * n) / (m * n * (m + n)).sqrt() / 3.0;
            expt.exp()
        }
    }
}

/// The ECDF differences over the pooled observations `x`, both as SciPy's
/// floats `cddiffs = fl(fl(i/n_a) − fl(j/n_b))` and as the exact integers
/// `n_b·i − n_a·j` (that is, `n_a·n_b·(F_a − F_b)`), with `i = #{a ≤ x}`
/// and `j = #{b ≤ x}`.
struct Extremes {
    /// `max cddiffs` (SciPy's `maxS`; at least `+0.0`, the last point's).
    max: f64,
    /// Where `max` is first reached in SciPy's `data_all`, the
    /// concatenation of sorted `a` and sorted `b` (its `argmaxS`).
    max_at: f64,
    /// `min cddiffs` (at most `+0.0`).
    min: f64,
    /// Where `min` is first reached in `data_all` (SciPy's `argminS`).
    min_at: f64,
    /// `max(0, max (n_b·i − n_a·j))`: `n_a·n_b·D⁺`.
    plus: u128,
    /// `max(0, −min (n_b·i − n_a·j))`: `n_a·n_b·D⁻`.
    minus: u128,
}

/// The first place in `data_all` (sorted `a`, then sorted `b`) where a
/// value is attained: the best value seen at an element of each sample,
/// with the smallest such element.
struct FirstExtreme {
    in_a: (f64, f64),
    in_b: (f64, f64),
}

impl FirstExtreme {
    fn new(worst: f64) -> Self {
        Self {
            in_a: (worst, f64::NAN),
            in_b: (worst, f64::NAN),
        }
    }

    /// `(value, location)` of the extreme: `a`'s if it attains it, since
    /// `a` comes first in `data_all` (NumPy's `argmax` / `argmin` return
    /// the first index).
    fn resolve(&self, better: impl Fn(f64, f64) -> bool) -> (f64, f64) {
        if better(self.in_b.0, self.in_a.0) {
            self.in_b
        } else {
            self.in_a
        }
    }
}

/// One merge pass over the two sorted samples.
fn extremes(sa: &[f64], sb: &[f64]) -> Extremes {
    let (n1, n2) = (sa.len(), sb.len());
    let (f1, f2) = (n1 as f64, n2 as f64);
    let (w1, w2) = (n2 as i128, n1 as i128);
    let (mut i, mut j) = (0_usize, 0_usize);
    let (mut imax, mut imin) = (i128::MIN, i128::MAX);
    let mut max = FirstExtreme::new(f64::NEG_INFINITY);
    let mut min = FirstExtreme::new(f64::INFINITY);
    while i < n1 || j < n2 {
        let x = if j >= n2 || (i < n1 && sa[i] <= sb[j]) {
            sa[i]
        } else {
            sb[j]
        };
        let (i0, j0) = (i, j);
        while i < n1 && sa[i] <= x {
            i += 1;
        }
        while j < n2 && sb[j] <= x {
            j += 1;
        }
        // SciPy: searchsorted(…, side='right') / n, then the difference.
        let diff = i as f64 / f1 - j as f64 / f2;
        // x is an element of a (the first of its ties there is sa[i0]),
        // of b, or of both: each occurrence is a place in data_all.
        if i > i0 {
            if diff > max.in_a.0 {
                max.in_a = (diff, sa[i0]);
            }
            if diff < min.in_a.0 {
                min.in_a = (diff, sa[i0]);
            }
        }
        if j > j0 {
            if diff > max.in_b.0 {
                max.in_b = (diff, sb[j0]);
            }
            if diff < min.in_b.0 {
                min.in_b = (diff, sb[j0]);
            }
        }
        let idiff = i as i128 * w1 - j as i128 * w2;
        imax = imax.max(idiff);
        imin = imin.min(idiff);
    }
    let (max, max_at) = max.resolve(|b, a| b > a);
    let (min, min_at) = min.resolve(|b, a| b < a);
    // The last point has idiff = 0, so imax >= 0 >= imin.
    Extremes {
        max,
        max_at,
        min,
        min_at,
        plus: imax.max(0) as u128,
        minus: (-imin).max(0) as u128,
    }
}

/// Greatest common divisor (Euclid).
fn gcd(mut a: u64, mut b: u64) -> u64 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn statistic_definitions_and_signs() {
        // a entirely below b: F_a ≥ F_b everywhere, D⁺ = 1, D⁻ = 0.
        let a = [1.0, 2.0, 3.0];
        let b = [4.0, 5.0];
        let g = ks_2samp(&a, &b, Alternative::Greater, KsMode::Auto).unwrap();
        let l = ks_2samp(&a, &b, Alternative::Less, KsMode::Auto).unwrap();
        let t = ks_2samp(&a, &b, Alternative::TwoSided, KsMode::Auto).unwrap();
        assert_eq!((g.statistic, l.statistic, t.statistic), (1.0, 0.0, 1.0));
        assert_eq!(l.pvalue, 1.0);
        assert_eq!((t.statistic_sign, t.statistic_location), (1, 3.0));
        // P(D⁺ = 1) = 1/C(5, 2) = 0.1; two-sided doubles it.
        assert!((g.pvalue - 0.1).abs() < 1e-15);
        assert!((t.pvalue - 0.2).abs() < 1e-15);
    }

    #[test]
    fn identical_samples_have_d_zero_and_p_one() {
        let a = [0.3, 0.1, 0.2];
        for alt in [
            Alternative::TwoSided,
            Alternative::Less,
            Alternative::Greater,
        ] {
            for mode in [KsMode::Auto, KsMode::Exact, KsMode::Asymp] {
                let r = ks_2samp(&a, &a, alt, mode).unwrap();
                assert_eq!(r.statistic, 0.0);
                assert_eq!(r.pvalue, 1.0, "{alt} {mode}");
            }
        }
    }

    #[test]
    fn ties_across_samples_use_right_continuous_ecdfs() {
        // At x = 1: F_a = 2/3, F_b = 1/2; at 2: 2/3 vs 1; at 3: 1 vs 1.
        let a = [1.0, 1.0, 3.0];
        let b = [1.0, 2.0];
        let r = ks_2samp(&a, &b, Alternative::TwoSided, KsMode::Exact).unwrap();
        assert!((r.statistic - 1.0 / 3.0).abs() < 1e-16);
        assert_eq!((r.statistic_sign, r.statistic_location), (-1, 2.0));
        // -0.0 and 0.0 tie.
        let z = ks_2samp(&[-0.0], &[0.0], Alternative::TwoSided, KsMode::Auto).unwrap();
        assert_eq!(z.statistic, 0.0);
    }

    #[test]
    fn tiny_samples() {
        let r = ks_2samp(&[1.0], &[2.0], Alternative::TwoSided, KsMode::Auto).unwrap();
        assert_eq!((r.statistic, r.pvalue, r.mode), (1.0, 1.0, KsMode::Exact));
        let r = ks_2samp(&[1.0], &[2.0], Alternative::TwoSided, KsMode::Asymp).unwrap();
        assert_eq!(r.mode, KsMode::Asymp);
        assert!((0.0..=1.0).contains(&r.pvalue));
        let r = ks_2samp(&[1.0], &[2.0], Alternative::Greater, KsMode::Auto).unwrap();
        assert!((r.pvalue - 0.5).abs() < 1e-15);
    }

    #[test]
    fn typed_errors() {
        let e = ks_2samp(&[], &[1.0], Alternative::TwoSided, KsMode::Auto).unwrap_err();
        assert_eq!(e, StatsError::Empty { what: "a" });
        let e = ks_2samp(&[1.0], &[], Alternative::TwoSided, KsMode::Auto).unwrap_err();
        assert_eq!(e, StatsError::Empty { what: "b" });
        let e = ks_2samp(
            &[1.0],
            &[0.0, f64::NAN],
            Alternative::TwoSided,
            KsMode::Auto,
        )
        .unwrap_err();
        assert!(matches!(
            e,
            StatsError::NonFinite {
                sample: "b",
                index: 1,
                ..
            }
        ));
        assert!("sideways".parse::<Alternative>().is_err());
        assert!("fast".parse::<KsMode>().is_err());
        assert_eq!(
            "Two-Sided".parse::<Alternative>().unwrap(),
            Alternative::TwoSided
        );
    }

    #[test]
    fn serde_names_are_scipys() {
        assert_eq!(
            serde_json::to_string(&Alternative::TwoSided).unwrap(),
            "\"two-sided\""
        );
        assert_eq!(serde_json::to_string(&KsMode::Asymp).unwrap(), "\"asymp\"");
        let r = ks_2samp(&[1.0, 2.0], &[1.5, 3.0], Alternative::Less, KsMode::Auto).unwrap();
        let json = serde_json::to_string(&r).unwrap();
        assert!(json.contains("\"alternative\":\"less\""), "{json}");
        assert!(json.contains("\"mode\":\"exact\""), "{json}");
        let back: KsResult = serde_json::from_str(&json).unwrap();
        assert_eq!(back, r);
        for s in ["two-sided", "less", "greater"] {
            assert_eq!(s.parse::<Alternative>().unwrap().to_string(), s);
        }
        for s in ["auto", "exact", "asymp"] {
            assert_eq!(s.parse::<KsMode>().unwrap().to_string(), s);
        }
    }

    #[test]
    fn auto_switches_to_asymp_above_max_auto_n() {
        let a: Vec<f64> = (0..10_001).map(|i| f64::from(i) * 0.5).collect();
        let b: Vec<f64> = (0..50).map(f64::from).collect();
        let r = ks_2samp(&a, &b, Alternative::TwoSided, KsMode::Auto).unwrap();
        assert_eq!(r.mode, KsMode::Asymp);
        let r = ks_2samp(&a[..10_000], &b, Alternative::TwoSided, KsMode::Auto).unwrap();
        assert_eq!(r.mode, KsMode::Exact);
    }

    #[test]
    fn one_sided_exact_falls_back_when_it_overflows() {
        let a: Vec<f64> = (0..700).map(f64::from).collect();
        let b: Vec<f64> = (0..701).map(|i| f64::from(i) + 0.25).collect();
        // b sits just above a, so F_a ≥ F_b: D⁺ > 0 and C(1401, 700) overflows.
        let r = ks_2samp(&a, &b, Alternative::Greater, KsMode::Exact).unwrap();
        assert!(r.statistic > 0.0);
        assert_eq!(r.mode, KsMode::Asymp);
        assert_eq!(
            r.exact_fallback.as_deref(),
            Some("the count of lattice paths C(1401, 700) overflows a double")
        );
        // Auto attempts the exact p-value too (both samples ≤ 10 000).
        let auto = ks_2samp(&a, &b, Alternative::Greater, KsMode::Auto).unwrap();
        assert_eq!(auto, r);
        let r = ks_2samp(&a, &b, Alternative::TwoSided, KsMode::Exact).unwrap();
        assert_eq!((r.mode, r.exact_fallback), (KsMode::Exact, None));
        // Asked for asymp: nothing fell back.
        let r = ks_2samp(&a, &b, Alternative::Greater, KsMode::Asymp).unwrap();
        assert_eq!((r.mode, r.exact_fallback), (KsMode::Asymp, None));
    }

    #[test]
    fn exact_falls_back_when_lcm_is_too_large() {
        // 46349 and 46341 are coprime: lcm = 2 147 859 009 ≥ 2³¹ − 1.
        let a: Vec<f64> = (0..46_349).map(|i| f64::from(i) * 0.5).collect();
        let b: Vec<f64> = (0..46_341).map(|i| f64::from(i) * 0.5 + 0.1).collect();
        let r = ks_2samp(&a, &b, Alternative::TwoSided, KsMode::Exact).unwrap();
        assert_eq!(r.mode, KsMode::Asymp);
        let reason = r.exact_fallback.unwrap();
        assert!(
            reason.starts_with("lcm(46349, 46341) = 2147859009 "),
            "{reason}"
        );
        // Auto never attempts it for samples this large.
        let r = ks_2samp(&a, &b, Alternative::TwoSided, KsMode::Auto).unwrap();
        assert_eq!((r.mode, r.exact_fallback), (KsMode::Asymp, None));
    }

    #[test]
    fn asymptotic_statistic_is_the_float_ecdf_difference() {
        // D = 7/10 at x = 8: F_a = 8/10, F_b = 1/10. SciPy 1.17.1,
        // ks_2samp(a, b, method="asymp").statistic = 0.7000000000000001
        // (0.8 − 0.1 in floats), method="exact": 0.7 (h/lcm).
        let a: Vec<f64> = (1..=10).map(f64::from).collect();
        let b = [0.5, 8.5, 9.5, 10.5, 11.5, 12.5, 13.5, 14.5, 15.5, 16.5];
        for alt in [Alternative::TwoSided, Alternative::Greater] {
            let r = ks_2samp(&a, &b, alt, KsMode::Asymp).unwrap();
            assert_eq!(r.statistic, 0.8 - 0.1);
            assert_ne!(r.statistic, 0.7);
            let r = ks_2samp(&a, &b, alt, KsMode::Exact).unwrap();
            assert_eq!(r.statistic, 0.7);
        }
        // F_a ≥ F_b everywhere, so no difference is negative: SciPy's
        // clip(-0.0, 0, 1) is -0.0 in asymp mode, and h/lcm = 0.0 in exact.
        let r = ks_2samp(&b[..3], &b, Alternative::Less, KsMode::Asymp).unwrap();
        assert_eq!(r.statistic.to_bits(), (-0.0_f64).to_bits());
        let r = ks_2samp(&b[..3], &b, Alternative::Less, KsMode::Exact).unwrap();
        assert_eq!(r.statistic.to_bits(), 0.0_f64.to_bits());
    }

    #[test]
    fn exact_fallback_is_optional_in_serde() {
        let a: Vec<f64> = (0..700).map(f64::from).collect();
        let b: Vec<f64> = (0..701).map(|i| f64::from(i) + 0.25).collect();
        let r = ks_2samp(&a, &b, Alternative::Less, KsMode::Exact).unwrap();
        let json = serde_json::to_string(&r).unwrap();
        assert!(!json.contains("exact_fallback"), "{json}");
        // JSON from before the field existed reads as None.
        assert_eq!(serde_json::from_str::<KsResult>(&json).unwrap(), r);
        let r = ks_2samp(&b, &a, Alternative::Less, KsMode::Exact).unwrap();
        assert!(r.exact_fallback.is_some());
        let json = serde_json::to_string(&r).unwrap();
        assert!(json.contains("\"exact_fallback\":\"the count of"), "{json}");
        assert_eq!(serde_json::from_str::<KsResult>(&json).unwrap(), r);
    }

    fn samples() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
        // Coarse grid values so that ties happen.
        let v = prop::collection::vec((-40_i32..40).prop_map(|k| f64::from(k) / 4.0), 1..40);
        (v.clone(), v)
    }

    proptest! {
        #[test]
        fn statistic_and_pvalue_are_probabilities((a, b) in samples()) {
            for alt in [Alternative::TwoSided, Alternative::Less, Alternative::Greater] {
                for mode in [KsMode::Auto, KsMode::Asymp] {
                    let r = ks_2samp(&a, &b, alt, mode).unwrap();
                    prop_assert!((0.0..=1.0).contains(&r.statistic));
                    prop_assert!((0.0..=1.0).contains(&r.pvalue));
                    prop_assert!(r.mode != KsMode::Auto);
                }
            }
        }

        #[test]
        fn two_sided_is_symmetric_and_one_sided_swap((a, b) in samples()) {
            let ab = ks_2samp(&a, &b, Alternative::TwoSided, KsMode::Auto).unwrap();
            let ba = ks_2samp(&b, &a, Alternative::TwoSided, KsMode::Auto).unwrap();
            prop_assert_eq!(ab.statistic, ba.statistic);
            prop_assert!((ab.pvalue - ba.pvalue).abs() <= 1e-12);
            // Swapping the samples swaps "less" and "greater".
            let l = ks_2samp(&a, &b, Alternative::Less, KsMode::Auto).unwrap();
            let g = ks_2samp(&b, &a, Alternative::Greater, KsMode::Auto).unwrap();
            prop_assert_eq!(l.statistic, g.statistic);
            prop_assert!((l.pvalue - g.pvalue).abs() <= 1e-12);
            // D = max(D⁺, D⁻).
            let gp = ks_2samp(&a, &b, Alternative::Greater, KsMode::Auto).unwrap();
            prop_assert_eq!(ab.statistic, l.statistic.max(gp.statistic));
        }

        #[test]
        fn exact_statistic_is_the_rounded_asymptotic_one((a, b) in samples()) {
            // SciPy's `_attempt_exact_2kssamp`: h = round(d·lcm), d = h/lcm;
            // the location and sign do not depend on the mode.
            let (n1, n2) = (a.len() as u64, b.len() as u64);
            let lcm = (n1 / gcd(n1, n2) * n2) as f64;
            for alt in [Alternative::TwoSided, Alternative::Less, Alternative::Greater] {
                let asymp = ks_2samp(&a, &b, alt, KsMode::Asymp).unwrap();
                let exact = ks_2samp(&a, &b, alt, KsMode::Exact).unwrap();
                // Python's int() turns -0.0 into 0.
                let h = (asymp.statistic * lcm).round_ties_even() as u64 as f64;
                prop_assert_eq!(exact.statistic.to_bits(), (h / lcm).to_bits());
                prop_assert_eq!(exact.statistic_location, asymp.statistic_location);
                prop_assert_eq!(exact.statistic_sign, asymp.statistic_sign);
            }
        }

        #[test]
        fn invariant_to_order_and_monotone_maps((a, b) in samples()) {
            let r = ks_2samp(&a, &b, Alternative::TwoSided, KsMode::Auto).unwrap();
            let mut ra = a.clone();
            ra.reverse();
            let ea: Vec<f64> = ra.iter().map(|x| x.exp()).collect();
            let eb: Vec<f64> = b.iter().map(|x| x.exp()).collect();
            let s = ks_2samp(&ea, &eb, Alternative::TwoSided, KsMode::Auto).unwrap();
            prop_assert_eq!(r.statistic, s.statistic);
            prop_assert_eq!(r.pvalue, s.pvalue);
        }
    }
}
