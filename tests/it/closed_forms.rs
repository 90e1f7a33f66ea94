//! Closed-form checks that hold for any parameters (docs/model.md §8), for the reference case and
//! three other parameter sets.

use crate::common::*;
use adhfit::contact::{Model, HERTZ_TIME_FACTOR};
use adhfit::impact::{
    critical_velocity, integrate, EventKind, Geometry, Mode, Observer, Sample, Scene, Start, OM, VX,
};
use approx::assert_relative_eq;

#[test]
fn and_without_friction_conserves_energy() {
    for (name, mut p, vn, vt) in parameter_sets() {
        p.mu = 0.0;
        let s = run(&oblique(p, Model::AND), &start(&p, vn, vt), &dopri(1e-11));
        let e = s.energy;
        assert_relative_eq!(e.final_, e.initial, max_relative = 1e-8, epsilon = 0.0);
        assert!(e.friction.abs() <= 1e-12 * e.initial, "{name}");
        let r = s.rebound.unwrap();
        assert_relative_eq!(r.e_n, 1.0, max_relative = 1e-8, epsilon = 0.0);
        assert_relative_eq!(r.v_t, vt, max_relative = 1e-12, epsilon = 0.0);
    }
}

#[test]
fn ad_dissipates_exactly_w_in_the_normal_direction() {
    for (name, p, vn, vt) in parameter_sets() {
        for model in [Model::AD1, Model::AD2] {
            let s = run(&oblique(p, model), &start(&p, vn, vt), &dopri(1e-11));
            let r = s.rebound.unwrap_or_else(|| panic!("{name}: stuck"));
            let lost = 0.5 * p.m_eff * (vn * vn - r.v_n * r.v_n);
            assert_relative_eq!(lost, p.w, max_relative = 1e-8, epsilon = 0.0);
            assert_relative_eq!(
                s.energy.adhesion_hysteresis,
                p.w,
                max_relative = 1e-8,
                epsilon = 0.0
            );
            let v_cr = p.critical_velocity();
            assert_relative_eq!(
                r.e_n,
                (1.0 - v_cr * v_cr / (vn * vn)).sqrt(),
                max_relative = 1e-8,
                epsilon = 0.0
            );
            // Energy balance: the integrated works match the kinetic energy change.
            assert!(
                s.energy.balance_error.abs() <= 1e-8 * s.energy.initial,
                "{name} {model}: {:?}",
                s.energy
            );
        }
    }
}

#[test]
fn hertz_only_overlap_and_contact_time() {
    for (name, mut p, vn, _) in parameter_sets() {
        p.f_l = 0.0;
        p.w = 0.0;
        p.mu = 0.0;
        for geometry in [Geometry::NormalPlane, Geometry::ObliquePlane] {
            let scene = Scene {
                params: p,
                model: Model::AD2,
                geometry,
                z0: p.lever,
            };
            let s = run(&scene, &start(&p, vn, 0.0), &dopri(1e-10));
            let k = 4.0 / 3.0 * p.e_star * p.r_eff.sqrt();
            let h_max = (5.0 * p.m_eff * vn * vn / (4.0 * k)).powf(0.4);
            let t_c = s.points.A.unwrap().t - s.points.L.unwrap().t;
            let rel = |a: f64, b: f64| ((a - b) / b).abs();
            assert!(rel(s.points.U.unwrap().h, h_max) <= 1e-6, "{name}: h_max");
            assert!(
                rel(t_c, HERTZ_TIME_FACTOR * h_max / vn) <= 1e-6,
                "{name}: t_c"
            );
            assert!(rel(s.rebound.unwrap().e_n, 1.0) <= 1e-8, "{name}: e_N");
        }
    }
    // docs/model.md §8 figures for the reference case: 1.31255 nm and 3.8631 ns.
    let p = reference();
    assert_relative_eq!(
        p.hertz_max_overlap(1.0),
        1.31255e-9,
        max_relative = 1e-5,
        epsilon = 0.0
    );
    assert_relative_eq!(
        p.hertz_contact_time(1.0),
        3.8631e-9,
        max_relative = 1e-4,
        epsilon = 0.0
    );
}

#[test]
fn critical_velocity_equals_closed_form() {
    for (name, p, _, vt) in parameter_sets() {
        let scene = oblique(p, Model::AD2);
        let c = critical_velocity(&scene, &start(&p, 1.0, vt), &dopri(1e-10), 1e-9).unwrap();
        assert_relative_eq!(
            c.simulated,
            c.closed_form,
            max_relative = 1e-6,
            epsilon = 0.0
        );
        assert_relative_eq!(
            c.closed_form,
            (2.0 * p.w / p.m_eff).sqrt(),
            max_relative = 1e-14,
            epsilon = 0.0
        );
        let _ = name;
    }
}

#[test]
fn sticking_is_decided_on_both_sides_of_the_threshold() {
    let p = reference();
    let v_cr = p.critical_velocity();
    for model in [Model::AD1, Model::AD2] {
        let scene = oblique(p, model);
        let below = run(&scene, &start(&p, 0.99 * v_cr, 0.5), &dopri(1e-9));
        let above = run(&scene, &start(&p, 1.01 * v_cr, 0.5), &dopri(1e-9));
        assert_eq!(below.status, adhfit::impact::Status::Stuck);
        assert!(below.rebound.is_none() && below.points.A.is_none());
        assert_eq!(above.status, adhfit::impact::Status::Rebound);
    }
}

/// Tracks Iω + m R ẋ, the angular momentum about the contact point.
struct AngularMomentum {
    scene: Scene<f64>,
    l0: Option<f64>,
    max_dev: f64,
}

impl AngularMomentum {
    fn check(&mut self, y: &adhfit::impact::Vector<f64>) {
        let p = &self.scene.params;
        let l = p.inertia * y[OM] + p.m_eff * p.lever * y[VX];
        let l0 = *self.l0.get_or_insert(l);
        self.max_dev = self.max_dev.max((l - l0).abs() / l0.abs());
    }
}

impl Observer<f64> for AngularMomentum {
    fn sample(&mut self, s: &Sample<'_, f64>) {
        self.check(s.y);
    }
    fn event(&mut self, _: EventKind, s: &Sample<'_, f64>, _: &Mode<f64>) {
        self.check(s.y);
    }
}

#[test]
fn angular_momentum_about_the_contact_point_is_conserved() {
    for (_, p, vn, vt) in parameter_sets() {
        for model in Model::PRESETS {
            let scene = oblique(p, model);
            let st = Start {
                omega: -0.3 * vt / p.lever,
                ..start(&p, vn, vt)
            };
            for opts in [dopri(1e-9), verlet_for(&scene, &st)] {
                let mut obs = AngularMomentum {
                    scene,
                    l0: None,
                    max_dev: 0.0,
                };
                integrate(&scene, &st, &opts, &mut obs).unwrap();
                // Both methods preserve linear invariants exactly, up to round-off.
                assert!(obs.max_dev < 1e-12, "{model}: {}", obs.max_dev);
            }
        }
    }
}

fn verlet_for(scene: &Scene<f64>, st: &Start<f64>) -> adhfit::impact::Options {
    let t_c = scene.contact_time_scale(st).unwrap();
    adhfit::impact::Options::new(adhfit::impact::Method::Verlet { dt: t_c / 500.0 })
}
