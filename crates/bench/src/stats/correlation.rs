//! Correlation of two paired samples: [`pearson`], [`spearman`] and the
//! [`ranks`] they rest on.
//!
//! Use them for trends such as "does the registration error grow with the
//! distance from the world origin?": Pearson's `r` measures a *linear*
//! relation, Spearman's `ρ` any *monotone* one and is robust to outliers.

use std::cmp::Ordering;

use super::StatsError;
use super::input::{check_finite, check_same_length};
use super::moments::{CompensatedSum, first_pass_deviations};

/// Pearson's product-moment correlation coefficient `r` of paired samples.
///
/// `r = Σ (aᵢ − ā)(bᵢ − b̄) / sqrt(Σ (aᵢ − ā)² · Σ (bᵢ − b̄)²)` (Pearson 1895,
/// "Notes on regression and inheritance in the case of two parents",
/// *Proc. R. Soc. Lond.* 58, 240–242), computed from deviations about a
/// corrected two-pass mean with compensated sums, then clipped to
/// `[-1, 1]` — the same value as `scipy.stats.pearsonr(a, b).statistic`.
///
/// # Errors
///
/// [`StatsError::LengthMismatch`], [`StatsError::Empty`],
/// [`StatsError::TooFewSamples`] (fewer than 2 pairs),
/// [`StatsError::NonFinite`], and [`StatsError::ZeroVariance`] when either
/// sample is constant (the coefficient is then undefined; SciPy returns NaN
/// with a warning).
///
/// # Example
///
/// ```
/// use framereg_bench::stats::pearson;
///
/// let distance = [100.0, 200.0, 300.0, 400.0];
/// let error = [1.0, 2.1, 2.9, 4.2];
/// let r = pearson(&distance, &error)?;
/// assert!(r > 0.99);
/// assert_eq!(pearson(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0])?, -1.0);
/// # Ok::<(), framereg_bench::stats::StatsError>(())
/// ```
pub fn pearson(a: &[f64], b: &[f64]) -> Result<f64, StatsError> {
    check_pairs(a, b, "pearson")?;
    pearson_unchecked(a, b)
}

/// Spearman's rank correlation coefficient `ρ` of paired samples: Pearson's
/// `r` of the [`ranks`], with tied values given their average rank
/// (Spearman 1904, "The proof and measurement of association between two
/// things", *Am. J. Psychol.* 15(1), 72–101). Equals
/// `scipy.stats.spearmanr(a, b).statistic`.
///
/// # Errors
///
/// As [`pearson`]: [`StatsError::LengthMismatch`], [`StatsError::Empty`],
/// [`StatsError::TooFewSamples`], [`StatsError::NonFinite`], and
/// [`StatsError::ZeroVariance`] when either sample is constant.
///
/// # Example
///
/// ```
/// use framereg_bench::stats::spearman;
///
/// // Any increasing relation has ρ = 1, however non-linear.
/// let x = [1.0, 2.0, 3.0, 4.0, 5.0];
/// let y: Vec<f64> = x.iter().map(|v: &f64| v.exp()).collect();
/// assert_eq!(spearman(&x, &y)?, 1.0);
/// // Ties get average ranks.
/// let rho = spearman(&[1.0, 2.0, 2.0, 3.0], &[1.0, 3.0, 2.0, 4.0])?;
/// assert!((rho - 0.948_683_298_050_513_9).abs() < 1e-15);
/// # Ok::<(), framereg_bench::stats::StatsError>(())
/// ```
pub fn spearman(a: &[f64], b: &[f64]) -> Result<f64, StatsError> {
    check_pairs(a, b, "spearman")?;
    pearson_unchecked(&ranks(a), &ranks(b))
}

