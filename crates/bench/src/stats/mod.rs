//! Statistics for evaluating registrations: summaries of error samples,
//! correlation (error versus distance), and the two-sample
//! Kolmogorov–Smirnov test used to compare registration methods.
//!
//! Everything here works on plain `&[f64]` samples, returns a typed
//! [`StatsError`] instead of NaN or a panic, and is defined to agree with
//! the NumPy / SciPy function named in its docs, so that numbers can be
//! checked against a reference implementation and against the paper.
//!
//! # What is here
//!
//! | need | item | reference implementation |
//! |---|---|---|
//! | mean, both std's, median, RMS, min, max, p95 | [`Summary::of`] | `np.mean`, `np.std`, `np.median`, `np.percentile` |
//! | any percentile | [`percentile`] | `np.percentile(x, q)` (`method="linear"`) |
//! | median | [`median`] | `np.median` |
//! | upper median, in place, by selection | [`upper_median_in_place`] | `np.partition(x, n // 2)[n // 2]` |
//! | linear association | [`pearson`] | `scipy.stats.pearsonr(a, b).statistic` |
//! | monotone association | [`spearman`], [`ranks`] | `scipy.stats.spearmanr`, `scipy.stats.rankdata` |
//! | do two error samples differ? | [`ks_2samp`] | `scipy.stats.ks_2samp` |
//! | Kolmogorov distribution, finite `n` | [`kstwo_sf`] | `scipy.stats.kstwo.sf` |
//! | one-sided Smirnov distribution | [`smirnov_sf`] | `scipy.special.smirnov` |
//!
//! # Which standard deviation is which
//!
//! [`Summary`] reports both, because tables rarely say which they used:
//!
//! - [`Summary::std_sample`] divides by `n − 1` (Bessel's correction):
//!   NumPy's `np.std(x, ddof=1)`, pandas' and MATLAB's default. It is an
//!   `Option`, `None` for a single value.
//! - [`Summary::std_population`] divides by `n`: NumPy's default
//!   `np.std(x)` (`ddof=0`).
//!
//! The NIST paper's Table I reports "mean, std over 32 sites"; for 32
//! values the two differ by a factor `sqrt(32/31) ≈ 1.016`, which is
//! visible in the third digit.
//!
//! # Comparing methods with the KS test
//!
//! ```
//! use framereg_bench::stats::{Alternative, KsMode, Summary, ks_2samp};
//!
//! // Translation errors (mm) of two registration methods at the same sites.
//! let short_hand = [8.1, 9.7, 4.2, 12.5, 7.7, 15.0, 6.3, 9.9];
//! let long_hand = [2.9, 3.1, 2.2, 4.0, 2.6, 3.3, 1.9, 2.8];
//! let s = Summary::of(&short_hand)?;
//! println!("{:.3} ± {:.3} mm (n − 1)", s.mean, s.std_sample.unwrap_or(0.0));
//! let ks = ks_2samp(&short_hand, &long_hand, Alternative::TwoSided, KsMode::Auto)?;
//! assert!(ks.pvalue < 0.05); // significantly different at α = 0.05
//! # Ok::<(), framereg_bench::stats::StatsError>(())
//! ```
//!
//! # Numerical care
//!
//! Means and variances use the corrected two-pass algorithm (Chan, Golub &
//! LeVeque 1983) with compensated sums on data pre-scaled by a power of two,
//! so they neither lose digits to a large offset nor overflow near
//! `f64::MAX`. KS statistics are computed in exact integer arithmetic. The
//! KS p-values reproduce SciPy's algorithms (Hodges 1958; Viehmann 2021;
//! Simard & L'Ecuyer 2011; Marsaglia, Tsang & Wang 2003; Pomeranz 1974;
//! Pelz & Good 1976; Birnbaum & Tingey 1951), each cited in its module.
//!
//! # Input rules
//!
//! Samples must be non-empty and finite: a NaN or an infinity is reported
//! as [`StatsError::NonFinite`] with the sample's name and the index, never
//! silently propagated.

mod binomial;
mod correlation;
mod dd;
mod descriptive;
mod durbin;
mod input;
mod kolmogorov;
mod ks;
mod ks_exact;
mod moments;
mod pelz_good;
mod pomeranz;
mod smirnov;

pub use correlation::{pearson, ranks, spearman};
pub use descriptive::{Summary, median, percentile};
/// The upper median by selection, shared with the pre-fit checks of
/// `framereg-core` (one copy, re-exported here beside [`median`]).
pub use framereg_core::select::upper_median_in_place;
pub use kolmogorov::kstwo_sf;
pub use ks::{Alternative, KS_MAX_AUTO_N, KsMode, KsResult, ks_2samp};
pub use smirnov::smirnov_sf;

/// Why a statistic could not be computed. Messages are lowercase and carry
/// the numbers involved. It serialises like
/// [`RegistrationError`](framereg_core::RegistrationError) (the variant in `"error"`),
/// but does not deserialise: its sample names are `&'static str`.
///
/// # Example
///
/// ```
/// use framereg_bench::stats::{StatsError, pearson};
///
/// let err = pearson(&[1.0, 2.0, 3.0], &[1.0, f64::NAN, 3.0]).unwrap_err();
/// assert!(matches!(err, StatsError::NonFinite { sample: "b", index: 1, .. }));
/// assert_eq!(err.to_string(), "non-finite value NaN in sample b at index 1");
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error, serde::Serialize)]
#[serde(tag = "error", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum StatsError {
    /// A sample has no values.
    #[error("sample {what} is empty")]
    Empty {
        /// Which sample (`"data"`, `"a"`, `"b"`).
        what: &'static str,
    },
    /// A sample is shorter than the statistic needs.
    #[error("{what} needs at least {required} values, got {got}")]
    TooFewSamples {
        /// The statistic (`"pearson"`, `"spearman"`, …).
        what: &'static str,
        /// The fewest values it accepts.
        required: usize,
        /// How many it was given.
        got: usize,
    },
    /// Paired samples have different lengths.
    #[error("paired samples differ in length: a has {a} values, b has {b}")]
    LengthMismatch {
        /// Length of the first sample.
        a: usize,
        /// Length of the second sample.
        b: usize,
    },
    /// A value is NaN or infinite.
    #[error("non-finite value {value} in sample {sample} at index {index}")]
    NonFinite {
        /// Which sample (`"data"`, `"a"`, `"b"`).
        sample: &'static str,
        /// Index of the first offending value.
        index: usize,
        /// The value itself (NaN, `inf` or `-inf`).
        value: f64,
    },
    /// A correlation was asked of a constant sample, for which it is
    /// undefined (its standard deviation is zero).
    #[error("sample {what} is constant (zero variance): correlation is undefined")]
    ZeroVariance {
        /// Which sample (`"a"` or `"b"`).
        what: &'static str,
    },
    /// A parameter is out of its domain or unrecognised.
    #[error("invalid parameter {name}: {reason}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// What is wrong, with the offending value.
        reason: String,
    },
}
