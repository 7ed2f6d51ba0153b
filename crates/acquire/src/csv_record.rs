//! The one CSV record reader of framereg: point-pair files, robot poses, world
//! points, wrench streams, trajectories and sample columns are all read line by
//! line through [`RecordReader`], and every problem it finds is a
//! [`ParseError`] with its line (and field, where one field is to blame).
//!
//! What it does, the same for every format:
//!
//! - Lines are numbered from 1 as an editor shows them. A UTF-8 byte-order mark
//!   on the first line and `\r\n` line ends are stripped.
//! - A line is UTF-8 text. With [`RecordReader::with_binary_guard`] (for a file
//!   or pipe of unknown size), a line is also at most [`MAX_LINE_BYTES`] long
//!   and holds no NUL byte: binary data, `/dev/zero` or an endless pipe is
//!   refused with the line rather than read into memory. Without it (text
//!   already in memory), a NUL or a 10 MB field is an ordinary field that the
//!   format refuses with its column. The reader never holds more than one line.
//! - Blank lines and comments (first non-blank character `#`) are skipped. With
//!   [`RecordReader::with_unit_comments`], a comment `# unit: mm` (any case and
//!   spacing) declares the file's length unit ([`DeclaredUnit`]); an unknown
//!   unit, or two comments that disagree, is an error.
//! - Fields are separated by commas ([`Separator::Comma`]: each field trimmed; a
//!   field may be double-quoted, `"1,5"`, with `""` for a literal quote) or by
//!   runs of whitespace ([`Separator::Whitespace`], TUM and KITTI files).
//! - Columns are matched by header name without regard to ASCII case
//!   ([`find_column`], [`first_repeated_column`]); what a header must hold is
//!   each format's business.
//!
//! It allocates per reader, not per line: the line and its fields live in
//! buffers that the next line reuses, and a [`Record`] borrows them.
//!
//! The tokenizer is written here rather than taken from the `csv` crate
//! because that crate does not count comment lines in its record positions,
//! and a line number that is off by the number of comments is worse than none.
//!
//! ```
//! use framereg_acquire::csv_record::{RecordReader, Separator};
//! use framereg_core::LengthUnit;
//!
//! let text = "\u{feff}# unit: m\r\nx, \"y\" ,z\r\n\n# a comment\n1,2,3\n";
//! let mut reader = RecordReader::new(text.as_bytes(), Separator::Comma).with_unit_comments();
//! let header = reader.next_record()?.unwrap();
//! assert_eq!((header.line, header.fields().collect::<Vec<_>>()), (2, vec!["x", "y", "z"]));
//! let data = reader.next_record()?.unwrap();
//! assert_eq!((data.line, data.field(2)), (5, "3"));
//! assert!(reader.next_record()?.is_none());
//! assert_eq!(reader.declared_unit().map(|d| (d.unit, d.line)), Some((LengthUnit::Metre, 1)));
//! # Ok::<(), framereg_acquire::ParseError>(())
//! ```

use std::io::{BufRead, Read};

use framereg_core::LengthUnit;

use crate::error::{ParseError, ParseErrorKind};

/// The longest line read, in bytes (without its line end). A CSV line of point
/// pairs is under 200 bytes; a line past this is not a text table.
pub const MAX_LINE_BYTES: usize = 1 << 16;

/// How the fields of a line are separated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Separator {
    /// Commas, each field trimmed of surrounding whitespace; a field may be
    /// double-quoted.
    Comma,
    /// Runs of spaces or tabs (TUM and KITTI files); no quoting.
    Whitespace,
}

/// A length unit a file declares in a `# unit: ...` comment, with its line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DeclaredUnit {
    /// The unit.
    pub unit: LengthUnit,
    /// The 1-based line of the comment.
    pub line: usize,
}

/// One content line (neither blank nor a comment), borrowed from the reader
/// until the next line is read.
#[derive(Debug, Clone, Copy)]
pub struct Record<'a> {
    /// The 1-based line number.
    pub line: usize,
    text: &'a str,
    spans: &'a [(usize, usize)],
}

impl<'a> Record<'a> {
    /// How many fields the line has.
    pub fn len(&self) -> usize {
        self.spans.len()
    }

    /// Whether the line has no fields (never, for a content line: an empty
    /// line is skipped; kept for the `len` convention).
    pub fn is_empty(&self) -> bool {
        self.spans.is_empty()
    }

