//! The problem: the joint weighted least-squares objective over every experiment
//! (`least_squares`: residuals, their exact dual-number Jacobian, the coordinates), its dense
//! Jacobian rows (`rows`) and the fixed parameters it starts from (`setup`: a scenario or a
//! probe and sample).

pub(crate) mod least_squares;
pub(crate) mod rows;
pub(crate) mod setup;
