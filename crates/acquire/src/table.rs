//! The numeric-record layer behind every text format of the crate (private):
//! records with an optional header and an optional leading id column, with the
//! line and column of every problem. The lines, comments and fields come from
//! the one CSV record reader, [`crate::csv_record`].
//!
//! Rules, the same for every format:
//!
//! - What [`crate::csv_record`] does: lines numbered from 1 as an editor shows
//!   them; a UTF-8 byte-order mark, `\r\n` line ends, blank lines and comment
//!   lines (first non-blank character `#`) skipped; a line of at most
//!   [`MAX_LINE_BYTES`](crate::csv_record::MAX_LINE_BYTES), without NUL bytes.
//! - Fields are separated by commas (each field trimmed, double quotes
//!   allowed) or by runs of whitespace, as the format says.
//! - If the format allows a header, the first content line is a header when
//!   none of its fields is a number. A header that names every expected column
//!   (ignoring ASCII case) selects the columns by name, in any order, and a
//!   column named `id` is the id (other columns are ignored). A header that
//!   names none of them (an `id` column aside) is a label and the columns are taken by
//!   position. A header that names some expected columns but not all, or one
//!   twice, is an error listing the expected columns: read by position, a header
//!   such as `time,fx,fy,fz,my,mx,mz` would swap two columns silently.
//! - Without a header by name the first data line fixes the layout: the
//!   expected number of fields, or one more when ids are allowed (the first
//!   field is then the id). Every later line must have the same count.
//! - Every value must parse as a finite `f64`.

pub(crate) use crate::csv_record::Separator;
use crate::csv_record::{RecordReader, find_column};
use crate::error::{ParseError, ParseErrorKind};

/// What a format expects.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Spec<'a> {
    /// The value columns, in the order the format lists them.
    pub names: &'a [&'a str],
    /// Other spellings of the same columns, in the same order, that a header
    /// may use instead (FANUC's `X,Y,Z,W,P,R` for `x,y,z,roll,pitch,yaw`).
    pub aliases: &'a [&'a [&'a str]],
    /// Whether a leading id column is accepted.
    pub allow_id: bool,
    /// Whether a header line is accepted.
    pub allow_header: bool,
    /// The separator.
    pub separator: Separator,
}

/// One data line.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Record {
    /// 1-based line number.
    pub line: usize,
    /// The id, when the layout has an id column.
    pub id: Option<String>,
    /// The values in [`Spec::names`] order.
    pub values: Vec<f64>,
    /// 1-based column of each value (for errors found after parsing).
    pub columns: Vec<usize>,
}

/// Where each value comes from.
struct Layout {
    /// Fields a line must have.
    field_count: usize,
    /// 0-based position of the id field.
    id: Option<usize>,
    /// 0-based position of each value, in [`Spec::names`] order.
    values: Vec<usize>,
    /// Name of every field (for errors), by position.
    names: Vec<String>,
}

/// Reads every data line of `text`.
pub(crate) fn read(text: &str, spec: &Spec<'_>) -> Result<Vec<Record>, ParseError> {
    let mut layout: Option<Layout> = None;
    let mut records = Vec::new();
    let mut reader = RecordReader::new(text.as_bytes(), spec.separator);
    while let Some(record) = reader.next_record()? {
        let line = record.line;
        let fields: Vec<&str> = record.fields().collect();
        let layout = match &layout {
            Some(layout) => layout,
            None => {
                if spec.allow_header && fields.iter().all(|f| parse_number(f).is_err()) {
                    layout = Some(header_layout(line, &fields, spec)?);
                    continue;
                }
                layout.insert(data_layout(line, fields.len(), spec)?)
            }
        };
        if fields.len() != layout.field_count {
            let column = fields.len().min(layout.field_count) + 1;
            // The layout is fixed by now: every line needs its field count.
            let kind = ParseErrorKind::WrongFieldCount {
                expected: layout.field_count,
                id_allowed: false,
                got: fields.len(),
            };
            let name = layout
                .names
                .get(column - 1)
                .map(String::as_str)
                .unwrap_or("");
            return Err(ParseError::at_field(line, column, name, kind));
        }
        let mut values = Vec::with_capacity(layout.values.len());
        let mut columns = Vec::with_capacity(layout.values.len());
        for &position in &layout.values {
            let field = fields[position];
            let value = parse_number(field).map_err(|kind| {
                ParseError::at_field(line, position + 1, &layout.names[position], kind)
            })?;
            values.push(value);
            columns.push(position + 1);
        }
        let id = layout.id.map(|position| fields[position].to_string());
        records.push(Record {
            line,
            id,
            values,
            columns,
        });
    }
    if records.is_empty() {
        return Err(ParseError::whole(ParseErrorKind::Empty));
    }
    Ok(records)
}

