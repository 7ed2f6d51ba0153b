//! The length unit of a command's data: `--unit`, a `# unit: ...` line in the
//! input, or neither ("input units"), and the warning for a unit that the
//! points' extent makes implausible.

use framereg::core::{LengthUnit, PointPair};

use super::csv_input::DeclaredUnit;
use super::error::{CliError, Location};

/// The unit of an input: `--unit` (`flag`) or the file's `# unit:` line
/// (`declared`), whichever is given.
///
/// # Errors
/// Both given and different: an input error naming the file's line.
pub fn resolve(
    flag: Option<LengthUnit>,
    declared: Option<DeclaredUnit>,
    file: &str,
) -> Result<Option<LengthUnit>, CliError> {
    match (flag, declared) {
        (Some(flag), Some(declared)) if flag != declared.unit => Err(CliError::input(
            Location::line(file, declared.line),
            format!(
                "the file declares `# unit: {}` but --unit {flag} was given; remove one or \
                 make them agree",
                declared.unit
            ),
        )),
        (Some(flag), _) => Ok(Some(flag)),
        (None, declared) => Ok(declared.map(|d| d.unit)),
    }
}

/// Decimals that show lengths in `unit` to the nanometre (6 in millimetres, 9
/// in metres, 3 in micrometres, 8 in inches); 6 when undeclared.
pub fn decimals(unit: Option<LengthUnit>) -> usize {
    match unit {
        Some(LengthUnit::Metre) => 9,
        Some(LengthUnit::Micrometre) => 3,
        Some(LengthUnit::Inch) => 8,
        Some(LengthUnit::Millimetre) | None => 6,
    }
}

/// The larger of the two frames' bounding-box diagonals.
pub fn extent(pairs: &[PointPair]) -> f64 {
    let diagonal = |points: &mut dyn Iterator<Item = [f64; 3]>| {
        let mut low = [f64::INFINITY; 3];
        let mut high = [f64::NEG_INFINITY; 3];
        for point in points {
            for axis in 0..3 {
                low[axis] = low[axis].min(point[axis]);
                high[axis] = high[axis].max(point[axis]);
            }
        }
        (0..3)
            .map(|axis| (high[axis] - low[axis]).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let source = diagonal(&mut pairs.iter().map(|p| p.source.coords.into()));
    let target = diagonal(&mut pairs.iter().map(|p| p.target.coords.into()));
    source.max(target)
}

/// A warning when the declared unit is implausible for the points' extent
/// (metre data labelled `mm` spans a "1.7 mm" cell); `None` when undeclared.
pub fn extent_warning(unit: Option<LengthUnit>, pairs: &[PointPair]) -> Option<String> {
    unit?
        .check_extent(extent(pairs))
        .map(|found| found.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flag_and_a_comment_must_agree() {
        let declared = Some(DeclaredUnit {
            unit: LengthUnit::Metre,
            line: 2,
        });
        assert_eq!(
            resolve(None, declared, "f").unwrap(),
            Some(LengthUnit::Metre)
        );
        assert_eq!(
            resolve(Some(LengthUnit::Metre), declared, "f").unwrap(),
            Some(LengthUnit::Metre)
        );
        assert_eq!(resolve(None, None, "f").unwrap(), None);
        let message = resolve(Some(LengthUnit::Millimetre), declared, "f")
            .unwrap_err()
            .to_string();
        assert!(
            message.starts_with("f, line 2: the file declares `# unit: m` but --unit mm"),
            "{message}"
        );
    }

    #[test]
    fn the_extent_is_the_larger_diagonal() {
        let pairs = [
            PointPair::from_arrays([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
            PointPair::from_arrays([0.3, 0.4, 0.0], [0.1, 0.0, 0.0]),
        ];
        assert_eq!(extent(&pairs), 0.5);
        assert!(extent_warning(None, &pairs).is_none());
        assert!(extent_warning(Some(LengthUnit::Millimetre), &pairs).is_some());
        assert!(extent_warning(Some(LengthUnit::Metre), &pairs).is_none());
    }
}
