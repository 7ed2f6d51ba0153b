//! Double-double arithmetic and binary-exponent helpers (private).
//!
//! A [`Dd`] holds an unevaluated sum `hi + lo` with `|lo| <= ulp(hi) / 2`,
//! giving about 106 bits of significand. It is used where a sum or a product
//! of many terms must keep more precision than `f64` offers: the binomial
//! coefficients and powers of the one-sided Smirnov sum, and the factorial
//! table of the exact two-sample path counts.
//!
//! The error-free transformations are Knuth's two-sum and the FMA-based
//! two-product; the algorithms follow Dekker (1971), "A floating-point
//! technique for extending the available precision", *Numer. Math.* 18,
//! 224–242, and Hida, Li & Bailey (2001), "Algorithms for quad-double
//! precision floating point arithmetic", ARITH-15 (the `QD` library, of which
//! `xsf`'s `dd_real.h` — used by SciPy's `smirnov` — is a port).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// An unevaluated sum `hi + lo` of two `f64` (double-double).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Dd {
    pub(crate) hi: f64,
    pub(crate) lo: f64,
}

/// Knuth's two-sum: `a + b = s + e` exactly.
#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    (s, e)
}

/// Fast two-sum, valid when `|a| >= |b|`.
#[inline]
fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let e = b - (s - a);
    (s, e)
}

/// Two-product with a fused multiply-add: `a * b = p + e` exactly.
#[inline]
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    let e = a.mul_add(b, -p);
    (p, e)
}

impl Dd {
    /// The double-double with value `x`.
    #[inline]
    pub(crate) const fn from_f64(x: f64) -> Self {
        Dd { hi: x, lo: 0.0 }
    }

    /// The exact product `a * b` as a double-double.
    #[inline]
    pub(crate) fn mul_f64s(a: f64, b: f64) -> Self {
        let (hi, lo) = two_prod(a, b);
        Dd { hi, lo }
    }

    /// Rounded to the nearest `f64`.
    #[inline]
    pub(crate) fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    /// `true` when both parts are finite.
    #[inline]
    pub(crate) fn is_finite(self) -> bool {
        self.hi.is_finite() && self.lo.is_finite()
    }

    /// `self * 2^e`, exact unless the result leaves the normal range.
    #[inline]
    pub(crate) fn ldexp(self, e: i64) -> Self {
        Dd {
            hi: ldexp(self.hi, e),
            lo: ldexp(self.lo, e),
        }
    }

    /// Splits `self` into `(m, e)` with `self = m * 2^e` and `|m.hi|` in
    /// `[0.5, 1)`; zero and non-finite values come back as `(self, 0)`.
    #[inline]
    pub(crate) fn frexp(self) -> (Self, i64) {
        let (_, e) = frexp(self.hi);
        (self.ldexp(-e), e)
    }
}

impl Neg for Dd {
    type Output = Dd;
    #[inline]
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Add for Dd {
    type Output = Dd;
    /// The accurate ("IEEE") double-double addition of the QD library.
    #[inline]
    fn add(self, b: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, b.hi);
        let (t, f) = two_sum(self.lo, b.lo);
        let (s, e) = quick_two_sum(s, e + t);
        let (hi, lo) = quick_two_sum(s, e + f);
        Dd { hi, lo }
    }
}

impl Add<f64> for Dd {
    type Output = Dd;
    #[inline]
    fn add(self, b: f64) -> Dd {
        let (s, e) = two_sum(self.hi, b);
        let (hi, lo) = quick_two_sum(s, e + self.lo);
        Dd { hi, lo }
    }
}

impl Sub for Dd {
    type Output = Dd;
    #[inline]
    fn sub(self, b: Dd) -> Dd {
        self + (-b)
    }
}

impl Sub<f64> for Dd {
    type Output = Dd;
    #[inline]
    fn sub(self, b: f64) -> Dd {
        self + (-b)
    }
}

impl Mul for Dd {
    type Output = Dd;
    #[inline]
    fn mul(self, b: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, b.hi);
        let e = e + (self.hi * b.lo + self.lo * b.hi);
        let (hi, lo) = quick_two_sum(p, e);
        Dd { hi, lo }
    }
}

