//! SVG figures of a fit. For every force curve, three panels:
//! - a zoom on the contact region ([`FittedCurve::zoom`]): data and model, approach and
//!   retract told apart, the points outside the fitting range in grey (and the fitted overlap
//!   range shaded when it is narrower than the curve), the fitted contact point as a vertical
//!   line and the model's pull-off marked;
//! - the residuals under it, on the same overlap axis;
//! - the whole curve, with the zoom window shaded.
//!
//! Axes carry SI prefixes chosen for the values shown (nm or µm, pN, nN or µN). Every series
//! is decimated in the pixels of its panel ([`crate::plot::decimate`]), so a curve of 10⁵
//! points draws as fast, and looks the same, as one of a few hundred.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::fit::experiment::force_curve::NuisanceKind;
use crate::fit::objective::Objective;
use crate::fit::report::FitReport;
use crate::io::staged::Staged;
use crate::plot::axis::Ticked;
use crate::plot::decimate;
use crate::plot::labels::{prefix_for, sig, Prefix, LENGTH_PREFIXES, VALUE_PREFIXES};
use crate::plot::zoom::{clip, FittedCurve, Span};
use crate::plot::{err, range};

/// Figure width [px].
const WIDTH: u32 = 900;
/// Height of one curve's three panels [px].
const ROW: u32 = 900;
/// Marker radius of data points [px] (and the pixel cell that keeps one of them).
const DOT: i32 = 1;

const BLUE: RGBColor = RGBColor(40, 90, 200);
const RED: RGBColor = RGBColor(200, 50, 40);
/// Data markers: the segment's colour halfway to white, opaque (overlapping markers then
/// look like one, which is what lets the decimation drop them).
const BLUE_DATA: RGBColor = RGBColor(140, 170, 228);
const RED_DATA: RGBColor = RGBColor(228, 150, 145);
/// Data outside the fitting range.
const GREY: RGBColor = RGBColor(175, 175, 175);
/// The fitted overlap range.
const FITTED: RGBColor = RGBColor(226, 242, 222);
/// The zoom window in the overview.
const WINDOW: RGBColor = RGBColor(255, 240, 200);
const CONTACT: RGBColor = RGBColor(30, 130, 70);

