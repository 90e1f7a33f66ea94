//! Force–distance curves: reading AFM data (the afmformats text export, or a plain CSV/TSV with
//! unit-suffixed headers), validation and CSV output.
//!
//! Conventions are the model's: the overlap `h` [m] grows as the probe pushes into the sample
//! (its zero, the contact point, is not known and is fitted); the force [N] is positive when
//! repulsive. Read errors name the file, the 1-based line and the column.

use crate::error::{Error, Result};
use std::io::Write as _;
use std::path::Path;

/// Minimum number of points in each segment (approach and retract).
pub const MIN_POINTS: usize = 5;

/// Options for [`ForceCurve::read_with`].
#[derive(Debug, Clone, Default)]
pub struct ReadOptions {
    /// Cantilever spring constant [N/m]; overrides the file's metadata. afmformats heights need
    /// it for the deflection correction (tip position = height + force / spring constant).
    pub spring_constant: Option<f64>,
    /// Keep every `stride`-th data row (0 and 1 keep all). The file is read line by line and
    /// every row is still checked, so a curve too large for memory at full resolution can be
    /// read decimated.
    pub stride: usize,
}

/// One measured (or synthetic) force–distance curve in SI units, in the model's convention.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceCurve {
    /// Display name (the file name as given).
    pub name: String,
    /// Overlap h [m] in data coordinates: grows as the probe pushes into the sample; the contact
    /// point (h = 0) is not known yet (a fit shifts it).
    pub h: Vec<f64>,
    /// Normal force [N], positive = repulsive (pushing), negative = attractive.
    pub force: Vec<f64>,
    /// Index of the first retract point: `h[..retract_start]` is the approach, the rest the
    /// retract.
    pub retract_start: usize,
    /// Cantilever spring constant [N/m] if known from metadata (afmformats) or given.
    pub spring_constant: Option<f64>,
    /// 1-based line number in the file of each point (for messages); empty for in-memory curves.
    pub lines: Vec<usize>,
}

type Msg<T> = std::result::Result<T, String>;

/// How a distance column maps to the overlap h.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// `h_<u>`: h = value.
    Overlap,
    /// `separation_<u>`, `distance_<u>`: h = −value.
    Separation,
    /// `z_<u>`, `tip_<u>`, afmformats heights: h = ±value, the sign making the approach move in.
    Tip,
}

/// A column used: index in the row, name as written, SI value = field / `per_si`, and (for the
/// distance column) how it maps to h.
struct Col {
    idx: usize,
    name: String,
    per_si: f64,
    kind: Kind,
}

/// The header: all column names, its 1-based line, the delimiter and the columns used.
struct Layout {
    names: Vec<String>,
    line: usize,
    delim: char,
    dist: Col,
    force: Col,
    segment: Option<Col>,
    /// Spring constant [N/m] of the deflection correction `height + force / k`, if it applies.
    deflection_k: Option<f64>,
}

impl ForceCurve {
    /// Builds a curve from overlaps `h` [m] and forces `force` [N]; `h[..retract_start]` is the
    /// approach, the rest the retract.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if the lengths differ, a value is not finite, a segment has
    /// fewer than [`MIN_POINTS`] points, or a segment's `h` does not change.
    pub fn new(
        name: impl Into<String>,
        h: Vec<f64>,
        force: Vec<f64>,
        retract_start: usize,
    ) -> Result<Self> {
        let hint = format!(" (retract_start = {retract_start}, {} points)", h.len());
        check(&h, &force, retract_start, &[], [&hint, ""])
            .map_err(|(field, reason)| Error::param(field, reason))?;
        let (name, spring_constant, lines) = (name.into(), None, Vec::new());
        Ok(Self {
            name,
            h,
            force,
            retract_start,
            spring_constant,
            lines,
        })
    }

