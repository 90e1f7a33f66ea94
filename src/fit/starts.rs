//! Where the fit starts: the coordinates of the data-derived guess (with starting values a user
//! gives), and more starting points for a multi-start fit from a scrambled Halton scan.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::Result;
use crate::fit::guess::guess;
use crate::fit::objective::Objective;
use crate::fit::options::FitOptions;
use crate::fit::quantity::Free;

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
