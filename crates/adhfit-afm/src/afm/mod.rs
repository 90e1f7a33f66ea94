//! AFM data: the force-curve type and its invariants, and synthetic curves and maps. Reading and
//! writing curve files is in [`crate::io`].
//!
//! The files of `afm/` itself hold the curve type, its data features and noise, the robust
//! statistics they share, friction loops and synthetic curves, records and maps; the one
//! sub-folder, `contact_point/`, the contact-point estimators, stands above them (it reads a
//! curve's features; no file of `afm/` imports it).
//!
//! Architecture invariant: afm (its own files) < afm/contact_point
//! Architecture invariant: a file imports only from its own folder and from folders before it.
//! Architecture invariant: afm never imports io.

mod contact_point;
mod curve;
mod features;
mod friction_loop;
mod noise;
mod robust;
mod smooth;
mod synth;
mod synth_lateral;
mod synth_map;
mod turning;

pub use contact_point::{ContactEstimate, ContactPointMethod, RangeFrom};
pub use curve::{ForceCurve, Segments};

// The face: what users outside this module need.
pub use contact_point::{estimate, estimate_with};
pub(crate) use curve::{check, Naming};
pub use curve::{min_max, Columns, MIN_POINTS};
pub use features::{
    check_indentation, check_scales, check_unit_slip, check_units, features, indentation_and_force,
    noise_estimate,
};
pub use friction_loop::{loop_height, stick_slope};
pub use noise::{autocorrelation, baseline_noise, NoiseEstimate, NoiseMethod};
pub use robust::median;
pub use smooth::{smooth_height, HeightSmoothing};
pub use synth::{overlap_at_load, synthesize, SynthOptions};
pub use synth_lateral::{synthesize_lateral, triangle, write_lateral_csv, LateralSynthOptions};
pub use synth_map::{Pattern, SynthMap, Variation};
pub use turning::{into_sample, turning_point, turns_back};

// Types that appear in the face (fields, arguments, results), so users can name them.
pub use features::CurveFeatures;
pub use noise::LongRun;
pub use synth_lateral::SyntheticRecord;
