//! Poses as text: `"v1, v2, …"` in a named convention.

use std::fmt::Write as _;

use super::convention::PoseConvention;
use super::error::PoseError;
use super::pose_type::Pose;

/// Splits a list of numbers separated by commas and/or whitespace.
///
/// Rules: surrounding whitespace and one enclosing pair of `( )` or `[ ]` are
/// ignored (the paper writes `(50, -400, 10, 180, 0, 0)`); fields are
/// separated by a comma, by whitespace, or by both (`"1, 2 3,4"` is four
/// fields); an empty field — two commas in a row, or a leading or trailing
/// comma — is an error, because it usually means a value is missing. Each
/// field is read with Rust's `f64` parser (`1e3`, `+5`, `.5` are accepted;
/// `inf` and `NaN` parse here and are rejected later by
/// [`Pose::from_values`]). An empty string gives an empty list.
///
/// # Errors
///
/// [`PoseError::NotANumber`] with the field's 0-based index and its text
/// (empty for an empty field).
///
/// ```
/// use framereg_core::pose::{parse_values, PoseError};
///
/// assert_eq!(parse_values("(50, -400, 10, 180, 0, 0)")?, [50.0, -400.0, 10.0, 180.0, 0.0, 0.0]);
/// assert_eq!(parse_values("1 2\t3,4")?, [1.0, 2.0, 3.0, 4.0]);
/// assert!(matches!(
///     parse_values("1,,3"),
///     Err(PoseError::NotANumber { field: 1, ref text }) if text.is_empty()
/// ));
/// # Ok::<(), PoseError>(())
/// ```
pub fn parse_values(text: &str) -> Result<Vec<f64>, PoseError> {
    let trimmed = text.trim();
    let inner = ["()", "[]"]
        .iter()
        .find_map(|pair| {
            let (open, close) = pair.split_at(1);
            trimmed.strip_prefix(open)?.strip_suffix(close)
        })
        .unwrap_or(trimmed)
        .trim();
    let mut values = Vec::new();
    if inner.is_empty() {
        return Ok(values);
    }
    for piece in inner.split(',') {
        let before = values.len();
        for token in piece.split_whitespace() {
            let field = values.len();
            let value = token.parse::<f64>().map_err(|_| PoseError::NotANumber {
                field,
                text: token.to_owned(),
            })?;
            values.push(value);
        }
        if values.len() == before {
            return Err(PoseError::NotANumber {
                field: before,
                text: String::new(),
            });
        }
    }
    Ok(values)
}

/// Writes numbers as `"v1, v2, …"`, each with Rust's shortest round-trip
/// formatting (`{}`), so that [`parse_values`] reads back the same `f64`s bit
/// for bit (`-0` stays `-0`). Whole numbers print without a decimal point
/// (`180`), and no exponent is ever used — a teach pendant or a spreadsheet
/// may not read one — so a value within rounding of zero prints as its long
/// decimal (`0.00000000000000042`); round for display instead (the CLI's
/// `--decimals`).
///
/// ```
/// use framereg_core::pose::{format_values, parse_values};
///
/// let values = [0.1 + 0.2, -400.0, 1e-7];
/// let text = format_values(&values);
/// assert_eq!(text, "0.30000000000000004, -400, 0.0000001");
/// assert_eq!(parse_values(&text)?, values);
/// # Ok::<(), framereg_core::pose::PoseError>(())
/// ```
pub fn format_values(values: &[f64]) -> String {
    let mut out = String::new();
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        // Writing to a String cannot fail.
        let _ = write!(out, "{v}");
    }
    out
}

impl Pose {
    /// Reads a pose from text in a convention: [`parse_values`] then
    /// [`Pose::from_values`].
    ///
    /// # Errors
    ///
    /// [`PoseError::NotANumber`] for a field that is not a number, then any
    /// error of [`Pose::from_values`] (field indices count the fields of the
    /// text, from 0).
    ///
    /// ```
    /// use framereg_core::pose::{Pose, PoseConvention};
    ///
    /// let seat = Pose::parse(PoseConvention::Xyzrpy, "(50, -400, 10, 180, 0, 0)")?;
    /// assert_eq!(seat.to_values(PoseConvention::Abb), [50.0, -400.0, 10.0, 0.0, 1.0, 0.0, 0.0]);
    ///
    /// let ur = Pose::parse(PoseConvention::Ur, "0.5 0.1 0.2 0 3.14159 0")?;
    /// assert!((ur.rotation().angle() - 3.14159).abs() < 1e-12);
    /// # Ok::<(), framereg_core::pose::PoseError>(())
    /// ```
    pub fn parse(convention: PoseConvention, text: &str) -> Result<Self, PoseError> {
        Pose::from_values(convention, &parse_values(text)?)
    }

