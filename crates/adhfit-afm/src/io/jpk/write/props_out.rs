//! JPK's `.properties` text written as `java.util.Properties.store()` writes it (JPK.md §3):
//! a comment line, then one `key=value` line per entry in the order given, LF line ends,
//! ISO-8859-1 with every character outside printable ASCII as `\uXXXX`, and `\`, `=`, `:`,
//! `#`, `!`, blanks and control characters escaped so that the reader's `.properties` parser
//! ([`properties`](crate::io::jpk::read::properties); and jprops, and Java) gives back the same
//! strings.

use std::fmt::Write as _;

/// The lines of one `.properties` file, in the order they are written.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct PropsOut {
    lines: Vec<(String, String)>,
}

impl PropsOut {
    /// An empty file.
    pub(crate) fn new() -> Self {
        PropsOut::default()
    }

    /// Appends `key=value`.
    pub(crate) fn put(&mut self, key: impl Into<String>, value: impl ToString) -> &mut Self {
        self.lines.push((key.into(), value.to_string()));
        self
    }

    /// Appends `key=x` for a number (shortest text that reads back as the same `f64`).
    pub(crate) fn num(&mut self, key: impl Into<String>, x: f64) -> &mut Self {
        self.put(key, number(x))
    }

    /// Appends every line of `other` with `prefix` put before its key.
    pub(crate) fn nest(&mut self, prefix: &str, other: &PropsOut) -> &mut Self {
        for (k, v) in &other.lines {
            self.lines.push((format!("{prefix}{k}"), v.clone()));
        }
        self
    }

    /// The file's bytes: the comment `#<comment>`, then the lines.
    pub(crate) fn to_bytes(&self, comment: &str) -> Vec<u8> {
        let mut s = String::new();
        s.push('#');
        s.push_str(&escape(comment, Part::Comment));
        s.push('\n');
        for (k, v) in &self.lines {
            s.push_str(&escape(k, Part::Key));
            s.push('=');
            s.push_str(&escape(v, Part::Value));
            s.push('\n');
        }
        // `escape` leaves only ASCII.
        s.into_bytes()
    }
}

/// The shortest decimal text of `x` that parses back to the same `f64` (Rust's `{:?}`:
/// `0.02`, `1e-7`, `-3.5e-14`; Python's `float()` and the reader accept it). Integers print
/// without a fraction only through [`PropsOut::put`].
pub(crate) fn number(x: f64) -> String {
    format!("{x:?}")
}

/// What a piece of text is: keys escape every blank, values only a leading one, comments
/// nothing but line breaks and non-ASCII.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Part {
    Key,
    Value,
    Comment,
}

/// `s` escaped as `Properties.store()` escapes it (`saveConvert`).
fn escape(s: &str, part: Part) -> String {
    let mut out = String::with_capacity(s.len());
    for (i, c) in s.chars().enumerate() {
        match c {
            '\n' if part == Part::Comment => out.push_str("\n#"),
            '\r' if part == Part::Comment => {}
            _ if part == Part::Comment && (' '..='~').contains(&c) => out.push(c),
            ' ' if part == Part::Key || i == 0 => out.push_str("\\ "),
            '\\' | '=' | ':' | '#' | '!' => {
                out.push('\\');
                out.push(c);
            }
            '\t' => out.push_str("\\t"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\u{c}' => out.push_str("\\f"),
            ' '..='~' => out.push(c),
            _ => {
                let mut units = [0u16; 2];
                for u in c.encode_utf16(&mut units) {
                    // Writing to a String cannot fail.
                    let _ = write!(out, "\\u{u:04X}");
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::jpk::read::properties::{parse, typed, Value};

    #[test]
    fn written_properties_parse_back_to_the_same_strings() {
        let tricky = [
            (
                "force-segment-header.time-stamp",
                "1970-01-01 00:00:00.000 +0000",
            ),
            ("fancy", "100\u{b5}m internal Z Piezo"),
            ("comment", "a\nb \"H\"\tc\r\u{c}"),
            ("suffix", " (1)"),
            ("trailing", "value  "),
            ("odd key with = and : and # !", "x=y:z#!"),
            ("backslash", "C:\\dir\\"),
            ("empty", ""),
        ];
        let mut p = PropsOut::new();
        for (k, v) in tricky {
            p.put(k, v);
        }
        p.num("n.small", 1e-300)
            .num("n.neg", -7.769949139999998e-14);
        p.num("n.int", 2000.0).put("n.count", 12030);
        let bytes = p.to_bytes("adhfit\nsecond line \u{b5}");
        assert!(bytes.is_ascii());
        let back = parse(&bytes).unwrap();
        for (k, v) in tricky {
            assert_eq!(back.get(k).map(String::as_str), Some(v), "{k}");
        }
        assert_eq!(back.len(), tricky.len() + 4, "{back:?}");
        let t = typed(back);
        assert_eq!(t["n.small"], Value::Num(1e-300));
        assert_eq!(t["n.neg"], Value::Num(-7.769949139999998e-14));
        assert_eq!(
            (t["n.int"].clone(), t["n.count"].clone()),
            (Value::Num(2000.0), Value::Num(12030.0))
        );
        let text = String::from_utf8(bytes).unwrap();
        assert!(
            text.starts_with("#adhfit\n#second line \\u00B5\n"),
            "{text}"
        );
        assert!(text.contains("time-stamp=1970-01-01 00\\:00\\:00.000 +0000\n"));
    }

    #[test]
    fn nested_lines_take_the_prefix() {
        let mut inner = PropsOut::new();
        inner.put("type", "integer-data");
        let mut outer = PropsOut::new();
        outer.nest("lcd-info.1.", &inner);
        let back = parse(&outer.to_bytes("c")).unwrap();
        assert_eq!(back["lcd-info.1.type"], "integer-data");
    }
}
