//! Property tests: dual-number derivatives of each contact law equal central finite
//! differences over random valid parameters and states.

use adhfit::contact::Params;
use adhfit::contact::{
    approach_potential, attraction, dissipation_amplitude, dissipation_force, hertz, normal_force,
    outgoing_potential, tangential_stiffness, Branch,
};
use num_dual::{Dual64, DualStruct};
use proptest::prelude::*;

/// Checks d f/dx by dual numbers against a central difference: relative 1e-6 plus the
/// difference's own round-off bound, 10 ε |f| / h.
fn check(f: impl Fn(Dual64) -> Dual64, x: f64) -> Result<(), TestCaseError> {
    let d = f(Dual64::new(x, 1.0));
    let h = 1e-5 * x.abs().max(1e-300);
    let fd = (f(Dual64::from(x + h)).re() - f(Dual64::from(x - h)).re()) / (2.0 * h);
    let tol = 1e-6 * fd.abs().max(d.eps.abs()) + 10.0 * f64::EPSILON * d.re().abs() / h;
    prop_assert!(
        (d.eps - fd).abs() <= tol,
        "dual {:e} vs fd {fd:e} at x = {x:e}",
        d.eps
    );
    Ok(())
}

fn params() -> impl Strategy<Value = Params<f64>> {
    (
        0.01e-6..50e-6f64,
        1e8..1e12f64,
        0.1e-9..1e-9f64,
        0.1e-9..50e-9f64,
        0.0..500.0f64,
    )
        .prop_map(|(r, e, a, f_l, k_h)| Params {
            r_eff: r,
            lever: r,
            e_star: e,
            g_eff: 0.15 * e,
            a_f0: a,
            f_l,
            w: k_h * a * f_l,
            ..Params::reference_case()
        })
}

proptest! {
    #![proptest_config(crate::common::proptest_config(200))]

    #[test]
    fn hertz_and_stiffness_gradients(p in params(), hf in 0.05..5.0f64) {
        let h = hf * 1e-9;
        check(|x| hertz(x, Dual64::from(p.r_eff), Dual64::from(h)), p.e_star)?;
        check(|x| hertz(Dual64::from(p.e_star), x, Dual64::from(h)), p.r_eff)?;
        check(|x| hertz(Dual64::from(p.e_star), Dual64::from(p.r_eff), x), h)?;
        check(|x| tangential_stiffness(x, Dual64::from(p.r_eff), Dual64::from(h)), p.g_eff)?;
        check(|x| tangential_stiffness(Dual64::from(p.g_eff), Dual64::from(p.r_eff), x), h)?;
    }

    #[test]
    fn attraction_gradients(p in params(), s in 0.01..0.99f64) {
        let h = -s * p.a_f0;
        check(|x| attraction(x, Dual64::from(p.a_f0), Dual64::from(h)), p.f_l)?;
        check(|x| attraction(Dual64::from(p.f_l), x, Dual64::from(h)), p.a_f0)?;
        check(|x| attraction(Dual64::from(p.f_l), Dual64::from(p.a_f0), x), h)?;
        check(|x| approach_potential(Dual64::from(p.f_l), x, Dual64::from(h)), p.a_f0)?;
    }

    #[test]
    fn branch_force_gradients(p in params(), hu in 0.1..5.0f64, s in 0.01..0.99f64) {
        let h_u = hu * 1e-9;
        let h = s * h_u;
        // Derivatives w.r.t. each of W, F_L, a_F0, E* of the unloading force, the detachment
        // force and the outgoing potential, with F_d0 recomputed from W (eq. 7) inside.
        for k in 0..4 {
            let x0 = [p.w, p.f_l, p.a_f0, p.e_star][k];
            if x0 <= 0.0 {
                continue;
            }
            for law in 0..3 {
                let f = |x: Dual64| {
                    let mut q = p.map(Dual64::from);
                    match k {
                        0 => q.w = x,
                        1 => q.f_l = x,
                        2 => q.a_f0 = x,
                        _ => q.e_star = x,
                    }
                    let hu = Dual64::from(h_u);
                    let f_d0 = dissipation_amplitude(q.w, q.a_f0, hu);
                    match law {
                        0 => normal_force(&q, &Branch::Unloading { h_u: hu, f_d0 }, Dual64::from(h)),
                        1 => normal_force(&q, &Branch::Detachment { f_d0 }, Dual64::from(-s * p.a_f0)),
                        _ => outgoing_potential(&q, hu, f_d0, Dual64::from(h)),
                    }
                };
                check(f, x0)?;
            }
        }
        check(|x| dissipation_force(Dual64::from(1e-7), x, Dual64::from(h)), h_u)?;
    }
}
