//! `adhfit bench`: the work–precision report (CSV, markdown, SVG, JSON) and the performance
//! targets.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use adhfit::afm::synth::{synthesize, SynthOptions};
use adhfit::bench::workprecision::{
    cheapest, impact_ladder, jacobian_ratio, ladder, median_time, Failure, ImpactPoint,
};
use adhfit::contact::model::Model;
use adhfit::contact::path::path_force;
use adhfit::fit::{fit, Experiment, FitOptions, Free, Objective, Quantity};
use adhfit::impact::integrator::Options;
use adhfit::impact::method::Method;
use adhfit::impact::scene::{Scene, Start};
use adhfit::io::scenario::Scenario;
use anyhow::{Context, Result};
use clap::Args;
use plotters::prelude::*;
use serde::Serialize;

use crate::cli::output::{check_outputs, write_atomic};

/// Arguments of `adhfit bench`.
#[derive(Args)]
pub struct BenchArgs {
    /// A short ladder and short timing budgets (for a smoke test; the figures are rougher);
    /// the batch target is measured on 64 curves and not reported as the 1024-curve figure.
    #[arg(long)]
    pub quick: bool,
    /// Directory for bench.csv, bench.md, bench.svg and bench.json.
    #[arg(long, default_value = "bench-report")]
    pub output: PathBuf,
}

#[derive(Serialize)]
struct Targets {
    #[serde(rename = "impact_1e-6_time_s")]
    impact_1e_6: Option<f64>,
    #[serde(rename = "impact_1e-4_time_s")]
    impact_1e_4: Option<f64>,
    jacobian1_over_f64: f64,
    jacobian4_over_f64: f64,
    jacobian6_over_f64: f64,
    curve_eval_2000_s: f64,
    fit_2000_s: f64,
    batch_1024_2threads_s: Option<f64>,
}

#[derive(Serialize)]
struct Report {
    machine: String,
    profile: &'static str,
    version: &'static str,
    quick: bool,
    impact: Vec<ImpactPoint>,
    failures: Vec<Failure>,
    targets: Targets,
    batch_curves: usize,
    batch_s: f64,
}

fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{cpu}, {cores} logical cores, {}", std::env::consts::OS)
}

/// The reference oblique impact of MODEL.md §6.
fn reference(model: Model) -> (Scene<f64>, Start<f64>) {
    (Scene::reference_case(model), Start::reference_case())
}

/// A 2000-point curve objective with 4 + 2 free parameters.
fn curve_objective(seed: u64, load: f64) -> Result<Objective> {
    let sc = reference_scenario()?;
    let p = sc.scene(Model::AD2)?.params;
    let opts = SynthOptions {
        max_load: load,
        noise: 2e-9,
        seed,
        points: 1000,
        contact_offset: 1e-9,
        force_offset: 1e-9,
        ..SynthOptions::default()
    };
    let c = synthesize(&format!("curve {seed}"), &p, Model::AD2.normal, &opts)?;
    let free = [Quantity::AF0, Quantity::FL, Quantity::KH, Quantity::EStar]
        .map(|quantity| Free {
            quantity,
            bounds: None,
        })
        .to_vec();
    Ok(Objective::from_scenario(
        &sc,
        Model::AD2,
        free,
        vec![Experiment::force_curve(c)],
    )?)
}

fn reference_scenario() -> Result<Scenario> {
    let text = include_str!("../../data/scenarios/paper_silica.toml");
    toml::from_str(text).context("built-in reference scenario")
}

