//! # adhfit-plot
//!
//! SVG figures (plotters): a fit's force curves ([`fit_curves`], zoomed on the contact
//! region [`FittedCurve::zoom`]) and the paper-style figures
//! of simulated impacts ([`impact_figures`], [`impact_figure_files`]); a lateral fit's friction
//! loops and its friction–load line ([`lateral_figure`], with the loops' measured friction
//! [`loop_height`](adhfit_afm::afm::loop_height)); and, written directly, heat maps of a fitted quantity over a force
//! map ([`heat_map_svg`], [`write_heat_map`]) with the quantities they show
//! ([`map_quantities`]); the tables of a batch ([`map_csv`], [`summary_csv`]); and the
//! self-contained HTML report of a batch or a fit ([`report`]: [`write_report`] of a
//! [`Page`]).
//! Every file is drawn to a temporary name and renamed on success, so a failure leaves nothing
//! behind.
//!
//! [`table`] holds the terminal table of simulations.
#![deny(clippy::float_cmp)]
// Units are written in brackets ([N], [m]); they are not links.
#![allow(rustdoc::broken_intra_doc_links)]

use std::path::Path;

use adhfit_core::error::Error;

mod axis;
mod batch_table;
mod chart;
mod clip;
mod curve;
mod decimate;
mod depth;
mod fit;
mod heatmap;
mod impact;
pub(crate) mod labels;
mod lateral;
mod lateral_fit;
mod map_quantity;
mod palette;
pub mod report;
pub mod table;
mod viridis;
mod zoom;

pub(crate) use drawing_error as err;

pub use batch_table::{map_csv, summary_csv};
pub use fit::fit_curves;
pub use heatmap::{
    heat_map_svg, write_heat_map, ColourScale, GridIndex, HeatMap, MapPoint, Mark, FAILED_FILL,
    POOR_DOT, SINGLE_CELL_M,
};
pub use impact::{impact_figure_files, impact_figures, Figure, FIGURES};
pub use lateral::{lateral_figure, FrictionLoad, FrictionPoint, LateralLoop};
pub use lateral_fit::fit_lateral;
pub use map_quantity::{map_quantities, MapQuantity};
pub use report::{plan_settings, report_html, write_report, CurveSketch, Page, Setting, Sketcher};
pub use viridis::viridis;
pub use zoom::{FittedCurve, Span};

/// Checks that `path` names an SVG file (extension `.svg`, any case): the figures are drawn
/// as SVG only, and SVG under another name (`.png`) would mislead every viewer.
///
/// # Errors
/// [`Error::Parse`] naming the file and the extension it should have.
pub fn check_svg_path(path: &Path) -> Result<(), Error> {
    let ext = path.extension().map(|x| x.to_string_lossy().to_lowercase());
    if ext.as_deref() == Some("svg") {
        return Ok(());
    }
    let got = ext.map_or("no extension".to_string(), |x| format!(".{x}"));
    Err(Error::Parse {
        path: path.to_path_buf(),
        message: format!(
            "figures are written as SVG only: name the file *.svg (got {got}; convert it \
             afterwards, e.g. rsvg-convert -o fig.png fig.svg)"
        ),
    })
}

/// The error of drawing into `path` ([`Error::Parse`] naming the file), for `map_err`.
pub fn drawing_error<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> Error + '_ {
    move |e| Error::Parse {
        path: path.to_path_buf(),
        message: format!("drawing the plot: {e}"),
    }
}

/// Axis range of the values, padded by 5 % (and never empty).
pub(crate) fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
    if lo > hi {
        return (-1.0, 1.0);
    }
    let pad = 0.05 * (hi - lo).max(1e-12 * hi.abs().max(lo.abs())).max(1e-30);
    (lo - pad, hi + pad)
}

// The face: what users outside this module need.
pub use table::simulation_table;