    /// Field `index` (0-based), trimmed and unquoted.
    ///
    /// # Panics
    /// When `index` is not below [`len`](Self::len), like a slice.
    pub fn field(&self, index: usize) -> &'a str {
        let (start, end) = self.spans[index];
        &self.text[start..end]
    }

    /// Every field in order.
    pub fn fields(&self) -> impl ExactSizeIterator<Item = &'a str> + '_ {
        self.spans
            .iter()
            .map(|&(start, end)| &self.text[start..end])
    }
}

/// Reads CSV (or whitespace-separated) records from `R` one line at a time.
pub struct RecordReader<R> {
    lines: LineReader<R>,
    separator: Separator,
    units: Option<UnitComments>,
    comments: usize,
    text: String,
    spans: Vec<(usize, usize)>,
}

impl<R: BufRead> RecordReader<R> {
    /// A reader of `reader` whose fields are separated by `separator`; `# unit:`
    /// comments are ordinary comments unless
    /// [`with_unit_comments`](Self::with_unit_comments) is asked for.
    ///
    /// ```
    /// use framereg_acquire::csv_record::{RecordReader, Separator};
    /// let mut reader = RecordReader::new("1.0  2.0\t3.0\n".as_bytes(), Separator::Whitespace);
    /// let record = reader.next_record()?.unwrap();
    /// assert_eq!(record.fields().collect::<Vec<_>>(), ["1.0", "2.0", "3.0"]);
    /// # Ok::<(), framereg_acquire::ParseError>(())
    /// ```
    pub fn new(reader: R, separator: Separator) -> Self {
        Self {
            lines: LineReader::new(reader),
            separator,
            units: None,
            comments: 0,
            text: String::new(),
            spans: Vec::new(),
        }
    }

    /// The same reader, refusing a line over [`MAX_LINE_BYTES`] (without
    /// reading past the limit) and a line with a NUL byte: for input of unknown
    /// size, such as a file named on the command line, a pipe or `/dev/zero`.
    ///
    /// ```
    /// use framereg_acquire::csv_record::{RecordReader, Separator};
    /// let mut reader = RecordReader::new("a\nb\0\n".as_bytes(), Separator::Comma)
    ///     .with_binary_guard();
    /// reader.next_record()?;
    /// let error = reader.next_record().unwrap_err();
    /// assert_eq!(error.to_string(), "line 2: the line holds a NUL byte; this is binary data, not a text table");
    /// # Ok::<(), framereg_acquire::ParseError>(())
    /// ```
    #[must_use]
    pub fn with_binary_guard(mut self) -> Self {
        self.lines.guard = true;
        self
    }

    /// The same reader, reading `# unit: ...` comments as the file's length
    /// unit ([`declared_unit`](Self::declared_unit)).
    ///
    /// ```
    /// use framereg_acquire::csv_record::{RecordReader, Separator};
    /// let mut reader = RecordReader::new("# unit: ft\n1\n".as_bytes(), Separator::Comma)
    ///     .with_unit_comments();
    /// let error = reader.next_record().unwrap_err();
    /// assert_eq!(error.to_string(), "line 1: # unit: unknown length unit \"ft\"; expected mm, m, um or in");
    /// ```
    #[must_use]
    pub fn with_unit_comments(mut self) -> Self {
        self.units = Some(UnitComments::default());
        self
    }

    /// The unit the `# unit:` comments read so far declare (always `None`
    /// without [`with_unit_comments`](Self::with_unit_comments)).
    pub fn declared_unit(&self) -> Option<DeclaredUnit> {
        self.units.as_ref().and_then(|units| units.declared)
    }

    /// How many comment lines were skipped so far (to tell a file of
    /// comments from an empty one).
    pub fn comment_lines(&self) -> usize {
        self.comments
    }

    /// The next content line, `None` at the end of the input.
    ///
    /// # Errors
    /// A [`ParseError`] at the line: a read error, text that is not UTF-8, a
    /// malformed quote, (with the binary guard) a line over [`MAX_LINE_BYTES`]
    /// or a NUL byte, or (with unit comments) an unknown or contradictory
    /// `# unit:`.
    pub fn next_record(&mut self) -> Result<Option<Record<'_>>, ParseError> {
        while let Some((line, text)) = self.lines.next_line()? {
            let trimmed = text.trim_start();
            if trimmed.is_empty() {
                continue;
            }
            if trimmed.starts_with('#') {
                self.comments += 1;
                if let Some(units) = &mut self.units {
                    units.read(line, trimmed)?;
                }
                continue;
            }
            split(text, self.separator, &mut self.text, &mut self.spans)
                .map_err(|kind| ParseError::at_line(line, kind))?;
            return Ok(Some(Record {
                line,
                text: &self.text,
                spans: &self.spans,
            }));
        }
        Ok(None)
    }
}

