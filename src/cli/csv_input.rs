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
//! Files are read line by line ([`TableStream`], [`LineReader`]): a pair file
//! of millions of lines never exists as one string, a line is at most
//! [`MAX_LINE_BYTES`](super::line_reader::MAX_LINE_BYTES) long, and
//! [`read_pairs`] stops at its `max_pairs` with an error saying so, so that
//! `/dev/zero` or an endless pipe is refused rather than filling the memory.
//!
//! The tokenizer is written here rather than taken from the `csv` crate because
//! the crate does not count comment lines in its record positions, and a line
//! number that is off by the number of comments is worse than none.

use std::io::{BufRead, BufReader, Read};
use std::path::Path;

use framereg::core::{LengthUnit, PointPair};

use super::error::{CliError, Location};
use super::line_reader::LineReader;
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

/// A length unit a file declares in a `# unit: ...` comment, with its line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DeclaredUnit {
    /// The unit.
    pub unit: LengthUnit,
    /// The 1-based line of the comment.
    pub line: usize,
}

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

/// The unit a comment line declares (`# unit: m`, any case and spacing), if
/// it is one; an error for a unit framereg does not know.
fn unit_comment(
    file: &str,
    line_number: usize,
    line: &str,
) -> Result<Option<LengthUnit>, CliError> {
    let Some(comment) = line.trim_start().strip_prefix('#') else {
        return Ok(None);
    };
    let comment = comment.trim();
    let Some(key) = comment.get(..5) else {
        return Ok(None);
    };
    if !key.eq_ignore_ascii_case("unit:") {
        return Ok(None);
    }
    comment[5..]
        .parse::<LengthUnit>()
        .map(Some)
        .map_err(|e| CliError::input(Location::line(file, line_number), format!("# unit: {e}")))
}

