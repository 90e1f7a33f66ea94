//! Hard cases: extreme sizes, stiffnesses, friction and speeds keep a finite run, a decided
//! status and an energy balance error ≤ 1e-8 of the initial energy.

use crate::common::*;
use adhfit::contact::{Model, Params};
use adhfit::impact::Status;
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
            let status = balanced(name, &p, model, &start(&p, vn, vt));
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
            assert_eq!(status, expect, "{name} {model}");
        }
    }
}

/// The energy balance holds to 1e-8 of the start's energy at the default tolerance over the
/// whole range: radii 1 nm to 100 µm, moduli 1 MPa to 1 TPa (the reference material scaled as
/// in `params`), speeds from half the critical velocity to 100 m/s, head-on to 71.6°, every
/// model. The slow small particles are the hard part: at R = 1 nm and 1 m/s the attraction
/// gives the particle about 300 times the energy it brought.
#[test]
fn the_energy_balance_holds_across_sizes_moduli_and_speeds() {
    let mut misses = Vec::new();
    for r in [1e-9, 3e-9, 10e-9, 100e-9, 0.6e-6, 10e-6, 100e-6] {
        for e in [1e6, 1e8, 75e9, 1e12] {
            let p = params(r, e);
            let v_cr = p.critical_velocity();
            for v in [0.5 * v_cr, 1.5 * v_cr, 1.0, 100.0] {
                for tangent in [0.0, 1.0, 3.0] {
                    for model in Model::PRESETS {
                        let st = start(&p, v, v * tangent);
                        let at = format!("R = {r:e} m, E = {e:e} Pa, v = {v:.3e} m/s, v_T/v_N = {tangent}, {model}");
                        match adhfit::impact::simulate(
                            &oblique(p, model),
                            &st,
                            &dopri(adhfit::impact::DEFAULT_TOLERANCE),
                            &mut (),
                        ) {
                            Ok((s, _)) => {
                                let rel = s.energy.balance_error.abs() / s.energy.initial;
                                if rel.is_nan() || rel > 1e-8 {
                                    misses.push(format!("{at}: {rel:e}"));
                                }
                            }
                            Err(err) => misses.push(format!("{at}: {err}")),
                        }
                    }
                }
            }
        }
    }
    assert!(
        misses.is_empty(),
        "{} misses:\n{}",
        misses.len(),
        misses.join("\n")
    );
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
    assert_relative_eq!(
        and.rebound.unwrap().e_n,
        1.0,
        max_relative = 1e-8,
        epsilon = 0.0
    );
}

/// Energy balance, finiteness and status of one run.
fn balanced(name: &str, p: &Params<f64>, model: Model, st: &adhfit::impact::Start<f64>) -> Status {
    let s = run(&oblique(*p, model), st, &dopri(1e-9));
    let e = s.energy;
    assert!(
        e.initial.is_finite() && e.final_.is_finite(),
        "{name} {model}"
    );
    assert!(
        e.balance_error.abs() <= 1e-8 * e.initial,
        "{name} {model}: {e:?}"
    );
    s.status
}

#[test]
fn head_on_and_a_start_inside_the_attraction_range() {
    let p = reference();
    for model in Model::PRESETS {
        // 0°: no tangential motion at all.
        assert_eq!(
            balanced("head-on", &p, model, &start(&p, 1.0, 0.0)),
            Status::Rebound
        );
        // Starting at half the range: the attraction has already pulled on the particle, so
        // it arrives faster than v_N0 but the energy bookkeeping starts from that point.
        let inside = adhfit::impact::Start {
            gap: 0.5 * p.a_f0,
            ..start(&p, 1.0, 1.0)
        };
        assert_eq!(balanced("inside", &p, model, &inside), Status::Rebound);
    }
}

#[test]
fn barely_touching_and_incompressible_edges_keep_the_hertz_closed_forms() {
    // W = F_L = 0 (pure Hertz): a particle at 1e-4 m/s barely touches (h_U ≈ 8e-13 m), and
    // ν → 0.5 (0.4999) stays valid; both follow h_max = (5 m v² / 4K)^{2/5} and
    // t_c = 2.9433 h_max / v (docs/model.md §8).
    let nu = 0.4999;
    let e_star = adhfit::contact::effective_modulus(75e9, nu, 75e9, nu);
    for (name, p, v) in [
        (
            "barely touching",
            Params {
                w: 0.0,
                f_l: 0.0,
                ..reference()
            },
            1e-4,
        ),
        (
            "nu = 0.4999",
            Params {
                w: 0.0,
                f_l: 0.0,
                e_star,
                ..reference()
            },
            1.0,
        ),
    ] {
        let s = run(&oblique(p, Model::AD2), &start(&p, v, 0.0), &dopri(1e-10));
        let h_max = p.hertz_max_overlap(v);
        let t_c = s.points.A.unwrap().t - s.points.L.unwrap().t;
        assert_relative_eq!(
            s.points.U.unwrap().h,
            h_max,
            max_relative = 1e-6,
            epsilon = 0.0
        );
        assert_relative_eq!(
            t_c,
            p.hertz_contact_time(v),
            max_relative = 1e-6,
            epsilon = 0.0
        );
        assert_relative_eq!(
            s.rebound.unwrap().e_n,
            1.0,
            max_relative = 1e-8,
            epsilon = 0.0
        );
        assert!(
            s.energy.balance_error.abs() <= 1e-8 * s.energy.initial,
            "{name}"
        );
    }
}

