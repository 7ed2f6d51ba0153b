//! Mirrored frames and other fits the data contradicts, caught for the robust
//! methods as the least-squares methods catch them.
//!
//! A least-squares fit of a mirrored frame (one axis negated) wants a
//! reflection, and Kabsch says so ([`ReflectionReport`]). A robust method
//! does not see it: three pairs span a plane, so RANSAC finds a proper
//! rotation that fits some triple exactly, and calls the other pairs
//! outliers; GNC and IRLS down-weight all but a few. So the robust methods
//! check two things after their fit and warn ([`Warning::ContradictedFit`])
//! when either holds:
//!
//! - the fit rests on a handful of the pairs
//!   ([`rests_on_a_handful`]: fewer than half, and at most six or a tenth of
//!   them), which the others contradict;
//! - the least-squares fit of every pair wants a reflection, while the robust
//!   fit does not report one itself.

use framereg_core::diagnostics::rests_on_a_handful;
use framereg_core::{ReflectionReport, Warning};

/// The warning for a robust fit that kept `kept` of `usable` pairs, given the
/// reflection the least-squares fit of every pair wanted and the one the robust
/// fit reports itself; `None` when neither test holds.
///
/// ```
/// use framereg_core::{ReflectionReport, Warning};
/// use framereg_estimators::robust::contradiction::contradiction;
/// assert!(contradiction(950, 1000, None, None).is_none());
/// assert!(matches!(contradiction(4, 40, None, None), Some(Warning::ContradictedFit { .. })));
/// let mirror = ReflectionReport::from_singular_values([3.0, 2.0, 1.5], -1.0);
/// assert!(contradiction(950, 1000, mirror, None).is_some());
/// assert!(contradiction(950, 1000, mirror, mirror).is_none()); // already reported
/// ```
pub fn contradiction(
    kept: usize,
    usable: usize,
    all_pairs_reflection: Option<ReflectionReport>,
    own_reflection: Option<ReflectionReport>,
) -> Option<Warning> {
    let mirrored = all_pairs_reflection.is_some() && own_reflection.is_none();
    (rests_on_a_handful(kept, usable) || mirrored).then_some(Warning::ContradictedFit {
        kept,
        usable,
        all_pairs_reflection,
    })
}

/// The warning for a length the user gave (`parameter`, the data's unit) when
/// it is at least a tenth of the source points' RMS spread: such a bound can
/// hardly reject anything.
///
/// ```
/// use framereg_estimators::robust::contradiction::threshold_near_spread;
/// assert!(threshold_near_spread("threshold", 1.0, 1.76).is_some()); // 1 "mm" on metres
/// assert!(threshold_near_spread("threshold", 1.0, 500.0).is_none());
/// ```
pub fn threshold_near_spread(parameter: &str, value: f64, spread: f64) -> Option<Warning> {
    (spread > 0.0 && value >= NEAR_SPREAD * spread).then(|| Warning::ThresholdNearSpread {
        parameter: parameter.to_string(),
        value,
        spread,
    })
}

/// A given threshold of at least this fraction of the RMS spread is warned
/// about.
pub const NEAR_SPREAD: f64 = 0.1;
