//! The escape margin of an impact: the verdict at the first maximum overlap as a signed energy
//! instead of a yes/no, a smooth function of the start, so that a run with a dual-number impact
//! speed gives its derivative with respect to v_N0 exactly (docs/model.md §4, §8, eq. 5).
//!
//! At the first maximum overlap h_U the particle is at rest on the unloading branch; it leaves
//! the attraction range iff the potential along the way out, relative to the range edge, is
//! positive there ([`outgoing_potential`] at h = h_U). That potential is the margin. The normal
//! motion up to h_U is conservative, so for a start at or outside the range edge it equals
//! ½ m_eff v_N0² − W on the AD law (with W_cycle = F_d0 (a_F0 + h_U)/2 = W whatever h_U is),
//! which vanishes at the closed-form critical velocity sqrt(2W/m_eff) (eq. 5); from a start
//! inside the range it is ½ m_eff v_N0² + U_app(h0) − W.

use crate::contact::{outgoing_potential, Branch};
use crate::error::{Error, Result, SimulationFailure};
use crate::impact::outcome::{Status, Work};
#[cfg(feature = "dual")]
use crate::impact::scene::lift_start;
use crate::impact::scene::{Scene, Start};
use crate::impact::{integrate, Options};
use crate::real::Real;
#[cfg(feature = "dual")]
use num_dual::Dual64;

/// The verdict of one impact as a number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Margin<T> {
    /// Outgoing potential at rest at the first maximum overlap, relative to the range edge
    /// [J]: > 0 the particle escapes (rebound), ≤ 0 it is stuck.
    pub energy: T,
    /// The verdict the integrator took (`Stuck` iff the real part of `energy` is ≤ 0).
    pub status: Status,
    /// The integrator's work for the run.
    pub effort: Work,
}

/// The margin and its derivative with respect to the impact speed, from one dual-number run.
#[cfg(feature = "dual")]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MarginSlope {
    /// Escape margin [J] (see [`Margin::energy`]).
    pub energy: f64,
    /// d(energy)/d(v_N0) [J s/m]: the exact derivative of the simulated margin along the steps
    /// the run took (m_eff v_N0 in exact arithmetic).
    pub d_energy_dv: f64,
    /// The verdict.
    pub status: Status,
    /// The integrator's work for the run.
    pub effort: Work,
}

/// Runs one impact of `scene` from `start` until its verdict at the first maximum overlap
/// (`opts.stop_at_verdict` is set here) and returns the escape margin there. Generic over the
/// scalar: with dual parts in `start` or `scene` the margin carries their derivatives.
///
/// Errors: those of [`integrate`]; a run that ends before any contact (a start inside the
/// range moving away: there is no verdict to take).
pub fn escape_margin<T: Real>(
    scene: &Scene<T>,
    start: &Start<T>,
    opts: &Options,
) -> Result<Margin<T>> {
    let mut o = *opts;
    o.stop_at_verdict = true;
    let out = integrate(scene, start, &o, &mut ())?;
    // The verdict is taken at a maximum overlap, which switches to the unloading branch.
    match out.mode.branch {
        Branch::Unloading { h_u, f_d0 } => Ok(Margin {
            energy: outgoing_potential(&scene.params, h_u, f_d0, h_u),
            status: out.status,
            effort: out.effort,
        }),
        _ => Err(Error::Simulation(SimulationFailure::Search(format!(
            "the impact at v_N0 = {} m/s ended ({:?}) before a maximum overlap: no verdict",
            start.v_n.re(),
            out.status
        )))),
    }
}

/// [`escape_margin`] at the normal impact speed `v_n` (other start values as in `start`), with
/// its derivative with respect to `v_n` from one run with a `Dual64` speed.
#[cfg(feature = "dual")]
pub fn escape_margin_slope(
    scene: &Scene<f64>,
    start: &Start<f64>,
    v_n: f64,
    opts: &Options,
) -> Result<MarginSlope> {
    let dual = Scene {
        params: scene.params.map(Dual64::from),
        model: scene.model,
        geometry: scene.geometry,
        z0: scene.z0,
    };
    let s = Start {
        v_n: Dual64::new(v_n, 1.0),
        ..lift_start::<Dual64>(start)
    };
    let m = escape_margin(&dual, &s, opts)?;
    Ok(MarginSlope {
        energy: m.energy.re,
        d_energy_dv: m.energy.eps,
        status: m.status,
        effort: m.effort,
    })
}

#[cfg(all(test, feature = "dual"))]
mod tests {
    use super::*;
    use crate::contact::Model;
    use approx::assert_relative_eq;

    #[test]
    fn margin_is_the_kinetic_energy_less_w_from_the_range_edge() {
        let scene = Scene::reference_case(Model::AD2);
        let p = scene.params;
        let start = Start::reference_case();
        let opts = Options::default();
        for v in [0.5, 0.7, 1.0, 2.0] {
            let m = escape_margin_slope(&scene, &start, v, &opts).unwrap();
            let exact = 0.5 * p.m_eff * v * v - p.w;
            // The integrator's 1e-9 tolerance on h_U, relative to the energy scales.
            assert!((m.energy - exact).abs() <= 1e-7 * p.w.max(0.5 * p.m_eff * v * v));
            assert_relative_eq!(m.d_energy_dv, p.m_eff * v, max_relative = 1e-6);
            let expect = if exact > 0.0 {
                Status::Rebound
            } else {
                Status::Stuck
            };
            assert_eq!(m.status, expect, "v = {v}");
        }
    }
}
