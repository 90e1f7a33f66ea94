//! Contact-point weighting (`--weight-cp DIST_M`, issue 28): nanite 4.2.3's fits of spot3-0192
//! with `weight_cp` (`scripts/nanite_weight_reference.py`), the weighted Jacobian rows against
//! the dual numbers and finite differences, and bad distances.

use serde_json::Value;

use crate::common::{num, shipped};
use crate::objective::{compare, curve, free, scenario};
use crate::tips::spot3;
use adhfit::contact::Model;
use adhfit::fit::{Kind, Objective, Quantity};

const SPOT3: &str = "data/jpk/fmt-jpk-fd_spot3-0192.jpk-force";

/// nanite's weighted fits of the whole approach of spot3-0192 (contact point and baseline
/// free, ν = 0.5; the paraboloid of 10 µm at d = 0.5 and 1 µm, the cone of 30° at 1 µm), as
/// `adhfit fit --weight-cp d`: E within 1e-3 of nanite's (lmfit's finite differences stop at
/// its default tolerances) and within 1e-6 of the minimum of the same weighted sum of squares
/// that scipy finds with the weights written out independently, the contact point within 1 pm
/// of that minimum, and the distance reported. The weights move E by 2–6 % here, so a fit
/// that ignored them fails every comparison.
#[test]
fn weighted_fits_agree_with_nanite() {
    let path = shipped(&format!("{SPOT3}.nanite-weight.json"));
    let reference: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let fits = reference["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 3);
    for r in fits {
        let tip = r["tip"].as_str().unwrap();
        let d = num(&r["weight_cp_m"]);
        let size = match tip {
            "paraboloid" => ["--radius".to_string(), "10e-6".to_string()],
            _ => [
                "--half-angle".to_string(),
                num(&r["fixed"]["alpha"]).to_string(),
            ],
        };
        let d_arg = format!("{d:e}");
        let mut args = vec!["--tip", tip, "--weight-cp", &d_arg];
        args.extend(size.iter().map(String::as_str));
        let (code, v, err) = spot3(&args);
        assert_eq!(code, Some(0), "{tip} {d}: {err}");
        assert_eq!(v["experiments"][0]["points"], r["points"], "{tip} {d}");
        let n = &v["nuisance"][SPOT3];
        assert_eq!(num(&n["weight_cp_m"]), d, "{tip} {d}");
        let e = num(&v["parameters"]["E"]["value"]);
        let nanite = num(&r["youngs_modulus_pa"]);
        assert!(
            (e / nanite - 1.0).abs() < 1e-3,
            "{tip} {d}: E {e} against {nanite}"
        );
        let best = num(&r["minimum_youngs_modulus_pa"]);
        assert!(
            (e / best - 1.0).abs() < 1e-6,
            "{tip} {d}: E {e} against {best}"
        );
        let cp = num(&n["contact_point"]["tip_position_m"]);
        let want = num(&r["minimum_contact_point_m"]);
        assert!(
            (cp - want).abs() < 1e-12,
            "{tip} {d}: cp {cp:e} against {want:e}"
        );
    }
    // Without the weights the paraboloid's E is nanite's unweighted one, 6 % off the weighted.
    let (_, v, _) = spot3(&["--radius", "10e-6"]);
    let e = num(&v["parameters"]["E"]["value"]);
    assert!(
        (e / num(&fits[0]["youngs_modulus_pa"]) - 1.0).abs() > 0.03,
        "E {e}"
    );
    assert!(v["nuisance"][SPOT3].get("weight_cp_m").is_none());
}

/// With contact-point weights the closed-form rows equal the dual-number rows to 1e-10 and
/// central finite differences to 1e-6 (an adhesive curve, a_F0 free, so the contact point
/// c = e + a_F0 moves the weights through both), away from the kinks: the contact point
/// itself, |h − c| = d, and the law's own kinks.
#[test]
fn weighted_rows_equal_the_dual_numbers_and_finite_differences() {
    let sc = scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    let mut e = curve(&p, 1e-6, 0.0, 1);
    let Kind::ForceCurve(t) = &mut e.kind else {
        unreachable!()
    };
    let (lo, hi) = (t.curve.h.iter()).fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    let d = 0.2 * hi;
    t.weight_cp = Some(d);
    let qs = [Quantity::AF0, Quantity::FL, Quantity::KH, Quantity::EStar];
    let obj = Objective::from_scenario(&sc, Model::AD2, free(&qs), vec![e]).unwrap();
    let mut u = adhfit::fit::initial_coordinates(&obj, &Default::default());
    u[0] += 0.05;
    u[3] -= 0.1;
    u[4] += 1e-3;
    let (_, fast) = obj.jacobian_rows(&u).unwrap();
    let (_, dual) = obj.jacobian_dual_rows(&u).unwrap();
    let (fast, dual) = (fast.to_rows(), dual.to_rows());
    let all = vec![true; obj.rows()];
    assert!(compare(&fast, &dual, &all) < 1e-10);
    let c = obj.nuisance_values(0, &u)[0];
    let a_f0 = obj.params(&u).a_f0;
    let near = 1e-3 * (hi - lo);
    let Kind::ForceCurve(t) = &obj.experiments[0].kind else {
        unreachable!()
    };
    let rows: Vec<bool> = (obj.selected(0).iter())
        .map(|&i| {
            let x = t.curve.h[i] - c;
            [x, x + a_f0, x.abs() - d].iter().all(|y| y.abs() > near)
        })
        .collect();
    assert!(rows.iter().filter(|&&r| r).count() > obj.rows() / 2);
    let fd = obj.jacobian_fd(&u, 1e-6).unwrap();
    let w = compare(&dual, &fd, &rows);
    assert!(w < 1e-6, "worst relative difference {w:e}");
    // The weights' own term counts: the rows without it differ.
    let mut plain = obj.clone();
    if let Kind::ForceCurve(t) = &mut plain.experiments[0].kind {
        t.weight_cp = None;
    }
    let (_, unweighted) = plain.jacobian_rows(&u).unwrap();
    assert!(compare(&unweighted.to_rows(), &fd, &rows) > 1e-3);
}

/// A weighting distance that is not a finite length > 0 exits 2 before fitting, naming the
/// flag.
#[test]
fn a_bad_weighting_distance_exits_2_naming_the_flag() {
    for d in ["0", "-1e-7", "inf", "nan"] {
        let (code, v, err) = spot3(&["--radius", "10e-6", "--weight-cp", d]);
        assert_eq!(code, Some(2), "{d}: {err}");
        assert!(v.is_null(), "{d}: partial output");
        assert!(err.contains("--weight-cp"), "{d}: {err}");
    }
}
