//! The search, from an [`Objective`] to its best [`Candidate`]: from each start
//! (`solve::starts`) a robust (Cauchy) pass where the data have walls (unless Gauss–Newton
//! steps with the range edges held take the first start to residuals with no wall,
//! `solve::profile::held_edge_start`), then least squares
//! (`solve::problem`, Levenberg–Marquardt with exact dual-number Jacobians); the lowest cost is
//! improved by edge moves. It knows nothing of reports: `run::fit` hands its result to
//! `report::assemble`.

use argmin::core::{State, TerminationReason};

use crate::experiment::dispatch;
use crate::objective::{Objective, Rows};
use crate::quantity::Quantity;
use crate::solve::candidate::FitWork;
use crate::solve::candidate::{Candidate, Search};
use crate::solve::guess::{guess, Guess};
use crate::solve::levenberg::Exit;
use crate::solve::problem::{count, from_contact, run, Run};
use crate::solve::profile;
use crate::solve::starts::{multistart, stand_ins_from, start_coordinates_from};
use adhfit_core::error::{Error, Result};

use crate::options::FitOptions;

/// Starting points that move a curve's range edge just across its point with the largest
/// residual (see [`Measurement::edge_move`](crate::experiment::Measurement::edge_move)):
/// the edge coordinate, with the contact point following, and when a_F0 is free also a_F0
/// instead, with the contact point kept.
fn edge_moves(obj: &Objective, u: &[f64]) -> Vec<Vec<f64>> {
    let Ok(r) = obj.residuals(u) else {
        return vec![];
    };
    let p = obj.params(u);
    let i_a = obj.set.position(Quantity::AF0);
    let mut out = Vec::new();
    for (k, e) in obj.experiments.iter().enumerate() {
        let (col, n) = obj.nuisance_columns(k);
        if n == 0 {
            continue;
        }
        let c = obj.nuisance_values(k, u)[0];
        let rk = &r[obj.rows_of(k)];
        let Some(mid) = dispatch!(&e.kind, m => m.edge_move(rk, obj.selected(k), c, p.a_f0)) else {
            continue;
        };
        // The edge's new data position e = c + m (m the model midpoint): the edge coordinate
        // moves, with a_F0 kept (the contact point moves) or, when a_F0 is free, with
        // a_F0 = −m (the contact point stays).
        let scale = obj.nuisance_scales(k)[0];
        let mut v = u.to_vec();
        v[col] = (c + mid) / scale;
        out.push(v.clone());
        if let (Some(j), true) = (i_a, mid < 0.0) {
            v[j] = obj.set.free[j].coordinate(-mid);
            out.push(v);
        }
    }
    out
}

/// Scale [σ] of the Cauchy loss of the first pass.
const ROBUST_SCALE: f64 = 3.0;

/// The candidate of a finished least-squares run, where it reached a finite cost. `limit`:
/// the iteration limit per start, named in the reason when it stopped the run; `left`: the
/// iterations of it still left after this run.
fn candidate(res: &Run<'_>, limit: u64, left: u64) -> Option<Candidate> {
    let st = res.state();
    let reason = st.get_termination_reason();
    let converged = res.solver().exit().is_some_and(Exit::is_converged);
    let reason = reason.map_or("stopped".to_string(), |r| match r {
        TerminationReason::MaxItersReached => format!(
            "iteration limit {limit} reached (per start, over the held-edge steps or robust \
             pass, least squares and edge moves)"
        ),
        r => r.text().to_string(),
    });
    let u = st.get_best_param().or(st.get_param())?;
    let cost = st.get_best_cost();
    cost.is_finite().then(|| Candidate {
        cost,
        u: u.clone(),
        reason,
        converged,
        iterations_left: left,
    })
}

