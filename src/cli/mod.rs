//! Command implementations of the binary: one file per command with its argument struct and
//! runner (`fit.rs` also holds `synth`), plus the shared argument groups and output helpers.

pub(crate) mod args;
pub(crate) mod batch;
pub(crate) mod bench;
pub(crate) mod convert;
pub(crate) mod critical;
pub(crate) mod fit;
pub(crate) mod info;
pub(crate) mod integration;
pub(crate) mod map;
pub(crate) mod output;
pub(crate) mod simulate;
pub(crate) mod synth;
pub(crate) mod synth_lateral;
pub(crate) mod synth_map;
