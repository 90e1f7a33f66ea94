//! The contact model of docs/model.md §4–5: its parameters, which laws are active, and the laws
//! themselves as small pure functions generic over [`Real`](crate::Real), plus the
//! quasi-static paths (F_N(h) along an AFM curve, F_T(x) along a lateral record at a held load).

mod energy;
mod jkr;
mod lateral;
mod load_control;
mod model;
mod normal;
mod overlap;
mod params;
mod path;
mod path_jacobian;
mod tangential;
mod tip;

pub use energy::{approach_potential, outgoing_potential};
pub use jkr::{jkr_contact_radius, jkr_force, jkr_force_at, jkr_work_of_adhesion};
pub use lateral::{
    effective_stiffness, friction_force, lateral_path, LateralContact, LateralRecord,
    RecordResponse,
};
pub use load_control::{loading_overlap, unloading_overlap, Held, LoadControl, Unholdable};
pub use model::{FrictionLimit, Model, NormalModel};
pub use normal::{
    attraction, attraction_slope, dissipation_amplitude, dissipation_force, hertz, hertz_slope,
    normal_force, normal_force_at, Branch,
};
pub use overlap::Overlap;
pub use params::Params;
pub use tangential::{
    coulomb, coulomb_at, friction_limit, return_map, tangential_stiffness, Coulomb, Effective,
    ReturnMap, Tangent,
};

// The face: what users outside this module need.
pub use params::{
    compliance, effective_modulus, effective_modulus_with, mindlin_shear_modulus, non_negative,
    positive, HERTZ_TIME_FACTOR,
};
pub use path::{path_force, path_force_into};
pub use path_jacobian::{path_force_gradient_into, PathGradient, PointGradient};
pub use tip::Tip;
