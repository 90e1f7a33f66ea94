//! The tangential figures of the reference impact (docs/model.md §8) checked two ways that do not
//! go through the library's laws or integrator: against the paper's printed values, and against
//! a deliberately simple fixed-step integrator written here from the equations
//! (docs/model.md §4–6): semi-implicit Euler with a tiny step, no event location, the normal law of
//! [`super::independent::Law`], the incremental tangential spring k_T = 8 G_eff sqrt(R h)
//! (eq. 13) with a return mapping onto µ |F_eff| (eqs. 16–18).

use super::independent::{Cycle, Law};
use crate::common::{dopri, oblique, reference, run, start};
use adhfit::contact::{Model, Params};
use adhfit::impact::Summary;

/// What the simple integrator reports, the summary's points computed the same way (B = largest
/// |F_T|, F = first zero of F_T after B, C = first stick → slip after F).
#[derive(Debug)]
struct Simple {
    t_b: f64,
    t_f: f64,
    t_c: f64,
    f_t_c: f64,
    t_a: f64,
    delta_a: f64,
    v_n: f64,
    v_t: f64,
    omega: f64,
}

/// Semi-implicit Euler at step `dt` [s] of the reference oblique impact (v_N0 = v_T0 = 1 m/s,
/// ω0 = 0, from h = −a_F0) for `model`.
fn simple(p: &Params<f64>, model: Model, dt: f64) -> Simple {
    use adhfit::contact::NormalModel;
    let ad = model.normal == NormalModel::AD;
    // AD2 limits friction by F_H − F_d (eq. 18), AnD and AD1 by F_H (eqs. 16, 17).
    let minus_dissipation = model == Model::AD2;
    let law = Law::of(p, model.normal);
    let (m, i_m, r) = (p.m_eff, p.inertia, p.lever);
    let (mut h, mut v_n, mut v_x, mut om) = (-p.a_f0, 1.0, 1.0, 0.0);
    let (mut f_t, mut delta, mut slipping, mut touched) = (0.0, 0.0, false, false);
    let mut cycle = Cycle::default();
    let mut t = 0.0;
    let (mut peak, mut t_b) = (0.0f64, 0.0);
    let mut zeros: Vec<f64> = Vec::new();
    let mut slips: Vec<(f64, f64)> = Vec::new();
    let mut end = None;
    loop {
        let f_n = law.force(&mut cycle, h);
        if h > 0.0 {
            touched = true;
            let v_c = v_x - om * r;
            let k_t = 8.0 * p.g_eff * (p.r_eff * h).sqrt();
            let f_eff = if minus_dissipation && ad {
                let h_u = cycle.h_u.unwrap();
                law.hertz_force(h)
                    - if h < h_u {
                        law.dissipation(h_u, h)
                    } else {
                        0.0
                    }
            } else {
                law.hertz_force(h)
            };
            let limit = p.mu * f_eff.max(0.0);
            let trial = f_t - k_t * v_c * dt;
            let now_slipping = trial.abs() > limit;
            let next = trial.clamp(-limit, limit);
            if now_slipping && !slipping {
                slips.push((t, next));
            }
            if next * f_t < 0.0 {
                zeros.push(t);
            }
            slipping = now_slipping;
            f_t = next;
            delta += v_c * dt;
            if f_t.abs() > peak {
                (peak, t_b) = (f_t.abs(), t);
            }
        } else {
            if touched && end.is_none() {
                end = Some((t, delta));
            }
            f_t = 0.0;
        }
        // m ḧ = −F_N (h = R − z), m ẍ = F_T, I ω̇ = −R F_T; velocities first, then h.
        v_n -= f_n / m * dt;
        v_x += f_t / m * dt;
        om -= r * f_t / i_m * dt;
        h += v_n * dt;
        t += dt;
        if touched && h <= -p.a_f0 {
            break;
        }
        assert!(t < 1e-8, "no rebound by 10 ns");
    }
    let t_f = *zeros.iter().find(|&&z| z > t_b).expect("F");
    let (t_c, f_t_c) = *slips.iter().find(|s| s.0 > t_f).expect("C");
    let (t_a, delta_a) = end.expect("contact end");
    Simple {
        t_b,
        t_f,
        t_c,
        f_t_c,
        t_a,
        delta_a,
        v_n: -v_n,
        v_t: v_x,
        omega: om,
    }
}

