//! Contact-point estimators of one force curve, read off its approach alone (no model of the
//! whole curve): where the probe meets the sample, in data coordinates, with the force
//! baseline there. Three, as AFM tools offer them (nanite's `poc` methods, JPK DP's contact
//! point options), chosen by [`ContactPointMethod`]:
//!
//! - `deviation`: the curve's [`features`] contact: the jump-in minimum where one shows, else
//!   the onset of repulsion (the last approach point below the median baseline + 5 σ). Exact
//!   on flat baselines; a tilted baseline crosses the threshold early.
//! - `gradient`: going back from the deepest point, where the smoothed force gradient dF/dh
//!   falls to the baseline's own gradient (within its noise; after nanite's
//!   `gradient_zero_crossing`). A tilt is a constant gradient and drops out.
//! - `piecewise`: a least-squares fit of a straight baseline plus a Hertz term,
//!   F = b₀ + b₁ h + a (h − c)^{3/2} for h > c (eq. 4), over the contact point c. Uses every
//!   point, so it is the most precise and the robust one for tilted baselines; it models no
//!   jump-in (the attraction of adhesive curves).
//!
//! Each takes O(n) memory and O(n) (deviation, gradient) or O(n · 100) (piecewise) time on an
//! n-point approach. MODEL.md §7. The fit uses the chosen one for the start of a curve's
//! contact offset and to place its fitting range (`fit::experiment::force_curve`).

use serde::Serialize;

use crate::afm::curve::{ForceCurve, MIN_POINTS};
use crate::afm::features::features;
use crate::afm::robust::{median, robust_scale};
use crate::error::{Error, Result};

/// How a curve's contact point is estimated from its data.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactPointMethod {
    /// Deviation from the baseline (or the jump-in minimum): the curve's [`features`].
    #[default]
    Deviation,
    /// Zero crossing of the force gradient relative to the baseline's gradient.
    Gradient,
    /// Piecewise least-squares fit of a straight baseline plus a Hertz term.
    Piecewise,
}

impl ContactPointMethod {
    /// Every method, in the order the help lists them.
    pub const ALL: [ContactPointMethod; 3] = [
        ContactPointMethod::Deviation,
        ContactPointMethod::Gradient,
        ContactPointMethod::Piecewise,
    ];

    /// The name on the command line, in experiment files and reports: `deviation`,
    /// `gradient`, `piecewise`.
    pub fn name(self) -> &'static str {
        match self {
            ContactPointMethod::Deviation => "deviation",
            ContactPointMethod::Gradient => "gradient",
            ContactPointMethod::Piecewise => "piecewise",
        }
    }
}

impl std::str::FromStr for ContactPointMethod {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let want = s.trim().to_ascii_lowercase();
        Self::ALL
            .into_iter()
            .find(|m| m.name() == want)
            .ok_or_else(|| {
                Error::setting(
                    "",
                    format!("contact-point method \"{s}\": use deviation, gradient or piecewise"),
                )
            })
    }
}

/// Which contact point and baseline a curve's fitting range (maximum indentation, force
/// window) is measured from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RangeFrom {
    /// The estimate (or the user's start value), once, before the fit.
    #[default]
    Estimate,
    /// The fitted contact point and baseline: the range is chosen again after each fit and
    /// the fit rerun until the range no longer changes.
    Fitted,
}

impl RangeFrom {
    /// The name on the command line, in experiment files and reports: `estimate`, `fitted`.
    pub fn name(self) -> &'static str {
        match self {
            RangeFrom::Estimate => "estimate",
            RangeFrom::Fitted => "fitted",
        }
    }
}

impl std::str::FromStr for RangeFrom {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "estimate" | "estimated" => Ok(RangeFrom::Estimate),
            "fitted" | "fit" => Ok(RangeFrom::Fitted),
            _ => Err(Error::setting(
                "",
                format!("range reference \"{s}\": use estimate or fitted"),
            )),
        }
    }
}

