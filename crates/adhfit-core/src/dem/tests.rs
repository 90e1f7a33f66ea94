//! The fixed-step law against the event-located integrator: a velocity-Verlet loop over
//! [`contact_step`], with the velocities held at the force evaluation at the half step (as
//! LAMMPS's `fix nve/sphere` does), reproduces `simulate` of the same scene. The tolerances
//! follow from the loop's errors at dt = t_c/2000: the sampled maximum overlap is within
//! ½ (F_U/m) (dt/2)² of the true one (4e-7 relative here), the rest of the loop is second
//! order (e_N, v_t, ω within about (dt/t_c)² · 10 = 3e-6), and the cut-off at the range edge is
//! met at a step, not at its instant: the force −(F_L + F_d0)/4 acts for up to one step too
//! long or too short, which moves e_N by up to about 3e-5 near v_cr (where e_N is small and
//! most sensitive to the energy). The slope discontinuities of the AD law (at h = 0 and at
//! the sampled h_U) leave a few 1e-5 on e_N that changes sign with where they fall in a step.

use super::*;
use crate::contact::{Branch, Model, Params};
use crate::impact::{simulate, Geometry, Options, Scene, Start};
use approx::assert_relative_eq;

/// One body of the loop: position, velocity, spin [SI].
#[derive(Clone, Copy)]
struct Body {
    x: Vec3<f64>,
    v: Vec3<f64>,
    w: Vec3<f64>,
    m: f64,
    inertia: f64,
    r: f64,
}

/// What the loop saw.
struct Run {
    h_u: f64,
    f_u: f64,
    contact_steps: usize,
    /// Velocity and spin of body i (and j) when the pair left the range.
    out_i: Body,
    out_j: Body,
    hysteresis: f64,
    friction: f64,
}

fn kick(b: &mut Body, f: &Vec3<f64>, t: &Vec3<f64>, half: f64) {
    for k in 0..3 {
        b.v[k] += half * f[k] / b.m;
        b.w[k] += half * t[k] / b.inertia;
    }
}

/// A velocity-Verlet run of body i against body j (j fixed: a wall, if `wall`) until the
/// pair leaves the range after contact.
fn run(p: &Params<f64>, model: Model, mut i: Body, mut j: Body, wall: bool, dt: f64) -> Run {
    let mut s = ContactState::fresh();
    let (mut f, mut ti, mut tj) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    let mut r = Run {
        h_u: 0.0,
        f_u: 0.0,
        contact_steps: 0,
        out_i: i,
        out_j: j,
        hysteresis: 0.0,
        friction: 0.0,
    };
    for _ in 0..10_000_000 {
        kick(&mut i, &f, &ti, 0.5 * dt);
        let fj = [-f[0], -f[1], -f[2]];
        if !wall {
            kick(&mut j, &fj, &tj, 0.5 * dt);
        }
        for k in 0..3 {
            i.x[k] += dt * i.v[k];
            j.x[k] += dt * j.v[k];
        }
        let (n, h, arm_j) = if wall {
            ([0.0, 0.0, 1.0], i.r - i.x[2], 0.0)
        } else {
            let d = [i.x[0] - j.x[0], i.x[1] - j.x[1], i.x[2] - j.x[2]];
            let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            ([d[0] / len, d[1] / len, d[2] / len], i.r + j.r - len, j.r)
        };
        let vel = contact_point_velocity(&i.v, &j.v, &i.w, &j.w, i.r, arm_j, &n);
        let inp = ContactInput {
            h,
            velocity: vel,
            normal: n,
            dt,
            arm_i: i.r,
            arm_j,
        };
        let o = contact_step(p, model, &s, &inp);
        if let (Branch::Loading, Branch::Unloading { h_u, .. }) = (s.branch, o.state.branch) {
            r.h_u = h_u;
            r.f_u = crate::contact::hertz(p.e_star, p.r_eff, h_u) - p.f_l;
        }
        if o.state.branch.in_contact() {
            r.contact_steps += 1;
        }
        r.hysteresis += o.hysteresis_loss;
        r.friction += o.friction_loss;
        let left = !s.is_fresh() && o.state.is_fresh();
        (f, ti, tj, s) = (o.force, o.torque_i, o.torque_j, o.state);
        kick(&mut i, &f, &ti, 0.5 * dt);
        if !wall {
            let fj = [-f[0], -f[1], -f[2]];
            kick(&mut j, &fj, &tj, 0.5 * dt);
        }
        if left {
            (r.out_i, r.out_j) = (i, j);
            return r;
        }
    }
    panic!("the pair did not separate");
}

