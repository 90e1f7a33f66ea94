//! Force-history files: a measured F_N(t) and/or F_T(t) of one impact, as CSV or TSV with the
//! columns `t_<unit>` (s, ms, us, ns, ps) and `f_n_<unit>` and/or `f_t_<unit>` (N, mN, uN,
//! nN, pN); `#` comments and blank lines are skipped. Read as the curve tables are: the shared
//! line reader (a UTF-8 byte-order mark is dropped), the header's delimiter (comma, semicolon
//! or tab, the most frequent), fields trimmed and unquoted, the shared unit table; messages
//! name the file, line and column.

use std::path::Path;

use crate::io::text::lines::{delimiter, fields, Lines};
use crate::io::text::units::Dimension;
use adhfit_core::error::{Error, Result};

/// The columns of a history file, in SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct ForceHistory {
    /// Sample times [s].
    pub t: Vec<f64>,
    /// Normal force F_N [N] at each time, if the file has the column.
    pub f_n: Option<Vec<f64>>,
    /// Tangential force F_T [N] at each time, if the file has the column.
    pub f_t: Option<Vec<f64>>,
}

/// A column read: its index in the row and the SI value of one of its units.
#[derive(Clone, Copy)]
struct Column {
    idx: usize,
    si: f64,
}

/// The columns looked for: name prefix and dimension, in the order of [`ForceHistory`].
const COLUMNS: [(&str, Dimension); 3] = [
    ("t_", Dimension::Time),
    ("f_n_", Dimension::Force),
    ("f_t_", Dimension::Force),
];

/// Reads a history file: comma-, semicolon- or tab-separated (the header's most frequent).
///
/// # Errors
/// [`Error::Io`] if the file cannot be read as text; [`Error::Parse`] naming the line (and
/// column) if the header lacks the time column or both force columns, a unit is unknown, a
/// row has the wrong number of fields or a value is not a finite number, or there are no rows.
pub fn read_history(path: &Path) -> Result<ForceHistory> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let err = |m: String| Error::Parse {
        path: path.to_path_buf(),
        message: m,
    };
    let mut lines = Lines::new(text.as_bytes());
    let mut next = || lines.next_data().map(|l| l.map_err(|f| f.at(path)));
    let header = next()
        .ok_or_else(|| err("no header line: the file is empty or has only comments".into()))??;
    let delim = delimiter(&header.text);
    let names: Vec<String> = (fields(&header.text, delim).into_iter())
        .map(str::to_string)
        .collect();
    // SI value per unit, with the curve reader's prefixes (case-insensitive).
    let unit = |name: &str, prefix: &str, dim: Dimension| -> Result<Option<f64>> {
        let lower = name.to_lowercase();
        let Some(u) = lower.strip_prefix(prefix) else {
            return Ok(None);
        };
        dim.per_si(u).map(|d| Some(1.0 / d)).ok_or_else(|| {
            err(format!(
                "header line {}, column \"{name}\": unknown unit \"{u}\" (use {})",
                header.number,
                dim.units()
            ))
        })
    };
    let mut cols: [Option<Column>; 3] = [None; 3];
    for (idx, n) in names.iter().enumerate() {
        for (k, (prefix, dim)) in COLUMNS.into_iter().enumerate() {
            if let Some(si) = unit(n, prefix, dim)? {
                cols[k] = Some(Column { idx, si });
            }
        }
    }
    let [Some(time), normal, tangential] = cols else {
        return Err(err(format!(
            "no time column t_<s|ms|us|ns|ps> (found {})",
            names.join(", ")
        )));
    };
    if normal.is_none() && tangential.is_none() {
        return Err(err("no f_n_<unit> or f_t_<unit> column".into()));
    }
    let (mut t, mut f_n, mut f_t) = (Vec::new(), Vec::new(), Vec::new());
    while let Some(line) = next() {
        let line = line?;
        let fields = fields(&line.text, delim);
        if fields.len() != names.len() {
            return Err(err(format!(
                "line {}: {} fields, the header has {}",
                line.number,
                fields.len(),
                names.len()
            )));
        }
        let num = |c: Column| -> Result<f64> {
            match fields[c.idx].parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v * c.si),
                _ => Err(err(format!(
                    "line {}, column \"{}\": \"{}\" is not a finite number",
                    line.number, names[c.idx], fields[c.idx]
                ))),
            }
        };
        t.push(num(time)?);
        if let Some(c) = normal {
            f_n.push(num(c)?);
        }
        if let Some(c) = tangential {
            f_t.push(num(c)?);
        }
    }
    if t.is_empty() {
        return Err(err("no data rows".into()));
    }
    Ok(ForceHistory {
        t,
        f_n: normal.map(|_| f_n),
        f_t: tangential.map(|_| f_t),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn read(text: &str) -> Result<ForceHistory> {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("h.csv");
        std::fs::write(&p, text).unwrap();
        read_history(&p)
    }

    #[test]
    fn semicolons_quotes_and_a_byte_order_mark_read_as_the_comma_file() {
        let comma = read("# h\nt_us,f_n_nN,f_t_nN\n0,1,0.5\n1.5,-2,-0.25\n").unwrap();
        assert_eq!(comma.t, [0.0, 1.5e-6]);
        assert_eq!(comma.f_n.as_deref(), Some(&[1e-9, -2e-9][..]));
        for text in [
            "# h\nt_us;f_n_nN;f_t_nN\n0;1;0.5\n1.5;-2;-0.25\n",
            "\u{feff}t_us,f_n_nN,f_t_nN\n0,1,0.5\n1.5,-2,-0.25\n",
            "\u{feff}\"t_us\";\"f_n_nN\";\"f_t_nN\"\r\n0;1;0.5\r\n1.5;-2;-0.25\r\n",
            "t_us\tf_n_nN\tf_t_nN\n0\t1\t0.5\n1.5\t-2\t-0.25\n",
        ] {
            assert_eq!(read(text).unwrap(), comma, "{text:?}");
        }
    }

    #[test]
    fn units_columns_and_messages() {
        let h = read("# a history\n\nt_us\tf_n_nN\n0\t1\n1.5\t-2\n").unwrap();
        assert_eq!((h.t.len(), h.f_t.is_none()), (2, true));
        assert_relative_eq!(h.t[1], 1.5e-6);
        assert_relative_eq!(h.f_n.unwrap()[1], -2e-9);
        let h = read("t_s,f_t_N\n0,1\n").unwrap();
        assert_eq!((h.f_n, h.f_t), (None, Some(vec![1.0])));
        for (text, want) in [
            (
                "",
                "h.csv: no header line: the file is empty or has only comments",
            ),
            (
                "# x\nt_s,f_n_kg\n",
                "header line 2, column \"f_n_kg\": unknown unit \"kg\" (use N,",
            ),
            (
                "x_s,f_n_N\n",
                "no time column t_<s|ms|us|ns|ps> (found x_s, f_n_N)",
            ),
            ("t_s,x\n", "no f_n_<unit> or f_t_<unit> column"),
            ("t_s,f_n_N\n0\n", "line 2: 1 fields, the header has 2"),
            (
                "t_s,f_n_N\n\n0,nan\n",
                "line 3, column \"f_n_N\": \"nan\" is not a finite number",
            ),
            ("t_s,f_n_N\n# none\n", "no data rows"),
        ] {
            let e = read(text).unwrap_err();
            assert!(
                matches!(e, Error::Parse { .. }) && e.to_string().contains(want),
                "{e}"
            );
        }
    }
}
