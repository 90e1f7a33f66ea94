//! The critical sticking velocity (docs/model.md §3, eq. 5): the normal impact speed at which the
//! escape margin of the first contact ([`escape_margin`](crate::impact::margin)) changes sign,
//! found by safeguarded Newton with the exact derivative a dual-number impact gives.
//!
//! The margin g is an energy that is linear in the kinetic energy ½ m_eff v_N0² (the normal
//! motion up to the verdict is conservative: g = ½ m_eff v_N0² + U_app(h0) − W), so Newton
//! steps in v_N0² and lands on the root in one step up to the integration error; the next
//! impact confirms it. Every impact narrows a bracket [lo, hi] of stuck and rebound speeds,
//! and a Newton step that leaves the bracket, or one that did not halve |g|, is replaced by
//! bisection inside it (by doubling while no rebound has been seen). Bisection is thus the
//! fallback of the one search, never a separate path.

use crate::error::{Error, Result, SimulationFailure};
use crate::impact::margin::{escape_margin_slope, MarginSlope};
use crate::impact::scene::{Scene, Start};
use crate::impact::{integrate, Options, Status};
use serde::Serialize;

/// Impacts a search may simulate before it gives up: room for 60 doublings and a bisection
/// over the whole f64 mantissa, far beyond the handful Newton needs.
const MAX_SIMULATIONS: u32 = 200;

/// Result of a critical-velocity search.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Critical {
    /// Threshold found on simulated impacts [m/s] (0: the model never sticks).
    pub simulated: f64,
    /// Closed form sqrt(2W/m_eff) [m/s] (0 for a non-dissipative model).
    pub closed_form: f64,
    /// Impacts simulated (a dual-number impact, which gives the margin and its derivative,
    /// counts as one).
    pub simulations: u32,
}

/// The speeds seen so far on either side of the threshold.
#[derive(Clone, Copy, Debug)]
struct Bracket {
    /// Fastest stuck speed [m/s] (0 before any: at rest the particle cannot gain the W it
    /// would lose).
    lo: f64,
    /// Slowest rebound speed [m/s], `None` before any.
    hi: Option<f64>,
}

impl Bracket {
    /// Records the verdict of an impact at `v` with margin `g` [J].
    fn record(&mut self, v: f64, g: f64) {
        if g > 0.0 {
            self.hi = Some(self.hi.map_or(v, |h| h.min(v)));
        } else {
            self.lo = self.lo.max(v);
        }
    }

    /// Whether `x` lies inside (the ends included: a Newton step of zero lands on one); without a rebound speed, below 16 `v` (before a
    /// rebound has been seen a Newton step may not raise the kinetic energy more than 256-fold:
    /// a vanishing slope would otherwise send the search to absurd speeds).
    fn admits(&self, x: f64, v: f64) -> bool {
        x >= self.lo && x <= self.hi.unwrap_or(16.0 * v)
    }

    /// The next speed when Newton is not taken: the midpoint, or twice `v` without a rebound.
    fn fallback(&self, v: f64) -> f64 {
        self.hi.map_or(2.0 * v, |h| 0.5 * (self.lo + h))
    }

    /// Whether the bracket is narrower than `rel_tol` of its upper end.
    fn closed(&self, rel_tol: f64) -> bool {
        self.hi.is_some_and(|h| h - self.lo <= rel_tol * h)
    }
}

/// The Newton iterate from `v` [m/s] with margin and slope `m`, stepping in v² (in which the
/// margin is linear): v'² = v² − 2 v g / g'. `None` where the slope is not positive and
/// finite or the step would cross v = 0.
fn newton(v: f64, m: &MarginSlope) -> Option<f64> {
    if !(m.d_energy_dv > 0.0 && m.d_energy_dv.is_finite() && m.energy.is_finite()) {
        return None;
    }
    let v2 = v * v - 2.0 * v * m.energy / m.d_energy_dv;
    (v2 > 0.0).then(|| v2.sqrt())
}

