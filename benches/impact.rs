//! Criterion benchmarks of the forward model: one reference impact per method, a normal-only
//! impact, and the dual-number Jacobian of the rebound w.r.t. six parameters.
//! Run with `cargo bench`.

use adhfit::contact::Model;
use adhfit::impact::{integrate, lift_start, Geometry, Method, Options, Scene};
use adhfit::io::Scenario;
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Const, U1};
use num_dual::{Derivative, DualSVec64};
use std::hint::black_box;

fn reference() -> (Scene<f64>, adhfit::impact::Start<f64>) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/scenarios/paper_silica.toml"
    );
    let sc = Scenario::load(std::path::Path::new(path)).unwrap();
    (sc.scene(Model::AD2).unwrap(), sc.start())
}

fn impact(c: &mut Criterion) {
    let (scene, start) = reference();
    let t_c = scene.contact_time_scale(&start).unwrap();
    for (name, method) in [
        ("impact_ad2_dopri5_tol1e-9", Method::Dopri5 { tol: 1e-9 }),
        ("impact_ad2_dopri5_tol1e-6", Method::Dopri5 { tol: 1e-6 }),
        (
            "impact_ad2_verlet_tc/4000",
            Method::Verlet { dt: t_c / 4000.0 },
        ),
    ] {
        let opts = Options::new(method);
        c.bench_function(name, |b| {
            b.iter(|| integrate(black_box(&scene), &start, &opts, &mut ()).unwrap())
        });
    }
    let normal = Scene {
        geometry: Geometry::NormalPlane,
        ..scene
    };
    let opts = Options::new(Method::Dopri5 { tol: 1e-9 });
    c.bench_function("impact_normal_only_dopri5_tol1e-9", |b| {
        b.iter(|| integrate(black_box(&normal), &start, &opts, &mut ()).unwrap())
    });
}

fn jacobian(c: &mut Criterion) {
    let (scene, start) = reference();
    let opts = Options::new(Method::Dopri5 { tol: 1e-9 });
    c.bench_function("jacobian6_ad2_dopri5_tol1e-9", |b| {
        b.iter(|| {
            type D = DualSVec64<6>;
            let p = scene.params;
            let seed =
                |i: usize, x: f64| D::new(x, Derivative::derivative_generic(Const::<6>, U1, i));
            let mut q = p.map(D::from);
            q.w = seed(0, p.w);
            q.f_l = seed(1, p.f_l);
            q.e_star = seed(2, p.e_star);
            q.g_eff = seed(3, p.g_eff);
            q.mu = seed(4, p.mu);
            q.a_f0 = seed(5, p.a_f0);
            let s = Scene {
                params: q,
                model: scene.model,
                geometry: scene.geometry,
                z0: scene.z0,
            };
            let mut st = lift_start::<D>(&start);
            st.gap = q.a_f0;
            integrate(&s, &st, &opts, &mut ()).unwrap()
        })
    });
}

criterion_group!(benches, impact, jacobian);
criterion_main!(benches);
