//! `adhfit synth`: a synthetic approach/retract force curve from a scenario's parameters,
//! written as CSV with `#` lines recording what made it; with `--map`, a force map of such
//! curves as a JPK file (`cli/synth_map.rs`); with `--lateral-loads`, lateral force records
//! (`cli/synth_lateral.rs`). The flags every mode reads are [`SynthCommon`] (`cli/args.rs`).

use std::process::ExitCode;

use adhfit::afm::synthesize;
use adhfit::contact::Model;
use adhfit::io::Scenario;
use anyhow::Result;
use clap::Args;

use crate::cli::args::SynthCommon;
use crate::cli::output::{check_outputs, write_atomic};
use crate::cli::synth_lateral::{run_synth_lateral, LateralArgs};
use crate::cli::synth_map::{run_synth_map, MapArgs};

/// Arguments of `adhfit synth`.
#[derive(Args)]
pub(crate) struct SynthArgs {
    /// The flags of every mode.
    #[command(flatten)]
    pub common: SynthCommon,
    /// The map mode.
    #[command(flatten)]
    pub map: MapArgs,
    /// The lateral-record mode.
    #[command(flatten)]
    pub lateral: LateralArgs,
}

/// `adhfit synth`: writes the curve with `#` lines recording what made it.
pub(crate) fn run_synth(a: SynthArgs, force: bool) -> Result<ExitCode> {
    if !a.lateral.lateral_loads.is_empty() {
        if a.map.map.is_some() || a.common.max_load.is_some() {
            anyhow::bail!(
                "--lateral-loads writes lateral records: --map and --max-load belong to force \
                 curves"
            );
        }
        return run_synth_lateral(&a.common, &a.lateral, force);
    }
    if let Some(size) = a.map.map {
        return run_synth_map(&a.common, &a.map, size, force);
    }
    let a = &a.common;
    check_outputs(&[&a.output], &[a.scenario()], force)?;
    let sc = Scenario::load(a.scenario())?;
    let m = Model::from(a.model);
    let p = sc.scene(m)?.params;
    let opts = a.options();
    let name = a.output.display().to_string();
    let curve = synthesize(&name, &p, m.normal, &opts)?;
    let mut buf = Vec::new();
    use std::io::Write;
    writeln!(
        buf,
        "# adhfit synth {}: scenario {}, model {m}",
        env!("CARGO_PKG_VERSION"),
        a.scenario().display()
    )?;
    writeln!(
        buf,
        "# R_eff = {:e} m, E_star = {:e} Pa, a_F0 = {:e} m, F_L = {:e} N, W = {:e} J, k_H = {}",
        p.r_eff,
        p.e_star,
        p.a_f0,
        p.f_l,
        p.w,
        p.k_h().map_or("-".into(), |k| format!("{k:e}"))
    )?;
    writeln!(
        buf,
        "# max load {:e} N, {} points per segment, noise sigma {:e} N, seed {}, contact offset {:e} m, force offset {:e} N",
        opts.max_load, a.points, a.noise, a.seed, a.contact_offset, a.force_offset
    )?;
    adhfit::io::write_csv(&curve, &mut buf)?;
    write_atomic(&a.output, &buf)?;
    println!("wrote {} ({} points)", a.output.display(), curve.h.len());
    Ok(ExitCode::SUCCESS)
}
