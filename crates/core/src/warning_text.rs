//! The one text of every [`Warning`]: [`Warning::render`] names the pairs, the
//! frames' columns and the length unit the way the caller's input does, through
//! a [`PairNamer`]; [`Display`](fmt::Display) renders with [`PairIndices`]
//! ("pair 4", no columns, "input units"). A command-line tool supplies a namer
//! that gives `pair 4 "seat_c" (line 7)` and `columns src_x,src_y,src_z`, and
//! never rewrites the wording.
//!
//! ```
//! use framereg_core::{Frame, Warning, warning_text::{PairIndices, PairNamer}};
//!
//! /// Pairs named by the line they were read from.
//! struct Lines<'a>(&'a [usize]);
//! impl PairNamer for Lines<'_> {
//!     fn pair(&self, index: usize) -> String {
//!         format!("pair {index} (line {})", self.0[index])
//!     }
//! }
//!
//! let far = Warning::FarPoints { frame: Frame::Target, pair: 2, count: 1, ratio: 1e6 };
//! let text = far.render(&Lines(&[2, 3, 7]));
//! assert!(text.starts_with("the target point of pair 2 (line 7) lies 1.000e6 median"));
//! assert_eq!(far.to_string(), far.render(&PairIndices).replace(" (line 7)", ""));
//! ```

use std::fmt::{self, Write};

use crate::diagnostics::{Warning, rests_on_a_handful};
use crate::error::Frame;
use crate::unit::{LengthUnit, UnitMixUp, unit_label};

/// How a warning names what it is about, in the caller's terms. Every method
/// has a default: the 0-based pair index, no column names, no unit.
///
/// ```
/// use framereg_core::{Frame, Warning, warning_text::PairNamer};
/// struct Columns;
/// impl PairNamer for Columns {
///     fn frame_columns(&self, frame: Frame) -> Option<String> {
///         Some(match frame { Frame::Source => "x,y,z", _ => "X,Y,Z" }.to_string())
///     }
/// }
/// let warning = Warning::NearlyCollinear { frame: Frame::Source, ratio: 1e-4 };
/// assert!(warning.render(&Columns).ends_with("poorly determined (columns x,y,z)"));
/// ```
pub trait PairNamer {
    /// The pair at 0-based `index` of the input, as a message names it
    /// ("pair 4" by default).
    fn pair(&self, index: usize) -> String {
        format!("pair {index}")
    }

    /// Where the coordinates of `frame` are in the input (`src_x,src_y,src_z`),
    /// when the input has named columns; `None` by default.
    fn frame_columns(&self, frame: Frame) -> Option<String> {
        let _ = frame;
        None
    }

    /// The length unit of the input, for the lengths a warning quotes; `None`
    /// (the default) reads "input units".
    fn unit(&self) -> Option<LengthUnit> {
        None
    }
}

/// The default names: "pair 4", no columns, "input units" (what
/// [`Display`](fmt::Display) uses).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PairIndices;

impl PairNamer for PairIndices {}

/// Every closure from a pair index to its name is a namer (no columns, no unit).
impl<F: Fn(usize) -> String> PairNamer for F {
    fn pair(&self, index: usize) -> String {
        self(index)
    }
}

impl Warning {
    /// The warning's text with the pairs, columns and unit named by `names`.
    ///
    /// ```
    /// use framereg_core::{DistanceDisagreement, LengthUnit, Warning, warning_text::PairNamer};
    /// struct Seats;
    /// impl PairNamer for Seats {
    ///     fn pair(&self, index: usize) -> String {
    ///         format!("seat {}", index + 1)
    ///     }
    ///     fn unit(&self) -> Option<LengthUnit> {
    ///         Some(LengthUnit::Millimetre)
    ///     }
    /// }
    /// let warning = Warning::RigidInconsistency(DistanceDisagreement {
    ///     first: 3, second: Some(0), source_distance: 100.0, target_distance: 125.0,
    ///     difference: 25.0, relative: 0.25, likely_culprit: Some(3),
    ///     culprit_median_difference: 24.5,
    /// });
    /// assert_eq!(
    ///     warning.render(&Seats),
    ///     "distances disagree between the frames: seat 4 to seat 1 is 100.000000 mm in the \
    ///      source and 125.000000 mm in the target (25.00% of the spread); seat 4 is likely \
    ///      mis-measured (its distances to the other pairs disagree by a median of 24.500000 mm)"
    /// );
    /// ```
    pub fn render(&self, names: &dyn PairNamer) -> String {
        let mut text = String::new();
        // Writing to a String cannot fail.
        let _ = self.write_text(&mut text, names);
        text
    }