    /// Reads a curve file with default [`ReadOptions`]; see [`ForceCurve::read_with`].
    ///
    /// # Errors
    /// As [`ForceCurve::read_with`].
    pub fn read(path: &Path) -> Result<Self> {
        Self::read_with(path, &ReadOptions::default())
    }

    /// Reads a curve file, detecting the format: the afmformats text export (a `# BEGIN
    /// METADATA` line; force [N], heights [m]; tip position = height + force / spring constant,
    /// h = −tip position) or a plain CSV/TSV (comma, tab or semicolon) whose header names a
    /// distance column `h_<u>`, `separation_<u>`, `distance_<u>`, `z_<u>` or `tip_<u>` (u = m,
    /// mm, um, nm, pm; `z` and `tip` are the tip position), or a raw cantilever height
    /// `height_<u>` or `piezo_<u>` (tip = height + force / `opts.spring_constant`, which is then
    /// required), a force column `force_<u>` or `f_<u>` (u = N, mN, uN, nN, pN) and optionally
    /// `segment`. Names and units are case-insensitive. The approach direction is read from
    /// the data (the tip moves into the sample on the approach). Without a segment column the
    /// retract starts after the maximum overlap.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be read; [`Error::Parse`] (naming line and column) if it
    /// is malformed or the curve fails the checks of [`ForceCurve::new`];
    /// [`Error::InvalidParameter`] if `opts.spring_constant` is not positive and finite.
    pub fn read_with(path: &Path, opts: &ReadOptions) -> Result<Self> {
        if let Some(k) = opts.spring_constant.filter(|&k| !positive(k)) {
            let reason = format!("must be a positive number [N/m], got {k}");
            return Err(Error::param("spring_constant", reason));
        }
        let file = std::fs::File::open(path).map_err(io_error(path))?;
        let curve = parse(std::io::BufReader::new(file), opts);
        let mut curve = curve.map_err(|e| match e {
            Failure::Io(source) => Error::Io {
                path: path.to_path_buf(),
                source,
            },
            Failure::Msg(message) => Error::Parse {
                path: path.to_path_buf(),
                message,
            },
        })?;
        curve.name = path.display().to_string();
        Ok(curve)
    }

    /// The approach segment: (overlap [m], force [N]).
    pub fn approach(&self) -> (&[f64], &[f64]) {
        let n = self.retract_start;
        (split(&self.h, n).0, split(&self.force, n).0)
    }

    /// The retract segment: (overlap [m], force [N]).
    pub fn retract(&self) -> (&[f64], &[f64]) {
        let n = self.retract_start;
        (split(&self.h, n).1, split(&self.force, n).1)
    }

    /// Writes the curve as CSV with the header `h_nm,force_nN,segment` (overlap [nm], force
    /// [nN], `approach`/`retract`); [`ForceCurve::read`] reads it back.
    ///
    /// # Errors
    /// [`Error::Io`] (path `<output>`) if writing fails.
    pub fn write_csv(&self, w: impl std::io::Write) -> Result<()> {
        let (io, mut w) = (io_error(Path::new("<output>")), std::io::BufWriter::new(w));
        writeln!(w, "h_nm,force_nN,segment").map_err(&io)?;
        for (i, (h, f)) in self.h.iter().zip(&self.force).enumerate() {
            let seg = ["approach", "retract"][usize::from(i >= self.retract_start)];
            writeln!(w, "{},{},{seg}", h * 1e9, f * 1e9).map_err(&io)?;
        }
        w.flush().map_err(&io)
    }
}

fn io_error(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn positive(k: f64) -> bool {
    k.is_finite() && k > 0.0
}

/// `v` split at `n` (all of `v` and nothing if `n` is past the end).
fn split(v: &[f64], n: usize) -> (&[f64], &[f64]) {
    v.split_at_checked(n).unwrap_or((v, &[]))
}

/// The text of a comment line (after `#`, trimmed), `None` for other lines.
fn comment(line: &str) -> Option<&str> {
    line.trim_start().strip_prefix('#').map(str::trim)
}

/// Splits a line into trimmed fields, dropping one pair of surrounding double quotes.
fn fields<'a>(line: &'a str, delim: char) -> Vec<&'a str> {
    let unquote = |t: &'a str| t.strip_prefix('"').and_then(|t| t.strip_suffix('"'));
    let field = |f: &'a str| unquote(f.trim()).map_or(f.trim(), str::trim);
    line.split(delim).map(field).collect()
}