/// Searches the minimum of `obj`: from the guess (and more starts if asked) a robust pass when
/// the data have walls (force curves), then least squares; the lowest cost is kept and
/// improved by edge moves. `opts.max_iterations` limits the iterations of each start over
/// all of its passes (the edge moves spend what the best start left).
pub(crate) fn search(obj: &Objective, opts: &FitOptions) -> Result<Search> {
    let g = guess(obj);
    let u0 = start_coordinates_from(obj, opts, &g, true);
    // A Hertz fit of one curve: its profiled minimum (`solve::profile`), where the full
    // gradient vanishes the result, else the start of least squares (no robust pass: the
    // Hertz force has no cut-off wall).
    if let Some(p) = profile::hertz_start(obj, opts, &u0) {
        let stand_ins = stand_ins_from(obj, opts, &g);
        let Some(at_best) = p.stationary else {
            let starts = (vec![p.u], p.evaluations);
            let found = passes(obj, opts, starts, u0, stand_ins, Before::Nothing)?;
            return Ok(with_estimates(found, obj, &g));
        };
        return Ok(Search {
            best: Candidate {
                cost: p.cost,
                u: p.u,
                reason: "converged: the minimum over the contact point with the modulus and \
                         baseline in closed form (variable projection), where the full \
                         problem's Gauss–Newton step would lower the cost by less than ftol"
                    .into(),
                converged: true,
                iterations_left: opts.max_iterations.saturating_sub(p.steps),
            },
            u0,
            work: FitWork {
                iterations: p.steps,
                cost_evaluations: p.evaluations,
                gradient_evaluations: 1,
                wall_time_s: 0.0,
                starts: 1,
                max_iterations: opts.max_iterations,
            },
            stand_ins,
            jacobian: Some(at_best),
            estimates: estimates(obj, &g),
        });
    }
    let mut starts = multistart(obj, &u0, opts)?;
    let by_contact = start_coordinates_from(obj, opts, &g, false);
    if by_contact
        .iter()
        .zip(&u0)
        .any(|(a, b)| (a - b).abs() > 1e-9 * (1.0 + b.abs()))
    {
        starts.0.insert(1, by_contact);
    }
    // Every curve's range edge seen in its data, where the first start puts it.
    let edges_seen = opts.nuisance.is_empty() && g.edges.iter().all(Option::is_some);
    let found = search_from(
        obj,
        opts,
        starts,
        u0,
        stand_ins_from(obj, opts, &g),
        edges_seen,
    )?;
    Ok(with_estimates(found, obj, &g))
}

/// Per experiment, the contact point [m, data coordinates] guess `g` started each force curve
/// from (see [`Search::estimates`]): where the curve's noise is known, the estimate the report
/// would make again at the same noise.
fn estimates(obj: &Objective, g: &Guess) -> Vec<Option<f64>> {
    (0..obj.experiments.len())
        .map(|k| {
            obj.experiments[k].curve()?;
            obj.curve_sigma[k]?;
            g.nuisance[k].first().copied()
        })
        .collect()
}

/// `found` with the guess's contact points ([`estimates`]).
fn with_estimates(found: Search, obj: &Objective, g: &Guess) -> Search {
    Search {
        estimates: estimates(obj, g),
        ..found
    }
}

/// [`search`] from the given starting points (with the cost evaluations it took to find
/// them), reporting `u0` as the start of the fit and `stand_ins` as the quantities that
/// started from a stand-in: the passes of every start, then the edge moves from the best.
/// `edges_seen`: the first start has every curve's range edge where its data show it.
pub(crate) fn search_from(
    obj: &Objective,
    opts: &FitOptions,
    starts: (Vec<Vec<f64>>, u64),
    u0: Vec<f64>,
    stand_ins: Vec<Quantity>,
    edges_seen: bool,
) -> Result<Search> {
    // Force curves make the cost jump where a point crosses the range edge (the cut-off of
    // docs/model.md §4; on the retract by (F_L + F_d0)/4, often dozens of σ). Least squares then
    // stalls against such a wall far from the optimum, so a first pass uses the Cauchy loss
    // (bounded jumps), and the least-squares pass starts where it ends; where the data show
    // every edge and the first start has them there, Gauss–Newton steps with the edges held
    // find the contact points instead (and least squares goes on where they leave no wall).
    let walled = obj
        .experiments
        .iter()
        .any(|e| dispatch!(&e.kind, m => m.has_walls()));
    let before = match (walled, edges_seen) {
        (false, _) => Before::Nothing,
        (true, false) => Before::Robust,
        (true, true) => Before::HeldEdgesOrRobust,
    };
    passes(obj, opts, starts, u0, stand_ins, before)
}

/// What each start's least squares comes after.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Before {
    /// Nothing: the data have no walls.
    Nothing,
    /// The robust pass.
    Robust,
    /// For the first start, Gauss–Newton steps with the range edges held
    /// (`profile::held_edge_start`), where their residuals show no wall; else, and for the
    /// other starts, the robust pass.
    HeldEdgesOrRobust,
}