    /// Writes [`render`](Self::render)'s text to `out`.
    fn write_text(&self, out: &mut dyn Write, names: &dyn PairNamer) -> fmt::Result {
        let columns = |frame: Frame| {
            names
                .frame_columns(frame)
                .map_or_else(String::new, |columns| format!(" (columns {columns})"))
        };
        match self {
            Warning::NearlyCollinear { frame, ratio } => write!(
                out,
                "{frame} points are nearly collinear (sigma2/sigma1 = {ratio:.3e}): the \
                 rotation about their line is poorly determined{}",
                columns(*frame)
            ),
            Warning::RigidInconsistency(worst) => {
                let label = unit_label(names.unit());
                let length = |value: f64| format!("{:.6} {label}", value + 0.0);
                let other = match worst.second {
                    Some(j) => names.pair(j),
                    None => "the centroid".to_string(),
                };
                write!(
                    out,
                    "distances disagree between the frames: {} to {other} is {} in the source \
                     and {} in the target ({}); ",
                    names.pair(worst.first),
                    length(worst.source_distance),
                    length(worst.target_distance),
                    worst.relative_to_spread()
                )?;
                match worst.likely_culprit {
                    Some(culprit) => write!(
                        out,
                        "{} is likely mis-measured (its distances to the other pairs disagree \
                         by a median of {})",
                        names.pair(culprit),
                        length(worst.culprit_median_difference)
                    ),
                    None => out.write_str("one of them may be mis-measured"),
                }
            }
            Warning::SpreadMismatch { ratio } => {
                write!(
                    out,
                    "the target points spread {ratio:.6} times as far as the source points"
                )?;
                if let Some(mix_up) = UnitMixUp::explaining(*ratio) {
                    write!(out, " ({mix_up})")?;
                }
                out.write_str("; a rigid fit cannot absorb that — check the units or use umeyama")
            }
            Warning::Reflection(report) => write!(out, "{report}"),
            Warning::ContradictedFit {
                kept,
                usable,
                all_pairs_reflection,
            } => {
                if rests_on_a_handful(*kept, *usable) {
                    write!(
                        out,
                        "the robust fit rests on {kept} of {usable} pairs, which the others \
                         contradict"
                    )?;
                } else {
                    write!(out, "the robust fit kept {kept} of {usable} pairs")?;
                }
                match all_pairs_reflection {
                    Some(report) => write!(
                        out,
                        "; the least-squares fit of all pairs is a reflection (sigma3/sigma2 = \
                         {:.3e}): one frame is likely mirrored — check handedness, axis order \
                         and axis signs",
                        report.smallest_ratio
                    ),
                    None => out.write_str(
                        ": a mirrored frame, mixed units or a wrong pairing would look like \
                         this — check the frames before trusting the fit",
                    ),
                }
            }
            Warning::ThresholdNearSpread {
                parameter,
                value,
                spread,
            } => write!(
                out,
                "{parameter} = {value} is {:.1}% of the points' RMS spread ({spread}): it can \
                 hardly reject an outlier — is it in the data's unit? (leave it out to take \
                 the scale from the data)",
                100.0 * value / spread
            ),
            Warning::FarPoints {
                frame,
                pair,
                count,
                ratio,
            } => write!(
                out,
                "the {frame} point{} of {} lies {ratio:.3e} median distances from the middle \
                 of the set, in this frame only ({count} such far {}): the whole set looks \
                 collinear, though the other points are not; the fit went on, expecting {} to \
                 be rejected (see the inlier column)",
                columns(*frame),
                names.pair(*pair),
                if *count == 1 { "pair" } else { "pairs" },
                if *count == 1 { "it" } else { "them" },
            ),
            Warning::AmbiguousConsensus {
                kept,
                runner_up,
                runner_up_first,
            } => write!(
                out,
                "ambiguous consensus: {kept} pairs agree on the motion returned, but another \
                 {runner_up} pairs (the first is {}) agree on a different one; check which set \
                 is the true one",
                names.pair(*runner_up_first)
            ),
        }
    }
}

