//! `--model jkr` (issue 28): a force curve made from JKR's parametric closed form (δ(a), F(a)
//! of Johnson, Kendall & Roberts 1971, evaluated at chosen contact radii, so no root of the
//! law under test makes the data) fits back E and w_adh within their standard errors; the
//! fitted w_adh gives the curve's pull-off as −(3/2)π w R; `auto` adds the JKR candidate on it
//! and chooses it; the refusals name what to change.

use std::f64::consts::PI;
use std::fmt::Write;

use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

use crate::common::{json_run, num};

/// The probe and sample: a colloidal probe R = 5 µm on a soft gel, E = 15 kPa (ν = 0.5, a
/// rigid probe: E* = 20 kPa), work of adhesion 1 mJ/m². μ_T ≈ 460 with z₀ = 0.5 nm: JKR.
const R: f64 = 5e-6;
const E: f64 = 15e3;
const E_STAR: f64 = E / 0.75;
const W: f64 = 1e-3;
/// Contact point [m, data coordinates], force offset [N] and noise σ [N].
const CONTACT: f64 = 300e-9;
const OFFSET: f64 = 1e-9;
const SIGMA: f64 = 0.2e-9;

/// JKR's indentation and force at contact radius `a` [m].
fn delta_of(a: f64) -> f64 {
    a * a / R - (2.0 * PI * W * a / E_STAR).sqrt()
}
fn force_of(a: f64) -> f64 {
    4.0 * E_STAR * a.powi(3) / (3.0 * R) - (8.0 * PI * W * E_STAR * a.powi(3)).sqrt()
}

/// `n` values from `from` to `to`, uniform in the square (so roughly uniform in δ ≈ a²/R).
fn radii(from: f64, to: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = i as f64 / (n - 1) as f64;
            (from * from + (to * to - from * from) * t).sqrt()
        })
        .collect()
}

/// The curve as CSV (h_nm, force_nN, segment): the approach out of contact from −400 nm,
/// then in contact from zero indentation (a₀³ = 2π w R²/E*) to about 0.94 µm; the retract back
/// along the stable branch to its least indentation (a*³ = π w R²/(8E*)), then out of contact.
fn jkr_csv() -> String {
    let a0 = (2.0 * PI * W * R * R / E_STAR).cbrt();
    let a_star = (PI * W * R * R / (8.0 * E_STAR)).cbrt();
    // δ(3.1 µm) ≈ 0.94 µm.
    let a_max = 3.1e-6;
    let d_star = delta_of(a_star);
    let mut points: Vec<(f64, f64, &str)> = Vec::new();
    for i in 0..300 {
        points.push((-400e-9 + 400e-9 * i as f64 / 300.0, 0.0, "approach"));
    }
    for a in radii(a0, a_max, 500) {
        points.push((delta_of(a), force_of(a), "approach"));
    }
    for a in radii(a_max, a_star * (1.0 + 1e-9), 500) {
        points.push((delta_of(a), force_of(a), "retract"));
    }
    for i in 1..=300 {
        let d = d_star - (400e-9 + d_star) * i as f64 / 300.0;
        points.push((d, 0.0, "retract"));
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(28);
    let noise = Normal::new(0.0, SIGMA).unwrap();
    let mut s = String::from("h_nm,force_nN,segment\n");
    for (d, f, seg) in points {
        let force = f + OFFSET + noise.sample(&mut rng);
        writeln!(s, "{:e},{:e},{seg}", (d + CONTACT) * 1e9, force * 1e9).unwrap();
    }
    s
}

/// The curve written into a temporary folder.
fn jkr_file() -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("jkr.csv");
    std::fs::write(&path, jkr_csv()).unwrap();
    let p = path.to_string_lossy().into_owned();
    (dir, p)
}

/// The probe flags of the curve.
const PROBE: [&str; 4] = ["--radius", "5e-6", "--poisson", "0.5"];

#[test]
fn jkr_fits_back_the_modulus_and_the_work_of_adhesion() {
    let (_dir, file) = jkr_file();
    let mut args = vec![
        "fit", &file, "--model", "jkr", "--free", "E,w_adh", "--json",
    ];
    args.extend(PROBE);
    let (code, v, err) = json_run(&args);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(v["model"], "jkr");
    assert_eq!(v["status"], "good", "{}", v["reasons"]);
    // Within three standard errors of the values the curve was made with.
    for (name, truth) in [("E", E), ("w_adh", W)] {
        let p = &v["parameters"][name];
        let (value, se) = (num(&p["value"]), num(&p["std_error"]));
        assert!(
            (value - truth).abs() < 3.0 * se,
            "{name} {value} ± {se}: {truth}"
        );
        assert!(se < 0.01 * truth, "{name} ± {se}");
    }
    assert_eq!(v["parameters"]["w_adh"]["unit"], "J/m^2");
    // The contact point comes back to within its error as well (tip position = −h).
    let n = &v["nuisance"][&file];
    let (c, se) = (
        num(&n["contact_offset"]),
        num(&n["std_errors"]["contact_offset"]),
    );
    assert!((c - CONTACT).abs() < 3.0 * se, "{c:e} ± {se:e}");
}