/// The reference sphere (docs/model.md §8) at the range edge above a wall, moving at
/// (v_t, −v_n).
fn sphere_on_wall(p: &Params<f64>, v_n: f64, v_t: f64) -> (Body, Body) {
    let i = Body {
        x: [0.0, 0.0, p.lever + p.a_f0 * (1.0 - 1e-12)],
        v: [v_t, 0.0, -v_n],
        w: [0.0; 3],
        m: p.m_eff,
        inertia: p.inertia,
        r: p.lever,
    };
    let wall = Body {
        x: [0.0; 3],
        v: [0.0; 3],
        w: [0.0; 3],
        m: f64::INFINITY,
        inertia: f64::INFINITY,
        r: 0.0,
    };
    (i, wall)
}

#[test]
fn oblique_impact_on_a_wall_reproduces_simulate() {
    for model in Model::PRESETS {
        let scene = Scene::reference_case(model);
        let start = Start::reference_case();
        let (sum, _) = simulate(&scene, &start, &Options::default(), &mut ()).unwrap();
        let p = scene.params;
        let t_c = p.hertz_contact_time(1.0);
        let dt = t_c / 2000.0;
        let (i, wall) = sphere_on_wall(&p, start.v_n, start.v_t);
        let r = run(&p, model, i, wall, true, dt);
        let u = sum.points.U.unwrap();
        assert_relative_eq!(r.h_u, u.h, max_relative = 2e-6, epsilon = 0.0);
        assert_relative_eq!(r.f_u, u.f_n, max_relative = 3e-6, epsilon = 0.0);
        let reb = sum.rebound.unwrap();
        let e_n = r.out_i.v[2] / start.v_n;
        approx::assert_abs_diff_eq!(e_n, reb.e_n, epsilon = 5e-5);
        assert_relative_eq!(r.out_i.v[0], reb.v_t, max_relative = 2e-5, epsilon = 0.0);
        // Spin about y: ω_y (the planar scene's ω).
        assert_relative_eq!(r.out_i.w[1], reb.omega, max_relative = 2e-5, epsilon = 0.0);
        // Contact time: steps in contact against t_A − t_L, to two steps.
        let a = sum.points.A.unwrap();
        let steps = (a.t - sum.points.L.unwrap().t) / dt;
        assert!(
            (r.contact_steps as f64 - steps).abs() <= 2.0,
            "{model}: {r:?}",
            r = r.contact_steps
        );
        // The energies: W per cycle for AD (trapezoidal, second order), 0 for AnD; the
        // friction loss against simulate's friction work.
        let w = if model.dissipative() { p.w } else { 0.0 };
        approx::assert_abs_diff_eq!(r.hysteresis, w, epsilon = 1e-5 * p.w);
        assert_relative_eq!(
            r.friction,
            sum.energy.friction,
            max_relative = 2e-3,
            epsilon = 0.0
        );
    }
}

