//! Contact-point weights in the objective (`--weight-cp`, `experiment::cp_weight`): a force
//! curve's residuals r_i times w_i(c), the weight of point i around the contact point c =
//! L u_e + a_F0 at the coordinates being evaluated, and their Jacobian rows by the product
//! rule, w_i ∂r_i/∂u + r_i (∂w_i/∂c) ∂c/∂u, after the unweighted rows are written (closed
//! form or dual numbers alike).

use num_dual::Dual64;

use crate::experiment::CurveTarget;
use crate::objective::least_squares::Objective;
use crate::objective::rows::Rows;

impl Objective {
    /// Multiplies experiment `k`'s residuals `r` (its rows only, unweighted) at `u` by their
    /// contact-point weights; nothing where it has none.
    pub(super) fn weigh_residuals(&self, k: usize, u: &[f64], r: &mut [f64]) {
        let Some((t, c)) = self.weighted(k, u) else {
            return;
        };
        for (ri, &i) in r.iter_mut().zip(self.selected(k)) {
            if let Some((w, _)) = t.point_weight(i, c) {
                *ri *= w;
            }
        }
    }

    /// Weighs experiment `k`'s rows of the residuals `r` and the Jacobian `jac` (the whole
    /// objective's, its rows written unweighted) at `u` by the product rule; nothing where
    /// it has no contact-point weights.
    pub(super) fn weigh_rows(&self, k: usize, u: &[f64], r: &mut [f64], jac: &mut Rows) {
        let Some((t, c)) = self.weighted(k, u) else {
            return;
        };
        let grad = self.contact_gradient(k, u);
        let rows = self.rows_of(k);
        let points = self.selected(k).iter();
        for ((row, ri), &i) in jac.rows_mut(rows.clone()).zip(&mut r[rows]).zip(points) {
            let Some((w, dw)) = t.point_weight(i, c) else {
                continue;
            };
            for (j, g) in row.iter_mut().zip(&grad) {
                *j = w * *j + *ri * dw * g;
            }
            *ri *= w;
        }
    }

    /// Experiment `k` where it is a force curve with contact-point weights, with its contact
    /// offset c [m] at `u`.
    fn weighted(&self, k: usize, u: &[f64]) -> Option<(&CurveTarget, f64)> {
        let t = self.experiments[k]
            .curve()
            .filter(|t| t.weight_cp.is_some())?;
        Some((t, self.nuisance_values(k, u)[0]))
    }

    /// ∂c/∂u of experiment `k`'s contact offset c = L u_e + a_F0 [m per coordinate unit]: L
    /// in its edge's column, ∂a_F0/∂u_j in the free parameters' (one dual evaluation of the
    /// parameter map each; 0 where a_F0 does not move or its slope is not finite), 0
    /// elsewhere.
    fn contact_gradient(&self, k: usize, u: &[f64]) -> Vec<f64> {
        let mut g = vec![0.0; self.cols()];
        let n = self.set.len();
        for (j, gj) in g.iter_mut().enumerate().take(n) {
            let x: Vec<Dual64> = (self.set.free.iter().zip(u).enumerate())
                .map(|(i, (f, &v))| f.value(Dual64::new(v, f64::from(u8::from(i == j)))))
                .collect();
            let slope = self.set.params(&x).a_f0.eps;
            *gj = if slope.is_finite() { slope } else { 0.0 };
        }
        let (col, _) = self.nuisance_columns(k);
        g[col] = self.nuisance_scales(k)[0];
        g
    }
}
