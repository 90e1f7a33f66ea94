//! `adhfit critical-velocity`: the critical sticking velocity of each model by safeguarded
//! Newton on simulated impacts (the escape margin and its exact derivative from dual numbers),
//! beside the closed form sqrt(2W/m), as a table or JSON.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use adhfit::contact::Model;
use adhfit::impact::{critical_velocity, Critical};
use anyhow::{bail, Context, Result};
use clap::Args;

use crate::cli::args::ModelsArg;
use crate::cli::integration::{setup, Integration, Setup, Velocities};

/// Arguments of `adhfit critical-velocity`.
#[derive(Args)]
pub(crate) struct CriticalArgs {
    /// Scenario file (TOML).
    scenario: PathBuf,
    /// Contact model: and, ad1, ad2, or all three (any case).
    #[arg(
        long,
        value_enum,
        ignore_case = true,
        hide_possible_values = true,
        default_value = "ad2"
    )]
    model: ModelsArg,
    /// Relative tolerance: the search stops when its Newton step, or its bracket of stuck and
    /// rebound speeds, is narrower than this fraction of the speed.
    #[arg(long, default_value_t = 1e-9, allow_hyphen_values = true)]
    rel_tol: f64,
    /// Print a JSON array of {model, simulated_m_s, closed_form_m_s, simulations} instead of
    /// the table.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    integration: Integration,
    #[command(flatten)]
    velocities: Velocities,
}

/// One model's result.
struct Row {
    model: Model,
    critical: Critical,
}

/// `adhfit critical-velocity`.
pub(crate) fn run_critical(a: CriticalArgs) -> Result<ExitCode> {
    let Setup {
        scenario: sc,
        start,
        options: opts,
    } = setup(&a.scenario, &a.integration, &a.velocities)?;
    if let Some(w) = sc.unused_start() {
        eprintln!("warning: {}: {w}", a.scenario.display());
    }
    if !(a.rel_tol > 0.0 && a.rel_tol < 0.1) {
        bail!("--rel-tol must be in (0, 0.1) (got {})", a.rel_tol);
    }
    let mut rows = Vec::new();
    for model in a.model.models() {
        let scene = sc.scene(model)?;
        let critical = critical_velocity(&scene, &start, &opts, a.rel_tol)
            .with_context(|| format!("model {model}"))?;
        rows.push(Row { model, critical });
    }
    let mut out = std::io::stdout().lock();
    if a.json {
        let v: Vec<serde_json::Value> = rows
            .iter()
            .map(|r| {
                serde_json::json!({
                    "model": r.model.to_string(),
                    "simulated_m_s": r.critical.simulated,
                    "closed_form_m_s": r.critical.closed_form,
                    "simulations": r.critical.simulations,
                })
            })
            .collect();
        writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
        return Ok(ExitCode::SUCCESS);
    }
    writeln!(
        out,
        "{:<6} {:>16} {:>16} {:>12} {:>12}",
        "model", "v_cr sim [m/s]", "sqrt(2W/m)", "rel. diff", "impacts"
    )?;
    for Row { model, critical: c } in &rows {
        let diff = if c.closed_form > 0.0 {
            format!("{:.2e}", (c.simulated - c.closed_form) / c.closed_form)
        } else {
            "-".into()
        };
        writeln!(
            out,
            "{:<6} {:>16.9} {:>16.9} {:>12} {:>12}",
            model.to_string(),
            c.simulated,
            c.closed_form,
            diff,
            c.simulations
        )?;
    }
    Ok(ExitCode::SUCCESS)
}
