//! `adhfit export lammps|liggghts|yade INPUT --output DIR`: a calibration (a fit report JSON
//! with the scenario of its fixed parameters, or a scenario TOML) handed to a DEM engine. The
//! files come from the library (`adhfit::fit::lammps_files`, `sample_files`,
//! `nearest_files`); this file parses, checks the outputs before any work and writes them.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use adhfit::fit::{lammps_files, nearest_files, sample_files, Calibration, Engine, ExportMode};
use adhfit::io::Scenario;
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};

use crate::cli::args::ModelArg;
use crate::cli::output::{check_outputs, write_atomic};

/// The engine to export to.
#[allow(missing_docs)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum EngineArg {
    Lammps,
    Liggghts,
    Yade,
}

/// The law `in.adhfit` makes active.
#[allow(missing_docs)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum ModeArg {
    Exact,
    Nearest,
}

/// Arguments of `adhfit export`.
#[derive(Args)]
pub(crate) struct ExportArgs {
    /// The engine: lammps (the exact law through the plugin), liggghts or yade (the nearest
    /// models at --load).
    #[arg(value_enum, ignore_case = true)]
    engine: EngineArg,
    /// A fit report (JSON, as `adhfit fit --output` writes it) or a scenario (TOML).
    input: PathBuf,
    /// The output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    output: PathBuf,
    /// lammps: the exact law (default) or the nearest built-in model as the active lines.
    #[arg(long, value_enum, ignore_case = true, default_value = "exact")]
    mode: ModeArg,
    /// With a fit report: the scenario that holds the parameters the fit kept fixed.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// The contact model (default: a fit report's, or AD1 for a scenario).
    #[arg(long, value_enum, ignore_case = true)]
    model: Option<ModelArg>,
    /// lammps with a fit report: N parameter sets drawn from the fit's covariance.
    #[arg(long, value_name = "N")]
    samples: Option<usize>,
    /// The seed of --samples.
    #[arg(long, requires = "samples", default_value_t = 1)]
    seed: u64,
    /// liggghts and yade: the calibration load F_N [N] the nearest model is fitted at.
    #[arg(long, value_name = "F_N", allow_hyphen_values = true)]
    load: Option<f64>,
}

/// The calibration of the input.
fn calibration(a: &ExportArgs) -> Result<Calibration> {
    let source = a.input.display().to_string();
    let model = a.model.map(Into::into);
    let is_json = a.input.extension().is_some_and(|e| e == "json");
    if is_json {
        let json =
            std::fs::read_to_string(&a.input).with_context(|| format!("reading {source}"))?;
        let Some(sc_path) = &a.scenario else {
            bail!(
                "{source}: a fit report holds only the fitted parameters: give --scenario with \
                 the fixed ones (radius, density, the other contact parameters)"
            );
        };
        let sc = Scenario::load(sc_path)?;
        Ok(Calibration::from_fit_report(&json, &sc, model, &source)?)
    } else {
        if a.scenario.is_some() {
            bail!("--scenario is for a fit report; {source} is a scenario itself");
        }
        let sc = Scenario::load(&a.input)?;
        Ok(Calibration::from_scenario(
            &sc,
            model.unwrap_or(adhfit::contact::Model::AD1),
            &source,
        )?)
    }
}

/// `adhfit export`.
pub(crate) fn run_export(a: ExportArgs, force: bool) -> Result<ExitCode> {
    match (a.engine, a.load) {
        (EngineArg::Lammps, Some(_)) => bail!("--load is for liggghts and yade"),
        (EngineArg::Liggghts | EngineArg::Yade, None) => {
            bail!("--load F_N: the nearest model is fitted at one calibration load")
        }
        (EngineArg::Liggghts | EngineArg::Yade, Some(_)) if a.samples.is_some() => {
            bail!("--samples is for lammps")
        }
        _ => {}
    }
    if a.output.exists() && !a.output.is_dir() {
        bail!("--output {}: not a folder", a.output.display());
    }
    let cal = calibration(&a)?;
    let mode = match a.mode {
        ModeArg::Exact => ExportMode::Exact,
        ModeArg::Nearest => ExportMode::Nearest,
    };
    let mut files = match (a.engine, a.load) {
        (EngineArg::Lammps, _) => lammps_files(&cal, mode)?,
        (EngineArg::Liggghts, Some(load)) => nearest_files(&cal, Engine::Liggghts, load)?,
        (EngineArg::Yade, Some(load)) => nearest_files(&cal, Engine::Yade, load)?,
        (_, None) => unreachable!("checked above"),
    };
    if let Some(n) = a.samples {
        if n == 0 {
            bail!("--samples must be at least 1");
        }
        files.extend(sample_files(&cal, mode, n, a.seed)?);
    }
    // Everything is computed: only now are folders made and files written.
    let paths: Vec<PathBuf> = files.iter().map(|f| a.output.join(&f.name)).collect();
    for p in &paths {
        if let Some(d) = p.parent() {
            std::fs::create_dir_all(d).with_context(|| format!("creating {}", d.display()))?;
        }
    }
    let outs: Vec<&Path> = paths.iter().map(PathBuf::as_path).collect();
    let mut inputs: Vec<&Path> = vec![&a.input];
    if let Some(s) = &a.scenario {
        inputs.push(s);
    }
    check_outputs(&outs, &inputs, force)?;
    for (f, p) in files.iter().zip(&paths) {
        write_atomic(p, f.text.as_bytes())?;
        println!("{}", p.display());
    }
    Ok(ExitCode::SUCCESS)
}