#[test]
fn a_too_large_user_step_is_refused_not_silently_wrong() {
    use adhfit::impact::{integrate, Method, Options};
    let p = reference();
    let scene = oblique(p, Model::AD2);
    let t_c = p.hertz_contact_time(1.0);
    let err = integrate(
        &scene,
        &start(&p, 1.0, 1.0),
        &Options::new(Method::Verlet { dt: 0.2 * t_c }),
        &mut (),
    )
    .unwrap_err();
    assert!(
        err.to_string().contains("tenth of the Hertz contact time"),
        "{err}"
    );
}

#[test]
fn gradients_stay_finite_and_exact_in_hard_cases() {
    use adhfit::impact::{integrate, lift_start, Method, Options, Scene, VN, VX};
    use num_dual::Dual64;
    let base = reference();
    let opts = Options::new(Method::Dopri5 { tol: 1e-12 });
    for (name, p, vn, vt) in [
        ("R = 10 nm", params(10e-9, 75e9), 10.0, 1.0),
        ("E = 1 MPa", params(0.6e-6, 1e6), 1.0, 1.0),
        ("mu = 10", Params { mu: 10.0, ..base }, 1.0, 1.0),
        ("89 degrees", base, 1f64.to_radians().tan(), 1.0),
    ] {
        // d/dW of the rebound (v_N, v_T) by dual numbers against central differences.
        let rebound = |w: Dual64| {
            let q = Params {
                w,
                ..p.map(Dual64::from)
            };
            let scene = Scene {
                params: q,
                model: Model::AD2,
                geometry: adhfit::impact::Geometry::ObliquePlane,
                z0: p.lever,
            };
            let o = integrate(
                &scene,
                &lift_start::<Dual64>(&start(&p, vn, vt)),
                &opts,
                &mut (),
            )
            .unwrap();
            [-o.y[VN], o.y[VX]]
        };
        let d = rebound(Dual64::new(p.w, 1.0));
        let step = 1e-4 * p.w;
        let (a, b) = (
            rebound(Dual64::from(p.w + step)),
            rebound(Dual64::from(p.w - step)),
        );
        for i in 0..2 {
            let fd = (a[i].re - b[i].re) / (2.0 * step);
            assert!(d[i].eps.is_finite(), "{name}: derivative {i} not finite");
            let scale = (d[0].eps.abs()).max(d[i].eps.abs());
            assert!(
                (d[i].eps - fd).abs() <= 1e-5 * scale,
                "{name} {i}: dual {:e} fd {fd:e}",
                d[i].eps
            );
        }
    }
}

#[test]
fn a_stuck_particle_bounces_in_the_well_until_it_cannot_leave_the_contact() {
    use adhfit::impact::integrate;
    let p = reference();
    let v_cr = p.critical_velocity();
    for model in [Model::AD1, Model::AD2] {
        let scene = oblique(p, model);
        let mut opts = dopri(1e-9);
        opts.follow_stuck = true;
        // Just below v_cr: after the first cycle the particle still reaches the detachment zone
        // (whose depth is about (F_L + F_d0) a_F0 / 2 ≈ 0.2 W here), turns back and touches
        // again; the second cycle's W traps it in the contact.
        let st = start(&p, 0.97 * v_cr, 0.3);
        let out = integrate(&scene, &st, &opts, &mut ()).unwrap();
        assert_eq!(out.status, Status::Stuck, "{model}");
        // It bounced: several contact cycles, each dissipating W, before it was trapped.
        assert!(
            out.mode.contacts > 1,
            "{model}: {} contacts",
            out.mode.contacts
        );
        let s = run(&scene, &st, &opts);
        let e = s.energy;
        assert!(e.balance_error.abs() <= 1e-8 * e.initial, "{model}: {e:?}");
        // Hysteresis: W for the second cycle (booked in full once its unloading begins) plus
        // the first cycle's loop up to where the particle turned back inside the detachment
        // zone, so strictly between 1 and 2 W (the first verdict alone books exactly W).
        let ratio = e.adhesion_hysteresis / p.w;
        assert!(ratio > 1.01 && ratio < 2.0, "{model}: {ratio}");
        // Without following, the run ends at the first verdict, with one contact.
        let first = integrate(&scene, &st, &dopri(1e-9), &mut ()).unwrap();
        assert_eq!(first.mode.contacts, 1);
        assert!(first.t < out.t);
    }
}
