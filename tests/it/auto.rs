//! `--model auto` (`fit::select`): on synthetic curves of each nested model, with 2 nN noise and
//! several seeds, the criterion picks the model the curve was made with, and the report lists
//! every candidate with its criterion.

use adhfit::afm::{synthesize, ForceCurve, SynthOptions};
use adhfit::contact::{Model, Params};
use adhfit::fit::{fit_curves, FitModel, FitPlan, Quantity};
use adhfit::io::{ProbeSettings, Scenario};
use predicates::prelude::*;

fn root(p: &str) -> String {
    format!("{}/{p}", env!("CARGO_MANIFEST_DIR"))
}

/// The paper's silica parameters (docs/model.md §8): R = 0.6 µm, E* = 38.616 GPa, a_F0 = 0.336 nm,
/// F_L = 5 nN, W = 0.5 fJ.
fn silica() -> Params<f64> {
    let sc = Scenario::load(root("data/scenarios/paper_silica.toml").as_ref()).unwrap();
    sc.scene(Model::AD2).unwrap().params
}

/// A curve of `model` (`hertz`: F_L = W = 0; `dmt`: W = 0; `ad`: the paper's W) loaded to
/// 1 µN, 1000 points per segment, 2 nN noise.
fn curve(model: FitModel, seed: u64) -> ForceCurve {
    let mut p = silica();
    let law = match model {
        FitModel::Hertz => {
            p.f_l = 0.0;
            p.w = 0.0;
            Model::AND
        }
        FitModel::Dmt => {
            p.w = 0.0;
            Model::AND
        }
        _ => Model::AD2,
    };
    let opts = SynthOptions {
        points: 1000,
        noise: 2e-9,
        seed,
        contact_offset: 3e-9,
        force_offset: -1e-9,
        ..SynthOptions::default()
    };
    synthesize("synthetic", &p, law.normal, &opts).unwrap()
}

/// The silica probe (elastic, 75 GPa, ν = 0.17) and sample ν = 0.17, `auto`, E* free.
fn plan() -> FitPlan {
    FitPlan {
        probe: ProbeSettings {
            radius_m: Some(0.6e-6),
            sample_poisson: Some(0.17),
            probe_modulus_pa: Some(75e9),
            probe_poisson: Some(0.17),
            ..ProbeSettings::default()
        },
        model: Some(FitModel::Auto),
        free: vec![Quantity::EStar],
        ..FitPlan::default()
    }
}

#[test]
fn auto_picks_the_model_each_curve_was_made_with() {
    let truth = silica();
    let plan = plan();
    let prepared = plan.prepare().unwrap();
    let names: Vec<String> = (prepared.candidates.iter())
        .map(|(m, _)| m.name())
        .collect();
    assert_eq!(names, ["hertz", "dmt", "ad"]);
    for model in FitModel::nested() {
        for seed in [1, 2, 3] {
            let fitted = fit_curves(&prepared, vec![curve(model, seed)]).unwrap();
            let r = &fitted.report;
            let sel = r
                .model_selection
                .as_ref()
                .expect("auto reports its selection");
            let table: Vec<String> = (sel.candidates.iter())
                .map(|c| {
                    format!(
                        "{} chi2 {:.1} k {} bic {:.1}",
                        c.model, c.chi2, c.parameters, c.bic
                    )
                })
                .collect();
            assert_eq!(r.model, model.name(), "seed {seed}: {table:?}");
            assert_eq!(sel.chosen, model.name());
            assert_eq!(sel.criterion, "bic");
            assert_eq!(sel.candidates.len(), 3);
            // The chosen one has the smallest BIC; the others' differences are positive.
            for c in &sel.candidates {
                assert_eq!(c.chosen, c.model == r.model);
                let d = c.delta_bic.expect("every candidate converged");
                assert!(if c.chosen { d == 0.0 } else { d > 0.0 }, "{table:?}");
                // BIC = χ²_eff + k ln n_eff, with white noise (λ ≈ 1) n_eff ≈ n.
                let bic = c.chi2 + c.parameters as f64 * c.effective_points.ln();
                assert!((c.bic - bic).abs() < 1e-9 * bic, "{table:?}");
                assert!(c.effective_points <= c.points as f64 + 1e-9);
            }
            // Nested: a richer model never fits worse. Its extra parameters reach the simpler
            // model only in a limit (k_H → 0 is ln k_H → −∞), so allow 1e-4 of the cost: a
            // χ² of 0.2 at n = 2000, far below the ln n ≈ 7.6 a parameter must earn.
            for w in sel.candidates.windows(2) {
                assert!(
                    w[1].cost <= w[0].cost * (1.0 + 1e-4),
                    "seed {seed}: {table:?}"
                );
            }
            // `hertz`, chosen on both segments, is reported on the approach (1000 points).
            if model == FitModel::Hertz {
                assert_eq!(sel.reported_on, Some("approach"));
                assert_eq!(r.experiments[0].points, 1000);
            } else {
                assert_eq!(sel.reported_on, None);
                assert_eq!(r.experiments[0].points, 2000);
            }
            // The chosen model recovers E* within 4 standard errors.
            let e = &r.parameters.iter().find(|(n, _)| n == "E_star").unwrap().1;
            let se = e.std_error.unwrap();
            assert!(
                (e.value - truth.e_star).abs() < 4.0 * se,
                "{} seed {seed}: E* {:e} ± {se:e}, true {:e}",
                model.name(),
                e.value,
                truth.e_star
            );
        }
    }
}

