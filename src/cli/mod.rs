//! Command implementations of the binary (argument types live in `main.rs`).

pub mod args;
pub mod batch;
pub mod bench;
pub mod fit;
pub mod output;
pub mod synth;
