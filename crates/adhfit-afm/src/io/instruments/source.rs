//! The bytes of an instrument file, bounded: a whole file or every entry of a ZIP archive,
//! each at most [`MAX_BYTES`], all together at most [`MAX_TOTAL`] (a zip bomb or a central
//! directory that lies is refused before the memory is spent), and text lines split as
//! Python's universal newlines split them (`\r\n`, `\r` and `\n` all end a line), as
//! afmformats reads these files.

use std::io::Read;
use std::path::Path;

use crate::io::text::lines::Failure;

/// The most bytes one file or archive entry may hold (256 MiB; real curves hold < 1 MiB).
pub(crate) const MAX_BYTES: u64 = 256 << 20;

/// The most bytes all entries of an archive may hold together (1 GiB).
pub(crate) const MAX_TOTAL: u64 = 1 << 30;

/// The most entries an archive may hold (a 256 × 256 map).
pub(crate) const MAX_ENTRIES: usize = 1 << 16;

/// The first bytes of a ZIP archive.
pub(crate) fn is_zip(head: &[u8]) -> bool {
    head.starts_with(b"PK\x03\x04") || head.starts_with(b"PK\x05\x06")
}

/// Reads at most `limit` bytes of `r`; more is an error saying what held them.
fn read_bounded(r: impl Read, limit: u64, what: &str) -> Result<Vec<u8>, Failure> {
    let mut out = Vec::new();
    r.take(limit + 1)
        .read_to_end(&mut out)
        .map_err(Failure::Io)?;
    if out.len() as u64 > limit {
        return Err(
            format!("{what} holds more than {limit} bytes: too large for a curve file").into(),
        );
    }
    Ok(out)
}

/// The whole file `path`, at most [`MAX_BYTES`].
pub(crate) fn file_bytes(path: &Path) -> Result<Vec<u8>, Failure> {
    let f = std::fs::File::open(path).map_err(Failure::Io)?;
    read_bounded(f, MAX_BYTES, "the file")
}

/// The names of the file entries of the ZIP archive `path` (directories left out), in the
/// archive's order.
pub(crate) fn zip_names(path: &Path) -> Result<Vec<String>, Failure> {
    let f = std::fs::File::open(path).map_err(Failure::Io)?;
    let z = zip::ZipArchive::new(f).map_err(|e| format!("is not a readable ZIP archive ({e})"))?;
    if z.len() > MAX_ENTRIES {
        return Err(format!(
            "holds {} entries, more than the {MAX_ENTRIES} a map may hold",
            z.len()
        )
        .into());
    }
    Ok(z.file_names()
        .filter(|n| !n.ends_with('/'))
        .map(str::to_string)
        .collect())
}

/// The entries `names` of the ZIP archive `path`, each read whole (bounded as the module
/// says).
pub(crate) fn zip_entries(path: &Path, names: &[String]) -> Result<Vec<Vec<u8>>, Failure> {
    let f = std::fs::File::open(path).map_err(Failure::Io)?;
    let mut z =
        zip::ZipArchive::new(f).map_err(|e| format!("is not a readable ZIP archive ({e})"))?;
    let mut total = 0u64;
    let mut out = Vec::with_capacity(names.len().min(MAX_ENTRIES));
    for name in names {
        let entry = z
            .by_name(name)
            .map_err(|e| format!("entry {name}: cannot be read ({e})"))?;
        if entry.size() > MAX_BYTES {
            let size = entry.size();
            return Err(
                format!("entry {name}: declares {size} bytes, more than {MAX_BYTES}").into(),
            );
        }
        // Read no more than the entry declares: a central directory that lies is refused.
        let what = format!("entry {name} (declared {} bytes)", entry.size());
        let declared = entry.size();
        let bytes = read_bounded(entry, declared, &what).map_err(|e| match e {
            Failure::Io(e) => Failure::Msg(format!("entry {name}: cannot be read ({e})")),
            m => m,
        })?;
        total += bytes.len() as u64;
        if total > MAX_TOTAL {
            return Err(format!("its entries hold more than {MAX_TOTAL} bytes together").into());
        }
        out.push(bytes);
    }
    Ok(out)
}

/// The first `n` bytes (at most) of entry `name` of the ZIP archive `path`, for recognising
/// its content (whatever size the entry declares).
pub(crate) fn zip_head(path: &Path, name: &str, n: u64) -> Result<Vec<u8>, Failure> {
    let f = std::fs::File::open(path).map_err(Failure::Io)?;
    let mut z =
        zip::ZipArchive::new(f).map_err(|e| format!("is not a readable ZIP archive ({e})"))?;
    let entry = z
        .by_name(name)
        .map_err(|e| format!("entry {name}: cannot be read ({e})"))?;
    let mut out = Vec::new();
    // A damaged entry gives what could be read: recognising needs only its start.
    let _ = entry.take(n).read_to_end(&mut out);
    Ok(out)
}

/// The lines of `text` as Python's universal newlines give them: split at `\r\n`, `\r` or
/// `\n`, without the line ends (a last line end makes no empty line).
pub(crate) fn universal_lines(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let b = text.as_bytes();
    let (mut start, mut i) = (0, 0);
    while i < b.len() {
        match b[i] {
            b'\n' => {
                out.push(&text[start..i]);
                start = i + 1;
            }
            b'\r' => {
                out.push(&text[start..i]);
                if b.get(i + 1) == Some(&b'\n') {
                    i += 1;
                }
                start = i + 1;
            }
            _ => {}
        }
        i += 1;
    }
    if start < b.len() {
        out.push(&text[start..]);
    }
    out
}

/// `field` as a number, as Python's `float()` reads it (surrounding white space allowed).
pub(crate) fn number(field: &str) -> Option<f64> {
    field.trim().parse().ok()
}

/// `bytes` as UTF-8 text (a byte-order mark dropped), or an error saying it is not text.
pub(crate) fn utf8(bytes: &[u8]) -> Result<&str, Failure> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        format!(
            "is not UTF-8 text (invalid byte at offset {}): not a text export",
            e.valid_up_to()
        )
    })?;
    Ok(text.strip_prefix('\u{feff}').unwrap_or(text))
}

/// `bytes` as ISO-8859-1 text (every byte one character).
pub(crate) fn latin1(bytes: &[u8]) -> String {
    bytes.iter().map(|&b| char::from(b)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_split_as_python_splits_them() {
        assert_eq!(universal_lines("a\r\nb\rc\nd"), ["a", "b", "c", "d"]);
        assert_eq!(universal_lines("a\n\nb\n"), ["a", "", "b"]);
        assert!(universal_lines("").is_empty());
        assert_eq!(number(" 1.5\r"), Some(1.5));
        assert_eq!(number(""), None);
        assert_eq!(latin1(b"\xb5m"), "\u{b5}m");
    }
}
