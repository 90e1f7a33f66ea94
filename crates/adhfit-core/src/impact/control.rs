//! Step control: the characteristic scales of a scene (error weights, step limits, time
//! limit), the weighted error norm of a step, and the step-size controller of the adaptive
//! method, PI control as in Hairer's DOPRI5 with no growth right after a rejection.

use crate::error::{Error, Result};
use crate::impact::method::Method;
use crate::impact::options::{Options, MAX_STEP_FRACTION};
use crate::impact::scene::{Scene, Start};
use crate::impact::state::{DEL, FT, H, N, OM, TH, VN, VX, WN, WT, X};

/// Characteristic scales of a scene for the adaptive error norm and the step limits.
#[derive(Clone, Copy, Debug)]
pub(super) struct Scales {
    /// Hertz contact time at the arrival speed [s].
    pub contact_time: f64,
    /// Error scale per state component.
    pub component: [f64; N],
    /// Simulated time limit [s].
    pub max_time: f64,
}

impl Scales {
    /// Scales of `scene` started at `start`.
    pub(super) fn new(scene: &Scene<f64>, start: &Start<f64>, opts: &Options) -> Result<Self> {
        let p = &scene.params;
        let contact_time = scene.contact_time_scale(start)?;
        let v = scene
            .arrival_speed(start)
            .max(start.v_n.abs())
            .max(start.v_t.abs())
            .max((start.omega * p.lever).abs());
        let len = p.a_f0.max(p.hertz_max_overlap(v));
        let force = p.hertz_k() * len * len.sqrt() + p.f_l;
        let energy = 0.5 * p.m_eff * v * v;
        let mut component = [0.0; N];
        component[H] = len;
        component[VN] = v;
        component[WN] = energy;
        component[X] = len;
        component[VX] = v;
        component[TH] = len / p.lever;
        component[OM] = v / p.lever;
        component[FT] = force * p.mu.clamp(1e-3, 1.0);
        component[DEL] = len;
        component[WT] = energy;
        // The energy balance is judged against the start's energy: when the attraction gives
        // the particle far more than it brought (a small, slow particle: the arrival energy is
        // 300 times the start's at R = 1 nm, 1 m/s), every scale shrinks by that ratio so the
        // balance error stays a fixed fraction of the start's energy (down to 1e-3 of the
        // arrival energy: slower than that the run is all adhesion).
        let start_energy = 0.5 * p.m_eff * (start.v_n * start.v_n + start.v_t * start.v_t)
            + 0.5 * p.inertia * start.omega * start.omega;
        let arrival_energy = energy.max(start_energy);
        let shrink = (start_energy / arrival_energy).clamp(1e-3, 1.0);
        for c in &mut component {
            *c *= shrink;
        }
        let flight = (start.gap - p.a_f0).max(0.0) / start.v_n.abs().max(f64::MIN_POSITIVE);
        let approach = 2.0 * p.a_f0 / v;
        let max_time = opts
            .max_time
            .unwrap_or(1e4 * (contact_time + approach) + flight);
        Ok(Scales {
            contact_time,
            component,
            max_time,
        })
    }
}

/// Weighted max norm of the local error estimate `err` of the first `dim` components, each
/// divided by `tol` times its scale (≤ 1: the step is accepted).
///
/// The elastic displacement δ_el is a diagnostic integral that feeds nothing back, and its
/// rate in slip, −(dF_crit/dh) ḣ / k_T, grows like 1/sqrt(h) near h = 0 where the limit has a
/// hysteresis term: under error control it forced steps of 1e-14 s at every contact start
/// and end. It is integrated along the steps the dynamics choose, outside the error norm.
pub(super) fn error_norm(err: &[f64; N], s: &Scales, tol: f64, dim: usize) -> f64 {
    err[..dim]
        .iter()
        .zip(&s.component[..dim])
        .enumerate()
        .filter(|(i, _)| *i != DEL)
        .fold(0.0, |m, (_, (e, sc))| m.max(e.abs() / (tol * sc)))
}

