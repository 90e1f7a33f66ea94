//! # adhfit-afm
//!
//! AFM data for adhfit: [`afm`] holds the force-curve type, its data features (baseline,
//! noise, contact point), friction loops and synthetic curves and maps; [`io`] the file
//! formats behind one registry (JPK archives, unit-header CSV, afmformats exports), the
//! scenario, probe and experiment TOML files, lateral records and force histories, and the
//! staged (atomic) outputs. It stands on `adhfit-core` only.
#![deny(clippy::float_cmp)]
// Units are written in brackets ([N], [m]); they are not links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod afm;
pub mod io;