/// Finds the normal impact velocity (other start values as in `start`) between stuck and
/// rebound by safeguarded Newton on the escape margin, from the closed form sqrt(2W/m_eff)
/// (see the module doc). Stops when a Newton step is below `rel_tol` of the speed, or when
/// the bracket is narrower than `rel_tol` of its upper end. Each impact runs only until its
/// outcome is decided (the energy verdict at the first maximum overlap).
///
/// A non-dissipative model (AnD, or W = 0) never sticks: one slow impact confirms it and the
/// result is 0.
///
/// Errors: `rel_tol` outside (0, 0.1); a failed impact or a non-finite margin; no rebound found
/// up to 2^60 times the closed form, or no convergence within 200 impacts.
pub fn critical_velocity(
    scene: &Scene<f64>,
    start: &Start<f64>,
    opts: &Options,
    rel_tol: f64,
) -> Result<Critical> {
    if !(rel_tol > 0.0 && rel_tol < 0.1) {
        return Err(Error::setting(
            "rel_tol",
            format!("must be in (0, 0.1) (got {rel_tol})"),
        ));
    }
    let mut o = *opts;
    o.stop_at_verdict = true;
    let p = &scene.params;
    if !(scene.model.dissipative() && p.w > 0.0) {
        // Without hysteresis the normal motion is conservative: every impact from the range
        // edge rebounds. Confirm with one slow impact instead of searching into round-off.
        let scale = (p.f_l * p.a_f0 / p.m_eff).sqrt().max(1e-3);
        let s = Start {
            v_n: 1e-3 * scale,
            ..*start
        };
        if integrate(scene, &s, &o, &mut ())?.status == Status::Stuck {
            return Err(search(
                "a non-dissipative impact was found stuck: the tolerance is too loose".into(),
            ));
        }
        return Ok(Critical {
            simulated: 0.0,
            closed_form: 0.0,
            simulations: 1,
        });
    }
    let closed_form = p.critical_velocity();
    let root = find_root(closed_form, rel_tol, |v| {
        escape_margin_slope(scene, start, v, &o)
    })?;
    Ok(Critical {
        simulated: root.v,
        closed_form,
        simulations: root.evaluations,
    })
}

/// A sign change of the margin.
#[derive(Clone, Copy, Debug)]
struct Root {
    /// Where [m/s].
    v: f64,
    /// Margins evaluated (impacts simulated).
    evaluations: u32,
}

/// The safeguarded Newton search of [`critical_velocity`] from `v0` > 0 [m/s] on a margin
/// `eval` (energy and its slope at a speed) that is ≤ 0 at 0 and increases through its root.
fn find_root(
    v0: f64,
    rel_tol: f64,
    mut eval: impl FnMut(f64) -> Result<MarginSlope>,
) -> Result<Root> {
    let mut bracket = Bracket { lo: 0.0, hi: None };
    let mut v = v0;
    // |g| at the last evaluation if the step from it was Newton's.
    let mut after_newton: Option<f64> = None;
    for evaluations in 1..=MAX_SIMULATIONS {
        let m = eval(v)?;
        if !m.energy.is_finite() {
            return Err(search(format!(
                "the escape margin at v_N0 = {v} m/s is not finite ({})",
                m.energy
            )));
        }
        bracket.record(v, m.energy);
        if m.energy == 0.0 {
            return Ok(Root { v, evaluations });
        }
        let stalled = after_newton.is_some_and(|g| m.energy.abs() > 0.5 * g);
        let step = newton(v, &m).filter(|&x| bracket.admits(x, v));
        if let Some(x) = step {
            if (x - v).abs() <= rel_tol * x {
                return Ok(Root { v: x, evaluations });
            }
        }
        if bracket.closed(rel_tol) {
            let v = step.unwrap_or_else(|| bracket.fallback(v));
            return Ok(Root { v, evaluations });
        }
        let next = match step {
            Some(x) if !stalled => {
                after_newton = Some(m.energy.abs());
                x
            }
            _ => {
                after_newton = None;
                bracket.fallback(v)
            }
        };
        if bracket.hi.is_none() && next > 2f64.powi(60) * v0 {
            return Err(search(
                "no rebounding impact velocity found up to 2^60 times the closed form".into(),
            ));
        }
        v = next;
    }
    Err(search(format!(
        "the critical velocity did not converge to {rel_tol:e} relative in \
         {MAX_SIMULATIONS} impacts"
    )))
}