fn min_max(v: &[f64]) -> (f64, f64) {
    let init = (f64::INFINITY, f64::NEG_INFINITY);
    v.iter().fold(init, |(lo, hi), &x| (lo.min(x), hi.max(x)))
}

/// SI divisor of a unit (lower case): an SI prefix (none, m, n, u/µ, p) and `base` (m, n or
/// s): the number of units in one SI unit.
pub(crate) fn si_divisor(unit: &str, base: &str) -> Option<f64> {
    match unit.strip_suffix(base)? {
        "" => Some(1.0),
        "m" => Some(1e3),
        "n" => Some(1e9),
        "u" | "µ" | "μ" => Some(1e6),
        "p" => Some(1e12),
        _ => None,
    }
}

fn col(idx: usize, name: &str, per_si: f64, kind: Kind) -> Col {
    let name = name.to_string();
    Col {
        idx,
        name,
        per_si,
        kind,
    }
}

fn missing(line: usize, what: &str, names: &[String]) -> String {
    let found: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
    let found = found.join(", ");
    format!("line {line}: no {what}; columns found: {found}")
}

/// Why reading failed: the file itself, or its content (message with line and column).
enum Failure {
    Io(std::io::Error),
    Msg(String),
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

/// The lines of a reader one at a time, numbered from 1, without line ends; a line that is
/// not UTF-8 is an error naming it.
struct Lines<R> {
    reader: R,
    buf: Vec<u8>,
    number: usize,
}

impl<R: std::io::BufRead> Lines<R> {
    fn next_line(&mut self) -> Option<std::result::Result<(usize, String), Failure>> {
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
                    Ok(t) => Ok((self.number, t.to_string())),
                    Err(_) => Err(format!("line {}: not UTF-8 text", self.number).into()),
                })
            }
        }
    }
}