#[test]
fn the_fitted_work_of_adhesion_gives_the_pull_off_of_the_curve() {
    let (_dir, file) = jkr_file();
    let mut args = vec![
        "fit",
        &file,
        "--model",
        "jkr",
        "--free",
        "E_star,w_adh",
        "--json",
    ];
    args.extend(PROBE);
    let (code, v, err) = json_run(&args);
    assert_eq!(code, Some(0), "{err}");
    let w = num(&v["parameters"]["w_adh"]["value"]);
    let e_star = num(&v["parameters"]["E_star"]["value"]);
    assert!((e_star / E_STAR - 1.0).abs() < 0.01, "{e_star}");
    // JKR's largest adhesive force under displacement control: (3/2)π w R. The curve's
    // deepest retract point below its baseline (the data, not the model) is that force plus
    // the noise at the points near it (a few σ deeper at most).
    let pull_off = num(&v["nuisance"][&file]["pull_off_n"]);
    let jkr = 1.5 * PI * w * R;
    assert!(
        pull_off > jkr - SIGMA && pull_off < jkr + 5.0 * SIGMA,
        "pull-off {pull_off:e} N against (3/2) pi w R = {jkr:e} N"
    );
}

#[test]
fn auto_adds_jkr_outside_the_dmt_regime_and_chooses_it_on_a_jkr_curve() {
    // The shipped JKR curve of the same gel (data/soft: scripts/jkr_curve.py, by bisection
    // on δ(a) at uniform tip positions).
    let file = "data/soft/jkr_gel.csv";
    let mut args = vec!["fit", file, "--free", "E,a_F0,F_L", "--json"];
    args.extend(PROBE);
    let (code, v, err) = json_run(&args);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(v["model"], "jkr", "{}", v["model_selection"]);
    let cands = v["model_selection"]["candidates"].as_array().unwrap();
    let names: Vec<&str> = cands.iter().map(|c| c["model"].as_str().unwrap()).collect();
    assert_eq!(names, ["hertz", "dmt", "ad", "jkr"]);
    let jkr = &cands[3];
    assert_eq!(jkr["free"], serde_json::json!(["E", "w_adh"]));
    assert_eq!(jkr["chosen"], true);
    assert_eq!(num(&jkr["delta_bic"]), 0.0);
    // Every other candidate is far worse: the DMT-type attraction outside a Hertz contact
    // cannot carry adhesion inside it.
    for c in &cands[..3] {
        assert!(num(&c["delta_bic"]) > 1e4, "{c}");
    }
}

