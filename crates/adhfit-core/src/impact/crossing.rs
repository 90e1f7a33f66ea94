//! An event crossed by a trial step: the real parts of the point the step starts from, the
//! event functions on its step map and on its interpolant, and the root on the step map found
//! from the interpolant's root ([`RealPoint::onto_map`]).

use crate::impact::dense::Dense;
use crate::impact::dynamics::Eval;
use crate::impact::event::{self, EventKind};
use crate::impact::locate::{locate, slope};
use crate::impact::method::{step, Method, Stepped};
use crate::impact::scene::Scene;
use crate::impact::state::{Mode, Vector};
use crate::real::Real;

/// A root on the step map and the real step that ends there.
pub(super) struct OnMap {
    /// The root [s from the step start], on the far side of zero.
    pub tau: f64,
    /// The step of `tau`.
    pub step: Stepped<f64>,
    /// Force evaluations spent.
    pub evaluations: u64,
}

/// An event whose function changed sign over the trial step.
#[derive(Clone, Copy, Debug)]
pub(super) struct Crossing {
    pub kind: EventKind,
    /// g at the step start.
    pub g0: f64,
    /// g at the trial step's end.
    pub g1: f64,
}

/// The real parts of the point a step starts from: events are located on the f64 step map
/// from here.
pub(super) struct RealPoint {
    pub mode: Mode<f64>,
    pub y: Vector<f64>,
    pub eval: Eval<f64>,
}

impl RealPoint {
    pub(super) fn new<T: Real>(mode: &Mode<T>, y: &Vector<T>, eval: &Eval<T>) -> Self {
        RealPoint {
            mode: mode.map(|v| v.re()),
            y: y.map(|v| v.re()),
            eval: Eval {
                forces: eval.forces.map(|v| v.re()),
                rate: eval.rate.map(|v| v.re()),
            },
        }
    }

    /// The event function of `kind` at `tau` [s] on the interpolant `dense` of a step from
    /// here (the forces at the interpolated state only where `kind` reads them).
    pub(super) fn g_dense(
        &self,
        scene: &Scene<f64>,
        dense: &Dense,
        kind: EventKind,
        tau: f64,
    ) -> f64 {
        let y = dense.at(tau);
        if kind.uses_forces() {
            let f = scene.forces(&self.mode, &y);
            event::value(kind, scene, &self.mode, &y, &f)
        } else {
            event::value(kind, scene, &self.mode, &y, &self.eval.forces)
        }
    }

    /// The event function of `kind` after a step of `tau` [s] of `method` on `scene`.
    pub(super) fn g(&self, method: &Method, scene: &Scene<f64>, kind: EventKind, tau: f64) -> f64 {
        let s = step(method, scene, &self.mode, &self.y, &self.eval, tau);
        event::value(kind, scene, &self.mode, &s.y, &s.eval.forces)
    }

    /// The root of the event `cr` on the step map from `from`, started from its root `tau` on
    /// the interpolant: a bracket around it from Newton steps with the interpolant's slope
    /// (aimed past the root), then regula falsi on the map to the tolerance of
    /// the Illinois location (10⁻³ tol dt), on the far side of zero. Returns the root, the (real) step there and the force
    /// evaluations spent.
    pub(super) fn onto_map(
        &self,
        sre: &Scene<f64>,
        method: Method,
        dense: &Dense,
        cr: Crossing,
        tau: f64,
        dt_try: f64,
    ) -> OnMap {
        let from = self;
        let stages = method.stages();
        let mut evals = 0;
        // Force evaluations at interpolated states (for the slope).
        let mut interpolated = 0;
        // The last step on the far side (or at zero): the one the root ends on.
        let mut far: Option<(f64, Stepped<f64>)> = None;
        let mut on_map = |tau: f64| {
            let s = step(&method, sre, &from.mode, &from.y, &from.eval, tau);
            evals += stages;
            let g = event::value(cr.kind, sre, &from.mode, &s.y, &s.eval.forces);
            if g == 0.0 || cr.kind.passed(cr.g0, g) {
                far = Some((tau, s));
            }
            g
        };
        let is_far = |g: f64| g == 0.0 || cr.kind.passed(cr.g0, g);
        let xtol = 1e-3 * method.setting() * dt_try;
        // The bracket: `near` on the start's side, `past` on the far side, with g there.
        let (mut near, mut past) = ((0.0, cr.g0), (dt_try, cr.g1));
        // Whether `past` is known to lie within the tolerance of the root.
        let mut done = false;
        let at = (tau, on_map(tau));
        if is_far(at.1) {
            past = at;
        } else {
            near = at;
        }
        if at.1 != 0.0 {
            // One Newton step with the interpolant's slope, and half the tolerance past it.
            let g_prime = slope(
                |x| from.g_dense(sre, dense, cr.kind, x),
                at.0,
                1e-6 * dt_try,
            );
            if cr.kind.uses_forces() {
                interpolated += 2;
            }
            let next = at.0 - at.1 / g_prime + 0.5 * xtol;
            if next.is_finite() && next >= past.0 && is_far(at.1) {
                // Already past, within the tolerance of the root.
                done = true;
            } else if next.is_finite() && next > near.0 && next < past.0 {
                let g = on_map(next);
                if is_far(g) {
                    past = (next, g);
                    // The root lies within the tolerance before it (Newton's error is
                    // quadratic in the interpolant's, far below it).
                    done = true;
                } else {
                    near = (next, g);
                }
            }
        }
        if done || past.0 - near.0 <= xtol || past.1 == 0.0 {
            return match far {
                Some((t, step)) if same(t, past.0) => OnMap {
                    tau: t,
                    step,
                    evaluations: evals + interpolated,
                },
                _ => OnMap {
                    tau: past.0,
                    step: step(&method, sre, &from.mode, &from.y, &from.eval, past.0),
                    evaluations: evals + interpolated + stages,
                },
            };
        }
        let root = locate(
            |x| on_map(near.0 + x),
            past.0 - near.0,
            near.1,
            past.1,
            xtol,
        );
        let tau = if root.tau >= past.0 - near.0 {
            past.0
        } else {
            near.0 + root.tau
        };
        match far {
            Some((t, step)) if same(t, tau) => OnMap {
                tau,
                step,
                evaluations: evals + interpolated,
            },
            _ => OnMap {
                tau,
                step: step(&method, sre, &from.mode, &from.y, &from.eval, tau),
                evaluations: evals + interpolated + stages,
            },
        }
    }
}

/// Whether `a` and `b` are the very same number (bitwise): a stored step is reused only for
/// the time it was taken at.
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits()
}
