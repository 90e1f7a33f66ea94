//! Integration tests (one binary, topic modules).
// Test functions are exempt from the function-length limit of the library code.
#![allow(clippy::too_many_lines)]

mod analytic_jacobian;
mod architecture;
mod auto;
mod cli;
mod cli_io;
mod closed_forms;
mod common;
mod contact_point;
mod convergence;
mod critical;
mod doc_commands;
mod export;
mod figures;
mod fit;
mod fit_defects;
mod fuzz;
mod fuzz_jpk;
mod gradient;
mod hard;
mod heatmap;
mod info_convert;
mod jpk;
mod jpk_write;
mod lateral;
mod lateral_cli;
mod lateral_figure;
mod lateral_fit;
mod lateral_io;
mod laws;
mod map;
mod noise;
mod objective;
mod prefix_prediction;
mod probe;
mod range;
mod real_curves;
mod reference;
mod scenes;
mod sequence;
mod shard;
mod strength;
mod synth_lateral;
mod verdict;