/// A CSV table read one data line at a time: the header is read when the
/// stream opens, then [`TableStream::next_row`] gives each data line.
pub struct TableStream<R> {
    lines: LineReader<R>,
    file: String,
    row_name: String,
    /// 1-based line number of the header.
    pub header_line: usize,
    /// The column names as written (trimmed).
    pub columns: Vec<String>,
    /// The unit a `# unit: ...` comment declares (those read so far).
    pub unit: Option<DeclaredUnit>,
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
        let mut stream = Self {
            lines: LineReader::new(file, reader),
            file: file.to_string(),
            row_name: row_name.to_string(),
            header_line: 0,
            columns: Vec::new(),
            unit: None,
            rows: 0,
        };
        let mut saw_text = false;
        while let Some((line_number, line)) = stream.lines.next_line()? {
            saw_text |= !line.trim().is_empty();
            if stream.skipped(line_number, &line)? {
                continue;
            }
            let fields = split_fields(&line)
                .map_err(|message| CliError::input(Location::line(file, line_number), message))?;
            check_header(file, line_number, &fields, expected)?;
            stream.header_line = line_number;
            stream.columns = fields;
            return Ok(stream);
        }
        let message = if saw_text {
            "the file has only comments and blank lines; expected a header line naming the \
             columns"
        } else {
            "the file is empty; expected a header line naming the columns"
        };
        Err(CliError::input(Location::file(file), message))
    }

    /// Whether a line is blank or a comment; records a `# unit:` comment.
    fn skipped(&mut self, line_number: usize, line: &str) -> Result<bool, CliError> {
        if !is_skipped(line) {
            return Ok(false);
        }
        if let Some(unit) = unit_comment(&self.file, line_number, line)? {
            match self.unit {
                Some(first) if first.unit != unit => {
                    return Err(CliError::input(
                        Location::line(&self.file, line_number),
                        format!(
                            "`# unit: {unit}` contradicts `# unit: {}` on line {}",
                            first.unit, first.line
                        ),
                    ));
                }
                Some(_) => {}
                None => {
                    self.unit = Some(DeclaredUnit {
                        unit,
                        line: line_number,
                    });
                }
            }
        }
        Ok(true)
    }

    /// The next data line, `None` at the end of the file.
    ///
    /// # Errors
    /// A malformed quote, a field count that differs from the header's, an
    /// unknown or contradictory `# unit:`, or an unreadable line.
    pub fn next_row(&mut self) -> Result<Option<Row>, CliError> {
        while let Some((line_number, line)) = self.lines.next_line()? {
            if self.skipped(line_number, &line)? {
                continue;
            }
            let fields = split_fields(&line).map_err(|message| {
                CliError::input(Location::line(&self.file, line_number), message)
            })?;
            if fields.len() != self.columns.len() {
                let hint = if fields.len() == self.columns.len() + 1
                    && fields.last().is_some_and(|f| f.is_empty())
                {
                    " (a trailing comma?)"
                } else {
                    ""
                };
                return Err(CliError::input(
                    Location::line(&self.file, line_number),
                    format!(
                        "{} {} has {} fields, but the header on line {} has {} columns{hint}",
                        self.row_name,
                        self.rows,
                        fields.len(),
                        self.header_line,
                        self.columns.len()
                    ),
                ));
            }
            self.rows += 1;
            return Ok(Some(Row {
                line: line_number,
                fields,
            }));
        }
        Ok(None)
    }

    /// The header as an empty [`Table`] (for the column look-ups and number
    /// parsing of a table).
    fn header_table(&self) -> Table {
        Table {
            file: self.file.clone(),
            header_line: self.header_line,
            columns: self.columns.clone(),
            rows: Vec::new(),
            unit: self.unit,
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
    let mut stream = TableStream::open(file, text.as_bytes(), row_name, None)?;
    let mut rows = Vec::new();
    while let Some(row) = stream.next_row()? {
        rows.push(row);
    }
    let mut table = stream.header_table();
    table.rows = rows;
    Ok(table)
}

/// The unit a `# unit: ...` comment in `text` declares (for the readers of
/// other formats, which skip comments themselves).
///
/// # Errors
/// An unknown unit, or two comments that contradict each other.
pub fn declared_unit_in_text(file: &str, text: &str) -> Result<Option<DeclaredUnit>, CliError> {
    let mut found: Option<DeclaredUnit> = None;
    for (index, line) in text.lines().enumerate() {
        if let Some(unit) = unit_comment(file, index + 1, line)? {
            match found {
                Some(first) if first.unit != unit => {
                    return Err(CliError::input(
                        Location::line(file, index + 1),
                        format!(
                            "`# unit: {unit}` contradicts `# unit: {}` on line {}",
                            first.unit, first.line
                        ),
                    ));
                }
                Some(_) => {}
                None => {
                    found = Some(DeclaredUnit {
                        unit,
                        line: index + 1,
                    })
                }
            }
        }
    }
    Ok(found)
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
    ///
    /// # Errors
    /// An empty field, text that is not a number, or a non-finite number, at
    /// the field's location.
    pub fn number(&self, row: &Row, column: usize, what: &str) -> Result<f64, CliError> {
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

    /// Appends the pair of one data line.
    fn push(&mut self, table: &Table, columns: PairColumns, row: &Row) -> Result<(), CliError> {
        let what = format!("pair {}", self.pairs.len());
        let mut values = [0.0; 6];
        for (value, &column) in values.iter_mut().zip(&columns.coordinates) {
            *value = table.number(row, column, &what)?;
        }
        if let (Some(column), Some(weights)) = (columns.weight, self.weights.as_mut()) {
            weights.push(table.number(row, column, &what)?);
        }
        if let (Some(column), Some(names)) = (columns.name, self.names.as_mut()) {
            names.push(row.fields[column].clone());
        }
        self.pairs.push(PointPair::from_arrays(
            [values[0], values[1], values[2]],
            [values[3], values[4], values[5]],
        ));
        self.lines.push(row.line);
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
    while let Some(row) = stream.next_row()? {
        if pairs.pairs.len().is_multiple_of(65_536) {
            progress.set_position(pairs.pairs.len() as u64);
        }
        if pairs.pairs.len() >= max_pairs {
            return Err(CliError::input(
                Location::line(&name, row.line),
                format!(
                    "more than {max_pairs} pairs: the file goes on past the last one read; \
                     raise --max-pairs to read more"
                ),
            ));
        }
        pairs.push(&table, columns, &row)?;
    }
    if pairs.pairs.is_empty() {
        return Err(no_pairs(&table));
    }
    pairs.unit = stream.unit;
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
        pairs.push(table, columns, row)?;
    }
    Ok(pairs)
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
