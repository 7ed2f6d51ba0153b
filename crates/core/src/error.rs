//! [`RegistrationError`]: the one error type every estimator returns.
//!
//! Policy: anything that depends on the caller's data is an `Err` with the numbers
//! that explain it (which pair, which frame, how degenerate). Nothing returns a
//! silent identity transform, and nothing panics on user data.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::registration::Registration;

/// The far points of the second frame in a [`RegistrationError::FarPoints`]
/// whose first frame has some too.
///
/// ```
/// use framereg_core::{AlsoFar, Frame, RegistrationError};
/// let error = RegistrationError::FarPoints {
///     frame: Frame::Source,
///     pair: 2,
///     count: 1,
///     ratio: 3e5,
///     also: Some(AlsoFar { frame: Frame::Target, pair: 7, count: 1, ratio: 2e6 }),
/// };
/// assert!(error.to_string().contains("so does the target point of pair 7"));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AlsoFar {
    /// The frame (the target).
    pub frame: Frame,
    /// The 0-based index of its farthest pair.
    pub pair: usize,
    /// How many pairs are far in that frame.
    pub count: usize,
    /// That pair's distance from the median point over the median distance.
    pub ratio: f64,
}

/// The clause of the [`RegistrationError::FarPoints`] message that names the
/// second frame's far points.
fn also_far_text(also: &Option<AlsoFar>) -> String {
    also.map_or_else(String::new, |also| {
        format!(
            "; so does the {} point of pair {} ({:.3e} median distances, in its frame only; {} \
             such far {} there)",
            also.frame,
            also.pair,
            also.ratio,
            also.count,
            if also.count == 1 { "pair" } else { "pairs" }
        )
    })
}

/// Which of the two frames of a [`PointPair`](crate::PointPair) a finding is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Frame {
    /// The source frame (the paper's robot frame R).
    Source,
    /// The target frame (the paper's world frame N).
    Target,
}

impl fmt::Display for Frame {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Frame::Source => "source",
            Frame::Target => "target",
        })
    }
}

/// Which value of a pair was bad.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Field {
    /// A coordinate of the source point.
    Source,
    /// A coordinate of the target point.
    Target,
    /// The pair's weight.
    Weight,
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Field::Source => "source point",
            Field::Target => "target point",
            Field::Weight => "weight",
        })
    }
}

/// How a point set fails to pin down a rotation.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Degeneracy {
    /// All points (with non-zero weight) sit at one place.
    Coincident,
    /// All points lie on one line: the rotation about that line is undetermined.
    Collinear,
}

impl fmt::Display for Degeneracy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Degeneracy::Coincident => "coincident",
            Degeneracy::Collinear => "collinear",
        })
    }
}

