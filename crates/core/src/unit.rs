//! The length unit a data set declares: millimetres, metres, micrometres or
//! inches, or none ("input units").
//!
//! framereg computes in whatever unit the numbers are in and never converts
//! them; the unit is a label that reports, JSON and registration files carry so
//! that a reader knows what `0.000226` means. When nothing declares a unit the
//! reports say "input units" ([`unit_label`]) rather than guessing one.
//!
//! A declared unit can still be wrong (metre data labelled `mm` reads as a
//! 1.7 mm work cell): [`LengthUnit::check_extent`] compares the points' extent
//! with the sizes people measure in that unit.
//!
//! ```
//! use framereg_core::LengthUnit;
//! let unit: LengthUnit = "m".parse().unwrap();
//! assert_eq!(unit, LengthUnit::Metre);
//! assert_eq!(unit.to_string(), "m");
//! assert_eq!(framereg_core::unit::unit_label(None), "input units");
//! assert_eq!(serde_json::to_value(LengthUnit::Micrometre).unwrap(), "um");
//! ```

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// A length unit (its symbol is how files, JSON and reports write it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum LengthUnit {
    /// Millimetres, `mm` (the paper's unit).
    #[serde(rename = "mm")]
    Millimetre,
    /// Metres, `m` (TUM, KITTI, ROS).
    #[serde(rename = "m")]
    Metre,
    /// Micrometres, `um` (`µm` is read too).
    #[serde(rename = "um")]
    Micrometre,
    /// Inches, `in`.
    #[serde(rename = "in")]
    Inch,
}

/// The label of an undeclared unit in reports.
pub const UNDECLARED: &str = "input units";

/// `unit`'s symbol, or [`UNDECLARED`] ("input units") when there is none.
///
/// ```
/// use framereg_core::{LengthUnit, unit::unit_label};
/// assert_eq!(unit_label(Some(LengthUnit::Inch)), "in");
/// assert_eq!(unit_label(None), "input units");
/// ```
pub fn unit_label(unit: Option<LengthUnit>) -> &'static str {
    unit.map_or(UNDECLARED, LengthUnit::symbol)
}

/// A unit that the extent of the points makes implausible
/// ([`LengthUnit::check_extent`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImplausibleExtent {
    /// The declared unit.
    pub unit: LengthUnit,
    /// The points' extent, in the declared unit.
    pub extent: f64,
    /// The unit the extent would be plausible in, when one fits better (the
    /// one whose plausible range the extent sits deepest in).
    pub likely: Option<LengthUnit>,
}

impl fmt::Display for ImplausibleExtent {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let metres = self.extent * self.unit.metres();
        let [low, _] = self.unit.plausible_extent_metres();
        let size = if metres < low { "small" } else { "large" };
        write!(
            f,
            "the points span {:.4} {} (the largest bounding-box diagonal of the two frames), \
             {size} for data measured in {}",
            self.extent,
            self.unit.symbol(),
            self.unit.symbol()
        )?;
        match self.likely {
            Some(likely) => write!(
                f,
                "; are they in {} (--unit {} or a `# unit: {}` line)?",
                likely.symbol(),
                likely.symbol(),
                likely.symbol()
            ),
            None => write!(f, "; check the declared unit"),
        }
    }
}

impl LengthUnit {
    /// Every unit, in the order listings show them.
    pub const ALL: [LengthUnit; 4] = [
        LengthUnit::Millimetre,
        LengthUnit::Metre,
        LengthUnit::Micrometre,
        LengthUnit::Inch,
    ];

