//! Initial guesses from data features, so a user need not supply a start: the force baseline,
//! the jump-in (contact point and F_L), the loading slope (E*), the pull-off (W), the attraction
//! range (a_F0) and the critical velocity (W). MODEL.md §3, §7.

use crate::afm::features::{features, median};
use crate::contact::params::Params;
use crate::fit::experiment::{Kind, NuisanceKind};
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
/// rest (G_eff and µ always: they need tangential data and have no direct feature).
pub fn guess(obj: &Objective) -> Guess {
    let mut p = obj.set.base;
    let (mut f_l, mut a, mut w, mut e) = (vec![], vec![], vec![], vec![]);
    let mut nuisance = Vec::with_capacity(obj.experiments.len());
    let mut edges = Vec::with_capacity(obj.experiments.len());
    let r = p.r_eff;
    for (k, ex) in obj.experiments.iter().enumerate() {
        let Kind::ForceCurve(t) = &ex.kind else {
            nuisance.push(vec![]);
            edges.push(None);
            continue;
        };
        let sigma = obj.curve_sigma[k].unwrap_or(0.0);
        let ft = features(&t.curve, sigma);
        edges.push(ft.edge);
        let fl = ft.f_l.unwrap_or(0.0);
        if let Some(v) = ft.f_l {
            f_l.push(v);
        }
        // The attraction range: contact point minus the retract's jump-off position where
        // both show, else the approach's onset of attraction.
        match (
            ft.edge.map(|e| ft.contact - e).filter(|&v| v > 0.0),
            ft.a_f0,
        ) {
            (Some(v), _) | (None, Some(v)) => a.push(v),
            (None, None) => {}
        }
        // Loading: F_U + F_L = (4/3) E* sqrt(R) h_U^{3/2} (eqs. 3–4).
        let load = ft.f_u + fl;
        if load > 0.0 {
            e.push(0.75 * load / (r.sqrt() * ft.h_u * ft.h_u.sqrt()));
        }
        // Pull-off: F_A = F_L + 2W/(a_F0 + h_U) (eq. 7).
        if ft.f_a > fl {
            let a_now = ft.a_f0.unwrap_or(p.a_f0);
            w.push(0.5 * (ft.f_a - fl) * (a_now + ft.h_u));
        }
        nuisance.push(
            t.nuisance()
                .iter()
                .map(|n| match n {
                    NuisanceKind::ContactOffset => ft.contact,
                    NuisanceKind::ForceOffset => ft.baseline,
                    NuisanceKind::BaselineSlope => 0.0,
                    NuisanceKind::RetractOffset => ft.retract_baseline - ft.baseline,
                })
                .collect(),
        );
    }
    if !f_l.is_empty() {
        p.f_l = median(&mut f_l);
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
    // The critical velocity fixes W directly (eq. 5).
    for ex in &obj.experiments {
        if let Kind::CriticalVelocity(v) = &ex.kind {
            p.w = 0.5 * p.m_eff * v.value * v.value;
        }
    }
    Guess {
        params: p,
        nuisance,
        edges,
    }
}