/// A finite number, or why not.
pub(crate) fn parse_number(field: &str) -> Result<f64, ParseErrorKind> {
    match field.parse::<f64>() {
        Ok(value) if value.is_finite() => Ok(value),
        Ok(_) => Err(ParseErrorKind::NonFinite {
            text: field.to_string(),
        }),
        Err(_) => Err(ParseErrorKind::NotANumber {
            text: field.to_string(),
        }),
    }
}

fn header_layout(line: usize, fields: &[&str], spec: &Spec<'_>) -> Result<Layout, ParseError> {
    let find = |name: &str| find_column(fields, name);
    let names: Vec<String> = fields.iter().map(|f| f.to_string()).collect();
    let expected_or_id = spec
        .names
        .iter()
        .copied()
        .chain(spec.allow_id.then_some("id"));
    for name in expected_or_id {
        let first = find(name);
        let second = first.and_then(|first| {
            find_column(&fields[first + 1..], name).map(|later| first + 1 + later)
        });
        if let (Some(first), Some(second)) = (first, second) {
            let kind = ParseErrorKind::HeaderRepeatsColumn {
                name: name.to_string(),
                first_column: first + 1,
            };
            return Err(ParseError::at_field(line, second + 1, fields[second], kind));
        }
    }
    let found: Vec<Option<usize>> = spec.names.iter().map(|name| find(name)).collect();
    let by_name: Option<Vec<usize>> = std::iter::once(spec.names)
        .chain(spec.aliases.iter().copied())
        .find_map(|names| names.iter().map(|name| find(name)).collect());
    // An `id` column alone does not make a header by name: `id,px,py,pz` is a
    // label row.
    let names_any = std::iter::once(spec.names)
        .chain(spec.aliases.iter().copied())
        .flat_map(|names| names.iter())
        .any(|name| find(name).is_some());
    if by_name.is_none() && names_any {
        let missing = spec
            .names
            .iter()
            .zip(&found)
            .filter(|(_, at)| at.is_none())
            .map(|(name, _)| name.to_string())
            .collect();
        let kind = ParseErrorKind::HeaderMissingColumns {
            expected: spec.names.iter().map(|name| name.to_string()).collect(),
            missing,
        };
        return Err(ParseError::at_line(line, kind));
    }
    if let Some(values) = by_name {
        let id = if spec.allow_id { find("id") } else { None };
        return Ok(Layout {
            field_count: fields.len(),
            id,
            values,
            names,
        });
    }
    let layout = data_layout(line, fields.len(), spec)?;
    Ok(Layout { names, ..layout })
}

