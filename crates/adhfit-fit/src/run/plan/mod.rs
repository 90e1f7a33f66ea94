//! A fit described by files and settings, as a front end gives them (`options`: the plan and
//! its curve and lateral options; `prepare`: its preparation; `checks`: the checks of the
//! settings; `prepared`: the checked plan and the objective of its curves).

mod checks;
mod options;
mod prepare;
mod prepared;

pub use options::{is_contact_offset, CurveOptions, FitPlan, LateralOptions};
pub use prepared::Prepared;