fn search(reason: String) -> Error {
    Error::Simulation(SimulationFailure::Search(reason))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::impact::outcome::Work;
    use approx::assert_relative_eq;

    fn slope(energy: f64, d_energy_dv: f64) -> MarginSlope {
        MarginSlope {
            energy,
            d_energy_dv,
            status: Status::Stuck,
            effort: Work::default(),
        }
    }

    #[test]
    fn newton_in_v_squared_is_exact_for_a_kinetic_energy_margin() {
        // g = ½ m v² − W has its root at sqrt(2W/m) from any v > 0.
        let (m, w) = (2.0, 3.0);
        for v in [0.1, 1.0, 10.0] {
            let x = newton(v, &slope(0.5 * m * v * v - w, m * v)).unwrap();
            assert!((x - (2.0 * w / m).sqrt()).abs() <= 1e-14 * x);
        }
        assert!(newton(1.0, &slope(-1.0, 0.0)).is_none());
        assert!(newton(1.0, &slope(-1.0, f64::NAN)).is_none());
        // A step through v = 0.
        assert!(newton(1.0, &slope(1.0, 1.0)).is_none());
    }

    #[test]
    fn the_bracket_keeps_the_tightest_speeds() {
        let mut b = Bracket { lo: 0.0, hi: None };
        assert!(b.admits(16.0, 1.0) && !b.admits(16.1, 1.0) && !b.admits(-1e-9, 1.0));
        assert_relative_eq!(b.fallback(1.0), 2.0);
        b.record(2.0, 1.0);
        b.record(3.0, 1.0);
        b.record(1.0, -1.0);
        b.record(0.5, 0.0);
        assert_relative_eq!(b.lo, 1.0);
        assert_relative_eq!(b.hi.unwrap(), 2.0);
        assert_relative_eq!(b.fallback(1.7), 1.5);
        assert!(b.admits(2.0, 1.7) && !b.admits(2.1, 1.7) && !b.admits(0.9, 1.7));
        assert!(!b.closed(0.1));
        b.record(1.95, -1.0);
        assert!(b.closed(0.1));
    }

    /// Counts evaluations of a synthetic margin `g` with slope `dg`.
    fn solve(v0: f64, g: impl Fn(f64) -> f64, dg: impl Fn(f64) -> f64) -> Result<Root> {
        find_root(v0, 1e-9, |v| Ok(slope(g(v), dg(v))))
    }

    #[test]
    fn newton_converges_from_a_poor_start() {
        // ½ m v² − W from a start 10 times too slow or fast: one Newton step and its check.
        for v0 in [0.1, 10.0] {
            let r = solve(v0, |v| 0.5 * v * v - 0.5, |v| v).unwrap();
            assert_relative_eq!(r.v, 1.0, max_relative = 1e-12);
            assert_eq!(r.evaluations, 2);
        }
    }

    #[test]
    fn bisection_takes_over_where_newton_leaves_the_bracket() {
        // atan(v − 30): Newton in v² from v = 1 overshoots, first past 16 v, then to speeds
        // where |g| does not halve; the safeguard (doubling, then bisection) still converges.
        let r = solve(
            1.0,
            |v| (v - 30.0).atan(),
            |v| 1.0 / (1.0 + (v - 30.0).powi(2)),
        )
        .unwrap();
        assert_relative_eq!(r.v, 30.0, max_relative = 1e-9);
        // No usable slope at all: doubling to a rebound, then bisection, within the tolerance:
        // 1, 2, 4 bracket the root in [2, 4], whose width 2 falls below 1e-9 · 3.1 after 30
        // halvings (2^-30 · 2 = 1.86e-9 < 3.1e-9 < 2^-29 · 2).
        let r = solve(1.0, |v| v - 3.1, |_| 0.0).unwrap();
        assert_relative_eq!(r.v, 3.1, max_relative = 1e-9);
        assert_eq!(r.evaluations, 33);
        // A margin that is exactly 0 ends the search there (1, 2, 4, then the midpoint 3).
        let r = solve(1.0, |v| v - 3.0, |_| 0.0).unwrap();
        assert_relative_eq!(r.v, 3.0);
        assert_eq!(r.evaluations, 4);
        // A slope of the wrong magnitude (a tenth): Newton crawls, the stall test bisects.
        let r = solve(1.0, |v| v - 3.0, |_| 0.1).unwrap();
        assert_relative_eq!(r.v, 3.0, max_relative = 1e-9);
    }

    #[test]
    fn a_margin_that_never_rebounds_is_an_error() {
        let e = solve(1.0, |_| -1.0, |_| 0.0).unwrap_err();
        assert!(e.to_string().contains("2^60"), "{e}");
    }

    #[test]
    fn rel_tol_is_checked() {
        let scene = Scene::reference_case(crate::contact::Model::AD2);
        let start = Start::reference_case();
        for t in [0.0, -1e-9, 0.1, f64::NAN] {
            let e = critical_velocity(&scene, &start, &Options::default(), t).unwrap_err();
            assert!(e.to_string().starts_with("rel_tol: must be in"), "{e}");
        }
    }
}
