//! The one integrator shared by simulation and calibration: integrates a scene from its start
//! to the end of the interaction (h = −a_F0 outward) or to a stuck verdict, locating every event
//! exactly (as a root of its event function on the method's step map) instead of stepping across
//! it, so that results converge at the method's order and derivatives taken with dual numbers are
//! those of the true piecewise-smooth solution (event times carry dual parts too).
//!
//! [`integrate`] is the loop; each step is the [`Stepper`]'s. The types of a run live in their
//! own files (options, observer, outcome, control) and are re-exported by `impact`.

use crate::error::Result;
use crate::impact::event::EventKind;
use crate::impact::scene::{Scene, Start};
use crate::impact::stepper::{Step, Stepper};
use crate::real::Real;

use crate::impact::observer::Observer;
use crate::impact::options::Options;
use crate::impact::outcome::Outcome;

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
    let mut stepper = Stepper::new(scene, start, opts)?;
    obs.event(EventKind::Start, &stepper.sample(), stepper.mode());
    loop {
        match stepper.step(obs)? {
            Step::Finished(status) => return Ok(stepper.outcome(status)),
            Step::Accepted | Step::Rejected | Step::Events => {}
        }
    }
}