/// The unit that the `# unit:` comments of `reader` declare, every other line
/// skipped unread (for formats whose own reader does not look at comments; the
/// lines are read without the binary guard, as that reader reads them).
///
/// ```
/// use framereg_acquire::csv_record::declared_unit;
/// use framereg_core::LengthUnit;
/// let found = declared_unit("0 1 2 3\n# Unit: MM\n".as_bytes())?.unwrap();
/// assert_eq!((found.unit, found.line), (LengthUnit::Millimetre, 2));
/// let error = declared_unit("# unit: m\n# unit: mm\n".as_bytes()).unwrap_err();
/// assert_eq!(error.to_string(), "line 2: `# unit: mm` contradicts `# unit: m` on line 1");
/// # Ok::<(), framereg_acquire::ParseError>(())
/// ```
///
/// # Errors
/// As [`RecordReader::next_record`] for the lines themselves, and an unknown or
/// contradictory unit.
pub fn declared_unit(reader: impl BufRead) -> Result<Option<DeclaredUnit>, ParseError> {
    let mut lines = LineReader::new(reader);
    let mut units = UnitComments::default();
    while let Some((line, text)) = lines.next_line()? {
        let trimmed = text.trim_start();
        if trimmed.starts_with('#') {
            units.read(line, trimmed)?;
        }
    }
    Ok(units.declared)
}

/// The 0-based position of the column named `name` (ignoring ASCII case).
///
/// ```
/// use framereg_acquire::csv_record::find_column;
/// assert_eq!(find_column(&["id", "SRC_X"], "src_x"), Some(1));
/// assert_eq!(find_column(&["id"], "x"), None);
/// ```
pub fn find_column<S: AsRef<str>>(columns: &[S], name: &str) -> Option<usize> {
    columns
        .iter()
        .position(|column| column.as_ref().eq_ignore_ascii_case(name))
}

/// The first column whose name (ignoring ASCII case) an earlier column already
/// has: `(earlier, later)`, 0-based.
///
/// ```
/// use framereg_acquire::csv_record::first_repeated_column;
/// assert_eq!(first_repeated_column(&["x", "y", "X"]), Some((0, 2)));
/// assert_eq!(first_repeated_column(&["x", "y"]), None);
/// ```
pub fn first_repeated_column<S: AsRef<str>>(columns: &[S]) -> Option<(usize, usize)> {
    (1..columns.len()).find_map(|later| {
        find_column(&columns[..later], columns[later].as_ref()).map(|earlier| (earlier, later))
    })
}

/// Lines of a reader, numbered from 1 (with bounded memory when guarded).
struct LineReader<R> {
    reader: R,
    line: usize,
    buffer: Vec<u8>,
    /// Whether long lines and NUL bytes are refused.
    guard: bool,
}

impl<R: BufRead> LineReader<R> {
    fn new(reader: R) -> Self {
        Self {
            reader,
            line: 0,
            buffer: Vec::new(),
            guard: false,
        }
    }

    /// The next line without its line end (and, on line 1, without a
    /// byte-order mark), `None` at the end.
    fn next_line(&mut self) -> Result<Option<(usize, &str)>, ParseError> {
        self.buffer.clear();
        let limit = if self.guard {
            MAX_LINE_BYTES as u64 + 2
        } else {
            u64::MAX
        };
        let read = (&mut self.reader)
            .take(limit)
            .read_until(b'\n', &mut self.buffer)
            .map_err(|error| {
                ParseError::whole(ParseErrorKind::Unreadable {
                    line: self.line + 1,
                    message: error.to_string(),
                })
            })?;
        if read == 0 {
            return Ok(None);
        }
        self.line += 1;
        let line = self.line;
        if self.buffer.last() == Some(&b'\n') {
            self.buffer.pop();
            if self.buffer.last() == Some(&b'\r') {
                self.buffer.pop();
            }
        }
        if self.guard && self.buffer.len() > MAX_LINE_BYTES {
            return Err(ParseError::at_line(
                line,
                ParseErrorKind::LineTooLong {
                    limit: MAX_LINE_BYTES,
                },
            ));
        }
        if self.guard && self.buffer.contains(&0) {
            return Err(ParseError::at_line(line, ParseErrorKind::NulByte));
        }
        let mut bytes = self.buffer.as_slice();
        if line == 1 {
            bytes = bytes.strip_prefix("\u{feff}".as_bytes()).unwrap_or(bytes);
        }
        let text = std::str::from_utf8(bytes)
            .map_err(|_| ParseError::at_line(line, ParseErrorKind::NotUtf8))?;
        Ok(Some((line, text)))
    }
}

/// The `# unit:` comments seen so far.
#[derive(Debug, Default)]
struct UnitComments {
    declared: Option<DeclaredUnit>,
}

