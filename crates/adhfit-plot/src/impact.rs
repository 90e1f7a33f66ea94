//! The paper-style figures of simulated impacts (Jasevičius et al. 2014, figs. 3–9):
//! F_N(t), h(t), the F_N(h) loop, F_T(t), δ(t), F_T(δ), and F_T against F_N with the Coulomb
//! cone ±F_T,crit = ±µ F_eff (MODEL.md §4), every recorded model overlaid, each run's
//! characteristic points (L, U, B, F, C, G, A, D where they exist) marked by a dot and their
//! letter in the run's colour.

use std::path::{Path, PathBuf};

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::{err, range};
use adhfit_afm::io::Staged;
use adhfit_core::error::{Error, Result};
use adhfit_core::impact::Recording;

/// A quantity on an axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Axis {
    Time,
    Overlap,
    NormalForce,
    TangentialForce,
    Displacement,
}

impl Axis {
    fn values(self, r: &Recording) -> &[f64] {
        match self {
            Axis::Time => &r.t,
            Axis::Overlap => &r.h,
            Axis::NormalForce => &r.f_n,
            Axis::TangentialForce => &r.f_t,
            Axis::Displacement => &r.delta,
        }
    }

    fn label(self) -> (&'static str, &'static str) {
        match self {
            Axis::Time => ("time t", "s"),
            Axis::Overlap => ("overlap h", "m"),
            Axis::NormalForce => ("normal force F_N", "N"),
            Axis::TangentialForce => ("tangential force F_T", "N"),
            Axis::Displacement => ("tangential displacement δ", "m"),
        }
    }
}

/// One figure of the set: its file name (with `--plot-dir`) and what it plots.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Figure {
    /// File name in a figure directory.
    pub file: &'static str,
    /// Caption.
    pub title: &'static str,
    x: Axis,
    y: Axis,
}

impl Figure {
    /// Whether the figure shows the contact only (it involves δ, or F_T against F_N, whose
    /// meaning is the contact's stick/slip path).
    fn contact_only(&self) -> bool {
        self.x == Axis::Displacement
            || self.y == Axis::Displacement
            || (self.x == Axis::NormalForce && self.y == Axis::TangentialForce)
    }

    /// Whether the figure draws the Coulomb cone (F_T against F_N).
    fn cone(&self) -> bool {
        self.y == Axis::TangentialForce && self.x == Axis::NormalForce
    }
}

/// The seven figures, in the paper's order.
pub const FIGURES: [Figure; 7] = [
    Figure {
        file: "f_n_t.svg",
        title: "normal force F_N(t)",
        x: Axis::Time,
        y: Axis::NormalForce,
    },
    Figure {
        file: "h_t.svg",
        title: "overlap h(t)",
        x: Axis::Time,
        y: Axis::Overlap,
    },
    Figure {
        file: "f_n_h.svg",
        title: "force–overlap loop F_N(h)",
        x: Axis::Overlap,
        y: Axis::NormalForce,
    },
    Figure {
        file: "f_t_t.svg",
        title: "tangential force F_T(t)",
        x: Axis::Time,
        y: Axis::TangentialForce,
    },
    Figure {
        file: "delta_t.svg",
        title: "tangential displacement δ(t)",
        x: Axis::Time,
        y: Axis::Displacement,
    },
    Figure {
        file: "f_t_delta.svg",
        title: "F_T(δ)",
        x: Axis::Displacement,
        y: Axis::TangentialForce,
    },
    Figure {
        file: "f_t_f_n.svg",
        title: "F_T against F_N, Coulomb cone ±µF_eff dashed",
        x: Axis::NormalForce,
        y: Axis::TangentialForce,
    },
];