/// Everything that can go wrong when estimating a registration.
///
/// Serialised with the variant's name in `"error"` (kebab-case) beside its
/// fields, so that a service or a batch log can carry the error whole:
///
/// ```
/// use framereg_core::RegistrationError;
/// let error = RegistrationError::TooFewPairs { required: 3, got: 2 };
/// let json = serde_json::to_string(&error).unwrap();
/// assert_eq!(json, r#"{"error":"too-few-pairs","required":3,"got":2}"#);
/// let back: RegistrationError = serde_json::from_str(&json).unwrap();
/// assert_eq!(back.to_string(), error.to_string());
/// ```
#[derive(Debug, Clone, thiserror::Error, Serialize, Deserialize)]
#[serde(tag = "error", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum RegistrationError {
    /// Fewer pairs than the method needs.
    #[error("need at least {required} point pairs, got {got}")]
    TooFewPairs {
        /// The method's minimum.
        required: usize,
        /// How many were given (counting only pairs with non-zero weight when weighted).
        got: usize,
    },

    /// More pairs than a method accepts: its work or memory grows faster than
    /// the pairs (the cone programs of `l1` and `minimax`), and the limit keeps
    /// it to seconds and a few hundred megabytes.
    #[error("{method} accepts at most {limit} point pairs, got {got}; {alternative}")]
    TooManyPairs {
        /// The method's registry name.
        method: String,
        /// The most it accepts.
        limit: usize,
        /// How many were given.
        got: usize,
        /// What to use instead.
        alternative: String,
    },

    /// Source and target point lists of different lengths.
    #[error("{source_len} source points but {target_len} target points")]
    LengthMismatch {
        /// Number of source points.
        source_len: usize,
        /// Number of target points.
        target_len: usize,
    },

    /// A weight list whose length is not the number of pairs.
    #[error("{weights} weights given for {pairs} point pairs")]
    WeightLengthMismatch {
        /// Number of weights.
        weights: usize,
        /// Number of pairs.
        pairs: usize,
    },

    /// NaN or infinity in a pair.
    #[error("non-finite {field} at pair {index}")]
    NonFinite {
        /// 0-based index of the pair.
        index: usize,
        /// Which value was not finite.
        field: Field,
    },

    /// A negative weight.
    #[error("negative weight {weight} at pair {index}; weights must be >= 0")]
    NegativeWeight {
        /// 0-based index of the pair.
        index: usize,
        /// The weight given.
        weight: f64,
    },

    /// Every weight is zero, so no pair counts.
    #[error("all {pairs} weights are zero; at least three pairs need a positive weight")]
    AllWeightsZero {
        /// Number of pairs.
        pairs: usize,
    },

    /// The points cannot determine a rotation.
    #[error(
        "{frame} points{} are {kind}: spread ratio {ratio:.3e} (singular values of the \
         centred points, smallest useful over largest); spread the points out in a triangle",
        triple_suffix(.triple)
    )]
    Degenerate {
        /// The frame whose points are degenerate.
        frame: Frame,
        /// Coincident or collinear.
        kind: Degeneracy,
        /// The unit-free figure that decided it: σ₂/σ₁ for collinear, the RMS spread
        /// over the distance from the origin for coincident.
        ratio: f64,
        /// The 0-based indices of the three pairs tested when a method fits a
        /// triple of the input (`ThreePoint` in framereg-estimators), whose other
        /// points may be well spread; `None` when the whole point set was tested.
        triple: Option<[usize; 3]>,
    },

    /// A few points lie so far from the others, in one frame only, that the
    /// whole set looks collinear, while the others span a triangle
    /// ([`far_points`](crate::far_points)): a least-squares fit would be decided
    /// by them and cannot determine the rotation. A blunder, most likely (a
    /// mistyped coordinate, a wrong unit on one line); robust methods go on with
    /// a warning instead.
    #[error(
        "the {frame} point of pair {pair} lies {ratio:.3e} median distances from the middle of \
         the set, in this frame only ({count} such far {}){}: a least-squares fit is decided by \
         {them} and cannot determine the rotation; check {them}, switch {them} off with weight \
         0, or use a robust method (ransac)",
        if *.count == 1 { "pair" } else { "pairs" },
        also_far_text(.also),
        them = if *.count == 1 && .also.is_none() { "it" } else { "them" }
    )]
    FarPoints {
        /// The frame whose points are far (the source, when both frames are).
        frame: Frame,
        /// The 0-based index of the farthest pair.
        pair: usize,
        /// How many pairs are far in that frame.
        count: usize,
        /// The farthest pair's distance from the median point over the median
        /// distance (above [`FAR_FACTOR`](crate::far_points::FAR_FACTOR)).
        ratio: f64,
        /// The far points of the target frame, when the target set too looks
        /// degenerate because of far points of its own (a blunder in each
        /// frame, on different pairs). Far points are looked for only in a set
        /// that looks degenerate: a far target point that leaves the target set
        /// well spread is not named here (the rigid-consistency check names its
        /// pair once the fit runs).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        also: Option<AlsoFar>,
    },

    /// The points are spread, but so little or so much that the squares of their
    /// spread are not representable (below about 1e-154 or above 1e154 in the
    /// caller's unit), so that no geometry can be computed: rescale them.
    #[error(
        "{frame} points spread over {extent:e}, outside the range framereg computes in (about \
         1e-150 to 1e150: their squares underflow or overflow); express them in another unit"
    )]
    OutOfRange {
        /// The frame.
        frame: Frame,
        /// The largest coordinate difference from the first pair that counts.
        extent: f64,
    },

    /// A consensus method found no model with enough support.
    #[error("no consensus: the best hypothesis had {best_inliers} inliers, {required} required")]
    NoConsensus {
        /// Inliers of the best hypothesis.
        best_inliers: usize,
        /// Inliers required.
        required: usize,
    },

    /// A consensus method drew hypotheses but could score none of them: every
    /// minimal sample was thrown away before scoring, as too flat a triangle (a
    /// unit-free shape test), as distances that disagree between the frames by
    /// more than the inlier threshold, or because the minimal solver failed.
    #[error(
        "no hypothesis could be scored: of {hypotheses} minimal samples, {degenerate} were too \
         flat a triangle (smallest height under {shape_tolerance:e} of the longest side), \
         {inconsistent} had side lengths disagreeing between the frames by more than the \
         threshold {threshold:e}, and the solver failed on {solver_failed}; the points may be \
         nearly collinear, or the threshold too small for the noise"
    )]
    NoScoredHypothesis {
        /// Minimal samples drawn.
        hypotheses: u64,
        /// Samples rejected as a flat triangle in either frame.
        degenerate: u64,
        /// Samples rejected by the rigid-invariant (side-length) check.
        inconsistent: u64,
        /// Samples the minimal solver could not solve.
        solver_failed: u64,
        /// The shape tolerance of the degeneracy test (unit-free).
        shape_tolerance: f64,
        /// The inlier threshold of the side-length check (the data's unit).
        threshold: f64,
    },

    /// An iterative method stopped before converging; the best estimate is kept.
    #[error("no convergence after {iterations} iterations")]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// The best estimate so far (boxed to keep `Result` small).
        best: Box<Registration>,
    },

    /// The positive weights span more than the method's solver resolves: the
    /// lightest pairs would have no effect on its numerical optimum, although
    /// they do on the exact one (the cone-program methods, whose solver works to
    /// a relative tolerance).
    #[error(
        "the weights span a factor {ratio:e} (pair {heaviest} to pair {lightest}), beyond the \
         {limit:e} this method resolves: the lighter pairs would be ignored; bring the weights \
         closer, switch pairs off with weight 0, or use kabsch, whose fit takes any weights"
    )]
    WeightRange {
        /// The 0-based index of the heaviest pair.
        heaviest: usize,
        /// The 0-based index of the lightest pair of positive weight.
        lightest: usize,
        /// Their weights' ratio.
        ratio: f64,
        /// The largest ratio the method accepts.
        limit: f64,
    },

    /// A method's parameter is out of range, or a parameter name is unknown.
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter's name as the registry spells it.
        name: String,
        /// What is wrong and what is allowed.
        reason: String,
    },

    /// No estimator of that name in the registry.
    #[error("unknown method `{name}`; known methods: {known}")]
    UnknownMethod {
        /// The name asked for.
        name: String,
        /// The names the registry knows, comma separated.
        known: String,
    },
}

