//! CSV input with positions: every value remembers its line, and every error
//! names the file, the line and the column (number and header name).
//!
//! The format is plain comma-separated text: the first line that is neither
//! blank nor a comment is the header (column names, any order, matched without
//! regard to case); lines whose first non-blank character is `#` are comments;
//! blank lines are ignored; a field may be double-quoted (`"1.5"`, with `""` for a
//! literal quote); surrounding spaces are trimmed; a UTF-8 byte-order mark is
//! skipped; `\r\n` line ends are accepted. A comment `# unit: m` (anywhere)
//! declares the file's length unit ([`DeclaredUnit`]).
//!
//! The lines, comments, units and fields come from framereg's one CSV record
//! reader, [`framereg_acquire::csv_record`], which the pose, wrench and
//! trajectory formats of `framereg-acquire` read through too; this file adds
//! what a table of the command line needs (a header by name, the same field
//! count on every line, finite numbers) and the messages that name the file.
//!
//! Files are read line by line ([`TableStream`]): a pair file of millions of
//! lines never exists as one string, a line is at most
//! [`MAX_LINE_BYTES`](framereg_acquire::csv_record::MAX_LINE_BYTES) long, and
//! [`read_pairs`] stops at its `max_pairs` with an error saying so, so that
//! `/dev/zero` or an endless pipe is refused rather than filling the memory.
//! No line's text is kept: a pair is parsed from the reader's buffers.

use std::io::{BufRead, BufReader, Read};
use std::path::Path;

use framereg::core::PointPair;
pub use framereg_acquire::csv_record::DeclaredUnit;
use framereg_acquire::csv_record::{
    Record, RecordReader, Separator, declared_unit, find_column, first_repeated_column,
};

use super::error::{CliError, Location};
use super::progress::Progress;

/// The columns of a point-pair file, in the order of a [`PointPair`]'s six
/// coordinates.
pub const PAIR_COLUMNS: [&str; 6] = ["src_x", "src_y", "src_z", "dst_x", "dst_y", "dst_z"];
/// The optional weight column of a point-pair file.
pub const WEIGHT_COLUMN: &str = "weight";
/// The optional name column of a point-pair file (a station's or seat's name,
/// carried into every message about the pair).
pub const NAME_COLUMN: &str = "name";
/// The most pairs [`read_pairs`] reads unless told otherwise (`--max-pairs`):
/// ten million, about half a gigabyte of pairs.
pub const DEFAULT_MAX_PAIRS: usize = 10_000_000;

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
    /// The unit a `# unit: ...` comment declares.
    pub unit: Option<DeclaredUnit>,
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
    /// The pairs' names, when the file has a `name` column (an empty field is
    /// an unnamed pair).
    pub names: Option<Vec<String>>,
    /// The unit a `# unit: ...` comment declares.
    pub unit: Option<DeclaredUnit>,
}

impl PairsFile {
    /// "pair 4 (line 7)", or "pair 4 \"seat_3\" (line 7)" when the file names
    /// it: a pair named by its 0-based index, its name and its line.
    pub fn describe_pair(&self, index: usize) -> String {
        let name = self
            .name(index)
            .map_or_else(String::new, |name| format!(" {name:?}"));
        match self.lines.get(index) {
            Some(line) => format!("pair {index}{name} (line {line})"),
            None => format!("pair {index}{name}"),
        }
    }