/// The step size and its controller: a fixed step for Verlet; for Dormand–Prince a PI
/// controller on the error norm (β = 0.04, as Hairer's DOPRI5), no growth right after a
/// rejection, and an underflow limit at 1e-14 of the contact time.
#[derive(Clone, Copy, Debug)]
pub(super) struct StepControl {
    /// The step the next trial takes [s] (before an observer's output time shortens it).
    pub dt: f64,
    /// Largest step [s]: a tenth of the contact time.
    pub dt_max: f64,
    /// Smallest step [s] before the run fails with a step underflow.
    dt_min: f64,
    /// The error norm of the last accepted step (at least 1e-4), for the PI term.
    err_old: f64,
    /// Whether the last trial was rejected.
    rejected_last: bool,
}

impl StepControl {
    /// The controller for `method` on a scene with `scales`: Verlet's step checked against
    /// the contact time, Dormand–Prince's tolerance checked and a first step of 1e-3 of the
    /// contact time.
    pub(super) fn new(method: &Method, scales: &Scales) -> Result<Self> {
        let dt_max = MAX_STEP_FRACTION * scales.contact_time;
        let dt = match *method {
            Method::Verlet { dt } => {
                if !(dt.is_finite() && dt > 0.0) {
                    return Err(Error::setting(
                        "integration",
                        format!("time step must be > 0 (got {dt})"),
                    ));
                }
                if dt > dt_max {
                    return Err(Error::setting(
                        "integration",
                        format!(
                            "time step {dt:e} s is more than a tenth of the Hertz contact time \
                             {:e} s; use at most {:e} s",
                            scales.contact_time, dt_max
                        ),
                    ));
                }
                dt
            }
            Method::Dopri5 { tol } => {
                if !(tol > 0.0 && tol < 0.1) {
                    return Err(Error::setting(
                        "integration",
                        format!("tolerance must be in (0, 0.1) (got {tol})"),
                    ));
                }
                scales.contact_time * 1e-3
            }
        };
        Ok(StepControl {
            dt,
            dt_max,
            dt_min: 1e-14 * scales.contact_time,
            err_old: 1e-4,
            rejected_last: false,
        })
    }

    /// A trial of size `dt_try` was rejected with error norm `err` (> 1 or not finite): the
    /// step shrinks to between 0.2 and 0.9 of it. Returns the new step [s], or `None` when it
    /// fell below the underflow limit.
    pub(super) fn reject(&mut self, dt_try: f64, err: f64) -> Option<f64> {
        self.rejected_last = true;
        self.dt = dt_try;
        self.dt *= if err.is_finite() {
            (0.9 * err.powf(-0.2)).clamp(0.2, 0.9)
        } else {
            0.2
        };
        (self.dt >= self.dt_min).then_some(self.dt)
    }

    /// A trial was accepted with error norm `err` (≤ 1): returns the factor (0.2 to 10, at
    /// most 1 right after a rejection) by which the following step may grow.
    pub(super) fn accept(&mut self, err: f64) -> f64 {
        let fac = err.max(1e-10).powf(0.17) / self.err_old.powf(0.04) / 0.9;
        let mut grow = (1.0 / fac).clamp(0.2, 10.0);
        if self.rejected_last {
            grow = grow.min(1.0);
        }
        self.err_old = err.max(1e-4);
        self.rejected_last = false;
        grow
    }

