//! Events: the points where the law changes or a characteristic point is reached. The
//! integrator locates each one as a root of an event function g(y) of the state.

use crate::contact::{Branch, FrictionLimit};
use crate::impact::dynamics::Forces;
use crate::impact::scene::Scene;
use crate::impact::state::{Mode, Stick, Vector, H, VN};
use crate::real::{abs_re, sign_re, Real};

/// What happened.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// Start of the run (S).
    Start,
    /// h reaches 0 inward: contact starts (L); a new cycle on re-contact.
    ContactStart,
    /// ḣ reaches 0 in contact: maximum overlap h_U (U).
    MaxOverlap,
    /// h rises back to h_U while unloading: loading resumes.
    Reload,
    /// h reaches 0 outward: contact ends (A or Lr).
    ContactEnd,
    /// h reaches −a_F0 outward: the interaction ends (D or Sr).
    RangeExit,
    /// |F_T| reaches F_T,crit: stick → slip (C).
    StickToSlip,
    /// The slip condition stops holding: slip → stick.
    SlipToStick,
    /// F_eff reaches 0 (AD2): the friction limit vanishes (G).
    FrictionVanishes,
    /// F_eff rises above 0 again.
    FrictionRestored,
    /// |F_T| has a local maximum (candidate for B).
    TangentialPeak,
    /// F_T crosses zero while sticking (candidate for F).
    TangentialZero,
    /// The particle cannot leave the attraction well (verdict at a maximum overlap).
    Stuck,
}

/// Which sign change of g counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// From g > 0 to g ≤ 0.
    Falling,
    /// From g < 0 to g ≥ 0.
    Rising,
    /// Either.
    Either,
}

impl EventKind {
    /// The sign change that triggers the event.
    pub fn direction(self) -> Direction {
        match self {
            EventKind::ContactStart | EventKind::Reload | EventKind::FrictionRestored => {
                Direction::Rising
            }
            EventKind::TangentialZero => Direction::Either,
            _ => Direction::Falling,
        }
    }

    /// Whether the event changes the law (as opposed to only marking a point).
    pub fn structural(self) -> bool {
        !matches!(self, EventKind::TangentialPeak | EventKind::TangentialZero)
    }

    /// Whether the event function reads the forces (the others read the state alone).
    pub(super) fn uses_forces(self) -> bool {
        !matches!(
            self,
            EventKind::ContactStart
                | EventKind::ContactEnd
                | EventKind::RangeExit
                | EventKind::MaxOverlap
                | EventKind::Reload
                | EventKind::Start
                | EventKind::Stuck
        )
    }

    /// Whether a sign change from `g0` to `g1` triggers the event.
    pub fn crosses(self, g0: f64, g1: f64) -> bool {
        if self == EventKind::StickToSlip {
            // |F_T| must exceed the limit: a spring at zero force does not slip when the limit
            // reaches zero (head-on impact; contact end; AD2's G at zero force).
            return g0 > 0.0 && g1 < 0.0;
        }
        match self.direction() {
            Direction::Falling => g0 > 0.0 && g1 <= 0.0,
            Direction::Rising => g0 < 0.0 && g1 >= 0.0,
            Direction::Either => (g0 > 0.0 && g1 <= 0.0) || (g0 < 0.0 && g1 >= 0.0),
        }
    }

    /// Whether `g` is strictly on the far side of the event (for simultaneous events).
    pub fn passed(self, g0: f64, g: f64) -> bool {
        match self.direction() {
            Direction::Falling => g0 > 0.0 && g < 0.0,
            Direction::Rising => g0 < 0.0 && g > 0.0,
            Direction::Either => g0 * g < 0.0,
        }
    }
}

/// The events that can end the current piece of smooth motion, at most 8.
#[derive(Clone, Copy, Debug)]
pub(super) struct EventSet {
    kinds: [EventKind; 8],
    len: usize,
}

impl EventSet {
    fn push(&mut self, k: EventKind) {
        self.kinds[self.len] = k;
        self.len += 1;
    }

    /// The events as a slice.
    pub(super) fn as_slice(&self) -> &[EventKind] {
        &self.kinds[..self.len]
    }
}

/// The events watched in `mode`.
pub(super) fn active<T: Real>(scene: &Scene<T>, mode: &Mode<T>) -> EventSet {
    let mut set = EventSet {
        kinds: [EventKind::Start; 8],
        len: 0,
    };
    match mode.branch {
        Branch::Approach | Branch::Detachment { .. } => {
            set.push(EventKind::ContactStart);
            set.push(EventKind::RangeExit);
        }
        Branch::Loading => set.push(EventKind::MaxOverlap),
        Branch::Unloading { .. } => {
            set.push(EventKind::Reload);
            set.push(EventKind::ContactEnd);
        }
    }
    let can_vanish = scene.model.limit == FrictionLimit::HertzMinusDissipation;
    match mode.stick {
        Some(Stick::Stick) => {
            set.push(EventKind::StickToSlip);
            set.push(EventKind::TangentialPeak);
            set.push(EventKind::TangentialZero);
            if can_vanish {
                set.push(EventKind::FrictionVanishes);
            }
        }
        Some(Stick::Slip(_)) => {
            set.push(EventKind::SlipToStick);
            set.push(EventKind::TangentialPeak);
            if can_vanish {
                set.push(EventKind::FrictionVanishes);
            }
        }
        Some(Stick::Free) => set.push(EventKind::FrictionRestored),
        None => {}
    }
    set
}

/// The event function g of `kind` at state `y` with forces `f` (the event is g = 0).
#[inline]
pub(super) fn value<T: Real>(
    kind: EventKind,
    scene: &Scene<T>,
    mode: &Mode<T>,
    y: &Vector<T>,
    f: &Forces<T>,
) -> T {
    match kind {
        EventKind::ContactStart | EventKind::ContactEnd => y[H],
        EventKind::RangeExit => y[H] + scene.params.a_f0,
        EventKind::MaxOverlap => y[VN],
        EventKind::Reload => match mode.branch {
            Branch::Unloading { h_u, .. } => y[H] - h_u,
            _ => T::zero(),
        },
        EventKind::StickToSlip => f.f_crit - abs_re(f.f_t),
        EventKind::SlipToStick => match mode.stick {
            // Slip holds while the stick trial k_T |v_c| would grow |F_T| faster than the limit
            // grows; divided by k_T so that it stays finite as h → 0 (both vanish like sqrt(h)).
            Some(Stick::Slip(s)) => -scene.contact_velocity(y) * s - f.slip_ratio * y[VN],
            _ => T::zero(),
        },
        EventKind::FrictionVanishes | EventKind::FrictionRestored => f.f_eff,
        // d|F_T|/dt divided by a positive factor (k_T while sticking, dF_crit/dh while slipping).
        EventKind::TangentialPeak => match mode.stick {
            Some(Stick::Stick) => -scene.contact_velocity(y) * sign_re(f.f_t),
            Some(Stick::Slip(_)) if f.f_crit_slope.re() > 0.0 => y[VN],
            _ => T::zero(),
        },
        EventKind::TangentialZero => f.f_t,
        EventKind::Start | EventKind::Stuck => T::zero(),
    }
}
