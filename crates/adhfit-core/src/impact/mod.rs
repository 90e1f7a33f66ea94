//! The impact simulator: what is simulated (scene, start), where it is (state, mode), how it
//! moves (dynamics, step methods), what happens on the way (events, located by `locate`, and
//! the mode changes of `transition`), how the step is chosen (`control`), the stepper and the
//! one integrator loop shared by simulation and calibration, its observers (summary, trace,
//! record, event times), and the two studies built on it (a plain simulation, the critical
//! sticking velocity).

mod control;
#[cfg(feature = "dual")]
mod critical;
mod dynamics;
mod event;
mod integrator;
mod locate;
mod margin;
mod method;
mod observer;
mod options;
mod outcome;
mod record;
mod scene;
mod simulate;
mod state;
mod stepper;
mod summary;
mod times;
mod transition;

#[cfg(feature = "dual")]
pub use critical::{critical_velocity, Critical};
pub use event::EventKind;
pub use integrator::integrate;
pub use margin::{escape_margin, Margin};
#[cfg(feature = "dual")]
pub use margin::{escape_margin_slope, MarginSlope};
pub use method::Method;
pub use observer::{Observer, Sample};
pub use options::{Options, DEFAULT_TOLERANCE, DEFAULT_VERLET_FRACTION, MAX_STEP_FRACTION};
pub use outcome::{Outcome, Status, Work};
pub use record::{record, Recording};
pub use scene::{Scene, Start};
pub use simulate::simulate;
pub use state::{Mode, Vector};
pub use stepper::{Step, Stepper};
pub use summary::{Summary, SummaryRecorder, WorkReport};
pub use times::EventTimes;

// The face: what users outside this module need.
pub use record::Mark;
pub use record::Recorder;
pub use scene::Geometry;
pub use scene::lift_start;
pub use scene::lift_start_at_edge;
pub use state::H;
pub use state::OM;
pub use state::VN;
pub use state::VX;
pub use state::X;
