//! The Jacobian rows of a force curve from the closed-form path derivatives of the core
//! ([`path_force_gradient_into`](adhfit_core::contact::path_force_gradient_into), docs/model.md
//! §4, §9): the force is algebraic in the overlap, so f64 partial derivatives by the law's
//! parameter fields, chained with ∂Params/∂u, replace the dual-number pass (which stays the
//! reference, and the path of the dynamic experiments).
//!
//! ∂Params/∂u comes from one small dual evaluation of the parameter map per free coordinate,
//! independent of the number of points.

use num_dual::Dual64;

use crate::objective::rows::Rows;
use crate::quantity::ParameterSet;
use adhfit_core::contact::PathGradient;

/// At most this many free parameters take the closed-form path (as many as the dual path's
/// directions).
const MAX_FREE: usize = 12;

/// ∂(a_F0 [m], F_L [N], W [J], E* [Pa]) / ∂u_j of every free coordinate j at coordinates `u`,
/// written into `out` (cleared first). `None` where a free parameter moves another field the
/// normal law reads (R_eff), which the closed-form path holds, where a slope is not finite,
/// or where there are more than [`MAX_FREE`] free parameters: the caller then takes the dual
/// path.
pub(crate) fn param_slopes(set: &ParameterSet, u: &[f64], out: &mut Vec<[f64; 4]>) -> Option<()> {
    out.clear();
    let n = set.len();
    if n > MAX_FREE {
        return None;
    }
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
        out.push(slope);
    }
    Some(())
}

/// Where one curve's rows go and what they are measured against.
pub(crate) struct CurveRows<'a> {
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
}

/// Writes the residuals and the Jacobian entries of the free parameters and the range edge
/// of one curve from its path gradient `g` (model values and partial derivatives at every
/// point, overlaps h = x − c) and the parameter slopes `slopes` ([`param_slopes`]). The
/// overlap depends on a_F0 through c = L u_e + a_F0: ∂F/∂a_F0 = ∂F/∂a_F0|_h − ∂F/∂s (the
/// path's `d_a_f0_edge`, free of that difference's cancellation), and
/// ∂F/∂u_e = −L ∂F/∂s. The linear nuisance columns are the caller's.
pub(crate) fn curve_rows(
    c: &CurveRows<'_>,
    g: &PathGradient,
    slopes: &[[f64; 4]],
    r: &mut [f64],
    jac: &mut Rows,
) {
    let np = slopes.len();
    for (i, &idx) in c.index.iter().enumerate() {
        let (row, s) = (c.row + i, c.scale[i]);
        r[row] = (g.force[idx] - c.data[i]) * s;
        let d_shift = g.d_shift[idx] * s;
        let d = [
            g.d_a_f0_edge[idx] * s,
            g.d_f_l[idx] * s,
            g.d_w[idx] * s,
            g.d_e_star[idx] * s,
        ];
        let out = jac.row_mut(row);
        for (o, q) in out[..np].iter_mut().zip(slopes) {
            *o = d[0] * q[0] + d[1] * q[1] + d[2] * q[2] + d[3] * q[3];
        }
        out[c.col] = -d_shift * c.edge_scale;
    }
}
