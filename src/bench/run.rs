//! The measurements of `adhfit bench`, in order: the Hertz fits of the shipped real curves
//! (`bench::hertz`), the work–precision ladder of every preset on the reference impact, the
//! Jacobian cost at the cheapest 1e-6 setting, the quasi-static force, the objective's
//! Jacobian and a fit on a 2000-point synthetic curve, a batch of independent fits on two
//! threads, the QI map from its file (`bench::map`) and the critical velocity; with `--peers`
//! the comparison with nanite (`bench::peers`). Front ends call
//! [`measure`] and write the [`Report`].

use std::path::Path;
use std::time::Instant;

use crate::bench::hertz::{hertz_fits, time_at};
use crate::bench::map::qi_map;
use crate::bench::peers::{peers, PeerOptions, PEER_TARGET};
use crate::bench::report::{machine, Report, Scope, Targets};
use crate::bench::workprecision::{
    cheapest, impact_ladder, jacobian_ratio, ladder, median_time, paired_median_times,
};
use adhfit::afm::{synthesize, ForceCurve, SynthOptions};
use adhfit::contact::{path_force, Model};
use adhfit::error::{Error, Result};
use adhfit::fit::{fit, Experiment, FitOptions, Free, Objective, Quantity};
use adhfit::impact::{critical_velocity, Method, Options, Scene, Start};
use adhfit::io::Scenario;

/// How much to measure.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct BenchOptions {
    /// A short ladder and short timing budgets (a smoke test; the figures are rougher); the
    /// batch is 64 curves instead of 1024 and the map 8 × 8 instead of 128 × 128, neither
    /// reported as the target's figure.
    pub quick: bool,
    /// Everything, only the Hertz fits of the real curves, or only the map.
    pub scope: Scope,
    /// The side-by-side comparison with nanite (`--peers`), if asked for.
    pub peers: Option<PeerOptions>,
}

/// Side of the QI map: 128 (16 384 curves), or 8 with `quick`.
fn map_side(quick: bool) -> usize {
    if quick {
        8
    } else {
        128
    }
}

