//! Why the solver stopped: its exits and their texts, which argmin carries as
//! `TerminationReason::SolverExit`.

#[cfg(test)]
use argmin::core::TerminationReason;

/// The text of the damping exit.
pub(crate) const NO_STEP: &str = "stopped: no step reduces the cost (damping 1e16)";

/// Why [`LevenbergMarquardt`] stopped, as the solver sets it; [`Exit::text`] is what argmin's
/// [`TerminationReason::SolverExit`] carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Exit {
    /// Cost ≤ 1e-300.
    ZeroResidual,
    /// The residuals are orthogonal to the Jacobian columns within gtol.
    Orthogonal,
    /// The actual and predicted relative cost reductions are below ftol.
    SmallReduction,
    /// The relative step is below xtol.
    SmallStep,
    /// The damping exceeded 1e16 without an accepted step.
    NoStep,
}

impl Exit {
    /// Every exit, for looking one up by its text.
    #[cfg(test)]
    pub(crate) const ALL: [Exit; 5] = [
        Exit::ZeroResidual,
        Exit::Orthogonal,
        Exit::SmallReduction,
        Exit::SmallStep,
        Exit::NoStep,
    ];

    /// The termination text (module docs).
    pub(crate) fn text(self) -> &'static str {
        match self {
            Exit::ZeroResidual => "converged: zero residual",
            Exit::Orthogonal => "converged: residuals orthogonal to the Jacobian columns (gtol)",
            Exit::SmallReduction => "converged: relative cost reduction below ftol",
            Exit::SmallStep => "converged: relative step below xtol",
            Exit::NoStep => NO_STEP,
        }
    }

    /// Whether this exit is a convergence test met.
    pub(crate) fn is_converged(self) -> bool {
        match self {
            Exit::ZeroResidual | Exit::Orthogonal | Exit::SmallReduction | Exit::SmallStep => true,
            Exit::NoStep => false,
        }
    }
}

/// Whether `reason` (e.g. from `state.get_termination_reason()`) means convergence: argmin's
/// `SolverConverged` or the text of a converged [`Exit`]. `MaxItersReached`,
/// `TargetCostReached`, the damping exit, timeouts etc. do not. Where the solver is at hand,
/// [`LevenbergMarquardt::exit`] gives the value itself.
#[cfg(test)]
pub(crate) fn is_converged(reason: &TerminationReason) -> bool {
    match reason {
        TerminationReason::SolverConverged => true,
        TerminationReason::SolverExit(text) => Exit::ALL
            .iter()
            .any(|e| e.is_converged() && e.text() == text),
        _ => false,
    }
}
