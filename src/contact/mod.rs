//! The contact model of MODEL.md §3–4: its parameters, which laws are active, and the laws
//! themselves as small pure functions generic over [`Real`](crate::Real), plus the
//! quasi-static paths (F_N(h) along an AFM curve).

pub mod energy;
pub mod model;
pub mod normal;
pub mod params;
pub mod path;
pub mod tangential;

pub use energy::{approach_potential, outgoing_potential};
pub use model::{FrictionLimit, Model, NormalModel};
pub use normal::{
    attraction, attraction_slope, dissipation_amplitude, dissipation_force, hertz, hertz_slope,
    normal_force, Branch,
};
pub use params::Params;
pub use tangential::{friction_limit, return_map, tangential_stiffness, Effective, ReturnMap};
