//! Command implementations of the binary: a file per command with its argument struct and
//! runner, plus the shared argument groups (`args.rs`, `integration.rs`) and output helpers
//! (`output.rs`). `fit` is three files (its arguments `fit_args.rs`, their plan `fit_plan.rs`,
//! the runner `fit.rs`) with `--batch` in `batch.rs` (and its map outputs in `map.rs`), and
//! `--report`'s directory and settings in `report.rs`;
//! `synth` runs its `--map` and `--lateral-loads` modes from `synth_map.rs` and
//! `synth_lateral.rs`; `exit.rs` is the exit status of a fit's verdict.

pub(crate) mod args;
pub(crate) mod batch;
pub(crate) mod bench;
pub(crate) mod convert;
pub(crate) mod critical;
pub(crate) mod exit;
pub(crate) mod export;
pub(crate) mod fit;
pub(crate) mod fit_args;
pub(crate) mod fit_plan;
pub(crate) mod info;
pub(crate) mod integration;
pub(crate) mod map;
pub(crate) mod output;
pub(crate) mod report;
pub(crate) mod simulate;
pub(crate) mod synth;
pub(crate) mod synth_lateral;
pub(crate) mod synth_map;
