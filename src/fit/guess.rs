//! Initial guesses from data features, so a user need not supply a start: the force baseline,
//! the jump-in (contact point and F_L), the loading slope (E*), the pull-off (W), the attraction
//! range (a_F0) and the critical velocity (W). MODEL.md §3, §7.

use crate::afm::features::median;
use crate::contact::params::Params;
use crate::fit::experiment::dispatch;
use crate::fit::objective::Objective;

/// A start for the fit: physical parameters (the scenario's values where the data say
/// nothing) and the nuisance values [SI] of each experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct Guess {
    /// Parameters with the data-derived values filled in.
    pub params: Params<f64>,
    /// Per experiment: contact offset [m], force offset [N], slope [N/m] (curves only).
    pub nuisance: Vec<Vec<f64>>,
    /// Per experiment: the data position of the retract's range edge [m], where visible.
    pub edges: Vec<Option<f64>>,
}

/// Guesses every parameter the data carry a feature of; keeps the scenario's values for the
/// rest (G_eff and µ always: they need tangential data and have no direct feature). Each
/// experiment gives its [`Clues`](crate::fit::experiment::Clues); several estimates of a
/// parameter give their median, and a directly fixed W (a critical velocity) overrides the
/// others.
pub fn guess(obj: &Objective) -> Guess {
    let mut p = obj.set.base;
    let (mut f_l, mut a, mut w, mut e) = (vec![], vec![], vec![], vec![]);
    let mut hidden = vec![];
    let mut w_exact = None;
    let mut nuisance = Vec::with_capacity(obj.experiments.len());
    let mut edges = Vec::with_capacity(obj.experiments.len());
    for (k, ex) in obj.experiments.iter().enumerate() {
        let noise = obj.curve_sigma[k].unwrap_or(0.0);
        let clues = dispatch!(&ex.kind, m => m.clues(noise, &obj.set.base));
        f_l.extend(clues.f_l);
        hidden.extend(clues.f_l_hidden);
        a.extend(clues.a_f0);
        e.extend(clues.e_star);
        w.extend(clues.w);
        w_exact = clues.w_exact.or(w_exact);
        nuisance.push(clues.nuisance);
        edges.push(clues.edge);
    }
    if !f_l.is_empty() {
        p.f_l = median(&mut f_l);
    } else if (p.f_l.is_nan() || p.f_l <= 0.0) && !hidden.is_empty() {
        // No jump-in shows and the description holds none (0, or no value): F_L starts at
        // half the deepest one the noise could hide, not at 0, where ln F_L would be stuck
        // (its gradient vanishes with F_L).
        p.f_l = 0.5 * median(&mut hidden);
    }
    if !a.is_empty() {
        p.a_f0 = median(&mut a);
    }
    if !e.is_empty() {
        p.e_star = median(&mut e);
    }
    if !w.is_empty() {
        p.w = median(&mut w);
    }
    if let Some(v) = w_exact {
        p.w = v;
    }
    Guess {
        params: p,
        nuisance,
        edges,
    }
}
