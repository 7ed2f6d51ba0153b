//! The point-pair CSV that `framereg register` reads, as `pairs` and
//! `associate` write it: an optional `# unit: ...` line, the header (with a
//! `name` column first when the pairs are named), and one line per pair with
//! every number in its shortest round-trip form, so reading it back gives the
//! same bits.

use std::fmt::Write as _;

use framereg::core::{LengthUnit, PointPair};

use super::csv_input::{NAME_COLUMN, PAIR_COLUMNS};

/// A name as a CSV field: quoted when it holds a comma, a quote or surrounding
/// spaces (which the reader would otherwise split or trim).
fn field(name: &str) -> String {
    if name.contains([',', '"']) || name.trim() != name {
        format!("\"{}\"", name.replace('"', "\"\""))
    } else {
        name.to_string()
    }
}

/// The CSV of `pairs`, named by `names` (one per pair) when given, declaring
/// `unit` when given.
pub fn named_pairs_csv(
    pairs: &[PointPair],
    names: Option<&[String]>,
    unit: Option<LengthUnit>,
) -> String {
    let mut out = String::new();
    if let Some(unit) = unit {
        // Writing to a String cannot fail.
        let _ = writeln!(out, "# unit: {unit}");
    }
    if names.is_some() {
        out.push_str(NAME_COLUMN);
        out.push(',');
    }
    out.push_str(&PAIR_COLUMNS.join(","));
    out.push('\n');
    for (index, pair) in pairs.iter().enumerate() {
        if let Some(names) = names {
            out.push_str(&field(names.get(index).map_or("", String::as_str)));
            out.push(',');
        }
        let (s, t) = (pair.source, pair.target);
        let _ = writeln!(out, "{},{},{},{},{},{}", s.x, s.y, s.z, t.x, t.y, t.z);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::csv_input::{pairs_from_table, parse_table};

    #[test]
    fn named_pairs_read_back_with_their_names_and_unit() {
        let pairs = [
            PointPair::from_arrays([0.1, 0.2, 0.3], [1.0, 2.0, 3.0]),
            PointPair::from_arrays([4.0, 5.0, 6.0], [7.0, 8.0, 9.0]),
        ];
        let names = ["seat, left".to_string(), "1311868164.3632".to_string()];
        let text = named_pairs_csv(&pairs, Some(&names), Some(LengthUnit::Metre));
        assert!(text.starts_with("# unit: m\nname,src_x,"), "{text}");
        let back = pairs_from_table(&parse_table("t", &text, "pair").unwrap()).unwrap();
        assert_eq!(back.pairs, pairs);
        assert_eq!(back.names.as_deref(), Some(&names[..]));
        assert_eq!(back.unit.map(|u| u.unit), Some(LengthUnit::Metre));
        let plain = named_pairs_csv(&pairs, None, None);
        assert!(
            plain.starts_with("src_x,src_y,src_z,dst_x,dst_y,dst_z\n0.1,"),
            "{plain}"
        );
    }
}
