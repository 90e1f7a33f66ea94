//! `adhfit export`: the files it writes, the samples it draws, and bad inputs (exit 2, a named
//! error, nothing written).

use assert_cmd::Command;
use predicates::prelude::*;
use std::path::Path;

const SCENARIO: &str = "data/scenarios/paper_silica.toml";

fn adhfit() -> Command {
    let mut c = Command::cargo_bin("adhfit").unwrap();
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

/// A fit report as `adhfit fit --output` writes it (the fields the export reads): a_F0, F_L
/// and k_H fitted with 2 %, 1 % and 5 % standard errors, a_F0 and F_L correlated.
fn report(dir: &Path) -> std::path::PathBuf {
    let json = r#"{
      "converged": true, "status": "good", "model": "AD1",
      "free": ["a_F0", "F_L", "k_H"],
      "parameters": {
        "a_F0": {"value": 3.4e-10, "std_error": 6.8e-12, "initial": 3e-10, "unit": "m", "at_bound": null},
        "F_L": {"value": 5.1e-9, "std_error": 5.1e-11, "initial": 5e-9, "unit": "N", "at_bound": null},
        "k_H": {"value": 290.0, "std_error": 14.5, "initial": 300.0, "unit": "", "at_bound": null}
      },
      "correlation": [[1.0, 0.5, 0.0], [0.5, 1.0, 0.0], [0.0, 0.0, 1.0]]
    }"#;
    let p = dir.join("fit.json");
    std::fs::write(&p, json).unwrap();
    p
}

fn value_after<'a>(text: &'a str, key: &str) -> &'a str {
    let line = text.lines().find(|l| l.starts_with(key)).unwrap();
    line.split_whitespace()
        .nth(key.split_whitespace().count())
        .unwrap()
}

#[test]
fn a_scenario_gives_the_include_file_and_the_check() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("lmp");
    adhfit()
        .args(["export", "lammps", SCENARIO, "--output"])
        .arg(&out)
        .assert()
        .success();
    let inc = std::fs::read_to_string(out.join("in.adhfit")).unwrap();
    assert!(inc.contains("pair_style adhfit"), "{inc}");
    assert!(inc.contains("pair_coeff * * 3.861600247142416e10 5.838e9 0.3 3.36e-10 5e-9 5e-16 AD1"));
    assert!(inc.contains("fix adhfit_wall all adhfit/wall zlo 0.0"));
    assert!(inc.contains("# pair_coeff * * dmt") && inc.contains("# pair_coeff * * jkr"));
    // The time-step rule from the Hertz contact time (docs/model.md §8: 3.8631 ns at 1 m/s; the
    // arrival speed is a little higher), against a_F0/(5 v) = 67 ps.
    let dt: f64 = value_after(&inc, "timestep ").parse().unwrap();
    let t_c: f64 = 2.9432 * 1.31255e-9;
    approx::assert_relative_eq!(dt, (t_c / 50.0).min(0.336e-9 / 5.0), max_relative = 2e-3);
    let check = std::fs::read_to_string(out.join("in.check")).unwrap();
    assert!(check.contains("include in.adhfit") && check.contains("adhfit expects e_N = 0.7055"));
    // nearest: the dmt lines are active, the plugin's commented.
    let out2 = dir.path().join("near");
    adhfit()
        .args([
            "export", "lammps", SCENARIO, "--mode", "nearest", "--output",
        ])
        .arg(&out2)
        .assert()
        .success();
    let inc = std::fs::read_to_string(out2.join("in.adhfit")).unwrap();
    assert!(inc.contains("\npair_coeff * * dmt") && inc.contains("\n# pair_style adhfit"));
    // DMT's pull-off 4π γ R_eff is F_L for each geometry: R_eff = R/2 between the equal
    // spheres of the pair line, R against the wall of this plane scene (an active line).
    let gamma = |after: &str| -> f64 {
        let line = inc.lines().find(|l| l.starts_with(after)).unwrap();
        line.split_whitespace()
            .nth(after.split_whitespace().count() + 3)
            .unwrap()
            .parse()
            .unwrap()
    };
    let pi4 = 4.0 * std::f64::consts::PI;
    let pair = gamma("pair_coeff * * dmt");
    let wall = gamma("fix adhfit_wall all wall/gran granular dmt");
    approx::assert_relative_eq!(pair * pi4 * 0.3e-6, 5e-9, max_relative = 1e-12);
    approx::assert_relative_eq!(wall * pi4 * 0.6e-6, 5e-9, max_relative = 1e-12);
}

