//! AFM data: the force-curve type and its invariants, and synthetic curves.

pub mod curve;
pub mod features;
pub mod synth;

pub use curve::ForceCurve;