fn parse(
    reader: impl std::io::BufRead,
    opts: &ReadOptions,
) -> std::result::Result<ForceCurve, Failure> {
    let data = |l: &str| !l.trim().is_empty() && comment(l).is_none();
    let mut lines = Lines {
        reader,
        buf: Vec::new(),
        number: 0,
    };
    // The lines before the first data line (comments, metadata), and that line.
    let mut pre: Vec<String> = Vec::new();
    let mut first: Option<(usize, String)> = None;
    while let Some(l) = lines.next_line() {
        let (n, l) = l?;
        if data(&l) {
            first = Some((n, l));
            break;
        }
        pre.push(l);
    }
    let pre_refs: Vec<&str> = pre.iter().map(String::as_str).collect();
    let afm = pre_refs
        .iter()
        .any(|l| comment(l) == Some("BEGIN METADATA"));
    let lay = if afm {
        afm_layout(&pre_refs, opts)?
    } else {
        let (n, header) = first
            .as_ref()
            .ok_or("no header line: the file is empty or has only comments")?;
        csv_layout(header, *n, opts)?
    };
    // afmformats: the first data line is a row; CSV: it is the header.
    let mut pending = if afm { first } else { None };
    let overlap = lay.dist.kind == Kind::Overlap;
    let sign = if overlap { 1.0 } else { -1.0 };
    let (mut h, mut force, mut at, mut retract_from) = (vec![], vec![], vec![], None);
    let stride = opts.stride.max(1);
    let mut row = 0usize;
    loop {
        let (ln, line) = match pending.take() {
            Some(l) => l,
            None => match lines.next_line() {
                Some(l) => l?,
                None => break,
            },
        };
        if !data(&line) {
            continue;
        }
        let (fs, ncols) = (fields(&line, lay.delim), lay.names.len());
        let field = |c: &Col| fs.get(c.idx).copied().unwrap_or("");
        if fs.len() != ncols {
            let (n, hl) = (fs.len(), lay.line);
            let which = (lay.names.get(n)).map_or("more fields than columns".into(), |c| {
                format!("column \"{c}\" is missing")
            });
            let msg = format!("{n} fields, but the header on line {hl} has {ncols} columns");
            return Err(format!("line {ln}: {msg} ({which})").into());
        }
        let d = number(field(&lay.dist), ln, &lay.dist)?;
        let f = number(field(&lay.force), ln, &lay.force)?;
        if let Some(c) = &lay.segment {
            match (is_retract(field(c), ln, c)?, retract_from) {
                (false, Some((_, rl))) => {
                    let (name, h) = (&c.name, "all approach rows must come before the retract");
                    return Err(format!(
                        "line {ln}, column \"{name}\": approach after the retract began on line \
                         {rl} ({h})"
                    )
                    .into());
                }
                (true, None) => retract_from = Some((h.len(), ln)),
                _ => {}
            }
        }
        row += 1;
        if !(row - 1).is_multiple_of(stride) {
            continue;
        }
        h.push(sign * (d + lay.deflection_k.map_or(0.0, |k| f / k)));
        force.push(f);
        at.push(ln);
    }
    if h.is_empty() {
        return Err(format!("line {}: no data rows after the header", lay.line).into());
    }
    // Tip positions: h = −tip unless that makes the approach move out of the sample.
    let seg_rs = (lay.segment.as_ref()).map(|_| retract_from.map_or(h.len(), |r| r.0));
    let ((lo, hi), h0) = (min_max(&h), h.first().copied().unwrap_or(0.0));
    let outwards = match seg_rs {
        Some(n) => h.get(n.wrapping_sub(1)).is_some_and(|&last| last < h0),
        None => hi - h0 < h0 - lo,
    };
    if lay.dist.kind == Kind::Tip && outwards {
        h.iter_mut().for_each(|x| *x = -*x);
    }
    let max = h.iter().enumerate().rev().max_by(|a, b| a.1.total_cmp(b.1));
    let imax = max.map_or(0, |m| m.0);
    let rs = seg_rs.unwrap_or(imax + 1);
    let dist = &lay.dist.name;
    let split_hint = match &lay.segment {
        Some(c) => format!(" (split by column \"{}\")", c.name),
        None => format!(
            " (no segment column: the retract starts after the maximum overlap, column \
             \"{dist}\" on line {})",
            at.get(imax).unwrap_or(&0)
        ),
    };
    let moves_hint = format!(" (column \"{dist}\")");
    check(&h, &force, rs, &at, [&split_hint, &moves_hint]).map_err(|(_, m)| Failure::Msg(m))?;
    let spring_constant = lay.deflection_k.or(opts.spring_constant);
    Ok(ForceCurve {
        name: String::new(),
        h,
        force,
        retract_start: rs,
        spring_constant,
        lines: at,
    })
}

fn number(s: &str, ln: usize, c: &Col) -> Msg<f64> {
    let why = match s.parse::<f64>() {
        Ok(v) if v.is_finite() => return Ok(v / c.per_si),
        Ok(_) => "is not finite (NaN and infinite values are not allowed)",
        Err(_) if s.contains(',') => "is not a number (use '.' as the decimal separator)",
        Err(_) => "is not a number",
    };
    Err(format!("line {ln}, column \"{}\": \"{s}\" {why}", c.name))
}

fn is_retract(s: &str, ln: usize, c: &Col) -> Msg<bool> {
    match s.to_lowercase().as_str() {
        "approach" | "0" | "a" | "extend" | "trace" => Ok(false),
        "retract" | "1" | "r" | "retrace" => Ok(true),
        _ => Err(format!(
            "line {ln}, column \"{}\": unknown segment label \"{s}\" (use approach/retract, 0/1, \
             a/r, extend/retract or trace/retrace)",
            c.name
        )),
    }
}

