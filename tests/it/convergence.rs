//! Convergence orders once events are located: Verlet 2, Dormand–Prince 5.

use crate::common::*;
use adhfit::contact::Model;
use adhfit::impact::{Method, Options, Summary};

/// Largest relative error of the rebound and characteristic-time figures against `r`.
fn error(s: &Summary, r: &Summary) -> f64 {
    let (a, b) = (s.rebound.unwrap(), r.rebound.unwrap());
    let rel = |x: f64, y: f64| ((x - y) / y).abs();
    [
        rel(a.v_n, b.v_n),
        rel(a.v_t, b.v_t),
        rel(a.omega, b.omega),
        rel(s.points.A.unwrap().t, r.points.A.unwrap().t),
        rel(s.points.U.unwrap().t, r.points.U.unwrap().t),
        rel(s.points.C.unwrap().t, r.points.C.unwrap().t),
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

#[test]
fn verlet_is_second_order() {
    let p = reference();
    let st = start(&p, 1.0, 1.0);
    for model in Model::PRESETS {
        let scene = oblique(p, model);
        let reference = run(&scene, &st, &dopri(1e-13));
        let t_c = scene.contact_time_scale(&st).unwrap();
        let errs: Vec<f64> = [200.0, 400.0, 800.0, 1600.0]
            .iter()
            .map(|n| {
                let s = run(&scene, &st, &Options::new(Method::Verlet { dt: t_c / n }));
                error(&s, &reference)
            })
            .collect();
        eprintln!("{model}: verlet errors {errs:?}");
        for w in errs.windows(2) {
            let ratio = w[0] / w[1];
            assert!((3.0..5.5).contains(&ratio), "{model}: {errs:?}");
        }
    }
}

#[test]
fn dopri5_shows_fifth_order() {
    // With error control, the global error follows the tolerance and the step count grows like
    // tol^(-1/5); the observed order is log(err ratio) / log(step ratio).
    let p = reference();
    let st = start(&p, 1.0, 1.0);
    let scene = oblique(p, Model::AD2);
    let reference = run(&scene, &st, &dopri(1e-14));
    let a = run(&scene, &st, &dopri(1e-6));
    let b = run(&scene, &st, &dopri(1e-9));
    let (ea, eb) = (error(&a, &reference), error(&b, &reference));
    let (na, nb) = (a.effort.steps as f64, b.effort.steps as f64);
    let order = (ea / eb).ln() / (nb / na).ln();
    eprintln!("dopri5: errors {ea:e} {eb:e}, steps {na} {nb}, order {order:.2}");
    assert!(
        (4.0..6.5).contains(&order),
        "order {order}: {ea:e} {eb:e} {na} {nb}"
    );
    assert!(eb < 1e-6, "default tolerance reaches 1e-6: {eb:e}");
}
