//! SVG figure of a lateral fit (docs/model.md §10): one panel per lateral record (friction loop) in
//! a grid of two columns and, below them, the friction–load panel.
//! - A loop panel draws the measured lateral force against the base position (light, decimated
//!   in its pixels like [`crate::fit_curves`]) and the fitted model over it, the fitted
//!   plateaus offset ± F_c as dashed lines, and the fitted stick slope −k_eff as a short band
//!   after each reversal of the ramp, over the stick range 2F_c/k_eff.
//! - The friction–load panel draws each record's measured friction ([`loop_height`](adhfit_afm::afm::loop_height)) and
//!   fitted F_c against the normal load, loading and unloading told apart, with the fitted
//!   line F_c(F_N) the caller samples.
//!
//! The module only draws: it takes the data and the fitted values as plain numbers and does
//! not depend on the fit.

use std::path::Path;

use plotters::prelude::*;

use crate::chart::{chart, legend, legend_at, line, mesh, s, Area, Chart, Draw, Frame, Points};
use crate::clip::Rect;
use crate::palette::{BLUE, BLUE_DATA, RED, RED_DATA};
use crate::{err, range};
use adhfit_afm::io::Staged;
use adhfit_core::error::{Error, Result};
use adhfit_core::si::{prefix_for, quantity, sig, VALUE_PREFIXES};

/// Figure width [px]: two loop panels side by side.
const WIDTH: u32 = 1200;
/// Height of one row of loop panels [px].
const ROW: u32 = 420;
/// Height of the friction–load panel [px].
const FRICTION_ROW: u32 = 480;
/// Loop panels per row.
const COLUMNS: usize = 2;
/// Share of a loop panel's height kept above the data for the legend.
const HEADROOM: f64 = 0.36;
/// At most this many reversals get a stick-slope band (steady loops repeat the same band).
const MAX_STICK_MARKS: usize = 12;
/// A reversal of x counts once x has come back by this share of its whole span: noise in the
/// positions smaller than that does not make reversals.
const REVERSAL_SHARE: f64 = 0.02;

/// Measured friction on the loading branch: lighter than the model's blue, so the fitted
/// value's black cross on it shows.
const BLUE_MARKER: RGBColor = RGBColor(110, 150, 225);
/// The plateaus offset ± F_c.
const PLATEAU: RGBColor = RGBColor(120, 60, 150);
/// The stick slope.
const STICK: RGBColor = RGBColor(20, 160, 70);
/// The fitted line F_c(F_N).
const LINE: RGBColor = RGBColor(60, 60, 60);

/// One lateral record (one held normal load) of a fit, ready to draw. SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct LateralLoop<'a> {
    /// Title of the panel, e.g. "example.csv · contact 1 · record 2".
    pub title: String,
    /// Normal load set point F_N* [N].
    pub load: f64,
    /// Base positions x [m], sampling order (triangle ramps, several cycles).
    pub x: &'a [f64],
    /// Measured lateral force [N] (on the tip, docs/model.md §2 sign), same length as x.
    pub measured: &'a [f64],
    /// Fitted model lateral force [N] including the record's fitted force offset, same length.
    pub fitted: &'a [f64],
    /// Fitted friction limit F_c [N] of the record (≥ 0).
    pub f_c: f64,
    /// Fitted stick slope k_eff [N/m] (> 0); the stick law is dF/dx = −k_eff.
    pub k_eff: f64,
    /// Fitted force offset [N] of the record (the plateaus are offset ± F_c).
    pub offset: f64,
    /// Branch of the normal state: "loading" or "unloading" (shown in the title/legend).
    pub branch: &'static str,
}

/// One point of the friction–load panel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionPoint {
    /// Normal load set point F_N* [N].
    pub load: f64,
    /// Measured friction [N]: half the data's plateau-to-plateau height ([`loop_height`](adhfit_afm::afm::loop_height));
    /// a non-finite value is not drawn.
    pub measured: f64,
    /// Fitted friction limit F_c [N] of the record.
    pub fitted: f64,
    /// Branch of the normal state: "loading" or "unloading" (unloading is drawn as open
    /// markers in another colour).
    pub branch: &'static str,
}

/// The friction–load panel: points and the fitted line F_c(F_N) sampled by the caller.
#[derive(Clone, Debug, PartialEq)]
pub struct FrictionLoad<'a> {
    /// One point per record.
    pub points: &'a [FrictionPoint],
    /// The fitted line as (normal load [N], F_c [N]) pairs, in drawing order.
    pub line: &'a [(f64, f64)],
    /// The line's legend entry, e.g. "µ (F_N + F_L), µ = 0.30, F_L = 5 nN".
    pub label: String,
}

