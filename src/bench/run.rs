//! The measurements of `adhfit bench`, in order: the work–precision ladder of every preset on
//! the reference impact, the Jacobian cost at the cheapest 1e-6 setting, the quasi-static
//! force and a fit on a 2000-point synthetic curve, and a batch of independent fits on two
//! threads. Front ends call [`measure`] and write the [`Report`].

use std::path::Path;
use std::time::Instant;

use crate::afm::synth::{synthesize, SynthOptions};
use crate::afm::ForceCurve;
use crate::bench::report::{machine, Report, Targets};
use crate::bench::workprecision::{cheapest, impact_ladder, jacobian_ratio, ladder, median_time};
use crate::contact::model::Model;
use crate::contact::path::path_force;
use crate::error::{Error, Result};
use crate::fit::{fit, Experiment, FitOptions, Free, Objective, Quantity};
use crate::impact::{Method, Options, Scene, Start};
use crate::io::scenario::Scenario;

/// How much to measure.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BenchOptions {
    /// A short ladder and short timing budgets (a smoke test; the figures are rougher); the
    /// batch is 64 curves instead of 1024 and is not reported as the 1024-curve figure.
    pub quick: bool,
}

/// Runs every measurement; `progress` receives a line after each stage (the CLI prints them
/// on stderr). Takes minutes (seconds with `quick`).
pub fn measure(opts: &BenchOptions, progress: &mut dyn FnMut(&str)) -> Result<Report> {
    let quick = opts.quick;
    let budget = if quick { 0.02 } else { 0.3 };
    let methods = ladder(quick);
    let (mut impact, mut failures) = (Vec::new(), Vec::new());
    for model in Model::PRESETS {
        let (scene, start) = reference(model);
        let (p, f) = impact_ladder(&scene, &start, &methods, budget)?;
        progress(&format!("{model}: {} settings measured", p.len()));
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
    let iopts = Options::new(method);
    let j1 = jacobian_ratio::<1>(&scene, &start, &iopts, budget * 3.0);
    let j4 = jacobian_ratio::<4>(&scene, &start, &iopts, budget * 3.0);
    let j6 = jacobian_ratio::<6>(&scene, &start, &iopts, budget * 3.0);
    progress("gradients measured");
    // Quasi-static curve and fit.
    let sc = reference_scenario()?;
    let curve = bench_curve(&sc, 1, 1e-6)?;
    let h = curve.h.clone();
    let obj = curve_objective(&sc, curve)?;
    let u = crate::fit::strategy::initial_coordinates(&obj, &FitOptions::default());
    let params = obj.params(&u);
    let curve_eval = median_time(budget, || path_force(&params, Model::AD2.normal, &h));
    let fit_time = median_time(budget * 5.0, || fit(&obj, &FitOptions::default()));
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
    Ok(Report {
        machine: machine(),
        profile: if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        },
        version: env!("CARGO_PKG_VERSION"),
        quick,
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
            batch_1024_2threads_s: (!quick).then_some(batch_s),
        },
        batch_curves: n_batch,
        batch_s,
        batch_converged: ok,
    })
}

/// The reference oblique impact of MODEL.md §6.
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
