//! Calibration kernels: the quasi-static force of a 2000-point curve, its residual Jacobian
//! (4 physical + 2 nuisance parameters) and one full fit.

use adhfit::afm::{synthesize, SynthOptions};
use adhfit::contact::{path_force, Model};
use adhfit::fit::{fit, initial_coordinates, Experiment, FitOptions, Free, Objective, Quantity};
use adhfit::io::Scenario;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn objective() -> Objective {
    let sc = Scenario::load("data/scenarios/paper_silica.toml".as_ref()).unwrap();
    let p = sc.scene(Model::AD2).unwrap().params;
    let opts = SynthOptions {
        max_load: 1e-6,
        noise: 2e-9,
        points: 1000,
        contact_offset: 1e-9,
        force_offset: 1e-9,
        ..SynthOptions::default()
    };
    let c = synthesize("bench", &p, Model::AD2.normal, &opts).unwrap();
    let free = [Quantity::AF0, Quantity::FL, Quantity::KH, Quantity::EStar]
        .map(|quantity| Free {
            quantity,
            bounds: None,
        })
        .to_vec();
    Objective::from_scenario(&sc, Model::AD2, free, vec![Experiment::force_curve(c)]).unwrap()
}

fn kernels(c: &mut Criterion) {
    let obj = objective();
    let u = initial_coordinates(&obj, &FitOptions::default());
    let p = obj.params(&u);
    let h: Vec<f64> = match &obj.experiments[0].kind {
        adhfit::fit::Kind::ForceCurve(t) => t.curve.h.clone(),
        _ => unreachable!(),
    };
    c.bench_function("curve_eval_2000_f64", |b| {
        b.iter(|| path_force(black_box(&p), Model::AD2.normal, black_box(&h)))
    });
    c.bench_function("curve_residuals_2000", |b| {
        b.iter(|| obj.residuals(black_box(&u)).unwrap())
    });
    c.bench_function("curve_jacobian_2000_4plus2", |b| {
        b.iter(|| obj.jacobian(black_box(&u)).unwrap())
    });
    let mut g = c.benchmark_group("fit");
    g.sample_size(20);
    g.bench_function("fit_2000_4plus2", |b| {
        b.iter(|| fit(black_box(&obj), &FitOptions::default()).unwrap())
    });
    g.finish();
}

criterion_group!(benches, kernels);
criterion_main!(benches);
