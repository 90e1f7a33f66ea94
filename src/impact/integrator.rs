//! The one integrator shared by simulation and calibration: integrates a scene from its start
//! to the end of the interaction (h = −a_F0 outward) or to a stuck verdict, locating every event
//! exactly (as a root of its event function on the method's step map) instead of stepping across
//! it, so that results converge at the method's order and derivatives taken with dual numbers are
//! those of the true piecewise-smooth solution (event times carry dual parts too).

use crate::contact::model::NormalModel;
use crate::contact::{dissipation_amplitude, outgoing_potential, Branch};
use crate::error::{Error, Result, SimulationFailure};
use crate::impact::dynamics::{Eval, Forces};
use crate::impact::event::{self, EventKind};
use crate::impact::method::{step, Method, Stepped};
use crate::impact::scene::{Scene, Start};
use crate::impact::state::{Mode, Stick, Vector, DEL, FT, H, N, OM, TH, VN, VX, WN, WT, X};
use crate::real::{c, sign_re, Real};
use serde::Serialize;
use std::any::TypeId;

/// How an integration is run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Method and step or tolerance.
    pub method: Method,
    /// Simulated time limit [s]; `None`: 10⁴ times the scene's time scale (Hertz contact
    /// time plus the time to cross the start gap).
    pub max_time: Option<f64>,
    /// Limit on accepted steps.
    pub max_steps: u64,
    /// Stop as soon as the outcome is decided (at the first maximum overlap the energy tells
    /// whether the particle will escape), e.g. for critical-velocity bisection.
    pub stop_at_verdict: bool,
    /// After a stuck verdict, follow the particle as it bounces in the attraction well (each
    /// new contact dissipates W again) until it can no longer leave the contact: at a maximum
    /// overlap from which the unloading curve does not reach h = 0, the normal motion is an
    /// undamped oscillation on that curve for good, and the run ends `Stuck` there. Off by
    /// default: the run ends at the first stuck verdict.
    pub follow_stuck: bool,
}

impl Options {
    /// Default options for `method`.
    pub fn new(method: Method) -> Self {
        Options {
            method,
            max_time: None,
            max_steps: 50_000_000,
            stop_at_verdict: false,
            follow_stuck: false,
        }
    }
}

impl Default for Options {
    fn default() -> Self {
        Options::new(Method::Dopri5 {
            tol: DEFAULT_TOLERANCE,
        })
    }
}

/// Default Dormand–Prince tolerance: reaches 1e-6 relative on the reference case.
pub const DEFAULT_TOLERANCE: f64 = 1e-9;
/// Default Verlet step as a fraction of the Hertz contact time.
pub const DEFAULT_VERLET_FRACTION: f64 = 1.0 / 4000.0;
/// Largest accepted step as a fraction of the Hertz contact time.
pub const MAX_STEP_FRACTION: f64 = 0.1;

/// How the run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The particle left the attraction range.
    Rebound,
    /// The particle cannot leave the attraction well.
    Stuck,
}

/// Work done by the integrator.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Effort {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (adaptive method).
    pub rejected: u64,
    /// Force evaluations, including those spent locating events.
    pub force_evaluations: u64,
    /// Events located.
    pub events: u64,
}

/// The end of a run.
#[derive(Clone, Copy, Debug)]
pub struct Outcome<T> {
    /// How it ended.
    pub status: Status,
    /// End time [s].
    pub t: T,
    /// End state.
    pub y: Vector<T>,
    /// End mode.
    pub mode: Mode<T>,
    /// Potential energy relative to the range edge at the end, along the way out [J]
    /// (0 for a rebound; ≤ 0 for a stuck particle).
    pub potential: T,
    /// Work effort.
    pub effort: Effort,
}

/// One point of the motion, handed to observers.
pub struct Sample<'a, T> {
    /// Time [s].
    pub t: T,
    /// State.
    pub y: &'a Vector<T>,
    /// Mode.
    pub mode: &'a Mode<T>,
    /// Forces.
    pub forces: &'a Forces<T>,
    /// The scene.
    pub scene: &'a Scene<T>,
}

