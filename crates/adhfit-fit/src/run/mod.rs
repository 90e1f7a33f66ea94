//! The drivers, the only floor that loops over stages: the plan that turns files and
//! settings into a fit (`plan`, `experiments`), the fit with its refit loop (`fit`, `follow`),
//! the model selection of `--model auto` (`select`, with its JKR candidate `jkr_candidate`), and batches of curves (`batch`, `shard`).

mod batch;
mod experiments;
mod fit;
mod follow;
mod jkr_candidate;
mod plan;
mod select;
mod shard;

// What the crate's face exports.
pub use batch::fit_batch;
pub use batch::fit_batch_keeping;
pub use batch::fit_batch_shard;
pub use batch::fit_row;
pub use batch::fit_row_keeping;
pub use batch::BatchRow;
pub use batch::CurveValues;
pub use batch::Keep;
pub use batch::KeptRow;
pub use batch::Progress;
pub use batch::Status;
pub use experiments::FileExperiments;
pub use fit::fit;
pub use plan::is_contact_offset;
pub use plan::CurveOptions;
pub use plan::FitPlan;
pub use plan::LateralOptions;
pub use plan::Prepared;
pub use select::fit_curves;
pub use select::Fitted;
pub use shard::Shard;
