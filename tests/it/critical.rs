//! The critical sticking velocity by safeguarded Newton on the escape margin (issue 15):
//! against an independent bisection on stuck/rebound verdicts and against the closed forms
//! (eq. 5, docs/model.md §3), within 8 impacts at 1e-9; the margin's dual derivative against
//! central differences and against its closed form m_eff v_N0.

use crate::common::*;
use adhfit::contact::{approach_potential, Model, Params};
use adhfit::impact::{
    critical_velocity, escape_margin, escape_margin_slope, integrate, Geometry, Method, Options,
    Scene, Start, Status,
};

/// The reference: the old bisection, written again here on the integrator's verdicts alone
/// (no margin, no derivative), between 0 (stuck: at rest the particle cannot gain the W it
/// loses) and a doubling upper end, to `rel_tol` of the upper end. Returns the midpoint, within
/// `rel_tol`/2 of the speed where the verdict changes.
fn bisect(scene: &Scene<f64>, start: &Start<f64>, opts: &Options, v0: f64, rel_tol: f64) -> f64 {
    let mut o = *opts;
    o.stop_at_verdict = true;
    let stuck = |v: f64| {
        let s = Start { v_n: v, ..*start };
        integrate(scene, &s, &o, &mut ()).unwrap().status == Status::Stuck
    };
    let (mut lo, mut hi) = (0.0, 2.0 * v0);
    while stuck(hi) {
        hi *= 2.0;
    }
    while hi - lo > rel_tol * hi {
        let mid = 0.5 * (lo + hi);
        if stuck(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Sizes and moduli around the reference case (F_L ∝ R, W ∝ R²).
fn cases() -> Vec<(&'static str, Params<f64>)> {
    vec![
        ("reference", reference()),
        ("R = 0.1 um", params(0.1e-6, 75e9)),
        ("R = 5 um", params(5e-6, 75e9)),
        ("E = 1 GPa", params(0.6e-6, 1e9)),
    ]
}

/// From the range edge the root is eq. 5 itself. The bisection reference runs to 1e-11, so
/// its answer is within 5e-12 of the verdict's sign change, and Newton must land within 1e-9
/// of it. Against the closed form the bound is the integration error of the margin: at
/// tolerance 1e-12 the Dormand–Prince energy at h_U is good to about 1e-11 of W (it falls
/// tenfold per decade of tolerance), far inside 1e-9.
#[test]
fn newton_agrees_with_bisection_and_the_closed_form_in_at_most_8_impacts() {
    for tol in [1e-9, 1e-12] {
        let opts = dopri(tol);
        for (name, p) in cases() {
            for model in [Model::AD1, Model::AD2] {
                let scene = oblique(p, model);
                let st = start(&p, 1.0, 1.0);
                let c = critical_velocity(&scene, &st, &opts, 1e-9).unwrap();
                let closed = (2.0 * p.w / p.m_eff).sqrt();
                let b = bisect(&scene, &st, &opts, closed, 1e-11);
                let at = format!("{name} {model} tol {tol:e}: {c:?}, bisection {b}");
                assert!(rel(c.simulated, b) <= 1e-9, "{at}");
                assert!(c.simulations >= 1 && c.simulations <= 8, "{at}");
                assert!(rel(c.closed_form, closed) <= 1e-15, "{at}");
                if tol <= 1e-12 {
                    assert!(rel(c.simulated, closed) <= 1e-9, "{at}");
                }
            }
        }
    }
}

/// From inside the range the particle starts with the approach potential U_app(h0) < 0, so
/// the root is sqrt(2 (W − U_app(h0)) / m_eff), not eq. 5: with W = 1 aJ (k_H = 0.6, the
/// paper's intended range) and h0 = −a_F0/2, U_app = −F_L a_F0/6 moves it by 13 %, and the
/// search must step off its eq. 5 start. From outside the range (free flight first) the root
/// is eq. 5 again. The closed-form bound is looser than from the edge (1e-8): W is 1/500 of
/// the reference W while the energies the margin is the difference of are not.
#[test]
fn a_start_inside_the_range_moves_the_root_and_newton_follows() {
    let p = Params {
        w: 1e-18,
        ..reference()
    };
    let opts = dopri(1e-12);
    for (gap, steps_off) in [(0.5 * p.a_f0, true), (3.0 * p.a_f0, false)] {
        for model in [Model::AD1, Model::AD2] {
            let scene = oblique(p, model);
            let st = Start {
                gap,
                ..start(&p, 1.0, 1.0)
            };
            let c = critical_velocity(&scene, &st, &opts, 1e-9).unwrap();
            let u0 = approach_potential(p.f_l, p.a_f0, (-gap).max(-p.a_f0));
            let closed = (2.0 * (p.w - u0) / p.m_eff).sqrt();
            let b = bisect(&scene, &st, &opts, closed, 1e-11);
            let at = format!("gap {gap:e} {model}: {c:?}, bisection {b}, closed {closed}");
            assert!(rel(c.simulated, b) <= 1e-9, "{at}");
            assert!(rel(c.simulated, closed) <= 1e-8, "{at}");
            assert!(c.simulations <= 8, "{at}");
            if steps_off {
                assert!(rel(closed, c.closed_form) > 0.1, "{at}");
                assert!(c.simulations >= 2, "{at}");
            }
        }
    }
}

/// The search does not depend on the geometry or the method: two spheres with Verlet, a
/// normal-only plane with Dormand–Prince, against the bisection on the same settings.
#[test]
fn newton_agrees_with_bisection_for_other_geometries_and_verlet() {
    let p = reference();
    for (geometry, method) in [
        (Geometry::NormalSpheres, Method::Verlet { dt: 1e-13 }),
        (Geometry::NormalPlane, Method::Verlet { dt: 1e-12 }),
        (Geometry::NormalPlane, Method::Dopri5 { tol: 1e-9 }),
    ] {
        let scene = Scene {
            params: p,
            model: Model::AD2,
            geometry,
            z0: 2.0 * p.lever,
        };
        let st = start(&p, 1.0, 0.0);
        let opts = Options::new(method);
        let c = critical_velocity(&scene, &st, &opts, 1e-9).unwrap();
        let b = bisect(&scene, &st, &opts, c.closed_form, 1e-11);
        let at = format!("{geometry:?} {method:?}: {c:?}, bisection {b}");
        assert!(rel(c.simulated, b) <= 1e-9, "{at}");
        assert!(c.simulations <= 8, "{at}");
    }
}

/// d(margin)/d(v_N0) from one Dual64 impact against a central difference of f64 margins
/// (step 1e-4 v: the margin is quadratic in v, so the difference has no truncation error) and
/// against m_eff v_N0 (the margin is ½ m_eff v_N0² − W from the range edge). The dual part is
/// the exact derivative along the steps taken, while the controller's steps also move with
/// v_N0; the two differ by the derivative of the integration error, about 1e-10 relative at
/// tolerance 1e-12 (it grows a hundredfold at 1e-10), hence 1e-9.
#[test]
fn margin_slope_from_duals_equals_central_differences() {
    let opts = dopri(1e-12);
    for (name, p) in cases() {
        for model in [Model::AD1, Model::AD2] {
            let scene = oblique(p, model);
            let st = start(&p, 1.0, 1.0);
            let closed = p.critical_velocity();
            for v in [0.9 * closed, closed, 1.5 * closed] {
                let m = escape_margin_slope(&scene, &st, v, &opts).unwrap();
                let g = |x: f64| {
                    escape_margin(&scene, &Start { v_n: x, ..st }, &opts)
                        .unwrap()
                        .energy
                };
                let dv = 1e-4 * v;
                let fd = (g(v + dv) - g(v - dv)) / (2.0 * dv);
                let at = format!("{name} {model} v = {v}: dual {:e} fd {fd:e}", m.d_energy_dv);
                assert!(rel(m.d_energy_dv, fd) <= 1e-9, "{at}");
                assert!(rel(m.d_energy_dv, p.m_eff * v) <= 1e-9, "{at}");
                // The real part is the f64 run's margin (the same steps; only the event times'
                // dual parts cost extra work), and the verdict its sign.
                assert!((m.energy - g(v)).abs() <= 1e-12 * p.w, "{at}");
                let expect = if m.energy > 0.0 {
                    Status::Rebound
                } else {
                    Status::Stuck
                };
                assert_eq!(m.status, expect, "{at}");
            }
        }
    }
}

/// AnD never sticks: one slow impact confirms it, the result is 0.
#[test]
fn a_non_dissipative_model_reports_zero_after_one_impact() {
    let p = reference();
    let c = critical_velocity(
        &oblique(p, Model::AND),
        &start(&p, 1.0, 1.0),
        &dopri(1e-9),
        1e-9,
    )
    .unwrap();
    assert_eq!(c.simulations, 1);
    assert!(c.simulated == 0.0 && c.closed_form == 0.0, "{c:?}");
}
