//! The paper's qualitative sequence (docs/model.md §5, §6 and §8).

use crate::common::*;
use adhfit::contact::Model;

#[test]
fn slip_stick_slip_in_all_three_models() {
    let p = reference();
    for model in Model::PRESETS {
        let s = run(&oblique(p, model), &start(&p, 1.0, 1.0), &dopri(1e-9));
        let seq: Vec<&str> = s.transitions.iter().map(|t| t.to).collect();
        assert_eq!(seq, ["slip", "stick", "slip"], "{model}");
        // The characteristic points come in the paper's order.
        let pt = &s.points;
        let times = [
            pt.L.unwrap().t,
            pt.B.unwrap().t,
            pt.U.unwrap().t,
            pt.F.unwrap().t,
            pt.C.unwrap().t,
            pt.A.unwrap().t,
            pt.D.unwrap().t,
        ];
        assert!(times.windows(2).all(|w| w[0] < w[1]), "{model}: {times:?}");
        // Our F_T resists the forward slip: its peak B is negative (docs/model.md §2 sign note).
        assert!(pt.B.unwrap().f_t < 0.0);
    }
}

#[test]
fn ad_contact_lasts_longer_and_only_ad2_reaches_g() {
    let p = reference();
    let s0 = start(&p, 1.0, 1.0);
    let and = run(&oblique(p, Model::AND), &s0, &dopri(1e-9));
    let ad1 = run(&oblique(p, Model::AD1), &s0, &dopri(1e-9));
    let ad2 = run(&oblique(p, Model::AD2), &s0, &dopri(1e-9));
    let dur = |s: &adhfit::impact::Summary| s.points.A.unwrap().t - s.points.L.unwrap().t;
    assert!(dur(&ad1) > dur(&and));
    assert!(dur(&ad2) > dur(&and));
    assert!(and.points.G.is_none() && ad1.points.G.is_none());
    let g = ad2.points.G.unwrap();
    assert!(g.t > ad2.points.U.unwrap().t && g.t < ad2.points.A.unwrap().t);
    // At G the limit F_H − F_d is zero: check with the laws directly.
    let u = ad2.points.U.unwrap();
    let f_d0 = adhfit::contact::dissipation_amplitude(p.w, p.a_f0, u.h);
    let f_h = adhfit::contact::hertz(p.e_star, p.r_eff, g.h);
    let f_d = adhfit::contact::dissipation_force(f_d0, u.h, g.h);
    approx::assert_relative_eq!(f_h, f_d, max_relative = 1e-7, epsilon = 0.0);
}

#[test]
fn head_on_impact_has_no_tangential_motion() {
    let p = reference();
    for model in Model::PRESETS {
        let s = run(&oblique(p, model), &start(&p, 1.0, 0.0), &dopri(1e-9));
        let seq: Vec<&str> = s.transitions.iter().map(|t| t.to).collect();
        assert_eq!(seq, ["stick"], "{model}");
        let r = s.rebound.unwrap();
        approx::assert_abs_diff_eq!(r.v_t, 0.0);
        approx::assert_abs_diff_eq!(r.omega, 0.0);
        approx::assert_abs_diff_eq!(s.energy.friction, 0.0);
    }
}