/// Runs every measurement; `progress` receives a line after each stage (the CLI prints them
/// on stderr). Takes minutes (seconds with `quick`, or with [`Scope::HertzFits`]).
pub(crate) fn measure(opts: &BenchOptions, progress: &mut dyn FnMut(&str)) -> Result<Report> {
    let quick = opts.quick;
    let budget = if quick { 0.02 } else { 0.3 };
    // The real-curve Hertz fits come first: they are what `--hertz-only` measures.
    let hertz = match opts.scope {
        Scope::Map => Vec::new(),
        _ => hertz_fits(budget * 5.0)?,
    };
    if !hertz.is_empty() {
        progress(&format!(
            "Hertz fits of the real curves: {}",
            hertz
                .iter()
                .map(|h| format!("{} points {:.2} ms", h.points, h.time_s * 1e3))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let mut targets = Targets {
        fit_hertz_2000_s: time_at(&hertz, 2000),
        fit_hertz_6000_s: time_at(&hertz, 6000),
        fit_hertz_10000_s: time_at(&hertz, 10000),
        ..Targets::default()
    };
    let mut report = Report {
        machine: machine(),
        profile: if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        },
        version: env!("CARGO_PKG_VERSION"),
        quick,
        scope: opts.scope,
        impact: Vec::new(),
        failures: Vec::new(),
        target_status: Vec::new(),
        targets: Targets::default(),
        hertz,
        qi_map: None,
        critical_velocity: None,
        batch_curves: 0,
        batch_s: None,
        batch_converged: 0,
        peers: None,
    };
    match opts.scope {
        Scope::All => measure_the_rest(quick, budget, &mut targets, &mut report, progress)?,
        Scope::HertzFits => {}
        Scope::Map => measure_map(quick, &mut targets, &mut report, progress)?,
    }
    if let Some(p) = &opts.peers {
        report.peers = Some(peers(p, progress)?);
    }
    report.target_status = targets.status();
    // The peer target's figure is in `peers`, not among the plain `targets` numbers.
    let speedup = report.peers.as_ref().and_then(|p| p.min_speedup);
    report.target_status.push(PEER_TARGET.judge(speedup));
    report.targets = targets;
    Ok(report)
}

/// Everything but the Hertz fits: the impact ladder and Jacobians, the synthetic curve's
/// evaluation, Jacobian and fit, the batch, the map and the critical velocity.
fn measure_the_rest(
    quick: bool,
    budget: f64,
    targets: &mut Targets,
    report: &mut Report,
    progress: &mut dyn FnMut(&str),
) -> Result<()> {
    let methods = ladder(quick);
    for model in Model::PRESETS {
        let (scene, start) = reference(model);
        let (p, f) = impact_ladder(&scene, &start, &methods, budget)?;
        progress(&format!("{model}: {} settings measured", p.len()));
        report.impact.extend(p);
        report.failures.extend(f);
    }
    let ad2 = Model::AD2.to_string();
    let t6 = cheapest(&report.impact, &ad2, 1e-6).cloned();
    let t4 = cheapest(&report.impact, &ad2, 1e-4).cloned();
    targets.impact_1e_6 = t6.as_ref().map(|p| p.time_per_impact_s);
    targets.impact_1e_4 = t4.as_ref().map(|p| p.time_per_impact_s);
    // Gradient cost at the cheapest 1e-6 setting (dopri5 1e-6 if none met it).
    let (scene, start) = reference(Model::AD2);
    let method = match &t6 {
        Some(p) if p.method == "verlet" => Method::Verlet { dt: p.setting },
        Some(p) => Method::Dopri5 { tol: p.setting },
        None => Method::Dopri5 { tol: 1e-6 },
    };
    let iopts = Options::new(method);
    targets.jacobian1_over_f64 = Some(jacobian_ratio::<1>(&scene, &start, &iopts, budget * 3.0));
    targets.jacobian4_over_f64 = Some(jacobian_ratio::<4>(&scene, &start, &iopts, budget * 3.0));
    targets.jacobian6_over_f64 = Some(jacobian_ratio::<6>(&scene, &start, &iopts, budget * 3.0));
    progress("gradients measured");
    // Quasi-static curve: its force, the objective's residuals against its Jacobian, the fit.
    let sc = reference_scenario()?;
    let curve = bench_curve(&sc, 1, 1e-6)?;
    let h = curve.h.clone();
    let obj = curve_objective(&sc, curve)?;
    let u = adhfit::fit::initial_coordinates(&obj, &FitOptions::default());
    let params = obj.params(&u);
    let curve_eval = median_time(budget, || path_force(&params, Model::AD2.normal, &h));
    let (residuals, jacobian) =
        paired_median_times(budget * 3.0, || obj.residuals(&u), || obj.jacobian_rows(&u));
    targets.curve_eval_2000_s = Some(curve_eval);
    targets.curve_jacobian_2000_over_eval = Some(jacobian / residuals);
    targets.curve_jacobian_2000_over_path_force = Some(jacobian / curve_eval);
    targets.fit_2000_s = Some(median_time(budget * 5.0, || {
        fit(&obj, &FitOptions::default())
    }));
    progress("fit measured");
    // Batch: independent fits on two threads.
    let n_batch = if quick { 64 } else { 1024 };
    let objectives: Vec<Objective> = (0..n_batch)
        .map(|i| {
            let load = 0.5e-6 + 1.5e-6 * (i % 8) as f64 / 7.0;
            curve_objective(&sc, bench_curve(&sc, 100 + i as u64, load)?)
        })
        .collect::<Result<_>>()?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .map_err(|e| Error::setting("threads", e.to_string()))?;
    let t = Instant::now();
    let ok: usize = pool.install(|| {
        use rayon::prelude::*;
        objectives
            .par_iter()
            .map(|o| usize::from(fit(o, &FitOptions::default()).is_ok_and(|r| r.converged)))
            .sum()
    });
    let batch_s = t.elapsed().as_secs_f64();
    progress(&format!(
        "batch of {n_batch}: {ok} converged in {batch_s:.2} s"
    ));
    targets.batch_1024_2threads_s = (!quick).then_some(batch_s);
    report.batch_curves = n_batch;
    report.batch_s = Some(batch_s);
    report.batch_converged = ok;
    measure_map(quick, targets, report, progress)?;
    // The critical velocity on the reference scene, with the default integration settings.
    let (scene, start) = reference(Model::AD2);
    let critical = critical_velocity(&scene, &start, &Options::default(), 1e-9)?;
    progress(&format!(
        "critical velocity: {} simulations",
        critical.simulations
    ));
    targets.critical_velocity_simulations = Some(critical.simulations);
    report.critical_velocity = Some(critical);
    Ok(())
}

/// The QI map, end to end from its file, and decoded alone.
fn measure_map(
    quick: bool,
    targets: &mut Targets,
    report: &mut Report,
    progress: &mut dyn FnMut(&str),
) -> Result<()> {
    let side = map_side(quick);
    let map = qi_map(side)?;
    progress(&format!(
        "map of {side}×{side}: {} converged in {:.2} s (decoding alone {:.2} s; written in \
         {:.1} s)",
        map.converged, map.fit_s, map.decode_s, map.write_s
    ));
    targets.qi_map_16384_2threads_s = (map.curves == 16384).then_some(map.fit_s);
    report.qi_map = Some(map);
    Ok(())
}

/// The reference oblique impact of docs/model.md §8.
fn reference(model: Model) -> (Scene<f64>, Start<f64>) {
    (Scene::reference_case(model), Start::reference_case())
}

/// The paper's silica scenario, built in.
fn reference_scenario() -> Result<Scenario> {
    let text = include_str!("../../data/scenarios/paper_silica.toml");
    toml::from_str(text).map_err(|e| Error::Parse {
        path: Path::new("data/scenarios/paper_silica.toml").to_path_buf(),
        message: format!("built-in reference scenario: {e}"),
    })
}

/// A synthetic 2000-point AD2 curve (1000 approach, 1000 retract) to `load` [N], with noise
/// and offsets drawn from `seed`.
fn bench_curve(sc: &Scenario, seed: u64, load: f64) -> Result<ForceCurve> {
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
    synthesize(&format!("curve {seed}"), &p, Model::AD2.normal, &opts)
}

/// The objective of one curve with 4 + 2 free parameters (a_F0, F_L, k_H, E* and the curve's
/// two offsets).
fn curve_objective(sc: &Scenario, curve: ForceCurve) -> Result<Objective> {
    let free = [Quantity::AF0, Quantity::FL, Quantity::KH, Quantity::EStar]
        .map(|quantity| Free {
            quantity,
            bounds: None,
        })
        .to_vec();
    Objective::from_scenario(sc, Model::AD2, free, vec![Experiment::force_curve(curve)])
}