    /// The symbol: `mm`, `m`, `um` or `in`.
    ///
    /// ```
    /// assert_eq!(framereg_core::LengthUnit::Millimetre.symbol(), "mm");
    /// ```
    pub const fn symbol(self) -> &'static str {
        match self {
            LengthUnit::Millimetre => "mm",
            LengthUnit::Metre => "m",
            LengthUnit::Micrometre => "um",
            LengthUnit::Inch => "in",
        }
    }

    /// The unit's name in the plural, as messages write it: `millimetres`,
    /// `metres`, `micrometres`, `inches`.
    ///
    /// ```
    /// assert_eq!(framereg_core::LengthUnit::Inch.plural_name(), "inches");
    /// ```
    pub const fn plural_name(self) -> &'static str {
        match self {
            LengthUnit::Millimetre => "millimetres",
            LengthUnit::Metre => "metres",
            LengthUnit::Micrometre => "micrometres",
            LengthUnit::Inch => "inches",
        }
    }

    /// One unit in metres (an inch is 25.4 mm exactly).
    ///
    /// ```
    /// assert_eq!(framereg_core::LengthUnit::Inch.metres(), 0.0254);
    /// ```
    pub const fn metres(self) -> f64 {
        match self {
            LengthUnit::Millimetre => 1e-3,
            LengthUnit::Metre => 1.0,
            LengthUnit::Micrometre => 1e-6,
            LengthUnit::Inch => 0.0254,
        }
    }

    /// The extents, in metres, of what people measure in this unit: a point
    /// set outside is more likely mislabelled than measured so. Millimetres:
    /// 5 mm to 10 km (a fixture to a plant); metres: 5 cm to 10 000 km (a
    /// work cell to a long drive); micrometres: 5 µm to 1 m (a stage to a
    /// machine tool); inches: 5 mm to 10 km.
    pub const fn plausible_extent_metres(self) -> [f64; 2] {
        match self {
            LengthUnit::Millimetre | LengthUnit::Inch => [5e-3, 1e4],
            LengthUnit::Metre => [5e-2, 1e7],
            LengthUnit::Micrometre => [5e-6, 1.0],
        }
    }

    /// `Some` when points spanning `extent` (in this unit) are implausible in
    /// this unit ([`LengthUnit::plausible_extent_metres`]); `None` for a
    /// plausible extent, and for a zero or non-finite one (the degeneracy
    /// checks report those).
    ///
    /// ```
    /// use framereg_core::LengthUnit;
    /// // A 1.7 "mm" cell: metres labelled millimetres.
    /// let found = LengthUnit::Millimetre.check_extent(1.7).unwrap();
    /// assert_eq!(found.likely, Some(LengthUnit::Metre));
    /// assert!(LengthUnit::Metre.check_extent(1.7).is_none());
    /// ```
    pub fn check_extent(self, extent: f64) -> Option<ImplausibleExtent> {
        if !extent.is_finite() || extent <= 0.0 {
            return None;
        }
        let inside = |unit: LengthUnit, extent_metres: f64| {
            let [low, high] = unit.plausible_extent_metres();
            (low..=high).contains(&extent_metres)
        };
        if inside(self, extent * self.metres()) {
            return None;
        }
        // The same numbers read in another unit; the one whose range has the
        // numbers deepest inside (in decades from its nearer end).
        let depth = |unit: LengthUnit| {
            let metres = extent * unit.metres();
            let [low, high] = unit.plausible_extent_metres();
            (metres / low).log10().min((high / metres).log10())
        };
        let likely = Self::ALL
            .into_iter()
            .filter(|&unit| unit != self && inside(unit, extent * unit.metres()))
            .max_by(|&a, &b| depth(a).total_cmp(&depth(b)));
        Some(ImplausibleExtent {
            unit: self,
            extent,
            likely,
        })
    }
}

/// Two length units mixed up between the frames of a data set: the target's
/// numbers are about [`UnitMixUp::factor`] times the source's because the
/// source is in one unit and the target in another. The one guess behind every
/// "metres and millimetres?" hint: the spread warning of a registration
/// (`Warning::SpreadMismatch`) and the spread check of `framereg pairs`.
///
/// ```
/// use framereg_core::{LengthUnit, unit::UnitMixUp};
/// // The target spreads 980 times as far as the source: metres against millimetres.
/// let found = UnitMixUp::explaining(980.0).unwrap();
/// assert_eq!((found.source, found.target), (LengthUnit::Metre, LengthUnit::Millimetre));
/// assert_eq!(
///     found.to_string(),
///     "about 1000, as between metres and millimetres: the source in metres, the target \
///      in millimetres?"
/// );
/// assert!(UnitMixUp::explaining(3.0).is_none());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnitMixUp {
    /// The unit the source's numbers are likely in.
    pub source: LengthUnit,
    /// The unit the target's numbers are likely in.
    pub target: LengthUnit,
}

