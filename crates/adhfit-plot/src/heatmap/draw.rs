//! The SVG text of a heat map: layout in pixels, then the cells, axes, colour bar and legend.

use crate::labels::{log_ticks, ticks, Ticks};
use crate::viridis::{hex, VIRIDIS};
use adhfit_core::si::sig;

use super::data::{HeatMap, Mark, FAILED_CROSS, FAILED_FILL, POOR_DOT};
use super::scale::{shown, Colours, Frame, Range};

/// `s` with XML's special characters escaped.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Approximate width [px] of `s` in a sans-serif font of `size` px.
fn text_width(s: &str, size: f64) -> f64 {
    0.6 * size * s.chars().count() as f64
}

const FONT: f64 = 13.0;
const LABEL_FONT: f64 = 15.0;
const TITLE_FONT: f64 = 18.0;
/// Height of the title band [px].
const TOP: f64 = 52.0;
const TICK: f64 = 6.0;
const BAR_WIDTH: f64 = 22.0;
const BAR_MIN_HEIGHT: f64 = 240.0;
/// Side of a legend entry's swatch [px].
const SWATCH: f64 = 14.0;
/// Height of a legend line [px].
const LEGEND_LINE: f64 = SWATCH + 8.0;

/// Where the figure's parts go [px]; x to the right, y down from the top left corner.
struct Layout {
    /// Pixels per metre, along x and y alike.
    scale: f64,
    /// The plot box: left edge, width, height (its top is [`TOP`]).
    left: f64,
    w: f64,
    h: f64,
    /// Ticks of the axes, in the frame's length prefix.
    x_ticks: Ticks,
    y_ticks: Ticks,
    /// The colour bar: left edge, height (top at [`TOP`]); its ticks in the values' prefix.
    bar_x: f64,
    bar_h: f64,
    bar_ticks: Ticks,
    /// The colour bar's rotated label (its baseline's x).
    bar_label_x: f64,
    /// Top of the failed legend.
    legend_y: f64,
    width: f64,
    height: f64,
}

impl Layout {
    fn new(map: &HeatMap<'_>, f: &Frame, c: &Colours) -> Self {
        let scale = f.scale();
        let (w, h) = ((f.x1 - f.x0) * scale, (f.y1 - f.y0) * scale);
        let a = f.axis.factor;
        let x_ticks = ticks(f.x0 / a, f.x1 / a, w / 90.0);
        let y_ticks = ticks(f.y0 / a, f.y1 / a, h / 60.0);
        let widest = |t: &Ticks, least: f64| {
            t.values
                .iter()
                .map(|&v| text_width(&t.label(v), FONT))
                .fold(least, f64::max)
        };
        let left = 14.0 + LABEL_FONT + 10.0 + widest(&y_ticks, 0.0) + TICK + 4.0;
        let (bar_x, bar_h) = (left + w + 28.0, h.max(BAR_MIN_HEIGHT));
        let p = c.prefix.factor;
        let bar_ticks = c
            .range
            .map_or_else(Ticks::default, |Range { lo, hi, log }| match log {
                true => log_ticks(lo / p, hi / p, bar_h / 30.0),
                false => ticks(lo / p, hi / p, bar_h / 50.0),
            });
        let least = match c.range {
            Some(_) => 0.0,
            None => text_width(NO_VALUES, FONT),
        };
        let bar_text = bar_x + BAR_WIDTH + TICK + 4.0 + widest(&bar_ticks, least);
        let bar_label_x = bar_text + 10.0 + 0.8 * LABEL_FONT;
        let legend_y = TOP + bar_h + 22.0;
        let legend_w = [c.legend(map), c.poor_legend(map)]
            .iter()
            .map(|s| text_width(s, FONT))
            .chain(c.scale_note().map(|s| text_width(s, FONT) - SWATCH - 6.0))
            .fold(0.0, f64::max);
        let legend_lines = 2.0 + f64::from(u8::from(c.scale_note().is_some()));
        let width = (bar_label_x + 14.0)
            .max(bar_x + SWATCH + 6.0 + legend_w + 14.0)
            .max(text_width(map.title, TITLE_FONT) + 28.0)
            .ceil();
        let height = (TOP + h + TICK + 4.0 + FONT + 12.0 + LABEL_FONT + 14.0)
            .max(legend_y + legend_lines * LEGEND_LINE - (LEGEND_LINE - SWATCH) + 14.0)
            .ceil();
        Layout {
            scale,
            left,
            w,
            h,
            x_ticks,
            y_ticks,
            bar_x,
            bar_h,
            bar_ticks,
            bar_label_x,
            legend_y,
            width,
            height,
        }
    }
}

