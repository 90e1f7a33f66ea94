//! AFM data: the force-curve type and its invariants, and synthetic curves and maps. Reading and
//! writing curve files is in [`crate::io`].

pub mod curve;
pub mod features;
pub mod noise;
pub mod robust;
pub mod synth;
pub mod synth_map;

pub use curve::{ForceCurve, Segments};
