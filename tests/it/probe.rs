//! AFM fits from a probe–sample description (issue 13): `--radius`/`--probe`, `--model
//! hertz|dmt|ad`, ν = 0.5, a free sample modulus E, and a Hertz fit of the shipped real curve
//! checked against an independent implementation written here.

use std::path::Path;

use assert_cmd::Command;
use serde_json::Value;

const TAB: &str = "data/afm/force-save-example.tab";
const JPK: &str = "data/jpk/force-save-example.jpk-force";
const SOFT: &str = "data/scenarios/afm_soft_sample.toml";

/// The binary, run from the repository root (it only reads there; outputs go to temp dirs).
fn adhfit() -> Command {
    let mut c = Command::cargo_bin("adhfit").unwrap();
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

/// The fit's JSON on stdout (`--json`), asserting exit 0.
fn fit_json(args: &[&str]) -> Value {
    let out = adhfit()
        .arg("fit")
        .args(args)
        .args(["--json", "--accept-poor"])
        .assert()
        .success();
    serde_json::from_slice(&out.get_output().stdout).unwrap()
}

/// stderr of a fit that must exit 2.
fn refused(args: &[&str]) -> String {
    let out = adhfit().arg("fit").args(args).assert().code(2);
    String::from_utf8_lossy(&out.get_output().stderr).to_string()
}

/// The points of a `--curves` CSV that entered the fit: (data position h [m], force [N]),
/// and the number of points of each segment that entered it.
fn fitted_points(csv: &Path) -> (Vec<(f64, f64)>, usize, usize) {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let (x, data, in_fit, seg) = (col("x"), col("data"), col("in_fit"), col("segment"));
    let (mut pts, mut app, mut ret) = (vec![], 0, 0);
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        if f[in_fit] == "1" {
            pts.push((f[x].parse().unwrap(), f[data].parse().unwrap()));
            match f[seg] {
                "approach" => app += 1,
                _ => ret += 1,
            }
        }
    }
    (pts, app, ret)
}

/// For a fixed contact point c the model F = b + K max(h − c, 0)^{3/2} is linear in (b, K):
/// the least-squares (b, K) in closed form (centred normal equations) and the residual sum.
fn linear_in_baseline_and_k(pts: &[(f64, f64)], c: f64) -> (f64, f64, f64) {
    let n = pts.len() as f64;
    let x: Vec<f64> = pts
        .iter()
        .map(|&(h, _)| (h - c).max(0.0).powf(1.5))
        .collect();
    let mx = x.iter().sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let (mut sxx, mut sxy) = (0.0, 0.0);
    for (xi, p) in x.iter().zip(pts) {
        sxx += (xi - mx) * (xi - mx);
        sxy += (xi - mx) * (p.1 - my);
    }
    let k = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let b = my - k * mx;
    let ss = x
        .iter()
        .zip(pts)
        .map(|(xi, p)| (p.1 - b - k * xi).powi(2))
        .sum();
    (b, k, ss)
}

/// The independent Hertz fit: the residual sum profiled over the contact point c (a scan of
/// 4001 positions across the data, then golden-section search in the best bracket), with b
/// and K in closed form. Returns (c, b, K).
fn independent_hertz(pts: &[(f64, f64)]) -> (f64, f64, f64) {
    let (lo, hi) = pts
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let n = 4000;
    let at = |i: usize| lo + (hi - lo) * i as f64 / n as f64;
    let best = (0..=n)
        .min_by(|&i, &j| {
            let (si, sj) = (
                linear_in_baseline_and_k(pts, at(i)).2,
                linear_in_baseline_and_k(pts, at(j)).2,
            );
            si.total_cmp(&sj)
        })
        .unwrap();
    let (mut a, mut b) = (at(best.saturating_sub(1)), at((best + 1).min(n)));
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..200 {
        let (x1, x2) = (b - g * (b - a), a + g * (b - a));
        if linear_in_baseline_and_k(pts, x1).2 < linear_in_baseline_and_k(pts, x2).2 {
            b = x2;
        } else {
            a = x1;
        }
    }
    let c = 0.5 * (a + b);
    let (f0, k, _) = linear_in_baseline_and_k(pts, c);
    (c, f0, k)
}