impl UnitMixUp {
    /// The mix-ups looked for, in the order they are tried: metres and
    /// millimetres either way, inches and millimetres either way (the
    /// conversions people forget; micrometres are rare enough to be declared).
    pub const CANDIDATES: [UnitMixUp; 4] = [
        UnitMixUp {
            source: LengthUnit::Metre,
            target: LengthUnit::Millimetre,
        },
        UnitMixUp {
            source: LengthUnit::Millimetre,
            target: LengthUnit::Metre,
        },
        UnitMixUp {
            source: LengthUnit::Inch,
            target: LengthUnit::Millimetre,
        },
        UnitMixUp {
            source: LengthUnit::Millimetre,
            target: LengthUnit::Inch,
        },
    ];

    /// A ratio within this factor of a mix-up's [`factor`](Self::factor), either
    /// way, is explained by it: the ratio of two spreads is the unit factor only
    /// roughly once a wrong tool offset or a blunder changes one spread (a
    /// factor 2 keeps 1000 and 25.4 well apart).
    pub const WITHIN_FACTOR: f64 = 2.0;

    /// How many times the source's numbers the target's are when the same
    /// lengths are written in the two units (1000 for metres against
    /// millimetres).
    ///
    /// ```
    /// use framereg_core::unit::UnitMixUp;
    /// assert_eq!(UnitMixUp::CANDIDATES[0].factor(), 1000.0);
    /// ```
    pub fn factor(self) -> f64 {
        self.source.metres() / self.target.metres()
    }

    /// The mix-up that explains a `ratio` of the target's sizes over the
    /// source's (spreads, distances), when one does (within
    /// [`WITHIN_FACTOR`](Self::WITHIN_FACTOR)); `None` for a ratio near no
    /// unit factor, zero or not finite.
    pub fn explaining(ratio: f64) -> Option<Self> {
        if !(ratio.is_finite() && ratio > 0.0) {
            return None;
        }
        Self::CANDIDATES.into_iter().find(|mix_up| {
            let off = ratio / mix_up.factor();
            (1.0 / Self::WITHIN_FACTOR..=Self::WITHIN_FACTOR).contains(&off)
        })
    }

    /// The guess with the two frames named: "about 1000, as between metres and
    /// millimetres: the robot points in metres, the world points in millimetres?".
    ///
    /// ```
    /// use framereg_core::unit::UnitMixUp;
    /// let text = UnitMixUp::explaining(0.039).unwrap().describe("the tool", "the tracker");
    /// assert_eq!(
    ///     text,
    ///     "about 1/25.4, as between millimetres and inches: the tool in millimetres, the \
    ///      tracker in inches?"
    /// );
    /// ```
    pub fn describe(self, source: &str, target: &str) -> String {
        let factor = self.factor();
        let about = if factor >= 1.0 {
            format!("{}", round_factor(factor))
        } else {
            format!("1/{}", round_factor(1.0 / factor))
        };
        format!(
            "about {about}, as between {} and {}: {source} in {}, {target} in {}?",
            self.source.plural_name(),
            self.target.plural_name(),
            self.source.plural_name(),
            self.target.plural_name()
        )
    }
}

/// A unit factor as people write it (1000, 25.4), without the binary noise of
/// the division that made it.
fn round_factor(factor: f64) -> f64 {
    (factor * 1e6).round() / 1e6
}

impl fmt::Display for UnitMixUp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe("the source", "the target"))
    }
}

impl fmt::Display for LengthUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

/// A text that names no length unit framereg knows.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown length unit {0:?}; expected mm, m, um or in")]
pub struct UnknownUnit(pub String);

impl FromStr for LengthUnit {
    type Err = UnknownUnit;

