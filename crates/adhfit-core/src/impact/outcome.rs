//! What a run ends with: its [`Status`] (rebound or stuck), the end point, and the [`Work`]
//! the integrator did on the way.

use crate::impact::state::{Mode, Vector};
use serde::Serialize;

/// How the run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The particle left the attraction range.
    Rebound,
    /// The particle cannot leave the attraction well.
    Stuck,
}

/// Work done by the integrator: steps and force evaluations, the cost of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Work {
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
    /// The integrator's work (the field keeps its name: callers read `effort.steps`).
    pub effort: Work,
}
