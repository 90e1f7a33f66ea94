//! Levenberg–Marquardt for nonlinear least squares as an argmin [`Solver`].
//!
//! `solver`: the solver (with its unit tests, which exercise the damping, walls and exits
//! through its private state); `exit`: why it stopped; `walls`: bounds, walls and the step
//! retried inside them.
//!
//! Minimises `½‖r(x)‖²` for residuals `r: Vec<f64>` (length m) and a Jacobian of m rows of n
//! entries (row i = ∂r_i/∂x). An iteration evaluates the residuals once (the trial point) and,
//! if the step is accepted, the Jacobian once. The solver stops with
//! [`TerminationReason::SolverExit`] and one of these texts (argmin's `max_iters`, target cost,
//! timeout, … stop the rest):
//! - `"converged: zero residual"`: cost ≤ 1e-300;
//! - `"converged: residuals orthogonal to the Jacobian columns (gtol)"`:
//!   `max_i |(Jᵀr)_i| / (‖J_:,i‖ ‖r‖) ≤ gtol` (zero columns skipped);
//! - `"converged: relative cost reduction below ftol"`: after an accepted step, the actual and
//!   the predicted reductions of the cost, relative to the cost, are both ≤ ftol;
//! - `"converged: relative step below xtol"`: `‖D^{1/2} δ‖ ≤ xtol (‖D^{1/2} x‖ + xtol)` for an
//!   accepted step or a rejected one with finite residuals;
//! - `"stopped: no step reduces the cost (damping 1e16)"`: λ exceeded 1e16 without an accepted
//!   step.
//!
//! The solver records why it stopped as an [`Exit`] value ([`LevenbergMarquardt::exit`]); the
//! text above is that value's [`Exit::text`], which argmin carries. [`Exit::is_converged`] tells
//! the converged reasons from the others.

mod exit;
mod solver;
mod walls;

pub(crate) use exit::Exit;
pub(crate) use solver::{LevenbergMarquardt, LmState};
pub(crate) use walls::Walls;