    /// The name of pair `index`, when the file gives it one.
    pub fn name(&self, index: usize) -> Option<&str> {
        self.names
            .as_ref()
            .and_then(|names| names.get(index))
            .map(String::as_str)
            .filter(|name| !name.is_empty())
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

/// A read error of the record reader, located in `file`.
fn located(file: &str, error: &framereg_acquire::ParseError) -> CliError {
    CliError::parse(file, error)
}

/// A CSV table read one data line at a time: the header is read when the
/// stream opens, then [`TableStream::next_row`] (or, without copying the
/// fields, [`TableStream::next_record`]) gives each data line.
pub struct TableStream<R> {
    records: RecordReader<R>,
    file: String,
    row_name: String,
    /// 1-based line number of the header.
    pub header_line: usize,
    /// The column names as written (trimmed).
    pub columns: Vec<String>,
    rows: usize,
}

impl<R: BufRead> TableStream<R> {
    /// Reads up to and including the header; `row_name` is what a data row is
    /// called in messages, with its 0-based index ("pair" in a pairs file:
    /// "pair 2"); `expected` names the columns the caller wants, for the message
    /// when the first line holds numbers.
    ///
    /// # Errors
    /// No header line, an empty or duplicate column name, a header of numbers,
    /// a malformed quote, an unknown `# unit:`, or an unreadable line.
    pub fn open(
        file: &str,
        reader: R,
        row_name: &str,
        expected: Option<&str>,
    ) -> Result<Self, CliError> {
        let mut records = RecordReader::new(reader, Separator::Comma)
            .with_binary_guard()
            .with_unit_comments();
        let header = match records.next_record() {
            Ok(Some(header)) => {
                let columns: Vec<String> = header.fields().map(String::from).collect();
                check_header(file, header.line, &columns, expected)?;
                Some((header.line, columns))
            }
            Ok(None) => None,
            Err(error) => return Err(located(file, &error)),
        };
        let Some((header_line, columns)) = header else {
            let message = if records.comment_lines() > 0 {
                "the file has only comments and blank lines; expected a header line naming the \
                 columns"
            } else {
                "the file is empty; expected a header line naming the columns"
            };
            return Err(CliError::input(Location::file(file), message));
        };
        Ok(Self {
            records,
            file: file.to_string(),
            row_name: row_name.to_string(),
            header_line,
            columns,
            rows: 0,
        })
    }

    /// The unit the `# unit: ...` comments read so far declare.
    pub fn unit(&self) -> Option<DeclaredUnit> {
        self.records.declared_unit()
    }

    /// The next data line, borrowed from the reader's buffers, `None` at the
    /// end of the file.
    ///
    /// # Errors
    /// A malformed quote, a field count that differs from the header's, an
    /// unknown or contradictory `# unit:`, or an unreadable line.
    pub fn next_record(&mut self) -> Result<Option<Record<'_>>, CliError> {
        let record = match self.records.next_record() {
            Ok(Some(record)) => record,
            Ok(None) => return Ok(None),
            Err(error) => return Err(located(&self.file, &error)),
        };
        if record.len() != self.columns.len() {
            let hint = if record.len() == self.columns.len() + 1
                && record.field(record.len() - 1).is_empty()
            {
                " (a trailing comma?)"
            } else {
                ""
            };
            return Err(CliError::input(
                Location::line(&self.file, record.line),
                format!(
                    "{} {} has {} fields, but the header on line {} has {} columns{hint}",
                    self.row_name,
                    self.rows,
                    record.len(),
                    self.header_line,
                    self.columns.len()
                ),
            ));
        }
        self.rows += 1;
        Ok(Some(record))
    }

    /// The next data line with its fields copied, `None` at the end of the file.
    ///
    /// # Errors
    /// As [`next_record`](Self::next_record).
    pub fn next_row(&mut self) -> Result<Option<Row>, CliError> {
        Ok(self.next_record()?.map(|record| Row {
            line: record.line,
            fields: record.fields().map(String::from).collect(),
        }))
    }

    /// The rest of the table, every data line read.
    fn into_table(mut self) -> Result<Table, CliError> {
        let mut rows = Vec::new();
        while let Some(row) = self.next_row()? {
            rows.push(row);
        }
        let mut table = self.header_table();
        table.rows = rows;
        Ok(table)
    }

    /// The header as an empty [`Table`] (for the column look-ups and number
    /// parsing of a table).
    fn header_table(&self) -> Table {
        Table {
            file: self.file.clone(),
            header_line: self.header_line,
            columns: self.columns.clone(),
            rows: Vec::new(),
            unit: self.unit(),
        }
    }
}

/// Opens `path` (standard input for `-`) for reading line by line.
///
/// # Errors
/// A file that cannot be opened.
pub fn open_reader(path: &Path) -> Result<Box<dyn BufRead>, CliError> {
    if is_stdin(path) {
        Ok(Box::new(BufReader::new(std::io::stdin())))
    } else {
        let file = std::fs::File::open(path).map_err(|e| CliError::read(path, e))?;
        Ok(Box::new(BufReader::new(file)))
    }
}

/// Parses CSV text into a header and data rows; `row_name` is what a data row is
/// called in messages, with its 0-based index ("pair" in a pairs file: "pair 2").
///
/// # Errors
/// No header line, an empty or duplicate column name, a malformed quote, or a
/// data line whose field count differs from the header's.
pub fn parse_table(file: &str, text: &str, row_name: &str) -> Result<Table, CliError> {
    TableStream::open(file, text.as_bytes(), row_name, None)?.into_table()
}

/// Reads a CSV file (standard input for `-`) line by line into a header and
/// data rows; `row_name` as for [`parse_table`].
///
/// # Errors
/// As [`parse_table`], and an unreadable file.
pub fn read_table(path: &Path, row_name: &str) -> Result<Table, CliError> {
    TableStream::open(&display_name(path), open_reader(path)?, row_name, None)?.into_table()
}

/// The unit a `# unit: ...` comment in `text` declares (for the readers of
/// other formats, which skip comments themselves).
///
/// # Errors
/// An unknown unit, or two comments that contradict each other.
pub fn declared_unit_in_text(file: &str, text: &str) -> Result<Option<DeclaredUnit>, CliError> {
    declared_unit(text.as_bytes()).map_err(|error| located(file, &error))
}

fn check_header(
    file: &str,
    line: usize,
    fields: &[String],
    expected: Option<&str>,
) -> Result<(), CliError> {
    if fields.iter().all(|f| f.parse::<f64>().is_ok()) {
        let expected = expected.map_or_else(String::new, |columns| format!(" ({columns})"));
        return Err(CliError::input(
            Location::line(file, line),
            format!(
                "the first line holds numbers, not column names; the file needs a header line \
                 naming the columns{expected}"
            ),
        ));
    }
    if let Some(i) = fields.iter().position(String::is_empty) {
        return Err(CliError::input(
            Location::field(file, line, i + 1, ""),
            "empty column name in the header",
        ));
    }
    if let Some((j, i)) = first_repeated_column(fields) {
        return Err(CliError::input(
            Location::line(file, line),
            format!(
                "columns {} and {} are both named {:?}",
                j + 1,
                i + 1,
                fields[i]
            ),
        ));
    }
    Ok(())
}

impl Table {
    /// The 0-based index of the column named `name` (case-insensitive).
    pub fn column_index(&self, name: &str) -> Option<usize> {
        find_column(&self.columns, name)
    }

