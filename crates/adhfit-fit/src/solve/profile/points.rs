//! The profiled cost S(c) of a Hertz fit over the contact offset c (variable projection,
//! `solve::profile`): the fitted points sorted by overlap, the weighted linear least squares
//! in E*, f₀ and s at each c from sums over the points in contact, and the search for the
//! minimum (a scan, then the root of S′).

use crate::experiment::CurveTarget;
use crate::objective::Objective;
use crate::solve::profile::linear::{cholesky_solve, solve_sym};
use adhfit_core::contact::{hertz, Tip};

/// The fitted points that can be in contact within the search's window of offsets (indentations
/// up to the data's span or R if less, [`Points::minimum`]), sorted by overlap so that the
/// points in contact at any c are a tail: overlap in data coordinates, force and squared
/// weight; and the sums over all the fitted points that do not depend on c.
pub(super) struct Points {
    /// Overlaps [m] in data coordinates, increasing.
    pub h: Vec<f64>,
    /// Forces [N].
    f: Vec<f64>,
    /// Squared weights [1/N²].
    w2: Vec<f64>,
    /// The lowest and highest overlap of all the fitted points [m].
    lo_h: f64,
    hi_h: f64,
    /// How many points are fitted.
    n: usize,
    /// The tip's law (the paraboloid of R_eff: Hertz's).
    law: Tip,
    slope: bool,
    /// The mean of h, which centres the slope's column x = h − h̄.
    h_mean: f64,
    /// Σ w², Σ w² x, Σ w² x², Σ w² f, Σ w² x f, Σ w² f² over all points.
    totals: [f64; 6],
}

/// The linear parameters at one contact offset and the weighted sum of squares S.
#[derive(Clone, Copy, Debug)]
pub(super) struct Linear {
    /// The effective modulus E* [Pa].
    pub e_star: f64,
    /// The baseline f₀ [N] (at h = 0).
    pub f0: f64,
    /// The baseline slope s [N/m].
    pub s: f64,
    /// The weighted sum of squares S [-].
    pub cost: f64,
    /// dS/dc.
    slope_of_cost: f64,
}

impl Points {
    /// The fitted points of curve `t`, the one experiment of `obj` (the profile's case), with
    /// its tip law (the paraboloid of the probe radius at `u0`).
    pub(super) fn new(obj: &Objective, t: &CurveTarget, u0: &[f64]) -> Option<Points> {
        let (f, w) = obj.data(0);
        let idx = obj.selected(0);
        let h: Vec<f64> = idx
            .iter()
            .map(|&i| t.curve.h.get(i).copied())
            .collect::<Option<_>>()?;
        let law = t.law(obj.params(u0).r_eff);
        Points::from_arrays(&h, f, w, law, t.baseline_slope)
    }

