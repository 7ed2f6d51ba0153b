//! CSV input with positions: every value remembers its line, and every error
//! names the file, the line and the column (number and header name).
//!
//! The format is plain comma-separated text: the first line that is neither
//! blank nor a comment is the header (column names, any order, matched without
//! regard to case); lines whose first non-blank character is `#` are comments;
//! blank lines are ignored; a field may be double-quoted (`"1.5"`, with `""` for a
//! literal quote); surrounding spaces are trimmed; a UTF-8 byte-order mark is
//! skipped; `\r\n` line ends are accepted.
//!
//! The tokenizer is written here rather than taken from the `csv` crate because
//! the crate does not count comment lines in its record positions, and a line
//! number that is off by the number of comments is worse than none.

use std::io::Read;
use std::path::Path;

use framereg::core::PointPair;

use super::error::{CliError, Location};

/// The columns of a point-pair file, in the order of a [`PointPair`]'s six
/// coordinates.
pub const PAIR_COLUMNS: [&str; 6] = ["src_x", "src_y", "src_z", "dst_x", "dst_y", "dst_z"];
/// The optional weight column of a point-pair file.
pub const WEIGHT_COLUMN: &str = "weight";

/// One data line of a table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// 1-based line number in the file.
    pub line: usize,
    /// The fields, trimmed and unquoted.
    pub fields: Vec<String>,
}

/// A parsed CSV file: the header and the data lines, with their line numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The file's display name.
    pub file: String,
    /// 1-based line number of the header.
    pub header_line: usize,
    /// The column names as written (trimmed).
    pub columns: Vec<String>,
    /// The data lines in file order.
    pub rows: Vec<Row>,
}

/// Point pairs read from a file, with the line each came from.
#[derive(Debug, Clone, PartialEq)]
pub struct PairsFile {
    /// The file's display name.
    pub file: String,
    /// The pairs in file order (source = `src_*`, target = `dst_*`).
    pub pairs: Vec<PointPair>,
    /// The weights, when the file has a `weight` column.
    pub weights: Option<Vec<f64>>,
    /// `lines[i]` is the 1-based line of pair `i`.
    pub lines: Vec<usize>,
    /// The 1-based column number and the header name of the weight column.
    pub weight_column: Option<(usize, String)>,
}

impl PairsFile {
    /// "pair 4 (line 7)": a pair named by its 0-based index and its line.
    pub fn describe_pair(&self, index: usize) -> String {
        match self.lines.get(index) {
            Some(line) => format!("pair {index} (line {line})"),
            None => format!("pair {index}"),
        }
    }
}

/// One numeric column read from a file.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnData {
    /// The file's display name.
    pub file: String,
    /// The column's name as written in the header.
    pub column: String,
    /// The values in file order.
    pub values: Vec<f64>,
}

/// The name shown for `path` in messages (`<stdin>` for `-`).
pub fn display_name(path: &Path) -> String {
    if is_stdin(path) {
        "<stdin>".to_string()
    } else {
        path.display().to_string()
    }
}

/// Whether `path` means standard input.
pub fn is_stdin(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Reads a whole text file (or standard input for `-`) as UTF-8, without a
/// byte-order mark.
///
/// # Errors
/// An unreadable file, or text that is not UTF-8 (naming the line).
pub fn read_text(path: &Path) -> Result<String, CliError> {
    let mut bytes = Vec::new();
    if is_stdin(path) {
        std::io::stdin()
            .lock()
            .read_to_end(&mut bytes)
            .map_err(|e| CliError::read(path, e))?;
    } else {
        bytes = std::fs::read(path).map_err(|e| CliError::read(path, e))?;
    }
    let name = display_name(path);
    let text = String::from_utf8(bytes).map_err(|error| {
        let bad = error.utf8_error().valid_up_to();
        let line = error.as_bytes()[..bad]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        CliError::input(Location::line(&name, line), "not valid UTF-8 text")
    })?;
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_string(),
        None => text,
    })
}

/// Splits one line into trimmed, unquoted fields.
fn split_fields(line: &str) -> Result<Vec<String>, String> {
    let mut fields = Vec::new();
    let mut chars = line.chars().peekable();
    loop {
        while chars.peek().is_some_and(|c| c.is_whitespace()) {
            chars.next();
        }
        let mut field = String::new();
        if chars.peek() == Some(&'"') {
            chars.next();
            loop {
                match chars.next() {
                    Some('"') if chars.peek() == Some(&'"') => {
                        chars.next();
                        field.push('"');
                    }
                    Some('"') => break,
                    Some(c) => field.push(c),
                    None => {
                        return Err(format!(
                            "field {} has an opening quote but no closing quote",
                            fields.len() + 1
                        ));
                    }
                }
            }
            while chars.peek().is_some_and(|c| c.is_whitespace()) {
                chars.next();
            }
            match chars.next() {
                None => {
                    fields.push(field);
                    return Ok(fields);
                }
                Some(',') => fields.push(field),
                Some(c) => {
                    return Err(format!(
                        "field {}: unexpected {c:?} after the closing quote",
                        fields.len() + 1
                    ));
                }
            }
        } else {
            let mut ended = true;
            for c in chars.by_ref() {
                if c == ',' {
                    ended = false;
                    break;
                }
                field.push(c);
            }
            fields.push(field.trim().to_string());
            if ended {
                return Ok(fields);
            }
        }
    }
}

