//! Lateral force records (friction loops, docs/model.md §10) as CSV/TSV with unit-suffixed headers:
//! columns `contact` (records sharing an id are successive loads within one contact, in file
//! order; a new id is a fresh contact), `record` (one held load), `x_<u>` (base position of the
//! cantilever relative to the sample; u = m, mm, um, nm, pm), `force_lat_<u>` (lateral force on
//! the tip with the sign of docs/model.md §2; `LateralSign::Lever` for instruments that report the
//! force on the lever), `force_normal_<u>` (the load set point; u = N, mN, uN, nN, pN) and
//! optionally `segment` (a label per sample, e.g. trace/retrace) and `cycle` (a non-negative
//! integer per sample). Read as the curve tables are: the shared line reader (streamed, `#`
//! comments and blank lines skipped, a UTF-8 byte-order mark dropped), the header's delimiter
//! (comma, semicolon or tab, the most frequent), names and units case-insensitive, the shared
//! unit table; other columns are not read. Messages name the file, line and column. The file
//! as read (contacts, records, column names, the sign) is in `lateral_file.rs`.

use std::collections::HashMap;
use std::path::Path;

use crate::io::records::lateral_file::{
    LateralColumns, LateralFile, LateralFileContact, LateralFileRecord, LateralReadOptions,
};
use crate::io::text::columns::{missing, number, unit_col, width, Col};
use crate::io::text::csv::single;
use crate::io::text::lines::{delimiter, fields, Failure, Line, Lines};
use crate::io::text::units::Dimension;
use adhfit_core::error::Result;

/// Relative difference of load set points within a record taken as rounding.
const LOAD_REL_TOL: f64 = 1e-6;

/// Absolute difference [N] of load set points within a record taken as rounding (1 fN, far
/// below any set point resolution), so that a zero load may be written as `0` and `-0`.
const LOAD_ABS_TOL: f64 = 1e-15;

/// Reads a lateral file (see the module docs for its columns).
///
/// # Errors
/// [`adhfit_core::Error::Io`] if the file cannot be read; [`adhfit_core::Error::Parse`] naming the file,
/// line and column for: an empty file or one without data rows; a missing required column
/// (the message lists the contract and the columns found); two columns of a kind; an unknown
/// unit; a row with the wrong number of fields; an empty `contact` or `record` value; a value
/// that is not a finite number (x, forces) or not a cycle number; a load set point that varies
/// within a record by more than rounding (1e-6 relative, or 1 fN); a contact id met again
/// after another contact or a record id met again within its contact after another record
/// (rows of each must be contiguous); a record with fewer than 2 samples.
pub fn read_lateral(path: &Path, opts: &LateralReadOptions) -> Result<LateralFile> {
    let file = std::fs::File::open(path).map_err(|e| Failure::Io(e).at(path))?;
    let mut lines = Lines::new(std::io::BufReader::new(file));
    let (columns, contacts) = read(&mut lines, opts).map_err(|f| f.at(path))?;
    Ok(LateralFile {
        path: path.to_path_buf(),
        columns,
        contacts,
    })
}

/// The header: its line, delimiter, column count and the columns used.
struct Layout {
    names: Vec<String>,
    line: usize,
    delim: char,
    contact: Col,
    record: Col,
    x: Col,
    force_lat: Col,
    force_normal: Col,
    segment: Option<Col>,
    cycle: Option<Col>,
}

/// The required columns, as messages list them.
const CONTRACT: &str = "a lateral file needs the columns contact, record, x_<unit>, \
                        force_lat_<unit> and force_normal_<unit> (optional: segment, cycle)";

