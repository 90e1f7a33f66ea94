//! Issue 28's tip shapes (`--tip`, `[probe] shape`): the closed-form rows of each tip law
//! against the dual numbers and finite differences, the fits of a real curve against nanite
//! 4.2.3 set up alike (`scripts/nanite_tip_reference.py`), the paraboloid's validity as a
//! verdict, and bad tip settings.

use serde_json::Value;

use crate::common::{json_run, num, shipped};
use crate::objective::{curve, free, scenario};
use adhfit::contact::{Model, Tip};
use adhfit::fit::{Kind, Objective, Quantity};

const SPOT3: &str = "data/jpk/fmt-jpk-fd_spot3-0192.jpk-force";

/// `adhfit fit SPOT3 --poisson 0.5 --free E --json` with `extra`: (exit code, JSON report
/// or `Null`, stderr).
pub(crate) fn spot3(extra: &[&str]) -> (Option<i32>, Value, String) {
    let args = ["fit", SPOT3, "--poisson", "0.5", "--free", "E", "--json"];
    json_run(args.iter().chain(extra))
}

const TIPS: [Tip; 5] = [
    Tip::Sphere { radius_m: 0.3e-6 },
    Tip::Cone {
        half_angle_deg: 17.5,
    },
    Tip::Pyramid3 {
        face_angle_deg: 20.0,
    },
    Tip::Pyramid4 {
        face_angle_deg: 35.0,
    },
    Tip::Cylinder { radius_m: 0.2e-6 },
];

