//! Numerically careful first and second moments (private).
//!
//! **Algorithm: the corrected two-pass method** of Chan, Golub & LeVeque
//! (1983), "Algorithms for computing the sample variance: analysis and
//! recommendations", *The American Statistician* 37(3), 242–247, eq. 1.7:
//!
//! ```text
//! pass 1:  m  = Σ xᵢ / n
//! pass 2:  dᵢ = xᵢ − m,   S = Σ dᵢ² − (Σ dᵢ)² / n,   mean = m + Σ dᵢ / n
//! ```
//!
//! The second term of `S` removes, to first order, the rounding error of the
//! first-pass mean; every sum is compensated (Neumaier 1974, "Rundungsfehler-
//! analyse einiger Verfahren zur Summation endlicher Summen", *ZAMM* 54,
//! 39–51). This is more accurate than Welford's one-pass update and than
//! NumPy's plain two-pass `var` (which sums pairwise and has no correction).
//!
//! Before summing, the data are multiplied by a power of two `2^-e` that
//! brings the largest magnitude into `[0.5, 1)`. That scaling is exact, so
//! results are unchanged for ordinary data, but squares and sums can then
//! neither overflow (data near `f64::MAX`) nor underflow (data near
//! `f64::MIN_POSITIVE`).

use super::dd::{frexp, ldexp};

/// Neumaier's improved Kahan summation: the running sum and a compensation
/// term holding the low-order bits lost so far.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct CompensatedSum {
    sum: f64,
    compensation: f64,
}

impl CompensatedSum {
    /// Adds `x` to the sum.
    #[inline]
    pub(crate) fn add(&mut self, x: f64) {
        let t = self.sum + x;
        if self.sum.abs() >= x.abs() {
            self.compensation += (self.sum - t) + x;
        } else {
            self.compensation += (x - t) + self.sum;
        }
        self.sum = t;
    }

    /// The compensated total.
    #[inline]
    pub(crate) fn value(self) -> f64 {
        self.sum + self.compensation
    }
}

/// The exponent `e` with `max |xᵢ| · 2^-e` in `[0.5, 1)`; `0` for all-zero
/// data.
pub(crate) fn scale_exponent(data: &[f64]) -> i64 {
    let max_abs = data.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    frexp(max_abs).1
}

/// First and second moments of a finite, non-empty sample, held in the
/// scaled domain (see the module docs).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Moments {
    n: usize,
    exponent: i64,
    scaled_mean: f64,
    /// Σ (xᵢ − mean)², scaled by `2^(-2e)`.
    scaled_centred_ss: f64,
    /// Σ xᵢ², scaled by `2^(-2e)`.
    scaled_raw_ss: f64,
}

impl Moments {
    /// Computes the moments of `data` (finite, non-empty: checked by the
    /// caller).
    pub(crate) fn of(data: &[f64]) -> Self {
        let n = data.len();
        let exponent = scale_exponent(data);
        let nf = n as f64;
        let mut first = CompensatedSum::default();
        for &x in data {
            first.add(ldexp(x, -exponent));
        }
        let m = first.value() / nf;
        let mut dev = CompensatedSum::default();
        let mut dev_sq = CompensatedSum::default();
        let mut raw_sq = CompensatedSum::default();
        for &x in data {
            let xs = ldexp(x, -exponent);
            let d = xs - m;
            dev.add(d);
            dev_sq.add(d * d);
            raw_sq.add(xs * xs);
        }
        let sd = dev.value();
        // Chan, Golub & LeVeque (1983), eq. 1.7.
        let centred = (dev_sq.value() - sd * sd / nf).max(0.0);
        Moments {
            n,
            exponent,
            scaled_mean: m + sd / nf,
            scaled_centred_ss: centred,
            scaled_raw_ss: raw_sq.value(),
        }
    }

    /// The arithmetic mean.
    pub(crate) fn mean(&self) -> f64 {
        ldexp(self.scaled_mean, self.exponent)
    }

    /// `sqrt(Σ (xᵢ − mean)² / (n − ddof))`, or `None` when `n <= ddof`.
    pub(crate) fn std(&self, ddof: usize) -> Option<f64> {
        if self.n <= ddof {
            return None;
        }
        let var = self.scaled_centred_ss / (self.n - ddof) as f64;
        Some(ldexp(var.sqrt(), self.exponent))
    }

    /// The root mean square `sqrt(Σ xᵢ² / n)`.
    pub(crate) fn rms(&self) -> f64 {
        ldexp((self.scaled_raw_ss / self.n as f64).sqrt(), self.exponent)
    }
}

/// Deviations `dᵢ = xᵢ·2^-e − m` of a finite, non-empty sample from its
/// first-pass mean `m`, in the scaled domain (see [`scale_exponent`]).
/// Scale-free statistics such as correlation use them with the Chan–Golub–
/// LeVeque correction: `Σ dᵢ²  − (Σ dᵢ)²/n`, `Σ dᵢ eᵢ − (Σ dᵢ)(Σ eᵢ)/n`.
pub(crate) fn first_pass_deviations(data: &[f64]) -> Vec<f64> {
    let exponent = scale_exponent(data);
    let mut first = CompensatedSum::default();
    for &x in data {
        first.add(ldexp(x, -exponent));
    }
    let m = first.value() / data.len() as f64;
    data.iter().map(|&x| ldexp(x, -exponent) - m).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compensated_sum_recovers_lost_bits() {
        let mut s = CompensatedSum::default();
        for x in [1.0, 1e100, 1.0, -1e100] {
            s.add(x);
        }
        assert_eq!(s.value(), 2.0);
    }

    #[test]
    fn closed_forms() {
        let m = Moments::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(m.mean(), 5.0);
        assert_eq!(m.std(0), Some(2.0));
        assert_eq!(m.std(8), None);
        assert!((m.std(1).unwrap() - (32.0_f64 / 7.0).sqrt()).abs() < 1e-15);
        assert!((m.rms() - (232.0_f64 / 8.0).sqrt()).abs() < 1e-14);
    }

    #[test]
    fn no_overflow_or_underflow_at_the_extremes() {
        let big = Moments::of(&[1e308, -1e308, 1e308, -1e308]);
        assert_eq!(big.mean(), 0.0);
        assert_eq!(big.std(0), Some(1e308));
        assert_eq!(big.rms(), 1e308);
        // Subnormal data: 3, 5 (and mean 4, spread 1) times 2^-1070.
        let tiny = Moments::of(&[ldexp(3.0, -1070), ldexp(5.0, -1070)]);
        assert_eq!(tiny.mean(), ldexp(4.0, -1070));
        assert_eq!(tiny.std(0), Some(ldexp(1.0, -1070)));
    }

    #[test]
    fn large_offset_small_spread() {
        // Textbook catastrophic case for the one-pass formula.
        let data: Vec<f64> = (0..1000).map(|i| 1e9 + (i % 2) as f64).collect();
        let m = Moments::of(&data);
        assert_eq!(m.mean(), 1e9 + 0.5);
        assert_eq!(m.std(0), Some(0.5));
    }
}
