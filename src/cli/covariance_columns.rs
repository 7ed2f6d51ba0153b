//! Pair files with per-point covariance columns: `src_cxx,src_cxy,src_cxz,
//! src_cyy,src_cyz,src_czz` (the source point's covariance, in the source frame)
//! and/or the same with `dst_` (the target point's, in the target frame), in the
//! file's unit squared. The pairs themselves (and their names, weights and
//! unit) are read by the ordinary reader ([`pairs_from_table`]); this file only
//! takes the covariance columns off first.

use std::path::Path;

use framereg::core::{Frame, Matrix3};
use framereg::uncertainty::{PointCovariance, UncertaintyError};

use super::csv_input::{PairsFile, Row, Table, pairs_from_table, read_table};
use super::error::{CliError, Location};

/// The six upper-triangle entries of a covariance, in the column order above.
const ENTRIES: [&str; 6] = ["cxx", "cxy", "cxz", "cyy", "cyz", "czz"];

/// A pair file and its per-point covariances, when it has them.
#[derive(Debug, Clone)]
pub struct PairsWithCovariances {
    /// The pairs, weights and lines.
    pub input: PairsFile,
    /// One per pair, when the file has `src_c..` and/or `dst_c..` columns.
    pub covariances: Option<Vec<PointCovariance>>,
    /// One per pair, when the file has a `name` column (the reader's).
    pub names: Option<Vec<String>>,
}

impl PairsWithCovariances {
    /// "pair 4 \"st5\" (line 7)": the pair by index, name and line.
    pub fn describe_pair(&self, index: usize) -> String {
        self.input.describe_pair(index)
    }
}

/// The covariance column names of a frame's prefix (`src` or `dst`).
fn column_names(prefix: &str) -> [String; 6] {
    ENTRIES.map(|entry| format!("{prefix}_{entry}"))
}

/// Reads a pair file (`-` for standard input) that may carry covariance columns.
///
/// # Errors
/// What [`pairs_from_table`] refuses; a frame with some but not all six
/// covariance columns; a field that is not a finite number; a covariance that is
/// not positive semi-definite (with its line and columns).
pub fn read_pairs_with_covariances(path: &Path) -> Result<PairsWithCovariances, CliError> {
    let table = read_table(path, "pair")?;
    let source = frame_columns(&table, "src")?;
    let target = frame_columns(&table, "dst")?;
    let covariance_columns: Vec<usize> = source.iter().chain(&target).flatten().copied().collect();
    let pairs_table = Table {
        file: table.file.clone(),
        unit: table.unit,
        header_line: table.header_line,
        columns: keep(&table.columns, &covariance_columns),
        rows: table
            .rows
            .iter()
            .map(|row| Row {
                line: row.line,
                fields: keep(&row.fields, &covariance_columns),
            })
            .collect(),
    };
    let input = pairs_from_table(&pairs_table)?;
    let names = input.names.clone();
    if source.is_none() && target.is_none() {
        return Ok(PairsWithCovariances {
            input,
            covariances: None,
            names,
        });
    }
    let mut covariances = Vec::with_capacity(table.rows.len());
    for (index, row) in table.rows.iter().enumerate() {
        let source_matrix = matrix(&table, row, index, source.as_ref())?;
        let target_matrix = matrix(&table, row, index, target.as_ref())?;
        let covariance = PointCovariance::new(index, source_matrix, target_matrix)
            .map_err(|e| explain(&e, &table, row))?;
        covariances.push(covariance);
    }
    Ok(PairsWithCovariances {
        input,
        covariances: Some(covariances),
        names,
    })
}

/// `items` without the positions in `dropped`.
fn keep(items: &[String], dropped: &[usize]) -> Vec<String> {
    items
        .iter()
        .enumerate()
        .filter(|(i, _)| !dropped.contains(i))
        .map(|(_, item)| item.clone())
        .collect()
}

/// The 0-based columns of a frame's six covariance entries, `None` when the file
/// has none of them.
fn frame_columns(table: &Table, prefix: &str) -> Result<Option<[usize; 6]>, CliError> {
    let names = column_names(prefix);
    let found: Vec<Option<usize>> = names.iter().map(|n| table.column_index(n)).collect();
    if found.iter().all(Option::is_none) {
        return Ok(None);
    }
    let missing: Vec<&str> = names
        .iter()
        .zip(&found)
        .filter(|(_, f)| f.is_none())
        .map(|(n, _)| n.as_str())
        .collect();
    if !missing.is_empty() {
        return Err(CliError::input(
            Location::line(&table.file, table.header_line),
            format!(
                "the {prefix} covariance needs all six columns {}; missing {}",
                names.join(","),
                missing.join(", ")
            ),
        ));
    }
    let mut columns = [0; 6];
    for (slot, column) in columns.iter_mut().zip(found) {
        *slot = column.unwrap_or_default();
    }
    Ok(Some(columns))
}

/// The symmetric 3×3 matrix of a row's six entries (zero without columns).
fn matrix(
    table: &Table,
    row: &Row,
    index: usize,
    columns: Option<&[usize; 6]>,
) -> Result<Matrix3, CliError> {
    let Some(columns) = columns else {
        return Ok(Matrix3::zeros());
    };
    let mut values = [0.0; 6];
    for (value, &column) in values.iter_mut().zip(columns) {
        let text = &row.fields[column];
        let location = Location::field(&table.file, row.line, column + 1, &table.columns[column]);
        let parsed: f64 = text.parse().map_err(|_| {
            CliError::input(
                location.clone(),
                format!("pair {index} has {text:?}, which is not a number"),
            )
        })?;
        if !parsed.is_finite() {
            return Err(CliError::input(
                location,
                format!("pair {index} has the non-finite value {text:?}"),
            ));
        }
        *value = parsed;
    }
    let [xx, xy, xz, yy, yz, zz] = values;
    Ok(Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz))
}

/// A refused covariance at its line, naming its columns.
fn explain(error: &UncertaintyError, table: &Table, row: &Row) -> CliError {
    let location = Location::line(&table.file, row.line);
    match error {
        UncertaintyError::NotPositiveSemiDefinite { frame, .. }
        | UncertaintyError::NonFiniteCovariance { frame, .. } => {
            let prefix = match frame {
                Frame::Source => "src",
                Frame::Target => "dst",
            };
            CliError::input(
                location,
                format!("{error} (columns {})", column_names(prefix).join(",")),
            )
        }
        other => CliError::input(location, other.to_string()),
    }
}
