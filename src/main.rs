//! `adhfit`: command-line front end. Parses arguments, calls the library, writes output.

use adhfit::contact::model::Model;
use adhfit::impact::critical::critical_velocity;
use adhfit::impact::integrator::Options;
use adhfit::impact::record::{record, Recording};
use adhfit::impact::scene::Start;
use adhfit::impact::simulate::simulate;
use adhfit::impact::summary::Summary;
use adhfit::impact::trace::TraceWriter;
use adhfit::io::scenario::Scenario;
use adhfit::plot::{impact_figure_files, impact_figures, FIGURES};
use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

mod cli;

use cli::args::ModelsArg;
use cli::output::{check_outputs, write_atomic, TempFile};

/// Simulate and calibrate the adhesive–dissipative contact model of microparticles.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Replace output files that exist already (inputs are never overwritten).
    #[arg(long, global = true)]
    force: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate an impact: characteristic points, rebound, energy.
    Simulate(SimulateArgs),
    /// Find the critical sticking velocity by bisection on simulated impacts.
    CriticalVelocity(CriticalArgs),
    /// Fit free contact parameters to force curves, a critical velocity, impact data.
    Fit(Box<cli::fit::FitArgs>),
    /// Write a synthetic approach/retract force curve from a scenario's parameters.
    Synth(cli::synth::SynthArgs),
    /// Work–precision report: error against cost for every method and setting, targets.
    Bench(cli::bench::BenchArgs),
}

#[derive(Clone, Copy, ValueEnum)]
enum MethodArg {
    Verlet,
    Dopri5,
}

#[derive(Args)]
struct Integration {
    /// Integration method (default: the scenario's, else dopri5).
    #[arg(long, value_enum)]
    method: Option<MethodArg>,
    /// Verlet time step [s] (default 1/4000 of the Hertz contact time).
    #[arg(long, conflicts_with = "tol")]
    dt: Option<f64>,
    /// Dormand–Prince tolerance (default 1e-9).
    #[arg(long)]
    tol: Option<f64>,
}

#[derive(Args)]
struct Velocities {
    /// Normal impact velocity [m/s] (overrides the scenario).
    #[arg(long, allow_negative_numbers = true)]
    vn: Option<f64>,
    /// Tangential impact velocity [m/s].
    #[arg(long, allow_negative_numbers = true)]
    vt: Option<f64>,
    /// Initial angular velocity [rad/s].
    #[arg(long, allow_negative_numbers = true)]
    omega: Option<f64>,
}

#[derive(Args)]
struct SimulateArgs {
    /// Scenario file (TOML).
    scenario: PathBuf,
    /// Contact model: the paper's AnD, AD1, AD2, or all three.
    #[arg(long, value_enum, default_value = "all")]
    model: ModelsArg,
    /// Write the summary as JSON (an array with --model all).
    #[arg(long)]
    summary: Option<PathBuf>,
    /// Write the time history as CSV.
    #[arg(long)]
    trace: Option<PathBuf>,
    /// Draw the paper-style figures (F_N(t), h(t), F_N(h), F_T(t), δ(t), F_T(δ), F_T vs F_N
    /// with the Coulomb cone) into one SVG, every model overlaid.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
    /// Write the same figures as separate SVG files into DIR (created if missing).
    #[arg(long, value_name = "DIR")]
    plot_dir: Option<PathBuf>,
    /// After a stuck verdict, follow the bounces in the well until the particle cannot
    /// leave the contact (default: stop at the verdict).
    #[arg(long)]
    follow_stuck: bool,
    /// Print the summary JSON (as --summary writes it) on stdout instead of the table.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    integration: Integration,
    #[command(flatten)]
    velocities: Velocities,
}

#[derive(Args)]
struct CriticalArgs {
    /// Scenario file (TOML).
    scenario: PathBuf,
    /// Contact model.
    #[arg(long, value_enum, default_value = "ad2")]
    model: ModelsArg,
    /// Relative width of the final bisection bracket.
    #[arg(long, default_value_t = 1e-9)]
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    let run = match cli.command {
        Command::Simulate(a) => run_simulate(a, cli.force),
        Command::CriticalVelocity(a) => run_critical(a),
        Command::Fit(a) => cli::fit::run_fit(*a, cli.force),
        Command::Synth(a) => cli::synth::run_synth(a, cli.force),
        Command::Bench(a) => cli::bench::run_bench(a, cli.force),
    };
    match run {
        Ok(code) => code,
        Err(e) => {
            // The context chain, without causes whose text a message already includes.
            let mut msg = e.to_string();
            for cause in e.chain().skip(1) {
                let c = cause.to_string();
                if !msg.contains(&c) {
                    msg = format!("{msg}: {c}");
                }
            }
            eprintln!("error: {msg}");
            // 1: the simulation itself failed; 2: usage, input or a refused setting.
            match e.downcast_ref::<adhfit::Error>() {
                Some(e) if e.is_computation() => ExitCode::from(1),
                _ => ExitCode::from(2),
            }
        }
    }
}