/// Acceptance: `--radius 5e-6 --poisson 0.5 --model hertz --free E` on the shipped real curve
/// (afmformats text and its JPK twin) gives the E of the independent fit above on the same
/// points (those the `--curves` output marks as fitted: the approach only, the default of
/// `hertz`), E = K 3(1 − ν²)/(4 sqrt(R)) for a rigid probe, to 1e-4; measured 6.6e-8 (E =
/// 291.820 Pa, E* = 389.093 Pa).
#[test]
fn hertz_fit_of_the_real_curve_matches_an_independent_fit() {
    let dir = tempfile::tempdir().unwrap();
    let (r, nu) = (5e-6, 0.5);
    for file in [TAB, JPK] {
        let csv = dir.path().join("points.csv");
        let out = adhfit()
            .args(["fit", file, "--radius", "5e-6", "--poisson", "0.5"])
            .args(["--model", "hertz", "--free", "E", "--json", "--force"])
            // Hertz leaves 3.1× the noise on this real curve: the verdict is poor.
            .arg("--accept-poor")
            .arg("--curves")
            .arg(&csv)
            .assert()
            .success();
        let v: Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
        assert_eq!(v["model"], "hertz", "{file}");
        let e = v["parameters"]["E"]["value"].as_f64().unwrap();
        let e_star = v["derived"]["E_star"]["value"].as_f64().unwrap();
        approx::assert_relative_eq!(e_star, e / (1.0 - nu * nu), max_relative = 1e-12);
        let (pts, app, ret) = fitted_points(&csv);
        assert_eq!((app, ret), (6000, 0), "{file}: approach only");
        let (c, f0, k) = independent_hertz(&pts);
        let e_ind = k * 3.0 * (1.0 - nu * nu) / (4.0 * f64::sqrt(r));
        let rel = (e - e_ind).abs() / e_ind;
        assert!(
            rel < 1e-4,
            "{file}: E {e} vs independent {e_ind} (rel {rel:e})"
        );
        let n = v["nuisance"][file].clone();
        let c_fit = n["contact_offset"].as_f64().unwrap();
        let f_fit = n["force_offset"].as_f64().unwrap();
        assert!((c_fit - c).abs() < 1e-9, "{file}: contact {c_fit} vs {c}");
        assert!(
            (f_fit - f0).abs() < 1e-13,
            "{file}: baseline {f_fit} vs {f0}"
        );
    }
}

/// Without `--model`: `hertz` when no adhesion parameter is free (approach only), `ad` when
/// one is (both segments); an explicit `--segment` wins. An elastic probe adds its compliance:
/// 1/E* = (1 − ν²)/E + (1 − ν_p²)/E_p.
#[test]
fn the_default_model_and_segment_follow_the_free_parameters() {
    let points = |v: &Value| v["experiments"][0]["points"].as_u64().unwrap();
    let v = fit_json(&[TAB, "--radius", "5e-6", "--free", "E"]);
    assert_eq!(v["model"], "hertz");
    assert_eq!(points(&v), 6000);
    let v = fit_json(&[TAB, "--radius", "5e-6", "--free", "E", "--segment", "both"]);
    assert_eq!(points(&v), 8400);
    let dir = tempfile::tempdir().unwrap();
    let probe = dir.path().join("probe.toml");
    std::fs::write(
        &probe,
        "[probe]\nradius_m = 5e-6\nrigid = true\n[sample]\npoisson_ratio = 0.5\n\
         [adhesion]\nadhesion_distance_m = 1e-9\nadhesion_force_n = 1e-10\nhysteresis_factor = 1.0\n",
    )
    .unwrap();
    let p = probe.to_str().unwrap();
    // Adhesion free and no model: `auto` chooses among the nested models, on both segments.
    let v = fit_json(&[TAB, "--probe", p, "--free", "E,F_L"]);
    assert_eq!(v["model_selection"]["chosen"], v["model"]);
    assert_eq!(
        v["model_selection"]["candidates"].as_array().unwrap().len(),
        3
    );
    // Chosen on both segments; `hertz` is reported on the approach alone.
    for c in v["model_selection"]["candidates"].as_array().unwrap() {
        assert_eq!(c["points"], 8400, "{c}");
    }
    match v["model"].as_str().unwrap() {
        "hertz" => {
            assert_eq!(points(&v), 6000);
            assert_eq!(v["model_selection"]["reported_on"], "approach");
        }
        _ => assert_eq!(points(&v), 8400),
    }
    let v = fit_json(&[TAB, "--probe", p, "--model", "dmt", "--free", "E,F_L"]);
    assert_eq!(v["model"], "dmt");
    // An elastic probe of 1 kPa, ν_p = 0.3: the fitted E* is the combination.
    let v = fit_json(&[
        TAB,
        "--radius",
        "5e-6",
        "--probe-modulus",
        "1e3",
        "--probe-poisson",
        "0.3",
        "--free",
        "E",
    ]);
    let e = v["parameters"]["E"]["value"].as_f64().unwrap();
    let e_star = v["derived"]["E_star"]["value"].as_f64().unwrap();
    approx::assert_relative_eq!(1.0 / e_star, 0.75 / e + 0.91 / 1e3, max_relative = 1e-10);
}

