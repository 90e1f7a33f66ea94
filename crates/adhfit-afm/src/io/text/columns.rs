//! Column tables, the shape shared by the text curve formats (CSV/TSV and the afmformats
//! export): a header names the columns, each later data line holds one point. A format's
//! reader finds the [`Layout`] (which columns are distance, force, segment and curve, in which
//! units), and [`read_rows`] reads the rows into checked [`ForceCurve`]s (one per value of the
//! curve column, else one), streaming, with the stride.

use crate::afm::{check, min_max, turning_point, turns_back, Columns, ForceCurve, Naming};
use crate::io::base::options::ReadOptions;
use crate::io::text::lines::{fields, Failure, Line, Lines};
use crate::io::text::units::Dimension;

/// How a distance column maps to the overlap h.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Distance {
    /// `h_<u>`: h = value.
    Overlap,
    /// `separation_<u>`, `distance_<u>`: h = −value.
    Separation,
    /// `z_<u>`, `tip_<u>`, afmformats heights: h = ±value, the sign making the approach move in.
    Tip,
}

/// A column used: its index in the row, its name as written, and the number of its units in
/// one SI unit (SI value = field / `per_si`).
pub(crate) struct Col {
    /// 0-based index in the row.
    pub idx: usize,
    /// The header's name.
    pub name: String,
    /// Units per SI unit.
    pub per_si: f64,
}

impl Col {
    /// Column `idx` named `name` in units with `per_si` units per SI unit.
    pub(crate) fn new(idx: usize, name: &str, per_si: f64) -> Self {
        let name = name.to_string();
        Col { idx, name, per_si }
    }
}

/// The header: all column names, its 1-based line, the delimiter and the columns used.
pub(crate) struct Layout {
    /// Every column name, in order.
    pub names: Vec<String>,
    /// The header's 1-based line.
    pub line: usize,
    /// The field delimiter.
    pub delim: char,
    /// The distance column.
    pub dist: Col,
    /// How the distance maps to h.
    pub distance: Distance,
    /// The force column.
    pub force: Col,
    /// The approach/retract label column, if any.
    pub segment: Option<Col>,
    /// The curve column, if any: a change of its value starts the next curve.
    pub curve: Option<Col>,
    /// Spring constant [N/m] of the deflection correction `height + force / k`, if it applies.
    pub deflection_k: Option<f64>,
    /// The file's spring constant [N/m] (its metadata), if it has one; an override replaces it.
    pub spring_constant: Option<f64>,
}

/// Column `idx` of header line `line`, named `name` = `<prefix>_<unit>`, measuring `dim`: its
/// unit looked up (any case) in the shared table, else a message naming the line and column.
pub(crate) fn unit_col(
    idx: usize,
    name: &str,
    (prefix, unit): (&str, &str),
    dim: Dimension,
    line: usize,
) -> Result<Col, String> {
    if let Some(per_si) = dim.per_si(&unit.to_lowercase()) {
        return Ok(Col::new(idx, name, per_si));
    }
    let (at, list) = (format!("line {line}, column \"{name}\""), dim.units());
    let what = match dim {
        Dimension::Length => "length",
        Dimension::Force => "force",
        Dimension::Time => "time",
    };
    Err(match unit {
        "" => format!("{at}: no unit (name it {prefix}_<unit>, unit one of {list})"),
        _ => format!("{at}: unknown {what} unit \"{unit}\" (use {list})"),
    })
}

/// The message for a header without a column `what`, listing the columns found.
pub(crate) fn missing(line: usize, what: &str, names: &[String]) -> String {
    let found: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
    let found = found.join(", ");
    format!("line {line}: no {what}; columns found: {found}")
}

/// One curve's rows, as [`read_rows`] reads them.
pub(crate) struct Rows {
    /// The curve (not yet named).
    pub curve: ForceCurve,
    /// The value of its `curve` column, if the table has one.
    pub key: Option<String>,
}

