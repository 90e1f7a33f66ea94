//! `adhfit synth`: a synthetic approach/retract force curve from a scenario's parameters,
//! written as CSV with `#` lines recording what made it; with `--map`, a force map of such
//! curves as a JPK file (`cli/synth_map.rs`).

use std::path::PathBuf;
use std::process::ExitCode;

use adhfit::afm::{synthesize, SynthOptions};
use adhfit::contact::Model;
use adhfit::io::Scenario;
use anyhow::Result;
use clap::Args;

use crate::cli::args::ModelArg;
use crate::cli::output::{check_outputs, write_atomic};
use crate::cli::synth_lateral::{run_synth_lateral, LateralArgs};
use crate::cli::synth_map::{run_synth_map, MapArgs};

/// Arguments of `adhfit synth`.
#[derive(Args)]
pub(crate) struct SynthArgs {
    /// Scenario with the parameters that make the curve.
    #[arg(long)]
    pub scenario: PathBuf,
    /// Maximum force at the turning point [N] (a force curve; not with --lateral-loads).
    #[arg(
        long,
        allow_hyphen_values = true,
        required_unless_present = "lateral_loads"
    )]
    pub max_load: Option<f64>,
    /// Standard deviation of Gaussian force noise [N].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub noise: f64,
    /// Points per segment.
    #[arg(long, default_value_t = 1000, allow_hyphen_values = true)]
    pub points: usize,
    /// Noise seed.
    #[arg(long, default_value_t = 1, allow_hyphen_values = true)]
    pub seed: u64,
    /// Contact model: and, ad1 or ad2.
    #[arg(
        long,
        value_enum,
        ignore_case = true,
        hide_possible_values = true,
        default_value = "ad2"
    )]
    pub model: ModelArg,
    /// Contact point in the data coordinates [m].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub contact_offset: f64,
    /// Force baseline [N].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub force_offset: f64,
    /// Output CSV (h_nm, force_nN, segment); with --map, the .jpk-force-map.
    #[arg(short, long)]
    pub output: PathBuf,
    /// The map mode.
    #[command(flatten)]
    pub map: MapArgs,
    /// The lateral-record mode.
    #[command(flatten)]
    pub lateral: LateralArgs,
}

impl SynthArgs {
    /// The curve options the flags give.
    pub(crate) fn options(&self) -> SynthOptions {
        SynthOptions {
            max_load: self.max_load.unwrap_or(f64::NAN),
            points: self.points,
            noise: self.noise,
            seed: self.seed,
            contact_offset: self.contact_offset,
            force_offset: self.force_offset,
            start_gap: None,
        }
    }
}

/// `adhfit synth`: writes the curve with `#` lines recording what made it.
pub(crate) fn run_synth(a: SynthArgs, force: bool) -> Result<ExitCode> {
    if !a.lateral.lateral_loads.is_empty() {
        if a.map.map.is_some() || a.max_load.is_some() {
            anyhow::bail!(
                "--lateral-loads writes lateral records: --map and --max-load belong to force \
                 curves"
            );
        }
        return run_synth_lateral(&a, force);
    }
    if let Some(size) = a.map.map {
        return run_synth_map(&a, size, force);
    }
    check_outputs(&[&a.output], &[&a.scenario], force)?;
    let sc = Scenario::load(&a.scenario)?;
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
        a.scenario.display()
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