impl UnitComments {
    /// Reads one comment line (`#` first); only `# unit: ...` declares.
    fn read(&mut self, line: usize, comment: &str) -> Result<(), ParseError> {
        let Some(unit) = unit_comment(comment)
            .map_err(|text| ParseError::at_line(line, ParseErrorKind::UnknownUnit { text }))?
        else {
            return Ok(());
        };
        match self.declared {
            Some(first) if first.unit != unit => Err(ParseError::at_line(
                line,
                ParseErrorKind::ContradictoryUnit {
                    unit,
                    first: first.unit,
                    first_line: first.line,
                },
            )),
            Some(_) => Ok(()),
            None => {
                self.declared = Some(DeclaredUnit { unit, line });
                Ok(())
            }
        }
    }
}

/// The unit a comment declares (`# unit: m`, any case and spacing), `None` for
/// another comment, the unit's text when framereg does not know it.
fn unit_comment(comment: &str) -> Result<Option<LengthUnit>, String> {
    let Some(comment) = comment.trim_start().strip_prefix('#') else {
        return Ok(None);
    };
    let comment = comment.trim();
    match comment.get(..5) {
        Some(key) if key.eq_ignore_ascii_case("unit:") => comment[5..]
            .parse::<LengthUnit>()
            .map(Some)
            .map_err(|unknown| unknown.0),
        _ => Ok(None),
    }
}

/// Splits `line` into fields: their text goes to `text` (unquoted and
/// trimmed), their byte ranges in it to `spans`.
fn split(
    line: &str,
    separator: Separator,
    text: &mut String,
    spans: &mut Vec<(usize, usize)>,
) -> Result<(), ParseErrorKind> {
    text.clear();
    spans.clear();
    match separator {
        Separator::Whitespace => {
            text.push_str(line);
            let base = text.as_ptr() as usize;
            spans.extend(text.split_whitespace().map(|field| {
                let start = field.as_ptr() as usize - base;
                (start, start + field.len())
            }));
            Ok(())
        }
        Separator::Comma => split_comma(line, text, spans),
    }
}

