//! The modulus against the indentation depth in a fit's figure (`--plot` with `--depth-profile
//! N`, issue 28): a panel under a curve's three, each window's Young's modulus E at the middle
//! of its depth range, its standard error as a vertical bar and the range it covers as a
//! horizontal one, over the whole fit's E as a line with its standard-error band.

use plotters::prelude::*;

use crate::chart::{chart, legend_at, line, mesh, s, Area, Draw, Frame};
use crate::palette::BLUE;
use crate::range;
use adhfit_core::si::{quantity, VALUE_PREFIXES};
use adhfit_fit::{DepthWindow, FitReport};

/// The whole fit's E, its band and its line.
const WHOLE: RGBColor = RGBColor(120, 120, 120);
const BAND: RGBColor = RGBColor(230, 230, 230);

/// One curve's depth profile and the whole fit's modulus it is compared with.
pub(crate) struct DepthProfile {
    /// The windows, shallowest first.
    windows: Vec<DepthWindow>,
    /// The whole fit's E [Pa] and its standard error, where the report has E (free or
    /// derived from E*).
    whole: Option<(f64, Option<f64>)>,
}

impl DepthProfile {
    /// The profile of experiment `k` of `report`; `None` where it has none.
    pub(crate) fn of(report: &FitReport, k: usize) -> Option<Self> {
        let windows = report.experiments.get(k)?.depth_profile.clone()?;
        let whole = (report.parameters.iter().chain(&report.derived))
            .find(|(name, _)| name == "E")
            .map(|(_, e)| (e.value, e.std_error));
        Some(DepthProfile { windows, whole })
    }

    /// Draws the panel on `area`.
    pub(crate) fn panel(&self, area: &Area<'_>) -> Draw {
        let fitted: Vec<(&DepthWindow, f64, f64)> = (self.windows.iter())
            .filter_map(|w| Some((w, w.e?, w.e_std_error.unwrap_or(0.0))))
            .collect();
        let deepest = self.windows.iter().fold(0.0f64, |m, w| m.max(w.to_m));
        let whole = self.whole.map(|(e, se)| (e, se.unwrap_or(0.0)));
        let ys = (fitted.iter())
            .flat_map(|&(_, e, se)| [e - se, e + se])
            .chain(whole.iter().flat_map(|&(e, se)| [e - se, e + se]));
        // A margin on the right, so that the deepest window's range bar ends inside.
        let right = 1.04 * deepest.max(f64::MIN_POSITIVE);
        let f = Frame::new((0.0, right), range(ys));
        let empty = self.windows.len() - fitted.len();
        let caption = match empty {
            0 => "modulus against depth".to_string(),
            n => format!("modulus against depth ({n} of the windows hold too few points)"),
        };
        let mut ch = chart(area, Some(&caption), &f, true)?;
        mesh(
            &mut ch,
            Some(&format!(
                "indentation past the fitted contact point [{}m]",
                f.px.symbol
            )),
            &format!("E [{}Pa]", f.py.symbol),
        )?;
        if let Some((e, se)) = whole {
            let (a, b) = (f.at(0.0, e - se), f.at(right, e + se));
            ch.draw_series([Rectangle::new([a, b], BAND.filled())])
                .map_err(s)?;
            let label = format!("whole fit: E = {}", quantity(e, "Pa", &VALUE_PREFIXES, 4));
            let pts = [f.at(0.0, e), f.at(right, e)];
            line(&mut ch, &pts, WHOLE.stroke_width(1), Some(&label))?;
        }
        let style = BLUE.stroke_width(2);
        ch.draw_series(fitted.iter().map(|&(w, e, se)| {
            let (x, y) = f.at(0.5 * (w.from_m + w.to_m), e);
            let (lo, hi) = (f.at(0.0, e - se).1, f.at(0.0, e + se).1);
            ErrorBar::new_vertical(x, lo, y, hi, style, 8)
        }))
        .map_err(s)?
        .label("window's E ± standard error")
        .legend(|(a, b)| Circle::new((a + 10, b), 4, BLUE.filled()));
        ch.draw_series(fitted.iter().map(|&(w, e, _)| {
            let (l, y) = f.at(w.from_m, e);
            let (r, mid) = (f.at(w.to_m, e).0, f.at(0.5 * (w.from_m + w.to_m), e).0);
            ErrorBar::new_horizontal(y, l, mid, r, BLUE.mix(0.6).stroke_width(1), 6)
        }))
        .map_err(s)?
        .label("window's depth range")
        .legend(|(a, b)| PathElement::new(vec![(a, b), (a + 20, b)], BLUE.mix(0.6)));
        ch.draw_series(
            fitted.iter().map(|&(w, e, _)| {
                Circle::new(f.at(0.5 * (w.from_m + w.to_m), e), 4, BLUE.filled())
            }),
        )
        .map_err(s)?;
        legend_at(&mut ch, SeriesLabelPosition::UpperRight)
    }
}
