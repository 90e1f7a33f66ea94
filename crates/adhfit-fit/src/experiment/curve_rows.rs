//! A force curve's model in f64 with its partial derivatives in closed form (the fit's
//! Jacobian rows, `objective::analytic`): the path force of docs/model.md §4, §9
//! ([`path_force_gradient_into`]) or a tip law's elastic force E* φ(h)
//! ([`Tip::force_per_modulus`]), with the linear nuisances f₀ + s h (+ r on the retract).

use crate::experiment::{CurveTarget, NuisanceKind};
use adhfit_core::contact::{
    path_force_gradient_into, NormalModel, Params, PathGradient, PointGradient, Tip,
};

impl CurveTarget {
    /// ∂value/∂nuisance [N per SI unit of the nuisance] at point `idx` of a nuisance `kind`
    /// that enters linearly: 1 for f₀, h_data for the slope, 1 on the retract for r; 0 for the
    /// contact offset (not linear).
    pub(crate) fn linear_derivative(&self, kind: NuisanceKind, idx: usize) -> f64 {
        match kind {
            NuisanceKind::ForceOffset => 1.0,
            NuisanceKind::BaselineSlope => self.curve.h[idx],
            NuisanceKind::RetractOffset => f64::from(u8::from(idx >= self.curve.retract_start)),
            NuisanceKind::ContactOffset => 0.0,
        }
    }

    /// The first `n` model values of [`Measurement::predict_first`] in f64, with the partial
    /// derivatives of the path force by the law's parameter fields and by a common overlap
    /// shift ([`PathGradient`], closed form, docs/model.md §4, §9), written into `out`.
    /// `nuis` are the scaled nuisance coordinates [SI] (the range edge e first: the overlap is
    /// h = h_data − e − a_F0). The linear nuisances (f₀ + s h + r) enter the points' `force` only:
    /// their columns are [`Measurement::linear_columns`].
    pub(crate) fn predict_gradient(
        &self,
        model: NormalModel,
        p: &Params<f64>,
        nuis: &[f64],
        n: usize,
        out: &mut PathGradient,
    ) {
        let (mut off, mut f0) = (0.0, self.held_offset().unwrap_or(0.0));
        let (mut slope, mut ret) = (self.held_slope().unwrap_or(0.0), 0.0);
        for (kind, &v) in self.nuisance().iter().zip(nuis) {
            match kind {
                NuisanceKind::ContactOffset => off = v + p.a_f0,
                NuisanceKind::ForceOffset => f0 = v,
                NuisanceKind::BaselineSlope => slope = v,
                NuisanceKind::RetractOffset => ret = v,
            }
        }
        let h = &self.curve.h[..n.min(self.curve.h.len())];
        match self.tip {
            None => path_force_gradient_into(p, model, h.iter().map(|&x| x - off), out),
            Some(tip) => tip_gradient_into(&tip, p.e_star, h.iter().map(|&x| x - off), out),
        }
        let n_app = self.curve.retract_start.min(h.len());
        let (app, rtr) = out.points.split_at_mut(n_app);
        let (h_app, h_rtr) = h.split_at(n_app);
        // In the order of `predict_first`, so the values are its own (adding an absent
        // nuisance's 0 changes nothing).
        for (v, &hd) in app.iter_mut().zip(h_app) {
            v.force += f0;
            v.force += slope * hd;
        }
        for (v, &hd) in rtr.iter_mut().zip(h_rtr) {
            v.force += f0;
            v.force += slope * hd;
            v.force += ret;
        }
    }
}

/// The elastic force E* φ(h) of a tip law at each overlap `h` [m] with its partial
/// derivatives ([`PointGradient`]): by E*, φ(h) [m²]; by a common shift of the overlaps, the
/// stiffness E* φ′(h) [N/m]; none by a_F0, F_L or W, which the law does not read (the range
/// edge e = c − a_F0 moves the overlaps with a_F0: `d_a_f0_edge` = −E* φ′).
fn tip_gradient_into(tip: &Tip, e_star: f64, h: impl Iterator<Item = f64>, out: &mut PathGradient) {
    out.points.clear();
    out.points.extend(h.map(|d| {
        let k = e_star * tip.stiffness_per_modulus(d);
        PointGradient {
            force: e_star * tip.force_per_modulus(d),
            d_e_star: tip.force_per_modulus(d),
            d_shift: k,
            d_a_f0_edge: -k,
            ..PointGradient::default()
        }
    }));
}