/// Ranks `1 ..= n` of the values, ties sharing their average rank — SciPy's
/// `scipy.stats.rankdata(data, method="average")`.
///
/// Values are ordered by IEEE comparison (so `-0.0` and `0.0` tie). This
/// helper never fails: NaNs, which SciPy would propagate, are ranked after
/// every number and tie with each other; [`spearman`] rejects them before
/// ranking.
///
/// # Example
///
/// ```
/// use framereg_bench::stats::ranks;
///
/// assert_eq!(ranks(&[10.0, 30.0, 20.0, 20.0]), vec![1.0, 4.0, 2.5, 2.5]);
/// assert!(ranks(&[]).is_empty());
/// ```
pub fn ranks(data: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..data.len()).collect();
    order.sort_by(|&i, &j| rank_order(data[i], data[j]));
    let mut out = vec![0.0; data.len()];
    let mut start = 0;
    while start < order.len() {
        let mut end = start + 1;
        while end < order.len() && rank_order(data[order[start]], data[order[end]]).is_eq() {
            end += 1;
        }
        // Positions start..end hold ranks start+1 ..= end; their mean:
        let average = (start + end + 1) as f64 / 2.0;
        for &k in &order[start..end] {
            out[k] = average;
        }
        start = end;
    }
    out
}

/// IEEE order on numbers; NaNs after everything and equal to each other.
fn rank_order(x: f64, y: f64) -> Ordering {
    match (x.is_nan(), y.is_nan()) {
        (true, true) => Ordering::Equal,
        (true, false) => Ordering::Greater,
        (false, true) => Ordering::Less,
        (false, false) => x.partial_cmp(&y).unwrap_or(Ordering::Equal),
    }
}

/// Validation shared by both coefficients.
fn check_pairs(a: &[f64], b: &[f64], what: &'static str) -> Result<(), StatsError> {
    check_same_length(a, b)?;
    match a.len() {
        0 => return Err(StatsError::Empty { what: "a" }),
        1 => {
            return Err(StatsError::TooFewSamples {
                what,
                required: 2,
                got: 1,
            });
        }
        _ => {}
    }
    check_finite(a, "a")?;
    check_finite(b, "b")?;
    if a.iter().all(|&x| x == a[0]) {
        return Err(StatsError::ZeroVariance { what: "a" });
    }
    if b.iter().all(|&x| x == b[0]) {
        return Err(StatsError::ZeroVariance { what: "b" });
    }
    Ok(())
}

