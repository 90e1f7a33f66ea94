//! The problem: the joint weighted least-squares objective over every experiment
//! (`least_squares`: residuals, their exact dual-number Jacobian, the coordinates), its dense
//! Jacobian rows (`rows`) with their normal equations (`gram`) and the fixed parameters it starts from (`setup`: a scenario or a
//! probe and sample).

mod analytic;
mod cp_weights;
mod gram;
mod jacobian;
mod least_squares;
mod rows;
mod setup;

// The face: what users outside this module need.
pub use least_squares::Objective;
pub use rows::Rows;
pub(crate) use setup::in_scenario;
pub use setup::Setup;
pub(crate) use setup::STAND_IN_MODULUS;
pub(crate) use setup::START_ADHESION_DISTANCE;
pub(crate) use setup::START_ADHESION_FORCE;
pub(crate) use setup::START_HYSTERESIS_FACTOR;

// What the crate's face exports.
pub use setup::Parts;