/// At most one column of a kind.
fn single(mut v: Vec<Col>, what: &str, line: usize) -> Msg<Option<Col>> {
    if let [a, b, ..] = v.as_slice() {
        let (a, b) = (&a.name, &b.name);
        let msg = format!("two {what} columns, \"{a}\" and \"{b}\" (keep one)");
        return Err(format!("line {line}: {msg}"));
    }
    Ok(v.pop())
}

fn csv_layout(header: &str, line: usize, opts: &ReadOptions) -> Msg<Layout> {
    let count = |d: &char| header.matches(*d).count();
    let delim = [',', ';', '\t'].into_iter().max_by_key(count);
    let delim = delim.unwrap_or(',');
    let names: Vec<String> = fields(header, delim)
        .iter()
        .map(|s| s.to_string())
        .collect();
    let (mut dist, mut force, mut segment, mut raw) = (vec![], vec![], vec![], vec![]);
    for (idx, name) in names.iter().enumerate() {
        let (prefix, unit) = name.rsplit_once('_').unwrap_or((name, ""));
        let u = unit.to_lowercase();
        let bad = |what, list| {
            let at = format!("line {line}, column \"{name}\"");
            match unit {
                "" => format!("{at}: no unit (name it {prefix}_<unit>, unit one of {list})"),
                _ => format!("{at}: unknown {what} unit \"{unit}\" (use {list})"),
            }
        };
        let len = |kind| match si_divisor(&u, "m") {
            Some(per_si) => Ok(col(idx, name, per_si, kind)),
            None => Err(bad("length", "m, mm, um, nm, pm")),
        };
        match prefix.to_lowercase().as_str() {
            "h" => dist.push(len(Kind::Overlap)?),
            "separation" | "distance" => dist.push(len(Kind::Separation)?),
            "z" | "tip" => dist.push(len(Kind::Tip)?),
            "height" | "piezo" => {
                raw.push(name.clone());
                dist.push(len(Kind::Tip)?)
            }
            "force" | "f" => {
                let per_si =
                    si_divisor(&u, "n").ok_or_else(|| bad("force", "N, mN, uN, nN, pN"))?;
                force.push(col(idx, name, per_si, Kind::Overlap));
            }
            "segment" if unit.is_empty() => segment.push(col(idx, name, 1.0, Kind::Overlap)),
            _ => {}
        }
    }
    let what = "distance column (h_<unit>, separation_<unit>, distance_<unit>, z_<unit>, \
                tip_<unit>, or a raw height_<unit> or piezo_<unit> with the spring constant)";
    let dist = single(dist, "distance", line)?.ok_or_else(|| missing(line, what, &names))?;
    let what = "force column (force_<unit> or f_<unit>)";
    let force = single(force, "force", line)?.ok_or_else(|| missing(line, what, &names))?;
    let segment = single(segment, "segment", line)?;
    // A raw cantilever base height: the tip is the height plus the deflection F/k.
    let deflection_k = match raw.first() {
        Some(name) => Some(opts.spring_constant.ok_or_else(|| {
            format!(
                "line {line}, column \"{name}\": a raw height needs the cantilever spring \
                 constant for the tip position = height + force / k (give --spring-constant, or \
                 spring_constant_n_m in the experiment file; or name the column tip_<unit> if it \
                 is the tip position already)"
            )
        })?),
        None => None,
    };
    Ok(Layout {
        names,
        line,
        delim,
        dist,
        force,
        segment,
        deflection_k,
    })
}

