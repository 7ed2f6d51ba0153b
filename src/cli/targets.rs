//! Target files for `framereg uncertainty`: columns `x,y,z` and an optional
//! `name`, points in the source frame.

use std::path::Path;

use framereg::core::Point3;

use super::csv_input::read_table;
use super::error::{CliError, Location};

/// The points where the error is predicted.
#[derive(Debug, Clone)]
pub struct Targets {
    /// In file order, in the source frame.
    pub points: Vec<Point3>,
    /// Their names (`name` column), or `None`.
    pub names: Option<Vec<String>>,
}

/// Reads a target file.
///
/// # Errors
/// An unreadable file, missing or unknown columns, no rows, a field that is not a
/// finite number (with its line and column).
pub fn read_targets(path: &Path) -> Result<Targets, CliError> {
    let table = read_table(path, "target")?;
    let header = Location::line(&table.file, table.header_line);
    let mut axes = [0; 3];
    for (slot, axis) in axes.iter_mut().zip(["x", "y", "z"]) {
        *slot = table.column_index(axis).ok_or_else(|| {
            CliError::input(
                header.clone(),
                format!(
                    "missing column {axis} (found {}); a target file has x,y,z and optionally name",
                    table.columns.join(",")
                ),
            )
        })?;
    }
    let name_column = table.column_index("name");
    if let Some((i, column)) = table
        .columns
        .iter()
        .enumerate()
        .find(|(i, _)| !axes.contains(i) && Some(*i) != name_column)
    {
        return Err(CliError::input(
            header,
            format!(
                "unknown column {column:?} (column {}); a target file has x,y,z and optionally name",
                i + 1
            ),
        ));
    }
    if table.rows.is_empty() {
        return Err(CliError::input(header, "no targets after the header"));
    }
    let mut points = Vec::with_capacity(table.rows.len());
    for (index, row) in table.rows.iter().enumerate() {
        let mut coordinates = [0.0; 3];
        for (value, &column) in coordinates.iter_mut().zip(&axes) {
            let text = &row.fields[column];
            let location =
                Location::field(&table.file, row.line, column + 1, &table.columns[column]);
            *value = text
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    CliError::input(
                        location,
                        format!("target {index} has {text:?}, which is not a finite number"),
                    )
                })?;
        }
        points.push(Point3::from(coordinates));
    }
    let names = name_column.map(|c| table.rows.iter().map(|r| r.fields[c].clone()).collect());
    Ok(Targets { points, names })
}