/// [`split`] for comma-separated fields, with double quotes.
fn split_comma(
    line: &str,
    text: &mut String,
    spans: &mut Vec<(usize, usize)>,
) -> Result<(), ParseErrorKind> {
    let mut chars = line.chars().peekable();
    loop {
        while chars.peek().is_some_and(|c| c.is_whitespace()) {
            chars.next();
        }
        let start = text.len();
        let field = spans.len() + 1;
        if chars.peek() == Some(&'"') {
            chars.next();
            loop {
                match chars.next() {
                    Some('"') if chars.peek() == Some(&'"') => {
                        chars.next();
                        text.push('"');
                    }
                    Some('"') => break,
                    Some(c) => text.push(c),
                    None => return Err(ParseErrorKind::UnclosedQuote { field }),
                }
            }
            spans.push((start, text.len()));
            while chars.peek().is_some_and(|c| c.is_whitespace()) {
                chars.next();
            }
            match chars.next() {
                None => return Ok(()),
                Some(',') => {}
                Some(found) => return Err(ParseErrorKind::TextAfterQuote { field, found }),
            }
        } else {
            let mut ended = true;
            for c in chars.by_ref() {
                if c == ',' {
                    ended = false;
                    break;
                }
                text.push(c);
            }
            let kept = text[start..].trim_end().len();
            text.truncate(start + kept);
            spans.push((start, text.len()));
            if ended {
                return Ok(());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn records(text: &[u8], separator: Separator) -> Result<Vec<(usize, Vec<String>)>, ParseError> {
        read(RecordReader::new(text, separator))
    }

    fn guarded(text: &[u8]) -> Result<Vec<(usize, Vec<String>)>, ParseError> {
        read(RecordReader::new(text, Separator::Comma).with_binary_guard())
    }

    fn read(mut reader: RecordReader<&[u8]>) -> Result<Vec<(usize, Vec<String>)>, ParseError> {
        let mut out = Vec::new();
        while let Some(record) = reader.next_record()? {
            out.push((record.line, record.fields().map(String::from).collect()));
        }
        Ok(out)
    }

    fn fields(line: &str) -> Result<Vec<String>, ParseErrorKind> {
        let (mut text, mut spans) = (String::new(), Vec::new());
        split_comma(line, &mut text, &mut spans)?;
        Ok(spans
            .iter()
            .map(|&(start, end)| text[start..end].to_string())
            .collect())
    }

    #[test]
    fn splits_quoted_and_trimmed_fields() {
        assert_eq!(
            fields(" a , \"b,c\" ,\"d\"\"e\"").unwrap(),
            ["a", "b,c", "d\"e"]
        );
        assert_eq!(fields("1,,2").unwrap(), ["1", "", "2"]);
        assert_eq!(fields("1,").unwrap(), ["1", ""]);
        assert_eq!(fields("a\"b, c").unwrap(), ["a\"b", "c"]);
        assert_eq!(
            fields("\"open").unwrap_err(),
            ParseErrorKind::UnclosedQuote { field: 1 }
        );
        assert_eq!(
            fields("x,\"a\"b").unwrap_err(),
            ParseErrorKind::TextAfterQuote {
                field: 2,
                found: 'b'
            }
        );
    }

    #[test]
    fn comments_blank_lines_and_line_ends_keep_line_numbers() {
        let got = records(
            b"\xef\xbb\xbf# c\r\n\n a,b\r\n  # mid\n1,2\n\n3,4",
            Separator::Comma,
        )
        .unwrap();
        let lines: Vec<usize> = got.iter().map(|(line, _)| *line).collect();
        assert_eq!(lines, [3, 5, 7]);
        assert_eq!(got[0].1, ["a", "b"]);
        assert_eq!(got[2].1, ["3", "4"]);
        let got = records(b"0.5 1 \t2\n", Separator::Whitespace).unwrap();
        assert_eq!(got[0].1, ["0.5", "1", "2"]);
    }

    #[test]
    fn endless_and_binary_lines_are_refused_with_their_line() {
        let zeros = std::io::repeat(0).take(10 * MAX_LINE_BYTES as u64);
        let mut reader =
            RecordReader::new(std::io::BufReader::new(zeros), Separator::Comma).with_binary_guard();
        let error = reader.next_record().unwrap_err();
        assert_eq!(error.line, Some(1));
        assert!(
            error
                .to_string()
                .starts_with("line 1: the line is longer than 65536 bytes"),
            "{error}"
        );
        let error = guarded(b"a\nb\0\n").unwrap_err();
        assert_eq!((error.line, error.kind), (Some(2), ParseErrorKind::NulByte));
        let error = guarded(b"a\n\xff\n").unwrap_err();
        assert_eq!((error.line, error.kind), (Some(2), ParseErrorKind::NotUtf8));
        let error = records(b"a\n\xff\n", Separator::Comma).unwrap_err();
        assert_eq!((error.line, error.kind), (Some(2), ParseErrorKind::NotUtf8));
        // A line of exactly the limit is read.
        let mut long = vec![b'1'; MAX_LINE_BYTES];
        long.extend_from_slice(b"\r\n");
        assert_eq!(guarded(&long).unwrap().len(), 1);
        // Unguarded (text in memory), a NUL and a long line are fields.
        long.extend_from_slice(b"2\0,3\n");
        let got = records(&long, Separator::Comma).unwrap();
        assert_eq!(got[1].1, ["2\0", "3"]);
        let mut longer = vec![b'7'; 3 * MAX_LINE_BYTES];
        longer.push(b'\n');
        assert_eq!(
            records(&longer, Separator::Comma).unwrap()[0].1[0].len(),
            3 * MAX_LINE_BYTES
        );
    }

    #[test]
    fn unit_comments_are_read_only_when_asked_for() {
        let text = "# unit: ft\n1\n";
        assert_eq!(records(text.as_bytes(), Separator::Comma).unwrap().len(), 1);
        let mut reader = RecordReader::new(text.as_bytes(), Separator::Comma).with_unit_comments();
        let error = reader.next_record().unwrap_err();
        assert_eq!(
            (error.line, error.kind),
            (
                Some(1),
                ParseErrorKind::UnknownUnit {
                    text: "ft".to_string()
                }
            )
        );
        let text = "# UNIT:   um\nx\n#unit: micron\n1\n# units are mm\n";
        let mut reader = RecordReader::new(text.as_bytes(), Separator::Comma).with_unit_comments();
        while reader.next_record().unwrap().is_some() {}
        assert_eq!(
            reader.declared_unit(),
            Some(DeclaredUnit {
                unit: LengthUnit::Micrometre,
                line: 1
            })
        );
        assert_eq!(declared_unit("# units are mm\n".as_bytes()).unwrap(), None);
    }

    #[test]
    fn columns_are_found_by_name_without_case() {
        assert_eq!(find_column(&["a", "B"], "b"), Some(1));
        assert_eq!(
            first_repeated_column(&["a", "b", "c", "B", "A"]),
            Some((1, 3))
        );
        assert_eq!(first_repeated_column::<&str>(&[]), None);
    }
}