fn data_layout(line: usize, count: usize, spec: &Spec<'_>) -> Result<Layout, ParseError> {
    let n = spec.names.len();
    let id = if count == n {
        None
    } else if spec.allow_id && count == n + 1 {
        Some(0)
    } else {
        let kind = ParseErrorKind::WrongFieldCount {
            expected: n,
            id_allowed: spec.allow_id,
            got: count,
        };
        let column = count.min(n) + 1;
        let name = spec.names.get(column - 1).copied().unwrap_or("");
        return Err(ParseError::at_field(line, column, name, kind));
    };
    let shift = usize::from(id.is_some());
    let mut names: Vec<String> = Vec::with_capacity(count);
    if id.is_some() {
        names.push("id".to_string());
    }
    names.extend(spec.names.iter().map(|s| s.to_string()));
    Ok(Layout {
        field_count: count,
        id,
        values: (shift..shift + n).collect(),
        names,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const XYZ: Spec<'static> = Spec {
        names: &["x", "y", "z"],
        aliases: &[&["e", "n", "u"]],
        allow_id: true,
        allow_header: true,
        separator: Separator::Comma,
    };
    const TUM_LIKE: Spec<'static> = Spec {
        names: &["t", "a"],
        aliases: &[],
        allow_id: false,
        allow_header: false,
        separator: Separator::Whitespace,
    };

    #[test]
    fn positional_without_header() {
        let r = read("1,2,3\n\n# c\n 4 , 5 ,6\r\n", &XYZ).unwrap();
        assert_eq!(r.len(), 2);
        assert_eq!(r[1].line, 4);
        assert_eq!(r[1].values, [4.0, 5.0, 6.0]);
        assert_eq!(r[1].id, None);
        assert_eq!(r[1].columns, [1, 2, 3]);
    }

    #[test]
    fn leading_id_by_count() {
        let r = read("S1,1,2,3\nS2,4,5,6\n", &XYZ).unwrap();
        assert_eq!(r[0].id.as_deref(), Some("S1"));
        assert_eq!(r[1].values, [4.0, 5.0, 6.0]);
        assert_eq!(r[1].columns, [2, 3, 4]);
    }

    #[test]
    fn header_by_name_in_any_order() {
        let r = read("\u{feff}Z,id,note,X,y\n3,a,hello,1,2\n", &XYZ).unwrap();
        assert_eq!(r[0].values, [1.0, 2.0, 3.0]);
        assert_eq!(r[0].id.as_deref(), Some("a"));
        assert_eq!(r[0].columns, [4, 5, 1]);
    }

    #[test]
    fn header_as_label_is_positional() {
        let r = read("px,py,pz\n1,2,3\n", &XYZ).unwrap();
        assert_eq!(r[0].values, [1.0, 2.0, 3.0]);
        let err = read("px,py\n1,2\n", &XYZ).unwrap_err();
        assert_eq!(err.line, Some(1));
    }

    #[test]
    fn errors_carry_line_column_and_name() {
        let err = read("x,y,z\n1,2,3\n1,,3\n", &XYZ).unwrap_err();
        assert_eq!((err.line, err.column), (Some(3), Some(2)));
        assert_eq!(err.column_name.as_deref(), Some("y"));
        assert_eq!(
            err.kind,
            ParseErrorKind::NotANumber {
                text: String::new()
            }
        );

        let err = read("1,2,3\n1,2\n", &XYZ).unwrap_err();
        assert_eq!((err.line, err.column), (Some(2), Some(3)));
        assert!(matches!(
            err.kind,
            ParseErrorKind::WrongFieldCount {
                expected: 3,
                got: 2,
                ..
            }
        ));

        let err = read("1,2,3\n1,2,3,4\n", &XYZ).unwrap_err();
        assert_eq!((err.line, err.column), (Some(2), Some(4)));

        let err = read("a,1,2,3\nb,1,2,3,4\n", &XYZ).unwrap_err();
        assert!(matches!(
            err.kind,
            ParseErrorKind::WrongFieldCount {
                expected: 4,
                got: 5,
                ..
            }
        ));

        let err = read("1,2,inf\n", &XYZ).unwrap_err();
        assert_eq!(err.kind, ParseErrorKind::NonFinite { text: "inf".into() });
        assert_eq!(err.column, Some(3));

        let err = read("1 2\n3 4 5\n", &TUM_LIKE).unwrap_err();
        assert_eq!((err.line, err.column), (Some(2), Some(3)));
        let err = read("t a\n", &TUM_LIKE).unwrap_err();
        assert_eq!((err.line, err.column), (Some(1), Some(1)));
    }

    #[test]
    fn empty_inputs() {
        for text in ["", "\n\n", "# only\n", "x,y,z\n"] {
            let err = read(text, &XYZ).unwrap_err();
            assert_eq!(err.kind, ParseErrorKind::Empty, "{text:?}");
            assert_eq!(err.line, None);
        }
    }

    #[test]
    fn a_header_naming_some_columns_is_an_error_listing_them() {
        // Read by position, this header would swap y and z silently.
        let err = read("id,x,z_mm,y\n1,2,3,4\n", &XYZ).unwrap_err();
        assert_eq!(err.line, Some(1));
        assert_eq!(
            err.kind,
            ParseErrorKind::HeaderMissingColumns {
                expected: vec!["x".into(), "y".into(), "z".into()],
                missing: vec!["z".into()],
            }
        );
        let message = err.to_string();
        assert!(message.contains("x,y,z"), "{message}");
        // Only the id named: a label row, read by position.
        let r = read("ID,a,b,c\n1,2,3,4\n", &XYZ).unwrap();
        assert_eq!(r[0].values, [2.0, 3.0, 4.0]);
    }

    #[test]
    fn swapped_columns_are_read_by_name() {
        let r = read("x,z,y\n1,3,2\n", &XYZ).unwrap();
        assert_eq!(r[0].values, [1.0, 2.0, 3.0]);
        assert_eq!(r[0].columns, [1, 3, 2]);
    }

    #[test]
    fn an_alias_header_is_read_by_name() {
        let r = read("u,e,n\n3,1,2\n", &XYZ).unwrap();
        assert_eq!(r[0].values, [1.0, 2.0, 3.0]);
        // Mixing the two spellings names neither list completely.
        assert!(read("x,n,u\n1,2,3\n", &XYZ).is_err());
    }

    #[test]
    fn a_header_naming_a_column_twice_is_an_error() {
        let err = read("x,y,z,Y\n1,2,3,4\n", &XYZ).unwrap_err();
        assert_eq!((err.line, err.column), (Some(1), Some(4)));
        assert_eq!(
            err.kind,
            ParseErrorKind::HeaderRepeatsColumn {
                name: "y".into(),
                first_column: 2
            }
        );
    }

    #[test]
    fn header_by_name_checks_counts_against_the_header() {
        let err = read("x,y,z,id\n1,2,3\n", &XYZ).unwrap_err();
        assert_eq!((err.line, err.column), (Some(2), Some(4)));
        assert_eq!(err.column_name.as_deref(), Some("id"));
        assert!(matches!(
            err.kind,
            ParseErrorKind::WrongFieldCount {
                expected: 4,
                id_allowed: false,
                got: 3
            }
        ));
    }
}