/// `adhfit bench`.
pub fn run_bench(a: BenchArgs, force: bool) -> Result<ExitCode> {
    let clock = Instant::now();
    // Checked before the minutes of measuring, not after.
    if a.output.is_dir() {
        let files: Vec<PathBuf> = ["bench.json", "bench.csv", "bench.md", "bench.svg"]
            .iter()
            .map(|n| a.output.join(n))
            .collect();
        let files: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
        check_outputs(&files, &[], force)?;
    }
    let budget = if a.quick { 0.02 } else { 0.3 };
    let methods = ladder(a.quick);
    let (mut impact, mut failures) = (Vec::new(), Vec::new());
    for model in Model::PRESETS {
        let (scene, start) = reference(model);
        let (p, f) = impact_ladder(&scene, &start, &methods, budget)?;
        eprintln!("{model}: {} settings measured", p.len());
        impact.extend(p);
        failures.extend(f);
    }
    let ad2 = Model::AD2.to_string();
    let t6 = cheapest(&impact, &ad2, 1e-6).cloned();
    let t4 = cheapest(&impact, &ad2, 1e-4).cloned();
    // Gradient cost at the cheapest 1e-6 setting (dopri5 1e-6 if none met it).
    let (scene, start) = reference(Model::AD2);
    let method = match &t6 {
        Some(p) if p.method == "verlet" => Method::Verlet { dt: p.setting },
        Some(p) => Method::Dopri5 { tol: p.setting },
        None => Method::Dopri5 { tol: 1e-6 },
    };
    let opts = Options::new(method);
    let j1 = jacobian_ratio::<1>(&scene, &start, &opts, budget * 3.0);
    let j4 = jacobian_ratio::<4>(&scene, &start, &opts, budget * 3.0);
    let j6 = jacobian_ratio::<6>(&scene, &start, &opts, budget * 3.0);
    eprintln!("gradients measured");
    // Quasi-static curve and fit.
    let obj = curve_objective(1, 1e-6)?;
    let u = adhfit::fit::strategy::initial_coordinates(&obj, &FitOptions::default());
    let params = obj.params(&u);
    let h = match &obj.experiments[0].kind {
        adhfit::fit::Kind::ForceCurve(t) => t.curve.h.clone(),
        _ => unreachable!("a curve objective"),
    };
    let curve_eval = median_time(budget, || path_force(&params, Model::AD2.normal, &h));
    let fit_time = median_time(budget * 5.0, || fit(&obj, &FitOptions::default()));
    eprintln!("fit measured");
    // Batch: independent fits on two threads.
    let n_batch = if a.quick { 64 } else { 1024 };
    let objectives: Vec<Objective> = (0..n_batch)
        .map(|i| curve_objective(100 + i as u64, 0.5e-6 + 1.5e-6 * (i % 8) as f64 / 7.0))
        .collect::<Result<_>>()?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build()?;
    let t = Instant::now();
    let ok: usize = pool.install(|| {
        use rayon::prelude::*;
        objectives
            .par_iter()
            .map(|o| usize::from(fit(o, &FitOptions::default()).is_ok_and(|r| r.converged)))
            .sum()
    });
    let batch_s = t.elapsed().as_secs_f64();
    eprintln!("batch of {n_batch}: {ok} converged in {batch_s:.2} s");
    let report = Report {
        machine: machine(),
        profile: if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        },
        version: env!("CARGO_PKG_VERSION"),
        quick: a.quick,
        impact,
        failures,
        targets: Targets {
            impact_1e_6: t6.as_ref().map(|p| p.time_per_impact_s),
            impact_1e_4: t4.as_ref().map(|p| p.time_per_impact_s),
            jacobian1_over_f64: j1,
            jacobian4_over_f64: j4,
            jacobian6_over_f64: j6,
            curve_eval_2000_s: curve_eval,
            fit_2000_s: fit_time,
            batch_1024_2threads_s: (!a.quick).then_some(batch_s),
        },
        batch_curves: n_batch,
        batch_s,
    };
    std::fs::create_dir_all(&a.output)
        .with_context(|| format!("creating {}", a.output.display()))?;
    let out = |name: &str| a.output.join(name);
    write_atomic(
        &out("bench.json"),
        serde_json::to_string_pretty(&report)?.as_bytes(),
    )?;
    write_atomic(&out("bench.csv"), csv(&report).as_bytes())?;
    let md = markdown(&report, ok);
    write_atomic(&out("bench.md"), md.as_bytes())?;
    plot(&report, &out("bench.svg"))?;
    print!("{md}");
    eprintln!(
        "wrote {} in {:.0} s",
        a.output.display(),
        clock.elapsed().as_secs_f64()
    );
    Ok(ExitCode::SUCCESS)
}

fn csv(r: &Report) -> String {
    let mut s = String::from("model,method,setting,error,time_per_impact_s,force_evaluations\n");
    for p in &r.impact {
        let _ = writeln!(
            s,
            "{},{},{:e},{:e},{:e},{}",
            p.model, p.method, p.setting, p.error, p.time_per_impact_s, p.force_evaluations
        );
    }
    s
}

fn us(s: f64) -> String {
    format!("{:.1} µs", s * 1e6)
}

/// One target line: measured value, the target, and by how much it is missed.
fn target(s: &mut String, what: &str, value: Option<f64>, goal: f64, unit: fn(f64) -> String) {
    let _ = match value {
        Some(v) if v <= goal => writeln!(s, "| {what} | {} | ≤ {} | met |", unit(v), unit(goal)),
        Some(v) => writeln!(
            s,
            "| {what} | {} | ≤ {} | missed by {:.1}× |",
            unit(v),
            unit(goal),
            v / goal
        ),
        None => writeln!(s, "| {what} | not measured | ≤ {} | - |", unit(goal)),
    };
}

