//! AFM data: the force-curve type and its invariants, and synthetic curves and maps. Reading and
//! writing curve files is in [`crate::io`].

pub mod contact_point;
pub mod curve;
pub mod features;
pub mod friction_loop;
pub mod noise;
pub mod robust;
pub mod synth;
pub mod synth_lateral;
pub mod synth_map;

pub use contact_point::{ContactEstimate, ContactPointMethod, RangeFrom};
pub use curve::{ForceCurve, Segments};