/// Reads the data rows after the header into curves: `pending` is a data line already read
/// (afmformats: the first row; CSV: none, the first data line was the header). Every row is
/// checked, every `opts.stride`-th of each curve is kept; rows labelled `pause` are skipped.
/// With a curve column ([`Layout::curve`]) a change of its value starts the next curve, and
/// a value met again after another curve is refused (each curve's rows are contiguous).
/// Tip positions are oriented so that the approach moves into the sample; without a segment
/// column the retract starts at a raw height's turning point, else after the maximum overlap
/// ([`unsegmented_split`]). The curves have no name yet.
pub(crate) fn read_rows(
    lay: &Layout,
    pending: Option<Line>,
    lines: &mut Lines<'_>,
    opts: &ReadOptions,
) -> Result<Vec<Rows>, Failure> {
    let mut next = match pending {
        Some(l) => Some(l),
        None => lines.next_data().transpose()?,
    };
    let (mut out, mut began) = (Vec::new(), Vec::<(String, usize)>::new());
    // Every curve's rows are read before any is checked, so interleaved curves are reported
    // as such rather than as a curve cut short.
    while let Some(first) = next.take() {
        let key = match &lay.curve {
            Some(c) => {
                let k = fields(&first.text, lay.delim).get(c.idx).copied();
                let k = k.unwrap_or("").to_string();
                if let Some((_, l0)) = began.iter().find(|(b, _)| *b == k) {
                    let (ln, name) = (first.number, &c.name);
                    return Err(format!(
                        "line {ln}, column \"{name}\": curve {k} again, after another curve (its \
                         rows began on line {l0}; each curve's rows must be contiguous)"
                    )
                    .into());
                }
                began.push((k.clone(), first.number));
                Some(k)
            }
            None => None,
        };
        let (rows, after) = gather(lay, first, key.as_deref(), lines, opts)?;
        out.push((rows, key));
        next = after;
    }
    let out: Vec<Rows> = (out.into_iter())
        .map(|(rows, key)| {
            Ok(Rows {
                curve: finish(lay, rows, opts)?,
                key,
            })
        })
        .collect::<Result<_, Failure>>()?;
    if out.is_empty() {
        return Err(format!("line {}: no data rows after the header", lay.line).into());
    }
    Ok(out)
}

/// One curve's rows as read, not yet checked.
struct Gathered {
    /// Overlaps h [m] (tip positions not yet oriented).
    h: Vec<f64>,
    /// The raw heights, signed as `h`, where the split needs them: a raw height column
    /// (deflection-corrected into `h`) without a segment column, whose turning point splits
    /// the curve; empty otherwise.
    heights: Vec<f64>,
    /// Forces [N].
    force: Vec<f64>,
    /// Each point's 1-based line.
    at: Vec<usize>,
    /// The index and line of the first retract point, if a segment column marks one.
    retract_from: Option<(usize, usize)>,
    /// The first and last line of the curve's rows (pauses included).
    span: (usize, usize),
}

