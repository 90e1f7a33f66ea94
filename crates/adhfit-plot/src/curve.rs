//! A fitted force curve as the figures draw it ([`Curve`]): overlap, data and model at every
//! point, which points entered the fit, the segments, the zoom window and the model's
//! pull-off, read from an objective at a report's solution. The SVG figure (`fit.rs`) and the
//! HTML report's sketches (`report::sketch`) draw from it.

use crate::depth::DepthProfile;
use std::ops::Range;

use plotters::style::RGBColor;

use crate::palette::{BLUE, BLUE_DATA, RED, RED_DATA};
use crate::zoom::{FittedCurve, Span};
use adhfit_fit::{fitted_points, FitReport, Objective};

/// One force curve of the fit, ready to draw (SI units; overlap in model coordinates).
pub(crate) struct Curve<'a> {
    pub(crate) name: &'a str,
    /// Overlap h − c [m].
    pub(crate) x: Vec<f64>,
    /// Measured force [N].
    pub(crate) data: Vec<f64>,
    /// Model force [N].
    pub(crate) model: Vec<f64>,
    /// Whether each point enters the fit.
    pub(crate) in_fit: Vec<bool>,
    /// First retract point.
    pub(crate) n_app: usize,
    /// Whether the fitting range limits the indentation or the force (not only the segments).
    pub(crate) ranged: bool,
    /// Fitted contact point [m] in tip coordinates (the report's `tip_position_m`; the x axis
    /// is h − c with c the contact offset in data coordinates).
    pub(crate) contact_tip: f64,
    /// The zoom window [m].
    pub(crate) zoom: Span,
    /// The model's pull-off: its point and its depth F_A [N] below the model's baseline.
    pub(crate) pull_off: Option<(usize, f64)>,
    /// The modulus in depth windows, where the fit has them (`--depth-profile`).
    pub(crate) depth: Option<DepthProfile>,
}

/// A segment of a curve: its points, colours and name.
pub(crate) struct Segment {
    pub(crate) points: Range<usize>,
    /// Colour of the model and of the residuals.
    pub(crate) color: RGBColor,
    /// Colour of the measured points.
    pub(crate) light: RGBColor,
    pub(crate) name: &'static str,
}

impl<'a> Curve<'a> {
    /// The curve of experiment `k` at coordinates `u` with model values `model`; `None` for
    /// an experiment that is not a force curve.
    pub(crate) fn new(
        obj: &'a Objective,
        report: &'a FitReport,
        k: usize,
        model: &[f64],
    ) -> Option<Self> {
        let u = &report.solution;
        let t = obj.experiments[k].curve()?;
        // One model value per point (Objective::model_values); never read past either.
        let n = t.curve.h.len().min(t.curve.force.len()).min(model.len());
        let (h, data, model) = (&t.curve.h[..n], &t.curve.force[..n], &model[..n]);
        let n_app = t.curve.retract_start.min(n);
        let nuisance = obj.nuisance_values(k, u);
        let contact = *nuisance.first()?;
        // The model's baseline: what the nuisance parameters add to the contact force (as
        // CurveTarget::predict adds them).
        let baseline: Vec<f64> = (0..n).map(|i| t.baseline_at(&nuisance, i)).collect();
        let less =
            |v: &[f64]| -> Vec<f64> { v.iter().zip(&baseline).map(|(a, b)| a - b).collect() };
        let x: Vec<f64> = h.iter().map(|h| h - contact).collect();
        let (force, contact_force) = (less(data), less(model));
        let zoom = FittedCurve {
            overlap: &x,
            force: &force,
            model: &contact_force,
            retract_start: n_app,
        }
        .zoom();
        let mut in_fit = vec![false; x.len()];
        // The points of the fit's last range (it follows the contact point with
        // `--range-from fitted`).
        for &i in fitted_points(obj, report, k).iter().filter(|&&i| i < n) {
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
            data: data.to_vec(),
            model: model.to_vec(),
            in_fit,
            n_app,
            ranged: t.range.max_indentation.is_some()
                || t.range.force_window.is_some()
                || t.range.tip_window.is_some(),
            contact_tip: (report.nuisance.iter())
                .find(|(name, _)| *name == obj.experiments[k].name)
                .map_or(-contact, |(_, n)| n.contact_point.tip_position_m),
            zoom,
            pull_off,
            depth: DepthProfile::of(report, k),
        })
    }

    /// Approach and retract.
    pub(crate) fn segments(&self) -> [Segment; 2] {
        [
            Segment {
                points: 0..self.n_app,
                color: BLUE,
                light: BLUE_DATA,
                name: "approach",
            },
            Segment {
                points: self.n_app..self.x.len(),
                color: RED,
                light: RED_DATA,
                name: "retract",
            },
        ]
    }

    /// The runs of consecutive points of `seg` that are all inside the fitting range, or
    /// all outside it.
    pub(crate) fn runs(&self, seg: &Range<usize>) -> Vec<(Range<usize>, bool)> {
        let mut out = Vec::new();
        let mut start = seg.start;
        while start < seg.end {
            let fit = self.in_fit[start];
            let end = (start..seg.end)
                .find(|&i| self.in_fit[i] != fit)
                .unwrap_or(seg.end);
            out.push((start..end, fit));
            start = end;
        }
        out
    }

    /// The overlap range of the fitted points in the zoom, when the fitting range limits the
    /// indentation or the force (a fit of one segment leaves points out, not overlaps: its
    /// points outside are grey, with no span).
    pub(crate) fn fitted_span(&self) -> Option<Span> {
        let (lo, hi) = (0..self.x.len())
            .filter(|&i| self.in_fit[i] && self.zoom.contains(self.x[i]))
            .fold((f64::MAX, f64::MIN), |(a, b), i| {
                (a.min(self.x[i]), b.max(self.x[i]))
            });
        (self.ranged && lo <= hi).then_some(Span { lo, hi })
    }
}
