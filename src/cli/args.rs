//! Argument types shared by several subcommands.

use clap::{Args, ValueEnum};

use framereg::core::LengthUnit;
use framereg::pose::{PoseConvention, parse_values};

use super::csv_input::DEFAULT_MAX_PAIRS;

/// A length unit as a command-line value (every [`LengthUnit`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum UnitArg {
    /// millimetres
    Mm,
    /// metres
    M,
    /// micrometres
    Um,
    /// inches
    In,
}

impl UnitArg {
    /// The library's unit.
    pub fn unit(self) -> LengthUnit {
        match self {
            Self::Mm => LengthUnit::Millimetre,
            Self::M => LengthUnit::Metre,
            Self::Um => LengthUnit::Micrometre,
            Self::In => LengthUnit::Inch,
        }
    }
}

/// `--unit`, shared by every command that reads lengths.
#[derive(Debug, Clone, Copy, Default, Args)]
pub struct UnitArgs {
    /// Length unit of the data, and of every length typed on the command line;
    /// default: the input's `# unit: ...` line, else undeclared ("input
    /// units"). A conflict with the input's line is an error.
    #[arg(long, value_enum, value_name = "UNIT")]
    pub unit: Option<UnitArg>,
}

impl UnitArgs {
    /// The unit given, if any.
    pub fn unit(self) -> Option<LengthUnit> {
        self.unit.map(UnitArg::unit)
    }
}

/// `--max-pairs`, shared by the commands that read a pair file.
#[derive(Debug, Clone, Copy, Args)]
pub struct MaxPairsArgs {
    /// Read at most N pairs; a longer input is an error (so that an endless
    /// pipe or /dev/zero is refused instead of filling the memory).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_PAIRS)]
    pub max_pairs: usize,
}

/// A pose convention as a command-line value (every [`PoseConvention`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ConventionArg {
    /// x, y, z, roll, pitch, yaw (degrees, fixed X-Y-Z: R = Rz(yaw) Ry(pitch) Rx(roll))
    Xyzrpy,
    /// x, y, z, rx, ry, rz (Universal Robots rotation vector, radians)
    Ur,
    /// X, Y, Z, A, B, C (degrees, intrinsic Z-Y'-X'': R = Rz(A) Ry(B) Rx(C))
    Kuka,
    /// X, Y, Z, W, P, R (degrees, fixed X-Y-Z: R = Rz(R) Ry(P) Rx(W))
    Fanuc,
    /// x, y, z, q1, q2, q3, q4 (ABB quaternion, scalar first: w, x, y, z)
    Abb,
    /// 16 numbers: the 4x4 homogeneous matrix, row-major
    Matrix,
}

impl ConventionArg {
    /// The library's convention.
    pub fn convention(self) -> PoseConvention {
        match self {
            Self::Xyzrpy => PoseConvention::Xyzrpy,
            Self::Ur => PoseConvention::Ur,
            Self::Kuka => PoseConvention::Kuka,
            Self::Fanuc => PoseConvention::Fanuc,
            Self::Abb => PoseConvention::Abb,
            Self::Matrix => PoseConvention::Matrix,
        }
    }
}

/// Parses `KEY=VALUE` (for `--param`).
///
/// # Errors
/// A message when there is no `=` or the key is empty.
pub fn parse_param(text: &str) -> Result<(String, String), String> {
    match text.split_once('=') {
        Some((key, value)) if !key.trim().is_empty() => {
            Ok((key.trim().to_string(), value.trim().to_string()))
        }
        _ => Err(format!(
            "expected KEY=VALUE (e.g. threshold=2.5), got {text:?}"
        )),
    }
}

/// Parses a point `x,y,z` (commas and/or spaces, optionally in `( )` or `[ ]`).
///
/// # Errors
/// A message naming the bad field, a wrong count, or a non-finite value.
pub fn parse_point(text: &str) -> Result<[f64; 3], String> {
    let values = parse_values(text).map_err(|e| format!("{e} in {text:?}"))?;
    let [x, y, z] = values[..] else {
        return Err(format!(
            "expected three numbers x,y,z, got {} in {text:?}",
            values.len()
        ));
    };
    if let Some(bad) = [x, y, z].iter().position(|v| !v.is_finite()) {
        return Err(format!(
            "coordinate {} of {text:?} is not finite",
            ["x", "y", "z"][bad]
        ));
    }
    Ok([x, y, z])
}

/// Parses a finite number (for `--offset`).
///
/// # Errors
/// A message when the text is not a number or not finite.
pub fn parse_finite(text: &str) -> Result<f64, String> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("{text:?} is not a number"))?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(format!("{text:?} is not finite"))
    }
}

/// Parses a finite number `>= 0` (for `--max-diff`).
///
/// # Errors
/// A message when the text is not a finite number or is negative.
pub fn parse_non_negative(text: &str) -> Result<f64, String> {
    let value = parse_finite(text)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(format!("must be >= 0, got {text}"))
    }
}

/// Parses a finite number `> 0` (for `--force-std`, `--moment-std`,
/// `--threshold`).
///
/// # Errors
/// A message when the text is not a finite number or is not positive.
pub fn parse_positive(text: &str) -> Result<f64, String> {
    let value = parse_finite(text)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(format!("must be > 0, got {text}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_split_at_the_first_equals_sign() {
        assert_eq!(
            parse_param("a=b=c").unwrap(),
            ("a".to_string(), "b=c".to_string())
        );
        assert_eq!(
            parse_param(" k = 2 ").unwrap(),
            ("k".to_string(), "2".to_string())
        );
        assert!(parse_param("novalue").is_err());
        assert!(parse_param("=3").is_err());
    }

    #[test]
    fn points_need_three_finite_numbers() {
        assert_eq!(parse_point("1, -2, 3.5").unwrap(), [1.0, -2.0, 3.5]);
        assert_eq!(parse_point("(1 2 3)").unwrap(), [1.0, 2.0, 3.0]);
        assert!(parse_point("1,2").unwrap_err().contains("three numbers"));
        assert!(parse_point("1,x,3").is_err());
        assert!(parse_point("1,inf,3").unwrap_err().contains("coordinate y"));
    }

    #[test]
    fn numbers_are_checked() {
        assert_eq!(parse_finite(" -0.5 ").unwrap(), -0.5);
        assert!(parse_finite("inf").unwrap_err().contains("not finite"));
        assert!(parse_finite("x").unwrap_err().contains("not a number"));
        assert_eq!(parse_non_negative("0").unwrap(), 0.0);
        assert!(parse_non_negative("-1e-9").is_err());
        assert!(parse_positive("0").is_err());
        assert_eq!(parse_positive("2.5").unwrap(), 2.5);
    }

    #[test]
    fn every_unit_has_an_argument() {
        for value in UnitArg::value_variants() {
            let name = value.to_possible_value().unwrap().get_name().to_string();
            assert_eq!(value.unit().symbol(), name);
        }
        assert_eq!(UnitArg::value_variants().len(), LengthUnit::ALL.len());
    }

    #[test]
    fn every_convention_has_an_argument() {
        for value in ConventionArg::value_variants() {
            let name = value.to_possible_value().unwrap().get_name().to_string();
            assert_eq!(value.convention().name(), name);
        }
        assert_eq!(
            ConventionArg::value_variants().len(),
            PoseConvention::ALL.len()
        );
    }
}
