//! Dual numbers through the same laws and integrator give the derivatives of the true
//! piecewise-smooth solution: they equal central finite differences.

use crate::common::*;
use adhfit::contact::{Model, Params};
use adhfit::impact::{integrate, lift_start, Method, Options, Scene, OM, VN, VX};
use approx::assert_relative_eq;
use num_dual::{Dual64, DualStruct};

/// Rebound (v_n, v_t, ω, t_end) as functions of parameter `k` (0 = W, 1 = F_L, 2 = E*, 3 = G_eff,
/// 4 = µ, 5 = a_F0) seeded with derivative 1.
fn observables<T: adhfit::Real>(p: &Params<f64>, k: usize, x: T, opts: &Options) -> [T; 4] {
    let mut q: Params<T> = p.map(T::from);
    match k {
        0 => q.w = x,
        1 => q.f_l = x,
        2 => q.e_star = x,
        3 => q.g_eff = x,
        4 => q.mu = x,
        _ => q.a_f0 = x,
    }
    let scene = Scene {
        params: q,
        model: Model::AD2,
        geometry: adhfit::impact::Geometry::ObliquePlane,
        z0: p.lever,
    };
    let mut st = lift_start::<T>(&start(p, 1.0, 1.0));
    st.gap = q.a_f0;
    let out = integrate(&scene, &st, opts, &mut ()).unwrap();
    [-out.y[VN], out.y[VX], out.y[OM], out.t]
}

#[test]
fn dual_derivatives_equal_finite_differences() {
    let p = reference();
    let values = [p.w, p.f_l, p.e_star, p.g_eff, p.mu, p.a_f0];
    for opts in [
        Options::new(Method::Dopri5 { tol: 1e-12 }),
        Options::new(Method::Verlet { dt: 2e-13 }),
    ] {
        for (k, &x0) in values.iter().enumerate() {
            let d = observables(&p, k, Dual64::new(x0, 1.0), &opts);
            let hstep = 1e-4 * x0;
            let plus = observables(&p, k, x0 + hstep, &opts);
            let minus = observables(&p, k, x0 - hstep, &opts);
            for i in 0..4 {
                // Compare elasticities (x/f) df/dx: relative 1e-5, absolute 1e-6 (the
                // finite difference's own noise from the integration error).
                let to_el = x0 / d[i].re();
                let fd = (plus[i] - minus[i]) / (2.0 * hstep) * to_el;
                let dual = d[i].eps * to_el;
                assert!(
                    (dual - fd).abs() <= 1e-5 * fd.abs() + 1e-6,
                    "param {k}, observable {i}: dual {dual:e} fd {fd:e} ({:?})",
                    opts.method
                );
            }
        }
    }
    // e_N depends on W and m only (docs/model.md §8): its derivative w.r.t. F_L is zero.
    let d = observables(&p, 1, Dual64::new(p.f_l, 1.0), &Options::default());
    assert_relative_eq!(d[0].eps * p.f_l / d[0].re(), 0.0, epsilon = 1e-8);
}