/// The layout of header line `line`.
fn layout(header: &str, line: usize) -> std::result::Result<Layout, String> {
    let delim = delimiter(header);
    let names: Vec<String> = (fields(header, delim).into_iter())
        .map(str::to_string)
        .collect();
    let mut found: [Vec<Col>; 7] = Default::default();
    const UNITS: [(&str, Dimension, usize); 3] = [
        ("force_normal", Dimension::Force, 4),
        ("force_lat", Dimension::Force, 3),
        ("x", Dimension::Length, 2),
    ];
    for (idx, name) in names.iter().enumerate() {
        let lower = name.to_lowercase();
        match lower.as_str() {
            "contact" => found[0].push(Col::new(idx, name, 1.0)),
            "record" => found[1].push(Col::new(idx, name, 1.0)),
            "segment" => found[5].push(Col::new(idx, name, 1.0)),
            "cycle" => found[6].push(Col::new(idx, name, 1.0)),
            _ => {
                for (prefix, dim, k) in UNITS {
                    let unit = match lower.strip_prefix(prefix) {
                        Some("") => "",
                        // The unit as written (for messages), where the name's case allows.
                        Some(rest) => match rest.strip_prefix('_') {
                            Some(u) => name.get(prefix.len() + 1..).unwrap_or(u),
                            None => continue,
                        },
                        None => continue,
                    };
                    found[k].push(unit_col(idx, name, (prefix, unit), dim, line)?);
                    break;
                }
            }
        }
    }
    let kinds = [
        "contact",
        "record",
        "x_<unit>",
        "force_lat_<unit>",
        "force_normal_<unit>",
        "segment",
        "cycle",
    ];
    let mut cols = Vec::with_capacity(7);
    for (v, what) in found.into_iter().zip(kinds) {
        cols.push(single(v, |c| &c.name, what, line)?);
    }
    let mut cols = cols.into_iter();
    let mut need = |what: &str| {
        (cols.next().flatten())
            .ok_or_else(|| missing(line, &format!("{what} column ({CONTRACT})"), &names))
    };
    let (contact, record, x) = (need("contact")?, need("record")?, need("x_<unit>")?);
    let force_lat = need("force_lat_<unit>")?;
    let force_normal = need("force_normal_<unit>")?;
    let (segment, cycle) = (cols.next().flatten(), cols.next().flatten());
    Ok(Layout {
        names,
        line,
        delim,
        contact,
        record,
        x,
        force_lat,
        force_normal,
        segment,
        cycle,
    })
}

/// A contact being read: its records, and the first line of each record id met in it.
struct Open {
    contact: LateralFileContact,
    began: HashMap<String, usize>,
}

/// The contacts read so far: those closed, in file order, the first line of each contact id
/// met, and the contact being read.
#[derive(Default)]
struct Contacts {
    done: Vec<LateralFileContact>,
    began: HashMap<String, usize>,
    open: Option<Open>,
}

/// One data row, its fields read: the ids, the values in SI (the lateral force on the tip),
/// the load set point as written (for messages), and the optional columns.
struct Row<'a> {
    ln: usize,
    contact: String,
    record: String,
    x: f64,
    force: f64,
    load: f64,
    load_text: &'a str,
    segment: Option<String>,
    cycle: Option<u32>,
}

/// Reads the header and the rows.
fn read(
    lines: &mut Lines<'_>,
    opts: &LateralReadOptions,
) -> std::result::Result<(LateralColumns, Vec<LateralFileContact>), Failure> {
    let header = (lines.next_data().transpose()?)
        .ok_or("no header line: the file is empty or has only comments")?;
    let lay = layout(&header.text, header.number)?;
    let sign = opts.sign.factor();
    let mut contacts = Contacts::default();
    while let Some(line) = lines.next_data() {
        let Line { number: ln, text } = line?;
        let fs = fields(&text, lay.delim);
        contacts.add(row(&fs, ln, &lay, sign)?, &lay)?;
    }
    let contacts = contacts.finish(&lay)?;
    if contacts.is_empty() {
        return Err(format!("line {}: no data rows after the header", lay.line).into());
    }
    let columns = LateralColumns {
        x: lay.x.name.clone(),
        force_lat: lay.force_lat.name.clone(),
        force_normal: lay.force_normal.name.clone(),
    };
    Ok((columns, contacts))
}

/// The row of fields `fs` on line `ln`: as many fields as the header names, non-empty ids,
/// finite numbers, cycle numbers; the lateral force times `sign` (the force on the tip).
fn row<'a>(
    fs: &[&'a str],
    ln: usize,
    lay: &Layout,
    sign: f64,
) -> std::result::Result<Row<'a>, String> {
    width(fs.len(), &lay.names, lay.line, ln)?;
    let field = |c: &Col| fs.get(c.idx).copied().unwrap_or("");
    let id = |c: &Col| match field(c) {
        "" => Err(format!(
            "line {ln}, column \"{}\": empty {} id",
            c.name, c.name
        )),
        v => Ok(v.to_string()),
    };
    let (contact, record) = (id(&lay.contact)?, id(&lay.record)?);
    let x = number(field(&lay.x), ln, &lay.x)?;
    let force = sign * number(field(&lay.force_lat), ln, &lay.force_lat)?;
    let load = number(field(&lay.force_normal), ln, &lay.force_normal)?;
    let cycle = match &lay.cycle {
        Some(c) => Some(cycle_number(field(c), ln, c)?),
        None => None,
    };
    let segment = lay.segment.as_ref().map(|c| field(c).to_string());
    Ok(Row {
        ln,
        contact,
        record,
        x,
        force,
        load,
        load_text: field(&lay.force_normal),
        segment,
        cycle,
    })
}

