//! AFM data: the force-curve type and its invariants, and synthetic curves and maps. Reading and
//! writing curve files is in [`crate::io`].

mod contact_point;
mod curve;
mod features;
mod friction_loop;
mod noise;
mod robust;
mod synth;
mod synth_lateral;
mod synth_map;

pub use contact_point::{ContactEstimate, ContactPointMethod, RangeFrom};
pub use curve::{ForceCurve, Segments};

// The face: what users outside this module need.
pub use contact_point::estimate;
pub use curve::Columns;
pub use curve::MIN_POINTS;
pub(crate) use curve::Naming;
pub(crate) use curve::check;
pub use curve::min_max;
pub use features::check_units;
pub use features::features;
pub use features::noise_estimate;
pub use friction_loop::loop_height;
pub use friction_loop::stick_slope;
pub use noise::NoiseEstimate;
pub use noise::NoiseMethod;
pub use noise::autocorrelation;
pub use noise::baseline_noise;
pub use robust::median;
pub use synth::SynthOptions;
pub use synth::overlap_at_load;
pub use synth::synthesize;
pub use synth_lateral::LateralSynthOptions;
pub use synth_lateral::synthesize_lateral;
pub use synth_lateral::triangle;
pub use synth_lateral::write_lateral_csv;
pub use synth_map::Pattern;
pub use synth_map::SynthMap;
pub use synth_map::Variation;
