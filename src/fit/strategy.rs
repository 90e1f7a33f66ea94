//! The fitting strategy, from an [`Objective`] to its best [`Candidate`]: initial guesses,
//! (multi-start) Levenberg–Marquardt through argmin with exact dual-number Jacobians, a robust
//! (Cauchy) first pass where the data have walls, and edge moves; [`fit`] then hands the
//! candidate to `fit::assemble` for the report.

use std::time::Instant;

use argmin::core::observers::{Observe, ObserverMode};
use argmin::core::{
    Executor, IterState, Jacobian, Operator, OptimizationResult, State, TerminationReason, KV,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{Error, Result};
use crate::fit::assemble::assemble;
use crate::fit::experiment::dispatch;
use crate::fit::guess::guess;
use crate::fit::levenberg::{Exit, LevenbergMarquardt, Walls};
use crate::fit::objective::Objective;
use crate::fit::quantity::{Free, Quantity};
use crate::fit::report::{FitReport, FitWork};

/// How to run a fit.
#[derive(Clone, Debug, PartialEq)]
pub struct FitOptions {
    /// Iteration limit per start (default 200).
    pub max_iterations: u64,
    /// Number of starts (default 1): the first from the data-derived guess; the others are
    /// the lowest-cost points of a scrambled Halton scan of [`SCAN_PER_START`] points per start
    /// over the box within a factor 3 of the guess in every free parameter.
    pub starts: usize,
    /// Seed of the multi-start perturbations.
    pub seed: u64,
    /// Starting values [SI] that override the guess.
    pub initial: Vec<(Quantity, f64)>,
    /// Print each iteration (cost, damping) to stderr through an argmin observer.
    pub verbose: bool,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            max_iterations: 200,
            starts: 1,
            seed: 1,
            initial: Vec::new(),
            verbose: false,
        }
    }
}

/// The objective as argmin sees it; with `cauchy = Some(c)` the residuals are mapped to
/// `c sign(r) sqrt(ln(1 + (r/c)²))`, so that least squares on them minimises the Cauchy loss
/// Σ c² ln(1 + (r/c)²)/2 (as scipy's `least_squares(loss="cauchy")` does, without the
/// second-order correction).
struct Problem<'a> {
    obj: &'a Objective,
    cauchy: Option<f64>,
}

/// The robust pass works in the coordinates of the contact offsets c = e + a_F0 instead of the
/// range edges e: it has to move the edges across many points from a poor start, and with c
/// as the coordinate a change of a_F0 does that without moving the contact point.
/// `v` from `u`: each curve's edge coordinate plus a_F0 / L.
fn to_contact(obj: &Objective, u: &[f64]) -> Vec<f64> {
    shift_edges(obj, u, 1.0)
}

/// `u` from the contact coordinates `v` (the inverse of [`to_contact`]).
fn from_contact(obj: &Objective, v: &[f64]) -> Vec<f64> {
    shift_edges(obj, v, -1.0)
}

fn shift_edges(obj: &Objective, x: &[f64], sign: f64) -> Vec<f64> {
    let a = obj.params(x).a_f0;
    let mut out = x.to_vec();
    for k in 0..obj.experiments.len() {
        let (col, n) = obj.nuisance_columns(k);
        if n > 0 {
            out[col] += sign * a / obj.nuisance_scales(k)[0];
        }
    }
    out
}

/// The Jacobian with respect to the contact coordinates from that with respect to `u`:
/// ∂r/∂v_a = ∂r/∂u_a − Σ_k ∂r/∂e_k (da/du_a)/L_k for the a_F0 coordinate; others unchanged.
fn jacobian_in_contact(obj: &Objective, u: &[f64], jac: &mut [Vec<f64>]) {
    let Some(ia) = obj.set.position(Quantity::AF0) else {
        return;
    };
    let da = obj.set.free[ia].slope(u[ia]);
    let cols: Vec<(usize, f64)> = (0..obj.experiments.len())
        .filter_map(|k| {
            let (col, n) = obj.nuisance_columns(k);
            (n > 0).then(|| (col, da / obj.nuisance_scales(k)[0]))
        })
        .collect();
    for row in jac.iter_mut() {
        let extra: f64 = cols.iter().map(|&(c, f)| row[c] * f).sum();
        row[ia] -= extra;
    }
}

