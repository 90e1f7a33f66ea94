//! The library's error type.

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
    /// A scenario file is not valid TOML or does not match the layout.
    #[error("{}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message (with line and column where known).
        message: String,
    },
    /// A setting or a combination of inputs is refused (integration options that cannot give
    /// a trustworthy answer, a fit with nothing to fit, a fitting range that keeps no points).
    #[error("{0}")]
    Setting(String),
    /// The simulation did not finish (time or event budget exhausted, non-finite state).
    #[error("simulation failed: {0}")]
    Simulation(String),
    /// The optimiser could not run (every evaluation failed, or an internal error).
    #[error("fit failed: {0}")]
    Fit(String),
}

/// Result with the crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub(crate) fn param(field: &str, reason: impl Into<String>) -> Self {
        Error::InvalidParameter {
            field: field.to_string(),
            reason: reason.into(),
        }
    }
}
