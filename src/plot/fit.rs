//! SVG figures of a fit: for every force curve, force against the model overlap with data and
//! model (approach and retract told apart, the model's pull-off marked), and the residuals
//! below it.

use std::path::Path;

use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::fit::follow::fitted_points;
use crate::fit::objective::Objective;
use crate::fit::report::FitReport;
use crate::io::staged::Staged;
use crate::plot::{err, range};

/// Draws the force curves of `obj` at the fitted solution of `report` into `path` (SVG),
/// written to a temporary file and renamed, so a failure leaves nothing.
///
/// # Errors
/// [`Error::Parse`] if `path` does not end in `.svg` ([`crate::plot::check_svg_path`]) or
/// drawing fails; [`Error::Setting`] if the fit has no force curves.
pub fn fit_curves(obj: &Objective, report: &FitReport, path: &Path) -> Result<()> {
    crate::plot::check_svg_path(path)?;
    let pred = obj.model_values(&report.solution)?;
    let curves: Vec<usize> = (0..obj.experiments.len())
        .filter(|&k| obj.experiments[k].curve().is_some())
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
        let root = SVGBackend::new(&tmp, (900, 520 * curves.len() as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(&e)?;
        for (row, &k) in root.split_evenly((curves.len(), 1)).iter().zip(&curves) {
            let Some(t) = obj.experiments[k].curve() else {
                continue;
            };
            let c = obj.nuisance_values(k, &report.solution)[0];
            let n_app = t.curve.retract_start;
            // Overlap [nm] and force [nN] of data, model and residual.
            let x: Vec<f64> = t.curve.h.iter().map(|h| (h - c) * 1e9).collect();
            let data: Vec<f64> = t.curve.force.iter().map(|f| f * 1e9).collect();
            let model: Vec<f64> = pred[k].iter().map(|f| f * 1e9).collect();
            let res: Vec<f64> = model.iter().zip(&data).map(|(m, d)| m - d).collect();
            let mut in_fit = vec![false; x.len()];
            for &i in fitted_points(obj, report, k) {
                in_fit[i] = true;
            }
            let excluded = in_fit.iter().any(|f| !f);
            let (top, bottom) = row.split_vertically(row.dim_in_pixel().1 * 7 / 10);
            let (x0, x1) = range(x.iter().copied());
            let (y0, y1) = range(data.iter().chain(&model).copied());
            let mut ch = ChartBuilder::on(&top)
                .caption(&obj.experiments[k].name, ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(30)
                .y_label_area_size(60)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(&e)?;
            ch.configure_mesh()
                .y_desc("force [nN]")
                .draw()
                .map_err(&e)?;
            let blue = RGBColor(40, 90, 200);
            let red = RGBColor(200, 50, 40);
            for (seg, color, label) in [
                (0..n_app, blue, "approach"),
                (n_app..x.len(), red, "retract"),
            ] {
                ch.draw_series(
                    seg.clone()
                        .filter(|&i| in_fit[i])
                        .map(|i| Circle::new((x[i], data[i]), 1, color.mix(0.35).filled())),
                )
                .map_err(&e)?
                .label(format!("data, {label}"))
                .legend(move |(a, b)| Circle::new((a + 10, b), 3, color.filled()));
                ch.draw_series(LineSeries::new(
                    seg.map(|i| (x[i], model[i])),
                    color.stroke_width(2),
                ))
                .map_err(&e)?
                .label(format!("model, {label}"))
                .legend(move |(a, b)| PathElement::new(vec![(a, b), (a + 20, b)], color));
            }
            let grey = RGBColor(150, 150, 150);
            if excluded {
                ch.draw_series(
                    (0..x.len())
                        .filter(|&i| !in_fit[i])
                        .map(|i| Circle::new((x[i], data[i]), 1, grey.mix(0.5).filled())),
                )
                .map_err(&e)?
                .label("data outside the fitting range")
                .legend(move |(a, b)| Circle::new((a + 10, b), 3, grey.filled()));
            }
            // The model's pull-off: the most attractive force on the retract.
            if let Some(i) = (n_app..x.len()).min_by(|&a, &b| model[a].total_cmp(&model[b])) {
                ch.draw_series([Cross::new((x[i], model[i]), 6, BLACK.stroke_width(2))])
                    .map_err(&e)?
                    .label(format!("pull-off {:.3} nN", -model[i]))
                    .legend(|(a, b)| Cross::new((a + 10, b), 4, BLACK));
            }
            ch.configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperLeft)
                .draw()
                .map_err(&e)?;
            let (r0, r1) = range(res.iter().copied());
            let mut rc = ChartBuilder::on(&bottom)
                .margin(10)
                .x_label_area_size(35)
                .y_label_area_size(60)
                .build_cartesian_2d(x0..x1, r0..r1)
                .map_err(&e)?;
            rc.configure_mesh()
                .x_desc("overlap h − contact offset [nm]")
                .y_desc("residual [nN]")
                .draw()
                .map_err(&e)?;
            rc.draw_series((0..x.len()).map(|i| {
                let color = match (in_fit[i], i < n_app) {
                    (false, _) => grey,
                    (true, true) => blue,
                    (true, false) => red,
                };
                Circle::new((x[i], res[i]), 1, color.mix(0.5).filled())
            }))
            .map_err(&e)?;
        }
        root.present().map_err(&e)?;
    }
    staged.commit()
}