    /// The points of overlaps `h` [m], forces `f` [N] and weights `w` [1/N] (any order), for
    /// the tip law `law`, with a baseline slope or not.
    fn from_arrays(h: &[f64], f: &[f64], w: &[f64], law: Tip, slope: bool) -> Option<Points> {
        if h.len() != f.len()
            || h.len() != w.len()
            || h.len() < 5
            || h.iter().any(|x| !x.is_finite())
        {
            return None;
        }
        let (lo_h, hi_h) = (h.iter()).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, u), &x| {
            (l.min(x), u.max(x))
        });
        let h_mean = h.iter().sum::<f64>() / h.len() as f64;
        let mut totals = [0.0; 6];
        for ((&h, &f), &w) in h.iter().zip(f).zip(w) {
            let (x, w2) = (h - h_mean, w * w);
            let v = [w2, w2 * x, w2 * x * x, w2 * f, w2 * x * f, w2 * f * f];
            for (t, v) in totals.iter_mut().zip(v) {
                *t += v;
            }
        }
        // The points above the deepest offset of the window, (h, f, w²) sorted by h in place.
        let window = hi_h - (hi_h - lo_h).min(law.validity_depth());
        let mut p: Vec<[f64; 3]> = (h.iter().zip(f).zip(w))
            .filter(|((&h, _), _)| h > window)
            .map(|((&h, &f), &w)| [h, f, w * w])
            .collect();
        p.sort_unstable_by(|a, b| a[0].total_cmp(&b[0]));
        Some(Points {
            law,
            slope,
            h_mean,
            totals,
            lo_h,
            hi_h,
            n: h.len(),
            f: p.iter().map(|q| q[1]).collect(),
            w2: p.iter().map(|q| q[2]).collect(),
            h: p.iter().map(|q| q[0]).collect(),
        })
    }

    /// The weighted linear least squares at contact offset `c`: columns g(h − c), 1 and
    /// x = h − h̄ with the slope. One pass over the points in contact gathers the sums that
    /// involve g (the others are `totals`); S = θᵀAθ − 2θᵀb + Σ w² f² and, by the envelope
    /// theorem, S′ = 2 E* Σ w² r ∂g/∂c. A modulus that does not come out positive (or a column
    /// g too small to solve for) leaves the baseline alone, where S′ = 0.
    fn at(&self, c: f64) -> Option<Linear> {
        let k = if self.slope { 3 } else { 2 };
        let first = self.h.partition_point(|&h| h <= c);
        // Σ w² g², g, g x, g f; Σ w² g′ g, g′, g′ x, g′ f.
        let mut q = [0.0; 8];
        for i in first..self.h.len() {
            let (g, dg) = self.g(self.h[i] - c);
            let (w2, x, f) = (self.w2[i], self.h[i] - self.h_mean, self.f[i]);
            let (wg, wdg) = (w2 * g, w2 * dg);
            q[0] += wg * g;
            q[1] += wg;
            q[2] += wg * x;
            q[3] += wg * f;
            q[4] += wdg * g;
            q[5] += wdg;
            q[6] += wdg * x;
            q[7] += wdg * f;
        }
        let t = &self.totals;
        let a = [[q[0], q[1], q[2]], [0.0, t[0], t[1]], [0.0, 0.0, t[2]]];
        let b = [q[3], t[3], t[4]];
        let sol = match solve_sym(&a, &b, k, 0) {
            Some(x) if x[0] > 0.0 => x,
            _ => {
                let mut x = solve_sym(&a, &b, k, 1)?;
                x[0] = 0.0;
                x
            }
        };
        let (e, f0c, s) = (sol[0], sol[1], if self.slope { sol[2] } else { 0.0 });
        let theta = [e, f0c, s];
        let mut quad = 0.0;
        for r in 0..3 {
            for c2 in 0..3 {
                let v = if r <= c2 { a[r][c2] } else { a[c2][r] };
                quad += theta[r] * v * theta[c2];
            }
        }
        let lin: f64 = (0..3).map(|r| theta[r] * b[r]).sum();
        let cost = (quad - 2.0 * lin + t[5]).max(0.0);
        // dS/dc = 2 E* Σ w² r ∂g/∂c, with ∂g/∂c = −(3/2) κ √(h − c) (`dg`).
        let slope_of_cost = 2.0 * e * (e * q[4] + f0c * q[5] + s * q[6] - q[7]);
        Some(Linear {
            e_star: e,
            f0: f0c - s * self.h_mean,
            s,
            cost,
            slope_of_cost,
        })
    }

    /// The model column g(δ) at indentation δ = h − c, the tip's force at E* = 1 (for the
    /// paraboloid the Hertz force of eq. 4, [`hertz`]), and its derivative ∂g/∂c = −φ′(δ)
    /// (−(3/2) g/δ for the paraboloid; 0 out of contact).
    fn g(&self, d: f64) -> (f64, f64) {
        if d <= 0.0 {
            return (0.0, 0.0);
        }
        match self.law {
            Tip::Paraboloid { radius_m } => {
                let g = hertz(1.0, radius_m, d);
                (g, -1.5 * g / d)
            }
            law => (law.force_per_modulus(d), -law.stiffness_per_modulus(d)),
        }
    }

    /// The relative standard error of E* at the profiled solution `fit`, with the contact
    /// offset free as in the full problem: s² (A⁻¹)₀₀ of the normal matrix of the columns g,
    /// 1, (h − h̄) and E* ∂g/∂c, s² = S/(n − p).
    pub(super) fn relative_error(&self, c: f64, fit: &Linear) -> Option<f64> {
        let k = if self.slope { 4 } else { 3 };
        // The columns 1 and x over every point from the totals; g and ∂g/∂c vanish out of
        // contact, so their sums run over the points in contact.
        let t = &self.totals;
        let mut a = [[0.0; 4]; 4];
        (a[1][1], a[1][3], a[3][3]) = (t[0], t[1], t[2]);
        let first = self.h.partition_point(|&h| h <= c);
        for i in first..self.h.len() {
            let (g, dg) = self.g(self.h[i] - c);
            let w2 = self.w2[i];
            let x = [g, 1.0, fit.e_star * dg, self.h[i] - self.h_mean];
            for r in [0, 2] {
                for q in r..k {
                    a[r][q] += w2 * x[r] * x[q];
                }
            }
            a[1][2] += w2 * x[2];
        }
        let col = cholesky_solve(&a, &[1.0, 0.0, 0.0, 0.0], k)?;
        let dof = self.n.checked_sub(k).filter(|&d| d > 0)? as f64;
        Some((col[0] * fit.cost / dof).sqrt() / fit.e_star)
    }

    /// The contact offset at the minimum of S: a scan of [`SCAN`] offsets whose indentations
    /// hi − c are spaced geometrically from 1e-3 of the deepest to the deepest, the data's span
    /// or R if less (S has local minima on real curves), with the start `c0`; `None` where the
    /// lowest cost is at the deepest and falls deeper; then, around the best of them, the root
    /// of S′ between the neighbours where it changes sign, by a safeguarded secant search (the
    /// Illinois rule) to a width of 1e-12 of the span.
    pub(super) fn minimum(&self, c0: f64, evals: &mut u64) -> Option<(f64, Linear)> {
        let (lo_h, hi_h) = (self.lo_h, self.hi_h);
        let span = hi_h - lo_h;
        if span.is_nan() || span <= 0.0 {
            return None;
        }
        // Indentations up to the probe radius R = (3κ/4)² for the paraboloid (its validity;
        // beyond it the general search and the verdict's deep_indentation decide), the data's
        // span for the other laws.
        let deepest = span.min(self.law.validity_depth());
        let mut grid: Vec<f64> = (0..SCAN)
            .map(|k| hi_h - deepest * 10f64.powf(-3.0 + 3.0 * k as f64 / (SCAN - 1) as f64))
            .collect();
        grid.push(c0.clamp(hi_h - deepest, hi_h));
        grid.sort_by(f64::total_cmp);
        grid.dedup();
        let mut at = Vec::with_capacity(grid.len());
        for &c in &grid {
            *evals += 1;
            at.push(self.at(c)?);
        }
        let (i, _) = (at.iter().enumerate())
            .filter(|(_, l)| l.e_star > 0.0)
            .min_by(|a, b| a.1.cost.total_cmp(&b.1.cost))?;
        // The lowest cost at the deepest indentation scanned: the minimum may lie deeper.
        if i == 0 && at[0].slope_of_cost > 0.0 {
            return None;
        }
        // S′ < 0: the minimum lies at larger c, between this offset and the next.
        let j = if at[i].slope_of_cost < 0.0 {
            i + 1
        } else {
            i.wrapping_sub(1)
        };
        let Some(other) = at.get(j).filter(|l| l.e_star > 0.0) else {
            return Some((grid[i], at[i]));
        };
        if (other.slope_of_cost < 0.0) == (at[i].slope_of_cost < 0.0) {
            return Some((grid[i], at[i]));
        }
        Some(self.root((grid[i], at[i]), (grid[j], *other), 1e-12 * span, evals))
    }

    /// The root of S′ between `a` and `b`, where it changes sign (the Illinois rule), or the
    /// lowest cost seen when the search stops first.
    fn root(&self, a: (f64, Linear), b: (f64, Linear), tol: f64, evals: &mut u64) -> (f64, Linear) {
        let (mut x0, mut g0, mut x1, mut g1) = (a.0, a.1.slope_of_cost, b.0, b.1.slope_of_cost);
        let mut best = if a.1.cost <= b.1.cost { a } else { b };
        let mut side = 0i32;
        for _ in 0..100 {
            if (x1 - x0).abs() <= tol {
                break;
            }
            let x = x1 - g1 * (x1 - x0) / (g1 - g0);
            let x = if x.is_finite() && (x - x0) * (x - x1) < 0.0 {
                x
            } else {
                0.5 * (x0 + x1)
            };
            *evals += 1;
            let Some(fx) = self.at(x) else { break };
            if fx.e_star > 0.0 && fx.cost < best.1.cost {
                best = (x, fx);
            }
            let gx = fx.slope_of_cost;
            if gx == 0.0 {
                break;
            }
            if (gx < 0.0) == (g1 < 0.0) {
                (x1, g1) = (x, gx);
                if side == -1 {
                    g0 *= 0.5;
                }
                side = -1;
            } else {
                (x0, g0) = (x1, g1);
                (x1, g1) = (x, gx);
                side = 1;
            }
        }
        best
    }
}

