//! The piecewise contact point: a least-squares fit of a straight baseline plus a Hertz term
//! over the contact point (eq. 4), the linear coefficients in closed form at each trial.

use crate::afm::contact_point::method::ContactEstimate;
use crate::afm::curve::MIN_POINTS;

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
pub(crate) fn piecewise(h: &[f64], f: &[f64]) -> ContactEstimate {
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