    /// Grows the step by `factor` (from [`StepControl::accept`]), up to the largest step.
    pub(super) fn grow(&mut self, factor: f64) {
        self.dt = (self.dt * factor).min(self.dt_max);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn control() -> StepControl {
        let scales = Scales {
            contact_time: 1.0,
            component: [1.0; N],
            max_time: 1e4,
        };
        StepControl::new(&Method::Dopri5 { tol: 1e-6 }, &scales).unwrap()
    }

    #[test]
    fn first_step_and_limits() {
        let c = control();
        assert_relative_eq!(c.dt, 1e-3);
        assert_relative_eq!(c.dt_max, 0.1);
    }

    #[test]
    fn settings_are_checked() {
        let scales = Scales {
            contact_time: 1e-6,
            component: [1.0; N],
            max_time: 1.0,
        };
        let too_big = StepControl::new(&Method::Verlet { dt: 1e-6 }, &scales).unwrap_err();
        assert!(too_big
            .to_string()
            .starts_with("integration: time step 1e-6 s is more than a tenth"));
        for dt in [0.0, -1e-9, f64::NAN] {
            assert!(StepControl::new(&Method::Verlet { dt }, &scales).is_err());
        }
        for tol in [0.0, 0.1, f64::NAN] {
            let e = StepControl::new(&Method::Dopri5 { tol }, &scales).unwrap_err();
            assert!(e
                .to_string()
                .starts_with("integration: tolerance must be in"));
        }
        let ok = StepControl::new(&Method::Verlet { dt: 1e-8 }, &scales).unwrap();
        assert_relative_eq!(ok.dt, 1e-8);
    }

    #[test]
    fn rejection_shrinks_between_bounds() {
        let mut c = control();
        // err = 2: 0.9 · 2^(-1/5).
        assert_relative_eq!(c.reject(1e-3, 2.0).unwrap(), 1e-3 * 0.9 * 2f64.powf(-0.2));
        // A huge error shrinks by 0.2 at most, a non-finite one by exactly 0.2.
        assert_relative_eq!(c.reject(1e-3, 1e12).unwrap(), 2e-4);
        assert_relative_eq!(c.reject(1e-3, f64::NAN).unwrap(), 2e-4);
        // Barely over 1: at most 0.9.
        assert_relative_eq!(
            c.reject(1e-3, 1.0 + 1e-12).unwrap(),
            9e-4,
            max_relative = 1e-9
        );
    }

    #[test]
    fn underflow_is_reported() {
        let mut c = control();
        assert!(c.reject(2e-14, 1e12).is_none());
        assert!(c.reject(1e-13, 1e12).is_some());
    }

    #[test]
    fn no_growth_right_after_a_rejection() {
        let mut c = control();
        let tiny = 1e-12;
        c.reject(1e-3, 2.0);
        assert_relative_eq!(c.accept(tiny), 1.0);
        // The next acceptance may grow again, at most tenfold.
        assert_relative_eq!(c.accept(tiny), 10.0);
    }

    #[test]
    fn pi_factor() {
        let mut c = control();
        // err_old starts at 1e-4: fac = err^0.17 / 1e-4^0.04 / 0.9.
        let err: f64 = 0.5;
        let expect = 1.0 / (err.powf(0.17) / 1e-4f64.powf(0.04) / 0.9);
        assert_relative_eq!(c.accept(err), expect.clamp(0.2, 10.0));
        // Now err_old = 0.5.
        let expect = 1.0 / (err.powf(0.17) / err.powf(0.04) / 0.9);
        assert_relative_eq!(c.accept(err), expect);
        // Steps grow up to the largest step.
        c.grow(1e6);
        assert_relative_eq!(c.dt, c.dt_max);
    }

    #[test]
    fn norm_skips_the_elastic_displacement() {
        let scales = Scales {
            contact_time: 1.0,
            component: [2.0; N],
            max_time: 1.0,
        };
        let mut err = [0.0; N];
        err[DEL] = 1e3;
        err[H] = -1e-6;
        assert_relative_eq!(error_norm(&err, &scales, 1e-6, N), 0.5);
        err[VN] = 4e-6;
        assert_relative_eq!(error_norm(&err, &scales, 1e-6, N), 2.0);
        // Components past `dim` are not looked at.
        assert_relative_eq!(error_norm(&err, &scales, 1e-6, 1), 0.5);
    }
}
