//! The registry skeleton: what a listing of methods says about each method and
//! its parameters, defined once for every registry of framereg (the estimators
//! of `framereg_estimators::registry`, the averaging methods of
//! `framereg_fusion::average`).
//!
//! A registry declares its parameters as `const` [`ParamDeclaration`]s and lists
//! them as [`ParamSpec`]s inside a [`MethodInfo`], whose `details` carry what is
//! particular to the kind of method (an estimator's fewest pairs, an averager's
//! need for covariances). Every parameter says what kind of value it takes
//! ([`ParamKind`]), in particular whether it is a length in the data's unit
//! ([`ParamSpec::is_length`]): such a value must change with the unit of the data
//! (a RANSAC threshold of 1 means 1 mm on millimetres and 1 m on metres), while
//! counts, probabilities, relative tolerances and angles do not.
//!
//! ```
//! use framereg_core::{MethodInfo, ParamDeclaration, ParamKind};
//! const THRESHOLD: ParamDeclaration = ParamDeclaration {
//!     name: "threshold",
//!     kind: ParamKind::Length,
//!     default: "1",
//!     description: "inlier distance",
//! };
//! let info = MethodInfo::new("my-method", "what it fits", &[THRESHOLD], ());
//! let json = serde_json::to_value(&info).unwrap();
//! assert_eq!(json["params"][0]["kind"], "length");
//! assert_eq!(json["params"][0]["unit"], "length");
//! assert!(info.params[0].is_length());
//! ```

use serde::{Deserialize, Serialize};

/// What kind of value a parameter takes, and so whether it depends on the unit
/// of the data.
///
/// ```
/// use framereg_core::ParamKind;
/// assert!(ParamKind::Length.is_length());
/// assert!(!ParamKind::Count.is_length());
/// assert_eq!(ParamKind::Angle.unit(), Some("rad"));
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ParamKind {
    /// One length in the data's unit (a threshold, a noise bound, a fixed
    /// scale), possibly with a keyword instead (e.g. `mad`).
    Length,
    /// Three lengths `x,y,z` in the data's unit (a centre, a box's edges).
    LengthVector,
    /// An angle in radians.
    Angle,
    /// A unit-free number: a probability, a factor, a tolerance relative to
    /// another quantity, a multiple of a scale; possibly with a keyword instead
    /// (e.g. `auto`).
    Number,
    /// A whole number (iterations, a limit, a seed), possibly with a keyword
    /// instead (e.g. `problem`).
    Count,
    /// One of the named values the description lists.
    Choice,
    /// A list of 0-based pair indices in input order (or `none`).
    Indices,
}

impl ParamKind {
    /// The kind's name, as in JSON (`"length"`, `"length-vector"`, `"angle"`,
    /// `"number"`, `"count"`, `"choice"`, `"indices"`).
    ///
    /// ```
    /// use framereg_core::ParamKind;
    /// assert_eq!(ParamKind::LengthVector.name(), "length-vector");
    /// ```
    pub const fn name(self) -> &'static str {
        match self {
            ParamKind::Length => "length",
            ParamKind::LengthVector => "length-vector",
            ParamKind::Angle => "angle",
            ParamKind::Number => "number",
            ParamKind::Count => "count",
            ParamKind::Choice => "choice",
            ParamKind::Indices => "indices",
        }
    }

    /// Whether a value of this kind is in the data's length unit, and so must be
    /// rescaled when the data's unit changes.
    pub const fn is_length(self) -> bool {
        matches!(self, ParamKind::Length | ParamKind::LengthVector)
    }

    /// The unit a listing shows: `"length"` (the data's length unit) for the
    /// lengths, `"rad"` for an angle, `None` for the unit-free kinds.
    pub const fn unit(self) -> Option<&'static str> {
        match self {
            ParamKind::Length | ParamKind::LengthVector => Some("length"),
            ParamKind::Angle => Some("rad"),
            ParamKind::Number | ParamKind::Count | ParamKind::Choice | ParamKind::Indices => None,
        }
    }
}

/// A parameter as a registry declares it, in a `const` table (the static form of
/// [`ParamSpec`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ParamDeclaration {
    /// The parameter's name, kebab-case (e.g. `threshold`, `max-iterations`).
    pub name: &'static str,
    /// What kind of value it takes.
    pub kind: ParamKind,
    /// The value used when the parameter is not given, as text.
    pub default: &'static str,
    /// One line: what it does and which values it takes.
    pub description: &'static str,
}

impl ParamDeclaration {
    /// The listing of this declaration.
    ///
    /// ```
    /// use framereg_core::{ParamDeclaration, ParamKind};
    /// let declared = ParamDeclaration {
    ///     name: "noise-bound",
    ///     kind: ParamKind::Length,
    ///     default: "1",
    ///     description: "the largest residual of an inlier",
    /// };
    /// let spec = declared.to_spec();
    /// assert_eq!((spec.name.as_str(), spec.unit.as_deref()), ("noise-bound", Some("length")));
    /// ```
    pub fn to_spec(&self) -> ParamSpec {
        ParamSpec::new(self.name, self.kind, self.default, self.description)
    }
}