/// A contact-point estimate of one curve, in data coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactEstimate {
    /// Contact point [m] in data coordinates (the model overlap is h_data − contact_m).
    pub contact_m: f64,
    /// Force baseline [N]: its value at h_data = 0 where the method estimates a slope (the
    /// baseline is then `baseline_n + slope_n_m · h_data`), else its constant level.
    pub baseline_n: f64,
    /// Baseline slope [N/m] where the method estimates one (`gradient`, `piecewise`).
    pub slope_n_m: Option<f64>,
}

impl ContactEstimate {
    /// The baseline force [N] at the data position `h` [m].
    pub fn baseline_at(&self, h: f64) -> f64 {
        self.baseline_n + self.slope_n_m.unwrap_or(0.0) * h
    }
}

/// The contact point of `curve` by `method`, with force noise `sigma` [N] (a floor of the
/// deviation threshold's σ; the other methods measure their own noise). A retract-only curve
/// is read as its retract run backwards, as [`features`] reads it.
pub fn estimate(curve: &ForceCurve, sigma: f64, method: ContactPointMethod) -> ContactEstimate {
    let deviation = || {
        let ft = features(curve, sigma);
        ContactEstimate {
            contact_m: ft.contact,
            baseline_n: ft.baseline,
            slope_n_m: None,
        }
    };
    let (h, f) = loading(curve);
    if h.len() < MIN_POINTS {
        return deviation();
    }
    match method {
        ContactPointMethod::Deviation => deviation(),
        ContactPointMethod::Gradient => gradient(&h, &f),
        ContactPointMethod::Piecewise => piecewise(&h, &f),
    }
}

/// The loading part of `curve` in loading order, up to its deepest point: the approach, or for
/// a retract-only curve the retract reversed.
fn loading(curve: &ForceCurve) -> (Vec<f64>, Vec<f64>) {
    let (mut h, mut f) = match curve.retract_start {
        0 => (
            curve.h.iter().rev().copied().collect::<Vec<f64>>(),
            curve.force.iter().rev().copied().collect::<Vec<f64>>(),
        ),
        _ => {
            let (h, f) = curve.approach();
            (h.to_vec(), f.to_vec())
        }
    };
    let top = h
        .iter()
        .enumerate()
        .fold(0, |b, (i, &x)| if x > h[b] { i } else { b });
    h.truncate(top + 1);
    f.truncate(top + 1);
    (h, f)
}

/// Points of the moving averages of the gradient method for an n-point approach: 1 % of the
/// points, at least 5 (nanite's filter size).
pub fn gradient_window(n: usize) -> usize {
    (n / 100).max(5)
}

/// The centred moving average of `v` over `w` points (fewer at the ends), by prefix sums.
fn moving_average(v: &[f64], w: usize) -> Vec<f64> {
    let n = v.len();
    let half = w / 2;
    let mut sum = Vec::with_capacity(n + 1);
    sum.push(0.0);
    for (i, x) in v.iter().enumerate() {
        sum.push(sum[i] + x);
    }
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(n));
            (sum[b] - sum[a]) / (b - a) as f64
        })
        .collect()
}

/// The gradient method: the force smoothed by a moving average of w = [`gradient_window`]
/// points, its gradient dF/dh as the difference across w points, smoothed again. The
/// baseline's gradient g₀ (a tilt) and its scatter s_g are the median and robust standard
/// deviation over the far fifth of the approach. Going back from the deepest point, the
/// contact is where the gradient first falls to g₀ + max(5 s_g, 1 % of its peak above g₀):
/// nanite's criterion (1 % of the peak), measured from the baseline's gradient instead of 0
/// and above the gradient's noise. The Hertz gradient rises as √(h − c) from the contact, so
/// the threshold is met a few nanometres past it; at a jump-in the gradient changes sign at
/// the minimum. Going back from the deepest point, slow drift of the baseline before the
/// contact (the gradient wandering about g₀) does not enter. The baseline is g₀ h plus the
/// median of F − g₀ h over the far fifth.
fn gradient(h: &[f64], f: &[f64]) -> ContactEstimate {
    let n = h.len();
    let w = gradient_window(n);
    let half = (w / 2).max(1);
    let fs = moving_average(f, w);
    let raw: Vec<f64> = (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half).min(n - 1));
            let dh = h[b] - h[a];
            if dh > 0.0 {
                (fs[b] - fs[a]) / dh
            } else {
                0.0
            }
        })
        .collect();
    let g = moving_average(&raw, w);
    let far = (n / 5).max(MIN_POINTS).min(n);
    let g0 = median(&mut g[..far].to_vec());
    let s_g = robust_scale(&g[..far]);
    let peak = g.iter().fold(f64::NEG_INFINITY, |a, &x| a.max(x)) - g0;
    let threshold = (5.0 * s_g).max(0.01 * peak);
    let at = (0..n).rev().find(|&i| g[i] - g0 <= threshold).unwrap_or(0);
    let offset: Vec<f64> = (0..far).map(|i| f[i] - g0 * h[i]).collect();
    ContactEstimate {
        contact_m: h[at],
        baseline_n: median(&mut offset.clone()),
        slope_n_m: Some(g0),
    }
}