/// The Cauchy map of a residual and its derivative.
fn cauchy(r: f64, c: f64) -> (f64, f64) {
    let z = r / c;
    if z.abs() < 1e-6 {
        return (r, 1.0);
    }
    let l = (z * z).ln_1p().sqrt();
    (c * z.signum() * l, z.abs() / ((1.0 + z * z) * l))
}

impl Operator for Problem<'_> {
    type Param = Vec<f64>;
    type Output = Vec<f64>;
    fn apply(&self, v: &Vec<f64>) -> std::result::Result<Vec<f64>, argmin::core::Error> {
        let u = self.coordinates(v);
        let mut r = self.obj.residuals(&u)?;
        if let Some(c) = self.cauchy {
            r.iter_mut().for_each(|x| *x = cauchy(*x, c).0);
        }
        Ok(r)
    }
}

impl Problem<'_> {
    /// The objective's coordinates of the solver's `v` (contact coordinates in the robust pass).
    fn coordinates(&self, v: &[f64]) -> Vec<f64> {
        match self.cauchy {
            Some(_) => from_contact(self.obj, v),
            None => v.to_vec(),
        }
    }
}

/// The range edges of the curves: a least-squares step rejected for moving a retract point
/// across the cut-off (the model force jumps there) is retried with the edges kept between
/// the points they lie between (`Objective::edge_box`); otherwise the rejections drive the
/// damping up until the steps along the smooth directions are too small to go on. The Cauchy
/// pass has bounded jumps and needs no walls.
impl Walls for Problem<'_> {
    fn walls(&self, u: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
        self.cauchy.is_none().then(|| self.obj.edge_box(u))
    }
}

impl Jacobian for Problem<'_> {
    type Param = Vec<f64>;
    type Jacobian = Vec<Vec<f64>>;
    fn jacobian(&self, v: &Vec<f64>) -> std::result::Result<Vec<Vec<f64>>, argmin::core::Error> {
        let u = self.coordinates(v);
        let (r, mut jac) = self.obj.jacobian(&u)?;
        if self.cauchy.is_some() {
            jacobian_in_contact(self.obj, &u, &mut jac);
        }
        if let Some(c) = self.cauchy {
            for (x, row) in r.iter().zip(&mut jac) {
                let d = cauchy(*x, c).1;
                row.iter_mut().for_each(|v| *v *= d);
            }
        }
        Ok(jac)
    }
}

type LmState = IterState<Vec<f64>, Vec<f64>, Vec<Vec<f64>>, (), Vec<f64>, f64>;

/// Prints the progress of each iteration to stderr.
struct Progress;

impl Observe<LmState> for Progress {
    fn observe_iter(
        &mut self,
        s: &LmState,
        kv: &KV,
    ) -> std::result::Result<(), argmin::core::Error> {
        let lambda = kv
            .get("lambda")
            .and_then(|v| v.get_float())
            .map_or(String::new(), |l| format!(" λ {l:.2e}"));
        eprintln!(
            "iter {:>4}  cost {:.6e}{lambda}",
            s.get_iter(),
            s.get_cost()
        );
        Ok(())
    }
}

/// The coordinates of the initial guess (bounds respected). Each curve's range edge is put
/// where its retract shows the cut-off, when it does; see [`start_coordinates`].
pub fn initial_coordinates(obj: &Objective, opts: &FitOptions) -> Vec<f64> {
    start_coordinates(obj, opts, true)
}

