//! Descriptive statistics of one sample: [`Summary`], [`percentile`] and
//! [`median`].
//!
//! Mean and standard deviations use the corrected two-pass algorithm of
//! Chan, Golub & LeVeque (1983) with compensated sums (see the private
//! `moments` module); the order statistics follow NumPy's definitions
//! exactly, so results agree with NumPy to the last bit or two.

use serde::{Deserialize, Serialize};

use super::StatsError;
use super::input::{check_sample, sorted_copy};
use super::moments::Moments;

/// Summary statistics of one sample (for example, the per-site registration
/// errors of one case).
///
/// Which standard deviation is which:
///
/// | field | divides by | NumPy | also |
/// |---|---|---|---|
/// | [`std_population`](Self::std_population) | `n` | `np.std(x)` (`ddof=0`) | Excel `STDEV.P` |
/// | [`std_sample`](Self::std_sample) | `n − 1` | `np.std(x, ddof=1)` | pandas `Series.std()`, MATLAB `std`, Excel `STDEV.S` |
///
/// A table that reports "mean, std over 32 sites" (as the NIST paper's
/// Table I does) normally means the sample standard deviation, `std_sample`;
/// say which one a report uses. `std_sample` is `None` for a single value,
/// where it is undefined (NumPy would return NaN with a warning).
///
/// The mean and both standard deviations come from a two-pass algorithm
/// with the Chan–Golub–LeVeque correction and compensated sums; the median
/// and [`p95`](Self::p95) are NumPy's `np.median` and `np.percentile(x, 95)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Summary {
    /// Number of values.
    pub n: usize,
    /// Arithmetic mean.
    pub mean: f64,
    /// Population standard deviation `sqrt(Σ (xᵢ − mean)² / n)`: NumPy's
    /// `np.std(x)`, i.e. `ddof=0`.
    pub std_population: f64,
    /// Sample standard deviation `sqrt(Σ (xᵢ − mean)² / (n − 1))`: NumPy's
    /// `np.std(x, ddof=1)`. `None` when `n == 1`.
    pub std_sample: Option<f64>,
    /// Median: the middle value, or the mean of the two middle values
    /// (NumPy's `np.median`).
    pub median: f64,
    /// Root mean square `sqrt(Σ xᵢ² / n)` (for errors: the RMS error).
    pub rms: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// 95th percentile with linear interpolation (see [`percentile`]).
    pub p95: f64,
}

impl Summary {
    /// Summarises a finite, non-empty sample.
    ///
    /// # Errors
    ///
    /// [`StatsError::Empty`] for an empty slice and
    /// [`StatsError::NonFinite`] (with the index) for a NaN or infinity.
    ///
    /// # Example
    ///
    /// ```
    /// use framereg_bench::stats::Summary;
    ///
    /// let s = Summary::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0])?;
    /// assert_eq!(s.n, 8);
    /// assert_eq!(s.mean, 5.0);
    /// assert_eq!(s.std_population, 2.0); // np.std(x)
    /// assert!((s.std_sample.unwrap() - 2.138_089_935_299_395).abs() < 1e-15); // ddof=1
    /// assert_eq!(s.median, 4.5);
    /// assert_eq!((s.min, s.max), (2.0, 9.0));
    /// assert!((s.p95 - 8.3).abs() < 1e-12);
    /// # Ok::<(), framereg_bench::stats::StatsError>(())
    /// ```
    pub fn of(data: &[f64]) -> Result<Summary, StatsError> {
        check_sample(data, "data")?;
        let sorted = sorted_copy(data);
        let moments = Moments::of(data);
        let min = sorted[0];
        let max = sorted[sorted.len() - 1];
        let (min_abs, max_abs) = data.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), x| {
            (lo.min(x.abs()), hi.max(x.abs()))
        });
        Ok(Summary {
            n: data.len(),
            // The exact mean lies in [min, max]; clamping only removes
            // rounding error (e.g. for constant data).
            mean: moments.mean().clamp(min, max),
            std_population: moments.std(0).unwrap_or(0.0),
            std_sample: moments.std(1),
            median: median_sorted(&sorted),
            // Likewise the exact RMS lies in [min |x|, max |x|].
            rms: moments.rms().clamp(min_abs, max_abs),
            min,
            max,
            p95: percentile_sorted(&sorted, 95.0 / 100.0),
        })
    }
}

