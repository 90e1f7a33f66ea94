//! Integration tests (one binary, topic modules).

mod cli;
mod cli_io;
mod closed_forms;
mod common;
mod convergence;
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
mod laws;
mod map;
mod noise;
mod objective;
mod probe;
mod range;
mod reference;
mod scenes;
mod sequence;
mod strength;