/// Scale factor and SI prefix that bring `max_abs` into [1, 1000).
fn prefix(max_abs: f64) -> (f64, &'static str) {
    // (smallest value of the prefix's range, factor that converts SI to it, prefix)
    const P: [(f64, f64, &str); 9] = [
        (1e-18, 1e18, "a"),
        (1e-15, 1e15, "f"),
        (1e-12, 1e12, "p"),
        (1e-9, 1e9, "n"),
        (1e-6, 1e6, "µ"),
        (1e-3, 1e3, "m"),
        (1.0, 1.0, ""),
        (1e3, 1e-3, "k"),
        (1e6, 1e-6, "M"),
    ];
    if !(max_abs.is_finite() && max_abs > 0.0) {
        return (1.0, "");
    }
    let (_, f, p) = P
        .iter()
        .rev()
        .find(|(lo, _, _)| max_abs >= *lo)
        .copied()
        .unwrap_or(P[0]);
    (f, p)
}

/// Indices of the interaction: from the step before the particle enters the attraction
/// range to the step after it last leaves it (all samples if it never enters).
fn window(r: &Recording) -> std::ops::Range<usize> {
    match (
        r.in_range.iter().position(|&x| x),
        r.in_range.iter().rposition(|&x| x),
    ) {
        (Some(a), Some(b)) => a.saturating_sub(1)..(b + 2).min(r.t.len()),
        _ => 0..r.t.len(),
    }
}

/// The index ranges to draw as connected lines: the whole window, or with `contact_only`
/// each stretch of consecutive samples in contact (δ exists only there).
fn segments(r: &Recording, contact_only: bool) -> Vec<std::ops::Range<usize>> {
    let w = window(r);
    if !contact_only {
        return vec![w];
    }
    let mut out = Vec::new();
    let mut from = None;
    for i in w.clone() {
        match (r.contact[i], from) {
            (true, None) => from = Some(i),
            (false, Some(a)) => {
                out.push(a..i);
                from = None;
            }
            _ => {}
        }
    }
    if let Some(a) = from {
        out.push(a..w.end);
    }
    out
}

/// Line colour of the k-th run: AnD, AD1, AD2 as in the paper's figures, then a palette.
fn colour(r: &Recording, k: usize) -> RGBColor {
    match r.model.as_str() {
        "AnD" => RGBColor(30, 30, 30),
        "AD1" => RGBColor(40, 90, 200),
        "AD2" => RGBColor(200, 50, 40),
        _ => [
            RGBColor(30, 140, 60),
            RGBColor(150, 60, 170),
            RGBColor(220, 130, 20),
        ][k % 3],
    }
}

/// Where time `t` falls in the samples of `r`: the index `i` and weight `w` of the linear
/// interpolation between samples `i` and `i + 1` (`None` outside the recorded times).
fn bracket(r: &Recording, t: f64) -> Option<(usize, f64)> {
    let n = r.t.len();
    if n == 0 || !(r.t[0]..=r.t[n - 1]).contains(&t) {
        return None;
    }
    // The last sample at or before t (events are samples, so a point's time is one).
    let i =
        r.t.partition_point(|&s| s <= t)
            .saturating_sub(1)
            .min(n - 1);
    if i + 1 >= n || r.t[i + 1] <= r.t[i] {
        return Some((i, 0.0));
    }
    Some((i, (t - r.t[i]) / (r.t[i + 1] - r.t[i])))
}

/// The characteristic points of `r` to mark in figure `fig`: letter and (x, y) in SI. In a
/// contact-only figure only the points in contact (δ and the cone exist only there).
fn marked(r: &Recording, fig: &Figure) -> Vec<(&'static str, f64, f64)> {
    let value = |a: Axis, i: usize, w: f64| {
        let v = a.values(r);
        let (x, next) = (*v.get(i)?, v.get(i + 1));
        Some(x + w * (next.copied().unwrap_or(x) - x))
    };
    r.points
        .iter()
        .filter_map(|m| {
            let (i, w) = bracket(r, m.t)?;
            let touching = r.contact[i] || r.contact.get(i + 1).is_some_and(|&c| c);
            if fig.contact_only() && !touching {
                return None;
            }
            Some((m.label, value(fig.x, i, w)?, value(fig.y, i, w)?))
        })
        .collect()
}