#[test]
fn jkr_refuses_what_it_lacks_and_names_what_to_change() {
    let (_dir, file) = jkr_file();
    let run = |extra: &[&str]| {
        let mut args = vec!["fit", file.as_str()];
        args.extend(PROBE);
        args.extend(extra);
        json_run(&args)
    };
    let (code, _, err) = run(&["--model", "jkr", "--free", "E"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("free w_adh"), "{err}");
    let (code, _, err) = run(&["--model", "jkr", "--free", "E,w_adh,F_L"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("jkr") && err.contains("F_L"), "{err}");
    let (code, _, err) = run(&["--model", "dmt", "--free", "E,w_adh"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("--model jkr"), "{err}");
    let (code, _, err) = json_run([
        "fit",
        &file,
        "--poisson",
        "0.5",
        "--model",
        "jkr",
        "--free",
        "E,w_adh",
        "--tip",
        "cone",
        "--half-angle",
        "20",
    ]);
    assert_eq!(code, Some(2));
    assert!(err.contains("paraboloid"), "{err}");
    // With w_adh free and no model, the model is JKR.
    let (code, v, err) = run(&["--free", "E,w_adh", "--json"]);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(v["model"], "jkr");
}

/// The JKR objective of the curve (in SI) under the silica scenario's setup with R, E* and
/// w_adh of the curve's gel: the objective's E_star and w_adh free.
fn jkr_objective() -> adhfit::fit::Objective {
    use adhfit::afm::ForceCurve;
    use adhfit::fit::{CurveTarget, Experiment, FitModel, Kind, Quantity, Setup};
    let setup = Setup::Scenario {
        path: "data/scenarios/paper_silica.toml".into(),
        scenario: Box::new(crate::objective::scenario()),
    };
    let free = crate::objective::free(&[Quantity::EStar, Quantity::WAdh]);
    let mut parts = setup.parts(FitModel::Jkr, &free).unwrap();
    parts.set.base.r_eff = R;
    parts.scene.params.r_eff = R;
    let (mut h, mut f, mut retract_start) = (Vec::new(), Vec::new(), 0);
    for line in jkr_csv().lines().skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        h.push(cells[0].parse::<f64>().unwrap() * 1e-9);
        f.push(cells[1].parse::<f64>().unwrap() * 1e-9);
        if cells[2] == "approach" {
            retract_start += 1;
        }
    }
    let curve = ForceCurve::new("jkr", h, f, retract_start).unwrap();
    let e = Experiment {
        name: "jkr".into(),
        weight: 1.0,
        kind: Kind::ForceCurve(CurveTarget {
            curve,
            sigma: Some(SIGMA),
            baseline_slope: true,
            retract_offset: true,
            range: Default::default(),
            contact: Default::default(),
            tip: None,
            jkr: true,
            weight_cp: None,
            smoothing: None,
            baseline: Default::default(),
        }),
    };
    adhfit::fit::Objective::new(parts.set, parts.scene, parts.options, vec![e])
        .unwrap()
        .with_model(FitModel::Jkr)
}

proptest::proptest! {
    #![proptest_config(crate::common::proptest_config(12))]
    /// The dual-number Jacobian of the JKR curve (E*, w_adh, contact offset, baseline, slope,
    /// retract offset) equals central differences over random parameters, on the rows away
    /// from the jumps (zero indentation on the approach, the jump-off δ* on the retract).
    #[test]
    fn the_jkr_jacobian_matches_central_differences(
        le in -0.5f64..0.5, lw in -0.5f64..0.5, dc in -0.3f64..0.3,
    ) {
        use adhfit::fit::{initial_coordinates, Kind};
        let obj = jkr_objective();
        let mut u = initial_coordinates(&obj, &Default::default());
        u[0] = (E_STAR).ln() + le;
        u[1] = W.ln() + lw;
        u[2] += dc * 1e-2;
        let (_, jd) = obj.jacobian(&u).unwrap();
        let jf = obj.jacobian_fd(&u, 1e-6).unwrap();
        let p = obj.params(&u);
        let Kind::ForceCurve(t) = &obj.experiments[0].kind else { unreachable!() };
        let c = obj.nuisance_values(0, &u)[0];
        // δ* = −(3/4)(π² w² R/E*²)^{1/3}: rows within 0.1 nm of a jump are left out.
        let d_star = -0.75 * (PI * PI * p.w_adh * p.w_adh * R / (p.e_star * p.e_star)).cbrt();
        let rows: Vec<bool> = obj.selected(0).iter().map(|&i| {
            let x = t.curve.h[i] - c;
            x.abs() > 1e-10 && (x - d_star).abs() > 1e-10
        }).collect();
        let w = crate::objective::compare(&jd, &jf, &rows);
        proptest::prop_assert!(w < 1e-5, "worst relative difference {:e}", w);
        // Both moduli and w_adh have columns (neither dropped).
        for j in 0..2 {
            proptest::prop_assert!(jd.iter().any(|r| r[j] != 0.0), "column {}", j);
        }
    }
}

#[test]
fn the_depth_profile_of_a_jkr_fit_is_flat() {
    // The gel is homogeneous: E in every window of indentation is 15 kPa within 3 of its
    // standard errors (the modulus refitted with w_adh, contact point and baseline held: JKR's
    // force is not affine in E*, so the refit iterates).
    let (code, v, err) = json_run([
        "fit",
        "data/soft/jkr_gel.csv",
        "--model",
        "jkr",
        "--free",
        "E,w_adh",
        "--radius",
        "5e-6",
        "--poisson",
        "0.5",
        "--depth-profile",
        "4",
        "--json",
    ]);
    assert_eq!(code, Some(0), "{err}");
    let windows = v["experiments"][0]["depth_profile"].as_array().unwrap();
    assert_eq!(windows.len(), 4);
    for w in windows {
        let (e, se) = (num(&w["E"]), num(&w["E_std_error"]));
        assert!((e - E).abs() < 3.0 * se, "{w}");
    }
    let warnings = v["warnings"].to_string();
    assert!(!warnings.contains("depth_dependent"), "{warnings}");
}
