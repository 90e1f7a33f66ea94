//! A plotters chart in SI-prefixed units with round ticks ([`Ticked`]), and series drawn on
//! it decimated in its pixels ([`crate::decimate`]) and cut to its rectangle
//! ([`crate::clip`]): lines, markers, and measured points as one or the other by how
//! dense they are.

use plotters::chart::SeriesAnno;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::axis::Ticked;
use crate::clip::{clip, Rect};
use crate::decimate;
use crate::labels::ticks;
use adhfit_core::si::{prefix_for, Prefix, LENGTH_PREFIXES, VALUE_PREFIXES};

/// A drawing error, given its file by the caller.
pub(crate) type Draw<T = ()> = std::result::Result<T, String>;
pub(crate) type Area<'b> = DrawingArea<SVGBackend<'b>, Shift>;
pub(crate) type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<Ticked, Ticked>>;

/// Marker radius of measured points [px].
const DOT: u32 = 2;

pub(crate) fn s<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// A panel's axes: SI ranges, the prefixes they are drawn in, and how measured points are
/// drawn.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Frame {
    /// x range [SI].
    pub x: (f64, f64),
    /// y range [SI].
    pub y: (f64, f64),
    /// Prefix of x (a length: nm, µm, mm).
    pub px: Prefix,
    /// Prefix of y (pN, nN, µN, ...).
    pub py: Prefix,
}

impl Frame {
    /// The frame of x ∈ `x` [m] and y ∈ `y` [N or any SI unit], each with the prefix that
    /// labels its larger end 1 to 999.
    pub(crate) fn new(x: (f64, f64), y: (f64, f64)) -> Self {
        let big = |r: (f64, f64)| r.0.abs().max(r.1.abs());
        Frame {
            x,
            y,
            px: prefix_for(big(x), &LENGTH_PREFIXES),
            py: prefix_for(big(y), &VALUE_PREFIXES),
        }
    }

    /// The point (x [m], y [SI]) in chart units.
    pub(crate) fn at(&self, x: f64, y: f64) -> (f64, f64) {
        (x / self.px.factor, y / self.py.factor)
    }

    /// The panel's rectangle in chart units.
    pub(crate) fn rect(&self) -> Rect {
        let (a, b) = (self.at(self.x.0, self.y.0), self.at(self.x.1, self.y.1));
        Rect {
            x: (a.0, b.0),
            y: (a.1, b.1),
        }
    }
}

/// A chart on `area` over `f` with round ticks; a caption if given; room for the x axis's
/// description if `x_desc`.
pub(crate) fn chart<'a, 'b>(
    area: &'a Area<'b>,
    caption: Option<&str>,
    f: &Frame,
    x_desc: bool,
) -> Draw<Chart<'a, 'b>> {
    let r = f.rect();
    // About one tick per 80 px across and per 45 px up, but at least 3 up: a short panel
    // whose range falls just short of two steps of 1, 2 or 5 gets the next smaller step.
    let (w, h) = area.dim_in_pixel();
    let tx = f64::from(w) / 80.0;
    let ty = (f64::from(h) / 45.0).max(3.0);
    let ty = match ticks(r.y.0, r.y.1, ty).values.len() < 3 {
        true => 2.0 * ty,
        false => ty,
    };
    let mut b = ChartBuilder::on(area);
    if let Some(c) = caption {
        b.caption(c, ("sans-serif", 16));
    }
    b.margin(10)
        .margin_right(20)
        .x_label_area_size(if x_desc { 38 } else { 22 })
        .y_label_area_size(64)
        .build_cartesian_2d(Ticked::new(r.x.0, r.x.1, tx), Ticked::new(r.y.0, r.y.1, ty))
        .map_err(s)
}

/// The mesh of `ch`: its grid, tick labels and axis descriptions.
pub(crate) fn mesh(ch: &mut Chart<'_, '_>, x_desc: Option<&str>, y_desc: &str) -> Draw {
    let mut m = ch.configure_mesh();
    m.bold_line_style(BLACK.mix(0.12))
        .label_style(("sans-serif", 12))
        .y_desc(y_desc);
    if let Some(d) = x_desc {
        m.x_desc(d);
    }
    m.draw().map_err(s)
}

/// The legend of `ch`, upper left.
pub(crate) fn legend<'a, 'b: 'a>(ch: &mut Chart<'a, 'b>) -> Draw {
    legend_at(ch, SeriesLabelPosition::UpperLeft)
}

/// [`legend`] at `position`.
pub(crate) fn legend_at<'a, 'b: 'a>(ch: &mut Chart<'a, 'b>, position: SeriesLabelPosition) -> Draw {
    ch.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .position(position)
        .draw()
        .map_err(s)
}

