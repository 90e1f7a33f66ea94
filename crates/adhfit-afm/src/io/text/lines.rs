//! Numbered-line reading, shared by every text format: the lines of a file one at a time
//! (streamed, so a file larger than memory can be read decimated), numbered from 1 for
//! messages, with `#` comments and blank lines told apart from data, and delimited fields.

use std::io::BufRead;
use std::path::Path;

use adhfit_core::error::Error;

/// Why reading a text file failed: the file itself, or its content (a message naming the
/// line and column).
#[derive(Debug)]
pub(crate) enum Failure {
    /// Reading the bytes failed.
    Io(std::io::Error),
    /// The content is malformed.
    Msg(String),
}

impl Failure {
    /// The library error for `path`: [`Error::Io`] or [`Error::Parse`].
    pub(crate) fn at(self, path: &Path) -> Error {
        let path = path.to_path_buf();
        match self {
            Failure::Io(source) => Error::Io { path, source },
            Failure::Msg(message) => Error::Parse { path, message },
        }
    }
}

impl From<String> for Failure {
    fn from(m: String) -> Self {
        Failure::Msg(m)
    }
}

impl From<&str> for Failure {
    fn from(m: &str) -> Self {
        Failure::Msg(m.to_string())
    }
}

/// One line of a file: its 1-based number and its text without the line end.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Line {
    /// 1-based line number.
    pub number: usize,
    /// The text, without `\n` or `\r\n` (and without a byte-order mark on line 1).
    pub text: String,
}

/// The lines of a reader one at a time, numbered from 1, without line ends and without a
/// UTF-8 byte-order mark on the first; a line that is not UTF-8 is an error naming it.
pub(crate) struct Lines<'a> {
    reader: Box<dyn BufRead + 'a>,
    buf: Vec<u8>,
    number: usize,
    /// Which comment lines [`Lines::next_data`] keeps (none unless set).
    keep: Option<fn(&str) -> bool>,
    /// The comment lines kept.
    kept: Vec<Line>,
}

impl<'a> Lines<'a> {
    /// Lines of `reader`, from its current position, numbered from 1.
    pub(crate) fn new(reader: impl BufRead + 'a) -> Self {
        Lines {
            reader: Box::new(reader),
            buf: Vec::new(),
            number: 0,
            keep: None,
            kept: Vec::new(),
        }
    }

    /// Keeps the comment lines for which `keep` holds that [`Lines::next_data`] passes over
    /// (for [`Lines::take_kept`]): a format's metadata comments between its rows.
    pub(crate) fn keep_comments(&mut self, keep: fn(&str) -> bool) {
        self.keep = Some(keep);
    }

    /// The comment lines kept so far, in order (emptied).
    pub(crate) fn take_kept(&mut self) -> Vec<Line> {
        std::mem::take(&mut self.kept)
    }

    /// The next line, `None` at the end.
    pub(crate) fn next_line(&mut self) -> Option<Result<Line, Failure>> {
        self.buf.clear();
        match self.reader.read_until(b'\n', &mut self.buf) {
            Err(e) => Some(Err(Failure::Io(e))),
            Ok(0) => None,
            Ok(_) => {
                self.number += 1;
                let mut b = &self.buf[..];
                if self.number == 1 {
                    b = b.strip_prefix("\u{feff}".as_bytes()).unwrap_or(b);
                }
                b = b.strip_suffix(b"\n").unwrap_or(b);
                b = b.strip_suffix(b"\r").unwrap_or(b);
                Some(match std::str::from_utf8(b) {
                    Ok(t) => Ok(Line {
                        number: self.number,
                        text: t.to_string(),
                    }),
                    Err(_) => Err(format!("line {}: not UTF-8 text", self.number).into()),
                })
            }
        }
    }

    /// The next data line (neither blank nor a comment), `None` at the end.
    pub(crate) fn next_data(&mut self) -> Option<Result<Line, Failure>> {
        loop {
            match self.next_line()? {
                Ok(l) if !is_data(&l.text) => {
                    if self.keep.is_some_and(|keep| keep(&l.text)) {
                        self.kept.push(l);
                    }
                }
                other => return Some(other),
            }
        }
    }
}

/// The first lines of a file: the comments and blank lines before the first data line
/// (numbered 1, 2, … in order), and that line. Formats recognise themselves and read their
/// header from it.
pub(crate) struct Head {
    /// The lines before the first data line; `pre[i]` is line `i + 1`.
    pub pre: Vec<String>,
    /// The first data line, if the file has one.
    pub first: Option<Line>,
}

impl Head {
    /// Reads lines up to and including the first data line.
    pub(crate) fn read(lines: &mut Lines<'_>) -> Result<Self, Failure> {
        let mut pre = Vec::new();
        while let Some(l) = lines.next_line() {
            let l = l?;
            if is_data(&l.text) {
                return Ok(Head {
                    pre,
                    first: Some(l),
                });
            }
            pre.push(l.text);
        }
        Ok(Head { pre, first: None })
    }

    /// Whether a comment line before the data reads `marker` (after `#`, trimmed).
    pub(crate) fn has_comment(&self, marker: &str) -> bool {
        self.pre.iter().any(|l| comment(l) == Some(marker))
    }
}

/// The text of a comment line (after `#`, trimmed), `None` for other lines.
pub(crate) fn comment(line: &str) -> Option<&str> {
    line.trim_start().strip_prefix('#').map(str::trim)
}

/// Whether a line holds data: neither blank nor a comment.
pub(crate) fn is_data(line: &str) -> bool {
    !line.trim().is_empty() && comment(line).is_none()
}

/// The delimiter of a header line: the most frequent of comma, semicolon and tab (the text
/// tables, curves and histories alike).
pub(crate) fn delimiter(header: &str) -> char {
    let count = |d: &char| header.matches(*d).count();
    [',', ';', '\t']
        .into_iter()
        .max_by_key(count)
        .unwrap_or(',')
}

/// Splits a line into trimmed fields, dropping one pair of surrounding double quotes.
pub(crate) fn fields<'a>(line: &'a str, delim: char) -> Vec<&'a str> {
    let unquote = |t: &'a str| t.strip_prefix('"').and_then(|t| t.strip_suffix('"'));
    let field = |f: &'a str| unquote(f.trim()).map_or(f.trim(), str::trim);
    line.split(delim).map(field).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbered_lines_without_ends_bom_or_comments() {
        let text = "\u{feff}# top\r\n\n  a,\"b\" ,c\r\nlast";
        let mut lines = Lines::new(text.as_bytes());
        let head = Head::read(&mut lines).unwrap();
        assert_eq!(head.pre, ["# top", ""]);
        assert!(head.has_comment("top") && !head.has_comment("a"));
        let first = head.first.unwrap();
        assert_eq!(first.number, 3);
        assert_eq!(fields(&first.text, ','), ["a", "b", "c"]);
        let last = lines.next_data().unwrap().unwrap();
        assert_eq!((last.number, last.text.as_str()), (4, "last"));
        assert!(lines.next_line().is_none());
        let mut bad = Lines::new(&b"ok\n\xff\n"[..]);
        bad.next_line().unwrap().unwrap();
        match bad.next_line() {
            Some(Err(Failure::Msg(m))) => assert_eq!(m, "line 2: not UTF-8 text"),
            other => panic!("{other:?}"),
        }
    }
}