/// What the colour bar says when no curve has a value.
const NO_VALUES: &str = "no values";

/// A heat map being drawn.
struct Figure<'a> {
    map: &'a HeatMap<'a>,
    f: Frame,
    c: Colours,
    l: Layout,
    out: String,
}

/// The SVG text of `map`.
pub(super) fn draw(map: &HeatMap<'_>, f: Frame, c: Colours) -> String {
    let l = Layout::new(map, &f, &c);
    let (width, height) = (l.width, l.height);
    let out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" \
         viewBox=\"0 0 {width} {height}\" font-family=\"sans-serif\">\n\
         <rect class=\"background\" width=\"{width}\" height=\"{height}\" fill=\"white\"/>\n"
    );
    let mut fig = Figure { map, f, c, l, out };
    fig.out.push_str("<g class=\"title\">\n");
    fig.text(width / 2.0, 30.0, TITLE_FONT, "middle", map.title);
    fig.out.push_str("</g>\n");
    fig.cells();
    fig.axes();
    fig.colour_bar();
    fig.legend();
    fig.out.push_str("</svg>\n");
    fig.out
}

impl Figure<'_> {
    fn text(&mut self, x: f64, y: f64, size: f64, anchor: &str, s: &str) {
        self.out.push_str(&format!(
            "<text x=\"{x:.2}\" y=\"{y:.2}\" font-size=\"{size}\" text-anchor=\"{anchor}\">{}\
             </text>\n",
            esc(s)
        ));
    }

    /// Text reading upwards, centred on (x, y).
    fn rotated_text(&mut self, x: f64, y: f64, size: f64, s: &str) {
        self.out.push_str(&format!(
            "<text transform=\"translate({x:.2},{y:.2}) rotate(-90)\" font-size=\"{size}\" \
             text-anchor=\"middle\">{}</text>\n",
            esc(s)
        ));
    }

    fn line(&mut self, (xa, ya): (f64, f64), (xb, yb): (f64, f64)) {
        self.out.push_str(&format!(
            "<line x1=\"{xa:.2}\" y1=\"{ya:.2}\" x2=\"{xb:.2}\" y2=\"{yb:.2}\" stroke=\"black\"/>\n"
        ));
    }

    /// Pixel column of position `x` [m].
    fn px(&self, x: f64) -> f64 {
        self.l.left + (x - self.f.x0) * self.l.scale
    }

    /// Pixel row of position `y` [m] (y upwards).
    fn py(&self, y: f64) -> f64 {
        TOP + (self.f.y1 - y) * self.l.scale
    }

    /// One `<rect class="cell">` per point, in their order, with its position and value as
    /// `<title>`; failed ones grey (`class="cell failed"`) and crossed, poor ones (`class="cell
    /// poor"`) in their colour under a white dot ringed in black (`class="mark poor"`).
    fn cells(&mut self) {
        self.out
            .push_str("<g class=\"cells\" shape-rendering=\"crispEdges\">\n");
        let (cw, ch) = (self.f.pitch.x * self.l.scale, self.f.pitch.y * self.l.scale);
        let (a, unit) = (self.f.axis, self.c.unit(self.map));
        for p in self.map.points {
            let (x, y) = (self.px(p.x_m) - cw / 2.0, self.py(p.y_m) - ch / 2.0);
            let place = format!(
                "x = {} {}m, y = {} {}m",
                sig(p.x_m / a.factor, 4),
                a.symbol,
                sig(p.y_m / a.factor, 4),
                a.symbol
            );
            let rect = format!("x=\"{x:.3}\" y=\"{y:.3}\" width=\"{cw:.3}\" height=\"{ch:.3}\"");
            let cell = match shown(p) {
                Some(v) => {
                    let poor = p.mark == Mark::Poor;
                    let mut cell = format!(
                        "<rect class=\"cell{}\" {rect} fill=\"{}\"><title>{}: {} = {} {}{}\
                         </title></rect>\n",
                        if poor { " poor" } else { "" },
                        hex(self.c.of(v)),
                        esc(&place),
                        esc(self.map.quantity),
                        sig(v / self.c.prefix.factor, 4),
                        esc(&unit),
                        if poor { " (poor fit)" } else { "" },
                    );
                    if poor {
                        let r = 0.2 * cw.min(ch);
                        cell.push_str(&dot("mark poor", x + cw / 2.0, y + ch / 2.0, r));
                    }
                    cell
                }
                // The cross spans the middle 60 % of the cell, so neighbours stay apart.
                None => format!(
                    "<rect class=\"cell failed\" {rect} fill=\"{}\"><title>{}: {}</title>\
                     </rect>\n<path class=\"cross\" d=\"M{:.3} {:.3}l{:.3} {:.3}m0 {:.3}\
                     l{:.3} {:.3}\" stroke=\"{}\" fill=\"none\"/>\n",
                    hex(FAILED_FILL),
                    esc(&place),
                    match p.value.filter(|v| v.is_finite()) {
                        Some(v) => format!(
                            "failed fit ({} = {} {})",
                            esc(self.map.quantity),
                            sig(v / self.c.prefix.factor, 4),
                            esc(&unit)
                        ),
                        None => "failed".to_string(),
                    },
                    x + 0.2 * cw,
                    y + 0.2 * ch,
                    0.6 * cw,
                    0.6 * ch,
                    -0.6 * ch,
                    -0.6 * cw,
                    0.6 * ch,
                    hex(FAILED_CROSS)
                ),
            };
            self.out.push_str(&cell);
        }
        self.out.push_str("</g>\n");
    }

    /// The plot box, ticks outwards, their labels and the axis labels.
    fn axes(&mut self) {
        let (left, w, h, a) = (self.l.left, self.l.w, self.l.h, self.f.axis);
        self.out.push_str(&format!(
            "<g class=\"axes\">\n<rect x=\"{left:.2}\" y=\"{TOP}\" width=\"{w:.2}\" \
             height=\"{h:.2}\" fill=\"none\" stroke=\"black\"/>\n"
        ));
        for k in 0..self.l.x_ticks.values.len() {
            let v = self.l.x_ticks.values[k];
            let x = self.px(v * a.factor);
            self.line((x, TOP + h), (x, TOP + h + TICK));
            let label = self.l.x_ticks.label(v);
            self.text(x, TOP + h + TICK + 3.0 + FONT, FONT, "middle", &label);
        }
        for k in 0..self.l.y_ticks.values.len() {
            let v = self.l.y_ticks.values[k];
            let y = self.py(v * a.factor);
            self.line((left - TICK, y), (left, y));
            let label = self.l.y_ticks.label(v);
            self.text(left - TICK - 3.0, y + 0.35 * FONT, FONT, "end", &label);
        }
        let x_label_y = TOP + h + TICK + 4.0 + FONT + 10.0 + LABEL_FONT;
        let x_label = format!("x ({}m)", a.symbol);
        self.text(left + w / 2.0, x_label_y, LABEL_FONT, "middle", &x_label);
        let y_label = format!("y ({}m)", a.symbol);
        self.rotated_text(14.0 + 0.8 * LABEL_FONT, TOP + h / 2.0, LABEL_FONT, &y_label);
        self.out.push_str("</g>\n");
    }

    /// One rectangle filled by a gradient over the colour map's stops (low at the bottom), its
    /// ticks in the values' prefix, and the quantity with its unit.
    fn colour_bar(&mut self) {
        self.out.push_str(
            "<g class=\"colourbar\">\n<defs><linearGradient id=\"viridis\" x1=\"0\" y1=\"1\" \
             x2=\"0\" y2=\"0\">\n",
        );
        for st in &VIRIDIS {
            self.out.push_str(&format!(
                "<stop offset=\"{:.6}\" stop-color=\"{}\"/>\n",
                f64::from(st.at) / 255.0,
                hex(st.rgb)
            ));
        }
        let (bx, bh) = (self.l.bar_x, self.l.bar_h);
        self.out.push_str(&format!(
            "</linearGradient></defs>\n<rect class=\"bar\" x=\"{bx:.2}\" y=\"{TOP}\" \
             width=\"{BAR_WIDTH}\" height=\"{bh:.2}\" fill=\"url(#viridis)\" stroke=\"black\"/>\n"
        ));
        let text_x = bx + BAR_WIDTH + TICK + 3.0;
        match self.c.range {
            Some(r) => {
                for k in 0..self.l.bar_ticks.values.len() {
                    let v = self.l.bar_ticks.values[k];
                    let y = TOP + bh * (1.0 - r.fraction(v * self.c.prefix.factor));
                    self.line((bx + BAR_WIDTH, y), (bx + BAR_WIDTH + TICK, y));
                    let label = self.l.bar_ticks.label(v);
                    self.text(text_x, y + 0.35 * FONT, FONT, "start", &label);
                }
            }
            None => self.text(
                text_x,
                TOP + bh / 2.0 + 0.35 * FONT,
                FONT,
                "start",
                NO_VALUES,
            ),
        }
        let unit = self.c.unit(self.map);
        let label = match (unit.is_empty(), self.c.log()) {
            (true, false) => self.map.quantity.to_string(),
            (true, true) => format!("{} (log scale)", self.map.quantity),
            (false, false) => format!("{} ({unit})", self.map.quantity),
            (false, true) => format!("{} ({unit}, log scale)", self.map.quantity),
        };
        self.rotated_text(self.l.bar_label_x, TOP + bh / 2.0, LABEL_FONT, &label);
        self.out.push_str("</g>\n");
    }

    /// A crossed grey swatch and how many curves failed, a dotted swatch and how many are
    /// poor, and what became of a log scale that could not be drawn.
    fn legend(&mut self) {
        let (x, y) = (self.l.bar_x, self.l.legend_y);
        let (fill, cross) = (hex(FAILED_FILL), hex(FAILED_CROSS));
        self.out.push_str(&format!(
            "<g class=\"legend\">\n<rect x=\"{x:.2}\" y=\"{y:.2}\" width=\"{SWATCH}\" \
             height=\"{SWATCH}\" fill=\"{fill}\" stroke=\"{cross}\"/>\n<path d=\"M{x:.2} \
             {y:.2}l{SWATCH} {SWATCH}m0 -{SWATCH}l-{SWATCH} {SWATCH}\" stroke=\"{cross}\" \
             fill=\"none\"/>\n"
        ));
        let legend = self.c.legend(self.map);
        self.text(x + SWATCH + 6.0, y + SWATCH - 2.5, FONT, "start", &legend);
        let y = y + LEGEND_LINE;
        self.out.push_str(&format!(
            "<rect class=\"poor-swatch\" x=\"{x:.2}\" y=\"{y:.2}\" width=\"{SWATCH}\" \
             height=\"{SWATCH}\" fill=\"{}\" stroke=\"black\"/>\n",
            hex(self.c.of_middle())
        ));
        let dot_at = dot(
            "mark poor-legend",
            x + SWATCH / 2.0,
            y + SWATCH / 2.0,
            0.2 * SWATCH,
        );
        self.out.push_str(&dot_at);
        let poor = self.c.poor_legend(self.map);
        self.text(x + SWATCH + 6.0, y + SWATCH - 2.5, FONT, "start", &poor);
        if let Some(note) = self.c.scale_note() {
            self.text(x, y + LEGEND_LINE + SWATCH - 2.5, FONT, "start", note);
        }
        self.out.push_str("</g>\n");
    }
}

/// A white dot ringed in black, of radius `r` [px] at (`x`, `y`), with `class`.
fn dot(class: &str, x: f64, y: f64, r: f64) -> String {
    let w = (0.3 * r).clamp(0.5, 1.5);
    format!(
        "<circle class=\"{class}\" cx=\"{x:.3}\" cy=\"{y:.3}\" r=\"{r:.3}\" fill=\"{}\" \
         stroke=\"black\" stroke-width=\"{w:.2}\"/>\n",
        hex(POOR_DOT)
    )
}
