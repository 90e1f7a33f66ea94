//! The public reference figures of docs/model.md §8, within 1e-4 relative.

use crate::common::*;
use adhfit::contact::Model;
use approx::assert_relative_eq;

const TOL: f64 = 1e-4;

#[test]
fn normal_figures_all_models() {
    let p = reference();
    for model in Model::PRESETS {
        let s = run(&oblique(p, model), &start(&p, 1.0, 1.0), &dopri(1e-9));
        let l = s.points.L.unwrap();
        let u = s.points.U.unwrap();
        assert_relative_eq!(l.t, 0.33595e-9, max_relative = TOL, epsilon = 0.0);
        assert_relative_eq!(u.t, 2.2698e-9, max_relative = TOL, epsilon = 0.0);
        assert_relative_eq!(u.h, 1.3165e-9, max_relative = TOL, epsilon = 0.0);
        assert_relative_eq!(u.f_n, 1.9000e-6, max_relative = TOL, epsilon = 0.0);
        assert_relative_eq!(u.f_n / p.f_l, 380.0, max_relative = TOL, epsilon = 0.0);
    }
}

#[test]
fn ad_pull_off_restitution_and_contact_end() {
    let p = reference();
    for model in [Model::AD1, Model::AD2] {
        let s = run(&oblique(p, model), &start(&p, 1.0, 1.0), &dopri(1e-9));
        let a = s.points.A.unwrap();
        assert_relative_eq!(-a.f_n, 0.61016e-6, max_relative = TOL, epsilon = 0.0);
        // The "reference" column of docs/model.md §8 gives 122.0; its own F_A = 0.61016 µN makes it
        // 122.03 (rounding).
        assert_relative_eq!(-a.f_n / p.f_l, 122.03, max_relative = TOL, epsilon = 0.0);
        assert_relative_eq!(a.t, 4.3301e-9, max_relative = TOL, epsilon = 0.0);
        let e_n = s.rebound.unwrap().e_n;
        assert_relative_eq!(e_n, 0.70558, max_relative = TOL, epsilon = 0.0);
        let v_cr = (2.0 * p.w / p.m_eff).sqrt();
        assert_relative_eq!(v_cr, 0.70863, max_relative = TOL, epsilon = 0.0);
        assert_relative_eq!(
            e_n,
            (1.0 - v_cr * v_cr).sqrt(),
            max_relative = 1e-8,
            epsilon = 0.0
        );
    }
}

#[test]
fn and_contact_end_and_restitution() {
    let p = reference();
    let s = run(&oblique(p, Model::AND), &start(&p, 1.0, 1.0), &dopri(1e-9));
    assert_relative_eq!(
        s.points.A.unwrap().t,
        4.2036e-9,
        max_relative = TOL,
        epsilon = 0.0
    );
    assert_relative_eq!(
        s.rebound.unwrap().e_n,
        1.0,
        max_relative = 1e-8,
        epsilon = 0.0
    );
}

#[test]
fn shipped_scenario_is_the_reference_case() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/scenarios/paper_silica.toml"
    );
    let sc = adhfit::io::Scenario::load(std::path::Path::new(path)).unwrap();
    let scene = sc.scene(Model::AD2).unwrap();
    let p = reference();
    assert_relative_eq!(
        scene.params.m_eff,
        1.99142e-15,
        max_relative = 1e-5,
        epsilon = 0.0
    );
    assert_relative_eq!(
        scene.params.e_star,
        38.616e9,
        max_relative = 1e-4,
        epsilon = 0.0
    );
    assert_relative_eq!(scene.params.w, p.w, max_relative = 1e-12, epsilon = 0.0);
    assert_relative_eq!(
        scene.params.k_h().unwrap(),
        297.6,
        max_relative = 1e-3,
        epsilon = 0.0
    );
    assert_relative_eq!(
        scene.params.g_eff,
        5.838e9,
        max_relative = 1e-12,
        epsilon = 0.0
    );
}