/// Grid points of the piecewise method's coarse search over the contact point.
const PIECEWISE_GRID: usize = 64;

/// Golden-section steps of the piecewise method's refinement (the bracket shrinks by
/// 0.618^steps, below 1e-9 of the grid's spacing).
const PIECEWISE_STEPS: usize = 45;

/// The piecewise method: for each trial contact point c the linear least-squares fit of
/// F = b₀ + b₁ h + a (h − c)₊^{3/2} (a ≥ 0; where the unconstrained a is negative, the line
/// alone), c chosen by the smallest residual sum of squares over a grid of
/// [`PIECEWISE_GRID`] points across the approach, then golden-section search between the
/// best point's neighbours. Positions and forces are centred and scaled first, so that the
/// 3 × 3 normal equations are well conditioned.
fn piecewise(h: &[f64], f: &[f64]) -> ContactEstimate {
    let n = h.len();
    let (h_lo, h_hi) = (h[0].min(h[n - 1]), h[n - 1]);
    let span = (h_hi - h_lo).max(f64::MIN_POSITIVE);
    let f_mean = f.iter().sum::<f64>() / n as f64;
    let f_scale = (f.iter().map(|x| (x - f_mean).powi(2)).sum::<f64>() / n as f64)
        .sqrt()
        .max(f64::MIN_POSITIVE);
    let x: Vec<f64> = h.iter().map(|v| (v - h_lo) / span).collect();
    let y: Vec<f64> = f.iter().map(|v| (v - f_mean) / f_scale).collect();
    let line = Line::fit(&x, &y);
    // The contact must leave a few points in contact.
    let x_max = x[n.saturating_sub(MIN_POINTS)];
    let fit_at = |xc: f64| PiecewiseFit::at(&x, &y, xc, &line);
    let grid: Vec<f64> = (0..PIECEWISE_GRID)
        .map(|j| x_max * j as f64 / (PIECEWISE_GRID - 1) as f64)
        .collect();
    let best = (0..grid.len())
        .min_by(|&a, &b| fit_at(grid[a]).sse.total_cmp(&fit_at(grid[b]).sse))
        .unwrap_or(0);
    let (mut a, mut b) = (
        grid[best.saturating_sub(1)],
        grid[(best + 1).min(grid.len() - 1)],
    );
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let (mut c, mut d) = (b - INV_PHI * (b - a), a + INV_PHI * (b - a));
    let (mut fc, mut fd) = (fit_at(c).sse, fit_at(d).sse);
    for _ in 0..PIECEWISE_STEPS {
        if fc <= fd {
            (b, d, fd) = (d, c, fc);
            c = b - INV_PHI * (b - a);
            fc = fit_at(c).sse;
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + INV_PHI * (b - a);
            fd = fit_at(d).sse;
        }
    }
    let xc = 0.5 * (a + b);
    let best = fit_at(xc);
    let slope = f_scale * best.b1 / span;
    ContactEstimate {
        contact_m: h_lo + xc * span,
        baseline_n: f_mean + f_scale * best.b0 - slope * h_lo,
        slope_n_m: Some(slope),
    }
}

