//! Initial guesses from data features, so a user need not supply a start: the force baseline,
//! the jump-in (contact point and F_L), the loading slope (E*), the pull-off (W), the attraction
//! range (a_F0) and the critical velocity (W). docs/model.md §4, §9.

use crate::experiment::{dispatch, LateralClue};
use crate::objective::Objective;
use crate::quantity::Quantity;
use adhfit_afm::afm::median;
use adhfit_core::contact::{loading_overlap, Params};

/// A start for the fit: physical parameters (the scenario's values where the data say
/// nothing) and the nuisance values [SI] of each experiment.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Guess {
    /// Parameters with the data-derived values filled in.
    pub params: Params<f64>,
    /// Per experiment: contact offset [m], force offset [N], slope [N/m] (curves only).
    pub nuisance: Vec<Vec<f64>>,
    /// Per experiment: the data position of the retract's range edge [m], where visible.
    pub edges: Vec<Option<f64>>,
}

/// Guesses every parameter the data carry a feature of; keeps the scenario's values for the
/// rest (G_eff and µ unless lateral records give them, [`lateral_starts`]). Each
/// experiment gives its [`Clues`](crate::experiment::Clues); several estimates of a
/// parameter give their median, and a directly fixed W (a critical velocity) overrides the
/// others.
pub(crate) fn guess(obj: &Objective) -> Guess {
    let mut p = obj.set.base;
    let (mut f_l, mut a, mut w, mut e) = (vec![], vec![], vec![], vec![]);
    let mut w_adh = vec![];
    let mut hidden = vec![];
    let mut lateral = vec![];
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
        w_adh.extend(clues.w_adh);
        w_exact = clues.w_exact.or(w_exact);
        lateral.extend(clues.lateral);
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
    if !w_adh.is_empty() && obj.set.is_free(Quantity::WAdh) {
        p.w_adh = median(&mut w_adh);
    }
    if let Some(v) = w_exact {
        p.w = v;
    }
    lateral_starts(&mut p, &lateral, obj.set.is_free(Quantity::KLat));
    Guess {
        params: p,
        nuisance,
        edges,
    }
}

/// Starts of µ, G_eff and k_lat from lateral records' loops (docs/model.md §10), on the records the
/// loading branch holds (F_c = µ (F_N + F_L) on it for every limit, h from Hertz at F_N + F_L
/// with the parameters `p` guessed so far):
/// - µ: the median of friction / (F_N + F_L);
/// - k_lat, when free and `p` holds no finite one: from 1/k_eff = 1/k_lat + 1/(8 G_eff
///   sqrt(R h)), the intercept of 1/k_eff against h^(−1/2) over the records at distinct loads
///   of levers the files do not give, where it is positive; else 3 times the stiffest stick
///   slope (k_T = 1.5 k_eff: one load cannot tell them apart);
/// - G_eff: the median of k_T / (8 sqrt(R h)) with k_T = (1/k_eff − 1/k_lat)⁻¹ (each
///   record's own lever, else `p`'s).
///
/// A start of F_L at or below the most tensile load is raised to 1.5 times it (every record is
/// held). Values the records cannot give keep `p`'s.
pub(crate) fn lateral_starts(p: &mut Params<f64>, clues: &[LateralClue], k_lat_free: bool) {
    // Every record is held, so F_L exceeds the most tensile load (docs/model.md §10): a start of a
    // free F_L below it would leave that record unholdable.
    let lowest = clues.iter().map(|c| c.load).fold(f64::INFINITY, f64::min);
    if lowest.is_finite() && lowest + p.f_l <= 0.0 {
        p.f_l = -1.5 * lowest;
    }
    let held: Vec<(&LateralClue, f64)> = (clues.iter())
        .filter(|c| c.loading && c.load + p.f_l > 0.0)
        .map(|c| (c, loading_overlap(p, c.load)))
        .filter(|(_, h)| h.is_finite() && *h > 0.0)
        .collect();
    let mut mu: Vec<f64> = (held.iter())
        .map(|(c, _)| c.friction / (c.load + p.f_l))
        .filter(|m| m.is_finite() && *m > 0.0)
        .collect();
    if !mu.is_empty() {
        p.mu = median(&mut mu);
    }
    let slopes: Vec<(f64, f64, Option<f64>)> = (held.iter())
        .filter_map(|(c, h)| c.stick_slope.map(|k| (*h, k, c.k_lat)))
        .collect();
    if k_lat_free && !p.k_lat.is_finite() {
        let shared: Vec<(f64, f64)> = (slopes.iter())
            .filter(|s| s.2.is_none())
            .map(|s| (s.0.powf(-0.5), 1.0 / s.1))
            .collect();
        let stiffest = shared.iter().map(|s| 1.0 / s.1).fold(0.0, f64::max);
        let fitted = intercept(&shared).filter(|a| *a > 0.0).map(|a| 1.0 / a);
        p.k_lat = match fitted {
            Some(k) => k,
            None if stiffest > 0.0 => 3.0 * stiffest,
            None => p.k_lat,
        };
    }
    let mut g: Vec<f64> = (slopes.iter())
        .filter_map(|&(h, k_eff, own)| {
            let k_lat = own.unwrap_or(p.k_lat);
            let k_t = 1.0 / (1.0 / k_eff - 1.0 / k_lat);
            let g = k_t / (8.0 * (p.r_eff * h).sqrt());
            (g.is_finite() && g > 0.0).then_some(g)
        })
        .collect();
    if !g.is_empty() {
        p.g_eff = median(&mut g);
    }
}