impl Mul<f64> for Dd {
    type Output = Dd;
    #[inline]
    fn mul(self, b: f64) -> Dd {
        let (p, e) = two_prod(self.hi, b);
        let e = e + self.lo * b;
        let (hi, lo) = quick_two_sum(p, e);
        Dd { hi, lo }
    }
}

impl Div for Dd {
    type Output = Dd;
    /// Long division with three partial quotients (QD's accurate division).
    #[inline]
    fn div(self, b: Dd) -> Dd {
        let q1 = self.hi / b.hi;
        let r = self - b * q1;
        let q2 = r.hi / b.hi;
        let r = r - b * q2;
        let q3 = r.hi / b.hi;
        let (hi, lo) = quick_two_sum(q1, q2);
        Dd { hi, lo } + q3
    }
}

impl Div<f64> for Dd {
    type Output = Dd;
    #[inline]
    fn div(self, b: f64) -> Dd {
        self / Dd::from_f64(b)
    }
}

/// `x * 2^e`, computed in steps so that no intermediate power of two over-
/// or underflows (like C's `ldexp`).
pub(crate) fn ldexp(mut x: f64, mut e: i64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    // 2^1000 and 2^-1000 are both normal; three steps reach any result.
    const BIG: f64 = f64::from_bits(((1023 + 1000) as u64) << 52);
    const SMALL: f64 = f64::from_bits(((1023 - 1000) as u64) << 52);
    while e > 1000 {
        x *= BIG;
        e -= 1000;
        if !x.is_finite() {
            return x;
        }
    }
    while e < -1000 {
        x *= SMALL;
        e += 1000;
        if x == 0.0 {
            return x;
        }
    }
    // Now |e| <= 1000: 2^e is a normal number.
    x * f64::from_bits(((1023 + e) as u64) << 52)
}

/// Splits `x` into `(m, e)` with `x = m * 2^e` and `|m|` in `[0.5, 1)`
/// (like C's `frexp`); zero and non-finite values come back as `(x, 0)`.
pub(crate) fn frexp(x: f64) -> (f64, i64) {
    if x == 0.0 || !x.is_finite() {
        return (x, 0);
    }
    let (x, bias) = if x.abs() < f64::MIN_POSITIVE {
        // Subnormal: bring it into the normal range first (exact).
        (x * f64::from_bits(((1023 + 64) as u64) << 52), -64)
    } else {
        (x, 0)
    };
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i64;
    let e = biased - 1022;
    let m = f64::from_bits((bits & !(0x7ff_u64 << 52)) | (1022_u64 << 52));
    (m, e + bias)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frexp_and_ldexp_round_trip() {
        for &x in &[1.0, 0.75, -3.5, 1e-310, 5e-324, 1.7e308, -2.2e-308, 123.456] {
            let (m, e) = frexp(x);
            assert!((0.5..1.0).contains(&m.abs()), "{x} -> {m}");
            assert_eq!(ldexp(m, e), x);
        }
        assert_eq!(frexp(0.0), (0.0, 0));
        assert_eq!(ldexp(1.0, 1023), f64::MAX / (2.0 - f64::EPSILON));
        assert_eq!(ldexp(1.0, -1074), 5e-324);
        assert_eq!(ldexp(1.0, -1075 - 1000), 0.0);
        assert_eq!(ldexp(1.0, 2000), f64::INFINITY);
        assert_eq!(ldexp(0.5, 2000 + 1), ldexp(1.0, 2000));
    }

    #[test]
    fn double_double_keeps_the_bits_f64_drops() {
        // 1/3 in double-double times 3 is 1 to about 1e-32.
        let third = Dd::from_f64(1.0) / 3.0;
        let back = third * 3.0 - 1.0;
        assert!(back.to_f64().abs() < 1e-31);
        // (1 + 2^-60) - 1 survives in double-double, not in f64.
        let tiny = ldexp(1.0, -60);
        let s = Dd::from_f64(1.0) + tiny;
        assert_eq!((s - 1.0).to_f64(), tiny);
        let p = Dd::mul_f64s(1.0 + f64::EPSILON, 1.0 - f64::EPSILON);
        assert_eq!(p.hi, 1.0);
        assert_eq!(p.lo, -f64::EPSILON * f64::EPSILON);
    }
}