impl Contacts {
    /// Adds `row`: a new contact id starts the next contact, a new record id within the
    /// contact the next record; the sample goes to that record.
    fn add(&mut self, row: Row<'_>, lay: &Layout) -> std::result::Result<(), String> {
        let Row {
            ln,
            contact,
            record,
            x,
            force,
            load,
            load_text,
            segment,
            cycle,
        } = row;
        // A new contact id closes the open contact; one met before is refused.
        if self.open.as_ref().is_none_or(|o| o.contact.id != contact) {
            self.next_contact(contact, ln, lay)?;
        }
        let Some(o) = self.open.as_mut() else {
            return Ok(());
        };
        // A new record id within the contact starts the next record; one met before is refused.
        if (o.contact.records.last()).is_none_or(|r| r.id != record) {
            o.next_record(record, load, ln, lay)?;
        }
        let Some(r) = o.contact.records.last_mut() else {
            return Ok(());
        };
        if (load - r.load).abs() > LOAD_ABS_TOL.max(LOAD_REL_TOL * r.load.abs().max(load.abs())) {
            let (name, l0, c) = (&lay.force_normal.name, r.lines[0], &o.contact.id);
            let (v, v0) = (load_text, r.load);
            return Err(format!(
                "line {ln}, column \"{name}\": load set point {v} differs from the record's on \
                 line {l0} ({v0:e} N; record {} of contact {c} holds one load, give a new load a \
                 new record id)",
                r.id
            ));
        }
        r.x.push(x);
        r.force.push(force);
        r.lines.push(ln);
        if let (Some(v), Some(s)) = (r.segment.as_mut(), segment) {
            v.push(s);
        }
        if let (Some(v), Some(c)) = (r.cycle.as_mut(), cycle) {
            v.push(c);
        }
        Ok(())
    }

    /// Contact `contact` begun on line `ln`: the open contact closed, a new one opened. A
    /// contact id met before is refused.
    fn next_contact(
        &mut self,
        contact: String,
        ln: usize,
        lay: &Layout,
    ) -> std::result::Result<(), String> {
        if let Some(l0) = self.began.get(&contact) {
            let name = &lay.contact.name;
            return Err(format!(
                "line {ln}, column \"{name}\": contact {contact} again, after another \
                 contact (its rows began on line {l0}; each contact's rows must be \
                 contiguous, a new id is a fresh contact)"
            ));
        }
        self.began.insert(contact.clone(), ln);
        if let Some(o) = self.open.take() {
            self.done.push(close(o, lay)?);
        }
        self.open = Some(Open {
            contact: LateralFileContact {
                id: contact,
                records: Vec::new(),
            },
            began: HashMap::new(),
        });
        Ok(())
    }

    /// The contacts in file order, the open one closed.
    fn finish(mut self, lay: &Layout) -> std::result::Result<Vec<LateralFileContact>, String> {
        if let Some(o) = self.open.take() {
            self.done.push(close(o, lay)?);
        }
        Ok(self.done)
    }
}

impl Open {
    /// Record `record` at load set point `load` begun on line `ln`: the last record checked,
    /// a new one started. A record id met before within the contact is refused.
    fn next_record(
        &mut self,
        record: String,
        load: f64,
        ln: usize,
        lay: &Layout,
    ) -> std::result::Result<(), String> {
        if let Some(l0) = self.began.get(&record) {
            let (name, c) = (&lay.record.name, &self.contact.id);
            return Err(format!(
                "line {ln}, column \"{name}\": record {record} of contact {c} again, after \
                 another record (its rows began on line {l0}; each record's rows must be \
                 contiguous)"
            ));
        }
        if let Some(r) = self.contact.records.last() {
            enough(r, &self.contact.id, lay)?;
        }
        self.began.insert(record.clone(), ln);
        self.contact.records.push(LateralFileRecord {
            id: record,
            load,
            x: Vec::new(),
            force: Vec::new(),
            lines: Vec::new(),
            segment: lay.segment.as_ref().map(|_| Vec::new()),
            cycle: lay.cycle.as_ref().map(|_| Vec::new()),
        });
        Ok(())
    }
}

