//! `adhfit._adhfit`, the extension module behind the Python package `adhfit` (python/adhfit/):
//! a thin layer over the library. Curves are read by the library's readers, fits go through
//! [`adhfit::fit::FitPlan`] (the plan the command line builds from its flags) and come back as
//! the same serialised reports the command line prints, simulations and synthetic curves
//! call the same functions as `adhfit simulate` and `adhfit synth`. No physics and no fitting
//! logic lives here: only the translation of Python arguments and the conversion of results
//! to numpy arrays and dictionaries. Long calls release the GIL.

use pyo3::prelude::*;

mod curve;
mod errors;
mod fitting;
mod settings;
mod simulation;

/// mimalloc: see Cargo.toml.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// The extension module: the `Curve` class, the functions, the exceptions.
#[pymodule]
fn _adhfit(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("Error", py.get_type::<errors::Error>())?;
    m.add("InputError", py.get_type::<errors::InputError>())?;
    m.add("SettingError", py.get_type::<errors::SettingError>())?;
    m.add("FitError", py.get_type::<errors::FitError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // The library's defaults behind `None` for the settings whose flag has a default value
    // (`--seed`, `--stride`): the same constants the command line shows in `--help`.
    let defaults = pyo3::types::PyDict::new(py);
    defaults.set_item("seed", adhfit::fit::FitPlan::DEFAULT_SEED)?;
    defaults.set_item("stride", adhfit::io::ReadOptions::DEFAULT_STRIDE)?;
    m.add("FIT_DEFAULTS", defaults)?;
    m.add_class::<curve::Curve>()?;
    m.add_function(wrap_pyfunction!(curve::read, m)?)?;
    m.add_function(wrap_pyfunction!(curve::recognise, m)?)?;
    m.add_function(wrap_pyfunction!(curve::curve_files, m)?)?;
    m.add_function(wrap_pyfunction!(fitting::fit, m)?)?;
    m.add_function(wrap_pyfunction!(fitting::fit_map, m)?)?;
    m.add_function(wrap_pyfunction!(fitting::write_report, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::synth, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::check_probe, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::check_scenario, m)?)?;
    Ok(())
}