/// Whether a line is blank or a comment.
fn is_skipped(line: &str) -> bool {
    let trimmed = line.trim_start();
    trimmed.is_empty() || trimmed.starts_with('#')
}

/// Parses CSV text into a header and data rows; `row_name` is what a data row is
/// called in messages, with its 0-based index ("pair" in a pairs file: "pair 2").
///
/// # Errors
/// No header line, an empty or duplicate column name, a malformed quote, or a
/// data line whose field count differs from the header's.
pub fn parse_table(file: &str, text: &str, row_name: &str) -> Result<Table, CliError> {
    let mut header: Option<(usize, Vec<String>)> = None;
    let mut rows = Vec::new();
    for (index, raw) in text.split('\n').enumerate() {
        let line_number = index + 1;
        let line = raw.strip_suffix('\r').unwrap_or(raw);
        if is_skipped(line) {
            continue;
        }
        let fields = split_fields(line)
            .map_err(|message| CliError::input(Location::line(file, line_number), message))?;
        match &header {
            None => {
                check_header(file, line_number, &fields)?;
                header = Some((line_number, fields));
            }
            Some((header_line, columns)) => {
                if fields.len() != columns.len() {
                    let hint = if fields.len() == columns.len() + 1
                        && fields.last().is_some_and(|f| f.is_empty())
                    {
                        " (a trailing comma?)"
                    } else {
                        ""
                    };
                    return Err(CliError::input(
                        Location::line(file, line_number),
                        format!(
                            "{row_name} {} has {} fields, but the header on line {header_line} \
                             has {} columns{hint}",
                            rows.len(),
                            fields.len(),
                            columns.len()
                        ),
                    ));
                }
                rows.push(Row {
                    line: line_number,
                    fields,
                });
            }
        }
    }
    let Some((header_line, columns)) = header else {
        let message = if text.trim().is_empty() {
            "the file is empty; expected a header line naming the columns"
        } else {
            "the file has only comments and blank lines; expected a header line naming the \
             columns"
        };
        return Err(CliError::input(Location::file(file), message));
    };
    Ok(Table {
        file: file.to_string(),
        header_line,
        columns,
        rows,
    })
}

fn check_header(file: &str, line: usize, fields: &[String]) -> Result<(), CliError> {
    if fields.iter().all(|f| f.parse::<f64>().is_ok()) {
        return Err(CliError::input(
            Location::line(file, line),
            "the first line holds numbers, not column names; the file needs a header line \
             naming the columns",
        ));
    }
    for (i, name) in fields.iter().enumerate() {
        if name.is_empty() {
            return Err(CliError::input(
                Location::field(file, line, i + 1, ""),
                "empty column name in the header",
            ));
        }
        if let Some(j) = fields[..i]
            .iter()
            .position(|other| other.eq_ignore_ascii_case(name))
        {
            return Err(CliError::input(
                Location::line(file, line),
                format!("columns {} and {} are both named {name:?}", j + 1, i + 1),
            ));
        }
    }
    Ok(())
}

impl Table {
    /// The 0-based index of the column named `name` (case-insensitive).
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns
            .iter()
            .position(|c| c.eq_ignore_ascii_case(name))
    }

    /// Parses field `column` of `row` as a finite number; `what` names the row in
    /// the messages (e.g. "pair 4").
    fn number(&self, row: &Row, column: usize, what: &str) -> Result<f64, CliError> {
        let text = &row.fields[column];
        let location = Location::field(&self.file, row.line, column + 1, &self.columns[column]);
        if text.is_empty() {
            return Err(CliError::input(
                location,
                format!("{what} has an empty field; expected a number"),
            ));
        }
        let value: f64 = text.parse().map_err(|_| {
            CliError::input(
                location.clone(),
                format!("{what} has {text:?}, which is not a number"),
            )
        })?;
        if !value.is_finite() {
            return Err(CliError::input(
                location,
                format!("{what} has the non-finite value {text:?}; every value must be finite"),
            ));
        }
        Ok(value)
    }
}