/// `adhfit fit CSV` with the silica probe and sample.
fn silica_fit(csv: &std::path::Path) -> assert_cmd::Command {
    let mut c = assert_cmd::Command::cargo_bin("adhfit").unwrap();
    c.arg("fit").arg(csv);
    c.args(["--radius", "0.6e-6", "--poisson", "0.17"]);
    c.args(["--probe-modulus", "75e9", "--probe-poisson", "0.17"]);
    c
}

#[test]
fn auto_is_the_default_with_adhesion_free_and_the_json_lists_the_candidates() {
    let dir = tempfile::tempdir().unwrap();
    let c = curve(FitModel::Dmt, 7);
    let csv = dir.path().join("dmt.csv");
    let mut text = String::from("h_m,force_N,segment\n");
    for (i, (h, f)) in c.h.iter().zip(&c.force).enumerate() {
        let seg = if i < c.retract_start {
            "approach"
        } else {
            "retract"
        };
        text.push_str(&format!("{h:e},{f:e},{seg}\n"));
    }
    std::fs::write(&csv, text).unwrap();
    let out = dir.path().join("fit.json");
    silica_fit(&csv)
        .args([
            "--free",
            "E_star,a_F0,F_L",
            "--quiet",
            "--output",
            out.to_str().unwrap(),
        ])
        .assert()
        .code(0);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["model"], "dmt");
    let sel = &v["model_selection"];
    assert_eq!(sel["chosen"], "dmt");
    let models: Vec<&str> = (sel["candidates"].as_array().unwrap().iter())
        .map(|c| c["model"].as_str().unwrap())
        .collect();
    assert_eq!(models, ["hertz", "dmt", "ad"]);
    // The candidates' free lists: hertz drops the adhesion, ad adds k_H.
    assert_eq!(sel["candidates"][0]["free"], serde_json::json!(["E_star"]));
    assert_eq!(
        sel["candidates"][2]["free"],
        serde_json::json!(["E_star", "a_F0", "F_L", "k_H"])
    );
    for key in [
        "cost",
        "chi2",
        "parameters",
        "points",
        "effective_points",
        "bic",
        "delta_bic",
    ] {
        assert!(sel["candidates"][1][key].is_number(), "{key}");
    }
    // A fit without adhesion free stays hertz, with no selection in the report.
    silica_fit(&csv)
        .args(["--free", "E_star", "--json", "--accept-poor"])
        .assert()
        .stdout(predicate::str::contains("\"model\": \"hertz\""))
        .stdout(predicate::str::contains("model_selection").not());
}

#[test]
fn auto_with_a_scenario_is_refused() {
    assert_cmd::Command::cargo_bin("adhfit")
        .unwrap()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "fit",
            "data/curves/silica_1uN.csv",
            "--scenario",
            "data/scenarios/paper_silica.toml",
        ])
        .args(["--model", "auto", "--free", "E_star,F_L"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "auto chooses among the force-curve models",
        ));
}