#[test]
fn head_on_two_spheres_reproduce_simulate_and_the_closed_form() {
    // Two equal reference spheres, head-on: R_eff = R/2, m_eff = m/2 in simulate.
    let base = Params::reference_case();
    let p = Params {
        r_eff: base.lever / 2.0,
        m_eff: base.m_eff / 2.0,
        ..base
    };
    let scene = Scene {
        params: p,
        model: Model::AD1,
        geometry: Geometry::NormalSpheres,
        z0: 2.0 * base.lever,
    };
    let v_cr = p.critical_velocity();
    for factor in [1.05, 1.5, 2.0, 5.0] {
        let v = factor * v_cr;
        let start = Start {
            gap: p.a_f0,
            v_n: v,
            v_t: 0.0,
            omega: 0.0,
        };
        let (sum, _) = simulate(&scene, &start, &Options::default(), &mut ()).unwrap();
        let dt = p.hertz_contact_time(v) / 2000.0;
        let body = |z: f64, vz: f64| Body {
            x: [0.0, 0.0, z],
            v: [0.0, 0.0, vz],
            w: [0.0; 3],
            m: base.m_eff,
            inertia: base.inertia,
            r: base.lever,
        };
        let gap = p.a_f0 * (1.0 - 1e-12);
        let i = body(base.lever + 0.5 * gap, -0.5 * v);
        let j = body(-base.lever - 0.5 * gap, 0.5 * v);
        let r = run(&p, Model::AD1, i, j, false, dt);
        let u = sum.points.U.unwrap();
        assert_relative_eq!(r.h_u, u.h, max_relative = 2e-6, epsilon = 0.0);
        let e_n = (r.out_i.v[2] - r.out_j.v[2]) / v;
        let reb = sum.rebound.unwrap();
        approx::assert_abs_diff_eq!(e_n, reb.e_n, epsilon = 3e-5);
        // eq. 5: e_N = sqrt(1 − v_cr²/v²) for the AD law.
        let closed = (1.0 - 1.0 / (factor * factor)).sqrt();
        approx::assert_abs_diff_eq!(e_n, closed, epsilon = 3e-5);
    }
}

#[test]
fn the_flat_state_round_trips_and_refuses_bad_codes() {
    let s = ContactState {
        branch: Branch::Unloading {
            h_u: 1.3e-9,
            f_d0: 6e-7,
        },
        f_t: [1e-7, -2e-7, 0.0],
    };
    assert_eq!(ContactState::from_flat(&s.to_flat()), Some(s));
    let mut bad = s.to_flat();
    bad[0] = 4.0;
    assert_eq!(ContactState::from_flat(&bad), None);
    bad[0] = 1.5;
    assert_eq!(ContactState::from_flat(&bad), None);
    bad[0] = f64::NAN;
    assert_eq!(ContactState::<f64>::from_flat(&bad), None);
}

#[cfg(feature = "dual")]
#[test]
fn the_step_carries_derivatives() {
    // d F_N / d E* through contact_step equals a central difference.
    use num_dual::Dual64;
    let p = Params::reference_case();
    let s = ContactState {
        branch: Branch::Unloading {
            h_u: 1.3e-9,
            f_d0: 6e-7,
        },
        f_t: [1e-8, 0.0, 0.0],
    };
    let inp = ContactInput {
        h: 1.0e-9,
        velocity: [0.3, 0.0, 0.5],
        normal: [0.0, 0.0, 1.0],
        dt: 1e-11,
        arm_i: p.lever,
        arm_j: 0.0,
    };
    let f = |e: f64| {
        let q = Params { e_star: e, ..p };
        contact_step(&q, Model::AD2, &s, &inp).force
    };
    let pd = p.map(Dual64::from_re);
    let pd = Params {
        e_star: Dual64::new(p.e_star, 1.0),
        ..pd
    };
    let sd = ContactState {
        branch: s.branch.map(Dual64::from_re),
        f_t: s.f_t.map(Dual64::from_re),
    };
    let inpd = ContactInput {
        h: Dual64::from_re(inp.h),
        velocity: inp.velocity.map(Dual64::from_re),
        normal: inp.normal.map(Dual64::from_re),
        dt: Dual64::from_re(inp.dt),
        arm_i: Dual64::from_re(inp.arm_i),
        arm_j: Dual64::from_re(inp.arm_j),
    };
    let o = contact_step(&pd, Model::AD2, &sd, &inpd);
    let d = 1e3;
    for k in [0, 2] {
        let fd = (f(p.e_star + d)[k] - f(p.e_star - d)[k]) / (2.0 * d);
        assert_relative_eq!(o.force[k].eps, fd, max_relative = 1e-6, epsilon = 1e-30);
    }
}
