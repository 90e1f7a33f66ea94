//! SVG figures of a fit. For every force curve, three panels:
//! - a zoom on the contact region ([`crate::FittedCurve::zoom`]): data and model, approach and
//!   retract told apart, the points outside the fitting range in grey (and the fitted overlap
//!   range shaded when the range limits indentation or force), the fitted contact point as a
//!   vertical line and the model's pull-off marked;
//! - the residuals under it, on the same overlap axis;
//! - the whole curve, with the zoom window shaded;
//!
//! and, where the fit has a depth profile (`--depth-profile N`), a fourth under them: the
//! modulus of each depth window with its error bars ([`crate::depth`]).
//!
//! Axes carry SI prefixes chosen for the values shown (nm or µm, pN, nN or µN). Every series
//! is decimated in the pixels of its panel ([`crate::decimate`]), so the file's size
//! follows the figure's pixels, not the curve's points.

use std::collections::HashSet;
use std::path::Path;

use plotters::prelude::*;

use crate::chart::{
    chart, legend, line, mesh, s, span, zero_line, Area, Chart, Draw, Frame, Points,
};
use crate::clip::clip;
use crate::curve::{Curve, Segment};
use crate::palette::{CONTACT, FITTED, GREY, WINDOW, WINDOW_EDGE};
use crate::zoom::Span;
use crate::{err, range};
use adhfit_afm::io::Staged;
use adhfit_core::error::{Error, Result};
use adhfit_core::si::{quantity, LENGTH_PREFIXES, VALUE_PREFIXES};
use adhfit_fit::{FitReport, Objective};

/// Figure width [px].
const WIDTH: u32 = 900;
/// Height of one curve's three panels [px].
const ROW: u32 = 900;
/// Height of a curve's depth-profile panel [px].
const DEPTH: u32 = 320;

/// Draws the force curves of `obj` at the fitted solution of `report` into `path` (SVG),
/// written to a temporary file and renamed, so a failure leaves nothing.
///
/// # Errors
/// [`Error::Parse`] if `path` does not end in `.svg` ([`crate::check_svg_path`]) or
/// drawing fails; [`Error::Setting`] if the fit has no force curves.
pub fn fit_curves(obj: &Objective, report: &FitReport, path: &Path) -> Result<()> {
    crate::check_svg_path(path)?;
    let pred = obj.model_values(&report.solution)?;
    let curves: Vec<Curve<'_>> = (0..obj.experiments.len())
        .filter_map(|k| Curve::new(obj, report, k, &pred[k]))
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
        let height = |c: &Curve<'_>| ROW + if c.depth.is_some() { DEPTH } else { 0 };
        let total = curves.iter().map(height).sum();
        let root = SVGBackend::new(&tmp, (WIDTH, total)).into_drawing_area();
        root.fill(&WHITE).map_err(&e)?;
        let mut below = root.clone();
        for curve in &curves {
            let (row, next) = below.split_vertically(height(curve));
            below = next;
            let (panels, depth) = row.split_vertically(ROW);
            let (top, rest) = panels.split_vertically(ROW * 50 / 100);
            let (middle, bottom) = rest.split_vertically(ROW * 19 / 100);
            let drawn = curve
                .zoom_panel(&top)
                .and_then(|()| curve.residual_panel(&middle))
                .and_then(|()| curve.overview_panel(&bottom))
                .and_then(|()| curve.depth.as_ref().map_or(Ok(()), |p| p.panel(&depth)));
            drawn.map_err(err(path))?;
        }
        root.present().map_err(&e)?;
    }
    staged.commit()
}