/// A hint when a one-column header looks like another separator was used.
fn separator_hint(table: &Table) -> String {
    let [only] = &table.columns[..] else {
        return String::new();
    };
    match [';', '\t', '|'].into_iter().find(|c| only.contains(*c)) {
        Some(separator) => format!(
            " (the header seems to be separated by {separator:?}; framereg reads \
             comma-separated values)"
        ),
        None => String::new(),
    }
}

/// Reads a point-pair file (`-` for standard input).
///
/// # Errors
/// See [`pairs_from_table`] and [`parse_table`]; also unreadable files.
pub fn read_pairs(path: &Path) -> Result<PairsFile, CliError> {
    let name = display_name(path);
    let text = read_text(path)?;
    pairs_from_table(&parse_table(&name, &text, "pair")?)
}

/// The point pairs of a parsed table.
///
/// # Errors
/// A missing or unknown column, no data lines, a field that is not a finite number.
pub fn pairs_from_table(table: &Table) -> Result<PairsFile, CliError> {
    let header = Location::line(&table.file, table.header_line);
    let missing: Vec<&str> = PAIR_COLUMNS
        .iter()
        .copied()
        .filter(|c| table.column_index(c).is_none())
        .collect();
    if !missing.is_empty() {
        let plural = if missing.len() == 1 { "" } else { "s" };
        return Err(CliError::input(
            header,
            format!(
                "missing column{plural} {} in the header (found {}); a pair file needs {} and \
                 optionally {WEIGHT_COLUMN}{}",
                missing.join(", "),
                table.columns.join(","),
                PAIR_COLUMNS.join(","),
                separator_hint(table)
            ),
        ));
    }
    let unknown: Vec<String> = table
        .columns
        .iter()
        .enumerate()
        .filter(|(_, c)| {
            !PAIR_COLUMNS.iter().any(|k| k.eq_ignore_ascii_case(c))
                && !c.eq_ignore_ascii_case(WEIGHT_COLUMN)
        })
        .map(|(i, c)| format!("{c:?} (column {})", i + 1))
        .collect();
    if !unknown.is_empty() {
        let plural = if unknown.len() == 1 { "" } else { "s" };
        return Err(CliError::input(
            header,
            format!(
                "unknown column{plural} {}; a pair file has only {} and optionally \
                 {WEIGHT_COLUMN}",
                unknown.join(", "),
                PAIR_COLUMNS.join(",")
            ),
        ));
    }
    if table.rows.is_empty() {
        return Err(CliError::input(
            header,
            "no point pairs after the header (only the header, comments or blank lines)",
        ));
    }
    let coordinate_columns = PAIR_COLUMNS.map(|c| table.column_index(c).unwrap_or_default());
    let weight_column = table.column_index(WEIGHT_COLUMN);
    let mut pairs = Vec::with_capacity(table.rows.len());
    let mut weights = weight_column.map(|_| Vec::with_capacity(table.rows.len()));
    let mut lines = Vec::with_capacity(table.rows.len());
    for (index, row) in table.rows.iter().enumerate() {
        let what = format!("pair {index}");
        let mut values = [0.0; 6];
        for (value, &column) in values.iter_mut().zip(&coordinate_columns) {
            *value = table.number(row, column, &what)?;
        }
        pairs.push(PointPair::from_arrays(
            [values[0], values[1], values[2]],
            [values[3], values[4], values[5]],
        ));
        if let (Some(column), Some(weights)) = (weight_column, weights.as_mut()) {
            weights.push(table.number(row, column, &what)?);
        }
        lines.push(row.line);
    }
    Ok(PairsFile {
        file: table.file.clone(),
        pairs,
        weights,
        lines,
        weight_column: weight_column.map(|c| (c + 1, table.columns[c].clone())),
    })
}

/// Reads one numeric column of a file (`-` for standard input): the column named
/// `column`, or the first column.
///
/// # Errors
/// An unknown column name, no data lines, a field that is not a finite number.
pub fn read_column(path: &Path, column: Option<&str>) -> Result<ColumnData, CliError> {
    let name = display_name(path);
    let text = read_text(path)?;
    column_from_table(&parse_table(&name, &text, "value")?, column)
}