/// " (pairs 0, 1, 2)" for a degenerate triple, nothing for a whole point set.
fn triple_suffix(triple: &Option<[usize; 3]>) -> String {
    triple.map_or_else(String::new, |[a, b, c]| format!(" (pairs {a}, {b}, {c})"))
}

impl RegistrationError {
    /// Shorthand for [`RegistrationError::InvalidParameter`].
    ///
    /// ```
    /// use framereg_core::RegistrationError;
    /// let error = RegistrationError::invalid_parameter("threshold", "must be > 0, got -1");
    /// assert!(error.to_string().contains("threshold"));
    /// ```
    pub fn invalid_parameter(name: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::InvalidParameter {
            name: name.into(),
            reason: reason.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every field survives a JSON round trip, including the triple of a
    /// degenerate 3-point fit; the message is the same after it.
    #[test]
    fn errors_round_trip_through_json() {
        let errors = [
            RegistrationError::Degenerate {
                frame: Frame::Target,
                kind: Degeneracy::Collinear,
                ratio: 1.25e-9,
                triple: Some([0, 4, 7]),
            },
            RegistrationError::NonFinite {
                index: 3,
                field: Field::Weight,
            },
            RegistrationError::invalid_parameter("threshold", "must be > 0, got -1"),
        ];
        for error in errors {
            let json = serde_json::to_string(&error).unwrap();
            let back: RegistrationError = serde_json::from_str(&json).unwrap();
            assert_eq!(back.to_string(), error.to_string(), "{json}");
            assert_eq!(format!("{back:?}"), format!("{error:?}"), "{json}");
        }
        let json = serde_json::to_value(RegistrationError::Degenerate {
            frame: Frame::Source,
            kind: Degeneracy::Coincident,
            ratio: 0.0,
            triple: None,
        })
        .unwrap();
        assert_eq!(json["error"], "degenerate");
        assert_eq!(json["frame"], "source");
        assert!(json["triple"].is_null());
    }
}