/// The afmformats layout; `pre` are the lines before the first data line.
fn afm_layout(pre: &[&str], opts: &ReadOptions) -> Msg<Layout> {
    let is = |i: &usize, w| pre.get(*i).and_then(|l| comment(l)) == Some(w);
    let b = (0..pre.len())
        .find(|i| is(i, "BEGIN METADATA"))
        .unwrap_or(0);
    let e = (b..pre.len()).find(|i| is(i, "END METADATA"));
    let e = e.ok_or_else(|| format!("line {}: no \"# END METADATA\" after this line", b + 1))?;
    let strip = |l: &&str| {
        let c = l.trim_start().strip_prefix('#').unwrap_or(l);
        c.strip_prefix(' ').unwrap_or(c).to_string()
    };
    let json: Vec<String> = pre.iter().take(e).skip(b + 1).map(strip).collect();
    let meta: serde_json::Value = serde_json::from_str(&json.join("\n")).map_err(|err| {
        let full = err.to_string();
        let short = full.split(" at line ").next().unwrap_or_default();
        format!(
            "line {}: metadata is not valid JSON: {short}",
            b + 1 + err.line()
        )
    })?;
    let header = (pre.iter().enumerate().skip(e + 1).rev())
        .find_map(|(i, l)| Some((i, comment(l).filter(|c| !c.is_empty())?)));
    let (hi, header) = header.ok_or_else(|| format!("line {}: no column header follows", e + 1))?;
    let names: Vec<String> = header.split('\t').map(|n| n.trim().to_string()).collect();
    let line = hi + 1;
    let find = |want: &str| {
        let mut it = names.iter().enumerate();
        let found = it.find(|(_, n)| n.eq_ignore_ascii_case(want));
        found.map(|(idx, n)| col(idx, n, 1.0, Kind::Tip))
    };
    let force = find("force").ok_or_else(|| missing(line, "\"force\" column", &names))?;
    let what = "\"height (measured)\" or \"height (piezo)\" column";
    let dist = (find("height (measured)").or_else(|| find("height (piezo)")))
        .ok_or_else(|| missing(line, what, &names))?;
    let meta_k = meta.get("spring constant").filter(|v| !v.is_null());
    if let (None, Some(v)) = (opts.spring_constant, meta_k) {
        if !v.as_f64().is_some_and(positive) {
            let l = pre.iter().position(|l| l.contains("\"spring constant\""));
            return Err(format!(
                "line {}: metadata \"spring constant\" = {v} is not a positive number [N/m] (give \
                 --spring-constant)",
                1 + l.unwrap_or(b)
            ));
        }
    }
    let k = opts.spring_constant.or(meta_k.and_then(|v| v.as_f64()));
    let k = k.ok_or_else(|| {
        format!(
            "no spring constant in the metadata (line {} to line {}) and none given; the tip \
             position = column \"{}\" + force / spring constant needs it (give --spring-constant)",
            b + 1,
            e + 1,
            dist.name
        )
    })?;
    let segment = find("segment");
    Ok(Layout {
        names,
        line,
        delim: '\t',
        dist,
        force,
        segment,
        deflection_k: Some(k),
    })
}