/// The contact of `o`, its last record checked.
fn close(o: Open, lay: &Layout) -> std::result::Result<LateralFileContact, String> {
    if let Some(r) = o.contact.records.last() {
        enough(r, &o.contact.id, lay)?;
    }
    Ok(o.contact)
}

/// Refuses a record of fewer than 2 samples (no lateral motion to fit).
fn enough(r: &LateralFileRecord, contact: &str, lay: &Layout) -> std::result::Result<(), String> {
    if r.x.len() >= 2 {
        return Ok(());
    }
    let (ln, name) = (r.lines.first().copied().unwrap_or(0), &lay.record.name);
    Err(format!(
        "line {ln}, column \"{name}\": record {} of contact {contact} has {} sample (a record \
         needs at least 2: the base positions of a lateral ramp at one load)",
        r.id,
        r.x.len()
    ))
}

/// The cycle number of field `s` of column `c` on line `ln`.
fn cycle_number(s: &str, ln: usize, c: &Col) -> std::result::Result<u32, String> {
    s.parse::<u32>().map_err(|_| {
        format!(
            "line {ln}, column \"{}\": \"{s}\" is not a cycle number (a non-negative integer)",
            c.name
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::records::lateral_file::LateralSign;
    use approx::assert_relative_eq;

    /// Reads `text` as the file `lateral.csv` with `sign`.
    fn read_str(text: &str, sign: LateralSign) -> Result<LateralFile> {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("lateral.csv");
        std::fs::write(&p, text).unwrap();
        read_lateral(&p, &LateralReadOptions { sign })
    }

    #[test]
    fn grouping_units_and_sign() {
        let text = "# a comment\nContact;record;X_um;force_lat_pN;force_normal_uN;cycle\n\
                    a;1;0;5;0.02;0\na;1;0.001;-5;0.02;0\n\na;2;0.002;1;0.05;1\na;2;0;2;0.05;1\n\
                    b;1;0;0;0.1;0\nb;1;1e-3;3;0.1;0\n";
        let f = read_str(text, LateralSign::Lever).unwrap();
        let ids: Vec<(&str, usize)> = (f.contacts.iter())
            .map(|c| (c.id.as_str(), c.records.len()))
            .collect();
        assert_eq!(ids, [("a", 2), ("b", 1)]);
        let r = &f.contacts[0].records[1];
        assert_eq!((r.id.as_str(), r.lines.as_slice()), ("2", &[6usize, 7][..]));
        assert_eq!(r.cycle.as_deref(), Some(&[1u32, 1][..]));
        assert!(r.segment.is_none());
        // 0.05 uN = 5e-8 N, 0.002 um = 2e-9 m, 1 pN on the lever = −1e-12 N on the tip.
        assert_relative_eq!(r.load, 5e-8, max_relative = 1e-15);
        assert_relative_eq!(r.x[0], 2e-9, max_relative = 1e-15);
        assert_relative_eq!(r.force[0], -1e-12, max_relative = 1e-15);
        assert_eq!(f.columns.x, "X_um");
        let recs = f.contacts[0].records();
        assert_eq!(recs.len(), 2);
        assert_relative_eq!(recs[0].load, 2e-8, max_relative = 1e-15);
        assert_eq!(recs[0].x, &f.contacts[0].records[0].x[..]);
    }

    #[test]
    fn missing_column_lists_the_contract_and_what_was_found() {
        let e = read_str("contact,record,x_nm,force_normal_nN\n", LateralSign::Tip)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("lateral.csv: line 1: no force_lat_<unit> column (a lateral file needs"),
            "{e}"
        );
        assert!(e.contains("columns found: \"contact\", \"record\""), "{e}");
        let e = read_str(
            "contact,record,x,force_lat_nN,force_normal_nN\n",
            LateralSign::Tip,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("line 1, column \"x\": no unit (name it x_<unit>"),
            "{e}"
        );
    }
}
