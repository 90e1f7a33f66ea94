//! The scenes: normal-only, two spheres, starts away from the range edge, default settings.

use crate::common::*;
use adhfit::contact::Model;
use adhfit::impact::{Geometry, Method, Options, Scene, Start, Status};
use adhfit::io::{ImpactScene, Scenario, TargetKind};
use approx::assert_relative_eq;

fn scenario() -> Scenario {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/scenarios/paper_silica.toml"
    );
    Scenario::load(std::path::Path::new(path)).unwrap()
}

#[test]
fn normal_scene_matches_the_normal_part_of_the_oblique_one() {
    // The normal motion does not depend on the tangential one (docs/model.md §4–6).
    let p = reference();
    for model in Model::PRESETS {
        let ob = run(&oblique(p, model), &start(&p, 1.0, 1.0), &dopri(1e-10));
        let normal = Scene {
            geometry: Geometry::NormalPlane,
            ..oblique(p, model)
        };
        let n = run(&normal, &start(&p, 1.0, 1.0), &dopri(1e-10));
        assert_relative_eq!(
            n.rebound.unwrap().e_n,
            ob.rebound.unwrap().e_n,
            max_relative = 1e-8,
            epsilon = 0.0
        );
        assert_relative_eq!(
            n.points.A.unwrap().t,
            ob.points.A.unwrap().t,
            max_relative = 1e-8,
            epsilon = 0.0
        );
        assert!(n.transitions.is_empty() && n.points.B.is_none());
        assert!(n.effort.force_evaluations < ob.effort.force_evaluations);
    }
}

#[test]
fn two_spheres_use_reduced_radius_and_mass() {
    let mut sc = scenario();
    sc.target.kind = TargetKind::Sphere;
    sc.target.radius_m = Some(1.8e-6);
    sc.target.density_kg_m3 = Some(2201.0);
    let s = sc.scene(Model::AD1).unwrap();
    assert_eq!(s.geometry, Geometry::NormalSpheres);
    let (r1, r2) = (0.6e-6, 1.8e-6);
    assert_relative_eq!(
        s.params.r_eff,
        r1 * r2 / (r1 + r2),
        max_relative = 1e-14,
        epsilon = 0.0
    );
    let m = |r: f64| 4.0 / 3.0 * std::f64::consts::PI * r * r * r * 2201.0;
    assert_relative_eq!(
        s.params.m_eff,
        m(r1) * m(r2) / (m(r1) + m(r2)),
        max_relative = 1e-14,
        epsilon = 0.0
    );
    let out = run(&s, &sc.start(), &dopri(1e-10));
    let v_cr = s.params.critical_velocity();
    assert_relative_eq!(
        out.rebound.unwrap().e_n,
        (1.0 - v_cr * v_cr).sqrt(),
        max_relative = 1e-8,
        epsilon = 0.0
    );
    // An oblique two-sphere scene is not offered.
    sc.impact.scene = Some(ImpactScene::Oblique);
    assert!(sc.scene(Model::AD1).is_err());
}

#[test]
fn wide_start_gap_adds_free_flight() {
    let p = reference();
    let scene = oblique(p, Model::AD2);
    let edge = run(&scene, &start(&p, 1.0, 1.0), &dopri(1e-10));
    let gap = 10e-9;
    let far = run(
        &scene,
        &Start {
            gap,
            ..start(&p, 1.0, 1.0)
        },
        &dopri(1e-10),
    );
    let flight = (gap - p.a_f0) / 1.0;
    assert_relative_eq!(
        far.points.L.unwrap().t,
        edge.points.L.unwrap().t + flight,
        max_relative = 1e-9,
        epsilon = 0.0
    );
    assert_relative_eq!(
        far.rebound.unwrap().v_t,
        edge.rebound.unwrap().v_t,
        max_relative = 1e-8,
        epsilon = 0.0
    );
}

#[test]
fn start_inside_the_range_counts_the_approach_potential() {
    let p = reference();
    let scene = oblique(p, Model::AD1);
    let st = Start {
        gap: 0.5 * p.a_f0,
        ..start(&p, 1.0, 0.0)
    };
    let s = run(&scene, &st, &dopri(1e-11));
    let u0 = adhfit::contact::approach_potential(p.f_l, p.a_f0, -0.5 * p.a_f0);
    assert!(u0 < 0.0);
    assert_relative_eq!(
        s.energy.initial,
        0.5 * p.m_eff + u0,
        max_relative = 1e-14,
        epsilon = 0.0
    );
    // It leaves with the energy it had at the start less W.
    let v = s.rebound.unwrap().v_n;
    assert_relative_eq!(
        0.5 * p.m_eff * v * v,
        s.energy.initial - p.w,
        max_relative = 1e-8,
        epsilon = 0.0
    );
    // At rest inside the range without hysteresis: bound, reported stuck in finite time.
    let rest = Start {
        gap: 0.5 * p.a_f0,
        v_n: 0.0,
        ..st
    };
    let stuck = run(&oblique(p, Model::AND), &rest, &dopri(1e-9));
    assert_eq!(stuck.status, Status::Stuck);
}

#[test]
fn default_settings_reach_1e_6_on_the_reference_case() {
    let sc = scenario();
    let scene = sc.scene(Model::AD2).unwrap();
    let st = sc.start();
    let tight = run(&scene, &st, &dopri(1e-13));
    let t_c = scene.contact_time_scale(&st).unwrap();
    for opts in [
        Options::default(),
        Options::new(Method::Verlet {
            dt: adhfit::impact::DEFAULT_VERLET_FRACTION * t_c,
        }),
    ] {
        let s = run(&scene, &st, &opts);
        let (a, b) = (s.rebound.unwrap(), tight.rebound.unwrap());
        for (x, y) in [(a.v_n, b.v_n), (a.v_t, b.v_t), (a.omega, b.omega)] {
            assert_relative_eq!(x, y, max_relative = 1e-6, epsilon = 0.0);
        }
        assert_relative_eq!(
            s.points.A.unwrap().t,
            tight.points.A.unwrap().t,
            max_relative = 1e-6,
            epsilon = 0.0
        );
    }
}