/// Draws the force curves of `obj` at the fitted solution of `report` into `path` (SVG),
/// written to a temporary file and renamed, so a failure leaves nothing.
///
/// # Errors
/// [`Error::Parse`] if `path` does not end in `.svg` ([`crate::plot::check_svg_path`]) or
/// drawing fails; [`Error::Setting`] if the fit has no force curves.
pub fn fit_curves(obj: &Objective, report: &FitReport, path: &Path) -> Result<()> {
    crate::plot::check_svg_path(path)?;
    let pred = obj.model_values(&report.solution)?;
    let curves: Vec<Curve<'_>> = (0..obj.experiments.len())
        .filter_map(|k| Curve::new(obj, &report.solution, k, &pred[k]))
        .collect();
    if curves.is_empty() {
        return Err(Error::setting(
            "",
            "--plot: the fit has no force curves to draw",
        ));
    }
    let staged = Staged::new(path);
    let tmp = staged.tmp.clone();
    let e = err(path);
    {
        let root = SVGBackend::new(&tmp, (WIDTH, ROW * curves.len() as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(&e)?;
        for (row, curve) in root.split_evenly((curves.len(), 1)).iter().zip(&curves) {
            let h = row.dim_in_pixel().1;
            let (top, rest) = row.split_vertically(h * 50 / 100);
            let (middle, bottom) = rest.split_vertically(h * 19 / 100);
            curve.zoom_panel(&top).map_err(err(path))?;
            curve.residual_panel(&middle).map_err(err(path))?;
            curve.overview_panel(&bottom).map_err(err(path))?;
        }
        root.present().map_err(&e)?;
    }
    staged.commit()
}

/// One force curve of the fit, ready to draw (SI units; overlap in model coordinates).
struct Curve<'a> {
    name: &'a str,
    /// Overlap h − c [m].
    x: Vec<f64>,
    /// Measured force [N].
    data: Vec<f64>,
    /// Model force [N].
    model: Vec<f64>,
    /// Whether each point enters the fit.
    in_fit: Vec<bool>,
    /// First retract point.
    n_app: usize,
    /// Whether the fitting range limits the indentation or the force (not only the segments).
    ranged: bool,
    /// Fitted contact offset c [m] in data coordinates.
    contact: f64,
    /// The zoom window [m].
    zoom: Span,
    /// The model's pull-off: its point and the depth F_A [N] below the model's baseline.
    pull_off: Option<(usize, f64)>,
}

/// Error of a drawing call, to be given its path by the caller.
type Draw<T = ()> = std::result::Result<T, String>;
type Area<'b> = DrawingArea<SVGBackend<'b>, Shift>;
type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<Ticked, Ticked>>;

impl<'a> Curve<'a> {
    /// The curve of experiment `k` at coordinates `u` with model values `model`; `None` for
    /// an experiment that is not a force curve.
    fn new(obj: &'a Objective, u: &[f64], k: usize, model: &[f64]) -> Option<Self> {
        let t = obj.experiments[k].curve()?;
        let (h, n_app) = (&t.curve.h, t.curve.retract_start);
        let nuisance = obj.nuisance_values(k, u);
        let contact = nuisance[0];
        // The model's baseline: what the nuisance parameters add to the contact force
        // (as CurveTarget::predict adds them).
        let baseline: Vec<f64> = (0..h.len())
            .map(|i| {
                t.nuisance()
                    .iter()
                    .zip(&nuisance)
                    .map(|(kind, &v)| match kind {
                        NuisanceKind::ContactOffset => 0.0,
                        NuisanceKind::ForceOffset => v,
                        NuisanceKind::BaselineSlope => v * h[i],
                        NuisanceKind::RetractOffset if i >= n_app => v,
                        NuisanceKind::RetractOffset => 0.0,
                    })
                    .sum()
            })
            .collect();
        let less = |v: &[f64]| -> Vec<f64> { v.iter().zip(&baseline).map(|(a, b)| a - b).collect() };
        let x: Vec<f64> = h.iter().map(|h| h - contact).collect();
        let (force, contact_force) = (less(&t.curve.force), less(model));
        let zoom = FittedCurve {
            overlap: &x,
            force: &force,
            model: &contact_force,
        }
        .zoom();
        let mut in_fit = vec![false; x.len()];
        for &i in obj.selected(k) {
            in_fit[i] = true;
        }
        let peak = contact_force.iter().fold(0.0f64, |m, f| m.max(f.abs()));
        let pull_off = (n_app..x.len())
            .min_by(|&a, &b| contact_force[a].total_cmp(&contact_force[b]))
            .filter(|&i| contact_force[i] < -1e-3 * peak)
            .map(|i| (i, -contact_force[i]));
        Some(Curve {
            name: &obj.experiments[k].name,
            x,
            data: t.curve.force.clone(),
            model: model.to_vec(),
            in_fit,
            n_app,
            ranged: t.range.max_indentation.is_some() || t.range.force_window.is_some(),
            contact,
            zoom,
            pull_off,
        })
    }

    /// Indices of the points inside the zoom.
    fn in_zoom(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.x.len()).filter(|&i| self.zoom.contains(self.x[i]))
    }

    /// The overlap range of the fitted points in the zoom, when the fitting range limits the
    /// indentation or the force (a fit of one segment leaves points out, not overlaps: its
    /// points outside are grey, with no span).
    fn fitted_span(&self) -> Option<Span> {
        let (lo, hi) = self
            .in_zoom()
            .filter(|&i| self.in_fit[i])
            .fold((f64::MAX, f64::MIN), |(a, b), i| (a.min(self.x[i]), b.max(self.x[i])));
        (self.ranged && lo <= hi).then_some(Span { lo, hi })
    }

    /// Approach and retract: their points, colours and names.
    fn segments(&self) -> [(std::ops::Range<usize>, RGBColor, RGBColor, &'static str); 2] {
        [
            (0..self.n_app, BLUE, BLUE_DATA, "approach"),
            (self.n_app..self.x.len(), RED, RED_DATA, "retract"),
        ]
    }

    /// Data and model, zoomed on the contact region.
    fn zoom_panel(&self, area: &Area<'_>) -> Draw {
        let Span { lo, hi } = self.zoom;
        let model: Vec<Vec<Vec<(f64, f64)>>> = self
            .segments()
            .map(|(seg, ..)| clip(&seg.map(|i| (self.x[i], self.model[i])).collect::<Vec<_>>(), lo, hi))
            .into();
        let ys = self
            .in_zoom()
            .map(|i| self.data[i])
            .chain(model.iter().flatten().flatten().map(|p| p.1));
        let (y0, y1) = range(ys);
        let (px, pf) = (length_prefix(lo, hi), value_prefix(y0, y1));
        let mut ch = chart(area, Some(self.name), (lo, hi, px), (y0, y1, pf), false)?;
        mesh(&mut ch, None, &format!("force [{}N]", pf.symbol))?;
        let at = |x: f64, y: f64| (x / px.factor, y / pf.factor);
        let (sy0, sy1) = (y0 / pf.factor, y1 / pf.factor);
        if let Some(f) = self.fitted_span() {
            let rect = Rectangle::new([(f.lo / px.factor, sy0), (f.hi / px.factor, sy1)], FITTED.filled());
            legend_box(ch.draw_series([rect]).map_err(s)?, "fitted overlap range", FITTED);
        }
        let out: Vec<(f64, f64)> = self
            .in_zoom()
            .filter(|&i| !self.in_fit[i])
            .map(|i| at(self.x[i], self.data[i]))
            .collect();
        dots(&mut ch, &out, GREY, Some("data outside the fitting range"))?;
        for (seg, _, light, name) in self.segments() {
            let pts: Vec<(f64, f64)> = seg
                .filter(|&i| self.in_fit[i] && self.zoom.contains(self.x[i]))
                .map(|i| at(self.x[i], self.data[i]))
                .collect();
            dots(&mut ch, &pts, light, Some(&format!("data, {name}")))?;
        }
        for ((_, color, _, name), parts) in self.segments().into_iter().zip(&model) {
            for (j, part) in parts.iter().enumerate() {
                let pts: Vec<(f64, f64)> = part.iter().map(|p| at(p.0, p.1)).collect();
                let label = (j == 0).then(|| format!("model, {name}"));
                line(&mut ch, &pts, color.stroke_width(2), label.as_deref())?;
            }
        }
        let c = format!("contact point c = {}", length(self.contact));
        contact_line(&mut ch, sy0, sy1, Some(&c))?;
        let font = ("sans-serif", 13).into_font().color(&CONTACT);
        ch.draw_series([EmptyElement::at((0.0, sy1)) + Text::new("contact point", (4, 3), font)])
            .map_err(s)?;
        if let Some((i, f_a)) = self.pull_off {
            ch.draw_series([Cross::new(at(self.x[i], self.model[i]), 6, BLACK.stroke_width(2))])
                .map_err(s)?
                .label(format!("model pull-off F_A = {}", force(f_a)))
                .legend(|(a, b)| Cross::new((a + 10, b), 4, BLACK));
        }
        ch.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(s)?;
        Ok(())
    }

    /// Residuals (model − data) over the zoom; the axis spans the fitted points' residuals
    /// (points outside the fitting range beyond them are left out).
    fn residual_panel(&self, area: &Area<'_>) -> Draw {
        let Span { lo, hi } = self.zoom;
        let res = |i: usize| self.model[i] - self.data[i];
        let fitted: Vec<usize> = self.in_zoom().filter(|&i| self.in_fit[i]).collect();
        let (r0, r1) = match fitted.is_empty() {
            true => range(self.in_zoom().map(res)),
            false => range(fitted.iter().map(|&i| res(i))),
        };
        let (px, pr) = (length_prefix(lo, hi), value_prefix(r0, r1));
        let mut ch = chart(area, None, (lo, hi, px), (r0, r1, pr), true)?;
        mesh(
            &mut ch,
            Some(&format!("overlap h − c [{}m] (c: the fitted contact point)", px.symbol)),
            &format!("residual [{}N]", pr.symbol),
        )?;
        let (sr0, sr1) = (r0 / pr.factor, r1 / pr.factor);
        line(&mut ch, &[(lo / px.factor, 0.0), (hi / px.factor, 0.0)], BLACK.mix(0.5).stroke_width(1), None)?;
        let at = |i: usize| (self.x[i] / px.factor, res(i) / pr.factor);
        let out: Vec<(f64, f64)> = self
            .in_zoom()
            .filter(|&i| !self.in_fit[i])
            .map(at)
            .filter(|p| (sr0..=sr1).contains(&p.1))
            .collect();
        dots(&mut ch, &out, GREY, None)?;
        for (seg, color, ..) in self.segments() {
            let pts: Vec<(f64, f64)> = seg
                .filter(|&i| self.in_fit[i] && self.zoom.contains(self.x[i]))
                .map(at)
                .collect();
            dots(&mut ch, &pts, color, None)?;
        }
        contact_line(&mut ch, sr0, sr1, None)
    }

    /// The whole curve, with the zoom window shaded.
    fn overview_panel(&self, area: &Area<'_>) -> Draw {
        let (x0, x1) = range(self.x.iter().copied());
        let (y0, y1) = range(self.data.iter().chain(&self.model).copied());
        let (px, pf) = (length_prefix(x0, x1), value_prefix(y0, y1));
        let mut ch = chart(area, Some("whole curve"), (x0, x1, px), (y0, y1, pf), true)?;
        mesh(
            &mut ch,
            Some(&format!("overlap h − c [{}m]", px.symbol)),
            &format!("force [{}N]", pf.symbol),
        )?;
        let (sy0, sy1) = (y0 / pf.factor, y1 / pf.factor);
        let (z0, z1) = (self.zoom.lo / px.factor, self.zoom.hi / px.factor);
        let window = Rectangle::new([(z0, sy0), (z1, sy1)], WINDOW.filled());
        legend_box(ch.draw_series([window]).map_err(s)?, "zoom window (top panels)", WINDOW);
        ch.draw_series([Rectangle::new([(z0, sy0), (z1, sy1)], RGBColor(200, 160, 60).stroke_width(1))])
            .map_err(s)?;
        let at = |i: usize, v: &[f64]| (self.x[i] / px.factor, v[i] / pf.factor);
        for (seg, color, light, _) in self.segments() {
            // The data as a line, grey where it is outside the fitting range.
            let mut start = seg.start;
            while start < seg.end {
                let fit = self.in_fit[start];
                let end = (start..seg.end).find(|&i| self.in_fit[i] != fit).unwrap_or(seg.end);
                let pts: Vec<(f64, f64)> = (start..end).map(|i| at(i, &self.data)).collect();
                line(&mut ch, &pts, if fit { light } else { GREY }.stroke_width(1), None)?;
                start = end;
            }
            let pts: Vec<(f64, f64)> = seg.map(|i| at(i, &self.model)).collect();
            line(&mut ch, &pts, color.stroke_width(1), None)?;
        }
        contact_line(&mut ch, sy0, sy1, None)?;
        ch.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(s)?;
        Ok(())
    }
}

fn s<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// The prefix of lengths spanning [lo, hi] [m]: nm below 1 µm, then µm, mm.
fn length_prefix(lo: f64, hi: f64) -> Prefix {
    prefix_for(lo.abs().max(hi.abs()), &LENGTH_PREFIXES)
}

/// The prefix of forces spanning [lo, hi] [N] (pN, nN, µN, ...).
fn value_prefix(lo: f64, hi: f64) -> Prefix {
    prefix_for(lo.abs().max(hi.abs()), &VALUE_PREFIXES)
}

/// A force [N] to 3 significant digits with its prefix (`842 nN`).
fn force(f: f64) -> String {
    let p = prefix_for(f, &VALUE_PREFIXES);
    format!("{} {}N", sig(f / p.factor, 3), p.symbol)
}

/// A length [m] to 4 significant digits with its prefix (`-51.47 µm`).
fn length(x: f64) -> String {
    let p = prefix_for(x, &LENGTH_PREFIXES);
    format!("{} {}m", sig(x / p.factor, 4), p.symbol)
}

/// A chart on `area` over x ∈ [lo, hi] and y ∈ [lo, hi] (SI), drawn in the prefixed units
/// with round ticks; a caption if given; room for the x axis's description if `x_desc`.
fn chart<'a, 'b>(
    area: &'a Area<'b>,
    caption: Option<&str>,
    (x0, x1, px): (f64, f64, Prefix),
    (y0, y1, py): (f64, f64, Prefix),
    x_desc: bool,
) -> Draw<Chart<'a, 'b>> {
    let axis = |lo: f64, hi: f64, p: Prefix, target: f64| {
        Ticked::new(lo / p.factor, hi / p.factor, target)
    };
    let mut b = ChartBuilder::on(area);
    if let Some(c) = caption {
        b.caption(c, ("sans-serif", 16));
    }
    b.margin(10)
        .margin_right(20)
        .x_label_area_size(if x_desc { 38 } else { 22 })
        .y_label_area_size(64)
        .build_cartesian_2d(axis(x0, x1, px, 10.0), axis(y0, y1, py, 8.0))
        .map_err(s)
}

/// The mesh of `ch`: its grid, tick labels and axis descriptions.
fn mesh(ch: &mut Chart<'_, '_>, x_desc: Option<&str>, y_desc: &str) -> Draw {
    let mut m = ch.configure_mesh();
    m.bold_line_style(BLACK.mix(0.12))
        .label_style(("sans-serif", 12))
        .y_desc(y_desc);
    if let Some(d) = x_desc {
        m.x_desc(d);
    }
    m.draw().map_err(s)
}

/// Draws the polyline `pts` (chart units), decimated in the chart's pixels.
fn line(ch: &mut Chart<'_, '_>, pts: &[(f64, f64)], style: ShapeStyle, label: Option<&str>) -> Draw {
    let px: Vec<decimate::Pixel> = pts.iter().map(|p| ch.backend_coord(p)).collect();
    let keep = decimate::straight(&px, &decimate::polyline(&px));
    let anno = ch
        .draw_series(LineSeries::new(keep.iter().map(|&i| pts[i]), style))
        .map_err(s)?;
    if let Some(l) = label {
        anno.label(l)
            .legend(move |(a, b)| PathElement::new(vec![(a, b), (a + 20, b)], style));
    }
    Ok(())
}

/// Draws markers at `pts` (chart units), one per pixel.
fn dots(ch: &mut Chart<'_, '_>, pts: &[(f64, f64)], color: RGBColor, label: Option<&str>) -> Draw {
    if pts.is_empty() {
        return Ok(());
    }
    let px: Vec<decimate::Pixel> = pts.iter().map(|p| ch.backend_coord(p)).collect();
    let keep = decimate::scatter(&px, DOT);
    let anno = ch
        .draw_series(keep.iter().map(|&i| Circle::new(pts[i], DOT as u32, color.filled())))
        .map_err(s)?;
    if let Some(l) = label {
        anno.label(l)
            .legend(move |(a, b)| Circle::new((a + 10, b), 3, color.filled()));
    }
    Ok(())
}

/// The fitted contact point (overlap 0): a dashed vertical line from y0 to y1 (chart units).
fn contact_line(ch: &mut Chart<'_, '_>, y0: f64, y1: f64, label: Option<&str>) -> Draw {
    let style = CONTACT.stroke_width(1);
    let anno = ch
        .draw_series(DashedLineSeries::new([(0.0, y0), (0.0, y1)], 6, 4, style))
        .map_err(s)?;
    if let Some(l) = label {
        anno.label(l)
            .legend(move |(a, b)| PathElement::new(vec![(a + 10, b - 6), (a + 10, b + 6)], style));
    }
    Ok(())
}

/// Gives a shaded span its legend entry.
fn legend_box(anno: &mut plotters::chart::SeriesAnno<'_, SVGBackend<'_>>, label: &str, color: RGBColor) {
    anno.label(label)
        .legend(move |(a, b)| Rectangle::new([(a, b - 5), (a + 20, b + 5)], color.filled()));
}