type Checked = std::result::Result<(), (&'static str, String)>;

/// The invariants of a curve, errors as (field, message). Points are named by `lines` (file
/// lines) or, if that is empty, by index; `hint` is appended to the messages about too few
/// points and about a constant h.
fn check(h: &[f64], f: &[f64], rs: usize, lines: &[usize], hint: [&str; 2]) -> Checked {
    let at = |i: usize| match lines.get(i) {
        Some(l) => format!("line {l}"),
        None => format!("point {i}"),
    };
    if h.len() != f.len() {
        let msg = format!("{} force values for {} overlaps", f.len(), h.len());
        return Err(("force", msg));
    }
    for (field, v) in [("h", h), ("force", f)] {
        if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err((field, format!("{}: {field} = {x} is not finite", at(i))));
        }
    }
    let (lo, hi) = min_max(h);
    if hi <= lo && h.len() > 1 {
        let (moves, span) = (hint[1], format!(" ({} to {})", at(0), at(h.len() - 1)));
        let msg = format!(
            "the curve{span} does not move: h is constant{moves}; is this the distance column?"
        );
        return Err(("h", msg));
    }
    let (approach, retract) = split(h, rs);
    let n0 = approach.len();
    for (seg, s, start) in [("approach", approach, 0), ("retract", retract, n0)] {
        let span = match s.len() {
            0 => String::new(),
            n => format!(" ({} to {})", at(start), at(start + n - 1)),
        };
        let (n, [more, moves]) = (s.len(), hint);
        if n < MIN_POINTS {
            let msg = format!("the {seg} has {n} points{span}, at least {MIN_POINTS} are needed");
            return Err(("retract_start", msg + more));
        }
        let (lo, hi) = min_max(s);
        if hi <= lo {
            let msg = format!("the {seg}{span} does not move: h is constant{moves}");
            return Err(("h", msg));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const EXAMPLE: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/afm/force-save-example.tab"
    );

    /// Header, six approach rows (h −5 … 5 nm), six retract rows (5 … −5 nm); comma-separated.
    fn good() -> Vec<String> {
        let row = |i: i32| {
            let (h, seg) = [(2 * i - 5, "approach"), (17 - 2 * i, "retract")][(i / 6) as usize];
            format!("{h},{},{seg}", f64::from(h) * 0.5 - f64::from(i / 6) * 0.2)
        };
        let mut v = vec!["h_nm,force_nN,segment".to_string()];
        v.extend((0..12).map(row));
        v
    }

    /// `good()` with line `n` (1-based) replaced by `line`.
    fn edit(n: usize, line: &str) -> String {
        let mut v = good();
        v[n - 1] = line.into();
        v.join("\n")
    }

    fn read_str(text: &str, opts: &ReadOptions) -> Result<ForceCurve> {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("curve.csv"), text).unwrap();
        ForceCurve::read_with(&dir.path().join("curve.csv"), opts)
    }

    fn read_ok(text: &str) -> ForceCurve {
        read_str(text, &ReadOptions::default()).unwrap()
    }

    /// Reading each text fails with a parse error naming the file and containing each
    /// `|`-separated part of the wanted message.
    macro_rules! fails {
        ($($text:expr => $want:expr;)*) => {$({
            let e = read_str(&$text, &ReadOptions::default()).unwrap_err();
            let msg = e.to_string();
            assert!(matches!(e, Error::Parse { .. }), "{msg}");
            for w in $want.split('|').chain(["curve.csv: "]) {
                assert!(msg.contains(w), "{msg:?} lacks {w:?}");
            }
        })*};
    }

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
        assert_eq!(c.retract_start, 6);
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
        let e = ForceCurve::read(Path::new("/nonexistent/curve.csv")).unwrap_err();
        assert!(matches!(e, Error::Io { .. }) && e.to_string().contains("curve.csv"));
    }

    #[test]
    fn afmformats_example() {
        let c = ForceCurve::read(Path::new(EXAMPLE)).unwrap();
        let k = 0.02230065831827453;
        assert_eq!((c.h.len(), c.lines[0]), (8400, 35));
        assert_relative_eq!(
            c.spring_constant.unwrap(),
            k,
            max_relative = 1e-16,
            epsilon = 0.0
        );
        let text = std::fs::read_to_string(EXAMPLE).unwrap();
        let rows: Vec<Vec<f64>> = (text.lines().filter(|l| !l.starts_with('#')))
            .map(|l| l.split('\t').map(|x| x.parse().unwrap()).collect())
            .collect();
        assert_eq!(c.retract_start, rows.iter().filter(|r| r[3] < 0.5).count());
        // The raw maximum is 5.31 nN: the 6 nN setpoint above the baseline of −0.66 nN.
        let fmax = c.force.iter().fold(f64::MIN, |a, &b| a.max(b));
        let above = fmax - c.force[..100].iter().sum::<f64>() / 100.0;
        assert!((5.5e-9..6.5e-9).contains(&above), "{fmax} {above}");
        let (a, _) = c.approach();
        assert!(a[a.len() - 1] > a[0]);
        assert_relative_eq!(
            c.h[0],
            -(rows[0][1] + rows[0][0] / k),
            max_relative = 1e-15,
            epsilon = 0.0
        );
    }

    #[test]
    fn afmformats_piezo_and_spring_constant() {
        let mut s = "# BEGIN METADATA\n# {\"n\": 12}\n# END METADATA\n#\n".to_string();
        s += "# force\theight (piezo)\tsegment\n";
        for i in 0..12 {
            s += &format!(
                "{}e-9\t{}e-6\t{}\n",
                i % 6,
                if i < 6 { 10 - i } else { i - 1 },
                i / 6
            );
        }
        fails! {
            s => "no spring constant|--spring-constant|column \"height (piezo)\"";
            s.replace("12}", "12") => "line 2: metadata is not valid JSON";
            s.replace("# END METADATA", "#") => "line 1: no \"# END METADATA\"";
            s.replace("\"n\": 12", "\"spring constant\": \"x\"") => "line 2: metadata \"spring";
            s.replace("force\t", "f\t") => "line 5: no \"force\" column|\"f\", \"height";
        }
        let opts = |k| ReadOptions {
            spring_constant: Some(k),
            ..ReadOptions::default()
        };
        let c = read_str(&s, &opts(0.02)).unwrap();
        assert_eq!((c.retract_start, c.spring_constant), (6, Some(0.02)));
        assert_relative_eq!(c.h[1], -(9e-6 + 1e-9 / 0.02));
        let e = read_str(&s, &opts(-1.0));
        assert!(matches!(e, Err(Error::InvalidParameter { .. })));
    }

    #[test]
    fn write_csv_round_trip() {
        let c = ForceCurve::read(Path::new(EXAMPLE)).unwrap();
        let mut out = Vec::new();
        c.write_csv(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.starts_with("h_nm,force_nN,segment\n"));
        let back = read_ok(&text);
        assert_eq!((back.h.len(), back.retract_start), (8400, c.retract_start));
        let pairs = back
            .h
            .iter()
            .zip(&c.h)
            .chain(back.force.iter().zip(&c.force));
        pairs.for_each(|(a, b)| assert_relative_eq!(a, b, max_relative = 1e-14, epsilon = 0.0));
    }

    #[test]
    fn new_validates() {
        let h: Vec<f64> = (0..10).map(f64::from).collect();
        let mut c = ForceCurve::new(String::from("ok"), h.clone(), h.clone(), 5).unwrap();
        let mut nan = h.clone();
        nan[7] = f64::NAN;
        for (h2, f2, rs, want) in [
            (h.clone(), vec![0.0; 9], 5, "force: 9 force values for 10"),
            (
                h.clone(),
                h.clone(),
                4,
                "approach has 4 points (point 0 to point 3)",
            ),
            (h.clone(), h.clone(), 11, "retract has 0 points, at least 5"),
            (
                vec![1.0; 10],
                h.clone(),
                5,
                "h: the curve (point 0 to point 9) does not move",
            ),
            (
                [1.0, 1.0, 1.0, 1.0, 1.0, 5.0, 4.0, 3.0, 2.0, 1.0].to_vec(),
                h.clone(),
                5,
                "h: the approach (point 0 to point 4) does not move",
            ),
            (nan, h.clone(), 5, "h: point 7: h = NaN is not finite"),
        ] {
            let e = ForceCurve::new("x", h2, f2, rs).unwrap_err();
            let ok = matches!(e, Error::InvalidParameter { .. }) && e.to_string().contains(want);
            assert!(ok, "{e}");
        }
        c.retract_start = 100;
        assert_eq!((c.approach().0.len(), c.retract().0.len()), (10, 0));
    }
}
