//! What the integrator hands out: a [`Sample`] (one point of the motion) and the [`Observer`]
//! trait that receives every accepted step and every event. The integrator keeps no history;
//! recorders (summary, trace, record, event times) are observers, one per file. Here also the
//! two ways to combine them: lent out (`&mut O`) and in pairs (`(A, B)`).

use crate::impact::dynamics::Forces;
use crate::impact::event::EventKind;
use crate::impact::scene::Scene;
use crate::impact::state::{Mode, Vector, DEL};
use crate::real::Real;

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
