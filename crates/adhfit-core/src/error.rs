//! The library's error type: one enum whose variants say what failed and where (which
//! parameter, file and line, setting or experiment), so front ends choose exit codes and
//! messages by matching, never by reading text.

use std::fmt;
use std::path::PathBuf;

/// Everything that can go wrong in adhfit. Errors carry the place (file, field) and the reason.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is outside its physical range.
    #[error("{field}: {reason}")]
    InvalidParameter {
        /// Dotted name of the field, e.g. `contact.adhesion_force_n`.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A file is not valid in its format: TOML that does not match the layout, a data file
    /// with a bad line, a figure that could not be drawn into it.
    #[error("{}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// The reason, naming line and column where known.
        message: String,
    },
    /// A setting or a combination of inputs is refused (integration options that cannot give
    /// a trustworthy answer, a fit with nothing to fit, a fitting range that keeps no points).
    #[error("{}", Prefixed(.setting, .reason))]
    Setting {
        /// The setting: a dotted file key (`integration.tolerance`), a quantity, or empty
        /// where the refusal concerns the inputs as a whole.
        setting: String,
        /// Why it is refused.
        reason: String,
    },
    /// An experiment of a fit is refused (its data or options).
    #[error("experiment \"{name}\": {reason}")]
    Experiment {
        /// The experiment's name (the data file for curves).
        name: String,
        /// Why.
        reason: String,
    },
    /// The simulation did not finish (time or event budget exhausted, non-finite state).
    #[error("simulation failed: {0}")]
    Simulation(SimulationFailure),
    /// The optimiser could not run (every evaluation failed, or an internal error).
    #[error("fit failed: {0}")]
    Fit(String),
}

/// Why a simulation did not finish.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum SimulationFailure {
    /// The interaction did not end within the time or step limit.
    Budget {
        /// The simulated time limit [s].
        max_time: f64,
        /// Accepted steps taken.
        steps: u64,
        /// Time reached [s].
        t: f64,
        /// Overlap there [m].
        h: f64,
    },
    /// The adaptive step fell below 1e-14 of the contact time.
    StepUnderflow {
        /// Time [s].
        t: f64,
    },
    /// A step produced a non-finite state.
    NonFinite {
        /// Time [s].
        t: f64,
    },
    /// A prediction of an experiment needs something the simulated motion does not have (a
    /// contact duration of a particle that sticks, samples after the stuck verdict).
    Experiment {
        /// The experiment's name.
        name: String,
        /// What is missing.
        reason: String,
    },
    /// A search over simulations (the critical velocity's Newton search) found no answer.
    Search(String),
}

impl fmt::Display for SimulationFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimulationFailure::Budget {
                max_time,
                steps,
                t,
                h,
            } => write!(
                f,
                "the interaction did not end within {max_time:e} s and {steps} steps (at t = \
                 {t:e} s, h = {h:e} m)"
            ),
            SimulationFailure::StepUnderflow { t } => {
                write!(f, "step size underflow at t = {t:e} s")
            }
            SimulationFailure::NonFinite { t } => write!(f, "non-finite state at t = {t:e} s"),
            SimulationFailure::Experiment { name, reason } => {
                write!(f, "experiment \"{name}\": {reason}")
            }
            SimulationFailure::Search(s) => f.write_str(s),
        }
    }
}

/// `setting: reason`, or the reason alone for an empty setting.
struct Prefixed<'a>(&'a String, &'a String);

impl fmt::Display for Prefixed<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0.is_empty() {
            true => f.write_str(self.1),
            false => write!(f, "{}: {}", self.0, self.1),
        }
    }
}

/// Result with the crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An invalid parameter `field` (a dotted name) with the reason.
    pub fn param(field: &str, reason: impl Into<String>) -> Self {
        Error::InvalidParameter {
            field: field.to_string(),
            reason: reason.into(),
        }
    }

    /// A refused setting `setting` (empty: the inputs as a whole).
    pub fn setting(setting: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Setting {
            setting: setting.into(),
            reason: reason.into(),
        }
    }

    /// A refused experiment.
    pub fn experiment(name: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Experiment {
            name: name.into(),
            reason: reason.into(),
        }
    }

    /// Whether the error is a failure of the computation (simulation or optimiser) rather
    /// than of the inputs: front ends exit 1 for these, 2 for bad input.
    pub fn is_computation(&self) -> bool {
        matches!(self, Error::Simulation(_) | Error::Fit(_))
    }

    /// The message with its causes (an I/O error's), each once, as the command line prints
    /// it after `error: ` and the Python bindings raise it.
    pub fn with_causes(&self) -> String {
        let mut msg = self.to_string();
        let mut cause = std::error::Error::source(self);
        while let Some(c) = cause {
            let c_text = c.to_string();
            if !msg.contains(&c_text) {
                msg = format!("{msg}: {c_text}");
            }
            cause = c.source();
        }
        msg
    }
}
