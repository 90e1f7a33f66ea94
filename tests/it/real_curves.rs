//! The shipped real force–distance curves (17 curves in `data/jpk`: afmformats' JPK test
//! files and the CellHesion example) through the command line as a newcomer runs it: `auto`
//! chooses no model with absurd adhesion, map curve 3 fits with the default settings at
//! the minimum nanite's setup aims at, an adhesive fit of the cell curve is called
//! implausible, misspelt parameter names are refused, `--strict` reads a misfit as poor,
//! and the main job warns that its curves fix W rather than F_L and k_H apart.

use serde_json::Value;

fn root(p: &str) -> String {
    format!("{}/{p}", env!("CARGO_MANIFEST_DIR"))
}

/// The probe radius R [m] the real-curve study assumes (docs: reading a report).
const R: f64 = 10e-6;

/// `adhfit ARGS` from the repository root: (exit code, stdout, stderr).
fn run(args: &[&str]) -> (i32, String, String) {
    let out = assert_cmd::Command::cargo_bin("adhfit")
        .unwrap()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The real force–distance files shipped in `data/jpk`, with the reading flags each needs.
fn real_files() -> Vec<(String, Vec<&'static str>)> {
    let mut files: Vec<String> = std::fs::read_dir(root("data/jpk"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("fmt-jpk-fd_") && !n.ends_with(".json"))
        .collect();
    files.sort();
    files.push("force-save-example.jpk-force".into());
    (files.into_iter())
        .map(|n| {
            // The modified file has no spring constant (its own test: jpk.rs).
            let extra = if n.contains("single-modified") {
                vec!["--spring-constant", "0.05"]
            } else {
                vec![]
            };
            (format!("data/jpk/{n}"), extra)
        })
        .collect()
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn auto_on_the_shipped_real_curves_chooses_no_model_with_absurd_adhesion() {
    // Physics, not the checks' own thresholds restated: surface forces reach nanometres to
    // ~100 nm, far below R = 10 µm, and an adhesion force must stand out of the force noise.
    // Before issue 24 `auto` chose `ad` on the cell curve with a_F0 = 26.5 µm.
    let mut curves = 0;
    for (file, extra) in real_files() {
        let mut args = vec![
            "fit",
            &file,
            "--batch",
            "--radius",
            "10e-6",
            "--poisson",
            "0.5",
        ];
        args.extend(["--free", "E", "--model", "auto", "--json", "--accept-poor"]);
        args.extend(extra.iter().copied());
        let (code, out, err) = run(&args);
        assert!(code == 0 || code == 1, "{file}: exit {code}: {err}");
        let rows: Value = serde_json::from_str(&out).unwrap();
        for row in rows.as_array().unwrap() {
            let name = row["file"].as_str().unwrap();
            let report = &row["report"];
            assert!(report.is_object(), "{name}: not fitted: {}", row["error"]);
            curves += 1;
            let p = &report["parameters"];
            if let Some(a) = p.get("a_F0") {
                assert!(num(&a["value"]) < 0.1 * R, "{name}: a_F0 {a}");
            }
            if let Some(f_l) = p.get("F_L") {
                let noise = num(&report["nuisance"][name]["noise"]);
                assert!(num(&f_l["value"]) > 0.1 * noise, "{name}: F_L {f_l}");
            }
            let reasons = report["reasons"].as_array().unwrap();
            assert!(
                !reasons
                    .iter()
                    .any(|r| r.as_str().unwrap().starts_with("implausible")),
                "{name}: {reasons:?}"
            );
            let selection = &report["model_selection"];
            let chosen = (selection["candidates"].as_array().unwrap().iter())
                .find(|c| c["chosen"] == true)
                .unwrap_or_else(|| panic!("{name}: no candidate chosen: {selection}"));
            assert!(chosen.get("excluded").is_none(), "{name}: {chosen}");
        }
    }
    assert_eq!(curves, 17, "the shipped real force–distance curves");
}

#[test]
fn the_cell_curve_auto_keeps_hertz_and_an_adhesive_fit_is_implausible() {
    let cell = "data/jpk/force-save-example.jpk-force";
    let probe = [
        "--radius",
        "1e-5",
        "--poisson",
        "0.5",
        "--json",
        "--accept-poor",
    ];
    let fit = |free: &str, model: &str| {
        let mut args = vec!["fit", cell, "--free", free, "--model", model];
        args.extend(probe);
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{model}: {err}");
        serde_json::from_str::<Value>(&out).unwrap()
    };
    let hertz = fit("E", "hertz");
    let auto = fit("E", "auto");
    assert_eq!(auto["model"], "hertz");
    // The same fit as --model hertz: E is the Hertz value (E ∝ R^(−1/2): 291.82 Pa at 5 µm,
    // probe.rs, so 206.35 Pa at 10 µm).
    let e = |v: &Value| num(&v["parameters"]["E"]["value"]);
    assert!(
        (e(&auto) / e(&hertz) - 1.0).abs() < 1e-6,
        "{} {}",
        e(&auto),
        e(&hertz)
    );
    assert!(
        (e(&hertz) / (291.82 / 2f64.sqrt()) - 1.0).abs() < 1e-4,
        "{}",
        e(&hertz)
    );
    let excluded: Vec<&str> = (auto["model_selection"]["candidates"].as_array().unwrap())
        .iter()
        .filter_map(|c| c["excluded"].as_str().map(|_| c["model"].as_str().unwrap()))
        .collect();
    assert_eq!(excluded, ["dmt", "ad"], "{}", auto["model_selection"]);
    // The adhesive fit on its own: a_F0 the size of the cell, called so, with the way out.
    let ad = fit("E,a_F0,F_L,k_H", "ad");
    assert_eq!(ad["status"], "poor");
    assert!(
        num(&ad["parameters"]["a_F0"]["value"]) > R,
        "{}",
        ad["parameters"]
    );
    let reasons: Vec<&str> = (ad["reasons"].as_array().unwrap().iter())
        .map(|r| r.as_str().unwrap())
        .collect();
    assert!(
        reasons.iter().any(|r| r.starts_with("implausible")
            && r.contains("a_F0")
            && r.contains("--model hertz")),
        "{reasons:?}"
    );
}

#[test]
fn map_curve_3_fits_with_the_default_settings_at_the_minimum_nanite_aims_at() {
    // The reference: nanite 4.2.3's hertz_para fit of each curve (tip position, approach,
    // R = 10 µm, ν = 0.5, weight_cp = 0) and the minimum of the same sum of squares on its
    // points, polished by scipy from nanite's solution (scripts/nanite_map_reference.py; lmfit
    // stops up to 0.6 % in E short of it). Before issue 24 curve 3 was refused: the default
    // contact-point estimate lay 10 µm early.
    let map = "data/jpk/fmt-jpk-fd_map2x2_extracted.jpk-force-map";
    let reference: Value = serde_json::from_str(
        &std::fs::read_to_string(root(&format!("{map}.nanite.json"))).unwrap(),
    )
    .unwrap();
    let args = [
        "fit",
        map,
        "--batch",
        "--radius",
        "10e-6",
        "--poisson",
        "0.5",
        "--free",
        "E",
    ];
    let (code, out, err) = run(&[&args[..], &["--json"]].concat());
    assert_eq!(code, 0, "{err}");
    let rows: Value = serde_json::from_str(&out).unwrap();
    let rows = rows.as_array().unwrap();
    let curves = reference["curves"].as_array().unwrap();
    assert_eq!(rows.len(), curves.len());
    for (row, nanite) in rows.iter().zip(curves) {
        let i = num(&nanite["index"]);
        assert_eq!(
            row["verdict"], "good",
            "curve {i}: {}",
            row["report"]["reasons"]
        );
        let e = num(&row["report"]["parameters"]["E"]["value"]);
        let best = num(&nanite["minimum_youngs_modulus_pa"]);
        assert!(
            (e / best - 1.0).abs() < 1e-4,
            "curve {i}: E {e} against {best}"
        );
        // Within 5 nm of the same contact point (the points are 0.1–1 nm apart).
        let c = num(&row["values"]["contact_point_m"]);
        let c_best = num(&nanite["minimum_contact_point_m"]);
        assert!(
            (c - c_best).abs() < 5e-9,
            "curve {i}: contact point {c} against {c_best}"
        );
    }
    let cp = &rows[3]["report"]["nuisance"][&format!("{map}#3")]["contact_point"];
    assert_eq!(cp["fallback_from"], "deviation", "{cp}");
    assert_eq!(cp["method"], "gradient", "{cp}");
}

#[test]
fn parameter_names_match_exactly_and_a_misspelt_one_is_a_usage_error() {
    let cell = "data/jpk/force-save-example.jpk-force";
    let (code, out, err) = run(&["fit", cell, "--radius", "1e-5", "--free", "E,FL"]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(
        err.contains("\"FL\"") && err.contains("did you mean F_L?"),
        "{err}"
    );
}

#[test]
fn strict_reads_the_cell_curve_s_misfit_as_poor() {
    // Hertz on the cell curve: residual RMS 3.1× the noise (probe.rs), beyond 3σ.
    let args = [
        "fit",
        "data/afm/force-save-example.tab",
        "--radius",
        "5e-6",
        "--poisson",
        "0.5",
    ];
    let args = [&args[..], &["--free", "E", "--json"]].concat();
    let (code, out, _) = run(&args);
    assert_eq!(code, 0);
    let plain: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(plain["status"], "good");
    let warns = plain["warnings"].as_array().unwrap();
    assert!(
        warns
            .iter()
            .any(|w| w.as_str().unwrap().contains("3.1× the noise")),
        "{warns:?}"
    );
    let (code, out, err) = run(&[&args[..], &["--strict"]].concat());
    assert_eq!(code, 3, "{err}");
    let strict: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(strict["status"], "poor");
    assert!(strict["reasons"][0]
        .as_str()
        .unwrap()
        .starts_with("misfit:"));
    assert_eq!(strict["parameters"], plain["parameters"]);
}

#[test]
fn the_main_job_warns_that_its_curves_fix_w_and_names_the_free_w_fit() {
    let curves = ["0.5uN", "1uN", "2uN"].map(|x| format!("data/curves/silica_{x}.csv"));
    let mut args: Vec<&str> = vec!["fit"];
    args.extend(curves.iter().map(String::as_str));
    args.extend(["--scenario", "data/scenarios/paper_silica.toml", "--json"]);
    let (code, out, err) = run(&[&args[..], &["--free", "a_F0,F_L,k_H,E_star"]].concat());
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let rho = num(&v["correlation"][1][2]);
    assert!(rho < -0.99, "F_L–k_H correlation {rho}");
    let warns = v["warnings"].as_array().unwrap();
    let w = (warns.iter().map(|w| w.as_str().unwrap()))
        .find(|w| w.contains("W = k_H a_F0 F_L"))
        .unwrap_or_else(|| panic!("{warns:?}"));
    assert!(w.contains("--free a_F0,F_L,W,E_star"), "{w}");
    // The parametrisation it names: W free, determined to better than F_L and k_H apart.
    let (code, out, err) = run(&[&args[..], &["--free", "a_F0,F_L,W,E_star"]].concat());
    assert_eq!(code, 0, "{err}");
    let free_w: Value = serde_json::from_str(&out).unwrap();
    let rel = |e: &Value| num(&e["std_error"]) / num(&e["value"]).abs();
    let w_rel = rel(&free_w["parameters"]["W"]);
    let k_rel = rel(&v["parameters"]["k_H"]);
    assert!(w_rel < 0.1 * k_rel, "W ±{w_rel}, k_H ±{k_rel}");
}