/// Draws every loop (one panel per record, a grid of panels: 2 columns) and, below them, the
/// friction–load panel (left out when it has neither points nor line), into `path` (SVG),
/// written to a temporary file and renamed, so a failure leaves nothing.
///
/// # Errors
/// [`Error::Parse`] if `path` does not end in `.svg` ([`crate::check_svg_path`]) or
/// drawing fails; [`Error::Setting`] if there are no loops; [`Error::Experiment`] naming the
/// loop's title if its x, measured and fitted differ in length or its load, F_c (≥ 0), k_eff
/// (> 0) or offset is not finite and in range; [`Error::Io`] if the file cannot be renamed
/// into place.
pub fn lateral_figure(
    loops: &[LateralLoop<'_>],
    friction: &FrictionLoad<'_>,
    path: &Path,
) -> Result<()> {
    crate::check_svg_path(path)?;
    if loops.is_empty() {
        return Err(Error::setting(
            "",
            "--plot: the fit has no lateral records to draw",
        ));
    }
    for l in loops {
        l.check()?;
    }
    let rows = loops.len().div_ceil(COLUMNS);
    let with_friction = !(friction.points.is_empty() && friction.line.is_empty());
    let height = ROW * rows as u32 + if with_friction { FRICTION_ROW } else { 0 };
    let staged = Staged::new(path);
    let tmp = staged.tmp.clone();
    let e = err(path);
    {
        let root = SVGBackend::new(&tmp, (WIDTH, height)).into_drawing_area();
        root.fill(&WHITE).map_err(&e)?;
        let (grid, bottom) = root.split_vertically(ROW * rows as u32);
        let cells = grid.split_evenly((rows, COLUMNS));
        for (cell, l) in cells.iter().zip(loops) {
            loop_panel(cell, l).map_err(err(path))?;
        }
        if with_friction {
            friction_panel(&bottom, friction).map_err(err(path))?;
        }
        root.present().map_err(&e)?;
    }
    staged.commit()
}

/// A reversal of the base's direction: where it was and where it goes from there.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Reversal {
    /// Index of the sample at the turning point (the local extremum of x).
    index: usize,
    /// The direction after it: +1 (x increasing) or −1.
    towards: f64,
}

/// The reversals of `x` (in order): the extremes between legs, a leg counted once x has come
/// back from its running extreme by [`REVERSAL_SHARE`] of the span of `x`. The first sample is
/// no reversal; non-finite positions are skipped.
fn reversals(x: &[f64]) -> Vec<Reversal> {
    let finite = || (0..x.len()).filter(|&j| x[j].is_finite());
    let Some(first) = finite().next() else {
        return Vec::new();
    };
    let (lo, hi) = finite().fold((x[first], x[first]), |(a, b), j| (a.min(x[j]), b.max(x[j])));
    let tol = REVERSAL_SHARE * (hi - lo);
    if !(tol > 0.0 && tol.is_finite()) {
        return Vec::new();
    }
    let mut out = Vec::new();
    // The direction of the current leg (+1 or −1; none before the first is known) and the
    // sample farthest along it.
    let (mut leg, mut ext): (Option<f64>, usize) = (None, first);
    for j in finite() {
        let moved = x[j] - x[ext];
        match leg {
            None if moved.abs() > tol => (leg, ext) = (Some(moved.signum()), j),
            None => {}
            Some(dir) if moved * dir > 0.0 => ext = j,
            Some(dir) if -moved * dir > tol => {
                out.push(Reversal {
                    index: ext,
                    towards: -dir,
                });
                (leg, ext) = (Some(-dir), j);
            }
            Some(_) => {}
        }
    }
    out
}