/// The coordinates of the guess, with the curves' range edges taken from the data
/// (`data_edge`, where the retract shows the jump-off) or from the contact point and the
/// starting a_F0. The two agree when the starting a_F0 matches the data; when it does not
/// (a user's start), the first keeps the edge and moves the contact point, the second the
/// opposite, and the fit tries both.
fn start_coordinates(obj: &Objective, opts: &FitOptions, data_edge: bool) -> Vec<f64> {
    let g = guess(obj);
    let mut u: Vec<f64> = obj
        .set
        .free
        .iter()
        .map(|f: &Free| {
            let given = opts.initial.iter().find(|(q, _)| *q == f.quantity);
            let mut x = given.map_or_else(|| obj.set.value_of(&g.params, f.quantity), |g| g.1);
            if !(x.is_finite() && x > 0.0) {
                x = obj.set.value_of(&obj.set.base, f.quantity);
            }
            f.coordinate(x)
        })
        .collect();
    let a_f0 = obj.params(&u).a_f0;
    for (k, n) in g.nuisance.iter().enumerate() {
        let mut n = n.clone();
        if let (Some(c), Some(e), true) = (n.first_mut(), g.edges[k], data_edge) {
            *c = e + a_f0;
        }
        u.extend(obj.nuisance_coordinates(k, &n, a_f0));
    }
    u
}

/// Starting points that move a curve's range edge just across its point with the largest
/// residual (see [`Measurement::edge_move`](crate::fit::experiment::Measurement::edge_move)):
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

type Run<'a> = OptimizationResult<Problem<'a>, LevenbergMarquardt, LmState>;

/// One Levenberg–Marquardt run from `u`.
fn run<'a>(
    obj: &'a Objective,
    cauchy: Option<f64>,
    robust_done: bool,
    u: Vec<f64>,
    opts: &FitOptions,
) -> std::result::Result<Run<'a>, argmin::core::Error> {
    // The robust pass only has to reach the basin: loose tolerances; least squares polishes.
    // A relative cost change of ftol = 1e-10 leaves the parameters within about
    // sqrt(2 ftol cost) ≈ 1e-3 standard errors of the optimum for n ≈ 10⁴ points.
    let lm = match cauchy {
        Some(_) => LevenbergMarquardt::new()
            .with_ftol(1e-4)
            .with_xtol(1e-6)
            .with_gtol(1e-4),
        None if robust_done => LevenbergMarquardt::new().with_ftol(1e-10).with_lambda(1e-7),
        None => LevenbergMarquardt::new().with_ftol(1e-10),
    };
    let u = match cauchy {
        Some(_) => to_contact(obj, &u),
        None => u,
    };
    let mut ex = Executor::new(Problem { obj, cauchy }, lm)
        .configure(|s| s.param(u).max_iters(opts.max_iterations));
    if opts.verbose {
        ex = ex.add_observer(Progress, ObserverMode::Always);
    }
    ex.run()
}

/// Adds a run's iterations and evaluation counts.
fn count(res: &Run<'_>, iters: &mut u64, n_cost: &mut u64, n_jac: &mut u64) {
    let counts = &res.problem().counts;
    *n_cost += counts.get("operator_count").copied().unwrap_or(0);
    *n_jac += counts.get("jacobian_count").copied().unwrap_or(0);
    *iters += res.state().get_iter();
}

/// Points of the multi-start scan per requested start.
pub const SCAN_PER_START: usize = 64;

/// Radical inverse of `i` in base `b` (the Halton sequence).
fn radical_inverse(mut i: u64, b: u64) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while i > 0 {
        f /= b as f64;
        r += f * (i % b) as f64;
        i /= b;
    }
    r
}