impl Curve<'_> {
    /// Draws the model of every segment in its colour, `width` px wide, labelled if `named`.
    fn model_lines(&self, ch: &mut Chart<'_, '_>, f: &Frame, width: u32, named: bool) -> Draw {
        // A segment the fit left out (the retract of an approach-only fit) has no model to
        // show: drawn, it would lie over the fitted one.
        for seg in
            (self.segments().into_iter()).filter(|s| s.points.clone().any(|i| self.in_fit[i]))
        {
            let pts: Vec<(f64, f64)> = (seg.points.clone())
                .map(|i| f.at(self.x[i], self.model[i]))
                .collect();
            let label = named.then(|| format!("model, {}", seg.name));
            line(ch, &pts, seg.color.stroke_width(width), label.as_deref())?;
        }
        Ok(())
    }

    /// Draws the measured values `y` [SI] of every segment: points outside the fitting range
    /// in grey first, then those inside in `colour(segment)`, labelled (once each) if `named`.
    fn measured(
        &self,
        ch: &mut Chart<'_, '_>,
        f: &Frame,
        y: &dyn Fn(usize) -> f64,
        colour: &dyn Fn(&Segment) -> RGBColor,
        named: bool,
    ) -> Draw {
        let n = (0..self.x.len())
            .filter(|&i| f.x.0 <= self.x[i] && self.x[i] <= f.x.1)
            .count();
        let how = Points::for_count(ch, n);
        let mut labelled = HashSet::new();
        for pass in [false, true] {
            for seg in self.segments() {
                for (run, fit) in self.runs(&seg.points).into_iter().filter(|r| r.1 == pass) {
                    let label = match fit {
                        true => format!("data, {}", seg.name),
                        false => "data outside the fitting range".to_string(),
                    };
                    let label = (named && labelled.insert(label.clone())).then_some(label);
                    // A line runs on to the next run's first point: no gap between runs,
                    // and a run of one point is still drawn.
                    let end = match how {
                        Points::Line => (run.end + 1).min(seg.points.end),
                        Points::Dots => run.end,
                    };
                    let pts: Vec<(f64, f64)> =
                        (run.start..end).map(|i| f.at(self.x[i], y(i))).collect();
                    let color = if fit { colour(&seg) } else { GREY };
                    how.draw(ch, &pts, color, label.as_deref())?;
                }
            }
        }
        Ok(())
    }

    /// Data and model, zoomed on the contact region.
    fn zoom_panel(&self, area: &Area<'_>) -> Draw {
        let Span { lo, hi } = self.zoom;
        let window = crate::clip::Rect {
            x: (lo, hi),
            y: (f64::NEG_INFINITY, f64::INFINITY),
        };
        // The model's parts in the window decide the force range with the data there.
        let model: Vec<Vec<(f64, f64)>> = self
            .segments()
            .iter()
            .flat_map(|seg| {
                clip(
                    &seg.points
                        .clone()
                        .map(|i| (self.x[i], self.model[i]))
                        .collect::<Vec<_>>(),
                    window,
                )
            })
            .collect();
        let ys = (0..self.x.len())
            .filter(|&i| self.zoom.contains(self.x[i]))
            .map(|i| self.data[i])
            .chain(model.iter().flatten().map(|p| p.1));
        let f = Frame::new((lo, hi), range(ys));
        let mut ch = chart(area, Some(self.name), &f, false)?;
        mesh(&mut ch, None, &format!("force [{}N]", f.py.symbol))?;
        if let Some(fit) = self.fitted_span() {
            let (a, b) = (f.at(fit.lo, 0.0).0, f.at(fit.hi, 0.0).0);
            span(&mut ch, (a, b), FITTED, None, "fitted overlap range")?;
        }
        self.measured(&mut ch, &f, &|i| self.data[i], &|seg| seg.light, true)?;
        self.model_lines(&mut ch, &f, 2, true)?;
        let c = quantity(self.contact_tip, "m", &LENGTH_PREFIXES, 4);
        let c = format!("contact point {c} (tip position)");
        zero_line(&mut ch, CONTACT, Some(&c))?;
        let font = ("sans-serif", 13).into_font().color(&CONTACT);
        let top = f.at(0.0, f.y.1);
        ch.draw_series([EmptyElement::at(top) + Text::new("contact point", (4, 3), font)])
            .map_err(s)?;
        if let Some((i, f_a)) = self.pull_off {
            let p = f.at(self.x[i], self.model[i]);
            ch.draw_series([Cross::new(p, 6, BLACK.stroke_width(2))])
                .map_err(s)?
                .label(format!(
                    "model pull-off F_A = {}",
                    quantity(f_a, "N", &VALUE_PREFIXES, 3)
                ))
                .legend(|(a, b)| Cross::new((a + 10, b), 4, BLACK));
        }
        legend(&mut ch)
    }

    /// Residuals (model − data) over the zoom; the axis spans the fitted points' residuals
    /// (points outside the fitting range beyond them are cut off).
    fn residual_panel(&self, area: &Area<'_>) -> Draw {
        let Span { lo, hi } = self.zoom;
        let res = |i: usize| self.model[i] - self.data[i];
        let shown = |fit_only: bool| {
            (0..self.x.len())
                .filter(move |&i| self.zoom.contains(self.x[i]) && (self.in_fit[i] || !fit_only))
                .map(res)
        };
        let r = match shown(true).next().is_some() {
            true => range(shown(true)),
            false => range(shown(false)),
        };
        let f = Frame::new((lo, hi), r);
        let mut ch = chart(area, None, &f, true)?;
        mesh(
            &mut ch,
            Some(&format!(
                "overlap h − c [{}m] (c: the fitted contact point)",
                f.px.symbol
            )),
            &format!("residual [{}N]", f.py.symbol),
        )?;
        let axis = [f.at(lo, 0.0), f.at(hi, 0.0)];
        line(&mut ch, &axis, BLACK.mix(0.5).stroke_width(1), None)?;
        self.measured(&mut ch, &f, &res, &|seg| seg.color, false)?;
        zero_line(&mut ch, CONTACT, None)
    }

    /// The whole curve, with the zoom window shaded.
    fn overview_panel(&self, area: &Area<'_>) -> Draw {
        let x = range(self.x.iter().copied());
        let f = Frame::new(x, range(self.data.iter().chain(&self.model).copied()));
        let mut ch = chart(area, Some("whole curve"), &f, true)?;
        mesh(
            &mut ch,
            Some(&format!("overlap h − c [{}m]", f.px.symbol)),
            &format!("force [{}N]", f.py.symbol),
        )?;
        let (a, b) = (f.at(self.zoom.lo, 0.0).0, f.at(self.zoom.hi, 0.0).0);
        span(
            &mut ch,
            (a, b),
            WINDOW,
            Some(WINDOW_EDGE),
            "zoom window (top panels)",
        )?;
        self.measured(&mut ch, &f, &|i| self.data[i], &|seg| seg.light, false)?;
        self.model_lines(&mut ch, &f, 1, false)?;
        zero_line(&mut ch, CONTACT, None)?;
        legend(&mut ch)
    }
}