impl LateralLoop<'_> {
    /// Refuses a loop that cannot be drawn, naming it by its title.
    fn check(&self) -> Result<()> {
        let bad = |why: String| Err(Error::experiment(self.title.clone(), why));
        if self.x.len() != self.measured.len() || self.x.len() != self.fitted.len() {
            return bad(format!(
                "cannot draw: {} base positions, {} measured and {} fitted forces",
                self.x.len(),
                self.measured.len(),
                self.fitted.len()
            ));
        }
        if !(self.load.is_finite() && self.offset.is_finite()) {
            return bad(format!(
                "cannot draw: load {} N and offset {} N must be finite",
                self.load, self.offset
            ));
        }
        if !(self.f_c.is_finite() && self.f_c >= 0.0) {
            return bad(format!("cannot draw: F_c must be ≥ 0 N (got {})", self.f_c));
        }
        if !(self.k_eff.is_finite() && self.k_eff > 0.0) {
            return bad(format!(
                "cannot draw: k_eff must be > 0 N/m (got {})",
                self.k_eff
            ));
        }
        Ok(())
    }

    /// The colours of the model and of the data, by branch.
    fn colours(&self) -> (RGBColor, RGBColor) {
        match self.branch {
            "unloading" => (RED, RED_DATA),
            _ => (BLUE, BLUE_DATA),
        }
    }

    /// The stick-slope segments: from the fitted force at each reversal (the first
    /// [`MAX_STICK_MARKS`]) along F = F_rev − k_eff (x − x_rev) over 2F_c/k_eff in the new
    /// direction, as (x [m], F [N]) ends; none when F_c = 0.
    fn stick_segments(&self) -> Vec<[(f64, f64); 2]> {
        let reach = 2.0 * self.f_c / self.k_eff;
        if !(reach > 0.0 && reach.is_finite()) {
            return Vec::new();
        }
        (reversals(self.x).into_iter())
            .filter(|r| self.fitted[r.index].is_finite())
            .take(MAX_STICK_MARKS)
            .map(|r| {
                let (x0, f0) = (self.x[r.index], self.fitted[r.index]);
                let dx = r.towards * reach;
                [(x0, f0), (x0 + dx, f0 - self.k_eff * dx)]
            })
            .collect()
    }
}

/// One loop: data, model, plateaus and stick slope.
fn loop_panel(area: &Area<'_>, l: &LateralLoop<'_>) -> Draw {
    let plateaus = [l.offset - l.f_c, l.offset + l.f_c];
    let x = range(l.x.iter().copied());
    let (lo, hi) = range(l.measured.iter().chain(l.fitted).chain(&plateaus).copied());
    // Room above the loop for the legend.
    let y = (lo, lo + (hi - lo) / (1.0 - HEADROOM));
    let f = Frame::new(x, y);
    let load = format!(
        " · F_N = {} ({})",
        quantity(l.load, "N", &VALUE_PREFIXES, 3),
        l.branch
    );
    let area = captioned(area, &l.title, &load)?;
    let mut ch = chart(&area, None, &f, true)?;
    mesh(
        &mut ch,
        Some(&format!("base position x [{}m]", f.px.symbol)),
        &format!("lateral force [{}N]", f.py.symbol),
    )?;
    let (model, data) = l.colours();
    let pts: Vec<(f64, f64)> = (l.x.iter().zip(l.measured))
        .map(|(&x, &m)| f.at(x, m))
        .collect();
    // The stick bands under the data: the measured stick parts show on them.
    let stick_label = format!("stick slope k_eff = {} N/m", sig(l.k_eff, 3));
    for (j, seg) in l.stick_segments().iter().enumerate() {
        let seg = seg.map(|(x, y)| f.at(x, y));
        let label = (j == 0).then_some(stick_label.as_str());
        line(&mut ch, &seg, STICK.mix(0.55).stroke_width(7), label)?;
    }
    let inside = l.x.iter().filter(|&&x| f.x.0 <= x && x <= f.x.1).count();
    let how = Points::for_count(&ch, inside);
    how.draw(&mut ch, &pts, data, Some(&format!("data ({})", l.branch)))?;
    let fit: Vec<(f64, f64)> = (l.x.iter().zip(l.fitted))
        .map(|(&x, &m)| f.at(x, m))
        .collect();
    line(&mut ch, &fit, model.stroke_width(2), Some("model (fit)"))?;
    let f_c = match l.f_c > 0.0 {
        true => quantity(l.f_c, "N", &VALUE_PREFIXES, 3),
        false => "0 N".to_string(),
    };
    let plateau_label = format!("±F_c = {f_c}");
    for (j, &p) in plateaus.iter().enumerate() {
        let label = (j == 0).then_some(plateau_label.as_str());
        dashed(&mut ch, [f.at(f.x.0, p), f.at(f.x.1, p)], label)?;
    }
    legend(&mut ch)
}

