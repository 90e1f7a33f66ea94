//! The contact law for an external fixed-step integrator (a DEM engine such as LAMMPS): one
//! call per contact and step takes the contact's history, the overlap, the relative velocity of
//! the contact points, the contact normal and the step, and returns the force, the torques and
//! the new history. It is the same law as the event-located integrator of [`impact`]: the
//! normal branches and their transitions are [`Branch`]'s, the friction limit is
//! [`coulomb`], the stick/slip update is [`return_map`] on 3-vectors (all in [`contact`]);
//! what this module adds is only the fixed-step bookkeeping (a transition is taken when a step
//! crosses it), the rotation of the stored tangential force into the current tangent plane and
//! the torque arms.
//!
//! [`impact`]: crate::impact
//! [`contact`]: crate::contact
//! [`Branch`]: crate::contact::Branch
//! [`coulomb`]: crate::contact::coulomb
//! [`return_map`]: crate::contact::return_map

mod state;
mod step;
mod vec3;

#[cfg(test)]
mod tests;

pub use state::{ContactState, BRANCH_CODES, STATE_LEN};
pub use step::{contact_point_velocity, contact_step, ContactInput, ContactOutput};
pub use vec3::Vec3;
