//! The history one contact carries between steps, and its flat form of [`STATE_LEN`] numbers
//! (what an engine stores per contact and moves between processes with its atoms).

use crate::contact::Branch;
use crate::dem::vec3::Vec3;
use crate::real::{c, Real};

/// Numbers in the flat form of a [`ContactState`]: the branch code, its two history values
/// (h_U [m], F_d0 [N]; 0 where the branch has none) and the tangential force (3).
pub const STATE_LEN: usize = 6;

/// The branch codes of the flat form, in order: approach (or no contact), loading,
/// unloading, detachment.
pub const BRANCH_CODES: [&str; 4] = ["approach", "loading", "unloading", "detachment"];

/// One contact's history: the normal branch with its h_U and F_d0 (docs/model.md §4) and the
/// tangential spring force F_T [N] on body i, a vector in the tangent plane of the last step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactState<T> {
    /// The normal branch.
    pub branch: Branch<T>,
    /// The tangential force F_T [N] on body i (0 out of contact).
    pub f_t: Vec3<T>,
}

impl<T: Real> ContactState<T> {
    /// A pair that has not interacted (or has left the range): approach, no tangential force.
    pub fn fresh() -> Self {
        ContactState {
            branch: Branch::Approach,
            f_t: [T::zero(); 3],
        }
    }

    /// Whether the state is [`ContactState::fresh`]: an engine need not store it.
    pub fn is_fresh(&self) -> bool {
        matches!(self.branch, Branch::Approach)
    }

    /// The flat form: `[code, h_U, F_d0, F_T,x, F_T,y, F_T,z]` (code as in [`BRANCH_CODES`]).
    pub fn to_flat(&self) -> [T; STATE_LEN] {
        let z = T::zero();
        let (code, a, b) = match self.branch {
            Branch::Approach => (0.0, z, z),
            Branch::Loading => (1.0, z, z),
            Branch::Unloading { h_u, f_d0 } => (2.0, h_u, f_d0),
            Branch::Detachment { f_d0 } => (3.0, z, f_d0),
        };
        [c(code), a, b, self.f_t[0], self.f_t[1], self.f_t[2]]
    }

    /// The state of a flat form, or `None` where the code is not one of [`BRANCH_CODES`] or a
    /// value is not finite.
    pub fn from_flat(v: &[T; STATE_LEN]) -> Option<Self> {
        if !v.iter().all(|x| x.re().is_finite()) {
            return None;
        }
        let code = v[0].re();
        let k = code as i64;
        if (code - k as f64).abs() > 0.0 {
            return None;
        }
        let branch = match k {
            0 => Branch::Approach,
            1 => Branch::Loading,
            2 => Branch::Unloading {
                h_u: v[1],
                f_d0: v[2],
            },
            3 => Branch::Detachment { f_d0: v[2] },
            _ => return None,
        };
        Some(ContactState {
            branch,
            f_t: [v[3], v[4], v[5]],
        })
    }
}
