//! The start of a fit of force curves with every range edge held (the coordinates in which
//! a curve's cost is smooth: at fixed edges no point changes side of a cut-off at h = −a_F0,
//! docs/model.md §4.3): Gauss–Newton steps on the exact Jacobian over the free parameters and
//! the baselines (each curve's nuisances but its edge), from the guess. At fixed a_F0 and
//! edges the model force is linear in E*, F_L and W (eqs. 1, 3, 4, 7–9) and in the baselines,
//! so the steps mostly solve for the contact point c = e + a_F0; where they end with no wall
//! in the residuals (none beyond [`WALL_FREE`]: a point on the wrong side of a range edge
//! misses by (F_L + F_d0)/4, dozens of σ) least squares starts there without the robust
//! pass, else the search starts from the guess as without it.

use crate::objective::Objective;

/// A start of a fit of force curves with the range edges held.
pub(crate) struct HeldEdgeStart {
    /// The start, in the objective's coordinates.
    pub u: Vec<f64>,
    /// Whether its residuals show no wall (none above [`WALL_FREE`]).
    pub wall_free: bool,
    /// Residual evaluations it took (trial points).
    pub evaluations: u64,
    /// Jacobian evaluations it took.
    pub jacobians: u64,
    /// Gauss–Newton steps it made (each a solve on one Jacobian): iterations of its start.
    pub steps: u64,
}

/// The largest |r| [σ] of a start with no wall: the jump at a range edge is dozens of σ; an
/// unlucky point of Gaussian noise in 10⁴ reaches about 4 σ.
const WALL_FREE: f64 = 8.0;

/// Gauss–Newton steps at most.
const STEPS: u64 = 8;

/// The relative cost reduction below which the steps stop.
const REDUCTION: f64 = 1e-3;

/// The start from the guess `u0`: at most `max_steps` (and [`STEPS`]) Gauss–Newton steps with
/// the edges held, each accepted where it lowers the cost (else halved, at most three times);
/// `None` where an experiment is not a force curve, a free parameter has bounds, or no step
/// was accepted.
pub(crate) fn held_edge_start(
    obj: &Objective,
    u0: &[f64],
    max_steps: u64,
) -> Option<HeldEdgeStart> {
    if obj.experiments.iter().any(|e| e.curve().is_none())
        || obj.set.free.iter().any(|f| f.bounds.is_some())
    {
        return None;
    }
    let mut cols: Vec<usize> = (0..obj.set.len()).collect();
    for k in 0..obj.experiments.len() {
        let (col, m) = obj.nuisance_columns(k);
        cols.extend(col + 1..col + m);
    }
    let n = obj.cols();
    let m = cols.len();
    let (mut r, mut jac) = obj.jacobian_rows(u0).ok()?;
    let mut u = u0.to_vec();
    let mut cost = 0.5 * r.iter().map(|x| x * x).sum::<f64>();
    let (mut evaluations, mut jacobians, mut accepted, mut steps) = (0, 1, 0, 0);
    let mut gram = Vec::new();
    while steps < max_steps.min(STEPS) {
        steps += 1;
        let jr = jac.normal_equations(None, Some(&r), &mut gram);
        // Unit-column scaling: the normal matrix's conditioning.
        let d: Vec<f64> = cols.iter().map(|&c| gram[c * n + c].sqrt()).collect();
        if d.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
            return None;
        }
        let a =
            nalgebra::DMatrix::from_fn(m, m, |i, j| gram[cols[i] * n + cols[j]] / (d[i] * d[j]));
        let g = nalgebra::DVector::from_fn(m, |i, _| -jr[cols[i]] / d[i]);
        let step = a.cholesky()?.solve(&g);
        let mut scale = 1.0;
        let mut next = None;
        for _ in 0..4 {
            let mut v = u.clone();
            for (i, &c) in cols.iter().enumerate() {
                v[c] += scale * step[i] / d[i];
            }
            evaluations += 1;
            if let Ok(rv) = obj.residuals(&v) {
                let cv = 0.5 * rv.iter().map(|x| x * x).sum::<f64>();
                if cv < cost {
                    next = Some((v, rv, cv));
                    break;
                }
            }
            scale *= 0.5;
        }
        let Some((v, rv, cv)) = next else { break };
        accepted += 1;
        let relative = (cost - cv) / cost;
        (u, r, cost) = (v, rv, cv);
        if relative < REDUCTION {
            break;
        }
        (r, jac) = obj.jacobian_rows(&u).ok()?;
        jacobians += 1;
    }
    (accepted > 0).then(|| HeldEdgeStart {
        wall_free: r.iter().all(|x| x.abs() <= WALL_FREE),
        u,
        evaluations,
        jacobians,
        steps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::Experiment;
    use crate::options::FitOptions;
    use crate::quantity::{Free, Quantity};
    use crate::solve::starts::initial_coordinates;
    use adhfit_afm::afm::{synthesize, SynthOptions};
    use adhfit_afm::io::Scenario;
    use adhfit_core::contact::Model;

    /// The 4 + 2-parameter AD2 fit of `adhfit bench` (`fit_2000_s`): a 2000-point curve of
    /// the reference contact to 1 µN with 2 nN of noise and offsets of 1 nm and 1 nN.
    fn objective() -> Objective {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../data/scenarios/paper_silica.toml"
        );
        let sc = Scenario::load(path.as_ref()).unwrap();
        let p = sc.scene(Model::AD2).unwrap().params;
        let opts = SynthOptions {
            max_load: 1e-6,
            noise: 2e-9,
            seed: 1,
            points: 1000,
            contact_offset: 1e-9,
            force_offset: 1e-9,
            ..SynthOptions::default()
        };
        let c = synthesize("c", &p, Model::AD2.normal, &opts).unwrap();
        let free = [Quantity::AF0, Quantity::FL, Quantity::KH, Quantity::EStar]
            .map(|quantity| Free {
                quantity,
                bounds: None,
            })
            .to_vec();
        Objective::from_scenario(&sc, Model::AD2, free, vec![Experiment::force_curve(c)]).unwrap()
    }

    fn cost(obj: &Objective, u: &[f64]) -> f64 {
        0.5 * obj.residuals(u).unwrap().iter().map(|r| r * r).sum::<f64>()
    }

    /// From the guess (E* and k_H 10–20 % off, the contact point some 60 pm): the edge
    /// coordinate is the guess's to the bit, the cost falls to within 1e-3 of the fit's
    /// minimum (from hundreds of times it), and no residual is a wall.
    #[test]
    fn the_held_edges_stay_and_the_contact_point_is_found() {
        let obj = objective();
        let u0 = initial_coordinates(&obj, &FitOptions::default());
        let s = held_edge_start(&obj, &u0, 200).unwrap();
        let (col, _) = obj.nuisance_columns(0);
        assert_eq!(s.u[col].to_bits(), u0[col].to_bits());
        let fitted = crate::solve::search(&obj, &FitOptions::default())
            .unwrap()
            .best;
        let (start, at_guess) = (cost(&obj, &s.u), cost(&obj, &u0));
        assert!(at_guess > 30.0 * start, "guess {at_guess}, start {start}");
        assert!(
            start >= fitted.cost && start < fitted.cost * (1.0 + 1e-3),
            "start {start}, fit {}",
            fitted.cost
        );
        assert!(s.wall_free);
        assert!(s.steps <= STEPS && s.jacobians <= s.steps && s.evaluations >= s.steps);
        // A limit of the steps is kept.
        assert_eq!(held_edge_start(&obj, &u0, 2).unwrap().steps, 2);
    }
}
