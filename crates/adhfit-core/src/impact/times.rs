//! The times of a run's characteristic events, recorded by an observer. Generic, so that with
//! dual numbers the event times keep their derivative parts (they are located and lifted by the
//! integrator).

use crate::impact::event::EventKind;
use crate::impact::state::Mode;
use crate::impact::{Observer, Sample};
use crate::real::Real;

/// First contact start t_L, first maximum overlap t_U and last contact end t_A [s].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventTimes<T> {
    /// First contact start t_L.
    pub contact_start: Option<T>,
    /// First maximum overlap t_U.
    pub max_overlap: Option<T>,
    /// Last contact end t_A.
    pub contact_end: Option<T>,
}

impl<T> Default for EventTimes<T> {
    fn default() -> Self {
        EventTimes {
            contact_start: None,
            max_overlap: None,
            contact_end: None,
        }
    }
}

impl<T: Real> Observer<T> for EventTimes<T> {
    fn event(&mut self, kind: EventKind, s: &Sample<'_, T>, _next: &Mode<T>) {
        match kind {
            EventKind::ContactStart if self.contact_start.is_none() => {
                self.contact_start = Some(s.t)
            }
            EventKind::MaxOverlap if self.max_overlap.is_none() => self.max_overlap = Some(s.t),
            EventKind::ContactEnd => self.contact_end = Some(s.t),
            _ => {}
        }
    }
}