/// Reads one curve's rows from its first row `first` on: up to the end, or to the first row
/// whose curve column is not `key` (returned, to start the next curve).
fn gather(
    lay: &Layout,
    first: Line,
    key: Option<&str>,
    lines: &mut Lines<'_>,
    opts: &ReadOptions,
) -> Result<(Gathered, Option<Line>), Failure> {
    let sign = if lay.distance == Distance::Overlap {
        1.0
    } else {
        -1.0
    };
    let (mut h, mut force, mut at, mut retract_from) = (vec![], vec![], vec![], None);
    let keep_heights = lay.segment.is_none() && lay.deflection_k.is_some();
    let mut heights = Vec::new();
    let stride = opts.stride.max(1);
    let (mut row, mut pending, mut after) = (0usize, Some(first), None);
    let mut span = (usize::MAX, 0usize);
    loop {
        let Line { number: ln, text } = match pending.take() {
            Some(l) => l,
            None => match lines.next_data() {
                Some(l) => l?,
                None => break,
            },
        };
        let fs = fields(&text, lay.delim);
        let field = |c: &Col| fs.get(c.idx).copied().unwrap_or("");
        width(fs.len(), &lay.names, lay.line, ln)?;
        if let (Some(c), Some(k)) = (&lay.curve, key) {
            if field(c) != k {
                after = Some(Line { number: ln, text });
                break;
            }
        }
        span = (span.0.min(ln), ln);
        let label = match &lay.segment {
            Some(c) => label(field(c), ln, c)?,
            None => Label::Approach,
        };
        let d = number(field(&lay.dist), ln, &lay.dist)?;
        let f = number(field(&lay.force), ln, &lay.force)?;
        match (label, retract_from, &lay.segment) {
            (Label::Pause, _, _) => continue,
            (Label::Approach, Some((_, rl)), Some(c)) => {
                let (name, h) = (&c.name, "all approach rows must come before the retract");
                return Err(format!(
                    "line {ln}, column \"{name}\": approach after the retract began on line \
                     {rl} ({h})"
                )
                .into());
            }
            (Label::Retract, None, _) => retract_from = Some((h.len(), ln)),
            _ => {}
        }
        row += 1;
        if !(row - 1).is_multiple_of(stride) {
            continue;
        }
        h.push(sign * tip_position(d, f, lay.deflection_k));
        if keep_heights {
            heights.push(sign * d);
        }
        force.push(f);
        at.push(ln);
    }
    let rows = Gathered {
        h,
        heights,
        force,
        at,
        retract_from,
        span,
    };
    Ok((rows, after))
}

/// The checked curve of `rows`: tip positions oriented, the retract start found, the
/// segments' sizes and directions checked.
fn finish(lay: &Layout, rows: Gathered, opts: &ReadOptions) -> Result<ForceCurve, Failure> {
    let Gathered {
        mut h,
        mut heights,
        force,
        at,
        retract_from,
        span,
    } = rows;
    if h.is_empty() {
        let ((l0, l1), seg) = (span, lay.segment.as_ref().map_or("", |c| c.name.as_str()));
        return Err(format!(
            "line {l0} to line {l1}: only pause rows, no approach or retract (column \"{seg}\")"
        )
        .into());
    }
    let seg_rs = (lay.segment.as_ref()).map(|_| retract_from.map_or(h.len(), |r| r.0));
    // h = −value for separations and tip positions, unless orienting flips it.
    let tip_sign = match lay.distance {
        Distance::Overlap => None,
        Distance::Separation => Some(-1.0),
        Distance::Tip => Some(if orient_tip(&mut h, seg_rs) {
            heights.iter_mut().for_each(|x| *x = -*x);
            1.0
        } else {
            -1.0
        }),
    };
    let (rs, few) = match &lay.segment {
        Some(c) => (
            seg_rs.unwrap_or(h.len()),
            format!(" (split by column \"{}\")", c.name),
        ),
        None => unsegmented_split(&h, &heights, &at, &lay.dist.name),
    };
    let dist = &lay.dist.name;
    let constant = format!(" (column \"{dist}\")");
    let naming = Naming {
        lines: &at,
        few: &few,
        constant: &constant,
    };
    check(&h, &force, rs, &naming).map_err(|b| Failure::Msg(b.message))?;
    directions(&h, rs, &at, dist)?;
    let spring_constant = opts.spring_constant.or(lay.spring_constant);
    let curve = ForceCurve {
        name: String::new(),
        h,
        force,
        retract_start: rs,
        spring_constant,
        lines: at,
        columns: Some(Columns {
            distance: lay.dist.name.clone(),
            force: lay.force.name.clone(),
        }),
        tip_sign,
    };
    Ok(curve)
}