/// One parameter of a registered method, as a listing shows it.
///
/// ```
/// use framereg_core::{ParamKind, ParamSpec};
/// let spec = ParamSpec::new("max-iterations", ParamKind::Count, "100", "the most steps");
/// assert!(!spec.is_length());
/// assert_eq!(spec.unit, None);
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ParamSpec {
    /// The parameter's name, kebab-case (e.g. `triple`, `threshold`).
    pub name: String,
    /// What kind of value it takes; [`ParamKind::is_length`] says whether it is
    /// in the data's unit.
    pub kind: ParamKind,
    /// The unit of a numeric value, [`ParamKind::unit`] of `kind`: `"length"`
    /// for the data's length unit, `"rad"`, or `None` for a choice or a
    /// unit-free number.
    pub unit: Option<String>,
    /// The value used when the parameter is not given, as text.
    pub default: String,
    /// One line: what it does and which values it takes.
    pub description: String,
}

impl ParamSpec {
    /// A parameter of kind `kind`; its `unit` is `kind`'s.
    ///
    /// ```
    /// use framereg_core::{ParamKind, ParamSpec};
    /// let spec = ParamSpec::new("trust-radius", ParamKind::Angle, "0.1", "the initial step bound");
    /// assert_eq!(spec.unit.as_deref(), Some("rad"));
    /// ```
    pub fn new(
        name: impl Into<String>,
        kind: ParamKind,
        default: impl Into<String>,
        description: impl Into<String>,
    ) -> Self {
        Self {
            name: name.into(),
            kind,
            unit: kind.unit().map(str::to_string),
            default: default.into(),
            description: description.into(),
        }
    }

    /// Whether the value is in the data's length unit (see [`ParamKind::is_length`]).
    pub fn is_length(&self) -> bool {
        self.kind.is_length()
    }
}

/// A registered method, as a listing shows it: its name, what it does, its
/// parameters, and `details` particular to the kind of method (flattened into the
/// same JSON object).
///
/// ```
/// use framereg_core::MethodInfo;
/// #[derive(serde::Serialize)]
/// struct Needs {
///     min_pairs: usize,
/// }
/// let info = MethodInfo::new("kabsch", "least squares", &[], Needs { min_pairs: 3 });
/// let json = serde_json::to_value(&info).unwrap();
/// assert_eq!(json["min_pairs"], 3);
/// assert_eq!(json["params"].as_array().unwrap().len(), 0);
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct MethodInfo<D> {
    /// The stable kebab-case name the registry's `create` takes.
    pub name: String,
    /// One line: what the method does and when to use it.
    pub description: String,
    /// The parameters the registry's `create` accepts, with their defaults.
    pub params: Vec<ParamSpec>,
    /// What is particular to this kind of method.
    #[serde(flatten)]
    pub details: D,
}

impl<D> MethodInfo<D> {
    /// The listing of a method with the declared `params`.
    ///
    /// ```
    /// use framereg_core::{MethodInfo, ParamDeclaration, ParamKind};
    /// let tolerance = ParamDeclaration {
    ///     name: "tolerance",
    ///     kind: ParamKind::Number,
    ///     default: "1e-12",
    ///     description: "converged when a step is below this",
    /// };
    /// let info = MethodInfo::new("karcher", "geodesic mean", &[tolerance], ());
    /// assert_eq!(info.params[0].default, "1e-12");
    /// ```
    pub fn new(
        name: impl Into<String>,
        description: impl Into<String>,
        params: &[ParamDeclaration],
        details: D,
    ) -> Self {
        Self {
            name: name.into(),
            description: description.into(),
            params: params.iter().map(ParamDeclaration::to_spec).collect(),
            details,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_length_kinds_are_lengths() {
        let kinds = [
            ParamKind::Length,
            ParamKind::LengthVector,
            ParamKind::Angle,
            ParamKind::Number,
            ParamKind::Count,
            ParamKind::Choice,
            ParamKind::Indices,
        ];
        let lengths: Vec<ParamKind> = kinds.into_iter().filter(|k| k.is_length()).collect();
        assert_eq!(lengths, [ParamKind::Length, ParamKind::LengthVector]);
        for kind in kinds {
            assert_eq!(kind.unit() == Some("length"), kind.is_length(), "{kind:?}");
            assert_eq!(serde_json::to_value(kind).unwrap(), kind.name(), "{kind:?}");
        }
    }

    #[test]
    fn method_info_round_trips_through_json_with_flattened_details() {
        #[derive(Debug, PartialEq, Serialize, Deserialize)]
        struct Details {
            needs_covariance: bool,
        }
        let size = ParamDeclaration {
            name: "size",
            kind: ParamKind::LengthVector,
            default: "1,1,1",
            description: "edge lengths",
        };
        let info = MethodInfo::new(
            "workspace",
            "mean over a volume",
            &[size],
            Details {
                needs_covariance: true,
            },
        );
        let json = serde_json::to_value(&info).unwrap();
        assert_eq!(json["needs_covariance"], true);
        assert_eq!(json["params"][0]["kind"], "length-vector");
        assert_eq!(json["params"][0]["unit"], "length");
        let back: MethodInfo<Details> = serde_json::from_value(json).unwrap();
        assert_eq!(back, info);
    }
}
