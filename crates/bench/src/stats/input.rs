//! Validation of user samples (private): every public function of
//! [`stats`](super) checks its input here before computing anything.

use super::StatsError;

/// Rejects an empty sample and the first non-finite value (NaN or ±∞),
/// naming the sample (`what`) and the index.
pub(crate) fn check_sample(data: &[f64], what: &'static str) -> Result<(), StatsError> {
    if data.is_empty() {
        return Err(StatsError::Empty { what });
    }
    check_finite(data, what)
}

/// Rejects the first non-finite value (NaN or ±∞), naming the sample and
/// the index.
pub(crate) fn check_finite(data: &[f64], what: &'static str) -> Result<(), StatsError> {
    match data.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(StatsError::NonFinite {
            sample: what,
            index,
            value: data[index],
        }),
        None => Ok(()),
    }
}

/// Rejects the arguments of a one-sample distribution of the statistic `D_n`
/// (Kolmogorov's and Smirnov's): a sample size of 0, or a NaN statistic.
pub(crate) fn check_statistic(n: u64, d: f64) -> Result<(), StatsError> {
    if n == 0 {
        return Err(StatsError::InvalidParameter {
            name: "n",
            reason: "the sample size must be at least 1, got 0".to_string(),
        });
    }
    if d.is_nan() {
        return Err(StatsError::InvalidParameter {
            name: "d",
            reason: "must be a number, got NaN".to_string(),
        });
    }
    Ok(())
}

/// Rejects two samples of different lengths.
pub(crate) fn check_same_length(a: &[f64], b: &[f64]) -> Result<(), StatsError> {
    if a.len() == b.len() {
        Ok(())
    } else {
        Err(StatsError::LengthMismatch {
            a: a.len(),
            b: b.len(),
        })
    }
}

/// A sorted copy of finite `data` (IEEE order; `-0.0` and `0.0` are equal
/// and keep their input order).
pub(crate) fn sorted_copy(data: &[f64]) -> Vec<f64> {
    let mut v = data.to_vec();
    v.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_the_sample_and_the_index() {
        assert_eq!(check_sample(&[], "a"), Err(StatsError::Empty { what: "a" }));
        let err = check_sample(&[1.0, 2.0, f64::INFINITY, f64::NAN], "b").unwrap_err();
        assert_eq!(
            err,
            StatsError::NonFinite {
                sample: "b",
                index: 2,
                value: f64::INFINITY
            }
        );
        assert!(check_sample(&[0.0, -1.0], "c").is_ok());
        assert_eq!(
            check_same_length(&[1.0], &[1.0, 2.0]),
            Err(StatsError::LengthMismatch { a: 1, b: 2 })
        );
    }

    #[test]
    fn sorts_in_ieee_order() {
        assert_eq!(sorted_copy(&[3.0, -1.0, 2.0]), vec![-1.0, 2.0, 3.0]);
    }
}