/// Where a curve without a segment column turns (overlaps `h`, oriented; `heights` the raw
/// heights signed alike, or empty where the column is a tip position, separation or overlap;
/// `at` the points' lines, `dist` the column): a raw height turns with the actuator, so its
/// turning point starts the retract, as the instrument's own segments start it
/// ([`turns_back`]); otherwise, and where the heights do not turn back so, the retract
/// starts after the maximum overlap, the deepest point closing the approach (an approach
/// alone where that is the last point). Returns the retract start and the words the
/// segment-size messages end in.
fn unsegmented_split(h: &[f64], heights: &[f64], at: &[usize], dist: &str) -> (usize, String) {
    let line = |i: usize| at.get(i).copied().unwrap_or(0);
    if let Some(turn) = turns_back(heights) {
        return (
            turn,
            format!(
                " (no segment column: the retract starts at the turning point of the \
                 height, column \"{dist}\" on line {})",
                line(turn)
            ),
        );
    }
    let imax = turning_point(h);
    (
        imax + 1,
        format!(
            " (no segment column: the retract starts after the maximum overlap, column \
             \"{dist}\" on line {})",
            line(imax)
        ),
    )
}

/// The tip position [m] from a measured height `height` [m] and the force `force` [N]: the
/// height corrected by the cantilever's deflection F/k where the spring constant `k` [N/m]
/// applies (raw heights), else the height itself.
pub(crate) fn tip_position(height: f64, force: f64, k: Option<f64>) -> f64 {
    match k {
        Some(k) => height + force / k,
        None => height,
    }
}

/// Orients overlaps `h` read as h = −tip: flips them where that makes the approach move out of
/// the sample. With the retract start known (`retract_start`), the approach's last point must
/// lie deeper than its first; without, the first point must lie nearer the minimum than the
/// maximum. True where it flipped them (h = +tip).
pub(crate) fn orient_tip(h: &mut [f64], retract_start: Option<usize>) -> bool {
    let ((lo, hi), h0) = (min_max(h), h.first().copied().unwrap_or(0.0));
    let outwards = match retract_start {
        // A retract-only curve: it must move out of the sample (h falling).
        Some(0) => h.last().is_some_and(|&last| last > h0),
        Some(n) => h.get(n.wrapping_sub(1)).is_some_and(|&last| last < h0),
        None => hi - h0 < h0 - lo,
    };
    if outwards {
        h.iter_mut().for_each(|x| *x = -*x);
    }
    outwards
}

/// The fit curve of a file whose reader has gathered h = −tip position (`h`), the force
/// (`force`) and where the retract starts (`retract_start`), approach first: every
/// `stride`-th point kept (0 and 1 keep all; the retract start counted over the kept points),
/// oriented by [`orient_tip`] and checked ([`check`], whose messages end in `few` where the
/// curve lacks an approach or a retract). The JPK and instrument readers build their curves
/// with it; the curve has no name yet.
///
/// # Errors
/// The message of [`check`].
pub(crate) fn height_curve(
    mut h: Vec<f64>,
    mut force: Vec<f64>,
    retract_start: usize,
    stride: usize,
    spring_constant: Option<f64>,
    few: &str,
) -> Result<ForceCurve, Failure> {
    let mut rs = retract_start.min(h.len());
    let stride = stride.max(1);
    if stride > 1 {
        let keep = |v: Vec<f64>| v.into_iter().step_by(stride).collect::<Vec<f64>>();
        (h, force, rs) = (keep(h), keep(force), rs.div_ceil(stride));
    }
    let tip_sign = if orient_tip(&mut h, Some(rs)) {
        1.0
    } else {
        -1.0
    };
    let naming = Naming {
        lines: &[],
        few,
        constant: " (column \"height (measured)\")",
    };
    check(&h, &force, rs, &naming).map_err(|b| Failure::Msg(b.message))?;
    Ok(ForceCurve {
        name: String::new(),
        h,
        force,
        retract_start: rs,
        spring_constant,
        lines: Vec::new(),
        columns: Some(Columns {
            distance: "height (measured)".into(),
            force: "force".into(),
        }),
        tip_sign: Some(tip_sign),
    })
}

