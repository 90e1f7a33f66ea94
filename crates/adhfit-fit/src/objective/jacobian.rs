//! The Jacobian of the objective ([`Objective::jacobian_rows`]): force curves from the
//! closed-form derivatives of their quasi-static path (`objective::analytic`, docs/model.md
//! §9), every other experiment (impacts, histories, lateral records: dynamic or not algebraic
//! in the parameters) by forward-mode dual numbers through the generic laws and integrator.

use std::cell::RefCell;

use nalgebra::{Const, U1};
use num_dual::{Derivative, DualSVec64};

use crate::experiment::{dispatch, Kind};
use crate::objective::analytic::{curve_rows, param_slopes, CurveRows, LinearNuisance};
use crate::objective::least_squares::Objective;
use crate::objective::rows::Rows;
use crate::quantity::Free;
use adhfit_core::contact::PathGradient;
use adhfit_core::error::{Error, Result};

thread_local! {
    /// A force curve's path gradient and parameter slopes, reused by the calls of a thread.
    static BUFFERS: RefCell<(PathGradient, Vec<f64>)> = RefCell::default();
}

impl Objective {
    /// Residuals and their exact Jacobian (rows = residuals) at `u`: force curves from the
    /// closed-form derivatives of their path (`objective::analytic`), every other experiment
    /// by forward-mode dual numbers through the same laws and integrator (one pass per
    /// experiment, as many derivative directions as the experiment depends on).
    pub fn jacobian(&self, u: &[f64]) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
        let (r, jac) = self.jacobian_rows(u)?;
        Ok((r, jac.to_rows()))
    }

    /// [`Objective::jacobian`] in one row-major buffer (what the optimiser takes).
    pub fn jacobian_rows(&self, u: &[f64]) -> Result<(Vec<f64>, Rows)> {
        self.jacobian_with(u, true)
    }

    /// [`Objective::jacobian_rows`] with every experiment through dual numbers, force curves
    /// included: the reference the closed-form curve derivatives are tested against.
    pub fn jacobian_dual_rows(&self, u: &[f64]) -> Result<(Vec<f64>, Rows)> {
        self.jacobian_with(u, false)
    }

    /// The residuals and Jacobian at `u`, force curves in closed form where `analytic`.
    fn jacobian_with(&self, u: &[f64], analytic: bool) -> Result<(Vec<f64>, Rows)> {
        let mut r = vec![0.0; self.rows()];
        let mut jac = Rows::zeros(self.rows(), self.cols());
        for k in 0..self.experiments.len() {
            // The path gradient's arrays are kept per thread between calls (a fit's
            // iterations, a batch's fits): no allocation per iteration once they are grown.
            let done = analytic
                && BUFFERS.with_borrow_mut(|(g, slopes)| {
                    self.curve_block(k, u, g, slopes, &mut r, &mut jac)
                });
            if !done {
                let n = self.set.len() + self.dual_nuisance(k);
                macro_rules! go {
                    ($($n:literal)*) => {
                        match n {
                            $($n => self.block::<$n>(k, u, &mut r, &mut jac),)*
                            _ => Err(Error::setting("", format!("{n} derivative directions: at most 12"))),
                        }
                    };
                }
                go!(1 2 3 4 5 6 7 8 9 10 11 12)?;
            }
            self.weigh_rows(k, u, &mut r, &mut jac);
        }
        Ok((r, jac))
    }

    /// Central finite-difference Jacobian with step `step` in every coordinate (logarithms and
    /// scaled nuisance values, so the step is relative). For tests only; the fit uses
    /// [`Objective::jacobian`].
    pub fn jacobian_fd(&self, u: &[f64], step: f64) -> Result<Vec<Vec<f64>>> {
        let mut jac = vec![vec![0.0; self.cols()]; self.rows()];
        for j in 0..self.cols() {
            let d = step;
            let (mut a, mut b) = (u.to_vec(), u.to_vec());
            a[j] += d;
            b[j] -= d;
            let (ra, rb) = (self.residuals(&a)?, self.residuals(&b)?);
            for i in 0..self.rows() {
                jac[i][j] = (ra[i] - rb[i]) / (2.0 * d);
            }
        }
        Ok(jac)
    }

    fn block<const N: usize>(
        &self,
        k: usize,
        u: &[f64],
        r: &mut [f64],
        jac: &mut Rows,
    ) -> Result<()> {
        type D<const N: usize> = DualSVec64<N>;
        let seed = |i: usize, v: f64| D::<N>::new(v, Derivative::derivative_generic(Const, U1, i));
        let np = self.set.len();
        let x: Vec<D<N>> = self
            .set
            .free
            .iter()
            .enumerate()
            .map(|(i, f): (usize, &Free)| f.value(seed(i, u[i])))
            .collect();
        let p = self.set.params(&x);
        let b = &self.blocks[k];
        let (col, nn) = self.nuisance_columns(k);
        let nd = self.dual_nuisance(k);
        let scales = &b.nuisance_scales;
        let nuis: Vec<D<N>> = (0..nn)
            .map(|i| match i < nd {
                true => seed(np + i, u[col + i]) * scales[i],
                false => D::<N>::from(u[col + i] * scales[i]),
            })
            .collect();
        // The values up to the last in the fitting range are predicted (the range selects
        // among them afterwards).
        let mut pred = Vec::with_capacity(b.needed);
        self.predict_first(k, &p, &nuis, b.needed, &mut pred)?;
        for (i, m) in b.index.iter().map(|j| &pred[*j]).enumerate() {
            let row = b.row + i;
            r[row] = (m.re - b.data[i]) * b.scale[i];
            let eps = m.eps.unwrap_generic(Const::<N>, U1);
            let out = jac.row_mut(row);
            for j in 0..np {
                out[j] = eps[j] * b.scale[i];
            }
            for j in 0..nd {
                out[col + j] = eps[np + j] * b.scale[i];
            }
        }
        self.linear_rows(k, jac);
        Ok(())
    }

    /// Experiment `k`'s residuals and Jacobian rows from the closed-form path derivatives
    /// (`objective::analytic`) where it is a force curve, whose model force is algebraic in
    /// the overlap (docs/model.md §9); `false`, with nothing written, otherwise. `g` and
    /// `slopes` are buffers.
    fn curve_block(
        &self,
        k: usize,
        u: &[f64],
        g: &mut PathGradient,
        slopes: &mut Vec<f64>,
        r: &mut [f64],
        jac: &mut Rows,
    ) -> bool {
        let Kind::ForceCurve(t) = &self.experiments[k].kind else {
            return false;
        };
        // JKR's contact radius is a root per point: its rows take the dual path.
        if t.jkr {
            return false;
        }
        if param_slopes(&self.set, u, slopes).is_none() {
            return false;
        }
        let b = &self.blocks[k];
        let nuis = self.scaled_nuisance(k, u);
        t.predict_gradient(self.scene.model.normal, &self.params(u), &nuis, b.needed, g);
        // The linear nuisances (f₀, slope, retract offset) in closed form, without the column
        // vectors of `Measurement::linear_columns`.
        let linear: Vec<LinearNuisance> = (t.nuisance().into_iter().enumerate().skip(1))
            .map(|(j, kind)| LinearNuisance {
                col: b.col + j,
                kind,
                scale: b.nuisance_scales[j],
            })
            .collect();
        let rows = CurveRows {
            target: t,
            row: b.row,
            col: b.col,
            index: &b.index,
            data: &b.data,
            scale: &b.scale,
            edge_scale: b.nuisance_scales[0],
            linear: &linear,
        };
        curve_rows(&rows, g, slopes, r, jac);
        true
    }

    /// The Jacobian columns of experiment `k`'s nuisances that enter linearly (a curve's
    /// f₀ + s h + r [retract]), in closed form.
    fn linear_rows(&self, k: usize, jac: &mut Rows) {
        let b = &self.blocks[k];
        let linear = dispatch!(&self.experiments[k].kind, m => m.linear_columns(&b.index));
        for l in &linear {
            let (j, f) = (l.nuisance, b.nuisance_scales[l.nuisance]);
            for (i, d) in l.derivative.iter().enumerate() {
                jac.row_mut(b.row + i)[b.col + j] = d * f * b.scale[i];
            }
        }
    }

    /// How many of experiment `k`'s nuisance coordinates need dual directions (the rest enter
    /// linearly and get their columns in closed form).
    pub(super) fn dual_nuisance(&self, k: usize) -> usize {
        dispatch!(&self.experiments[k].kind, m => m.dual_nuisance())
    }
}
