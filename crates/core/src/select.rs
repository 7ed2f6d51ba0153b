//! Order selection on plain `f64` slices: the upper median that the pre-fit
//! checks use as a robust "typical" value (the rigid-consistency culprit
//! search, the far-point test, the coordinate-wise median point).
//!
//! This is selection, not statistics: it neither checks nor copies its input.
//! The statistics that compare methods (summaries, percentiles, the KS test)
//! live in `framereg-bench`, whose `stats` module re-exports this function.

/// The upper median of `values` — the element at index `len / 2` in sorted
/// order, the upper of the two middle ones for an even count — by selection in
/// O(n) (Hoare's quickselect, `slice::select_nth_unstable_by`), reordering
/// `values`; `None` when empty. Unlike NumPy's `np.median` it does not average
/// the middle two, so it is always one of the values (what a robust reference
/// point or a "typical distance" wants), and it neither copies nor checks: NaN
/// sorts by [`f64::total_cmp`]. One, two or three values (a pair's own
/// distances in the rigid-consistency check) skip the selection's setup.
///
/// # Example
///
/// ```
/// use framereg_core::select::upper_median_in_place;
///
/// assert_eq!(upper_median_in_place(&mut [3.0, 1.0, 2.0]), Some(2.0));
/// assert_eq!(upper_median_in_place(&mut [4.0, 1.0, 3.0, 2.0]), Some(3.0));
/// assert_eq!(upper_median_in_place(&mut []), None);
/// ```
pub fn upper_median_in_place(values: &mut [f64]) -> Option<f64> {
    match *values {
        [] => None,
        [only] => Some(only),
        [a, b] => Some(a.max(b)),
        [a, b, c] => Some(a.min(b).max(a.max(b).min(c))),
        _ => {
            let middle = values.len() / 2;
            Some(*values.select_nth_unstable_by(middle, f64::total_cmp).1)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The element at `len / 2` of a sorted copy: the definition.
    fn by_sorting(values: &[f64]) -> Option<f64> {
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        sorted.get(sorted.len() / 2).copied()
    }

    #[test]
    fn every_order_of_three_values() {
        let orders = [
            [1.0, 2.0, 3.0],
            [1.0, 3.0, 2.0],
            [2.0, 1.0, 3.0],
            [2.0, 3.0, 1.0],
            [3.0, 1.0, 2.0],
            [3.0, 2.0, 1.0],
        ];
        for order in orders {
            assert_eq!(
                upper_median_in_place(&mut order.clone()),
                Some(2.0),
                "{order:?}"
            );
        }
        assert_eq!(upper_median_in_place(&mut [5.0, 5.0, 1.0]), Some(5.0));
    }

    proptest! {
        #[test]
        fn agrees_with_sorting(values in proptest::collection::vec(-1e6f64..1e6, 0..40)) {
            let expected = by_sorting(&values);
            prop_assert_eq!(upper_median_in_place(&mut values.clone()), expected);
        }
    }
}