/// One numeric column of a parsed table (the first when `column` is `None`).
///
/// # Errors
/// An unknown column name, no data lines, a field that is not a finite number.
pub fn column_from_table(table: &Table, column: Option<&str>) -> Result<ColumnData, CliError> {
    let header = Location::line(&table.file, table.header_line);
    let index = match column {
        None => 0,
        Some(name) => table.column_index(name).ok_or_else(|| {
            CliError::input(
                header.clone(),
                format!(
                    "no column named {name:?}; the columns are {}{}",
                    table.columns.join(","),
                    separator_hint(table)
                ),
            )
        })?,
    };
    if table.rows.is_empty() {
        return Err(CliError::input(
            header,
            "no data after the header (only the header, comments or blank lines)",
        ));
    }
    let values = table
        .rows
        .iter()
        .enumerate()
        .map(|(value, row)| table.number(row, index, &format!("value {value}")))
        .collect::<Result<Vec<f64>, CliError>>()?;
    Ok(ColumnData {
        file: table.file.clone(),
        column: table.columns[index].clone(),
        values,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> Result<Table, CliError> {
        parse_table("t.csv", text, "pair")
    }

    fn message(result: Result<impl std::fmt::Debug, CliError>) -> String {
        result.unwrap_err().to_string()
    }

    #[test]
    fn splits_quoted_and_trimmed_fields() {
        assert_eq!(
            split_fields(" a , \"b,c\" ,\"d\"\"e\"").unwrap(),
            ["a", "b,c", "d\"e"]
        );
        assert_eq!(split_fields("1,,2").unwrap(), ["1", "", "2"]);
        assert_eq!(split_fields("1,").unwrap(), ["1", ""]);
        assert!(split_fields("\"open").is_err());
        assert!(split_fields("\"a\"b").is_err());
    }

    #[test]
    fn comments_and_blank_lines_keep_line_numbers() {
        let t = table("# c\n\nsrc_x,y\r\n# mid\n1,2\n\n3,4\n").unwrap();
        assert_eq!(t.header_line, 3);
        assert_eq!(t.rows.iter().map(|r| r.line).collect::<Vec<_>>(), [5, 7]);
    }

    #[test]
    fn pairs_in_any_column_order_with_weights() {
        let t = table("weight,dst_z,dst_y,dst_x,src_z,src_y,src_x\n2,6,5,4,3,2,1\n").unwrap();
        let pairs = pairs_from_table(&t).unwrap();
        assert_eq!(
            pairs.pairs[0],
            PointPair::from_arrays([1.0, 2.0, 3.0], [4.0, 5.0, 6.0])
        );
        assert_eq!(pairs.weights, Some(vec![2.0]));
        assert_eq!(pairs.lines, [2]);
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let header = "src_x,src_y,src_z,dst_x,dst_y,dst_z\n";
        let m = message(pairs_from_table(
            &table(&format!("{header}1,2,x,4,5,6\n")).unwrap(),
        ));
        assert_eq!(
            m,
            "t.csv, line 2, column 3 (src_z): pair 0 has \"x\", which is not a number"
        );
        let m = message(pairs_from_table(
            &table(&format!("{header}1,2,3,4,nan,6\n")).unwrap(),
        ));
        assert!(
            m.starts_with("t.csv, line 2, column 5 (dst_y): pair 0"),
            "{m}"
        );
        let m = message(table(&format!("{header}1,2,3,4,5\n")));
        assert!(m.starts_with("t.csv, line 2: pair 0 has 5 fields"), "{m}");
        let m = message(table(&format!("{header}1,2,3,4,5,6,\n")));
        assert!(m.contains("trailing comma"), "{m}");
        let m = message(pairs_from_table(
            &table("src_x,src_y,src_z,dst_x\n1,2,3,4\n").unwrap(),
        ));
        assert!(m.contains("missing columns dst_y, dst_z"), "{m}");
        let m = message(pairs_from_table(
            &table("src_x;src_y;src_z\n1;2;3\n").unwrap(),
        ));
        assert!(m.contains("separated by ';'"), "{m}");
        let m = message(pairs_from_table(
            &table(&format!("{}\n", header.trim())).unwrap(),
        ));
        assert!(m.contains("no point pairs"), "{m}");
        let m = message(table(""));
        assert!(m.contains("empty"), "{m}");
        let m = message(table("1,2,3\n"));
        assert!(m.contains("header"), "{m}");
        let m = message(table("a,A\n"));
        assert!(m.contains("both named"), "{m}");
        let m = message(pairs_from_table(
            &table("src_x,src_y,src_z,dst_x,dst_y,dst_z,temp\n1,2,3,4,5,6,7\n").unwrap(),
        ));
        assert!(m.contains("unknown column \"temp\" (column 7)"), "{m}");
    }

    #[test]
    fn reads_named_or_first_column() {
        let t = table("a,b\n1,2\n3,4\n").unwrap();
        assert_eq!(column_from_table(&t, None).unwrap().values, [1.0, 3.0]);
        assert_eq!(column_from_table(&t, Some("B")).unwrap().values, [2.0, 4.0]);
        assert!(message(column_from_table(&t, Some("c"))).contains("no column named \"c\""));
    }
}