/// ν = 0.5 is accepted for the sample (flags, probe files) and in scenarios (no formula of the
/// model divides by 1 − 2ν); ν > 0.5 is refused everywhere with the reason (a negative bulk
/// modulus).
#[test]
fn poisson_half_is_accepted_and_above_it_refused_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let probe = dir.path().join("probe.toml");
    std::fs::write(
        &probe,
        "[probe]\nradius_m = 5e-6\n[sample]\npoisson_ratio = 0.5\n",
    )
    .unwrap();
    let v = fit_json(&[TAB, "--probe", probe.to_str().unwrap(), "--free", "E"]);
    assert!(v["parameters"]["E"]["value"].as_f64().unwrap() > 0.0);
    // A scenario with an incompressible sample: E free, E* = E/(1 − ν²) with the glass probe.
    let good = std::fs::read_to_string(SOFT).unwrap();
    let sc = dir.path().join("soft.toml");
    let from = "poisson_ratio = 0.45";
    assert!(good.contains(from));
    std::fs::write(&sc, good.replacen(from, "poisson_ratio = 0.5", 1)).unwrap();
    let s = sc.to_str().unwrap();
    let v = fit_json(&[TAB, "--scenario", s, "--free", "E", "--segment", "approach"]);
    assert!(v["parameters"]["E"]["value"].as_f64().unwrap() > 0.0, "{v}");
    adhfit().args(["simulate", s]).assert().success();
    // Above 0.5: refused, naming the place and the reason.
    let e = refused(&[TAB, "--radius", "5e-6", "--poisson", "0.51", "--free", "E"]);
    assert!(e.contains("--poisson") && e.contains("bulk modulus"), "{e}");
    std::fs::write(&sc, good.replacen(from, "poisson_ratio = 0.51", 1)).unwrap();
    let e = refused(&[TAB, "--scenario", s, "--free", "E"]);
    assert!(
        e.contains("target.poisson_ratio") && e.contains("bulk modulus"),
        "{e}"
    );
}

/// Refusals (exit 2, with the reason): adhesion parameters under `hertz`, hysteresis under
/// `dmt`, a probe together with a scenario, a probe file's bad or unknown field (naming the
/// file and the field), a fixed value the model needs but the description lacks.
#[test]
fn bad_probe_settings_are_refused_with_the_reason() {
    let e = refused(&[
        TAB, "--radius", "5e-6", "--model", "hertz", "--free", "a_F0",
    ]);
    assert!(e.contains("hertz") && e.contains("a_F0"), "{e}");
    let e = refused(&[TAB, "--radius", "5e-6", "--model", "dmt", "--free", "E,k_H"]);
    assert!(e.contains("dmt") && e.contains("k_H"), "{e}");
    let e = refused(&[TAB, "--radius", "5e-6", "--scenario", SOFT, "--free", "E"]);
    assert!(e.contains("--scenario") && e.contains("give one"), "{e}");
    let e = refused(&[
        TAB, "--radius", "5e-6", "--free", "E_star", "--vcrit", "0.7",
    ]);
    assert!(e.contains("--vcrit"), "{e}");
    let dir = tempfile::tempdir().unwrap();
    for (text, field) in [
        ("[probe]\nradius_m = 0.0\n", "probe.radius_m"),
        ("[probe]\nradius_m = 5e-6\nradius_nm = 3\n", "radius_nm"),
        (
            "[probe]\nradius_m = 5e-6\n[sample]\nyoungs_modulus_pa = -3.0\n",
            "sample.youngs_modulus_pa",
        ),
        (
            "[probe]\nradius_m = 5e-6\nyoungs_modulus_pa = 1e9\n",
            "probe.poisson_ratio",
        ),
    ] {
        let p = dir.path().join("bad-probe.toml");
        std::fs::write(&p, text).unwrap();
        let e = refused(&[TAB, "--probe", p.to_str().unwrap(), "--free", "E"]);
        assert!(
            e.contains("bad-probe.toml") && e.contains(field),
            "{field}: {e}"
        );
    }
    // E fixed: the sample's modulus is needed; F_L fixed under dmt: the adhesion force.
    let e = refused(&[TAB, "--radius", "5e-6", "--model", "dmt", "--free", "a_F0"]);
    assert!(e.contains("sample.youngs_modulus_pa"), "{e}");
    let e = refused(&[
        TAB, "--radius", "5e-6", "--model", "dmt", "--free", "E,a_F0",
    ]);
    assert!(e.contains("adhesion.adhesion_force_n"), "{e}");
}

