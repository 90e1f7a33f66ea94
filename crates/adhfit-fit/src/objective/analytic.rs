//! The Jacobian rows of a force curve from the closed-form path derivatives of the core
//! ([`path_force_gradient_into`](adhfit_core::contact::path_force_gradient_into), docs/model.md
//! §4, §9): the force is algebraic in the overlap, so f64 partial derivatives by the law's
//! parameter fields, chained with ∂Params/∂u, replace the dual-number pass (which stays the
//! reference, and the path of the dynamic experiments).
//!
//! ∂Params/∂u comes from one small dual evaluation of the parameter map per free coordinate,
//! independent of the number of points.

use num_dual::Dual64;

use crate::experiment::{CurveTarget, NuisanceKind};
use crate::objective::rows::Rows;
use crate::quantity::ParameterSet;
use adhfit_core::contact::PathGradient;

/// At most this many free parameters take the closed-form path (as many as the dual path's
/// directions).
const MAX_FREE: usize = 12;

/// The law's fields the slopes are taken of: a_F0, F_L, W, E*.
const FIELDS: usize = 4;

/// ∂(a_F0 [m], F_L [N], W [J], E* [Pa]) / ∂u_j of every free coordinate j at coordinates `u`,
/// written into `out` (cleared first) field by field: entry k·n + j is field k's slope by u_j
/// (n free coordinates; the rows' chain rule broadcasts a point's ∂F/∂field_k over the
/// columns). `None` where a free parameter moves another field the normal law reads (R_eff),
/// which the closed-form path holds, where a slope is not finite, or where there are more
/// than [`MAX_FREE`] free parameters: the caller then takes the dual path.
pub(crate) fn param_slopes(set: &ParameterSet, u: &[f64], out: &mut Vec<f64>) -> Option<()> {
    let n = set.len();
    if n > MAX_FREE {
        return None;
    }
    out.clear();
    out.resize(FIELDS * n, 0.0);
    let mut x = [Dual64::from(0.0); MAX_FREE];
    for j in 0..n {
        for (i, (f, &v)) in set.free.iter().zip(u).enumerate() {
            x[i] = f.value(Dual64::new(v, f64::from(u8::from(i == j))));
        }
        let p = set.params(&x[..n]);
        let slope = [p.a_f0.eps, p.f_l.eps, p.w.eps, p.e_star.eps];
        // A single dual direction carries 0 · ∞ = NaN where a constant of the map is infinite
        // (the multi-direction duals of the reference keep constants without derivative
        // parts): those points take the dual path.
        if p.r_eff.eps != 0.0 || slope.iter().any(|x| !x.is_finite()) {
            return None;
        }
        for (k, v) in slope.into_iter().enumerate() {
            out[k * n + j] = v;
        }
    }
    Some(())
}

/// A nuisance of a curve that enters its model linearly (f₀, slope, retract offset): its
/// column in closed form.
pub(crate) struct LinearNuisance {
    /// Its coordinate (column of the Jacobian).
    pub col: usize,
    /// Which nuisance.
    pub kind: NuisanceKind,
    /// Scale [SI per coordinate unit] of its coordinate.
    pub scale: f64,
}

/// Where one curve's rows go and what they are measured against.
pub(crate) struct CurveRows<'a> {
    /// The curve (the linear nuisances' derivatives at its points).
    pub target: &'a CurveTarget,
    /// First residual row.
    pub row: usize,
    /// Column of the curve's range edge e (its first nuisance coordinate).
    pub col: usize,
    /// The points of the fitting range (indices into the path).
    pub index: &'a [usize],
    /// Measured force [N] of each.
    pub data: &'a [f64],
    /// sqrt(w)/σ [1/N] of each.
    pub scale: &'a [f64],
    /// Scale L [m per coordinate unit] of the range edge: the contact offset is
    /// c = L u_e + a_F0.
    pub edge_scale: f64,
    /// The linear nuisances (columns after the edge's).
    pub linear: &'a [LinearNuisance],
}

/// Writes the residuals and the Jacobian rows of one curve from its path gradient `g` (model
/// values and partial derivatives at every point, overlaps h = x − c) and the parameter
/// slopes `slopes` ([`param_slopes`], field by field), one row at a time. The overlap depends
/// on a_F0 through c = L u_e + a_F0: ∂F/∂a_F0 = ∂F/∂a_F0|_h − ∂F/∂s (the path's `d_a_f0_edge`,
/// free of that difference's cancellation), and ∂F/∂u_e = −L ∂F/∂s. The linear nuisances'
/// columns are their derivatives ([`CurveTarget::linear_derivative`]) times their scales.
pub(crate) fn curve_rows(
    c: &CurveRows<'_>,
    g: &PathGradient,
    slopes: &[f64],
    r: &mut [f64],
    jac: &mut Rows,
) {
    // The free parameters' entries by loops of fixed length (unrolled, two columns a vector).
    macro_rules! fixed {
        ($($n:literal)*) => {
            match slopes.len() / FIELDS {
                $($n => rows_of::<$n>(c, g, &by_field::<$n>(slopes), r, jac),)*
                _ => unreachable!("at most {MAX_FREE} free parameters take this path"),
            }
        };
    }
    fixed!(0 1 2 3 4 5 6 7 8 9 10 11 12);
}

/// The slopes of [`param_slopes`] as one array of the `NP` columns per field.
fn by_field<const NP: usize>(slopes: &[f64]) -> [[f64; NP]; FIELDS] {
    std::array::from_fn(|k| std::array::from_fn(|j| slopes[k * NP + j]))
}

/// [`curve_rows`] for `NP` free parameters, whose slopes are `slopes[k][j]` = ∂field_k/∂u_j.
/// Each entry sums the fields in order (∂F/∂a_F0 first), as the dot product of a row would.
fn rows_of<const NP: usize>(
    c: &CurveRows<'_>,
    g: &PathGradient,
    slopes: &[[f64; NP]; FIELDS],
    r: &mut [f64],
    jac: &mut Rows,
) {
    let rows = c.row..c.row + c.index.len();
    let points = c.index.iter().zip(c.data).zip(c.scale);
    for ((out, ri), ((&idx, &data), &s)) in jac.rows_mut(rows.clone()).zip(&mut r[rows]).zip(points)
    {
        let q = &g.points[idx];
        *ri = (q.force - data) * s;
        let d = [q.d_a_f0_edge * s, q.d_f_l * s, q.d_w * s, q.d_e_star * s];
        let mut free = [0.0; NP];
        for (dk, sk) in d.iter().zip(slopes) {
            for (o, v) in free.iter_mut().zip(sk) {
                *o += dk * v;
            }
        }
        out[..NP].copy_from_slice(&free);
        out[c.col] = -(q.d_shift * s) * c.edge_scale;
        for l in c.linear {
            out[l.col] = c.target.linear_derivative(l.kind, idx) * l.scale * s;
        }
    }
}