/// Each tip law's closed-form Jacobian rows (the fit's) equal the dual-number rows (the
/// reference path) to 1e-10 of each column's largest entry, and central finite differences to
/// 1e-6 away from the kink at zero indentation.
#[test]
fn each_tip_laws_rows_equal_the_dual_numbers_and_finite_differences() {
    let sc = scenario();
    let p = sc.scene(Model::AND).unwrap().params;
    for tip in TIPS {
        let mut e = curve(&p, 1e-6, 0.0, 3);
        let Kind::ForceCurve(t) = &mut e.kind else {
            unreachable!()
        };
        t.tip = Some(tip);
        let obj =
            Objective::from_scenario(&sc, Model::AND, free(&[Quantity::EStar]), vec![e]).unwrap();
        let mut u = adhfit::fit::initial_coordinates(&obj, &Default::default());
        u[0] += 0.05;
        u[1] -= 0.013;
        let (_, fast) = obj.jacobian_rows(&u).unwrap();
        let (_, dual) = obj.jacobian_dual_rows(&u).unwrap();
        let fd = obj.jacobian_fd(&u, 1e-6).unwrap();
        let Kind::ForceCurve(t) = &obj.experiments[0].kind else {
            unreachable!()
        };
        let c = obj.nuisance_values(0, &u)[0];
        let idx = obj.selected(0);
        let (lo, hi) =
            (t.curve.h.iter()).fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        // Central differences of step 1e-6 lose their order within this of the kink at 0.
        let near = 1e-3 * (hi - lo);
        let scales: Vec<f64> = (0..obj.cols())
            .map(|j| {
                (0..obj.rows())
                    .map(|i| dual.row(i)[j].abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        for (i, fd_row) in fd.iter().enumerate() {
            let x = t.curve.h[idx[i]] - c;
            for (j, &scale) in scales.iter().enumerate() {
                let (a, b) = (fast.row(i)[j], dual.row(i)[j]);
                assert!(
                    (a - b).abs() <= 1e-10 * scale,
                    "{}: row {i} col {j}: closed form {a:e}, dual {b:e}",
                    tip.name()
                );
                if x.abs() > near {
                    assert!(
                        (b - fd_row[j]).abs() <= 1e-6 * scale,
                        "{}: row {i} col {j}: dual {b:e}, differences {:e}",
                        tip.name(),
                        fd_row[j]
                    );
                }
            }
        }
    }
}

/// Each tip fits the whole approach of spot3-0192 (contact point and baseline free, ν = 0.5)
/// at the minimum of the same sum of squares that nanite 4.2.3's fit aims at, computed by
/// scipy with each law written out independently (`scripts/nanite_tip_reference.py`): E to
/// 1e-6 and the contact point to 1 pm (the fits stop at machine-precision tolerances on both
/// sides; lmfit's default stop leaves nanite's own E within 1e-3 of the minimum, which is
/// checked too). The exact sphere is compared with nanite's series (`sneddon_spher_approx`),
/// whose truncation, of order (δ/R)⁵, is below 1e-8 at δ/R ≈ 0.05. The four-sided pyramid,
/// which nanite lacks, has the scipy minimum alone.
#[test]
fn each_tip_fits_a_real_curve_at_nanites_minimum() {
    let path = shipped(&format!("{SPOT3}.nanite-tips.json"));
    let reference: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let fits = reference["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 5);
    for r in fits {
        let tip = r["tip"].as_str().unwrap();
        let size = match tip {
            "paraboloid" | "sphere" => vec!["--radius".to_string(), "10e-6".to_string()],
            _ => vec![
                "--half-angle".to_string(),
                num(&r["fixed"]["alpha"]).to_string(),
            ],
        };
        let mut args = vec!["--tip", tip];
        args.extend(size.iter().map(String::as_str));
        let (code, v, err) = spot3(&args);
        assert_eq!(code, Some(0), "{tip}: {err}");
        assert_eq!(v["status"], "good", "{tip}: {}", v["reasons"]);
        assert_eq!(v["experiments"][0]["points"], r["points"], "{tip}");
        let e = num(&v["parameters"]["E"]["value"]);
        let best = num(&r["minimum_youngs_modulus_pa"]);
        assert!((e / best - 1.0).abs() < 1e-6, "{tip}: E {e} against {best}");
        let cp = num(&v["nuisance"][SPOT3]["contact_point"]["tip_position_m"]);
        let want = num(&r["minimum_contact_point_m"]);
        assert!(
            (cp - want).abs() < 1e-12,
            "{tip}: cp {cp:e} against {want:e}"
        );
        if let Some(nanite) = r["youngs_modulus_pa"].as_f64() {
            assert!(
                (nanite / best - 1.0).abs() < 1e-3,
                "{tip}: nanite {nanite} against {best}"
            );
        }
    }
}

/// nanite's test case of a paraboloid of R = 40 nm on spot3-0192 (JPK DP's E = 233.1 kPa):
/// the indentation goes past R, so the fit is `poor` (exit 3) with the paraboloid's validity
/// as the reason, not refused as a unit error; the exact sphere of the same radius holds at
/// that depth and fits `good`.
#[test]
fn a_paraboloid_indenting_past_its_radius_is_poor_and_the_sphere_good() {
    let (code, v, err) = spot3(&["--radius", "40e-9"]);
    assert_eq!(code, Some(3), "{err}");
    assert_eq!(v["status"], "poor");
    let deepest = num(&v["nuisance"][SPOT3]["max_indentation_m"]);
    assert!(deepest > 40e-9, "{deepest:e}");
    let want = format!(
        "indentation {:.0} nm exceeds R = 40 nm: outside the paraboloid's validity",
        deepest * 1e9
    );
    let reasons = v["reasons"].to_string();
    assert!(
        reasons.contains("deep_indentation")
            && reasons.contains(&want)
            && reasons.contains("use the Sneddon sphere (--tip sphere)"),
        "{reasons}"
    );
    // JPK DP's value for this set-up (a cropped range, baseline fixed) is 233.1 kPa; the
    // whole approach with the baseline free lands within 1 %.
    let e = num(&v["parameters"]["E"]["value"]);
    assert!((e / 233.1e3 - 1.0).abs() < 1e-2, "E {e}");
    let (code, v, err) = spot3(&["--tip", "sphere", "--radius", "40e-9"]);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(v["status"], "good", "{}", v["reasons"]);
}

/// Bad tip settings exit 2 before fitting, naming the flag.
#[test]
fn bad_tip_settings_exit_2_naming_the_flag() {
    for (args, flag, says) in [
        (
            vec!["--tip", "wedge", "--radius", "1e-6"],
            "--tip",
            "unknown tip shape",
        ),
        (vec!["--tip", "cone"], "--half-angle", "missing"),
        (
            vec!["--tip", "cone", "--half-angle", "30", "--radius", "1e-6"],
            "--radius",
            "no radius",
        ),
        (
            vec!["--tip", "pyramid4", "--half-angle", "95"],
            "--half-angle",
            "between 0 and 90",
        ),
        (
            vec!["--tip", "sphere", "--radius", "1e-6", "--half-angle", "20"],
            "--half-angle",
            "no angle",
        ),
        (
            vec!["--tip", "cone", "--half-angle", "30", "--model", "dmt"],
            "--tip",
            "--model hertz",
        ),
    ] {
        let (code, v, err) = spot3(&args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(v.is_null(), "{args:?}: partial output");
        assert!(err.contains(flag) && err.contains(says), "{args:?}: {err}");
    }
}

/// A probe file's `shape` and `half_angle_deg` are the flags.
#[test]
fn a_probe_files_shape_is_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let probe = dir.path().join("cone.toml");
    std::fs::write(
        &probe,
        "[probe]\nshape = \"cone\"\nhalf_angle_deg = 30.0\n[sample]\npoisson_ratio = 0.5\n",
    )
    .unwrap();
    let (code, file, err) = spot3(&["--probe", probe.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    let (code, flag, err) = spot3(&["--tip", "cone", "--half-angle", "30"]);
    assert_eq!(code, Some(0), "{err}");
    let e = |v: &Value| num(&v["parameters"]["E"]["value"]);
    assert_eq!(e(&file), e(&flag));
    std::fs::write(&probe, "[probe]\nshape = \"cone\"\nhalf_angle_deg = 0.0\n").unwrap();
    let (code, _, err) = spot3(&["--probe", probe.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("cone.toml") && err.contains("probe.half_angle_deg"),
        "{err}"
    );
}

/// nanite's own test cases on spot3-0192 (tests/test_model_hertz_cone.py and its siblings:
/// the approach cropped to its last 3 (n − idp) points, the baseline held at 0 after
/// `correct_force_offset`, no weights; `scripts/nanite_tip_reference.py` repeats them and
/// stores the cropped range of tip positions, nanite's E and contact point) fitted as
/// `--range LO:HI --baseline fixed`: the same points (but one), and E within 1e-3 of nanite's for the
/// cone, the three-sided pyramid and the paraboloid (the fixed offsets differ by the two
/// contact-point estimates that end the baseline region, and lmfit stops at its default
/// tolerances). nanite's `sneddon_spher_approx` there is its series at δ/R ≈ 3, outside the
/// series' range, not the exact sphere: the exact sphere's E differs from it by 0.5 %, the
/// series' truncation (checked to lie between 1e-3 and 2e-2 rather than hidden).
#[test]
fn nanites_own_test_cases_agree_with_a_fixed_baseline_and_a_range() {
    let path = shipped(&format!("{SPOT3}.nanite-tips.json"));
    let reference: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let cases = reference["nanite_tests"].as_array().unwrap();
    assert_eq!(cases.len(), 4);
    for r in cases {
        let (lo, hi) = (num(&r["range_m"][0]), num(&r["range_m"][1]));
        let fixed = &r["fixed"];
        let (tip, size) = match r["model"].as_str().unwrap() {
            "model_conical_indenter" => ("cone", ["--half-angle", "30"]),
            "model_hertz_three_sided_pyramid" => ("pyramid3", ["--half-angle", "20"]),
            "model_hertz_paraboloidal" => ("paraboloid", ["--radius", "40e-9"]),
            _ => ("sphere", ["--radius", "40e-9"]),
        };
        assert!(fixed.get("alpha").is_some() || fixed.get("R").is_some());
        let range = format!("{lo:e}:{hi:e}");
        let mut args = vec!["--tip", tip, "--range", &range, "--baseline", "fixed"];
        args.extend(size);
        let (code, v, err) = spot3(&args);
        assert!(matches!(code, Some(0 | 3)), "{tip}: {err}");
        // nanite crops by index, --range by tip position: one approach point before the crop,
        // whose tip position the noise puts inside the cropped range, is fitted too.
        let points = v["experiments"][0]["points"].as_u64().unwrap();
        let want = r["points"].as_u64().unwrap();
        assert!(
            points.abs_diff(want) <= 1,
            "{tip}: {points} points against {want}"
        );
        let n = &v["nuisance"][SPOT3];
        assert_eq!(n["baseline"], "fixed", "{tip}");
        assert!(n["std_errors"].get("force_offset").is_none(), "{tip}");
        let e = num(&v["parameters"]["E"]["value"]);
        let nanite = num(&r["youngs_modulus_pa"]);
        if tip == "sphere" {
            let d = (e / nanite - 1.0).abs();
            assert!(d > 1e-3 && d < 2e-2, "{tip}: E {e} against {nanite}");
        } else {
            assert!(
                (e / nanite - 1.0).abs() < 1e-3,
                "{tip}: E {e} against {nanite}"
            );
        }
    }
}