impl fmt::Display for Warning {
    /// [`Warning::render`] with [`PairIndices`].
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.write_text(f, &PairIndices)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::consistency::DistanceDisagreement;

    struct Named;
    impl PairNamer for Named {
        fn pair(&self, index: usize) -> String {
            format!("pair {index} \"seat_{index}\" (line {})", index + 2)
        }
        fn frame_columns(&self, frame: Frame) -> Option<String> {
            Some(format!("{frame}_x,{frame}_y,{frame}_z"))
        }
        fn unit(&self) -> Option<LengthUnit> {
            Some(LengthUnit::Metre)
        }
    }

    fn disagreement(culprit: Option<usize>) -> Warning {
        Warning::RigidInconsistency(DistanceDisagreement {
            first: 1,
            second: None,
            source_distance: 2.0,
            target_distance: 2.5,
            difference: 0.5,
            relative: 0.1,
            likely_culprit: culprit,
            culprit_median_difference: culprit.map_or(0.0, |_| 0.25),
        })
    }

    #[test]
    fn every_pair_index_goes_through_the_namer() {
        let far = Warning::FarPoints {
            frame: Frame::Source,
            pair: 4,
            count: 2,
            ratio: 3.5e4,
        };
        assert_eq!(
            far.render(&Named),
            "the source point (columns source_x,source_y,source_z) of pair 4 \"seat_4\" (line \
             6) lies 3.500e4 median distances from the middle of the set, in this frame only \
             (2 such far pairs): the whole set looks collinear, though the other points are \
             not; the fit went on, expecting them to be rejected (see the inlier column)"
        );
        let text = disagreement(Some(1)).render(&Named);
        assert!(
            text.starts_with(
                "distances disagree between the frames: pair 1 \"seat_1\" (line 3) to the \
                 centroid is 2.000000 m in the source and 2.500000 m in the target (10.00% of \
                 the spread); pair 1 \"seat_1\" (line 3) is likely mis-measured"
            ),
            "{text}"
        );
        assert!(text.ends_with("a median of 0.250000 m)"), "{text}");
        let ambiguous = Warning::AmbiguousConsensus {
            kept: 9,
            runner_up: 8,
            runner_up_first: 7,
        };
        assert!(
            ambiguous
                .render(&Named)
                .contains("(the first is pair 7 \"seat_7\" (line 9))")
        );
        let collinear = Warning::NearlyCollinear {
            frame: Frame::Target,
            ratio: 1e-4,
        };
        assert!(
            collinear
                .render(&Named)
                .ends_with("poorly determined (columns target_x,target_y,target_z)")
        );
    }

    #[test]
    fn display_is_the_text_with_pair_indices() {
        for warning in [
            disagreement(None),
            disagreement(Some(1)),
            Warning::SpreadMismatch { ratio: 1000.0 },
            Warning::FarPoints {
                frame: Frame::Target,
                pair: 0,
                count: 1,
                ratio: 1e9,
            },
        ] {
            assert_eq!(warning.to_string(), warning.render(&PairIndices));
        }
        let text = disagreement(None).to_string();
        assert_eq!(
            text,
            "distances disagree between the frames: pair 1 to the centroid is 2.000000 input \
             units in the source and 2.500000 input units in the target (10.00% of the \
             spread); one of them may be mis-measured"
        );
        // A closure names pairs too.
        let by_closure = disagreement(Some(1)).render(&|i: usize| format!("station {i}"));
        assert!(by_closure.contains("station 1 is likely"), "{by_closure}");
        let spread = Warning::SpreadMismatch { ratio: 1000.0 }.to_string();
        assert!(
            spread.contains("(about 1000, as between metres and millimetres: the source in metres"),
            "{spread}"
        );
    }
}
