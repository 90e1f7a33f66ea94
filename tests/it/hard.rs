//! Hard cases: extreme sizes, stiffnesses, friction and speeds keep a finite run, a decided
//! status and an energy balance error ≤ 1e-8 of the initial energy.

use crate::common::*;
use adhfit::integrator::Status;
use adhfit::model::Model;
use adhfit::params::Params;
use approx::assert_relative_eq;

#[test]
fn extreme_parameters_keep_the_energy_balance() {
    let base = reference();
    let cases: Vec<(&str, Params<f64>, f64, f64)> = vec![
        ("R = 10 nm", params(10e-9, 75e9), 10.0, 1.0),
        ("R = 100 um", params(100e-6, 75e9), 1.0, 1.0),
        ("E = 1 MPa", params(0.6e-6, 1e6), 1.0, 1.0),
        ("E = 1 TPa", params(0.6e-6, 1e12), 1.0, 1.0),
        ("mu = 10", Params { mu: 10.0, ..base }, 1.0, 1.0),
        ("mu = 0", Params { mu: 0.0, ..base }, 1.0, 1.0),
        ("100 m/s", base, 100.0, 0.0),
        ("89 degrees", base, 1f64.to_radians().tan(), 1.0),
    ];
    for (name, p, vn, vt) in cases {
        for model in Model::PRESETS {
            let s = run(&oblique(p, model), &start(&p, vn, vt), &dopri(1e-9));
            let e = s.energy;
            assert!(
                e.initial.is_finite() && e.final_.is_finite(),
                "{name} {model}"
            );
            assert!(
                e.balance_error.abs() <= 1e-8 * e.initial,
                "{name} {model}: {e:?}"
            );
            let v_cr = if model == Model::AND {
                0.0
            } else {
                p.critical_velocity()
            };
            let expect = if vn > v_cr {
                Status::Rebound
            } else {
                Status::Stuck
            };
            assert_eq!(s.status, expect, "{name} {model}");
        }
    }
}

#[test]
fn zero_hysteresis_equals_and_exactly() {
    let p = Params {
        w: 0.0,
        ..reference()
    };
    let st = start(&p, 1.0, 1.0);
    let and = run(&oblique(p, Model::AND), &st, &dopri(1e-9));
    for model in [Model::AD1, Model::AD2] {
        let ad = run(&oblique(p, model), &st, &dopri(1e-9));
        assert_eq!(ad.points, and.points);
        assert_eq!(ad.rebound, and.rebound);
    }
    assert_relative_eq!(and.rebound.unwrap().e_n, 1.0, max_relative = 1e-8);
}