/// Starting points: `u0`, then the best of a scan of the factor-3 box around it (physical
/// coordinates only; nuisance parameters keep their data-derived values). Also returns the
/// number of cost evaluations the scan took.
fn multistart(obj: &Objective, u0: &[f64], opts: &FitOptions) -> Result<(Vec<Vec<f64>>, u64)> {
    let n = opts.starts.max(1);
    if n == 1 {
        return Ok((vec![u0.to_vec()], 0));
    }
    const PRIMES: [u64; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];
    let np = obj.set.len();
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    // Cranley–Patterson rotation of the Halton points by a seeded random shift.
    let shift: Vec<f64> = (0..np).map(|_| rng.random::<f64>()).collect();
    let width = 3f64.ln();
    let mut scored: Vec<(f64, Vec<f64>)> = Vec::new();
    let mut evals = 0;
    for i in 1..=(SCAN_PER_START * n) as u64 {
        let mut u = u0.to_vec();
        for j in 0..np {
            let q = (radical_inverse(i, PRIMES[j % PRIMES.len()]) + shift[j]).fract();
            u[j] += width * (2.0 * q - 1.0);
        }
        evals += 1;
        if let Ok(r) = obj.residuals(&u) {
            let c: f64 = r.iter().map(|x| x * x).sum();
            if c.is_finite() {
                scored.push((c, u));
            }
        }
    }
    scored.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = vec![u0.to_vec()];
    out.extend(scored.into_iter().take(n - 1).map(|s| s.1));
    Ok((out, evals))
}

/// The best point a run (or a series of runs) reached.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    /// Cost ½ Σ r² of the solver's residuals (the least-squares pass: plain residuals).
    pub cost: f64,
    /// Coordinates of the point.
    pub u: Vec<f64>,
    /// Why the run that reached it stopped.
    pub reason: String,
    /// Whether that run met a convergence test.
    pub converged: bool,
}

/// What the search found, and the work it took.
#[derive(Clone, Debug)]
pub struct Search {
    /// The lowest-cost point.
    pub best: Candidate,
    /// The coordinates of the initial guess.
    pub u0: Vec<f64>,
    /// Iterations, evaluations and starts so far (wall time not yet set).
    pub work: FitWork,
}

/// The candidate of a finished run, where it reached a finite cost. `limit`: the iteration
/// limit, named in the reason when it stopped the run (the starts' runs; the edge moves report
/// argmin's text).
fn candidate(res: &Run<'_>, limit: Option<u64>) -> Option<Candidate> {
    let st = res.state();
    let reason = st.get_termination_reason();
    let converged = res.solver().exit().is_some_and(Exit::is_converged);
    let reason = reason.map_or("stopped".to_string(), |r| match (r, limit) {
        (TerminationReason::MaxItersReached, Some(n)) => format!("iteration limit {n} reached"),
        (r, _) => r.text().to_string(),
    });
    let u = match limit {
        Some(_) => st.get_best_param().or(st.get_param()),
        None => st.get_best_param(),
    }?;
    let cost = st.get_best_cost();
    cost.is_finite().then(|| Candidate {
        cost,
        u: u.clone(),
        reason,
        converged,
    })
}

