//! One impact figure drawn into an area: its axes ([`Scale`]: shifts, prefixes, ranges), then
//! every run's lines and characteristic points, the Coulomb cone where F_T is against F_N, and
//! the legend.

use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::{err, range};
use adhfit_core::error::Result;
use adhfit_core::impact::Recording;

use super::figure::{colour, marked, prefix, segments, window, Axis, Figure};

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
pub(super) fn draw(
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
