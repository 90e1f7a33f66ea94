//! Where the fit starts: the coordinates of the data-derived guess (with starting values a user
//! gives), and more starting points for a multi-start fit from a scrambled Halton scan.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::objective::Objective;
use crate::objective::{
    STAND_IN_MODULUS, START_ADHESION_DISTANCE, START_ADHESION_FORCE, START_HYSTERESIS_FACTOR,
};
use crate::options::FitOptions;
use crate::quantity::{Free, Quantity};
use crate::solve::guess::{guess, Guess};
use adhfit_core::contact::{jkr_work_of_adhesion, Params};
use adhfit_core::error::Result;

/// The coordinates of the initial guess (bounds respected). Each curve's range edge is put
/// where its retract shows the cut-off, when it does; see `start_coordinates`.
pub fn initial_coordinates(obj: &Objective, opts: &FitOptions) -> Vec<f64> {
    start_coordinates(obj, opts, true)
}

/// The coordinates of the guess, with the curves' range edges taken from the data
/// (`data_edge`, where the retract shows the jump-off) or from the contact point and the
/// starting a_F0. The two agree when the starting a_F0 matches the data; when it does not
/// (a user's start), the first keeps the edge and moves the contact point, the second the
/// opposite, and the fit tries both.
pub(crate) fn start_coordinates(obj: &Objective, opts: &FitOptions, data_edge: bool) -> Vec<f64> {
    start_coordinates_from(obj, opts, &guess(obj), data_edge)
}

/// [`start_coordinates`] from the guess `g` of `obj` (computed once per fit: it reads every
/// curve's features).
pub(crate) fn start_coordinates_from(
    obj: &Objective,
    opts: &FitOptions,
    g: &Guess,
    data_edge: bool,
) -> Vec<f64> {
    let mut u: Vec<f64> = obj
        .set
        .free
        .iter()
        .map(|f: &Free| {
            let x = start_value(obj, opts, &g.params, f.quantity)
                .unwrap_or_else(|| stand_in(&g.params, f.quantity));
            f.coordinate(x)
        })
        .collect();
    let a_f0 = obj.params(&u).a_f0;
    for (k, n) in g.nuisance.iter().enumerate() {
        let mut n = n.clone();
        match opts.nuisance.get(k) {
            // A given start (another fit's solution) is kept as it is.
            Some(given) if given.len() == n.len() => n.clone_from(given),
            _ => {
                if let (Some(c), Some(e), true) = (n.first_mut(), g.edges[k], data_edge) {
                    *c = e + a_f0;
                }
            }
        }
        u.extend(obj.nuisance_coordinates(k, &n, a_f0));
    }
    u
}

/// The start of `q`: the user's, else the guess's (`guessed`), else the description's, where it
/// is finite and > 0 (the fit works in ln q); `None` where none is (a value of 0 a scenario
/// holds, that the data show no feature of).
fn start_value(
    obj: &Objective,
    opts: &FitOptions,
    guessed: &Params<f64>,
    q: Quantity,
) -> Option<f64> {
    let ok = |x: f64| (x.is_finite() && x > 0.0).then_some(x);
    let given = opts.initial.iter().find(|(x, _)| *x == q).map(|g| g.1);
    given
        .and_then(ok)
        .or_else(|| ok(obj.set.value_of(guessed, q)))
        .or_else(|| ok(obj.set.value_of(&obj.set.base, q)))
}

/// Stand-in lateral stiffness [N/m] of lever and tip: the middle of the usual 10–1000 N/m of
/// AFM levers (the lateral records' stick slopes give the start where they can).
pub(crate) const STAND_IN_LATERAL_STIFFNESS: f64 = 100.0;

/// The stand-in start of a quantity that has no start ([`start_value`]): a_F0 1 nm
/// ([`START_ADHESION_DISTANCE`]), F_L 10 pN ([`START_ADHESION_FORCE`]), k_H 1
/// ([`START_HYSTERESIS_FACTOR`]), W = k_H a_F0 F_L with these, G_eff = 0.4 E*, µ = 0.3,
/// E* or E 1 TPa ([`STAND_IN_MODULUS`]), k_lat 100 N/m ([`STAND_IN_LATERAL_STIFFNESS`]),
/// w_adh = F_L/((3/2)π R).
pub(crate) fn stand_in(p: &Params<f64>, q: Quantity) -> f64 {
    let a = if p.a_f0 > 0.0 {
        p.a_f0
    } else {
        START_ADHESION_DISTANCE
    };
    let f = if p.f_l > 0.0 {
        p.f_l
    } else {
        START_ADHESION_FORCE
    };
    match q {
        Quantity::AF0 => START_ADHESION_DISTANCE,
        Quantity::FL => START_ADHESION_FORCE,
        Quantity::KH => START_HYSTERESIS_FACTOR,
        Quantity::W => START_HYSTERESIS_FACTOR * a * f,
        Quantity::GEff => 0.4 * p.e_star,
        Quantity::Mu => 0.3,
        Quantity::EStar | Quantity::E => STAND_IN_MODULUS,
        Quantity::KLat => STAND_IN_LATERAL_STIFFNESS,
        // JKR's largest adhesive force (3/2)π w R at that F_L.
        Quantity::WAdh => jkr_work_of_adhesion(f, p.r_eff),
    }
}

/// The free quantities that start from a [`stand_in`]: no starting value, no data feature,
/// and 0 (or no value) in the scenario or description.
pub(crate) fn stand_ins(obj: &Objective, opts: &FitOptions) -> Vec<Quantity> {
    stand_ins_from(obj, opts, &guess(obj))
}

/// [`stand_ins`] from the guess `g` of `obj`.
pub(crate) fn stand_ins_from(obj: &Objective, opts: &FitOptions, g: &Guess) -> Vec<Quantity> {
    (obj.set.free.iter())
        .map(|f| f.quantity)
        .filter(|&q| start_value(obj, opts, &g.params, q).is_none())
        .collect()
}

/// Points of the multi-start scan per requested start.
pub(crate) const SCAN_PER_START: usize = 64;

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
pub(crate) fn multistart(
    obj: &Objective,
    u0: &[f64],
    opts: &FitOptions,
) -> Result<(Vec<Vec<f64>>, u64)> {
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
