//! AFM data: the force-curve type and its invariants, and synthetic curves. Reading and
//! writing curve files is in [`crate::io`].

pub mod curve;
pub mod features;
pub mod synth;

pub use curve::{ForceCurve, Segments};