/// The passes of every start (a robust pass first where `walled`, but not after a first
/// start's held-edge steps that leave no wall), then the edge moves from the best.
fn passes(
    obj: &Objective,
    opts: &FitOptions,
    starts: (Vec<Vec<f64>>, u64),
    u0: Vec<f64>,
    stand_ins: Vec<Quantity>,
    before: Before,
) -> Result<Search> {
    let mut best: Option<Candidate> = None;
    let mut at_best = None;
    let (mut iters, mut n_cost, mut n_jac) = (0, starts.1, 0);
    let n_starts = starts.0.len();
    let mut last_error = None;
    let limit = opts.max_iterations;
    for (i, mut u) in starts.0.into_iter().enumerate() {
        let mut robust = false;
        let mut left = limit;
        // The first start's held-edge steps ([`held_start`]) may replace the robust pass.
        let held = before == Before::HeldEdgesOrRobust
            && i == 0
            && held_start(
                obj,
                &mut u,
                &mut left,
                [&mut iters, &mut n_cost, &mut n_jac],
            );
        if before != Before::Nothing && !held {
            match run(obj, Some(ROBUST_SCALE), false, u.clone(), left, opts) {
                Ok(res) => {
                    left = left.saturating_sub(res.state().get_iter());
                    count(&res, &mut iters, &mut n_cost, &mut n_jac);
                    if let Some(p) = res.state().get_best_param() {
                        u = from_contact(obj, p);
                        robust = true;
                    }
                }
                Err(e) => last_error = Some(e.to_string()),
            }
        }
        let mut res = match run(obj, None, robust || held, u, left, opts) {
            Ok(res) => res,
            Err(e) => {
                last_error = Some(e.to_string());
                continue;
            }
        };
        left = left.saturating_sub(res.state().get_iter());
        count(&res, &mut iters, &mut n_cost, &mut n_jac);
        if let Some(c) = candidate(&res, limit, left) {
            if best.as_ref().is_none_or(|b| c.cost < b.cost) {
                best = Some(c);
                at_best = final_jacobian(&mut res);
            }
        }
    }
    // The cut-off at h = −a_F0 can leave a point on the wrong side of it, where its residual
    // is (F_L + F_d0)/4, dozens of σ, and no gradient says so: try the moves that put such a
    // point across the edge and keep what lowers the cost.
    for _ in 0..3 {
        let Some(b) = best.as_mut() else { break };
        let mut improved = false;
        for cand in edge_moves(obj, &b.u) {
            if b.iterations_left == 0 {
                break;
            }
            let Ok(mut res) = run(obj, None, true, cand, b.iterations_left, opts) else {
                continue;
            };
            count(&res, &mut iters, &mut n_cost, &mut n_jac);
            let left = b.iterations_left.saturating_sub(res.state().get_iter());
            b.iterations_left = left;
            if let Some(c) = candidate(&res, limit, left) {
                if c.cost < b.cost * (1.0 - 1e-9) {
                    *b = c;
                    at_best = final_jacobian(&mut res);
                    improved = true;
                }
            }
        }
        if !improved {
            break;
        }
    }
    let Some(best) = best else {
        return Err(Error::Fit(format!(
            "no start gave a finite cost{}",
            last_error.map_or(String::new(), |e| format!(": {e}"))
        )));
    };
    Ok(Search {
        best,
        stand_ins,
        u0,
        work: FitWork {
            iterations: iters,
            cost_evaluations: n_cost,
            gradient_evaluations: n_jac,
            wall_time_s: 0.0,
            starts: n_starts,
            max_iterations: limit,
        },
        jacobian: at_best,
        estimates: Vec::new(),
    })
}

/// The first start's Gauss–Newton steps with the range edges held, within the `left`
/// iterations (`profile::held_edge_start`; its steps are iterations of the start): their
/// steps, cost and Jacobian evaluations added to `work` (iterations, cost and Jacobian
/// evaluations) and the steps taken from `left`; where they leave no wall in the residuals,
/// `u` moved to where they end, for least squares to go on from without the robust pass
/// (`true`).
fn held_start(obj: &Objective, u: &mut Vec<f64>, left: &mut u64, work: [&mut u64; 3]) -> bool {
    if *left == 0 {
        return false;
    }
    let Some(s) = profile::held_edge_start(obj, u, *left) else {
        return false;
    };
    let [iters, n_cost, n_jac] = work;
    *iters += s.steps;
    *n_cost += s.evaluations;
    *n_jac += s.jacobians;
    *left = left.saturating_sub(s.steps);
    if s.wall_free {
        *u = s.u;
    }
    s.wall_free
}

/// The residuals and Jacobian of a finished least-squares run at its final point, which is its
/// best (every accepted step lowers the cost; the solver's state holds both there): the
/// report's covariance takes them instead of evaluating them again.
fn final_jacobian(res: &mut Run<'_>) -> Option<(Vec<f64>, Rows)> {
    let st = &mut res.state;
    let same = st.best_param.is_some() && st.best_param == st.param;
    let (r, jac) = (st.residuals.take()?, st.jacobian.take()?);
    same.then_some((r, jac))
}