/// Scenario, start and options after the command-line overrides, which are written into the
/// scenario so that the library applies its own defaults and checks once.
fn setup(
    path: &Path,
    integ: &Integration,
    vel: &Velocities,
) -> Result<(Scenario, Start<f64>, Options)> {
    let mut sc = Scenario::load(path)?;
    let imp = &mut sc.impact;
    imp.normal_velocity_m_s = vel.vn.unwrap_or(imp.normal_velocity_m_s);
    imp.tangential_velocity_m_s = vel.vt.unwrap_or(imp.tangential_velocity_m_s);
    imp.angular_velocity_rad_s = vel.omega.unwrap_or(imp.angular_velocity_rad_s);
    let g = &mut sc.integration;
    match integ.method {
        // Choosing a method on the command line drops the other method's setting of the file.
        Some(MethodArg::Verlet) => {
            g.method = Some("verlet".into());
            g.tolerance = None;
        }
        Some(MethodArg::Dopri5) => {
            g.method = Some("dopri5".into());
            g.time_step_s = None;
        }
        None => {}
    }
    g.time_step_s = integ.dt.or(g.time_step_s);
    g.tolerance = integ.tol.or(g.tolerance);
    let scene = sc
        .scene(Model::AD2)
        .with_context(|| format!("{} with the command-line values", path.display()))?;
    let opts = sc
        .options(&scene)
        .context("--dt sets integration.time_step_s, --tol sets integration.tolerance")?;
    Ok((sc.clone(), sc.start(), opts))
}

fn run_simulate(a: SimulateArgs, force: bool) -> Result<ExitCode> {
    let (sc, start, mut opts) = setup(&a.scenario, &a.integration, &a.velocities)?;
    opts.follow_stuck = a.follow_stuck;
    let figure_files: Vec<PathBuf> = match &a.plot_dir {
        Some(d) => {
            if d.exists() && !d.is_dir() {
                bail!("--plot-dir {}: not a directory", d.display());
            }
            std::fs::create_dir_all(d).with_context(|| format!("creating {}", d.display()))?;
            FIGURES.iter().map(|f| d.join(f.file)).collect()
        }
        None => vec![],
    };
    let outputs: Vec<&Path> = [&a.summary, &a.trace, &a.plot]
        .into_iter()
        .flatten()
        .chain(&figure_files)
        .map(PathBuf::as_path)
        .collect();
    check_outputs(&outputs, &[&a.scenario], force)?;
    let trace = match &a.trace {
        Some(p) => Some((TempFile::create(p)?, p)),
        None => None,
    };
    let mut writer = match &trace {
        Some((f, _)) => Some(TraceWriter::new(std::io::BufWriter::new(
            f.file().try_clone()?,
        ))),
        None => None,
    };
    let mut summaries: Vec<Summary> = Vec::new();
    let mut recordings: Vec<Recording> = Vec::new();
    for model in a.model.models() {
        let scene = sc.scene(model)?;
        if a.plot.is_some() || a.plot_dir.is_some() {
            let name = model.to_string();
            recordings.push(
                record(&scene, &start, &opts, &name)
                    .with_context(|| format!("model {model} (figures)"))?,
            );
        }
        let (s, _) = match writer.as_mut() {
            Some(w) => {
                w.set_model(&model.to_string());
                simulate(&scene, &start, &opts, w)
            }
            None => simulate(&scene, &start, &opts, &mut ()),
        }
        .with_context(|| format!("model {model}"))?;
        summaries.push(s);
    }
    if let Some(w) = writer {
        w.finish().context("writing the trace")?;
    }
    if let Some((f, p)) = trace {
        f.commit()
            .with_context(|| format!("writing {}", p.display()))?;
    }
    let json = if summaries.len() == 1 {
        serde_json::to_string_pretty(&summaries[0])?
    } else {
        serde_json::to_string_pretty(&summaries)?
    };
    if let Some(p) = &a.summary {
        write_atomic(p, json.as_bytes())?;
    }
    let title = if sc.name.is_empty() {
        a.scenario.display().to_string()
    } else {
        sc.name.clone()
    };
    if let Some(p) = &a.plot {
        impact_figures(&recordings, &title, p)?;
    }
    if let Some(d) = &a.plot_dir {
        impact_figure_files(&recordings, d)?;
    }
    if a.json {
        println!("{json}");
    } else {
        print!(
            "{}",
            adhfit::table::simulation_table(&title, &opts, &start, &summaries, &sc)
        );
    }
    Ok(ExitCode::SUCCESS)
}

fn run_critical(a: CriticalArgs) -> Result<ExitCode> {
    let (sc, start, opts) = setup(&a.scenario, &a.integration, &a.velocities)?;
    if !(a.rel_tol > 0.0 && a.rel_tol < 0.1) {
        bail!("--rel-tol must be in (0, 0.1) (got {})", a.rel_tol);
    }
    let mut rows = Vec::new();
    for model in a.model.models() {
        let scene = sc.scene(model)?;
        let c = critical_velocity(&scene, &start, &opts, a.rel_tol)
            .with_context(|| format!("model {model}"))?;
        rows.push((model, c));
    }
    let mut out = std::io::stdout().lock();
    if a.json {
        let v: Vec<serde_json::Value> = rows
            .iter()
            .map(|(m, c)| {
                serde_json::json!({
                    "model": m.to_string(),
                    "simulated_m_s": c.simulated,
                    "closed_form_m_s": c.closed_form,
                    "simulations": c.simulations,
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
    for (model, c) in &rows {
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