/// The intercept a of the least-squares line y = a + b x through `xy`, where at least two
/// distinct x give one and the slope b is positive (a stiffness that grows with the load).
fn intercept(xy: &[(f64, f64)]) -> Option<f64> {
    if xy.len() < 2 {
        return None;
    }
    let n = xy.len() as f64;
    let (mx, my) = (
        xy.iter().map(|p| p.0).sum::<f64>() / n,
        xy.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = xy.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = xy.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx.is_nan() || sxx <= 1e-12 * mx * mx * n {
        return None;
    }
    let b = sxy / sxx;
    (b > 0.0).then_some(my - b * mx)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn clue(load: f64, friction: f64, stick_slope: Option<f64>) -> LateralClue {
        LateralClue {
            load,
            loading: true,
            friction,
            stick_slope,
            k_lat: None,
        }
    }

    /// µ = F_c/(F_N + F_L) and G_eff = k_T/(8 sqrt(R h)) on the loading branch; k_lat from
    /// the intercept of 1/k_eff against h^(−1/2) (exact for records made with the series law);
    /// F_L raised above the most tensile load.
    #[test]
    fn starts_from_the_loops() {
        let truth = Params::reference_case();
        let k_lat = 150.0;
        let clues: Vec<LateralClue> = [20e-9, 100e-9, 400e-9]
            .iter()
            .map(|&load| {
                let h = loading_overlap(&truth, load);
                let k_t = 8.0 * truth.g_eff * (truth.r_eff * h).sqrt();
                let k_eff = 1.0 / (1.0 / k_t + 1.0 / k_lat);
                clue(load, truth.mu * (load + truth.f_l), Some(k_eff))
            })
            .collect();
        let mut p = Params {
            k_lat: f64::INFINITY,
            w_adh: 0.0,
            ..truth
        };
        lateral_starts(&mut p, &clues, true);
        for (got, want) in [(p.mu, truth.mu), (p.g_eff, truth.g_eff), (p.k_lat, k_lat)] {
            assert!((got / want - 1.0).abs() < 1e-9, "{got} vs {want}");
        }
        let mut q = truth;
        lateral_starts(
            &mut q,
            &[clue(-8e-9, 1e-9, None), clue(10e-9, 4e-9, None)],
            false,
        );
        assert!((q.f_l - 12e-9).abs() < 1e-20, "{}", q.f_l);
    }
}