/// Sums of a straight-line fit y = b₀ + b₁ x, reused by every trial contact point.
struct Line {
    n: f64,
    sx: f64,
    sxx: f64,
    sy: f64,
    sxy: f64,
    syy: f64,
}

impl Line {
    fn fit(x: &[f64], y: &[f64]) -> Line {
        let mut l = Line {
            n: x.len() as f64,
            sx: 0.0,
            sxx: 0.0,
            sy: 0.0,
            sxy: 0.0,
            syy: 0.0,
        };
        for (&a, &b) in x.iter().zip(y) {
            l.sx += a;
            l.sxx += a * a;
            l.sy += b;
            l.sxy += a * b;
            l.syy += b * b;
        }
        l
    }

    /// The line's coefficients (b₀, b₁) and residual sum of squares.
    fn solve(&self) -> (f64, f64, f64) {
        let det = self.n * self.sxx - self.sx * self.sx;
        if det.abs() <= 0.0 {
            let b0 = self.sy / self.n;
            return (b0, 0.0, self.syy - b0 * self.sy);
        }
        let b1 = (self.n * self.sxy - self.sx * self.sy) / det;
        let b0 = (self.sy - b1 * self.sx) / self.n;
        (b0, b1, (self.syy - b0 * self.sy - b1 * self.sxy).max(0.0))
    }
}

/// The piecewise model's least-squares fit at one contact point (scaled coordinates).
struct PiecewiseFit {
    b0: f64,
    b1: f64,
    sse: f64,
}

impl PiecewiseFit {
    /// The fit of b₀ + b₁ x + a (x − xc)₊^{3/2} to (x, y), a ≥ 0, by its normal equations.
    fn at(x: &[f64], y: &[f64], xc: f64, line: &Line) -> PiecewiseFit {
        let (mut st, mut sxt, mut stt, mut sty) = (0.0, 0.0, 0.0, 0.0);
        for (&a, &b) in x.iter().zip(y) {
            let d = a - xc;
            if d > 0.0 {
                let t = d * d.sqrt();
                st += t;
                sxt += a * t;
                stt += t * t;
                sty += t * b;
            }
        }
        let (l0, l1, l_sse) = line.solve();
        let m = [
            [line.n, line.sx, st],
            [line.sx, line.sxx, sxt],
            [st, sxt, stt],
        ];
        let rhs = [line.sy, line.sxy, sty];
        match solve3(m, rhs) {
            Some([b0, b1, a]) if a > 0.0 => PiecewiseFit {
                b0,
                b1,
                sse: (line.syy - b0 * rhs[0] - b1 * rhs[1] - a * rhs[2]).max(0.0),
            },
            _ => PiecewiseFit {
                b0: l0,
                b1: l1,
                sse: l_sse,
            },
        }
    }
}