    /// Writes the pose in a convention as `"v1, v2, …"`:
    /// [`Pose::to_values`] then [`format_values`]. Parsing the result with
    /// [`parse_values`] gives back exactly the numbers of `to_values`, and
    /// [`Pose::parse`] gives back the same translation bit for bit.
    ///
    /// ```
    /// use framereg_core::pose::{Pose, PoseConvention};
    ///
    /// let seat = Pose::from_xyz_rpy_deg([575.0, -525.0, 10.0], [180.0, 0.0, 0.0]);
    /// assert_eq!(seat.format(PoseConvention::Xyzrpy), "575, -525, 10, 180, 0, 0");
    /// assert_eq!(seat.format(PoseConvention::Kuka), "575, -525, 10, 0, 0, 180");
    /// assert_eq!(seat.format(PoseConvention::Abb), "575, -525, 10, 0, 1, 0, 0");
    /// ```
    pub fn format(&self, convention: PoseConvention) -> String {
        format_values(&self.to_values(convention))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separators() {
        let expected = [1.0, 2.0, 3.0];
        for text in [
            "1,2,3",
            "1 2 3",
            " 1 , 2 ,3 ",
            "1,\t2\n3",
            "[1, 2, 3]",
            "( 1 2 3 )",
        ] {
            assert_eq!(parse_values(text).unwrap(), expected, "{text:?}");
        }
        assert!(parse_values("").unwrap().is_empty());
        assert!(parse_values("  ()  ").unwrap().is_empty());
    }

    #[test]
    fn number_syntax() {
        assert_eq!(
            parse_values("1e3, -2.5E-1, +7, .5, 5.").unwrap(),
            [1000.0, -0.25, 7.0, 0.5, 5.0]
        );
        let v = parse_values("-0").unwrap();
        assert!(v[0] == 0.0 && v[0].is_sign_negative());
    }

    #[test]
    fn error_not_a_number() {
        let err = Pose::parse(PoseConvention::Xyzrpy, "1, 2, 3, 180, O, 0").unwrap_err();
        assert!(matches!(&err, PoseError::NotANumber { field: 4, text } if text == "O"));
        assert_eq!(err.to_string(), "value at index 4 is not a number: \"O\"");
        assert!(matches!(
            parse_values("(1, 2, 3"),
            Err(PoseError::NotANumber { field: 0, .. })
        ));
        assert!(matches!(
            parse_values("1_000"),
            Err(PoseError::NotANumber { field: 0, .. })
        ));
    }

    #[test]
    fn empty_fields_are_errors() {
        for (text, field) in [("1,,2", 1), (",1", 0), ("1, 2,", 2), (",", 0)] {
            let err = parse_values(text).unwrap_err();
            assert!(
                matches!(&err, PoseError::NotANumber { field: f, text } if *f == field && text.is_empty()),
                "{text:?}: {err:?}"
            );
        }
    }

    #[test]
    fn wrong_count_and_non_finite_from_text() {
        assert!(matches!(
            Pose::parse(PoseConvention::Kuka, "1 2 3 4 5"),
            Err(PoseError::WrongCount {
                expected: 6,
                got: 5,
                ..
            })
        ));
        assert!(matches!(
            Pose::parse(PoseConvention::Kuka, ""),
            Err(PoseError::WrongCount { got: 0, .. })
        ));
        assert!(matches!(
            Pose::parse(PoseConvention::Kuka, "1 2 3 NaN 5 6"),
            Err(PoseError::NonFinite { field: 3, .. })
        ));
    }

    #[test]
    fn format_is_shortest_round_trip() {
        let values = [0.1, -0.0, 1.0 / 3.0, 1e300, 5e-324, -123456.789];
        let text = format_values(&values);
        let back = parse_values(&text).unwrap();
        assert_eq!(
            values.map(f64::to_bits).to_vec(),
            back.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
        assert!(format_values(&[180.0, 0.0]) == "180, 0");
    }
}