/// Offsets of the scan of S ([`Points::minimum`]).
pub(super) const SCAN: usize = 32;

#[cfg(test)]
mod tests {
    use super::*;

    /// A Hertz approach with a tilted baseline, E* = 2 kPa, R = 5 µm, contact at 1 µm of a 4 µm
    /// ramp, and a deterministic wiggle of 1 pN as noise (weights 1/σ with σ = 1 pN).
    fn curve(noise: f64) -> Points {
        let kappa = 4.0 / 3.0 * 5e-6f64.sqrt(); // eq. 4, written out: independent of `hertz`
        let n = 2000;
        let h: Vec<f64> = (0..n)
            .map(|i| -3e-6 + 4e-6 * i as f64 / (n - 1) as f64)
            .collect();
        let f: Vec<f64> = (h.iter().enumerate())
            .map(|(i, &x)| {
                let d = (x - (-2e-6)).max(0.0);
                2e3 * kappa * d * d.sqrt() + 5e-11 + 3e-6 * x + noise * (0.7 * i as f64).sin()
            })
            .collect();
        let law = Tip::Paraboloid { radius_m: 5e-6 };
        Points::from_arrays(&h, &f, &vec![1e12; n], law, true).unwrap()
    }

    #[test]
    fn the_slope_of_the_profiled_cost_is_its_derivative() {
        // Central differences of S at steps of 1e-11 m (S is C¹, its second derivative jumps
        // only where c crosses a point, 2 nm apart here).
        let p = curve(1e-12);
        for c in [-2.4e-6, -2.05e-6, -1.93e-6, -1.2e-6] {
            let step = 1e-11;
            let fd = (p.at(c + step).unwrap().cost - p.at(c - step).unwrap().cost) / (2.0 * step);
            let exact = p.at(c).unwrap().slope_of_cost;
            assert!(
                (fd - exact).abs() <= 1e-5 * exact.abs().max(1e-3),
                "{c}: {fd} {exact}"
            );
        }
    }

