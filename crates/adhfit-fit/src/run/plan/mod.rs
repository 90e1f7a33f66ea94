//! A fit described by files and settings, as a front end gives them (`fit_plan`: the plan and
//! its preparation; `options`: the curve and lateral options; `checks`: the checks of the
//! settings; `prepared`: the checked plan and the objective of its curves).

mod checks;
mod fit_plan;
mod options;
mod prepared;

pub use fit_plan::FitPlan;
pub use options::{is_contact_offset, CurveOptions, LateralOptions};
pub use prepared::Prepared;
