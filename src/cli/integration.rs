//! The argument groups `simulate` and `critical-velocity` share (integration method and
//! setting, start velocities) and [`setup`], which writes them into the scenario so that the
//! library applies its own defaults and checks once.

use std::path::Path;

use adhfit::contact::Model;
use adhfit::impact::{Options, Start};
use adhfit::io::{IntegrationMethod, Scenario};
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};

use crate::cli::args::{metres_per_second, seconds};

/// The integration method chosen on the command line.
// Variants without doc comments: clap would print them in `--help` as value descriptions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
#[allow(missing_docs)]
pub enum MethodArg {
    Verlet,
    Dopri5,
}

impl From<MethodArg> for IntegrationMethod {
    fn from(m: MethodArg) -> IntegrationMethod {
        match m {
            MethodArg::Verlet => IntegrationMethod::Verlet,
            MethodArg::Dopri5 => IntegrationMethod::Dopri5,
        }
    }
}

/// `--method`, `--dt`, `--tol`.
#[derive(Args)]
pub(crate) struct Integration {
    /// Integration method (default: the scenario's, else dopri5).
    #[arg(long, value_enum, ignore_case = true)]
    pub method: Option<MethodArg>,
    /// Verlet time step [s] (default 1/4000 of the Hertz contact time).
    #[arg(
        long,
        conflicts_with = "tol",
        allow_hyphen_values = true,
        value_parser = seconds
    )]
    pub dt: Option<f64>,
    /// Dormand–Prince tolerance (default 1e-9).
    #[arg(long, allow_hyphen_values = true)]
    pub tol: Option<f64>,
}

/// `--vn`, `--vt`, `--omega`.
#[derive(Args)]
pub(crate) struct Velocities {
    /// Normal impact velocity [m/s] (overrides the scenario).
    #[arg(long, allow_hyphen_values = true, value_parser = metres_per_second)]
    pub vn: Option<f64>,
    /// Tangential impact velocity [m/s].
    #[arg(long, allow_hyphen_values = true, value_parser = metres_per_second)]
    pub vt: Option<f64>,
    /// Initial angular velocity [rad/s].
    #[arg(long, allow_hyphen_values = true)]
    pub omega: Option<f64>,
}

/// A scenario with the command-line values written in, its start and its options.
pub(crate) struct Setup {
    /// The scenario after the overrides.
    pub scenario: Scenario,
    /// Its start values.
    pub start: Start<f64>,
    /// Its integration options.
    pub options: Options,
}

/// Scenario, start and options after the command-line overrides, which are written into the
/// scenario so that the library applies its own defaults and checks once.
pub(crate) fn setup(path: &Path, integ: &Integration, vel: &Velocities) -> Result<Setup> {
    let mut sc = Scenario::load(path)?;
    let imp = &mut sc.impact;
    imp.normal_velocity_m_s = vel.vn.unwrap_or(imp.normal_velocity_m_s);
    imp.tangential_velocity_m_s = vel.vt.unwrap_or(imp.tangential_velocity_m_s);
    imp.angular_velocity_rad_s = vel.omega.unwrap_or(imp.angular_velocity_rad_s);
    let g = &mut sc.integration;
    if let Some(m) = integ.method {
        // Choosing a method on the command line drops the other method's setting of the file.
        g.method = Some(m.into());
        match m {
            MethodArg::Verlet => g.tolerance = None,
            MethodArg::Dopri5 => g.time_step_s = None,
        }
    }
    g.time_step_s = integ.dt.or(g.time_step_s);
    g.tolerance = integ.tol.or(g.tolerance);
    let scene = sc
        .scene(Model::AD2)
        .with_context(|| format!("{} with the command-line values", path.display()))?;
    let options = sc
        .options(&scene)
        .context("--dt sets integration.time_step_s, --tol sets integration.tolerance")?;
    Ok(Setup {
        start: sc.start(),
        options,
        scenario: sc,
    })
}