fn markdown(r: &Report, batch_ok: usize) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# adhfit work–precision report\n");
    let _ = writeln!(
        s,
        "adhfit {} ({} build) on {}{}. Reference oblique impact of MODEL.md §6 (AD2 and the \
         others); error = largest relative deviation of the rebound v_N, v_T, ω and of t_L, t_U, \
         t_A from dopri5 at tolerance 1e-13; time = median wall time per impact on one core.\n",
        r.version,
        r.profile,
        r.machine,
        if r.quick { " (--quick)" } else { "" }
    );
    let _ = writeln!(
        s,
        "| model | method | setting | error | time | force evaluations |"
    );
    let _ = writeln!(s, "| --- | --- | --- | --- | --- | --- |");
    for p in &r.impact {
        let setting = match p.method {
            "verlet" => format!("dt = {:.3e} s", p.setting),
            _ => format!("tol = {:.0e}", p.setting),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {setting} | {:.2e} | {} | {} |",
            p.model,
            p.method,
            p.error,
            us(p.time_per_impact_s),
            p.force_evaluations
        );
    }
    for f in &r.failures {
        let _ = writeln!(
            s,
            "\nfailed: {} {} {:e}: {}",
            f.model, f.method, f.setting, f.error
        );
    }
    let _ = writeln!(s, "\n## Cheapest setting per accuracy\n");
    let _ = writeln!(s, "| model | accuracy | method | setting | time |");
    let _ = writeln!(s, "| --- | --- | --- | --- | --- |");
    for model in Model::PRESETS {
        for acc in [1e-4, 1e-6, 1e-8] {
            match cheapest(&r.impact, &model.to_string(), acc) {
                Some(p) => {
                    let _ = writeln!(
                        s,
                        "| {model} | {acc:.0e} | {} | {:.3e} | {} |",
                        p.method,
                        p.setting,
                        us(p.time_per_impact_s)
                    );
                }
                None => {
                    let _ = writeln!(s, "| {model} | {acc:.0e} | none reached it | | |");
                }
            }
        }
    }
    let t = &r.targets;
    let _ = writeln!(s, "\n## Targets\n");
    let _ = writeln!(s, "| quantity | measured | target | status |");
    let _ = writeln!(s, "| --- | --- | --- | --- |");
    target(
        &mut s,
        "AD2 impact, all quantities within 1e-6",
        t.impact_1e_6,
        20e-6,
        us,
    );
    target(&mut s, "AD2 impact within 1e-4", t.impact_1e_4, 20e-6, us);
    let ratio = |x: f64| format!("{x:.2}×");
    target(
        &mut s,
        "Jacobian, 6 parameters / f64 impact",
        Some(t.jacobian6_over_f64),
        4.0,
        ratio,
    );
    let _ = writeln!(
        s,
        "| Jacobian, 1 and 4 parameters / f64 impact | {:.2}×, {:.2}× | | |",
        t.jacobian1_over_f64, t.jacobian4_over_f64
    );
    let _ = writeln!(
        s,
        "| quasi-static force, 2000-point curve (no target) | {} | | |",
        us(t.curve_eval_2000_s)
    );
    let ms = |x: f64| format!("{:.2} ms", x * 1e3);
    target(
        &mut s,
        "fit 4 + 2 parameters, 2000 points",
        Some(t.fit_2000_s),
        2e-3,
        ms,
    );
    let sec = |x: f64| format!("{x:.2} s");
    target(
        &mut s,
        "1024 such fits on 2 threads",
        t.batch_1024_2threads_s,
        2.0,
        sec,
    );
    let _ = writeln!(
        s,
        "\nBatch measured: {} curves in {:.2} s on 2 threads, {batch_ok} converged.",
        r.batch_curves, r.batch_s
    );
    s
}

fn plot(r: &Report, path: &Path) -> Result<()> {
    let tmp = path.with_extension("svg.tmp");
    {
        let root = SVGBackend::new(&tmp, (900, 600)).into_drawing_area();
        root.fill(&WHITE)?;
        let pts: Vec<&ImpactPoint> = r.impact.iter().filter(|p| p.error > 0.0).collect();
        let (mut tmin, mut tmax, mut emin, mut emax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in &pts {
            tmin = tmin.min(p.time_per_impact_s);
            tmax = tmax.max(p.time_per_impact_s);
            emin = emin.min(p.error);
            emax = emax.max(p.error);
        }
        if pts.is_empty() {
            (tmin, tmax, emin, emax) = (1e-6, 1e-3, 1e-12, 1.0);
        }
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "reference impact: error vs time per impact",
                ("sans-serif", 22),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(
                (tmin / 1.5..tmax * 1.5).log_scale(),
                (emin / 3.0..emax * 3.0).log_scale(),
            )?;
        chart
            .configure_mesh()
            .x_desc("median wall time per impact [s]")
            .y_desc("max relative error")
            .x_label_formatter(&|x| format!("{x:.0e}"))
            .y_label_formatter(&|y| format!("{y:.0e}"))
            .draw()?;
        let colors = [RED, BLUE, GREEN, MAGENTA, CYAN, BLACK];
        let mut k = 0;
        for model in Model::PRESETS {
            for method in ["dopri5", "verlet"] {
                let mut series: Vec<(f64, f64)> = pts
                    .iter()
                    .filter(|p| p.model == model.to_string() && p.method == method)
                    .map(|p| (p.time_per_impact_s, p.error))
                    .collect();
                // In ladder order (step or tolerance), so timing noise shows as scatter along
                // the curve rather than as zig-zags.
                series.sort_by(|a, b| b.1.total_cmp(&a.1));
                let c = colors[k % colors.len()];
                k += 1;
                chart
                    .draw_series(LineSeries::new(series.clone(), c.stroke_width(2)))?
                    .label(format!("{model} {method}"))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
                chart.draw_series(
                    series
                        .iter()
                        .map(|&(x, y)| Circle::new((x, y), 3, c.filled())),
                )?;
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    std::fs::rename(&tmp, path).with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}