    /// Parses field `column` of `row` as a finite number; `what` names the row in
    /// the messages (e.g. "pair 4").
    ///
    /// # Errors
    /// An empty field, text that is not a number, or a non-finite number, at
    /// the field's location.
    pub fn number(&self, row: &Row, column: usize, what: &str) -> Result<f64, CliError> {
        self.number_in(row.line, column, &row.fields[column], || what.to_string())
    }

    /// Parses `text`, field `column` of line `line`, as a finite number; `what`
    /// names the row, and is called only for a message.
    fn number_in(
        &self,
        line: usize,
        column: usize,
        text: &str,
        what: impl Fn() -> String,
    ) -> Result<f64, CliError> {
        let location = || Location::field(&self.file, line, column + 1, &self.columns[column]);
        if text.is_empty() {
            return Err(CliError::input(
                location(),
                format!("{} has an empty field; expected a number", what()),
            ));
        }
        let value: f64 = text.parse().map_err(|_| {
            CliError::input(
                location(),
                format!("{} has {text:?}, which is not a number", what()),
            )
        })?;
        if !value.is_finite() {
            return Err(CliError::input(
                location(),
                format!(
                    "{} has the non-finite value {text:?}; every value must be finite",
                    what()
                ),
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

/// The header a pair file needs, for messages.
fn expected_pair_header() -> String {
    format!(
        "a pair file needs {} and optionally {WEIGHT_COLUMN} and {NAME_COLUMN}, in any order",
        PAIR_COLUMNS.join(",")
    )
}

/// Where a pair file's columns are (0-based).
#[derive(Debug, Clone, Copy)]
struct PairColumns {
    coordinates: [usize; 6],
    weight: Option<usize>,
    name: Option<usize>,
}

/// The pair columns of a header, by name in any order.
fn pair_columns(table: &Table) -> Result<PairColumns, CliError> {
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
                "missing column{plural} {} in the header (found {}); {}{}",
                missing.join(", "),
                table.columns.join(","),
                expected_pair_header(),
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
                && !c.eq_ignore_ascii_case(NAME_COLUMN)
        })
        .map(|(i, c)| format!("{c:?} (column {})", i + 1))
        .collect();
    if !unknown.is_empty() {
        let plural = if unknown.len() == 1 { "" } else { "s" };
        return Err(CliError::input(
            header,
            format!(
                "unknown column{plural} {}; a pair file has only {} and optionally \
                 {WEIGHT_COLUMN} and {NAME_COLUMN}",
                unknown.join(", "),
                PAIR_COLUMNS.join(",")
            ),
        ));
    }
    Ok(PairColumns {
        coordinates: PAIR_COLUMNS.map(|c| table.column_index(c).unwrap_or_default()),
        weight: table.column_index(WEIGHT_COLUMN),
        name: table.column_index(NAME_COLUMN),
    })
}

impl PairsFile {
    /// No pairs yet, with room for the columns a header has.
    fn empty(table: &Table, columns: PairColumns) -> Self {
        Self {
            file: table.file.clone(),
            pairs: Vec::new(),
            weights: columns.weight.map(|_| Vec::new()),
            lines: Vec::new(),
            weight_column: columns.weight.map(|c| (c + 1, table.columns[c].clone())),
            names: columns.name.map(|_| Vec::new()),
            unit: table.unit,
        }
    }

    /// Appends the pair of data line `line`, whose field `i` is `field(i)`.
    fn push<'f>(
        &mut self,
        table: &Table,
        columns: PairColumns,
        line: usize,
        field: impl Fn(usize) -> &'f str,
    ) -> Result<(), CliError> {
        let index = self.pairs.len();
        let what = || format!("pair {index}");
        let mut values = [0.0; 6];
        for (value, &column) in values.iter_mut().zip(&columns.coordinates) {
            *value = table.number_in(line, column, field(column), what)?;
        }
        if let (Some(column), Some(weights)) = (columns.weight, self.weights.as_mut()) {
            weights.push(table.number_in(line, column, field(column), what)?);
        }
        if let (Some(column), Some(names)) = (columns.name, self.names.as_mut()) {
            names.push(field(column).to_string());
        }
        self.pairs.push(PointPair::from_arrays(
            [values[0], values[1], values[2]],
            [values[3], values[4], values[5]],
        ));
        self.lines.push(line);
        Ok(())
    }
}

/// The error for a pair file with a header and no pairs.
fn no_pairs(table: &Table) -> CliError {
    CliError::input(
        Location::line(&table.file, table.header_line),
        "no point pairs after the header (only the header, comments or blank lines)",
    )
}

/// Reads a point-pair file (`-` for standard input) line by line, at most
/// `max_pairs` pairs.
///
/// # Errors
/// See [`pairs_from_table`] and [`TableStream`]; also unreadable files, and a
/// file with more than `max_pairs` pairs (naming the line where it goes on).
pub fn read_pairs(path: &Path, max_pairs: usize) -> Result<PairsFile, CliError> {
    let name = display_name(path);
    let expected = expected_pair_header();
    let mut stream = TableStream::open(&name, open_reader(path)?, "pair", Some(&expected))?;
    let table = stream.header_table();
    let columns = pair_columns(&table)?;
    let mut pairs = PairsFile::empty(&table, columns);
    let progress = Progress::start(format!("reading {name}:"), "pairs");
    while let Some(record) = stream.next_record()? {
        if pairs.pairs.len().is_multiple_of(65_536) {
            progress.set_position(pairs.pairs.len() as u64);
        }
        if pairs.pairs.len() >= max_pairs {
            return Err(CliError::input(
                Location::line(&name, record.line),
                format!(
                    "more than {max_pairs} pairs: the file goes on past the last one read; \
                     raise --max-pairs to read more"
                ),
            ));
        }
        pairs.push(&table, columns, record.line, |i| record.field(i))?;
    }
    if pairs.pairs.is_empty() {
        return Err(no_pairs(&table));
    }
    pairs.unit = stream.unit();
    Ok(pairs)
}

/// The point pairs of a parsed table (the reader's unit tests, and
/// `covariance_columns`, which takes its own columns off first; the command
/// line otherwise streams with [`read_pairs`]).
///
/// # Errors
/// A missing or unknown column, no data lines, a field that is not a finite number.
pub fn pairs_from_table(table: &Table) -> Result<PairsFile, CliError> {
    let columns = pair_columns(table)?;
    if table.rows.is_empty() {
        return Err(no_pairs(table));
    }
    let mut pairs = PairsFile::empty(table, columns);
    for row in &table.rows {
        pairs.push(table, columns, row.line, |i| row.fields[i].as_str())?;
    }
    Ok(pairs)
}

/// Reads one numeric column of a file (`-` for standard input): the column named
/// `column`, or the first column.
///
/// # Errors
/// An unknown column name, no data lines, a field that is not a finite number.
pub fn read_column(path: &Path, column: Option<&str>) -> Result<ColumnData, CliError> {
    column_from_table(&read_table(path, "value")?, column)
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
    use framereg::core::LengthUnit;

    fn table(text: &str) -> Result<Table, CliError> {
        parse_table("t.csv", text, "pair")
    }

    fn message(result: Result<impl std::fmt::Debug, CliError>) -> String {
        result.unwrap_err().to_string()
    }

    #[test]
    fn quoted_fields_and_bad_quotes_are_located() {
        let t = table("\"a,b\", c\n\" 1\",2\n").unwrap();
        assert_eq!(t.columns, ["a,b", "c"]);
        assert_eq!(t.rows[0].fields, [" 1", "2"]);
        let m = message(table("a,b\n1,\"2\n"));
        assert_eq!(
            m,
            "t.csv, line 2: field 2 has an opening quote but no closing quote"
        );
        let m = message(table("a,b\n\"1\"x,2\n"));
        assert_eq!(
            m,
            "t.csv, line 2: field 1: unexpected 'x' after the closing quote"
        );
    }

    #[test]
    fn the_limits_of_the_record_reader_name_the_file_and_line() {
        let zeros = std::io::repeat(0).take(4 << 16);
        let stream = TableStream::open("/dev/zero", std::io::BufReader::new(zeros), "pair", None);
        let m = message(stream.map(|_| ()));
        assert!(
            m.starts_with("/dev/zero, line 1: the line is longer than 65536 bytes"),
            "{m}"
        );
        let m = message(table("a\n1\0\n"));
        assert!(m.starts_with("t.csv, line 2: the line holds a NUL"), "{m}");
        let stream = TableStream::open("t", &b"a\n\xff\n"[..], "pair", None).unwrap();
        let mut stream = stream;
        let m = message(stream.next_row());
        assert!(m.starts_with("t, line 2: not valid UTF-8"), "{m}");
    }

    #[test]
    fn only_blank_lines_is_an_empty_file() {
        assert!(message(table("\n  \n")).contains("the file is empty"));
        assert!(message(table("\n# c\n")).contains("only comments and blank lines"));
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
    fn names_and_units_are_read() {
        let t = table(
            "# unit: m\nname,src_x,src_y,src_z,dst_x,dst_y,dst_z\nseat_1,1,2,3,4,5,6\n,1,2,3,4,5,6\n",
        )
        .unwrap();
        let pairs = pairs_from_table(&t).unwrap();
        assert_eq!(
            pairs.unit,
            Some(DeclaredUnit {
                unit: LengthUnit::Metre,
                line: 1
            })
        );
        assert_eq!(pairs.describe_pair(0), "pair 0 \"seat_1\" (line 3)");
        assert_eq!(pairs.describe_pair(1), "pair 1 (line 4)");
        let m = message(table("# unit: ft\na\n1\n"));
        assert!(
            m.starts_with("t.csv, line 1: # unit: unknown length unit \"ft\""),
            "{m}"
        );
        let m = message(table("# unit: m\na\n# UNIT: mm\n1\n"));
        assert!(
            m.starts_with("t.csv, line 3: `# unit: mm` contradicts `# unit: m` on line 1"),
            "{m}"
        );
        // An ordinary comment that mentions units is no declaration.
        assert_eq!(table("# units are mm\na\n1\n").unwrap().unit, None);
    }

    #[test]
    fn a_header_of_numbers_names_the_expected_columns() {
        let stream = TableStream::open(
            "t.csv",
            "1,2,3,4,5,6\n".as_bytes(),
            "pair",
            Some("src_x,..."),
        );
        let m = message(stream.map(|_| ()));
        assert!(m.contains("holds numbers, not column names"), "{m}");
        assert!(m.contains("(src_x,...)"), "{m}");
    }

    #[test]
    fn reads_named_or_first_column() {
        let t = table("a,b\n1,2\n3,4\n").unwrap();
        assert_eq!(column_from_table(&t, None).unwrap().values, [1.0, 3.0]);
        assert_eq!(column_from_table(&t, Some("B")).unwrap().values, [2.0, 4.0]);
        assert!(message(column_from_table(&t, Some("c"))).contains("no column named \"c\""));
    }
}