/// The library's plan takes the probe as the command line does (the Python bindings build
/// the same plan).
#[test]
fn the_plan_takes_a_probe_description() {
    use adhfit::fit::{fit, FitModel, FitPlan, Quantity};
    use adhfit::io::ProbeSettings;
    let plan = FitPlan {
        probe: ProbeSettings {
            radius_m: Some(5e-6),
            ..ProbeSettings::default()
        },
        model: Some(FitModel::Hertz),
        free: vec![Quantity::E],
        ..FitPlan::default()
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let prepared = plan.prepare().unwrap();
    assert_eq!(prepared.model, FitModel::Hertz);
    let (obj, opts) = prepared.objective(&[root.join(TAB)]).unwrap();
    let r = fit(&obj, &opts).unwrap();
    assert_eq!(r.model, "hertz");
    let e = r.parameters.iter().find(|(n, _)| n == "E").unwrap().1.value;
    approx::assert_relative_eq!(e, 291.82, max_relative = 1e-4);
}

/// Acceptance of issue 13: a Hertz fit of the shipped real curve with a probe description and
/// `--model hertz` gives the E of an independent implementation (`scripts/hertz_reference.py`:
/// numpy reads the .tab, scipy's Levenberg–Marquardt fits nanite's paraboloidal Hertz model,
/// E, contact point and baseline free, on the same 6000 approach points) to 1e-4, and the same
/// contact point (to 1 nm, 1/2 of its standard error) and baseline (to 1e-4).
#[test]
fn a_hertz_fit_of_the_real_curve_matches_an_independent_scipy_fit() {
    let want: Value = serde_json::from_str(
        &std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("data/afm/force-save-example.hertz.json"),
        )
        .unwrap(),
    )
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let probe = dir.path().join("probe.toml");
    std::fs::write(
        &probe,
        "[probe]\nradius_m = 5e-6\nrigid = true\n[sample]\npoisson_ratio = 0.5\n",
    )
    .unwrap();
    let v = fit_json(&[
        TAB,
        "--probe",
        probe.to_str().unwrap(),
        "--model",
        "hertz",
        "--free",
        "E",
    ]);
    assert_eq!(v["model"], "hertz");
    assert_eq!(v["experiments"][0]["points"], want["points"]);
    let e = v["parameters"]["E"]["value"].as_f64().unwrap();
    let e_ref = want["youngs_modulus_pa"].as_f64().unwrap();
    assert!((e / e_ref - 1.0).abs() < 1e-4, "E {e} vs scipy {e_ref}");
    let n = &v["nuisance"][TAB];
    let cp = n["contact_point"]["tip_position_m"].as_f64().unwrap();
    let cp_ref = want["contact_point_tip_m"].as_f64().unwrap();
    assert!(
        (cp - cp_ref).abs() < 1e-9,
        "contact point {cp} vs scipy {cp_ref}"
    );
    let f0 = n["force_offset"].as_f64().unwrap();
    let f0_ref = want["baseline_n"].as_f64().unwrap();
    assert!(
        (f0 / f0_ref - 1.0).abs() < 1e-4,
        "baseline {f0} vs scipy {f0_ref}"
    );
}

/// An experiment file names the force-curve models too (`model = "hertz"`), and a wrong name is
/// refused naming the file and its key.
#[test]
fn an_experiment_file_names_the_nested_models() {
    let dir = tempfile::tempdir().unwrap();
    let tab = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(TAB);
    let write = |model: &str| {
        let p = dir.path().join(format!("{model}.toml"));
        let text = format!(
            "model = \"{model}\"\nfree = [\"E\"]\n[[curve]]\nfile = {:?}\nsegment = \"approach\"\n",
            tab.display().to_string()
        );
        std::fs::write(&p, text).unwrap();
        p
    };
    let p = write("Hertz");
    let v = fit_json(&["--experiment", p.to_str().unwrap(), "--radius", "5e-6"]);
    assert_eq!(v["model"], "hertz");
    let p = write("sticky");
    adhfit()
        .args([
            "fit",
            "--experiment",
            p.to_str().unwrap(),
            "--radius",
            "5e-6",
        ])
        .assert()
        .code(2)
        .stderr(predicates::str::contains("sticky.toml: model"))
        .stderr(predicates::str::contains("use hertz, dmt, ad, auto"));
}
