//! How an integration is run: the method with its step or tolerance, the limits, and whether
//! to stop at the verdict or follow a stuck particle; and the default settings.

use crate::impact::method::Method;

/// Default Dormand–Prince tolerance: reaches 1e-6 relative on the reference case.
pub const DEFAULT_TOLERANCE: f64 = 1e-9;
/// Default Verlet step as a fraction of the Hertz contact time.
pub const DEFAULT_VERLET_FRACTION: f64 = 1.0 / 4000.0;
/// Largest accepted step as a fraction of the Hertz contact time.
pub const MAX_STEP_FRACTION: f64 = 0.1;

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
    /// whether the particle will escape), e.g. for the critical-velocity search.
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