/// The part of `area` under the caption `title` + `tail`, in a font small enough (16 px down
/// to 10 px) for the panel's width, the end of `title` cut (…) if even that is too wide: the
/// load and branch in `tail` always show.
fn captioned<'b>(area: &Area<'b>, title: &str, tail: &str) -> Draw<Area<'b>> {
    // Width of a character of sans-serif text [em], on average, and the panel's margins [px].
    const EM: f64 = 0.5;
    const MARGIN: f64 = 24.0;
    let room = f64::from(area.dim_in_pixel().0) - MARGIN;
    let (n_title, n_tail) = (title.chars().count(), tail.chars().count());
    let size = (room / (EM * (n_title + n_tail) as f64)).clamp(10.0, 16.0);
    let fits = (room / (EM * size)) as usize;
    let text = match n_title + n_tail > fits {
        true => {
            let keep = fits.saturating_sub(n_tail + 1);
            format!("{}…{tail}", title.chars().take(keep).collect::<String>())
        }
        false => format!("{title}{tail}"),
    };
    area.titled(&text, ("sans-serif", size)).map_err(s)
}

/// A dashed line from `a` to `b` (chart units) in the plateaus' colour, cut to the chart.
fn dashed(ch: &mut Chart<'_, '_>, [a, b]: [(f64, f64); 2], label: Option<&str>) -> Draw {
    let r = rect_of(ch);
    if !(r.y.0 <= a.1 && a.1 <= r.y.1) {
        return Ok(());
    }
    let style = PLATEAU.stroke_width(2);
    let ends = [(a.0.max(r.x.0), a.1), (b.0.min(r.x.1), b.1)];
    let anno = ch
        .draw_series(DashedLineSeries::new(ends, 8, 5, style))
        .map_err(s)?;
    if let Some(l) = label {
        anno.label(l)
            .legend(move |(a, b)| PathElement::new(vec![(a, b), (a + 20, b)], style));
    }
    Ok(())
}

/// Friction against normal load: measured and fitted per record, and the fitted line.
fn friction_panel(area: &Area<'_>, fr: &FrictionLoad<'_>) -> Draw {
    let loads = (fr.points.iter().map(|p| p.load)).chain(fr.line.iter().map(|p| p.0));
    let forces = (fr.points.iter())
        .flat_map(|p| [p.measured, p.fitted])
        .chain(fr.line.iter().map(|p| p.1))
        .chain([0.0]);
    let (x, y) = (range(loads), range(forces));
    let big = |r: (f64, f64)| r.0.abs().max(r.1.abs());
    // Loads are forces: the value prefixes (pN, nN, µN), not the lengths' of Frame::new.
    let f = Frame {
        x,
        y,
        px: prefix_for(big(x), &VALUE_PREFIXES),
        py: prefix_for(big(y), &VALUE_PREFIXES),
    };
    let mut ch = chart(area, Some("friction against normal load"), &f, true)?;
    mesh(
        &mut ch,
        Some(&format!("normal load F_N [{}N]", f.px.symbol)),
        &format!("friction force F_c [{}N]", f.py.symbol),
    )?;
    let line_pts: Vec<(f64, f64)> = fr.line.iter().map(|&(l, c)| f.at(l, c)).collect();
    line(&mut ch, &line_pts, LINE.stroke_width(2), Some(&fr.label))?;
    let rect = rect_of(&ch);
    let at = |load: f64, v: f64| Some(f.at(load, v)).filter(|&p| rect.contains(p));
    // Measured, a series per branch in order of appearance, each labelled once.
    let mut branches: Vec<&'static str> = Vec::new();
    for p in fr.points {
        if !branches.contains(&p.branch) {
            branches.push(p.branch);
        }
    }
    for b in branches {
        let pts: Vec<(f64, f64)> = (fr.points.iter())
            .filter(|p| p.branch == b)
            .filter_map(|p| at(p.load, p.measured))
            .collect();
        let style = match b {
            "unloading" => RED.stroke_width(2),
            _ => BLUE_MARKER.filled(),
        };
        ch.draw_series(pts.iter().map(|&p| Circle::new(p, 7, style)))
            .map_err(s)?
            .label(format!("measured (half loop height), {b}"))
            .legend(move |(a, b)| Circle::new((a + 10, b), 6, style));
    }
    let fitted: Vec<(f64, f64)> = (fr.points.iter())
        .filter_map(|p| at(p.load, p.fitted))
        .collect();
    if !fitted.is_empty() {
        let style = BLACK.stroke_width(2);
        // Smaller than the measured markers: a fitted value on its measured one shows both.
        ch.draw_series(fitted.iter().map(|&p| Cross::new(p, 4, style)))
            .map_err(s)?
            .label("fitted F_c per record")
            .legend(move |(a, b)| Cross::new((a + 10, b), 5, style));
    }
    legend_at(&mut ch, SeriesLabelPosition::LowerRight)
}