    #[test]
    fn a_noiseless_curve_gives_back_its_parameters() {
        let p = curve(0.0);
        let mut evals = 0;
        let (c, fit) = p.minimum(-2.3e-6, &mut evals).unwrap();
        // To the round-off of S′'s sums (about 1e-9 of the contact's 2 µm) and of the normal
        // equations, whose condition number is the square of the columns' (the baseline and
        // its slope, weak against g here, to about 1e-5).
        assert!((c + 2e-6).abs() < 1e-14, "contact {c:e}");
        assert!((fit.e_star / 2e3 - 1.0).abs() < 1e-8, "E* {}", fit.e_star);
        assert!((fit.f0 / 5e-11 - 1.0).abs() < 1e-5, "f0 {}", fit.f0);
        assert!((fit.s / 3e-6 - 1.0).abs() < 1e-5, "s {}", fit.s);
        assert!(fit.cost < 1e-6, "cost {}", fit.cost);
        assert!(evals < 80, "{evals} evaluations");
    }

    /// The relative error of E* from the window's sums and the totals equals the one from the
    /// normal matrix of every point's four columns (nalgebra's inverse), with the probe radius
    /// shorter than the span so that the window leaves points out.
    #[test]
    fn the_relative_error_is_that_of_the_whole_normal_matrix() {
        let kappa = 4.0 / 3.0 * 1e-6f64.sqrt();
        let n = 3000;
        let h: Vec<f64> = (0..n)
            .map(|i| -3e-6 + 4e-6 * i as f64 / (n - 1) as f64)
            .collect();
        let f: Vec<f64> = (h.iter().enumerate())
            .map(|(i, &x)| {
                let d = (x - 0.5e-6).max(0.0);
                2e3 * kappa * d * d.sqrt() + 5e-11 + 3e-6 * x + 1e-12 * (0.7 * i as f64).sin()
            })
            .collect();
        let w = vec![1e12; n];
        let law = Tip::Paraboloid { radius_m: 1e-6 };
        let p = Points::from_arrays(&h, &f, &w, law, true).unwrap();
        assert!(p.h.len() < n / 2, "the window keeps {} of {n}", p.h.len());
        let mut evals = 0;
        let (c, fit) = p.minimum(0.4e-6, &mut evals).unwrap();
        let got = p.relative_error(c, &fit).unwrap();
        let mean = h.iter().sum::<f64>() / n as f64;
        let cols = nalgebra::DMatrix::from_fn(n, 4, |i, j| {
            let d = h[i] - c;
            let g = if d > 0.0 { kappa * d * d.sqrt() } else { 0.0 };
            let dg = if d > 0.0 {
                -1.5 * kappa * d.sqrt()
            } else {
                0.0
            };
            w[i] * [g, 1.0, fit.e_star * dg, h[i] - mean][j]
        });
        let inv = (cols.transpose() * &cols).try_inverse().unwrap();
        let want = (inv[(0, 0)] * fit.cost / (n - 4) as f64).sqrt() / fit.e_star;
        assert!((got / want - 1.0).abs() < 1e-6, "{got:e} vs {want:e}");
    }
}
