//! Lines of a text file read one at a time with bounded memory: a line longer
//! than [`MAX_LINE_BYTES`] (binary data such as `/dev/zero`, which has no line
//! end at all) is an error naming its line, not an unbounded allocation.

use std::io::{BufRead, Read};

use super::error::{CliError, Location};

/// The longest line read, in bytes (without its line end). A CSV line of point
/// pairs is under 200 bytes; a line past this is not a text table.
pub const MAX_LINE_BYTES: usize = 1 << 16;

/// Reads `reader` line by line, numbering the lines from 1, stripping `\r\n`
/// or `\n` and a UTF-8 byte-order mark at the start.
pub struct LineReader<R> {
    reader: R,
    file: String,
    line: usize,
    buffer: Vec<u8>,
}

impl<R: BufRead> LineReader<R> {
    /// A reader of `reader`, named `file` in messages.
    pub fn new(file: &str, reader: R) -> Self {
        Self {
            reader,
            file: file.to_string(),
            line: 0,
            buffer: Vec::new(),
        }
    }

    /// The next line and its 1-based number, `None` at the end.
    ///
    /// # Errors
    /// A read error, a line over [`MAX_LINE_BYTES`], a NUL byte (binary data),
    /// or text that is not UTF-8; each naming the line.
    pub fn next_line(&mut self) -> Result<Option<(usize, String)>, CliError> {
        self.buffer.clear();
        let limit = MAX_LINE_BYTES as u64 + 2;
        let read = (&mut self.reader)
            .take(limit)
            .read_until(b'\n', &mut self.buffer)
            .map_err(|e| {
                CliError::input(
                    Location::file(&self.file),
                    format!("cannot read line {}: {e}", self.line + 1),
                )
            })?;
        if read == 0 {
            return Ok(None);
        }
        self.line += 1;
        let location = Location::line(&self.file, self.line);
        if self.buffer.last() == Some(&b'\n') {
            self.buffer.pop();
            if self.buffer.last() == Some(&b'\r') {
                self.buffer.pop();
            }
        }
        if self.buffer.len() > MAX_LINE_BYTES {
            return Err(CliError::input(
                location,
                format!(
                    "the line is longer than {MAX_LINE_BYTES} bytes; this is not a text table \
                     (binary data, or a device such as /dev/zero?)"
                ),
            ));
        }
        if self.buffer.contains(&0) {
            return Err(CliError::input(
                location,
                "the line holds a NUL byte; this is binary data, not a text table",
            ));
        }
        let mut bytes = self.buffer.as_slice();
        if self.line == 1 {
            bytes = bytes.strip_prefix("\u{feff}".as_bytes()).unwrap_or(bytes);
        }
        let text = std::str::from_utf8(bytes)
            .map_err(|_| CliError::input(location, "not valid UTF-8 text"))?;
        Ok(Some((self.line, text.to_string())))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(bytes: &[u8]) -> Result<Vec<(usize, String)>, CliError> {
        let mut reader = LineReader::new("t", bytes);
        let mut out = Vec::new();
        while let Some(line) = reader.next_line()? {
            out.push(line);
        }
        Ok(out)
    }

    #[test]
    fn line_ends_and_byte_order_mark_are_stripped() {
        let got = lines("\u{feff}a,b\r\n\nc".as_bytes()).unwrap();
        assert_eq!(
            got,
            [(1, "a,b".into()), (2, String::new()), (3, "c".into())]
        );
    }

    #[test]
    fn endless_and_binary_lines_are_refused_with_their_line() {
        let zeros = std::io::repeat(0).take(10 * MAX_LINE_BYTES as u64);
        let mut reader = LineReader::new("/dev/zero", std::io::BufReader::new(zeros));
        let message = reader.next_line().unwrap_err().to_string();
        assert!(
            message.starts_with("/dev/zero, line 1: the line is longer"),
            "{message}"
        );
        let message = lines(b"a\nb\0\n").unwrap_err().to_string();
        assert!(
            message.starts_with("t, line 2: the line holds a NUL"),
            "{message}"
        );
        let message = lines(b"a\n\xff\n").unwrap_err().to_string();
        assert!(
            message.starts_with("t, line 2: not valid UTF-8"),
            "{message}"
        );
    }
}