/// The chart's rectangle in chart units.
fn rect_of(ch: &Chart<'_, '_>) -> Rect {
    let (x, y) = (ch.x_range(), ch.y_range());
    Rect {
        x: (x.start, x.end),
        y: (y.start, y.end),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    /// A deterministic jitter in [−1, 1] (a linear congruential sequence).
    fn jitter(n: usize, seed: u64) -> Vec<f64> {
        let mut state = seed;
        (0..n)
            .map(|_| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
            })
            .collect()
    }

    /// A triangle wave of period `p` samples between −1 and 1, shifted by `phase` samples:
    /// its minima where (j + phase) ≡ 0 and its maxima where (j + phase) ≡ p/2 (mod p).
    fn wave(n: usize, p: usize, phase: usize) -> Vec<f64> {
        (0..n)
            .map(|j| {
                let t = ((j + phase) % p) as f64 / p as f64;
                1.0 - 4.0 * (t - 0.5).abs()
            })
            .collect()
    }

    #[test]
    fn reversals_of_a_triangle_wave_are_its_extremes() {
        let (n, p, phase) = (200, 40, 7);
        // From the construction: turning points where j + 7 is a multiple of 20, the first
        // (j = 13) a maximum, then alternating.
        let expect: Vec<usize> = (0..n).filter(|j| (j + phase) % (p / 2) == 0).collect();
        assert_eq!(expect.len(), 10);
        let got = reversals(&wave(n, p, phase));
        assert_eq!(got.iter().map(|r| r.index).collect::<Vec<_>>(), expect);
        for (k, r) in got.iter().enumerate() {
            let towards = if k % 2 == 0 { -1.0 } else { 1.0 };
            assert_abs_diff_eq!(r.towards, towards);
        }
        // Jitter below the hysteresis (2 % of the span, 0.04) adds no reversal and moves
        // none by more than the samples it can tie with (slope 0.1 per sample, jitter 0.01).
        let noisy: Vec<f64> = (wave(n, p, phase).iter().zip(jitter(n, 3)))
            .map(|(x, e)| x + 0.01 * e)
            .collect();
        let got = reversals(&noisy);
        assert_eq!(got.len(), expect.len());
        for (r, &e) in got.iter().zip(&expect) {
            assert!(r.index.abs_diff(e) <= 1, "{} vs {e}", r.index);
        }
        // A ramp, a constant and nothing have no reversal.
        let ramp: Vec<f64> = (0..50).map(f64::from).collect();
        assert!(reversals(&ramp).is_empty());
        assert!(reversals(&[2.0; 10]).is_empty());
        assert!(reversals(&[]).is_empty());
    }

    #[test]
    fn stick_segments_follow_minus_k_eff_away_from_each_reversal() {
        // One reversal at x = +A (the fitted force there −F_c): x then decreases and the
        // force rises by 2F_c over 2F_c/k_eff.
        let x = [0.0, 0.5, 1.0, 0.5, 0.0, -0.5, -1.0, -0.5];
        let fitted = [0.0, -1.0, -1.0, 0.0, 1.0, 1.0, 1.0, 0.0];
        let l = LateralLoop {
            title: "t".into(),
            load: 1.0,
            x: &x,
            measured: &fitted,
            fitted: &fitted,
            f_c: 1.0,
            k_eff: 2.0,
            offset: 0.0,
            branch: "loading",
        };
        let segs = l.stick_segments();
        assert_eq!(segs.len(), 2);
        let [(x0, f0), (x1, f1)] = segs[0];
        assert_abs_diff_eq!(x0, 1.0);
        assert_abs_diff_eq!(f0, -1.0);
        assert_abs_diff_eq!(x1, 0.0);
        assert_abs_diff_eq!(f1, 1.0);
        // At −A the slope goes on the other way: x increases, the force falls.
        let [(x0, f0), (x1, f1)] = segs[1];
        assert_abs_diff_eq!(x0, -1.0);
        assert_abs_diff_eq!(f0, 1.0);
        assert_abs_diff_eq!(x1, 0.0);
        assert_abs_diff_eq!(f1, -1.0);
        // No friction, no stick range.
        assert!(LateralLoop { f_c: 0.0, ..l }.stick_segments().is_empty());
    }
}