#[test]
fn a_fit_report_carries_its_errors_and_its_samples() {
    let dir = tempfile::tempdir().unwrap();
    let fit = report(dir.path());
    let out = dir.path().join("lmp");
    adhfit()
        .args(["export", "lammps"])
        .arg(&fit)
        .args([
            "--scenario",
            SCENARIO,
            "--samples",
            "400",
            "--seed",
            "7",
            "--output",
        ])
        .arg(&out)
        .assert()
        .success();
    let inc = std::fs::read_to_string(out.join("in.adhfit")).unwrap();
    assert!(inc.contains("a_F0 = 3.4e-10 ± 6.800e-12 (fitted)"), "{inc}");
    // W = k_H a_F0 F_L.
    assert!(
        inc.contains(&format!("W = {:e}", 290.0 * 3.4e-10 * 5.1e-9)),
        "{inc}"
    );
    // The samples: ln a_F0 ~ N(ln 3.4e-10, 0.02²), positive; corr(ln a_F0, ln F_L) = 0.5.
    let mut la = vec![];
    let mut lf = vec![];
    for k in 1..=400 {
        let t = std::fs::read_to_string(out.join(format!("samples/in.adhfit.{k:03}"))).unwrap();
        let coeff: Vec<f64> = value_line(&t);
        assert!(coeff.iter().all(|x| *x > 0.0));
        la.push((coeff[3] / 3.4e-10).ln());
        lf.push((coeff[4] / 5.1e-9).ln());
    }
    let n = la.len() as f64;
    let mean = la.iter().sum::<f64>() / n;
    let sd = (la.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    // 4 standard errors of the mean and of the standard deviation.
    assert!(mean.abs() < 4.0 * 0.02 / n.sqrt(), "{mean}");
    assert!((sd - 0.02).abs() < 4.0 * 0.02 / (2.0 * n).sqrt(), "{sd}");
    let mf = lf.iter().sum::<f64>() / n;
    let cov = la
        .iter()
        .zip(&lf)
        .map(|(a, f)| (a - mean) * (f - mf))
        .sum::<f64>()
        / (n - 1.0);
    let corr = cov / (sd * (lf.iter().map(|x| (x - mf).powi(2)).sum::<f64>() / (n - 1.0)).sqrt());
    assert!((corr - 0.5).abs() < 4.0 * (1.0 - 0.25) / n.sqrt(), "{corr}");
}

/// The numbers of the active `pair_coeff * *` line.
fn value_line(text: &str) -> Vec<f64> {
    let l = text
        .lines()
        .find(|l| l.starts_with("pair_coeff * * "))
        .unwrap();
    l.split_whitespace()
        .skip(3)
        .take(6)
        .map(|x| x.parse().unwrap())
        .collect()
}

#[test]
fn the_nearest_models_are_written_at_a_load() {
    let dir = tempfile::tempdir().unwrap();
    for (engine, file) in [("liggghts", "in.liggghts"), ("yade", "yade_luding.py")] {
        let out = dir.path().join(engine);
        adhfit()
            .args(["export", engine, SCENARIO, "--load", "2e-6", "--output"])
            .arg(&out)
            .assert()
            .success();
        let t = std::fs::read_to_string(out.join(file)).unwrap();
        assert!(t.contains("Mapping errors away from the load"), "{t}");
    }
}

#[test]
fn bad_inputs_exit_2_with_a_named_error_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let fit = report(dir.path());
    let bad_json = dir.path().join("bad.json");
    std::fs::write(&bad_json, "{\"parameters\": 3}").unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["lammps".into(), fit.display().to_string()],
            "--scenario",
        ),
        (vec!["liggghts".into(), SCENARIO.into()], "--load"),
        (
            vec![
                "lammps".into(),
                SCENARIO.into(),
                "--samples".into(),
                "3".into(),
            ],
            "needs a fit report",
        ),
        (
            vec![
                "lammps".into(),
                bad_json.display().to_string(),
                "--scenario".into(),
                SCENARIO.into(),
            ],
            "not a fit report",
        ),
        (
            vec!["yade".into(), SCENARIO.into(), "--load".into(), "-1".into()],
            "--load",
        ),
        (vec!["lammps".into(), "nope.toml".into()], "nope.toml"),
    ];
    for (k, (args, needle)) in cases.iter().enumerate() {
        let out = dir.path().join(format!("out{k}"));
        adhfit()
            .arg("export")
            .args(args)
            .arg("--output")
            .arg(&out)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(*needle));
        assert!(!out.exists(), "case {k} wrote {}", out.display());
    }
}
