//! Initial guesses from data features, so a user need not supply a start: the force baseline,
//! the jump-in (contact point and F_L), the loading slope (E*), the pull-off (W), the attraction
//! range (a_F0) and the critical velocity (W). MODEL.md §3, §7.

use crate::afm::curve::ForceCurve;
use crate::contact::params::Params;
use crate::fit::experiment::{Kind, NuisanceKind};
use crate::fit::objective::Objective;

/// Features read off one force curve, in SI units and data coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurveFeatures {
    /// Force baseline [N] (median of the far part of the approach).
    pub baseline: f64,
    /// Contact point in data coordinates [m] (the jump-in minimum, or the onset of repulsion).
    pub contact: f64,
    /// Jump-in force F_L [N] (depth of the approach minimum below the baseline).
    pub f_l: Option<f64>,
    /// Maximum overlap h_U [m] past the contact point.
    pub h_u: f64,
    /// Maximum force above the baseline [N].
    pub f_u: f64,
    /// Pull-off force F_A [N] (depth of the retract minimum below the baseline).
    pub f_a: f64,
    /// Attraction range a_F0 [m], where the approach shows points inside the range.
    pub a_f0: Option<f64>,
    /// Data position [m] of the retract's cut-off at h = −a_F0 (midway across the largest
    /// upward force step after the pull-off), where that step stands out of the noise.
    pub edge: Option<f64>,
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mid = v.len() / 2;
    *v.select_nth_unstable_by(mid, f64::total_cmp).1
}

/// Reads the features of `curve` with force noise `sigma` [N].
pub fn features(curve: &ForceCurve, sigma: f64) -> CurveFeatures {
    let (ha, fa) = (
        &curve.h[..curve.retract_start],
        &curve.force[..curve.retract_start],
    );
    let fr = &curve.force[curve.retract_start..];
    let far = (ha.len() / 5).max(1);
    let baseline = median(&mut fa[..far].to_vec());
    let (i_min, f_min) =
        fa.iter()
            .enumerate()
            .fold((0, f64::MAX), |b, (i, &f)| if f < b.1 { (i, f) } else { b });
    let depth = baseline - f_min;
    let (contact, f_l) = if depth > 5.0 * sigma {
        (ha[i_min], Some(depth))
    } else {
        // No visible jump-in: the contact is where the force leaves the baseline for good.
        let onset = fa
            .iter()
            .rposition(|&f| f < baseline + 5.0 * sigma)
            .unwrap_or(0);
        (ha[onset], None)
    };
    let h_max = curve.h.iter().fold(f64::MIN, |a, &h| a.max(h));
    let f_max = curve.force.iter().fold(f64::MIN, |a, &f| a.max(f));
    let f_ret_min = fr.iter().fold(f64::MAX, |a, &f| a.min(f));
    // The range edge: the farthest approach point before contact already below F_L/8.
    let a_f0 = f_l.and_then(|fl| {
        let thr = baseline - (fl / 8.0).max(3.0 * sigma);
        ha[..i_min]
            .iter()
            .zip(&fa[..i_min])
            .find(|(_, &f)| f < thr)
            .map(|(&h, _)| contact - h)
            .filter(|&a| a > 0.0)
    });
    // The jump-off: on the retract after its minimum the force returns to the baseline with
    // a jump of (F_L + F_d0)/4 where the points leave the range (MODEL.md §3, eq. 9).
    let rs = curve.retract_start;
    let i_pull = fr
        .iter()
        .enumerate()
        .fold((0, f64::MAX), |b, (i, &f)| if f < b.1 { (i, f) } else { b })
        .0;
    let edge = fr[i_pull..]
        .windows(2)
        .enumerate()
        .map(|(i, w)| (i_pull + i, w[1] - w[0]))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .filter(|&(_, step)| step > 10.0 * sigma && step > 0.05 * (baseline - f_ret_min))
        .map(|(i, _)| 0.5 * (curve.h[rs + i] + curve.h[rs + i + 1]));
    CurveFeatures {
        edge,
        baseline,
        contact,
        f_l,
        h_u: (h_max - contact).max(f64::MIN_POSITIVE),
        f_u: f_max - baseline,
        f_a: baseline - f_ret_min,
        a_f0,
    }
}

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
        let far_retract = {
            let fr = &t.curve.force[t.curve.retract_start..];
            median(&mut fr[fr.len() - (fr.len() / 5).max(1)..].to_vec())
        };
        nuisance.push(
            t.nuisance()
                .iter()
                .map(|n| match n {
                    NuisanceKind::ContactOffset => ft.contact,
                    NuisanceKind::ForceOffset => ft.baseline,
                    NuisanceKind::BaselineSlope => 0.0,
                    NuisanceKind::RetractOffset => far_retract - ft.baseline,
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