/// The overall trend of `h` along the rows: the sign of its least-squares slope against the
/// row index (robust to noise, and to a curve that is not monotonic).
fn trend(h: &[f64]) -> f64 {
    let n = h.len() as f64;
    let (mi, mh) = ((n - 1.0) / 2.0, h.iter().sum::<f64>() / n);
    (h.iter().enumerate())
        .map(|(i, x)| (i as f64 - mi) * (x - mh))
        .sum()
}

/// Refuses a segment stored in the wrong direction: the approach must move into the sample
/// overall (h rising along the rows), the retract out of it (h falling), judged by the
/// segment's trend ([`trend`]), not by monotonicity. `at` are the rows' file lines, `dist`
/// the distance column's name.
fn directions(h: &[f64], rs: usize, at: &[usize], dist: &str) -> Result<(), String> {
    let n = rs.min(h.len());
    for (seg, range, inwards) in [("approach", 0..n, true), ("retract", n..h.len(), false)] {
        let s = &h[range.clone()];
        if s.len() < 2 || (trend(s) > 0.0) == inwards {
            continue;
        }
        let line = |i: usize| at.get(i).copied().unwrap_or(0);
        let (l0, l1) = (line(range.start), line(range.end - 1));
        let (way, should) = match inwards {
            true => ("out of", "into"),
            false => ("into", "out of"),
        };
        let (h0, h1) = (s[0], s[s.len() - 1]);
        return Err(format!(
            "the {seg} (line {l0} to line {l1}) moves {way} the sample overall (overlap h from \
             {h0:.4e} m to {h1:.4e} m, column \"{dist}\"): an {seg} must move {should} it; are \
             its rows stored in reverse order?"
        ));
    }
    Ok(())
}

/// Refuses row `ln` of `n` fields under the header on line `header` naming the columns
/// `names`: every row has one field per column.
pub(crate) fn width(n: usize, names: &[String], header: usize, ln: usize) -> Result<(), String> {
    let ncols = names.len();
    if n == ncols {
        return Ok(());
    }
    let which = (names.get(n)).map_or("more fields than columns".into(), |c| {
        format!("column \"{c}\" is missing")
    });
    let msg = format!("{n} fields, but the header on line {header} has {ncols} columns");
    Err(format!("line {ln}: {msg} ({which})"))
}

/// The SI value of field `s` of column `c` on line `ln`.
pub(crate) fn number(s: &str, ln: usize, c: &Col) -> Result<f64, String> {
    let why = match s.parse::<f64>() {
        Ok(v) if v.is_finite() => return Ok(v / c.per_si),
        Ok(_) => "is not finite (NaN and infinite values are not allowed)",
        Err(_) if s.contains(',') => "is not a number (use '.' as the decimal separator)",
        Err(_) => "is not a number",
    };
    Err(format!("line {ln}, column \"{}\": \"{s}\" {why}", c.name))
}

/// What a segment label marks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Label {
    /// The approach (JPK's extend).
    Approach,
    /// A pause between them: skipped, as the JPK reader skips pause segments.
    Pause,
    /// The retract.
    Retract,
}

/// What segment label `s` (column `c`, line `ln`) marks.
fn label(s: &str, ln: usize, c: &Col) -> Result<Label, String> {
    match s.to_lowercase().as_str() {
        "approach" | "0" | "a" | "extend" | "trace" => Ok(Label::Approach),
        "retract" | "1" | "r" | "retrace" => Ok(Label::Retract),
        "pause" => Ok(Label::Pause),
        _ => Err(format!(
            "line {ln}, column \"{}\": unknown segment label \"{s}\" (use approach/retract, 0/1, \
             a/r, extend/retract or trace/retrace; pause rows are skipped)",
            c.name
        )),
    }
}
