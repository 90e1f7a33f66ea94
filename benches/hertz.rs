//! The Hertz fit of a real curve, as `adhfit bench` times it (`fit_hertz_6000_s`): the
//! 6000-point approach of `data/jpk/force-save-example.jpk-force` (the README's AFM quick
//! start), R = 5 µm, ν = 0.5, free E with the contact point and baseline, the objective built
//! as `adhfit fit FILE --radius 5e-6 --poisson 0.5 --model hertz --free E` builds it. Measured:
//! one f64 residual evaluation and one Jacobian (with its residuals, the row-major buffer the
//! optimiser takes) at the solution, and the whole fit call.

use adhfit::fit::{fit, FitModel, FitPlan, Quantity};
use adhfit::io::ProbeSettings;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

const CURVE: &str = "data/jpk/force-save-example.jpk-force";

fn hertz(c: &mut Criterion) {
    let plan = FitPlan {
        probe: ProbeSettings {
            radius_m: Some(5e-6),
            sample_poisson: Some(0.5),
            ..ProbeSettings::default()
        },
        model: Some(FitModel::Hertz),
        free: vec![Quantity::E],
        ..FitPlan::default()
    };
    let prepared = plan.prepare().unwrap();
    let curves = prepared.read(&[CURVE.into()]).unwrap();
    let (obj, opts) = prepared.objective_for(curves).unwrap();
    assert_eq!(obj.rows(), 6000, "the approach's points");
    let u = fit(&obj, &opts).unwrap().solution;
    c.bench_function("hertz_6000_residuals", |b| {
        b.iter(|| obj.residuals(black_box(&u)).unwrap())
    });
    c.bench_function("hertz_6000_jacobian", |b| {
        b.iter(|| obj.jacobian_rows(black_box(&u)).unwrap())
    });
    let mut g = c.benchmark_group("fit");
    g.sample_size(30);
    g.bench_function("fit_hertz_6000", |b| {
        b.iter(|| fit(black_box(&obj), &opts).unwrap())
    });
    g.finish();
}

criterion_group!(benches, hertz);
criterion_main!(benches);
