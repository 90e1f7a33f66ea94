//! The drivers, the only floor that loops over stages: the plan that turns files and
//! settings into a fit (`plan`, `experiments`), the fit with its refit loop (`fit`, `follow`),
//! the model selection of `--model auto` (`select`), and batches of curves (`batch`, `shard`).

pub(crate) mod batch;
pub(crate) mod experiments;
pub(crate) mod follow;
pub(crate) mod plan;
pub(crate) mod select;
pub(crate) mod shard;
