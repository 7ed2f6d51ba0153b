//! The reader of the reference tables in `tests/data/`: comma-separated, a
//! header line naming the columns, `#` comment lines and blank lines skipped.
//! A malformed file is a test failure that names the file, the line and the
//! column, so a bad edit to a table is found at once.

use std::fmt::Debug;
use std::str::FromStr;

/// One table, parsed from the text of a file in `tests/data/`.
pub struct Table {
    file: &'static str,
    columns: Vec<&'static str>,
    rows: Vec<Row>,
}

/// One data line of a [`Table`], with where it came from.
pub struct Row {
    file: &'static str,
    line: usize,
    fields: Vec<(&'static str, &'static str)>,
}

impl Table {
    /// Parses `text`, the contents of `file` (named in failures).
    pub fn parse(file: &'static str, text: &'static str) -> Self {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(index, line)| (index + 1, line.trim_end_matches('\r')))
            .filter(|(_, line)| !line.trim().is_empty() && !line.starts_with('#'));
        let (_, header) = lines
            .next()
            .unwrap_or_else(|| panic!("{file}: no header line"));
        let columns: Vec<&'static str> = header.split(',').collect();
        let rows = lines
            .map(|(line, text)| {
                let values: Vec<&'static str> = text.split(',').collect();
                assert_eq!(
                    values.len(),
                    columns.len(),
                    "{file}:{line}: {} fields, the header has {}",
                    values.len(),
                    columns.len()
                );
                Row {
                    file,
                    line,
                    fields: columns.iter().copied().zip(values).collect(),
                }
            })
            .collect();
        Self {
            file,
            columns,
            rows,
        }
    }

    /// The data rows, in file order, after checking that there are `expected`
    /// of them (so that a lost line cannot silently shrink a test).
    pub fn rows(&self, expected: usize) -> &[Row] {
        assert_eq!(
            self.rows.len(),
            expected,
            "{}: {} data rows, expected {expected} (columns {:?})",
            self.file,
            self.rows.len(),
            self.columns
        );
        &self.rows
    }
}

impl Row {
    /// The raw text of `column`.
    pub fn text(&self, column: &str) -> &'static str {
        self.fields
            .iter()
            .find(|(name, _)| *name == column)
            .map(|(_, value)| *value)
            .unwrap_or_else(|| panic!("{}:{}: no column {column:?}", self.file, self.line))
    }

    /// `column` parsed as a `T`.
    pub fn get<T: FromStr>(&self, column: &str) -> T
    where
        T::Err: Debug,
    {
        let text = self.text(column);
        text.parse().unwrap_or_else(|error| {
            panic!(
                "{}:{}: column {column:?} (field {}): cannot parse {text:?}: {error:?}",
                self.file,
                self.line,
                self.column_number(column)
            )
        })
    }

    /// `column` as a space-separated list of numbers.
    pub fn values(&self, column: &str) -> Vec<f64> {
        self.text(column)
            .split_whitespace()
            .map(|value| {
                value.parse().unwrap_or_else(|error| {
                    panic!(
                        "{}:{}: column {column:?} (field {}): cannot parse {value:?}: {error:?}",
                        self.file,
                        self.line,
                        self.column_number(column)
                    )
                })
            })
            .collect()
    }

    /// Where the row came from, for failure messages (`file:line`).
    pub fn place(&self) -> String {
        format!("{}:{}", self.file, self.line)
    }

    fn column_number(&self, column: &str) -> usize {
        1 + self
            .fields
            .iter()
            .position(|(name, _)| *name == column)
            .unwrap_or(0)
    }
}

/// A table of `tests/data/`, by file name, read at compile time.
macro_rules! reference_table {
    ($file:literal) => {
        crate::reference_data::Table::parse(
            $file,
            include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/", $file)),
        )
    };
}