fn check(runs: &[Recording]) -> Result<()> {
    if runs.iter().all(|r| r.t.len() < 2) {
        return Err(Error::setting(
            "",
            "--plot: the simulation recorded fewer than two samples",
        ));
    }
    Ok(())
}

/// The scaled coordinates of a figure, in which a chart of plotters draws.
type ImpactChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The axes of a figure: a value `v` is drawn at `(v − shift) · factor`, times from the start
/// of the first run's interaction, each axis in the SI prefix of its largest magnitude.
struct Scale {
    /// Shift [SI] of x (the start time on a time axis, else 0).
    sx: f64,
    /// Factor of x (SI to its prefix).
    fx: f64,
    /// The SI prefix of x.
    px: &'static str,
    /// Shift [SI] of y.
    sy: f64,
    /// Factor of y.
    fy: f64,
    /// The SI prefix of y.
    py: &'static str,
    /// The range of x, scaled and padded.
    x: (f64, f64),
    /// The range of y, scaled and padded (with the Coulomb cone where it is drawn).
    y: (f64, f64),
}

impl Scale {
    /// The axes of `fig` over the drawn samples of every run (and the cone's limits).
    fn new(fig: &Figure, runs: &[Recording]) -> Scale {
        let only = fig.contact_only();
        let pts = |a: Axis| {
            runs.iter()
                .flat_map(move |r| {
                    segments(r, only)
                        .into_iter()
                        .flatten()
                        .map(move |i| a.values(r)[i])
                })
                .collect::<Vec<f64>>()
        };
        let (xs, mut ys) = (pts(fig.x), pts(fig.y));
        if fig.cone() {
            for r in runs {
                for i in window(r) {
                    if r.contact[i] {
                        ys.extend([r.f_crit[i], -r.f_crit[i]]);
                    }
                }
            }
        }
        // Times from the start of the interaction of the first run.
        let t0 = runs
            .iter()
            .filter_map(|r| r.t.get(window(r).start))
            .fold(f64::INFINITY, |a, &b| a.min(b));
        let shift = |a: Axis| if a == Axis::Time { t0 } else { 0.0 };
        let amax = |v: &[f64], s: f64| v.iter().fold(0.0f64, |m, &x| m.max((x - s).abs()));
        let (fx, px) = prefix(amax(&xs, shift(fig.x)));
        let (fy, py) = prefix(amax(&ys, shift(fig.y)));
        let x = range(xs.iter().map(|x| (x - shift(fig.x)) * fx));
        let y = range(ys.iter().map(|y| (y - shift(fig.y)) * fy));
        Scale {
            sx: shift(fig.x),
            fx,
            px,
            sy: shift(fig.y),
            fy,
            py,
            x,
            y,
        }
    }

    /// Where the point (`x`, `y`) [SI] is drawn.
    fn at(&self, x: f64, y: f64) -> (f64, f64) {
        ((x - self.sx) * self.fx, (y - self.sy) * self.fy)
    }
}

/// Draws `fig` for every run into `area`.
fn draw(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    fig: &Figure,
    runs: &[Recording],
    path: &Path,
) -> Result<()> {
    let e = err(path);
    let scale = Scale::new(fig, runs);
    let mut ch = axes(area, fig, &scale, path)?;
    for (k, r) in runs.iter().enumerate() {
        let c = colour(r, k);
        draw_run(&mut ch, fig, r, c, &scale, path)?;
        if fig.cone() {
            draw_cone(&mut ch, r, c, &scale, path)?;
        }
    }
    ch.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(&e)?;
    Ok(())
}

