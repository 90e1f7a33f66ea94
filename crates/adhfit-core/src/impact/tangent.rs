//! The step map's derivative along its step: ∂Φ/∂τ and the event function's slope dg/dτ at a
//! located event, exact and one-sided (a step with a `Dual64` step size, on real parts, its
//! branches decided on the located side as the event's own step decides them). An event time
//! lifted to dual numbers moves the state along this tangent.

use crate::impact::dynamics::Eval;
use crate::impact::event::{self, EventKind};
use crate::impact::method::{step, Method};
use crate::impact::scene::Scene;
use crate::impact::state::{Mode, Vector};
use num_dual::Dual64;

/// The tangent of a step of `tau` [s] of `method` from `y0` (evaluation `e0`) in `mode` on
/// `scene`: (dg/dτ of the event `kind` [g's unit/s], ∂Φ/∂τ per component [unit/s]).
pub(super) fn step_tangent(
    method: &Method,
    scene: &Scene<f64>,
    mode: &Mode<f64>,
    y0: &Vector<f64>,
    e0: &Eval<f64>,
    kind: EventKind,
    tau: f64,
) -> (f64, Vector<f64>) {
    let d = |v: f64| Dual64::from(v);
    let sd = Scene {
        params: scene.params.map(d),
        model: scene.model,
        geometry: scene.geometry,
        z0: scene.z0,
    };
    let md = mode.map(d);
    let ed = Eval {
        forces: e0.forces.map(d),
        rate: e0.rate.map(d),
    };
    let s = step(method, &sd, &md, &y0.map(d), &ed, Dual64::new(tau, 1.0));
    let g = event::value(kind, &sd, &md, &s.y, &s.eval.forces);
    (g.eps, s.y.map(|v| v.eps))
}
