//! The exceptions: `adhfit.Error` and its subclasses `InputError` (a file that cannot be read
//! or parsed, a value outside its physical range), `SettingError` (a refused setting or
//! combination, a refused experiment) and `FitError` (a simulation or the optimiser failed),
//! as the command line's exit codes sort the library's errors (2 for the first two, 1 for the
//! last). The message is the command line's, causes included.

use pyo3::exceptions::PyException;
use pyo3::{create_exception, PyErr};

create_exception!(
    adhfit,
    Error,
    PyException,
    "Base class of adhfit's errors; the message is the command line's."
);
create_exception!(
    adhfit,
    InputError,
    Error,
    "A file cannot be read or parsed, or a value is outside its physical range (the command line exits 2)."
);
create_exception!(
    adhfit,
    SettingError,
    Error,
    "A setting, a combination of settings or an experiment is refused (the command line exits 2)."
);
create_exception!(
    adhfit,
    FitError,
    Error,
    "A simulation or the optimiser failed (the command line exits 1)."
);

/// The Python exception of a library error, with the command line's message.
pub fn to_py(e: adhfit::Error) -> PyErr {
    let msg = e.with_causes();
    match e {
        adhfit::Error::Simulation(_) | adhfit::Error::Fit(_) => FitError::new_err(msg),
        adhfit::Error::Setting { .. } | adhfit::Error::Experiment { .. } => {
            SettingError::new_err(msg)
        }
        _ => InputError::new_err(msg),
    }
}

/// A refused argument `name` of a binding function (what the command line refuses as a usage
/// error): a [`SettingError`] `name: reason`.
pub fn setting(name: &str, reason: impl std::fmt::Display) -> PyErr {
    SettingError::new_err(format!("{name}: {reason}"))
}

/// `Result<T, adhfit::Error>` to `PyResult<T>`.
pub trait OrPy<T> {
    /// The value, or the error as its Python exception.
    fn or_py(self) -> pyo3::PyResult<T>;
}

impl<T> OrPy<T> for adhfit::Result<T> {
    fn or_py(self) -> pyo3::PyResult<T> {
        self.map_err(to_py)
    }
}
