//! Command implementations of the binary: one file per command with its argument struct and
//! runner (`fit.rs` also holds `synth`), plus the shared argument groups and output helpers.

pub mod args;
pub mod batch;
pub mod bench;
pub mod convert;
pub mod critical;
pub mod fit;
pub mod info;
pub mod integration;
pub mod map;
pub mod output;
pub mod simulate;
pub mod synth;
pub mod synth_lateral;
pub mod synth_map;
