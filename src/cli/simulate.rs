//! `adhfit simulate`: one impact per model, as a table or JSON on stdout, with optional
//! summary JSON, trace CSV and figures.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use adhfit::impact::{record, simulate, Recording, Summary};
use adhfit::io::TraceWriter;
use adhfit::plot::{impact_figure_files, impact_figures, FIGURES};
use anyhow::{bail, Context, Result};
use clap::Args;

use crate::cli::args::ModelsArg;
use crate::cli::integration::{setup, Integration, Setup, Velocities};
use crate::cli::output::{check_outputs, check_svg, write_atomic, TempFile};

/// Arguments of `adhfit simulate`.
#[derive(Args)]
pub(crate) struct SimulateArgs {
    /// Scenario file (TOML).
    scenario: PathBuf,
    /// Contact model: the paper's AnD, AD1, AD2, or all three (any case).
    #[arg(
        long,
        value_enum,
        ignore_case = true,
        hide_possible_values = true,
        default_value = "all"
    )]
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

/// `adhfit simulate`.
pub(crate) fn run_simulate(a: SimulateArgs, force: bool) -> Result<ExitCode> {
    let Setup {
        scenario: sc,
        start,
        options: mut opts,
    } = setup(&a.scenario, &a.integration, &a.velocities)?;
    if let Some(w) = sc.unused_start() {
        eprintln!("warning: {}: {w}", a.scenario.display());
    }
    opts.follow_stuck = a.follow_stuck;
    check_svg("--plot", a.plot.as_deref())?;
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
