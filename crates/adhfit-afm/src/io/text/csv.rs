//! Plain CSV/TSV curves with unit-suffixed headers: the delimiter (comma, tab or semicolon) is
//! the header's most frequent; the header names a distance column `h_<u>`, `separation_<u>`,
//! `distance_<u>`, `z_<u>`, `tip_<u>` or `tip_position_<u>` (u = m, mm, um, nm, pm; `z` and
//! `tip` are the tip position), or a raw cantilever height `height_<u>` or `piezo_<u>` (tip =
//! height + force / spring constant, which must then be given), a force column `force_<u>` or
//! `f_<u>` (u = N, mN, uN, nN, pN), optionally `segment` (approach/retract, extend/retract, …;
//! `pause` rows are skipped) and optionally `curve`: a file of several curves, each curve's
//! rows contiguous, a change of the value starting the next (what `adhfit convert` writes;
//! other columns, such as its `time_s` and `height_measured_m`, are not read). Names and units
//! are case-insensitive. Metadata comments (`# spring_constant_n_m = K`, `# curve N: …`; see
//! docs/reference/formats.md, force-curve files) give each curve's spring constant, sensitivity,
//! position, grid index and imaging mode. This is the generic text table: it reads any text
//! that no more specific format claims.

use crate::io::base::options::ReadOptions;
use crate::io::text::columns::{missing, read_rows, unit_col, Col, Distance, Layout};
use crate::io::text::csv_meta::{self, CsvMeta, Note};
use crate::io::text::format::{Format, Sniff, TextCurve};
use crate::io::text::lines::{delimiter, fields, Failure, Head, Line, Lines};
use crate::io::text::units::Dimension;

/// The format's registry entry.
pub(crate) const FORMAT: Format = Format {
    name: "csv",
    extensions: &["csv", "tsv", "txt"],
    sniff,
    read,
};

/// Column-name prefixes of the distance columns (before `_<unit>`, any case).
const DISTANCE_NAMES: [&str; 8] = [
    "h",
    "separation",
    "distance",
    "z",
    "tip",
    "tip_position",
    "height",
    "piezo",
];

/// Column-name prefixes of the force columns.
const FORCE_NAMES: [&str; 2] = ["force", "f"];

/// Possible when the header names a distance and a force column (whatever their units, so
/// that a wrong unit is still read and refused with its message), else the fallback reader.
fn sniff(head: &Head) -> Sniff {
    let Some(first) = &head.first else {
        return Sniff::Fallback;
    };
    let prefixes: Vec<String> = fields(&first.text, delimiter(&first.text))
        .iter()
        .map(|n| n.rsplit_once('_').map_or(*n, |(p, _)| p).to_lowercase())
        .collect();
    let has = |names: &[&str]| prefixes.iter().any(|p| names.contains(&p.as_str()));
    match has(&DISTANCE_NAMES) && has(&FORCE_NAMES) {
        true => Sniff::Possible,
        false => Sniff::Fallback,
    }
}

/// Reads the curves: the first data line is the header; the metadata comments before it and
/// between the rows give their metadata.
fn read(head: Head, lines: &mut Lines<'_>, opts: &ReadOptions) -> Result<Vec<TextCurve>, Failure> {
    let header = head
        .first
        .ok_or("no header line: the file is empty or has only comments")?;
    let mut notes = Vec::new();
    for (i, text) in head.pre.iter().enumerate() {
        let line = Line {
            number: i + 1,
            text: text.clone(),
        };
        notes.extend(csv_meta::parse(&line)?);
    }
    let file = (notes.iter().filter(|n| n.curve.is_none()))
        .fold(CsvMeta::default(), |m, n| m.under(&n.meta));
    let lay = layout(&header.text, header.number, opts, file.spring_constant)?;
    lines.keep_comments(csv_meta::is_note);
    let rows = read_rows(&lay, None, lines, opts)?;
    for l in lines.take_kept() {
        notes.extend(csv_meta::parse(&l)?);
    }
    let keys: Vec<&str> = (rows.iter())
        .map(|r| r.key.as_deref().unwrap_or("0"))
        .collect();
    if let Some(n) = (notes.iter()).find(|n| n.curve.as_deref().is_some_and(|c| !keys.contains(&c)))
    {
        let (ln, c) = (n.line, n.curve.as_deref().unwrap_or(""));
        let have = keys.join(", ");
        return Err(format!(
            "line {ln}: metadata for curve {c}, but the file has no curve {c} (its curves: {have})"
        )
        .into());
    }
    let of = |key: &str| -> CsvMeta {
        let own = notes
            .iter()
            .filter(|n: &&Note| n.curve.as_deref() == Some(key));
        own.fold(file.clone(), |m, n| m.under(&n.meta))
    };
    let curves = rows.into_iter().map(|r| {
        let m = of(r.key.as_deref().unwrap_or("0"));
        let mut curve = r.curve;
        curve.spring_constant = opts.spring_constant.or(m.spring_constant);
        TextCurve {
            curve,
            meta: m.meta,
        }
    });
    Ok(curves.collect())
}