/// The chart of `fig` in `area` with its caption and the axes of `scale`, labelled with their
/// quantities and prefixed units.
fn axes<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    fig: &Figure,
    scale: &Scale,
    path: &Path,
) -> Result<ImpactChart<'a, 'b>> {
    let e = err(path);
    let (xl, xu) = fig.x.label();
    let (yl, yu) = fig.y.label();
    let (x0, x1) = scale.x;
    let (y0, y1) = scale.y;
    let mut ch = ChartBuilder::on(area)
        .caption(fig.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(38)
        .y_label_area_size(62)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(&e)?;
    let px = scale.px;
    let xdesc = if fig.x == Axis::Time {
        format!("{xl} − t_start [{px}{xu}]")
    } else {
        format!("{xl} [{px}{xu}]")
    };
    ch.configure_mesh()
        .x_desc(xdesc)
        .y_desc(format!("{yl} [{}{yu}]", scale.py))
        .draw()
        .map_err(&e)?;
    Ok(ch)
}

/// Draws the run `r` in colour `c`: its lines (the first one labelled with the model in the
/// legend), then its characteristic points, a dot and the letter each.
fn draw_run(
    ch: &mut ImpactChart<'_, '_>,
    fig: &Figure,
    r: &Recording,
    c: RGBColor,
    scale: &Scale,
    path: &Path,
) -> Result<()> {
    let e = err(path);
    let (xv, yv) = (fig.x.values(r), fig.y.values(r));
    let at = |i: usize| scale.at(xv[i], yv[i]);
    for (j, seg) in segments(r, fig.contact_only()).into_iter().enumerate() {
        let series = ch
            .draw_series(LineSeries::new(seg.map(at), c.stroke_width(2)))
            .map_err(&e)?;
        if j == 0 {
            series.label(r.model.clone()).legend(move |(a, b)| {
                PathElement::new(vec![(a, b), (a + 20, b)], c.stroke_width(2))
            });
        }
    }
    // The characteristic points, a dot and the letter in the run's colour.
    let points: Vec<(&str, (f64, f64))> = marked(r, fig)
        .into_iter()
        .map(|(l, x, y)| (l, scale.at(x, y)))
        .collect();
    ch.draw_series(points.iter().map(|&(label, p)| {
        EmptyElement::at(p)
            + Circle::new((0, 0), 3, c.filled())
            + Text::new(
                label.to_string(),
                (4, -14),
                ("sans-serif", 13).into_font().color(&c),
            )
    }))
    .map_err(&e)?;
    Ok(())
}

/// Draws the Coulomb cone of the run `r` in colour `c`, dashed: the limit ±F_T,crit along the
/// path, on both sides, where the particle is in contact.
fn draw_cone(
    ch: &mut ImpactChart<'_, '_>,
    r: &Recording,
    c: RGBColor,
    scale: &Scale,
    path: &Path,
) -> Result<()> {
    let e = err(path);
    let (fx, fy) = (scale.fx, scale.fy);
    for sign in [1.0, -1.0] {
        let mut seg: Vec<(f64, f64)> = Vec::new();
        let mut flush = |seg: &mut Vec<(f64, f64)>| -> Result<()> {
            if seg.len() > 1 {
                ch.draw_series(DashedLineSeries::new(
                    std::mem::take(seg),
                    6,
                    4,
                    c.mix(0.7).stroke_width(1),
                ))
                .map_err(&e)?;
            }
            seg.clear();
            Ok(())
        };
        for i in window(r) {
            if r.contact[i] {
                seg.push((r.f_n[i] * fx, sign * r.f_crit[i] * fy));
            } else {
                flush(&mut seg)?;
            }
        }
        flush(&mut seg)?;
    }
    Ok(())
}

/// Draws all seven figures of `runs` into one SVG at `path` (a 4 × 2 grid, the last cell
/// naming the scenario `title`).
/// `path` must end in `.svg` ([`crate::check_svg_path`]).
pub fn impact_figures(runs: &[Recording], title: &str, path: &Path) -> Result<()> {
    crate::check_svg_path(path)?;
    check(runs)?;
    let staged = Staged::new(path);
    let e = err(path);
    {
        let root = SVGBackend::new(&staged.tmp, (1100, 1560)).into_drawing_area();
        root.fill(&WHITE).map_err(&e)?;
        let cells = root.split_evenly((4, 2));
        for (cell, fig) in cells.iter().zip(&FIGURES) {
            draw(cell, fig, runs, path)?;
        }
        if let Some(last) = cells.get(FIGURES.len()) {
            let names: Vec<&str> = runs.iter().map(|r| r.model.as_str()).collect();
            last.draw(&Text::new(
                format!("{title}: {}", names.join(", ")),
                (20, 40),
                ("sans-serif", 18),
            ))
            .map_err(&e)?;
        }
        root.present().map_err(&e)?;
    }
    staged.commit()
}

/// Draws each of the seven figures of `runs` into its own SVG in the existing directory
/// `dir` (file names of [`FIGURES`]); returns the paths written.
pub fn impact_figure_files(runs: &[Recording], dir: &Path) -> Result<Vec<PathBuf>> {
    check(runs)?;
    let mut out = Vec::with_capacity(FIGURES.len());
    for fig in &FIGURES {
        let path = dir.join(fig.file);
        let staged = Staged::new(&path);
        {
            let e = err(&path);
            let root = SVGBackend::new(&staged.tmp, (800, 560)).into_drawing_area();
            root.fill(&WHITE).map_err(&e)?;
            draw(&root, fig, runs, &path)?;
            root.present().map_err(&e)?;
        }
        staged.commit()?;
        out.push(path);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefixes_bring_values_into_one_to_a_thousand() {
        assert_eq!(prefix(3.2e-9), (1e9, "n"));
        assert_eq!(prefix(1e-6), (1e6, "µ"));
        assert_eq!(prefix(999.0), (1.0, ""));
        assert_eq!(prefix(0.0), (1.0, ""));
        let (f, p) = prefix(4.5e-20);
        assert_eq!((f, p), (1e18, "a"));
    }

    #[test]
    fn contact_segments_split_where_the_contact_ends() {
        let r = Recording {
            t: (0..7).map(f64::from).collect(),
            in_range: vec![true; 7],
            contact: vec![false, true, true, false, true, true, false],
            ..Recording::default()
        };
        assert_eq!(segments(&r, true), vec![1..3, 4..6]);
        assert_eq!(segments(&r, false), vec![0..7]);
    }

    #[test]
    fn marks_sit_on_the_curve_at_their_times() {
        use adhfit_core::impact::Mark;
        let r = Recording {
            t: vec![0.0, 1.0, 2.0, 3.0],
            h: vec![-1.0, 1.0, 3.0, -1.0],
            f_n: vec![0.0, 10.0, 30.0, 0.0],
            f_t: vec![0.0, 1.0, -1.0, 0.0],
            contact: vec![false, true, true, false],
            in_range: vec![true; 4],
            points: vec![
                Mark { label: "L", t: 1.0 },
                Mark { label: "U", t: 1.5 },
                Mark { label: "D", t: 3.0 },
                Mark { label: "X", t: 9.0 },
            ],
            ..Recording::default()
        };
        let h_t = &FIGURES[1];
        assert_eq!(
            marked(&r, h_t),
            [("L", 1.0, 1.0), ("U", 1.5, 2.0), ("D", 3.0, -1.0)]
        );
        // F_T against F_N is drawn in contact only: D (after the contact) is not marked.
        let cone = &FIGURES[6];
        let labels: Vec<&str> = marked(&r, cone).iter().map(|m| m.0).collect();
        assert_eq!(labels, ["L", "U"]);
    }

    #[test]
    fn the_window_spans_the_interaction() {
        let r = Recording {
            t: (0..6).map(f64::from).collect(),
            in_range: vec![false, false, true, true, false, false],
            ..Recording::default()
        };
        assert_eq!(window(&r), 1..5);
        let never = Recording {
            t: vec![0.0, 1.0],
            in_range: vec![false, false],
            ..Recording::default()
        };
        assert_eq!(window(&never), 0..2);
    }
}
