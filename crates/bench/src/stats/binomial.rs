//! Binomial coefficients `C(a, k)` as `f64`, accurate to about one rounding
//! (private; used by the exact two-sample path counts).
//!
//! Coefficients overflow `f64` long before their arguments overflow an
//! integer, so they are computed from factorials or products kept in
//! double-double significand + binary exponent form and only rounded to
//! `f64` at the end (`+∞` when the value exceeds `f64::MAX`, exactly as the
//! overflow of SciPy's `special.binom` that the callers test for).

use super::dd::Dd;

/// Above this many entries the factorial table is not built; products are
/// used instead (then every lower argument `k` is small, see below).
const MAX_TABLE: u64 = 200_000;

/// `C(a, k)` for `0 ≤ a ≤ a_max`, by a factorial table or direct products.
pub(crate) struct Binomials {
    /// `a! = significand · 2^exponent`, for `a ≤ a_max`, when tabulated.
    factorials: Option<Vec<(Dd, i64)>>,
}

impl Binomials {
    /// Prepares coefficients with upper argument at most `a_max`.
    pub(crate) fn up_to(a_max: u64) -> Self {
        if a_max > MAX_TABLE {
            return Binomials { factorials: None };
        }
        let mut table = Vec::with_capacity(a_max as usize + 1);
        let mut f = (Dd::from_f64(1.0), 0_i64);
        table.push(f);
        for a in 1..=a_max {
            let (m, e) = (f.0 * a as f64).frexp();
            f = (m, f.1 + e);
            table.push(f);
        }
        Binomials {
            factorials: Some(table),
        }
    }

    /// `C(a, k)`; 0 when `k < 0`, `k > a` or `a < 0`.
    pub(crate) fn get(&self, a: i64, k: i64) -> f64 {
        if a < 0 || k < 0 || k > a {
            return 0.0;
        }
        let k = k.min(a - k);
        if k == 0 {
            return 1.0;
        }
        let (m, e) = match &self.factorials {
            Some(t) if (a as usize) < t.len() => {
                let (fa, fk, fr) = (t[a as usize], t[k as usize], t[(a - k) as usize]);
                (fa.0 / (fk.0 * fr.0), fa.1 - fk.1 - fr.1)
            }
            _ => product(a, k),
        };
        let scaled = m.ldexp(e);
        if scaled.hi.is_finite() {
            scaled.to_f64()
        } else {
            scaled.hi
        }
    }
}

/// `C(a, k) = Π_{i=1..k} (a − k + i) / i` as significand and exponent.
fn product(a: i64, k: i64) -> (Dd, i64) {
    let mut acc = (Dd::from_f64(1.0), 0_i64);
    for i in 1..=k {
        let (m, e) = (acc.0 * ((a - k + i) as f64) / (i as f64)).frexp();
        acc = (m, acc.1 + e);
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_values_are_exact() {
        let b = Binomials::up_to(60);
        assert_eq!(b.get(5, 2), 10.0);
        assert_eq!(b.get(10, 0), 1.0);
        assert_eq!(b.get(10, 10), 1.0);
        assert_eq!(b.get(52, 26), 495_918_532_948_104.0);
        assert_eq!(b.get(60, 30), 118_264_581_564_861_424.0);
        assert_eq!(b.get(3, 4), 0.0);
        assert_eq!(b.get(3, -1), 0.0);
    }

    #[test]
    fn table_and_products_agree() {
        let t = Binomials::up_to(3000);
        let p = Binomials { factorials: None };
        for &(a, k) in &[(3000, 17), (1200, 200), (1029, 514), (200, 100)] {
            let (x, y) = (t.get(a, k), p.get(a, k));
            assert!((x - y).abs() <= 2.0 * f64::EPSILON * x, "{a} {k}: {x} {y}");
        }
        // Overflow is +∞, as for SciPy's special.binom.
        assert_eq!(t.get(2000, 1000), f64::INFINITY);
        assert!(t.get(1020, 510).is_finite());
    }
}