/// The solution of the 3 × 3 system m z = r by Gaussian elimination with partial pivoting;
/// `None` where m is singular.
fn solve3(mut m: [[f64; 3]; 3], mut r: [f64; 3]) -> Option<[f64; 3]> {
    for col in 0..3 {
        let p = (col..3).max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))?;
        if m[p][col].abs() <= 1e-300 {
            return None;
        }
        m.swap(col, p);
        r.swap(col, p);
        for row in col + 1..3 {
            let k = m[row][col] / m[col][col];
            let pivot = m[col];
            for (x, p) in m[row].iter_mut().zip(pivot).skip(col) {
                *x -= k * p;
            }
            r[row] -= k * r[col];
        }
    }
    let mut z = [0.0; 3];
    for i in (0..3).rev() {
        let s: f64 = (i + 1..3).map(|j| m[i][j] * z[j]).sum();
        z[i] = (r[i] - s) / m[i][i];
    }
    Some(z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, Normal};

    /// Force noise σ [N] of the synthetic curves.
    const SIGMA: f64 = 1e-10;
    /// Hertz prefactor K = (4/3) E* √R [N/m^{3/2}]: E* = 10 kPa, R = 5 µm.
    const K: f64 = 4.0 / 3.0 * 1e4 * 2.236_067_977e-3;
    /// True contact point [m] in data coordinates.
    const C: f64 = 0.3e-6;

    /// The indentation [m] at which the Hertz force K δ^{3/2} is `k` σ.
    fn depth_at(k: f64) -> f64 {
        (k * SIGMA / K).powf(2.0 / 3.0)
    }

    /// A Hertz approach from C − 2 µm to C + 0.5 µm (`n` points) and a retract back, with
    /// white noise σ, a baseline `offset` + `slope` h [N, N/m] and, when `jump` > 0, a
    /// jump-in of that depth [N]: a linear attraction over the 20 nm before contact.
    fn curve(n: usize, slope: f64, jump: f64, seed: u64) -> ForceCurve {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let noise = Normal::new(0.0, SIGMA).unwrap();
        let up: Vec<f64> = (0..n)
            .map(|i| C - 2e-6 + 2.5e-6 * i as f64 / (n - 1) as f64)
            .collect();
        let h: Vec<f64> = up.iter().chain(up.iter().rev()).copied().collect();
        let force = h
            .iter()
            .map(|&x| {
                let d = x - C;
                let hertz = if d > 0.0 { K * d * d.sqrt() } else { 0.0 };
                let attraction = match jump > 0.0 && d <= 0.0 && d > -20e-9 {
                    true => -jump * (1.0 + d / 20e-9),
                    false => 0.0,
                };
                let attraction = if d > 0.0 { -jump } else { attraction };
                2e-9 + slope * x + hertz + attraction + noise.sample(&mut rng)
            })
            .collect();
        ForceCurve::new("synthetic", h, force, n).unwrap()
    }

    /// A tilt of 20 σ over the 2.5 µm approach: the baseline leaves the deviation method's
    /// 5 σ band a quarter of the way in.
    const TILT: f64 = 20.0 * SIGMA / 2.5e-6;

    fn error(c: &ForceCurve, m: ContactPointMethod) -> f64 {
        estimate(c, SIGMA, m).contact_m - C
    }

    /// Flat baseline, 2000 points (1.25 nm apart; δ₅ = 65 nm, δ₁ = 22 nm): the deviation
    /// onset lies where the Hertz force reaches 5 σ, give or take the noise, so within
    /// [−0.2 δ₅, 2 δ₅]; the gradient criterion within δ₁ plus the half-width of its
    /// smoothing kernel (two moving averages of 20 points and a difference across 20: 1.5
    /// windows, 37 nm), which spreads the onset over that much; the piecewise fit, which
    /// uses every point, within δ₁ (its scatter is a few nm). Five seeds.
    #[test]
    fn every_method_finds_the_contact_of_a_flat_hertz_curve() {
        let (d5, d1) = (depth_at(5.0), depth_at(1.0));
        let spread = 1.5 * gradient_window(2000) as f64 * 2.5e-6 / 1999.0;
        for seed in 0..5 {
            let c = curve(2000, 0.0, 0.0, seed);
            let e = error(&c, ContactPointMethod::Deviation);
            assert!(
                e > -0.2 * d5 && e < 2.0 * d5,
                "deviation: {e:e} (δ₅ {d5:e})"
            );
            let e = error(&c, ContactPointMethod::Gradient);
            assert!(e.abs() < d1 + spread, "gradient: {e:e} (δ₁ {d1:e})");
            let e = error(&c, ContactPointMethod::Piecewise);
            assert!(e.abs() < d1, "piecewise: {e:e} (δ₁ {d1:e})");
        }
    }

    /// Tilted baseline (20 σ over the approach): the deviation onset is far too early (more
    /// than 4 δ₅: the tilt crosses its 5 σ band about 1.1 µm before the contact), while
    /// the gradient and piecewise methods keep their flat-baseline tolerances, and both
    /// recover the tilt: piecewise within 5 % (its standard error from 2000 points is
    /// below 1 %), gradient within 30 % (a median of smoothed differences).
    #[test]
    fn gradient_and_piecewise_see_through_a_tilted_baseline() {
        let (d5, d1) = (depth_at(5.0), depth_at(1.0));
        let spread = 1.5 * gradient_window(2000) as f64 * 2.5e-6 / 1999.0;
        for seed in 10..15 {
            let c = curve(2000, TILT, 0.0, seed);
            let e = error(&c, ContactPointMethod::Deviation);
            assert!(e < -4.0 * d5, "deviation should fail on the tilt: {e:e}");
            let g = estimate(&c, SIGMA, ContactPointMethod::Gradient);
            assert!((g.contact_m - C).abs() < d1 + spread, "gradient: {g:?}");
            let s = g.slope_n_m.unwrap();
            assert!((s / TILT - 1.0).abs() < 0.3, "gradient slope {s:e}");
            let p = estimate(&c, SIGMA, ContactPointMethod::Piecewise);
            assert!((p.contact_m - C).abs() < d1, "piecewise: {p:?}");
            let s = p.slope_n_m.unwrap();
            assert!((s / TILT - 1.0).abs() < 0.05, "piecewise slope {s:e}");
            // The baseline line passes through the true baseline at the contact within 2 σ.
            let want = 2e-9 + TILT * C;
            assert!((p.baseline_at(C) - want).abs() < 2.0 * SIGMA, "{p:?}");
        }
    }

    /// A jump-in of 30 σ: the deviation method takes its minimum, which noise moves along
    /// the flat Hertz side (F − F_min < 3 σ) but not up the steep attractive side: within
    /// [−2 spacings, δ₃]. The gradient changes sign at the minimum of the smoothed force,
    /// which the smoothing moves along the same flat side by up to its kernel's half-width
    /// (1.5 windows, 37 nm): within δ₃ + 37 nm.
    #[test]
    fn deviation_and_gradient_take_the_jump_in_minimum() {
        let d3 = depth_at(3.0);
        let spacing = 2.5e-6 / 1999.0;
        let spread = 1.5 * gradient_window(2000) as f64 * spacing;
        for seed in 20..25 {
            let c = curve(2000, 0.0, 30.0 * SIGMA, seed);
            let e = error(&c, ContactPointMethod::Deviation);
            assert!(e > -2.0 * spacing && e < d3, "deviation: {e:e}");
            let e = error(&c, ContactPointMethod::Gradient);
            assert!(e.abs() < d3 + spread, "gradient: {e:e}");
        }
    }

    /// 10⁵ points per segment: every method runs (in O(n) and O(n · 110) time) and the
    /// piecewise fit is within δ₁ of the contact on the tilted curve.
    #[test]
    fn the_methods_run_on_long_curves() {
        let c = curve(100_000, TILT, 0.0, 30);
        for m in ContactPointMethod::ALL {
            let e = estimate(&c, SIGMA, m);
            assert!(e.contact_m.is_finite() && e.baseline_n.is_finite(), "{m:?}");
        }
        let e = error(&c, ContactPointMethod::Piecewise);
        assert!(e.abs() < depth_at(1.0), "piecewise: {e:e}");
    }

    #[test]
    fn names_parse_and_unknown_ones_list_the_choices() {
        for m in ContactPointMethod::ALL {
            assert_eq!(m.name().parse::<ContactPointMethod>().unwrap(), m);
        }
        assert_eq!(
            " Piecewise ".parse::<ContactPointMethod>().unwrap(),
            ContactPointMethod::Piecewise
        );
        let e = "tangent".parse::<ContactPointMethod>().unwrap_err();
        assert!(
            e.to_string().contains("deviation, gradient or piecewise"),
            "{e}"
        );
        assert_eq!("fitted".parse::<RangeFrom>().unwrap(), RangeFrom::Fitted);
        assert!("later".parse::<RangeFrom>().is_err());
    }

    /// The 3 × 3 solver against a system with a known solution.
    #[test]
    fn solve3_solves() {
        let m = [[2.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 1.0, 4.0]];
        let z = [1.0, -2.0, 0.5];
        let r = [
            2.0 * z[0] + z[1],
            z[0] + 3.0 * z[1] + z[2],
            z[1] + 4.0 * z[2],
        ];
        let got = solve3(m, r).unwrap();
        for (a, b) in got.iter().zip(z) {
            assert!((a - b).abs() < 1e-12);
        }
        assert!(solve3([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 0.0, 1.0]], r).is_none());
    }
}
