//! Integration tests (one binary, topic modules).

mod cli;
mod closed_forms;
mod common;
mod convergence;
mod gradient;
mod hard;
mod laws;
mod reference;
mod scenes;
mod sequence;