/// Searches the minimum of `obj`: from the guess (and more starts if asked) a robust pass when
/// the data have walls (force curves), then least squares; the lowest cost is kept and
/// improved by edge moves.
pub fn search(obj: &Objective, opts: &FitOptions) -> Result<Search> {
    let u0 = initial_coordinates(obj, opts);
    let mut starts = multistart(obj, &u0, opts)?;
    let by_contact = start_coordinates(obj, opts, false);
    if by_contact
        .iter()
        .zip(&u0)
        .any(|(a, b)| (a - b).abs() > 1e-9 * (1.0 + b.abs()))
    {
        starts.0.insert(1, by_contact);
    }
    let mut best: Option<Candidate> = None;
    let (mut iters, mut n_cost, mut n_jac) = (0, starts.1, 0);
    let n_starts = starts.0.len();
    let mut last_error = None;
    // Force curves make the cost jump where a point crosses the range edge (the cut-off of
    // MODEL.md §3; on the retract by (F_L + F_d0)/4, often dozens of σ). Least squares then
    // stalls against such a wall far from the optimum, so a first pass uses the Cauchy loss
    // (bounded jumps), and the least-squares pass starts where it ends.
    let walled = obj
        .experiments
        .iter()
        .any(|e| dispatch!(&e.kind, m => m.has_walls()));
    for mut u in starts.0 {
        let mut robust = false;
        if walled {
            match run(obj, Some(ROBUST_SCALE), false, u.clone(), opts) {
                Ok(res) => {
                    count(&res, &mut iters, &mut n_cost, &mut n_jac);
                    if let Some(p) = res.state().get_best_param() {
                        u = from_contact(obj, p);
                        robust = true;
                    }
                }
                Err(e) => last_error = Some(e.to_string()),
            }
        }
        let res = match run(obj, None, robust, u, opts) {
            Ok(res) => res,
            Err(e) => {
                last_error = Some(e.to_string());
                continue;
            }
        };
        count(&res, &mut iters, &mut n_cost, &mut n_jac);
        if let Some(c) = candidate(&res, Some(opts.max_iterations)) {
            if best.as_ref().is_none_or(|b| c.cost < b.cost) {
                best = Some(c);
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
            let Ok(res) = run(obj, None, true, cand, opts) else {
                continue;
            };
            count(&res, &mut iters, &mut n_cost, &mut n_jac);
            if let Some(c) = candidate(&res, None) {
                if c.cost < b.cost * (1.0 - 1e-9) {
                    *b = c;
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
        u0,
        work: FitWork {
            iterations: iters,
            cost_evaluations: n_cost,
            gradient_evaluations: n_jac,
            wall_time_s: 0.0,
            starts: n_starts,
        },
    })
}

/// Fits `obj`: runs Levenberg–Marquardt from the guess (and more starts if asked), keeps the
/// lowest cost, and reports values, errors, correlations, warnings and the work it took.
pub fn fit(obj: &Objective, opts: &FitOptions) -> Result<FitReport> {
    let clock = Instant::now();
    let found = search(obj, opts)?;
    let mut report = assemble(obj, found)?;
    report.effort.wall_time_s = clock.elapsed().as_secs_f64();
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::afm::synth::{synthesize, SynthOptions};
    use crate::fit::experiment::Experiment;
    use crate::fit::quantity::Free;
    use crate::io::scenario::Scenario;

    /// The robust pass's contact coordinates: the round trip is the identity and the
    /// transformed Jacobian equals central differences of the residuals in those coordinates.
    #[test]
    fn contact_coordinates_and_their_jacobian() {
        let sc = Scenario::load("data/scenarios/paper_silica.toml".as_ref()).unwrap();
        let p = sc.scene(crate::contact::model::Model::AD2).unwrap().params;
        let opts = SynthOptions {
            max_load: 1e-6,
            points: 200,
            contact_offset: 0.5e-9,
            ..SynthOptions::default()
        };
        let c = synthesize("c", &p, crate::contact::model::Model::AD2.normal, &opts).unwrap();
        let free = [Quantity::AF0, Quantity::FL, Quantity::EStar]
            .map(|quantity| Free {
                quantity,
                bounds: None,
            })
            .to_vec();
        let obj = Objective::from_scenario(
            &sc,
            crate::contact::model::Model::AD2,
            free,
            vec![Experiment::force_curve(c)],
        )
        .unwrap();
        let u = initial_coordinates(&obj, &FitOptions::default());
        let v = to_contact(&obj, &u);
        for (a, b) in from_contact(&obj, &v).iter().zip(&u) {
            assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0));
        }
        let (_, mut jac) = obj.jacobian(&u).unwrap();
        jacobian_in_contact(&obj, &u, &mut jac);
        let h = 1e-6;
        for j in 0..v.len() {
            let (mut a, mut b) = (v.clone(), v.clone());
            a[j] += h;
            b[j] -= h;
            let ra = obj.residuals(&from_contact(&obj, &a)).unwrap();
            let rb = obj.residuals(&from_contact(&obj, &b)).unwrap();
            let scale = jac.iter().map(|r| r[j].abs()).fold(0.0, f64::max);
            // Rows whose point is near a kink of the law are skipped by the largest-error
            // measure: compare the median error, which the smooth majority sets.
            let mut err: Vec<f64> = (0..ra.len())
                .map(|i| ((ra[i] - rb[i]) / (2.0 * h) - jac[i][j]).abs() / scale)
                .collect();
            err.sort_by(f64::total_cmp);
            assert!(
                err[err.len() / 2] < 1e-6,
                "column {j}: median error {}",
                err[err.len() / 2]
            );
        }
    }
}
