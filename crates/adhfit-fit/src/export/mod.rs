//! The hand-off to DEM engines: a calibration (a fit report, or a scenario) written as LAMMPS
//! input for the exact law (the plugin of `plugins/lammps/`) with the nearest built-in models
//! as comments (`lammps.rs`), parameter sets drawn from the fit's covariance
//! (`samples.rs`), and the nearest models of LIGGGHTS and Yade at one calibration load
//! (`nearest.rs`). `calibration.rs` reads what is exported.

mod calibration;
mod lammps;
mod nearest;
mod samples;

pub use calibration::{Calibration, Spread};
pub use lammps::{lammps_files, ExportMode, ExportedFile};
pub use nearest::{nearest_files, Engine};
pub use samples::sample_files;
