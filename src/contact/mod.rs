//! The contact laws of MODEL.md §3–4: small pure functions, generic over [`Real`](crate::Real).

pub mod curve;
pub mod energy;
pub mod normal;
pub mod tangential;

pub use energy::{approach_potential, outgoing_potential};
pub use normal::{
    attraction, attraction_slope, dissipation_amplitude, dissipation_force, hertz, hertz_slope,
    normal_force, Branch,
};
pub use tangential::{friction_limit, return_map, tangential_stiffness, Effective, ReturnMap};