    /// The symbol (`mm`, `m`, `um`, `µm`, `in`) or the name in either spelling,
    /// singular or plural (`millimetre`, `meters`, `micron`, `inches`), without
    /// regard to case.
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let lower = text.trim().to_lowercase();
        let unit = match lower.as_str() {
            "mm" | "millimetre" | "millimetres" | "millimeter" | "millimeters" => {
                LengthUnit::Millimetre
            }
            "m" | "metre" | "metres" | "meter" | "meters" => LengthUnit::Metre,
            "um" | "µm" | "μm" | "micrometre" | "micrometres" | "micrometer" | "micrometers"
            | "micron" | "microns" => LengthUnit::Micrometre,
            "in" | "inch" | "inches" => LengthUnit::Inch,
            _ => return Err(UnknownUnit(text.trim().to_string())),
        };
        Ok(unit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symbols_parse_back_and_serialise_as_themselves() {
        for unit in LengthUnit::ALL {
            assert_eq!(unit.symbol().parse::<LengthUnit>().unwrap(), unit);
            assert_eq!(unit.to_string(), unit.symbol());
            let json = serde_json::to_value(unit).unwrap();
            assert_eq!(json, unit.symbol());
            assert_eq!(serde_json::from_value::<LengthUnit>(json).unwrap(), unit);
        }
        assert_eq!(" Metres ".parse::<LengthUnit>(), Ok(LengthUnit::Metre));
        assert_eq!("µm".parse::<LengthUnit>(), Ok(LengthUnit::Micrometre));
        let error = "ft".parse::<LengthUnit>().unwrap_err();
        assert_eq!(
            error.to_string(),
            "unknown length unit \"ft\"; expected mm, m, um or in"
        );
    }

    #[test]
    fn a_metre_cell_labelled_millimetres_is_implausible() {
        let found = LengthUnit::Millimetre.check_extent(1.7).unwrap();
        assert_eq!(found.likely, Some(LengthUnit::Metre));
        let text = found.to_string();
        assert!(text.contains("1.7000 mm"), "{text}");
        assert!(text.contains("small"), "{text}");
        assert!(text.contains("--unit m "), "{text}");
        // A millimetre cell labelled metres: 1700 m is a plausible drive, so it
        // passes; a micrometre reading of a metre cell does not.
        assert!(LengthUnit::Metre.check_extent(1700.0).is_none());
        let found = LengthUnit::Micrometre.check_extent(1700.0e6).unwrap();
        assert!(found.to_string().contains("large"), "{found}");
        // Plausible extents and the degenerate ones say nothing.
        assert!(LengthUnit::Millimetre.check_extent(1700.0).is_none());
        assert!(LengthUnit::Inch.check_extent(60.0).is_none());
        assert!(LengthUnit::Millimetre.check_extent(0.0).is_none());
        assert!(LengthUnit::Millimetre.check_extent(f64::NAN).is_none());
    }

    #[test]
    fn one_guess_explains_unit_factors_either_way() {
        use LengthUnit::{Inch, Metre, Millimetre};
        let guess = |ratio: f64| UnitMixUp::explaining(ratio).map(|m| (m.source, m.target));
        assert_eq!(guess(1000.0), Some((Metre, Millimetre)));
        assert_eq!(guess(1e-3), Some((Millimetre, Metre)));
        assert_eq!(guess(25.4), Some((Inch, Millimetre)));
        assert_eq!(guess(1.0 / 25.4), Some((Millimetre, Inch)));
        // A wrong tool offset moves the ratio off 1000, within a factor 2.
        assert_eq!(guess(600.0), Some((Metre, Millimetre)));
        assert_eq!(guess(1999.0), Some((Metre, Millimetre)));
        for unexplained in [
            1.0,
            2.1,
            200.0,
            2001.0,
            1e6,
            0.0,
            -1000.0,
            f64::NAN,
            f64::INFINITY,
        ] {
            assert_eq!(guess(unexplained), None, "{unexplained}");
        }
        let text = UnitMixUp::explaining(1e-3).unwrap().to_string();
        assert_eq!(
            text,
            "about 1/1000, as between millimetres and metres: the source in millimetres, the \
             target in metres?"
        );
        for mix_up in UnitMixUp::CANDIDATES {
            assert_eq!(UnitMixUp::explaining(mix_up.factor()), Some(mix_up));
        }
    }

    #[test]
    fn undeclared_reads_input_units() {
        assert_eq!(unit_label(None), UNDECLARED);
        assert_eq!(unit_label(Some(LengthUnit::Metre)), "m");
    }
}