/// At most one column of a kind; `name` gives a column's name for the message.
pub(crate) fn single<T>(
    mut v: Vec<T>,
    name: fn(&T) -> &str,
    what: &str,
    line: usize,
) -> Result<Option<T>, String> {
    if let [a, b, ..] = v.as_slice() {
        let (a, b) = (name(a), name(b));
        let msg = format!("two {what} columns, \"{a}\" and \"{b}\" (keep one)");
        return Err(format!("line {line}: {msg}"));
    }
    Ok(v.pop())
}

/// A distance column and how it maps to h.
struct DistanceCol {
    col: Col,
    distance: Distance,
}

/// The layout of header line `line`; `file_k` is the spring constant [N/m] of the file's
/// metadata comment, if any.
fn layout(
    header: &str,
    line: usize,
    opts: &ReadOptions,
    file_k: Option<f64>,
) -> Result<Layout, String> {
    let delim = delimiter(header);
    let names: Vec<String> = fields(header, delim)
        .iter()
        .map(|s| s.to_string())
        .collect();
    let (mut dist, mut force, mut segment, mut raw) = (vec![], vec![], vec![], vec![]);
    let mut curve = vec![];
    for (idx, name) in names.iter().enumerate() {
        let (prefix, unit) = name.rsplit_once('_').unwrap_or((name, ""));
        let len = |distance| {
            let col = unit_col(idx, name, (prefix, unit), Dimension::Length, line)?;
            Ok::<_, String>(DistanceCol { col, distance })
        };
        match prefix.to_lowercase().as_str() {
            "h" => dist.push(len(Distance::Overlap)?),
            "separation" | "distance" => dist.push(len(Distance::Separation)?),
            "z" | "tip" | "tip_position" => dist.push(len(Distance::Tip)?),
            "height" | "piezo" => {
                raw.push(name.clone());
                dist.push(len(Distance::Tip)?)
            }
            "force" | "f" => {
                force.push(unit_col(idx, name, (prefix, unit), Dimension::Force, line)?)
            }
            "segment" if unit.is_empty() => segment.push(Col::new(idx, name, 1.0)),
            "curve" if unit.is_empty() => curve.push(Col::new(idx, name, 1.0)),
            _ => {}
        }
    }
    let what = "distance column (h_<unit>, separation_<unit>, distance_<unit>, z_<unit>, \
                tip_<unit>, or a raw height_<unit> or piezo_<unit> with the spring constant)";
    let dist = single(dist, |d| &d.col.name, "distance", line)?;
    let DistanceCol {
        col: dist,
        distance,
    } = dist.ok_or_else(|| missing(line, what, &names))?;
    let what = "force column (force_<unit> or f_<unit>)";
    let force =
        single(force, |c| &c.name, "force", line)?.ok_or_else(|| missing(line, what, &names))?;
    let segment = single(segment, |c| &c.name, "segment", line)?;
    let curve = single(curve, |c| &c.name, "curve", line)?;
    // A raw cantilever base height: the tip is the height plus the deflection F/k.
    let deflection_k = match raw.first() {
        Some(name) => Some(opts.spring_constant.or(file_k).ok_or_else(|| {
            format!(
                "line {line}, column \"{name}\": a raw height needs the cantilever spring \
                 constant for the tip position = height + force / k (give --spring-constant, or \
                 spring_constant_n_m in the experiment file or a \"# spring_constant_n_m = K\" \
                 line before the header; or name the column tip_<unit> if it is the tip \
                 position already)"
            )
        })?),
        None => None,
    };
    Ok(Layout {
        names,
        line,
        delim,
        dist,
        distance,
        force,
        segment,
        curve,
        deflection_k,
        spring_constant: file_k,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::curves::open::read_curve;
    use crate::io::curves::test_support::{edit, fails, good, read_ok, read_str};
    use adhfit_core::error::Error;
    use approx::assert_relative_eq;
    use std::path::Path;

    #[test]
    fn plain_csv_tsv_and_semicolon() {
        let c = read_ok(&good().join("\n"));
        assert_eq!(
            (c.h.len(), c.retract_start, c.lines[0], c.lines[11]),
            (12, 6, 2, 13)
        );
        assert_relative_eq!(c.h[0], -5e-9);
        assert_relative_eq!(c.force[6], 2.3e-9);
        assert_eq!((c.approach().0.len(), c.retract().1.len()), (6, 6));
        assert!(c.name.ends_with("curve.csv") && c.spring_constant.is_none());
        // Tab, separation in µm, force in pN, no segment column: split at the maximum overlap.
        let seps = [5.0, 4.0, 3.0, 2.0, 1.0, 0.5, 1.0, 2.0, 3.0, 4.0, 5.0];
        let rows: String = seps
            .iter()
            .map(|x| format!("7\t{x}\t{}\n", 10.0 * (6.0 - x)))
            .collect();
        let opts = ReadOptions {
            spring_constant: Some(0.1),
            ..ReadOptions::default()
        };
        let c = read_str(&format!("time_s\tSeparation_µm\tforce_pN\n{rows}"), &opts).unwrap();
        assert_eq!((c.retract_start, c.spring_constant), (6, Some(0.1)));
        assert_relative_eq!(c.h[5], -0.5e-6);
        assert_relative_eq!(c.force[0], 10e-12);
        // Semicolons, comments and blank lines before the header and between rows.
        // Units um and uN.
        let body = good().join("\n").replace(',', ";").replace("_n", "_u");
        let body = body.replacen("\n-3;", "\n# mid\n\n-3;", 1);
        let c = read_ok(&format!("# exported\n  # by hand\n\n{body}\n\n"));
        assert_eq!((c.h.len(), c.lines[0], c.lines[1]), (12, 5, 8));
        assert_relative_eq!(c.h[1], -3e-6);
    }

    #[test]
    fn tip_columns_are_oriented_towards_contact() {
        for sign in [1, -1] {
            let z = |i: i32| sign * if i < 6 { i } else { 10 - i };
            let with: String = (0..11).map(|i| format!("{},1,{}\n", z(i), i / 6)).collect();
            let without: String = (0..11).map(|i| format!("{}\t1\n", z(i))).collect();
            for text in [
                format!("z_nm,f_nN,segment\n{with}"),
                format!("tip_nm\tN\n{without}"),
            ] {
                let c = read_ok(&text.replace("\tN", "\tforce_nN"));
                assert_eq!(c.retract_start, 6);
                assert_relative_eq!(c.h[5], 5e-9);
            }
        }
    }

    #[test]
    fn raw_heights_get_the_deflection_with_the_spring_constant() {
        // The base moves 10 nm down and back up; the force rises to 20 nN; k = 4 N/m, so the
        // cantilever bends up by F/k = 5 nm at the turning point and the tip travels only
        // 5 nm: tip = height + F/k, h = −tip.
        let rows: String = (0..11)
            .map(|i| {
                let z = if i < 6 { 10 - 2 * i } else { 2 * (i - 5) };
                let f = if i < 6 { 4 * i } else { 4 * (10 - i) };
                format!("{};{}\n", f64::from(z) * 1e-3, f64::from(f) * 1e-3)
            })
            .collect();
        let text = format!("Height_um;Force_uN\n{rows}");
        let k4 = ReadOptions {
            spring_constant: Some(4.0),
            ..ReadOptions::default()
        };
        let c = read_str(&text, &k4).unwrap();
        // No segment column: the raw height's turning point (point 5, z = 0) starts the
        // retract, as an instrument's own segments start it.
        assert_eq!(c.retract_start, 5);
        for (i, &h) in c.h.iter().enumerate() {
            let i = i as i32;
            let (z, f) = if i < 6 {
                (10 - 2 * i, 4 * i)
            } else {
                (2 * (i - 5), 4 * (10 - i))
            };
            let tip = f64::from(z) * 1e-9 + f64::from(f) * 1e-9 / 4.0;
            assert_relative_eq!(h, -tip, max_relative = 1e-12);
        }
        assert_eq!(c.spring_constant, Some(4.0));
        // mN forces and mm lengths scale like the others.
        let c = read_ok("h_mm,f_mN\n0,0\n1,1\n2,2\n3,3\n4,4\n5,5\n4,4\n3,3\n2,2\n1,1\n0,0\n");
        assert_relative_eq!(c.h[5], 5e-3);
        assert_relative_eq!(c.force[5], 5e-3);
        fails! {
            text.clone() => "line 1, column \"Height_um\": a raw height needs the cantilever \
                spring constant|give --spring-constant";
        }
    }

    /// `rows` under `header` as the file `curves.csv`, read as a [`CurveFile`].
    fn open(text: &str) -> (tempfile::TempDir, adhfit_core::Result<crate::io::CurveFile>) {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("curves.csv");
        std::fs::write(&p, text).unwrap();
        let f = crate::io::CurveFile::open(&p, &ReadOptions::default());
        (dir, f)
    }

    /// Curve `n`'s rows in `adhfit convert`'s layout: extend, pause, retract (tip positions
    /// from 10 nm down to 5 nm and back, offset by `n` nm).
    fn converted(n: usize) -> String {
        let row = |i: usize| {
            let (seg, z) = match i {
                0..6 => ("extend", 10 - i),
                6..8 => ("pause", 5),
                _ => ("retract", i - 3),
            };
            let tip = (z + n) as f64 * 1e-9;
            format!("{n},{seg},{}e-3,,,{}e-9,{tip:e}\n", i, 10 - z)
        };
        (0..14).map(row).collect()
    }

    const HEADER: &str =
        "curve,segment,time_s,height_measured_m,height_piezo_m,force_n,tip_position_m\n";

    #[test]
    fn a_curve_column_splits_curves_and_pauses_are_skipped() {
        let text = format!(
            "# spring_constant_n_m = 0.5\n# curve 0: x_m = 1e-6; grid = [3, 4]\n{HEADER}{}\
             # curve 1: spring_constant_n_m = 2e-2; imaging_mode = creep-compliance\n{}",
            converted(0),
            converted(1)
        );
        let (_dir, f) = open(&text);
        let f = f.unwrap();
        assert_eq!((f.len(), f.format()), (2, "csv"));
        let c = f.curve(0).unwrap();
        assert!(c.name.ends_with("curves.csv#0"), "{}", c.name);
        // 6 extend rows, 2 pauses skipped, 6 retract rows; h = −tip, lines as in the file.
        assert_eq!((c.h.len(), c.retract_start), (12, 6));
        assert_eq!((c.lines[0], c.lines[5], c.lines[6]), (4, 9, 12));
        assert_eq!(c.h[0].to_bits(), (-1e-8f64).to_bits());
        assert_eq!(c.force[5].to_bits(), 5e-9f64.to_bits());
        assert_eq!(c.spring_constant, Some(0.5));
        let m = f.meta(0).unwrap();
        assert_eq!((m.x_m, m.y_m, m.grid), (Some(1e-6), None, Some([3, 4])));
        // Curve 1: its own spring constant over the file's; its imaging mode refuses the fit.
        let m = f.meta(1).unwrap();
        assert_eq!(m.spring_constant_n_m, Some(2e-2));
        assert_eq!(m.imaging_mode, Some("creep-compliance"));
        let e = f.curve(1).unwrap_err().to_string();
        assert!(
            e.contains("curves.csv: curve 1: is a creep-compliance curve"),
            "{e}"
        );
        assert!(
            e.contains("force–distance fitting needs extend/retract segments"),
            "{e}"
        );
        // One curve value: one curve, named by the path.
        let (_dir, f) = open(&format!("{HEADER}{}", converted(3)));
        let f = f.unwrap();
        assert_eq!(f.len(), 1);
        assert!(f.curve(0).unwrap().name.ends_with("curves.csv"));
    }

    #[test]
    fn curves_must_be_contiguous_and_notes_must_name_a_curve() {
        let (a, b) = (converted(0), converted(1));
        let (half, rest) = a.split_at(a.find("0,pause").unwrap());
        let text = format!("{HEADER}{half}{b}{rest}");
        let (_dir, f) = open(&text);
        let e = f.err().unwrap().to_string();
        assert!(
            e.contains(
                "line 22, column \"curve\": curve 0 again, after another curve (its rows \
                        began on line 2; each curve's rows must be contiguous)"
            ),
            "{e}"
        );
        for (text, want) in [
            (
                format!("# curve 7: x_m = 1\n{HEADER}{a}"),
                "line 1: metadata for curve 7, but the file has no curve 7 (its curves: 0)",
            ),
            (
                format!(
                    "{HEADER}{}",
                    a.replace("extend", "pause").replace("retract", "pause")
                ),
                "line 2 to line 15: only pause rows, no approach or retract (column \"segment\")",
            ),
            (
                format!("{HEADER}{a}").replace("0,pause,6e-3", "0,pause,6e-3,"),
                "line 8: 8 fields",
            ),
            (
                format!("# sensitivity_m_v = 0\n{HEADER}{a}"),
                "line 1: metadata \"sensitivity_m_v = 0\": \"0\" is not a positive number",
            ),
            (
                "curve,curve,h_nm,force_nN\n0,0,1,1\n".to_string(),
                "line 1: two curve columns",
            ),
        ] {
            let (_dir, f) = open(&text);
            let e = f.err().unwrap().to_string();
            assert!(e.contains(want), "{e}");
        }
    }

    #[test]
    fn a_file_spring_constant_comment_serves_raw_heights() {
        let rows: String = (0..11)
            .map(|i| {
                let z = if i < 6 { 10 - 2 * i } else { 2 * (i - 5) };
                let f = if i < 6 { 4 * i } else { 4 * (10 - i) };
                format!("{z},{f}\n")
            })
            .collect();
        let with = format!("# spring_constant_n_m = 4\nheight_nm,force_nN\n{rows}");
        let c = read_ok(&with);
        assert_eq!(c.spring_constant, Some(4.0));
        assert_relative_eq!(c.h[5], -(0.0 + 20e-9 / 4.0), max_relative = 1e-12);
        // An override replaces the comment's value.
        let opts = ReadOptions {
            spring_constant: Some(8.0),
            ..ReadOptions::default()
        };
        let c = read_str(&with, &opts).unwrap();
        assert_eq!(c.spring_constant, Some(8.0));
        assert_relative_eq!(c.h[5], -(20e-9 / 8.0), max_relative = 1e-12);
        fails! {
            format!("height_nm,force_nN\n{rows}") => "\"# spring_constant_n_m = K\" line";
        }
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let (g, few) = (good().join("\n"), [&good()[..2], &good()[5..]].concat());
        let flat: String = (0..12).map(|i| format!("1,{i},{}\n", i / 6)).collect();
        let half: String = (0..12)
            .map(|i| format!("{},{i},{}\n", (i - 5).max(1), i / 6))
            .collect();
        let late: String = [1, 2, 3, 4, 5, 6, 7, 8, 7, 6]
            .map(|h| format!("{h},0\n"))
            .concat();
        fails! {
            g.replace("h_nm", "h_furlong") => "line 1, column \"h_furlong\": unknown length unit \
                \"furlong\" (use m, mm, um, nm, pm)";
            g.replace("force_nN", "force_kg") => "line 1, column \"force_kg\": unknown force unit";
            g.replace("force_nN", "Force") => "line 1, column \"Force\": no unit";
            g.replace("h_nm", "time_s") => "line 1: no distance column|\"time_s\", \"force_nN\"";
            g.replace("force_nN", "time_s") => "line 1: no force column|\"h_nm\", \"time_s\"";
            g.replace("segment", "segment,z_m") => "line 1: two distance|\"h_nm\" and \"z_m\"";
            edit(4, "-1,abc,approach") => "line 4, column \"force_nN\": \"abc\" is not a number";
            edit(3, "NaN,1,approach") => "line 3, column \"h_nm\": \"NaN\" is not finite";
            edit(9, "1,-inf,retract") => "line 9, column \"force_nN\": \"-inf\" is not finite";
            edit(5, "1,2") => "line 5: 2 fields, but the header on line 1|\"segment\" is missing";
            edit(5, "1,2,a,7") => "line 5: 4 fields|more fields than columns";
            edit(6, "3,1,sideways") => "line 6, column \"segment\": unknown segment label";
            edit(10, "1,0,approach") => "line 10, column \"segment\"|began on line 8";
            "h_nm;force_nN\n1,5;2\n" => "line 2, column \"h_nm\"|decimal separator";
            "h_nm,force_nN\n# nothing\n\n" => "line 1: no data rows";
            "" => "empty";
            "# only a comment\n\n" => "empty";
            few.join("\n") => "approach has 3 points (line 2 to line 4)|column \"segment\"";
            format!("h_nm,force_nN,segment\n{flat}") => "the curve (line 2 to line 13) does \
                not move: h is constant (column \"h_nm\"); is this the distance column?";
            format!("h_nm,force_nN,segment\n{half}") => "the approach (line 2 to line 7) does \
                not move: h is constant (column \"h_nm\")";
            format!("h_nm,force_nN\n{late}") => "retract has 2 points (line 10 to line 11)|no \
                segment column|\"h_nm\" on line 9";
        }
        let e = read_curve(Path::new("/nonexistent/curve.csv")).unwrap_err();
        assert!(matches!(e, Error::Io { .. }) && e.to_string().contains("curve.csv"));
    }
}
