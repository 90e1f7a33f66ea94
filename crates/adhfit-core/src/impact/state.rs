//! Where we are: the state vector and the contact mode (branch history, stick/slip).

use crate::contact::Branch;
use crate::real::Real;

/// Overlap h [m] (h = R − z; > 0 in contact).
pub const H: usize = 0;
/// Normal velocity ḣ [m/s], positive toward the plane (= −v_z).
pub const VN: usize = 1;
/// Work done by the normal force on the particle [J] (∫ F_N v_z dt).
pub(super) const WN: usize = 2;
/// Tangential position x [m].
pub const X: usize = 3;
/// Tangential velocity ẋ [m/s].
pub const VX: usize = 4;
/// Rotation angle θ about y [rad].
pub(super) const TH: usize = 5;
/// Angular velocity ω about y [rad/s].
pub const OM: usize = 6;
/// Tangential spring force F_T [N] (the integrated state while sticking).
pub(super) const FT: usize = 7;
/// Elastic tangential displacement δ_el [m] (∫ −dF_T / k_T over the contact).
pub(super) const DEL: usize = 8;
/// Work done by the tangential force and its torque on the particle [J] (∫ F_T v_c dt).
pub(super) const WT: usize = 9;
/// Length of the full state vector.
pub(super) const N: usize = 10;
/// Number of leading components a normal-only scene integrates.
pub(super) const N_NORMAL: usize = 3;

/// The state vector (see the index constants; a normal-only scene uses the first
/// [`N_NORMAL`] components only).
pub type Vector<T> = [T; N];

/// Tangential contact mode (docs/model.md §5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stick {
    /// The incremental spring sticks: dF_T = −k_T dδ.
    Stick,
    /// Gross slip with F_T = sign · F_T,crit; `sign` is ±1.
    Slip(f64),
    /// The friction limit is 0 (AD2 after point G): the spring slides freely, F_T = 0.
    Free,
}

impl Stick {
    /// Trace name: `stick`, `slip` or `free`.
    pub fn name(&self) -> &'static str {
        match self {
            Stick::Stick => "stick",
            Stick::Slip(_) => "slip",
            Stick::Free => "free",
        }
    }
}

/// The contact mode and its history values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mode<T> {
    /// Normal branch with h_U and F_d0.
    pub branch: Branch<T>,
    /// Tangential mode while in contact (oblique scene only).
    pub stick: Option<Stick>,
    /// Tangential position at contact start [m] (origin of δ).
    pub x_l: T,
    /// Rotation angle at contact start [rad] (origin of δ).
    pub th_l: T,
    /// Number of contacts begun so far.
    pub contacts: u32,
}

impl<T: Real> Mode<T> {
    /// The mode at the start of an impact: approaching, no contact yet.
    pub fn start() -> Self {
        Mode {
            branch: Branch::Approach,
            stick: None,
            x_l: T::zero(),
            th_l: T::zero(),
            contacts: 0,
        }
    }

    /// Applies `f` to the history values.
    pub fn map<U: Real>(&self, f: impl Fn(T) -> U) -> Mode<U> {
        Mode {
            branch: self.branch.map(&f),
            stick: self.stick,
            x_l: f(self.x_l),
            th_l: f(self.th_l),
            contacts: self.contacts,
        }
    }
}
