//! `adhfit synth --lateral-loads …`: synthetic AFM lateral force records (friction loops) from
//! a scenario's parameters, in the lateral CSV layout (`afm::synth_lateral`).

use std::process::ExitCode;

use adhfit::afm::{synthesize_lateral, write_lateral_csv, LateralSynthOptions};
use adhfit::contact::Model;
use adhfit::io::Scenario;
use anyhow::Result;
use clap::Args;

use crate::cli::args::{metres, newtons, newtons_per_metre, SynthCommon};
use crate::cli::output::{check_outputs, write_atomic};

/// The lateral-record mode of `adhfit synth`.
#[derive(Args, Clone, Debug)]
pub(crate) struct LateralArgs {
    /// Write lateral force records (friction loops) instead of a force curve: the normal load
    /// set points [N], comma-separated, one record each (e.g. 20e-9,50e-9,100e-9).
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "N,...",
        allow_hyphen_values = true,
        value_parser = newtons
    )]
    pub lateral_loads: Vec<f64>,
    /// With --lateral-loads: all records in one contact (a load sequence, lowered loads on the
    /// AD unloading branch) instead of a fresh contact each.
    #[arg(long)]
    pub within_contact: bool,
    /// With --lateral-loads: ramp amplitude A [m] (the base moves 0, +A, −A, 0 per cycle).
    #[arg(long, default_value_t = 1e-9, allow_hyphen_values = true, value_parser = metres)]
    pub amplitude: f64,
    /// With --lateral-loads: cycles per record.
    #[arg(long, default_value_t = 2, allow_hyphen_values = true)]
    pub cycles: usize,
    /// With --lateral-loads: lateral stiffness of lever and tip in series [N/m] (default:
    /// rigid).
    #[arg(long, allow_hyphen_values = true, value_parser = newtons_per_metre)]
    pub k_lat: Option<f64>,
    /// With --lateral-loads: initial tangential force [N] of each fresh contact.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, value_parser = newtons)]
    pub f_init: f64,
}

/// Writes the lateral records of `l` (with the shared flags `a`) with `#` lines recording what
/// made them.
pub(crate) fn run_synth_lateral(a: &SynthCommon, l: &LateralArgs, force: bool) -> Result<ExitCode> {
    check_outputs(&[&a.output], &[a.scenario()], force)?;
    let sc = Scenario::load(a.scenario())?;
    let m = Model::from(a.model);
    let p = sc.scene(m)?.params;
    let opts = LateralSynthOptions {
        loads: l.lateral_loads.clone(),
        within_contact: l.within_contact,
        amplitude: l.amplitude,
        cycles: l.cycles,
        points_per_cycle: a.points,
        k_lat: l.k_lat,
        f_init: l.f_init,
        force_offset: a.force_offset,
        noise: a.noise,
        seed: a.seed,
    };
    let records = synthesize_lateral(&p, m, &opts)?;
    let mut buf = Vec::new();
    use std::io::Write;
    writeln!(
        buf,
        "# adhfit synth {}: lateral records, scenario {}, model {m}",
        env!("CARGO_PKG_VERSION"),
        a.scenario().display()
    )?;
    writeln!(
        buf,
        "# R_eff = {:e} m, E_star = {:e} Pa, G_eff = {:e} Pa, mu = {}, a_F0 = {:e} m, F_L = {:e} N, W = {:e} J",
        p.r_eff, p.e_star, p.g_eff, p.mu, p.a_f0, p.f_l, p.w
    )?;
    writeln!(
        buf,
        "# amplitude {:e} m, {} cycles of {} points, k_lat {}, f_init {:e} N, offset {:e} N, noise sigma {:e} N, seed {}, {}",
        opts.amplitude,
        opts.cycles,
        opts.points_per_cycle,
        opts.k_lat.map_or("rigid".into(), |k| format!("{k:e} N/m")),
        opts.f_init,
        opts.force_offset,
        opts.noise,
        opts.seed,
        if opts.within_contact { "one contact" } else { "a fresh contact per record" }
    )?;
    write_lateral_csv(&records, &mut buf)?;
    write_atomic(&a.output, &buf)?;
    let n: usize = records.iter().map(|r| r.x.len()).sum();
    println!(
        "wrote {} ({} records, {n} samples)",
        a.output.display(),
        records.len()
    );
    Ok(ExitCode::SUCCESS)
}