/// The `q`-th percentile (`q` in percent, `0 ..= 100`) with linear
/// interpolation between the closest ranks.
///
/// This is NumPy's default `np.percentile(data, q)` (`method="linear"`,
/// Hyndman & Fan 1996 definition 7, also R's default `type = 7` and
/// Excel's `PERCENTILE.INC`): with the sorted values `x₍₀₎ ≤ … ≤ x₍ₙ₋₁₎`,
/// the virtual index is `h = (n − 1)·q/100`, and the result is
/// `x₍⌊h⌋₎ + (h − ⌊h⌋)·(x₍⌊h⌋+1₎ − x₍⌊h⌋₎)`, evaluated in the same
/// floating-point order as NumPy's `_lerp`.
///
/// Reference: Hyndman, R. J. & Fan, Y. (1996), "Sample quantiles in
/// statistical packages", *The American Statistician* 50(4), 361–365.
///
/// # Errors
///
/// [`StatsError::Empty`], [`StatsError::NonFinite`] for the data, and
/// [`StatsError::InvalidParameter`] when `q_percent` is not a finite number
/// in `[0, 100]`.
///
/// # Example
///
/// ```
/// use framereg_bench::stats::percentile;
///
/// let x = [1.0, 2.0, 3.0, 4.0];
/// assert_eq!(percentile(&x, 50.0)?, 2.5);
/// assert_eq!(percentile(&x, 100.0)?, 4.0);
/// assert!((percentile(&x, 95.0)? - 3.85).abs() < 1e-12);
/// assert!(percentile(&x, 101.0).is_err());
/// # Ok::<(), framereg_bench::stats::StatsError>(())
/// ```
pub fn percentile(data: &[f64], q_percent: f64) -> Result<f64, StatsError> {
    if !(0.0..=100.0).contains(&q_percent) {
        return Err(StatsError::InvalidParameter {
            name: "q_percent",
            reason: format!("must be a number in [0, 100], got {q_percent}"),
        });
    }
    check_sample(data, "data")?;
    Ok(percentile_sorted(&sorted_copy(data), q_percent / 100.0))
}

/// The median: the middle value of the sorted sample, or the mean of the two
/// middle values when `n` is even (NumPy's `np.median`).
///
/// # Errors
///
/// [`StatsError::Empty`] and [`StatsError::NonFinite`].
///
/// # Example
///
/// ```
/// use framereg_bench::stats::median;
///
/// assert_eq!(median(&[3.0, 1.0, 2.0])?, 2.0);
/// assert_eq!(median(&[4.0, 1.0, 3.0, 2.0])?, 2.5);
/// # Ok::<(), framereg_bench::stats::StatsError>(())
/// ```
pub fn median(data: &[f64]) -> Result<f64, StatsError> {
    check_sample(data, "data")?;
    Ok(median_sorted(&sorted_copy(data)))
}

/// Median of sorted, non-empty data, as `np.median`: `(a + b) / 2` for the
/// two middle values (halved first if the sum would overflow).
fn median_sorted(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        let (a, b) = (sorted[n / 2 - 1], sorted[n / 2]);
        let s = a + b;
        if s.is_finite() {
            s / 2.0
        } else {
            a / 2.0 + b / 2.0
        }
    }
}

/// Linear-interpolation quantile of sorted, non-empty data, `q` in `[0, 1]`,
/// following NumPy's `_quantile` / `_lerp` step by step.
pub(crate) fn percentile_sorted(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    let last = n - 1;
    let virtual_index = last as f64 * q;
    if virtual_index >= last as f64 {
        return sorted[last];
    }
    if virtual_index <= 0.0 {
        return sorted[0];
    }
    let below = virtual_index.floor();
    let i = below as usize;
    let gamma = virtual_index - below;
    lerp(sorted[i], sorted[i + 1], gamma)
}