fn library(model: Model) -> Summary {
    let p = reference();
    run(&oblique(p, model), &start(&p, 1.0, 1.0), &dopri(1e-10))
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// The paper's printed values (docs/model.md §8: its rounding, F_T in our sign): 1 % on times,
/// 3 % on F_T,C, 1.5 % on δ ("about 1 %": AnD's δ_A comes out 1.2 % below the printed 0.269 nm
/// while the library and the simple integrator below agree to 5e-4, so the gap is the paper's).
#[test]
fn tangential_figures_match_the_papers_printed_values() {
    // (model, t_C [ns], F_T,C [µN], contact end [ns], δ at contact end [nm])
    let cases = [
        (Model::AND, 3.58, 0.177, 4.21, 0.269),
        (Model::AD1, 3.59, 0.185, 4.33, 0.205),
        (Model::AD2, 3.51, 0.132, 4.33, 0.159),
    ];
    for (model, t_c, f_c, t_a, d_a) in cases {
        let s = library(model);
        let c = s.points.C.expect("C");
        let a = s.points.A.expect("A");
        eprintln!(
            "{model}: t_C {:.4} ns, F_T,C {:.4} µN, t_A {:.4} ns, δ_A {:.4} nm",
            c.t * 1e9,
            c.f_t * 1e6,
            a.t * 1e9,
            a.delta_t * 1e9
        );
        assert!(rel(c.t * 1e9, t_c) < 0.01, "{model}: t_C {:e}", c.t);
        // The sign: after F the force has reversed, positive in our convention.
        assert!(c.f_t > 0.0, "{model}: F_T,C {:e} must be positive", c.f_t);
        assert!(rel(c.f_t * 1e6, f_c) < 0.03, "{model}: F_T,C {:e}", c.f_t);
        assert!(rel(a.t * 1e9, t_a) < 0.01, "{model}: t_A {:e}", a.t);
        assert!(
            rel(a.delta_t * 1e9, d_a) < 0.015,
            "{model}: δ_A {:e}",
            a.delta_t
        );
    }
    let s = library(Model::AND);
    let (b, f) = (s.points.B.unwrap(), s.points.F.unwrap());
    assert!(rel(b.t * 1e9, 2.22) < 0.01, "t_B {:e}", b.t);
    // At B the force resists the forward slip: negative in our sign (positive in the paper's).
    assert!(b.f_t < 0.0, "F_T,B {:e}", b.f_t);
    assert!(rel(f.t * 1e9, 3.31) < 0.01, "t_F {:e}", f.t);
}

/// The library against the simple integrator. Semi-implicit Euler is first order and its events
/// fall on the grid: at dt = 2e-14 s (about 2·10⁵ steps per contact) times are off by up to dt
/// (5e-6 of t_C) and the states by O(dt/T_contact) ≈ 1e-5 times the problem's constants. The
/// test first checks that on its own terms (halving dt moves every figure by < 2e-4 relative,
/// or 2e-4 of v_N0 R⁻¹ for ω, v_T) and then asks the library to agree within 5e-4.
#[test]
fn tangential_figures_match_a_simple_fixed_step_integrator() {
    let p = reference();
    for model in Model::PRESETS {
        let a = simple(&p, model, 2e-14);
        let b = simple(&p, model, 1e-14);
        let s = library(model);
        let (c, pa, rb) = (s.points.C.unwrap(), s.points.A.unwrap(), s.rebound.unwrap());
        // (name, fine, coarse, library, scale)
        let figures = [
            ("t_B", b.t_b, a.t_b, s.points.B.unwrap().t, b.t_b),
            ("t_F", b.t_f, a.t_f, s.points.F.unwrap().t, b.t_f),
            ("t_C", b.t_c, a.t_c, c.t, b.t_c),
            ("F_T,C", b.f_t_c, a.f_t_c, c.f_t, b.f_t_c),
            ("t_A", b.t_a, a.t_a, pa.t, b.t_a),
            ("δ_A", b.delta_a, a.delta_a, pa.delta_t, b.delta_a),
            ("v_N", b.v_n, a.v_n, rb.v_n, 1.0),
            ("v_T", b.v_t, a.v_t, rb.v_t, 1.0),
            ("ω", b.omega, a.omega, rb.omega, 1.0 / p.lever),
        ];
        for (name, fine, coarse, lib, scale) in figures {
            let own = ((fine - coarse) / scale).abs();
            assert!(own < 2e-4, "{model} {name}: dt and dt/2 differ by {own:e}");
            let d = ((lib - fine) / scale).abs();
            assert!(
                d < 5e-4,
                "{model} {name}: library {lib:e}, simple integrator {fine:e} ({d:e})"
            );
        }
    }
}
