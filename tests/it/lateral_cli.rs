//! `adhfit fit --lateral`: the contract's flags, JSON keys and exit codes, the lever sign, the
//! experiment file's `[[lateral]]` entries, the figure, and refusals of bad settings.
//! `data/lateral/example.csv` holds the closed-form loops of the reference silica pair
//! (G_eff = 5.838 GPa, µ = 0.3, F_L = 5 nN, k_lat = 100 N/m; made independently of adhfit).

use assert_cmd::Command;
use predicates::prelude::*;
use serde_json::Value;

fn root(p: &str) -> String {
    format!("{}/{p}", env!("CARGO_MANIFEST_DIR"))
}

fn fit() -> Command {
    let mut c = Command::cargo_bin("adhfit").unwrap();
    c.args([
        "fit",
        "--scenario",
        &root("data/scenarios/paper_silica.toml"),
    ]);
    c
}

fn example() -> String {
    root("data/lateral/example.csv")
}

fn json(path: &std::path::Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The value of a fitted parameter, checked against the truth to `rel`.
fn close(r: &Value, name: &str, truth: f64, rel: f64) {
    let v = r["parameters"][name]["value"].as_f64().unwrap();
    assert!(
        (v / truth - 1.0).abs() < rel,
        "{name} = {v:e}, truth {truth:e}"
    );
}

#[test]
fn the_json_report_carries_k_lat_and_the_lateral_experiments() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fit.json");
    fit()
        .args(["--lateral", &example(), "--free", "G_eff,mu,k_lat"])
        .arg("--output")
        .arg(&out)
        .arg("--quiet")
        .assert()
        .code(0);
    let r = json(&out);
    assert_eq!(r["status"], "good");
    assert_eq!(r["parameters"]["k_lat"]["unit"], "N/m");
    // Noise-free loops: the truth to the file's 10 digits.
    close(&r, "G_eff", 5.838e9, 1e-7);
    close(&r, "mu", 0.3, 1e-7);
    close(&r, "k_lat", 100.0, 1e-7);
    assert!(r["cost"].as_f64().unwrap() >= 0.0);
    let exps = r["experiments"].as_array().unwrap();
    assert_eq!(exps.len(), 2, "two contacts");
    for e in exps {
        assert_eq!(e["kind"], "lateral_curve");
        assert_eq!(e["rms_unit"], "N");
        assert!(e["rms"].as_f64().unwrap() < 1e-15);
        assert!(e["r2"].as_f64().unwrap() > 1.0 - 1e-12);
        let l = &e["lateral"];
        assert_eq!(l["k_lat_from"], "fit");
        for rec in l["records"].as_array().unwrap() {
            // F_c = µ (F_N + F_L) on the loading branch.
            let f_c = 0.3 * (rec["load_n"].as_f64().unwrap() + 5e-9);
            let got = rec["friction_n"].as_f64().unwrap();
            assert!((got / f_c - 1.0).abs() < 1e-7, "{got:e} vs {f_c:e}");
            assert_eq!(rec["branch"], "loading");
        }
    }
    let warnings = r["warnings"].to_string();
    assert!(warnings.contains("cannot tell the friction limits apart"));
}

/// A file with the force on the lever (the reaction) read with `--lateral-sign lever` fits
/// as the original does; read as the tip's force, its loops run the wrong way round.
#[test]
fn the_lever_sign_negates_the_force() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example()).unwrap();
    let mut lever = String::new();
    for line in text.lines() {
        let f: Vec<&str> = line.split(',').collect();
        if line.starts_with('#') || f[0] == "contact" {
            lever += line;
        } else {
            let v: f64 = f[5].parse().unwrap();
            let mut g: Vec<String> = f.iter().map(|s| s.to_string()).collect();
            g[5] = format!("{}", -v);
            lever += &g.join(",");
        }
        lever.push('\n');
    }
    let path = dir.path().join("lever.csv");
    std::fs::write(&path, lever).unwrap();
    let out = dir.path().join("lever.json");
    fit()
        .arg("--lateral")
        .arg(&path)
        .args([
            "--lateral-sign",
            "lever",
            "--k-lat",
            "100",
            "--free",
            "G_eff,mu",
        ])
        .arg("--output")
        .arg(&out)
        .arg("--quiet")
        .assert()
        .code(0);
    let r = json(&out);
    close(&r, "G_eff", 5.838e9, 1e-7);
    close(&r, "mu", 0.3, 1e-7);
    // Read as the force on the tip, the stick slope has the wrong sign: the fit converges
    // but misses the loops (a misfit, which since issue 24 is a warning with its size) and
    // leaves G_eff and µ undetermined (poor, exit 3).
    fit()
        .arg("--lateral")
        .arg(&path)
        .args(["--k-lat", "100", "--free", "G_eff,mu", "--quiet"])
        .assert()
        .code(3)
        .stderr(predicate::str::contains("verdict: poor"));
    fit()
        .arg("--lateral")
        .arg(&path)
        .args([
            "--k-lat", "100", "--free", "G_eff,mu", "--quiet", "--strict",
        ])
        .assert()
        .code(3)
        .stderr(predicate::str::contains("misfit"));
}