/// NumPy's `_lerp`: `a + (b − a)·t`, or `b − (b − a)·(1 − t)` for `t ≥ ½`
/// (so that `t = 1` gives `b` exactly). Halves the operands if `b − a`
/// overflows.
fn lerp(a: f64, b: f64, t: f64) -> f64 {
    let diff = b - a;
    if !diff.is_finite() {
        return 2.0 * lerp(a / 2.0, b / 2.0, t);
    }
    if t >= 0.5 {
        b - diff * (1.0 - t)
    } else {
        a + diff * t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn one_value() {
        let s = Summary::of(&[3.5]).unwrap();
        assert_eq!(s.n, 1);
        assert_eq!(s.mean, 3.5);
        assert_eq!(s.std_population, 0.0);
        assert_eq!(s.std_sample, None);
        assert_eq!(
            (s.median, s.rms, s.min, s.max, s.p95),
            (3.5, 3.5, 3.5, 3.5, 3.5)
        );
    }

    #[test]
    fn two_values() {
        let s = Summary::of(&[1.0, 3.0]).unwrap();
        assert_eq!(s.mean, 2.0);
        assert_eq!(s.std_population, 1.0);
        assert_eq!(s.std_sample, Some(std::f64::consts::SQRT_2));
        assert_eq!(s.median, 2.0);
        assert_eq!(s.rms, 5.0_f64.sqrt());
        assert_eq!(s.p95, 2.9);
    }

    #[test]
    fn constant_data_has_zero_spread() {
        let s = Summary::of(&[0.1; 7]).unwrap();
        assert_eq!(s.mean, 0.1);
        assert_eq!(s.std_population, 0.0);
        assert_eq!(s.std_sample, Some(0.0));
        assert_eq!(s.rms, 0.1);
    }

    #[test]
    fn typed_errors() {
        assert_eq!(Summary::of(&[]), Err(StatsError::Empty { what: "data" }));
        assert!(matches!(
            Summary::of(&[1.0, f64::NAN]),
            Err(StatsError::NonFinite { sample: "data", index: 1, value }) if value.is_nan()
        ));
        assert!(matches!(
            percentile(&[1.0], -0.5),
            Err(StatsError::InvalidParameter {
                name: "q_percent",
                ..
            })
        ));
        assert!(matches!(
            percentile(&[1.0], f64::NAN),
            Err(StatsError::InvalidParameter { .. })
        ));
        assert_eq!(median(&[]), Err(StatsError::Empty { what: "data" }));
    }

    #[test]
    fn numpy_linear_percentiles() {
        // np.percentile(np.arange(10.0), [0, 10, 25, 33, 50, 90, 99, 100])
        let x: Vec<f64> = (0..10).map(f64::from).collect();
        let cases = [
            (0.0, 0.0),
            (10.0, 0.9),
            (25.0, 2.25),
            (33.0, 2.97),
            (50.0, 4.5),
            (90.0, 8.1),
            (99.0, 8.91),
            (100.0, 9.0),
        ];
        for (q, want) in cases {
            // Bit-for-bit NumPy 2.4.6.
            assert_eq!(percentile(&x, q).unwrap(), want, "q={q}");
        }
        assert_eq!(
            percentile(&[1.0, 2.0, 3.0, 4.0], 95.0).unwrap(),
            3.8499999999999996
        );
        // Unsorted input and ties.
        assert_eq!(percentile(&[5.0, 1.0, 1.0, 3.0], 50.0).unwrap(), 2.0);
    }

    #[test]
    fn extremes_do_not_overflow() {
        let x = [-f64::MAX, f64::MAX];
        assert_eq!(median(&x).unwrap(), 0.0);
        assert_eq!(percentile(&x, 50.0).unwrap(), 0.0);
        assert_eq!(percentile(&x, 100.0).unwrap(), f64::MAX);
        let s = Summary::of(&x).unwrap();
        assert_eq!(s.mean, 0.0);
        assert_eq!(s.std_population, f64::MAX);
        assert_eq!(s.rms, f64::MAX);
    }

    #[test]
    fn serde_round_trip() {
        let s = Summary::of(&[1.0, 2.0, 4.0]).unwrap();
        let json = serde_json::to_string(&s).unwrap();
        let back: Summary = serde_json::from_str(&json).unwrap();
        assert_eq!(back, s);
        let one = Summary::of(&[1.0]).unwrap();
        let json = serde_json::to_string(&one).unwrap();
        assert!(json.contains("\"std_sample\":null"), "{json}");
    }

    fn finite_vec() -> impl Strategy<Value = Vec<f64>> {
        prop::collection::vec(-1e6_f64..1e6, 1..60)
    }

    proptest! {
        #[test]
        fn mean_and_order_statistics_lie_between_min_and_max(x in finite_vec()) {
            let s = Summary::of(&x).unwrap();
            prop_assert!(s.min <= s.mean && s.mean <= s.max);
            prop_assert!(s.min <= s.median && s.median <= s.max);
            prop_assert!(s.min <= s.p95 && s.p95 <= s.max);
            prop_assert!(s.std_population >= 0.0);
            if let Some(sd) = s.std_sample {
                prop_assert!(sd >= s.std_population);
            }
            prop_assert!(s.rms >= s.std_population * (1.0 - 1e-12));
        }

        #[test]
        fn percentile_is_monotone_in_q(x in finite_vec(), q1 in 0.0_f64..=100.0, q2 in 0.0_f64..=100.0) {
            let (lo, hi) = if q1 <= q2 { (q1, q2) } else { (q2, q1) };
            prop_assert!(percentile(&x, lo).unwrap() <= percentile(&x, hi).unwrap());
        }

        #[test]
        fn summary_ignores_order(mut x in finite_vec()) {
            let a = Summary::of(&x).unwrap();
            x.reverse();
            let b = Summary::of(&x).unwrap();
            prop_assert_eq!(a.median, b.median);
            prop_assert_eq!(a.p95, b.p95);
            prop_assert!((a.mean - b.mean).abs() <= 1e-9 * (1.0 + a.mean.abs()));
        }

        #[test]
        fn shift_moves_mean_not_spread(x in finite_vec(), c in -1e3_f64..1e3) {
            let a = Summary::of(&x).unwrap();
            let y: Vec<f64> = x.iter().map(|v| v + c).collect();
            let b = Summary::of(&y).unwrap();
            prop_assert!((b.mean - a.mean - c).abs() <= 1e-8 * (1.0 + a.mean.abs() + c.abs()));
            prop_assert!((b.std_population - a.std_population).abs() <= 1e-6 * (1.0 + a.std_population));
        }
    }
}