/// Draws the polyline `pts` (chart units) cut to the chart and decimated in its pixels.
pub(crate) fn line(
    ch: &mut Chart<'_, '_>,
    pts: &[(f64, f64)],
    style: ShapeStyle,
    label: Option<&str>,
) -> Draw {
    let rect = rect_of(ch);
    for (j, part) in clip(pts, rect).iter().enumerate() {
        let px: Vec<decimate::Pixel> = part.iter().map(|p| ch.backend_coord(p)).collect();
        let keep = decimate::straight(&px, &decimate::polyline(&px));
        let anno = ch
            .draw_series(LineSeries::new(keep.iter().map(|&i| part[i]), style))
            .map_err(s)?;
        if let (0, Some(l)) = (j, label) {
            anno.label(l)
                .legend(move |(a, b)| PathElement::new(vec![(a, b), (a + 20, b)], style));
        }
    }
    Ok(())
}

/// Draws markers at the points `pts` (chart units) inside the chart, one per pixel (a
/// second marker on the same pixel would be drawn exactly over the first).
pub(crate) fn dots(
    ch: &mut Chart<'_, '_>,
    pts: &[(f64, f64)],
    color: RGBColor,
    label: Option<&str>,
) -> Draw {
    let rect = rect_of(ch);
    let inside: Vec<(f64, f64)> = pts.iter().copied().filter(|&p| rect.contains(p)).collect();
    if inside.is_empty() {
        return Ok(());
    }
    let px: Vec<decimate::Pixel> = inside.iter().map(|p| ch.backend_coord(p)).collect();
    let keep = decimate::scatter(&px, 1);
    let anno = ch
        .draw_series(
            keep.iter()
                .map(|&i| Circle::new(inside[i], DOT, color.filled())),
        )
        .map_err(s)?;
    if let Some(l) = label {
        anno.label(l)
            .legend(move |(a, b)| Circle::new((a + 10, b), 3, color.filled()));
    }
    Ok(())
}

/// How a panel draws measured points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Points {
    /// A marker each, while there are fewer points than the panel has pixel columns.
    Dots,
    /// A thin line through them once they are denser: markers would merge into a band, and
    /// a band of noise is as many markers as it has pixels (a 10⁵-point curve's residuals
    /// made a 6.5 MB SVG), where the decimated line is at most 4 points per column.
    Line,
}

impl Points {
    /// The way to draw `n` points across the plotting area of `ch`.
    pub(crate) fn for_count(ch: &Chart<'_, '_>, n: usize) -> Self {
        match n > ch.plotting_area().dim_in_pixel().0 as usize {
            true => Points::Line,
            false => Points::Dots,
        }
    }

    /// Draws the measured points `pts` (chart units, consecutive points of one run) in
    /// `color`.
    pub(crate) fn draw(
        self,
        ch: &mut Chart<'_, '_>,
        pts: &[(f64, f64)],
        color: RGBColor,
        label: Option<&str>,
    ) -> Draw {
        match self {
            Points::Dots => dots(ch, pts, color, label),
            Points::Line => line(ch, pts, color.stroke_width(1), label),
        }
    }
}

/// A dashed vertical line at x = 0 across the chart.
pub(crate) fn zero_line(ch: &mut Chart<'_, '_>, color: RGBColor, label: Option<&str>) -> Draw {
    let r = rect_of(ch);
    let style = color.stroke_width(1);
    let anno = ch
        .draw_series(DashedLineSeries::new(
            [(0.0, r.y.0), (0.0, r.y.1)],
            6,
            4,
            style,
        ))
        .map_err(s)?;
    if let Some(l) = label {
        anno.label(l)
            .legend(move |(a, b)| PathElement::new(vec![(a + 10, b - 6), (a + 10, b + 6)], style));
    }
    Ok(())
}

/// Shades the span x0..x1 (chart units) over the chart's height.
pub(crate) fn span(
    ch: &mut Chart<'_, '_>,
    (x0, x1): (f64, f64),
    fill: RGBColor,
    border: Option<RGBColor>,
    label: &str,
) -> Draw {
    let r = rect_of(ch);
    let (a, b) = (x0.max(r.x.0), x1.min(r.x.1));
    if a >= b {
        return Ok(());
    }
    let anno: &mut SeriesAnno<'_, SVGBackend<'_>> = ch
        .draw_series([Rectangle::new([(a, r.y.0), (b, r.y.1)], fill.filled())])
        .map_err(s)?;
    anno.label(label)
        .legend(move |(a, b)| Rectangle::new([(a, b - 5), (a + 20, b + 5)], fill.filled()));
    if let Some(c) = border {
        ch.draw_series([Rectangle::new([(a, r.y.0), (b, r.y.1)], c.stroke_width(1))])
            .map_err(s)?;
    }
    Ok(())
}

/// The chart's rectangle in chart units.
fn rect_of(ch: &Chart<'_, '_>) -> Rect {
    let (x, y) = (ch.x_range(), ch.y_range());
    Rect {
        x: (x.start, x.end),
        y: (y.start, y.end),
    }
}
