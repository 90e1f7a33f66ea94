//! `adhfit fit`: the runner that fits the plan of the flags (`cli/fit_plan.rs`), writes the
//! outputs and chooses the exit code (`--batch` is in `cli/batch.rs`).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use adhfit::fit::{fit_curves, write_points, FitReport, Fitted, Objective, Verdict};
use anyhow::{bail, Context, Result};

use crate::cli::batch::{expand, run_batch, Batch};
use crate::cli::exit::verdict_exit;
use crate::cli::fit_args::FitArgs;
use crate::cli::fit_plan::plan;
use crate::cli::output::{check_outputs, check_svg, write_atomic, TempFile};
use crate::cli::report::{create_report_dir, report_outputs, settings, title};
use adhfit::plot::{write_report, Page};

/// `adhfit fit`: the exit status of the fit's verdict ([`verdict_exit`]; the report is written
/// whatever it is), 2 on bad input.
pub(crate) fn run_fit(a: FitArgs, force: bool) -> Result<ExitCode> {
    // The figure's name is checked before the fit runs (it is drawn last).
    check_svg("--plot", a.plot.as_deref())?;
    let plan = plan(&a)?;
    let prepared = plan.prepare()?;
    if a.batch {
        return run_batch(&batch(&a)?, &prepared, force);
    }
    // A directory stands for its curve files: a joint fit over all of them.
    let curves = prepared.read(&expand(&a.inputs, a.quiet)?)?;
    // Built before the fit to know every file it reads (an experiment file's curves too).
    let (obj, _) = prepared.objective_for(curves.clone())?;
    check_joint_outputs(&a, &obj, force)?;
    let Fitted {
        objective: obj,
        report,
        ..
    } = fit_curves(&prepared, curves)?;
    let json = write_outputs(&a, &obj, &report)?;
    if let Some(dir) = &a.report {
        let page = Page::of_fit(&title(&a.inputs), &obj, &report, settings(&prepared))?;
        write_report(dir, &page, None)?;
    }
    show(&a, &report, &json);
    Ok(verdict_exit(report.status, a.accept_poor))
}

/// The batch of `--batch` from the flags, after refusing those that belong to a joint fit.
fn batch(a: &FitArgs) -> Result<Batch<'_>> {
    if a.experiment.is_some() || a.vcrit.is_some() || !a.lateral.is_empty() {
        bail!(
            "--batch fits each curve on its own: --experiment, --vcrit and --lateral belong \
             to a joint fit"
        );
    }
    if a.curves_out.is_some() || a.plot.is_some() {
        bail!("--batch writes one summary (--output JSON, --summary CSV); --curves and --plot are per fit");
    }
    Ok(Batch {
        inputs: &a.inputs,
        // The scenario or the probe file: an input no output may replace.
        scenario: a.scenario.as_deref().or(a.probe.as_deref()),
        output: a.output.as_deref(),
        summary: a.summary.as_deref(),
        map_plot: a.map_plot.as_deref(),
        map_scale: a.map_scale.into(),
        report: a.report.as_deref(),
        jobs: a.jobs,
        shard: a.shard.unwrap_or_default(),
        quiet: a.quiet,
        json: a.json,
        accept_poor: a.accept_poor,
    })
}

/// Checks the joint fit's outputs (`--output`, `--curves`, `--plot` and the lateral figure
/// beside it, `--report`'s page, its directory created) before the fit runs, against every
/// file that `obj` was built from.
fn check_joint_outputs(a: &FitArgs, obj: &Objective, force: bool) -> Result<()> {
    // Every file read, including those an experiment file lists (curves carry their path).
    let mut inputs: Vec<PathBuf> = a
        .inputs
        .iter()
        .chain(&a.experiment)
        .chain(&a.scenario)
        .chain(&a.probe)
        .chain(&a.lateral)
        .cloned()
        .collect();
    inputs.extend(
        obj.experiments
            .iter()
            .filter(|e| e.curve().is_some())
            .map(|e| PathBuf::from(&e.name)),
    );
    inputs.extend(
        obj.experiments
            .iter()
            .filter_map(|e| Some(e.lateral()?.file.clone())),
    );
    let lateral_plot = (a.plot.as_deref())
        .filter(|_| obj.experiments.iter().any(|e| e.curve().is_some()))
        .filter(|_| obj.experiments.iter().any(|e| e.lateral().is_some()))
        .map(lateral_plot_path);
    let report: Vec<PathBuf> = match &a.report {
        Some(d) => {
            create_report_dir(d)?;
            report_outputs(d, false)
        }
        None => Vec::new(),
    };
    let outputs: Vec<&Path> = [&a.output, &a.curves_out, &a.plot, &lateral_plot]
        .into_iter()
        .flatten()
        .chain(&report)
        .map(PathBuf::as_path)
        .collect();
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    check_outputs(&outputs, &inputs, force)
}

/// Writes the fit's outputs (`--curves`, `--plot`, `--output`) and returns the report's JSON.
fn write_outputs(a: &FitArgs, obj: &Objective, report: &FitReport) -> Result<String> {
    let json = serde_json::to_string_pretty(report)?;
    if let Some(p) = &a.curves_out {
        let t = TempFile::create(p)?;
        let mut w = std::io::BufWriter::new(t.file());
        write_points(obj, report, &mut w)?;
        std::io::Write::flush(&mut w)?;
        drop(w);
        t.commit()
            .with_context(|| format!("writing {}", p.display()))?;
    }
    if let Some(p) = &a.plot {
        draw(obj, report, p)?;
    }
    if let Some(p) = &a.output {
        write_atomic(p, json.as_bytes())?;
    }
    Ok(json)
}

/// `--plot PATH`: the force curves into PATH and the lateral records into PATH too, or beside
/// it ([`lateral_plot_path`]) when there are force curves as well.
fn draw(obj: &Objective, report: &FitReport, p: &Path) -> Result<()> {
    let curves = obj.experiments.iter().any(|e| e.curve().is_some());
    let lateral = obj.experiments.iter().any(|e| e.lateral().is_some());
    if curves || !lateral {
        adhfit::plot::fit_curves(obj, report, p)?;
    }
    if lateral {
        let to = match curves {
            true => lateral_plot_path(p),
            false => p.to_path_buf(),
        };
        adhfit::plot::fit_lateral(obj, report, &to)?;
    }
    Ok(())
}

/// Prints the report (`json`, or the table unless `--quiet`) on stdout and, when the verdict
/// is not good, the verdict and its reasons on stderr.
fn show(a: &FitArgs, report: &FitReport, json: &str) {
    if a.json {
        println!("{json}");
    } else if !a.quiet {
        print!("{}", report.table());
    }
    if report.status != Verdict::Good {
        eprintln!("{}", report.verdict_line());
        for r in &report.reasons {
            eprintln!("  {r}");
        }
    }
}

/// Where `--plot PATH` draws the lateral records when it draws force curves too:
/// `STEM-lateral.svg` beside PATH.
fn lateral_plot_path(p: &Path) -> PathBuf {
    let stem = p
        .file_stem()
        .map_or("fit".into(), |s| s.to_string_lossy().into_owned());
    p.with_file_name(format!("{stem}-lateral.svg"))
}
