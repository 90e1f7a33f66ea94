//! The critical sticking velocity by bisection on simulated impacts (MODEL.md §2, eq. 5).

use crate::error::{Error, Result, SimulationFailure};
use crate::impact::scene::{Scene, Start};
use crate::impact::{integrate, Options, Status};
use serde::Serialize;

/// Result of a critical-velocity search.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Critical {
    /// Threshold found by bisection on simulated impacts [m/s] (0: the model never sticks).
    pub simulated: f64,
    /// Closed form sqrt(2W/m_eff) [m/s] (0 for a non-dissipative model).
    pub closed_form: f64,
    /// Impacts simulated.
    pub simulations: u32,
}

/// Bisects on the normal impact velocity (other start values as in `start`) between stuck and
/// rebound until the bracket is narrower than `rel_tol` of its upper end. Each impact runs only
/// until its outcome is decided (the energy verdict at the first maximum overlap).
pub fn critical_velocity(
    scene: &Scene<f64>,
    start: &Start<f64>,
    opts: &Options,
    rel_tol: f64,
) -> Result<Critical> {
    let mut o = *opts;
    o.stop_at_verdict = true;
    let closed_form = if scene.model.dissipative() && scene.params.w > 0.0 {
        scene.params.critical_velocity()
    } else {
        0.0
    };
    let mut n = 0;
    let mut stuck = |v: f64| -> Result<bool> {
        n += 1;
        let s = Start { v_n: v, ..*start };
        Ok(integrate(scene, &s, &o, &mut ())?.status == Status::Stuck)
    };
    // A velocity scale for the bracket: the closed form, or the arrival speed from the well.
    let scale = if closed_form > 0.0 {
        closed_form
    } else {
        (scene.params.f_l * scene.params.a_f0 / scene.params.m_eff)
            .sqrt()
            .max(1e-3)
    };
    if closed_form == 0.0 {
        // Without hysteresis the normal motion is conservative: every impact from the range
        // edge rebounds. Confirm with one slow impact instead of bisecting into round-off.
        if stuck(1e-3 * scale)? {
            return Err(Error::Simulation(SimulationFailure::Search(
                "a non-dissipative impact was found stuck: the tolerance is too loose".into(),
            )));
        }
        return Ok(Critical {
            simulated: 0.0,
            closed_form,
            simulations: n,
        });
    }
    let mut hi = 2.0 * scale;
    let mut tries = 0;
    while stuck(hi)? {
        hi *= 2.0;
        tries += 1;
        if tries > 60 {
            return Err(Error::Simulation(SimulationFailure::Search(
                "no rebounding impact velocity found up to 2^60 times the scale".into(),
            )));
        }
    }
    let mut lo = 0.0;
    while hi - lo > rel_tol * hi {
        let mid = 0.5 * (lo + hi);
        if stuck(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(Critical {
        simulated: 0.5 * (lo + hi),
        closed_form,
        simulations: n,
    })
}