/// Pearson's `r` of validated, non-constant samples.
///
/// Each sample is scaled by an exact power of two first (`r` is scale-free,
/// so nothing over- or underflows), and the co-moments get the corrected
/// two-pass treatment of Chan, Golub & LeVeque (1983): with deviations
/// `dᵢ`, `eᵢ` from the first-pass means, `S_de = Σ dᵢeᵢ − (Σ dᵢ)(Σ eᵢ)/n`,
/// which removes the first-order effect of the means' rounding.
fn pearson_unchecked(a: &[f64], b: &[f64]) -> Result<f64, StatsError> {
    let da = first_pass_deviations(a);
    let db = first_pass_deviations(b);
    let mut sums = [CompensatedSum::default(); 5];
    for (&x, &y) in da.iter().zip(&db) {
        sums[0].add(x);
        sums[1].add(y);
        sums[2].add(x * x);
        sums[3].add(y * y);
        sums[4].add(x * y);
    }
    let n = a.len() as f64;
    let [sa, sb, saa, sbb, sab] = sums.map(CompensatedSum::value);
    let saa = (saa - sa * sa / n).max(0.0);
    let sbb = (sbb - sb * sb / n).max(0.0);
    let sab = sab - sa * sb / n;
    // sqrt(saa·sbb) is exact when saa = sbb (identical rankings give 1);
    // the product of square roots avoids underflow for tiny deviations.
    let product = saa * sbb;
    let norm = if product.is_normal() {
        product.sqrt()
    } else {
        saa.sqrt() * sbb.sqrt()
    };
    if saa == 0.0 {
        // Not reachable for non-constant finite data; kept as a typed guard.
        return Err(StatsError::ZeroVariance { what: "a" });
    }
    if sbb == 0.0 {
        return Err(StatsError::ZeroVariance { what: "b" });
    }
    Ok((sab / norm).clamp(-1.0, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn closed_forms() {
        assert_eq!(pearson(&[1.0, 2.0], &[5.0, 7.0]).unwrap(), 1.0);
        assert_eq!(pearson(&[1.0, 2.0, 3.0], &[1.0, 0.0, 1.0]).unwrap(), 0.0);
        // x = 0..4, y = x²: scipy.stats.pearsonr gives 0.9589266029707684.
        let x = [0.0, 1.0, 2.0, 3.0, 4.0];
        let y = [0.0, 1.0, 4.0, 9.0, 16.0];
        let r = pearson(&x, &y).unwrap();
        assert!((r - 0.958_926_602_970_768_4).abs() < 1e-15, "{r}");
        assert_eq!(spearman(&x, &y).unwrap(), 1.0);
        assert_eq!(spearman(&x, &[4.0, 3.0, 2.0, 1.0, 0.0]).unwrap(), -1.0);
    }

    #[test]
    fn ranks_with_ties_match_rankdata_average() {
        assert_eq!(ranks(&[3.0]), vec![1.0]);
        assert_eq!(ranks(&[2.0, 2.0, 2.0]), vec![2.0, 2.0, 2.0]);
        assert_eq!(
            ranks(&[0.0, 2.0, 3.0, 2.0, -0.0, 1.0]),
            vec![1.5, 4.5, 6.0, 4.5, 1.5, 3.0]
        );
        assert_eq!(ranks(&[f64::NAN, 1.0, f64::NAN]), vec![2.5, 1.0, 2.5]);
    }

    #[test]
    fn typed_errors() {
        assert_eq!(
            pearson(&[1.0], &[1.0, 2.0]),
            Err(StatsError::LengthMismatch { a: 1, b: 2 })
        );
        assert_eq!(pearson(&[], &[]), Err(StatsError::Empty { what: "a" }));
        assert_eq!(
            spearman(&[1.0], &[2.0]),
            Err(StatsError::TooFewSamples {
                what: "spearman",
                required: 2,
                got: 1
            })
        );
        assert!(matches!(
            pearson(&[1.0, 2.0, 3.0], &[1.0, f64::NEG_INFINITY, 0.0]),
            Err(StatsError::NonFinite {
                sample: "b",
                index: 1,
                ..
            })
        ));
        assert_eq!(
            pearson(&[0.1, 0.1, 0.1], &[1.0, 2.0, 3.0]),
            Err(StatsError::ZeroVariance { what: "a" })
        );
        assert_eq!(
            spearman(&[1.0, 2.0, 3.0], &[7.0, 7.0, 7.0]),
            Err(StatsError::ZeroVariance { what: "b" })
        );
    }

    #[test]
    fn extreme_magnitudes() {
        let a = [1e300, 2e300, 3e300];
        let b = [1e-300, 2e-300, 4e-300];
        let r = pearson(&a, &b).unwrap();
        assert!((r - 0.981_980_506_061_965_5).abs() < 1e-15, "{r}");
    }

    fn pairs() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
        (2_usize..40).prop_flat_map(|n| {
            (
                prop::collection::vec(-1e3_f64..1e3, n),
                prop::collection::vec(-1e3_f64..1e3, n),
            )
        })
    }

    proptest! {
        #[test]
        fn coefficients_are_bounded_and_symmetric((a, b) in pairs()) {
            if let Ok(r) = pearson(&a, &b) {
                prop_assert!((-1.0..=1.0).contains(&r));
                prop_assert!((pearson(&b, &a).unwrap() - r).abs() < 1e-12);
                // Invariant to a positive affine map of either sample.
                let a2: Vec<f64> = a.iter().map(|v| 3.0 * v - 7.0).collect();
                prop_assert!((pearson(&a2, &b).unwrap() - r).abs() < 1e-9);
            }
            if let Ok(rho) = spearman(&a, &b) {
                prop_assert!((-1.0..=1.0).contains(&rho));
                // Invariant to a strictly increasing map.
                let a3: Vec<f64> = a.iter().map(|v| v.powi(3) + v).collect();
                prop_assert!((spearman(&a3, &b).unwrap() - rho).abs() < 1e-12);
            }
        }

        #[test]
        fn ranks_sum_to_the_triangular_number(a in prop::collection::vec(-5_i32..5, 0..50)) {
            let x: Vec<f64> = a.iter().map(|&v| f64::from(v)).collect();
            let r = ranks(&x);
            let n = x.len() as f64;
            prop_assert_eq!(r.iter().sum::<f64>(), n * (n + 1.0) / 2.0);
            for i in 0..x.len() {
                for j in 0..x.len() {
                    prop_assert_eq!(x[i] < x[j], r[i] < r[j]);
                }
            }
        }
    }
}
