//! Text and numbers from user data as error messages show them: every reader's
//! error path quotes a bad field through [`field`], a header name through
//! [`name`], a number through [`number`], and another library's message that
//! may hold user data (serde's) through [`message`].
//!
//! - At most [`QUOTE_LIMIT`] characters of the text are shown; a longer text
//!   ends in `…` and says how long it is, so a 10 MB field does not become a
//!   10 MB message.
//! - Control characters (NUL, escape, new lines, …) and quotes are escaped as
//!   Rust escapes them (`\0`, `\u{1b}`, `\n`, `\"`), so a message never writes
//!   raw bytes to the terminal.
//! - Numbers print in the shortest form that reads back to the same `f64`, in
//!   scientific notation when `|x| ≥ 1e7` or `0 < |x| < 1e-5` (`1e200`, not 201
//!   digits).

/// Characters of a field shown in a message before it is cut.
pub const QUOTE_LIMIT: usize = 80;

/// Characters of another library's message shown before it is cut
/// ([`message`]).
pub const MESSAGE_LIMIT: usize = 300;

/// `text` in double quotes, escaped, and cut after [`QUOTE_LIMIT`] characters.
///
/// ```
/// use framereg_core::quote;
/// assert_eq!(quote::field("1.5x"), r#""1.5x""#);
/// assert_eq!(quote::field("a\0b"), r#""a\0b""#);
/// let long = "9".repeat(10_000_000);
/// let shown = quote::field(&long);
/// assert!(shown.len() < 130, "{shown}");
/// assert!(shown.ends_with("… (10000000 characters)"), "{shown}");
/// ```
pub fn field(text: &str) -> String {
    let (shown, total) = bounded(text);
    let mut out = String::with_capacity(shown.len() + 2);
    out.push('"');
    out.push_str(&shown);
    out.push('"');
    if let Some(total) = total {
        out.push_str(&format!("… ({total} characters)"));
    }
    out
}

/// `text` escaped and cut like [`field`], without quotes (for header names
/// shown in a location).
///
/// ```
/// use framereg_core::quote;
/// assert_eq!(quote::name("fz"), "fz");
/// assert_eq!(quote::name("f\tz"), r"f\tz");
/// ```
pub fn name(text: &str) -> String {
    let (shown, total) = bounded(text);
    match total {
        Some(total) => format!("{shown}… ({total} characters)"),
        None => shown,
    }
}

/// `value` as a message shows it: shortest round-trip digits, scientific
/// notation when very large or very small.
///
/// ```
/// use framereg_core::quote;
/// assert_eq!(quote::number(1.5), "1.5");
/// assert_eq!(quote::number(-250.0), "-250");
/// assert_eq!(quote::number(1e200), "1e200");
/// assert_eq!(quote::number(1.25e-9), "1.25e-9");
/// assert_eq!(quote::number(0.0), "0");
/// assert_eq!(quote::number(f64::NAN), "NaN");
/// assert_eq!(quote::number(f64::NEG_INFINITY), "-inf");
/// ```
pub fn number(value: f64) -> String {
    let magnitude = value.abs();
    if value.is_finite() && value != 0.0 && !(1e-5..1e7).contains(&magnitude) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

/// A message from another library that may quote user data (serde's
/// `invalid type: string "…"`): escaped, and cut after [`MESSAGE_LIMIT`]
/// characters like [`name`].
///
/// ```
/// use framereg_core::quote;
/// let long = format!("invalid type: string \"{}\", expected f64", "x".repeat(5000));
/// assert!(quote::message(&long).chars().count() < 340);
/// assert_eq!(quote::message("missing field `a`"), "missing field `a`");
/// ```
pub fn message(text: &str) -> String {
    let (shown, total) = bounded_to(text, MESSAGE_LIMIT);
    match total {
        Some(total) => format!("{shown}… ({total} characters)"),
        None => shown,
    }
}

/// The escaped first [`QUOTE_LIMIT`] characters, and the whole length in
/// characters when the text was cut.
fn bounded(text: &str) -> (String, Option<usize>) {
    bounded_to(text, QUOTE_LIMIT)
}

fn bounded_to(text: &str, limit: usize) -> (String, Option<usize>) {
    let mut shown = String::new();
    let mut chars = text.chars();
    for c in chars.by_ref().take(limit) {
        shown.extend(c.escape_debug());
    }
    if chars.next().is_none() {
        (shown, None)
    } else {
        (shown, Some(text.chars().count()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exactly_the_limit_is_not_cut() {
        let text = "x".repeat(QUOTE_LIMIT);
        assert_eq!(field(&text), format!("\"{text}\""));
        let text = "x".repeat(QUOTE_LIMIT + 1);
        assert_eq!(
            field(&text),
            format!(
                "\"{}\"… ({} characters)",
                &text[..QUOTE_LIMIT],
                QUOTE_LIMIT + 1
            )
        );
    }

    #[test]
    fn multibyte_characters_are_never_split() {
        let text = "é".repeat(200);
        let shown = field(&text);
        assert!(shown.starts_with(&format!("\"{}\"", "é".repeat(QUOTE_LIMIT))));
        assert!(shown.ends_with("(200 characters)"));
    }

    #[test]
    fn control_characters_and_quotes_are_escaped() {
        let shown = field("\u{0}\u{1b}[31m\"\r\n");
        assert_eq!(shown, r#""\0\u{1b}[31m\"\r\n""#);
        assert!(!shown.chars().any(char::is_control));
    }

    #[test]
    fn numbers_round_trip() {
        for value in [
            1e-320,
            1e-150,
            9.999e-6,
            1e-5,
            0.1,
            1.0,
            9_999_999.0,
            1e7,
            1e150,
            1e300,
        ] {
            let shown = number(value);
            assert_eq!(shown.parse::<f64>().unwrap(), value, "{shown}");
            assert!(shown.len() <= 24, "{shown}");
        }
        assert_eq!(number(1e7), "1e7");
        assert_eq!(number(9_999_999.0), "9999999");
    }
}