#[test]
fn an_experiment_file_lists_lateral_records_with_their_lever() {
    let dir = tempfile::tempdir().unwrap();
    let exp = dir.path().join("session.toml");
    std::fs::write(
        &exp,
        format!(
            "scenario = \"{}\"\nfree = [\"G_eff\", \"mu\"]\n\n[[lateral]]\nfile = \"{}\"\n\
             k_lat_n_m = 100.0\nsign = \"tip\"\n",
            root("data/scenarios/paper_silica.toml"),
            example()
        ),
    )
    .unwrap();
    let out = dir.path().join("fit.json");
    Command::cargo_bin("adhfit")
        .unwrap()
        .args(["fit", "--experiment"])
        .arg(&exp)
        .arg("--output")
        .arg(&out)
        .arg("--quiet")
        .assert()
        .code(0);
    let r = json(&out);
    close(&r, "G_eff", 5.838e9, 1e-7);
    assert_eq!(r["experiments"][0]["lateral"]["k_lat_from"], "file");
    assert_eq!(r["experiments"][0]["lateral"]["k_lat_n_m"], 100.0);
    // An unknown key is refused, naming it.
    std::fs::write(
        &exp,
        format!("[[lateral]]\nfile = \"{}\"\nklat = 1.0\n", example()),
    )
    .unwrap();
    Command::cargo_bin("adhfit")
        .unwrap()
        .args([
            "fit",
            "--scenario",
            &root("data/scenarios/paper_silica.toml"),
        ])
        .arg("--experiment")
        .arg(&exp)
        .args(["--free", "mu"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("klat"));
}

#[test]
fn the_figure_draws_loops_and_friction_against_load() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("fit.svg");
    fit()
        .args([
            "--lateral",
            &example(),
            "--k-lat",
            "100",
            "--free",
            "G_eff,mu",
        ])
        .arg("--plot")
        .arg(&svg)
        .arg("--quiet")
        .assert()
        .code(0);
    let text = std::fs::read_to_string(&svg).unwrap();
    for s in ["stick slope", "F_c", "normal load", "record 2"] {
        assert!(text.contains(s), "{s} missing");
    }
    // With a force curve as well, the curves go to FILE and the records beside it.
    let both = dir.path().join("both.svg");
    fit()
        .arg(root("data/curves/silica_1uN.csv"))
        .args(["--lateral", &example(), "--k-lat", "100"])
        .args(["--free", "E_star,G_eff,mu", "--accept-poor", "--quiet"])
        .arg("--plot")
        .arg(&both)
        .assert()
        .success();
    assert!(both.exists());
    assert!(dir.path().join("both-lateral.svg").exists());
}

#[test]
fn bad_lateral_settings_are_refused() {
    let ex = example();
    for (args, says) in [
        (
            vec!["--lateral", &ex, "--k-lat", "0", "--free", "mu"],
            "--k-lat",
        ),
        (
            vec!["--lateral", &ex, "--k-lat", "inf", "--free", "mu"],
            "--k-lat",
        ),
        (
            vec!["--free", "k_lat,mu", "--vcrit", "0.7"],
            "k_lat is free",
        ),
        (
            vec!["--lateral", &ex, "--batch", "--free", "mu"],
            "--lateral belong",
        ),
        (
            vec!["--lateral", "/nonexistent/loops.csv", "--free", "mu"],
            "/nonexistent/loops.csv",
        ),
        (
            vec![
                "--lateral",
                &ex,
                "--lateral-sign",
                "sideways",
                "--free",
                "mu",
            ],
            "sideways",
        ),
    ] {
        fit()
            .args(&args)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(says));
    }
    // A probe description holds no G_eff or µ.
    Command::cargo_bin("adhfit")
        .unwrap()
        .args(["fit", "--radius", "1e-6", "--lateral", &ex, "--free", "E"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("need a --scenario"));
    // auto with a scenario needs lateral records (it compares the friction limits on them).
    fit()
        .arg(root("data/curves/silica_1uN.csv"))
        .args(["--model", "auto", "--free", "E_star"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--lateral"));
}