impl<T: Real> Sample<'_, T> {
    /// Total tangential displacement δ [m] of the contact point during the contact (0 outside).
    pub fn delta(&self) -> T {
        if self.mode.stick.is_some() {
            self.scene.displacement(self.mode, self.y)
        } else {
            T::zero()
        }
    }

    /// Elastic tangential displacement δ_el [m] (0 outside contact).
    pub fn delta_el(&self) -> T {
        if self.mode.stick.is_some() {
            self.y[DEL]
        } else {
            T::zero()
        }
    }
}

/// Receives the motion: every accepted step and every event. The integrator keeps no history;
/// recorders (summary, trace) are observers.
pub trait Observer<T: Real> {
    /// An accepted step ended at `s`.
    fn sample(&mut self, _s: &Sample<'_, T>) {}
    /// An event happened at `s` (state at the event, mode before it); `next` is the mode after.
    fn event(&mut self, _kind: EventKind, _s: &Sample<'_, T>, _next: &Mode<T>) {}
    /// The next time [s] at which the observer wants a sample, if any: the integrator shortens
    /// the step that would pass it so that a step ends there (its real part) and hands that
    /// point to [`Observer::sample`]. Observers that want samples at fixed data times use this.
    fn next_output(&self) -> Option<f64> {
        None
    }
}

impl<T: Real> Observer<T> for () {}

/// An observer lent out.
impl<T: Real, O: Observer<T>> Observer<T> for &mut O {
    fn sample(&mut self, s: &Sample<'_, T>) {
        (**self).sample(s)
    }
    fn event(&mut self, kind: EventKind, s: &Sample<'_, T>, next: &Mode<T>) {
        (**self).event(kind, s, next)
    }
    fn next_output(&self) -> Option<f64> {
        (**self).next_output()
    }
}

/// Two observers at once.
impl<T: Real, A: Observer<T>, B: Observer<T>> Observer<T> for (A, B) {
    fn sample(&mut self, s: &Sample<'_, T>) {
        self.0.sample(s);
        self.1.sample(s);
    }
    fn event(&mut self, kind: EventKind, s: &Sample<'_, T>, next: &Mode<T>) {
        self.0.event(kind, s, next);
        self.1.event(kind, s, next);
    }
    fn next_output(&self) -> Option<f64> {
        match (self.0.next_output(), self.1.next_output()) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }
}

/// Where the integration loop goes after an event.
enum Flow {
    Continue,
    Finish(Status),
}

/// Characteristic scales of a scene for the adaptive error norm and the step limits.
#[derive(Clone, Copy, Debug)]
pub struct Scales {
    /// Hertz contact time at the arrival speed [s].
    pub contact_time: f64,
    /// Error scale per state component.
    pub component: [f64; N],
    /// Simulated time limit [s].
    pub max_time: f64,
}

impl Scales {
    /// Scales of `scene` started at `start`.
    pub fn new(scene: &Scene<f64>, start: &Start<f64>, opts: &Options) -> Result<Self> {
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

/// Integrates `scene` from `start` with `opts`, reporting to `obs`.
///
/// Errors: invalid parameters or start values, a step that is too large for the contact
/// (> a tenth of the Hertz contact time), a tolerance outside (0, 0.1), or a run that does not
/// end within the time or step limit. A stuck particle is an outcome, not an error.
pub fn integrate<T: Real, O: Observer<T>>(
    scene: &Scene<T>,
    start: &Start<T>,
    opts: &Options,
    obs: &mut O,
) -> Result<Outcome<T>> {
    let sre = scene.re();
    let start_re = Start {
        gap: start.gap.re(),
        v_n: start.v_n.re(),
        v_t: start.v_t.re(),
        omega: start.omega.re(),
    };
    sre.params.validate()?;
    sre.validate_start(&start_re)?;
    let scales = Scales::new(&sre, &start_re, opts)?;
    let dt_max = MAX_STEP_FRACTION * scales.contact_time;
    let mut dt = match opts.method {
        Method::Verlet { dt } => {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(Error::setting(
                    "",
                    format!("integration: time step must be > 0 (got {dt})"),
                ));
            }
            if dt > dt_max {
                return Err(Error::setting("", format!(
                    "integration: time step {dt:e} s is more than a tenth of the Hertz contact time \
                     {:e} s; use at most {:e} s",
                    scales.contact_time, dt_max
                )));
            }
            dt
        }
        Method::Dopri5 { tol } => {
            if !(tol > 0.0 && tol < 0.1) {
                return Err(Error::setting(
                    "",
                    format!("integration: tolerance must be in (0, 0.1) (got {tol})"),
                ));
            }
            scales.contact_time * 1e-3
        }
    };
    // With plain f64 there are no derivative parts to lift at events: skip that work.
    let is_f64 = TypeId::of::<T>() == TypeId::of::<f64>();
    let mut effort = Effort::default();
    let mut y = scene.initial_state(start);
    let mut t = T::zero();
    let p = &scene.params;
    // Free flight to the range edge if the start gap is wider than the range.
    if start.gap.re() > p.a_f0.re() {
        let flight = (start.gap - p.a_f0) / start.v_n;
        t = flight;
        y[H] = -p.a_f0;
        y[X] = y[VX] * flight;
        y[TH] = y[OM] * flight;
    }
    let mut mode = Mode::<T>::start();
    let mut e = scene.eval(&mode, &y);
    effort.force_evaluations += 1;
    obs.event(
        EventKind::Start,
        &Sample {
            t,
            y: &y,
            mode: &mode,
            forces: &e.forces,
            scene,
        },
        &mode,
    );
    let stages = opts.method.stages();
    let (mut err_old, mut rejected_last) = (1e-4f64, false);
    let mut watch = Watch::new(scene, &mode, &y, &e.forces);
    loop {
        if effort.steps >= opts.max_steps || t.re() > scales.max_time {
            return Err(Error::Simulation(SimulationFailure::Budget {
                max_time: scales.max_time,
                steps: effort.steps,
                t: t.re(),
                h: y[H].re(),
            }));
        }
        // A step ends on the next output time an observer asked for (the step size itself is
        // kept for the steps after it).
        let (mut dt_try, mut clipped) = (dt, false);
        if let Some(to) = obs.next_output() {
            let room = to - t.re();
            if room > 0.0 && room < dt {
                (dt_try, clipped) = (room, true);
            }
        }
        let trial = step(&opts.method, scene, &mode, &y, &e, c(dt_try));
        effort.force_evaluations += stages;
        let mut grow = 1.0;
        if let Method::Dopri5 { tol } = opts.method {
            let err = error_norm(&trial.err, &scales, tol, scene.dim());
            if !err.is_finite() || err > 1.0 {
                effort.rejected += 1;
                rejected_last = true;
                dt = dt_try;
                dt *= if err.is_finite() {
                    (0.9 * err.powf(-0.2)).clamp(0.2, 0.9)
                } else {
                    0.2
                };
                if dt < 1e-14 * scales.contact_time {
                    return Err(Error::Simulation(SimulationFailure::StepUnderflow {
                        t: t.re(),
                    }));
                }
                continue;
            }
            // PI step control as in Hairer's DOPRI5 (β = 0.04), and no growth right after a
            // rejection.
            let fac = err.max(1e-10).powf(0.17) / err_old.powf(0.04) / 0.9;
            grow = (1.0 / fac).clamp(0.2, 10.0);
            if rejected_last {
                grow = grow.min(1.0);
            }
            err_old = err.max(1e-4);
            rejected_last = false;
        }
        if !trial.y[..scene.dim()].iter().all(|v| v.re().is_finite()) {
            return Err(Error::Simulation(SimulationFailure::NonFinite {
                t: t.re(),
            }));
        }
        // Event detection on the real parts (g at the step start is cached in `watch`).
        let mut crossings: [(EventKind, f64, f64); 8] = [(EventKind::Start, 0.0, 0.0); 8];
        let mut n_cross = 0;
        let mut g_new = [0.0; 8];
        for (i, &k) in watch.set.as_slice().iter().enumerate() {
            let g0 = watch.g[i];
            let g1 = event::value(k, scene, &mode, &trial.y, &trial.eval.forces).re();
            g_new[i] = g1;
            if k.crosses(g0, g1) {
                crossings[n_cross] = (k, g0, g1);
                n_cross += 1;
            }
        }
        if n_cross == 0 {
            t += c::<T>(dt_try);
            y = trial.y;
            e = trial.eval;
            watch.g = g_new;
            effort.steps += 1;
            obs.sample(&Sample {
                t,
                y: &y,
                mode: &mode,
                forces: &e.forces,
                scene,
            });
            if matches!(opts.method, Method::Dopri5 { .. }) && !clipped {
                dt = (dt * grow).min(dt_max);
            }
            continue;
        }
        // Locate the earliest event on the f64 step map.
        let mode_re = mode.map(|v| v.re());
        let y_re = y.map(|v| v.re());
        let e_re = Eval {
            forces: e.forces.map(|v| v.re()),
            rate: e.rate.map(|v| v.re()),
        };
        let g_at = |k: EventKind, tau: f64, effort: &mut Effort| {
            effort.force_evaluations += stages;
            let s = step(&opts.method, &sre, &mode_re, &y_re, &e_re, tau);
            event::value(k, &sre, &mode_re, &s.y, &s.eval.forces)
        };
        // The root is wanted to a small fraction of the method's own error: an event time
        // off by δτ moves the state by about δτ/dt of one step's change, so δτ ≤ 1e-3 tol dt
        // keeps that far below the local error (and saves half the iterations of a root to
        // machine precision).
        let xtol = match opts.method {
            Method::Dopri5 { tol } => 1e-3 * tol * dt_try,
            Method::Verlet { .. } => 0.0,
        };
        let mut first = (crossings[0].0, f64::INFINITY);
        for &(k, g0, g1) in &crossings[..n_cross] {
            let tau = locate(|x, ef| g_at(k, x, ef), dt_try, g0, g1, xtol, &mut effort);
            if tau < first.1 {
                first = (k, tau);
            }
        }
        let (kind, tau) = first;
        // Lift the root to T: a Newton step τ ← τ − g(τ)/g′(τ) carries the derivative
        // parts of the event time (implicit function theorem on the step map).
        let mut tau_t: T = c(tau);
        let ev: Stepped<T>;
        if is_f64 {
            ev = step(&opts.method, scene, &mode, &y, &e, tau_t);
            effort.force_evaluations += stages;
        } else {
            let d = 1e-6 * dt_try;
            let slope =
                (g_at(kind, tau + d, &mut effort) - g_at(kind, tau - d, &mut effort)) / (2.0 * d);
            if slope != 0.0 && slope.is_finite() {
                // One Newton step is exact for the (linear) derivative parts: τ_ε = −g_ε/g'.
                let s = step(&opts.method, scene, &mode, &y, &e, tau_t);
                effort.force_evaluations += stages;
                let g = event::value(kind, scene, &mode, &s.y, &s.eval.forces);
                tau_t -= g / slope;
                // Keep the real part on the located side of the root; only the derivative
                // parts are corrected.
                tau_t -= c::<T>(tau_t.re() - tau);
            }
            ev = step(&opts.method, scene, &mode, &y, &e, tau_t);
            effort.force_evaluations += stages;
        }
        t += tau_t;
        effort.steps += 1;
        y = ev.y;
        // Events that happen at the same instant (their function is already past zero).
        let mut kinds: [EventKind; 8] = [kind; 8];
        let mut n_kinds = 1;
        for &(k, g0, _) in &crossings[..n_cross] {
            if k != kind {
                let g = event::value(k, scene, &mode, &ev.y, &ev.eval.forces).re();
                if k.passed(g0, g) {
                    kinds[n_kinds] = k;
                    n_kinds += 1;
                }
            }
        }
        // Structural events first in the watched order; marks after.
        kinds[..n_kinds].sort_by_key(|k| !k.structural());
        let mut flow = Flow::Continue;
        for &k in &kinds[..n_kinds] {
            // An earlier event of the batch may have changed the mode and retired this one.
            if !event::active(scene, &mode).as_slice().contains(&k) {
                continue;
            }
            effort.events += 1;
            snap(k, scene, &mode, &mut y);
            let y_before = y;
            let before = scene.forces(&mode, &y);
            effort.force_evaluations += 1;
            let mut next = mode;
            let f = transition(k, scene, &mut next, &mut y, &before, opts);
            let sample = Sample {
                t,
                y: &y_before,
                mode: &mode,
                forces: &before,
                scene,
            };
            obs.event(k, &sample, &next);
            if let Flow::Finish(Status::Stuck) = f {
                obs.event(EventKind::Stuck, &sample, &next);
            }
            mode = next;
            if let Flow::Finish(_) = f {
                flow = f;
                break;
            }
        }
        e = scene.eval(&mode, &y);
        effort.force_evaluations += 1;
        watch = Watch::new(scene, &mode, &y, &e.forces);
        if let Flow::Finish(status) = flow {
            // The stuck verdict is taken at a maximum overlap, on the unloading branch.
            let potential = match (status, mode.branch) {
                (Status::Stuck, Branch::Unloading { h_u, f_d0 }) => {
                    outgoing_potential(p, h_u, f_d0, y[H])
                }
                _ => T::zero(),
            };
            return Ok(Outcome {
                status,
                t,
                y,
                mode,
                potential,
                effort,
            });
        }
    }
}

/// The events watched in the current mode and their function values at the current state.
struct Watch {
    set: event::EventSet,
    g: [f64; 8],
}

impl Watch {
    fn new<T: Real>(scene: &Scene<T>, mode: &Mode<T>, y: &Vector<T>, f: &Forces<T>) -> Self {
        let set = event::active(scene, mode);
        let mut g = [0.0; 8];
        for (gi, &k) in g.iter_mut().zip(set.as_slice()) {
            *gi = event::value(k, scene, mode, y, f).re();
        }
        Watch { set, g }
    }
}

/// Weighted max norm of the local error estimate.
/// The elastic displacement δ_el is a diagnostic integral that feeds nothing back, and its
/// rate in slip, −(dF_crit/dh) ḣ / k_T, grows like 1/sqrt(h) near h = 0 where the limit has a
/// hysteresis term: under error control it forced steps of 1e-14 s at every contact start
/// and end. It is integrated along the steps the dynamics choose, outside the error norm.
fn error_norm(err: &[f64; N], s: &Scales, tol: f64, dim: usize) -> f64 {
    err[..dim]
        .iter()
        .zip(&s.component[..dim])
        .enumerate()
        .filter(|(i, _)| *i != DEL)
        .fold(0.0, |m, (_, (e, sc))| m.max(e.abs() / (tol * sc)))
}

/// Root of g on (0, dt] by the Illinois variant of regula falsi, given g(0) = g0, g(dt) = g1 of
/// opposite signs (or g1 = 0). Returns the end of the final bracket on the far side of the
/// root (g there is zero or past it), so the located state has crossed the event and the
/// event is not found again by the next step.
fn locate(
    mut g: impl FnMut(f64, &mut Effort) -> f64,
    dt: f64,
    g0: f64,
    g1: f64,
    xtol: f64,
    effort: &mut Effort,
) -> f64 {
    if g1 == 0.0 {
        return dt;
    }
    let (mut a, mut fa, mut b, mut fb) = (0.0, g0, dt, g1);
    let mut side = 0;
    for _ in 0..100 {
        // Regula falsi; bisection where the secant leaves the bracket (or is undefined).
        let x = (a * fb - b * fa) / (fb - fa);
        let x = if x.is_finite() && x > a && x < b {
            x
        } else {
            0.5 * (a + b)
        };
        let fx = g(x, effort);
        if fx == 0.0 {
            return x;
        }
        if fx.signum() == fa.signum() {
            a = x;
            fa = fx;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = x;
            fb = fx;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
        if b - a <= (4.0 * f64::EPSILON * b).max(xtol) {
            break;
        }
    }
    b
}

/// Puts the event variable exactly on its value (h = 0, ḣ = 0, h = h_U, h = −a_F0): it holds
/// identically in the parameters, so its derivative parts vanish too.
fn snap<T: Real>(kind: EventKind, scene: &Scene<T>, mode: &Mode<T>, y: &mut Vector<T>) {
    match kind {
        EventKind::ContactStart | EventKind::ContactEnd => y[H] = T::zero(),
        EventKind::RangeExit => y[H] = -scene.params.a_f0,
        EventKind::MaxOverlap => y[VN] = T::zero(),
        EventKind::Reload => {
            if let Branch::Unloading { h_u, .. } = mode.branch {
                y[H] = h_u;
            }
        }
        _ => {}
    }
}

/// Applies the law change of an event to the mode (and the tangential state).
fn transition<T: Real>(
    kind: EventKind,
    scene: &Scene<T>,
    mode: &mut Mode<T>,
    y: &mut Vector<T>,
    f: &Forces<T>,
    opts: &Options,
) -> Flow {
    let p = &scene.params;
    match kind {
        EventKind::ContactStart => {
            mode.branch = Branch::Loading;
            mode.contacts += 1;
            if scene.tangential() {
                mode.x_l = y[X];
                mode.th_l = y[TH];
                y[FT] = T::zero();
                y[DEL] = T::zero();
                mode.stick = Some(decide_stick(scene, mode, y));
            }
        }
        EventKind::MaxOverlap => {
            let h_u = y[H];
            let f_d0 = match scene.model.normal {
                NormalModel::AD => dissipation_amplitude(p.w, p.a_f0, h_u),
                NormalModel::AnD => T::zero(),
            };
            mode.branch = Branch::Unloading { h_u, f_d0 };
            // Normal motion is autonomous: at rest at h_U, the particle leaves the range iff the
            // outgoing potential there is positive.
            let u_top = outgoing_potential(p, h_u, f_d0, h_u).re();
            if u_top <= 0.0 {
                // Trapped in contact: the unloading curve from rest at h_U does not reach h = 0.
                let trapped = u_top < outgoing_potential(p, h_u, f_d0, T::zero()).re();
                if !opts.follow_stuck || opts.stop_at_verdict || trapped {
                    return Flow::Finish(Status::Stuck);
                }
            }
            if opts.stop_at_verdict {
                return Flow::Finish(Status::Rebound);
            }
        }
        EventKind::Reload => mode.branch = Branch::Loading,
        EventKind::ContactEnd => {
            let f_d0 = match mode.branch {
                Branch::Unloading { f_d0, .. } => f_d0,
                _ => T::zero(),
            };
            mode.branch = Branch::Detachment { f_d0 };
            mode.stick = None;
            y[FT] = T::zero();
        }
        EventKind::RangeExit => return Flow::Finish(Status::Rebound),
        // |F_T| > F_T,crit ≥ 0 strictly past this event, so F_T has a sign.
        EventKind::StickToSlip => mode.stick = Some(Stick::Slip(sign_re(f.f_t))),
        EventKind::SlipToStick => {
            y[FT] = f.f_t;
            mode.stick = Some(Stick::Stick);
        }
        EventKind::FrictionVanishes => {
            y[FT] = T::zero();
            mode.stick = Some(Stick::Free);
        }
        EventKind::FrictionRestored => {
            y[FT] = T::zero();
            mode.stick = Some(decide_stick(scene, mode, y));
        }
        EventKind::TangentialPeak
        | EventKind::TangentialZero
        | EventKind::Start
        | EventKind::Stuck => {}
    }
    Flow::Continue
}

/// The tangential mode a contact starts in (or resumes in after the limit was 0), with
/// F_T = 0: stick if the limit is positive or the contact point does not move; otherwise slip
/// iff the stick trial k_T |v_c| grows faster than the limit dF_T,crit/dt (at h = 0 both
/// vanish like sqrt(h), and their ratio 8 G_eff |v_c| / (2 µ E* ḣ) decides).
fn decide_stick<T: Real>(scene: &Scene<T>, mode: &Mode<T>, y: &Vector<T>) -> Stick {
    let p = &scene.params.re();
    let probe = Mode {
        stick: Some(Stick::Stick),
        ..mode.map(|v| v.re())
    };
    let yr = y.map(|v| v.re());
    let f = scene.re().forces(&probe, &yr);
    if f.f_crit > 0.0 {
        return Stick::Stick;
    }
    let v_c = yr[VX] - yr[OM] * p.lever;
    if v_c == 0.0 {
        return Stick::Stick;
    }
    let (trial, limit) = if yr[H] <= 0.0 {
        (8.0 * p.g_eff * v_c.abs(), 2.0 * p.mu * p.e_star * yr[VN])
    } else {
        (f.k_t * v_c.abs(), p.mu * f.f_eff_slope * yr[VN])
    };
    if trial > limit {
        Stick::Slip(-v_c.signum())
    } else {
        Stick::Stick
    }
}
