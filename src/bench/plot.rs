//! The work–precision figure of `adhfit bench` (`bench.svg`): error against median time per
//! impact, log–log, one line per model and method in ladder order.

use std::path::Path;

use plotters::prelude::*;

use crate::bench::report::Report;
use crate::bench::workprecision::ImpactPoint;
use adhfit::contact::Model;
use adhfit::error::{Error, Result};
use adhfit::plot::drawing_error as err;

/// Draws the figure of `report` into `path` (through a temporary file renamed on success).
pub(crate) fn work_precision_figure(report: &Report, path: &Path) -> Result<()> {
    let tmp = path.with_extension("svg.tmp");
    draw(report, &tmp).map_err(err(path))?;
    std::fs::rename(&tmp, path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })
}

fn draw(r: &Report, tmp: &Path) -> std::result::Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(tmp, (900, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let pts: Vec<&ImpactPoint> = r.impact.iter().filter(|p| p.error > 0.0).collect();
    let (mut tmin, mut tmax, mut emin, mut emax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in &pts {
        tmin = tmin.min(p.time_per_impact_s);
        tmax = tmax.max(p.time_per_impact_s);
        emin = emin.min(p.error);
        emax = emax.max(p.error);
    }
    if pts.is_empty() {
        (tmin, tmax, emin, emax) = (1e-6, 1e-3, 1e-12, 1.0);
    }
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "reference impact: error vs time per impact",
            ("sans-serif", 22),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(
            (tmin / 1.5..tmax * 1.5).log_scale(),
            (emin / 3.0..emax * 3.0).log_scale(),
        )?;
    chart
        .configure_mesh()
        .x_desc("median wall time per impact [s]")
        .y_desc("max relative error")
        .x_label_formatter(&|x| format!("{x:.0e}"))
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .draw()?;
    let colors = [RED, BLUE, GREEN, MAGENTA, CYAN, BLACK];
    let mut k = 0;
    for model in Model::PRESETS {
        for method in ["dopri5", "verlet"] {
            let mut series: Vec<(f64, f64)> = pts
                .iter()
                .filter(|p| p.model == model.to_string() && p.method == method)
                .map(|p| (p.time_per_impact_s, p.error))
                .collect();
            // In ladder order (step or tolerance), so timing noise shows as scatter along
            // the curve rather than as zig-zags.
            series.sort_by(|a, b| b.1.total_cmp(&a.1));
            let c = colors[k % colors.len()];
            k += 1;
            chart
                .draw_series(LineSeries::new(series.clone(), c.stroke_width(2)))?
                .label(format!("{model} {method}"))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
            chart.draw_series(
                series
                    .iter()
                    .map(|&(x, y)| Circle::new((x, y), 3, c.filled())),
            )?;
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}
