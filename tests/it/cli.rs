//! The command line: README command, summary JSON keys, bad input.

use assert_cmd::Command;
use predicates::prelude::*;

/// The binary, run inside this test's sandbox (so nothing can land in the tree).
fn adhfit() -> Command {
    let mut c = Command::cargo_bin("adhfit").unwrap();
    c.current_dir(sandbox());
    c
}

thread_local! {
    /// Each test (the harness runs each on its own thread) works on its own copy of the
    /// shipped inputs, `data/` and `tests/data/`, in a temporary directory removed when the
    /// test ends: a command that writes (or wrongly overwrites) its inputs cannot touch the
    /// repository.
    static SANDBOX: tempfile::TempDir = {
        let dir = tempfile::tempdir().unwrap();
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        for sub in ["data", "tests/data"] {
            copy_tree(&root.join(sub), &dir.path().join(sub));
        }
        dir
    };
}

fn sandbox() -> std::path::PathBuf {
    SANDBOX.with(|d| d.path().to_path_buf())
}

fn copy_tree(from: &std::path::Path, to: &std::path::Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let dst = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_tree(&e.path(), &dst);
        } else {
            std::fs::copy(e.path(), dst).unwrap();
        }
    }
}

/// The sandbox copy of the reference scenario.
fn scenario() -> String {
    data("data/scenarios/paper_silica.toml")
}

#[test]
fn readme_command_prints_the_table() {
    adhfit()
        .args(["simulate", scenario().as_str(), "--model", "all"])
        .assert()
        .success()
        .stdout(predicate::str::contains("AnD").and(predicate::str::contains("AD2")))
        .stdout(predicate::str::contains("0.61016"));
}

#[test]
fn summary_json_has_the_contract_keys() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.json");
    let trace = dir.path().join("t.csv");
    adhfit()
        .args([
            "simulate",
            scenario().as_str(),
            "--model",
            "all",
            "--summary",
        ])
        .arg(&out)
        .arg("--trace")
        .arg(&trace)
        .assert()
        .success();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let arr = v.as_array().unwrap();
    assert_eq!(arr.len(), 3);
    let names: Vec<&str> = arr.iter().map(|o| o["model"].as_str().unwrap()).collect();
    assert_eq!(names, ["AnD", "AD1", "AD2"]);
    for o in arr {
        for k in [
            "model",
            "status",
            "points",
            "transitions",
            "rebound",
            "energy",
            "effort",
        ] {
            assert!(o.get(k).is_some(), "missing {k}");
        }
        for k in ["L", "U", "B", "F", "C", "G", "A", "D"] {
            assert!(o["points"].get(k).is_some(), "missing point {k}");
        }
        for k in [
            "initial",
            "final",
            "adhesion_hysteresis",
            "friction",
            "balance_error",
        ] {
            assert!(o["energy"][k].is_f64(), "energy.{k}");
        }
        for k in ["v_n", "v_t", "omega", "e_n"] {
            assert!(o["rebound"][k].is_f64(), "rebound.{k}");
        }
        for k in ["steps", "force_evaluations", "wall_time_s"] {
            assert!(o["effort"].get(k).is_some(), "effort.{k}");
        }
        assert!(o["points"]["A"]["delta_t"].is_f64());
        assert!(o["transitions"][0]["to"].is_string());
    }
    assert!(arr[0]["points"]["G"].is_null() && arr[2]["points"]["G"]["h"].is_f64());
    let csv = std::fs::read_to_string(&trace).unwrap();
    assert!(csv.starts_with("model,t_s,h_m,f_n_N,f_t_N,delta_m,delta_el_m,x_m,z_m,v_x_m_s,v_z_m_s,omega_rad_s,branch,stick,event"));
    // An existing output is kept unless --force; then replaced. Single model: one object.
    let before = std::fs::read(&out).unwrap();
    adhfit()
        .args([
            "simulate",
            scenario().as_str(),
            "--model",
            "ad1",
            "--summary",
        ])
        .arg(&out)
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "exists: refusing to overwrite it (give --force",
        ));
    assert_eq!(std::fs::read(&out).unwrap(), before);
    adhfit()
        .args([
            "simulate",
            scenario().as_str(),
            "--model",
            "ad1",
            "--force",
            "--summary",
        ])
        .arg(&out)
        .assert()
        .success();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["model"], "AD1");
    assert_eq!(v["status"], "rebound");
}

#[test]
fn malformed_scenario_names_the_field_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read_to_string(scenario()).unwrap();
    let cases = [
        (
            "poisson_ratio = 0.17\n\n[target]",
            "poisson_ratio = 0.7\n\n[target]",
            "particle.poisson_ratio",
        ),
        (
            "adhesion_force_n = 5e-9",
            "adhesion_force_n = -5e-9",
            "contact.adhesion_force_n",
        ),
        (
            "hysteresis_energy_j = 0.5e-15",
            "hysteresis_energy_j = 0.5e-15\nhysteresis_factor = 2.0",
            "hysteresis",
        ),
        ("radius_m = 0.6e-6", "radius_m = \"big\"", "radius_m"),
        (
            "friction_coefficient = 0.3",
            "friction_coeficient = 0.3",
            "friction_coeficient",
        ),
        (
            "normal_velocity_m_s = 1.0",
            "normal_velocity_m_s = nan",
            "normal_velocity_m_s",
        ),
    ];
    for (from, to, field) in cases {
        assert!(good.contains(from), "{from}");
        let bad = dir.path().join("bad.toml");
        std::fs::write(&bad, good.replacen(from, to, 1)).unwrap();
        let out = dir.path().join("out.json");
        let trace = dir.path().join("out.csv");
        adhfit()
            .arg("simulate")
            .arg(&bad)
            .arg("--summary")
            .arg(&out)
            .arg("--trace")
            .arg(&trace)
            .assert()
            .failure()
            .code(2)
            .stderr(predicate::str::contains(field).and(predicate::str::contains("bad.toml")));
        assert!(!out.exists() && !trace.exists(), "{field}: output written");
        let leftovers = std::fs::read_dir(dir.path()).unwrap().count();
        assert_eq!(leftovers, 1, "{field}: temporary files left");
    }
}

#[test]
fn too_large_step_is_refused() {
    adhfit()
        .args([
            "simulate",
            scenario().as_str(),
            "--method",
            "verlet",
            "--dt",
            "1e-9",
        ])
        .assert()
        .failure()
        .stderr(predicate::str::contains("tenth of the Hertz contact time"));
}

#[test]
fn critical_velocity_matches_closed_form() {
    adhfit()
        .args(["critical-velocity", scenario().as_str(), "--model", "ad1"])
        .assert()
        .success()
        .stdout(predicate::str::contains("0.7086288"));
}

/// Issue 15: the JSON `simulations` counts the impacts of the Newton search, at most 8 at the
/// default 1e-9 (the bisection took 32), and one for AnD, which never sticks.
#[test]
fn critical_velocity_json_counts_at_most_8_impacts() {
    let out = adhfit()
        .args([
            "critical-velocity",
            scenario().as_str(),
            "--model",
            "all",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for row in v.as_array().unwrap() {
        let n = row["simulations"].as_u64().unwrap();
        if row["model"] == "AnD" {
            assert_eq!(n, 1);
        } else {
            assert!((1..=8).contains(&n), "{row}");
        }
    }
}

#[test]
fn failed_simulation_exits_1_and_setting_conflicts_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read_to_string(scenario()).unwrap();
    let short = dir.path().join("short.toml");
    std::fs::write(
        &short,
        good.replace("tolerance = 1e-9", "tolerance = 1e-9\nmax_time_s = 1e-9"),
    )
    .unwrap();
    let out = dir.path().join("s.json");
    adhfit()
        .arg("simulate")
        .arg(&short)
        .arg("--summary")
        .arg(&out)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("did not end"));
    assert!(!out.exists());
    adhfit()
        .args(["simulate", scenario().as_str(), "--dt", "1e-12"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("time_step_s"));
}

#[test]
fn velocity_overrides_reach_the_simulation() {
    // Below the critical velocity 0.7086 m/s the AD particle sticks.
    adhfit()
        .args([
            "simulate",
            scenario().as_str(),
            "--model",
            "ad1",
            "--method",
            "verlet",
            "--vn",
            "0.5",
        ])
        .assert()
        .success()
        .stdout(predicate::str::contains("stuck"));
}

/// The sandbox copy of the shipped input `p` (a path relative to the repository root).
fn data(p: &str) -> String {
    sandbox().join(p).to_string_lossy().into_owned()
}

#[test]
fn readme_fit_command_recovers_the_shipped_twin() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fit.json");
    let points = dir.path().join("points.csv");
    adhfit()
        .args(["fit"])
        .args(["0.5", "1", "2"].map(|l| data(&format!("data/curves/silica_{l}uN.csv"))))
        .args([
            "--scenario",
            scenario().as_str(),
            "--free",
            "a_F0,F_L,k_H,E_star",
            "--output",
        ])
        .arg(&out)
        .arg("--curves")
        .arg(&points)
        .assert()
        .success()
        .stdout(predicate::str::contains("converged").and(predicate::str::contains("E_star")));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    for k in [
        "converged",
        "reason",
        "free",
        "parameters",
        "nuisance",
        "correlation",
        "condition_number",
        "warnings",
        "experiments",
        "effort",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    assert_eq!(v["converged"], true);
    assert_eq!(
        v["free"],
        serde_json::json!(["a_F0", "F_L", "k_H", "E_star"])
    );
    for name in ["a_F0", "F_L", "k_H", "E_star"] {
        for k in ["value", "std_error", "initial"] {
            assert!(v["parameters"][name][k].is_f64(), "parameters.{name}.{k}");
        }
    }
    // The files were made with a_F0 = 0.336 nm, E* = 38.616 GPa (data/curves/README.md).
    let a = v["parameters"]["a_F0"]["value"].as_f64().unwrap();
    let se = v["parameters"]["a_F0"]["std_error"].as_f64().unwrap();
    assert!((a - 0.336e-9).abs() < 3.0 * se, "a_F0 {a:e} ± {se:e}");
    let n = v["nuisance"].as_object().unwrap();
    assert_eq!(n.len(), 3);
    for (_, c) in n {
        assert!(c["contact_offset"].is_f64() && c["force_offset"].is_f64());
    }
    let c = v["correlation"].as_array().unwrap();
    assert_eq!(c.len(), 4);
    for e in v["experiments"].as_array().unwrap() {
        assert_eq!(e["kind"], "force_curve");
        assert_eq!(e["points"], 2000);
        assert!(e["rms"].is_f64() && e["r2"].is_f64() && e["name"].is_string());
    }
    for k in [
        "iterations",
        "cost_evaluations",
        "gradient_evaluations",
        "wall_time_s",
    ] {
        assert!(v["effort"][k].is_number(), "effort.{k}");
    }
    let csv = std::fs::read_to_string(&points).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "experiment,kind,point,segment,x,x_unit,overlap_m,data,model,residual,unit,in_fit"
    );
    assert_eq!(lines.count(), 6000);
}

#[test]
fn experiment_file_and_vcrit_flag() {
    adhfit()
        .args(["fit", "--experiment"])
        .arg(data("data/experiments/silica_three_loads.toml"))
        .args(["--vcrit", "0.7086:0.001", "--json"])
        .assert()
        .success()
        .stdout(predicate::str::contains("\"critical_velocity\""));
}

#[test]
fn bad_curve_files_name_file_line_and_column_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("bad_unit.csv", "furlong"),
        ("bad_number.csv", "line 6"),
        ("bad_nan.csv", "line 8"),
        ("bad_few.csv", "at least 5"),
        ("bad_missing.csv", "force"),
    ];
    for (file, what) in cases {
        let out = dir.path().join("fit.json");
        let points = dir.path().join("points.csv");
        adhfit()
            .arg("fit")
            .arg(data(&format!("tests/data/{file}")))
            .args([
                "--scenario",
                scenario().as_str(),
                "--free",
                "F_L",
                "--output",
            ])
            .arg(&out)
            .arg("--curves")
            .arg(&points)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(file).and(predicate::str::contains(what)));
        assert!(!out.exists() && !points.exists(), "{file}: output written");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            0,
            "{file}: leftovers"
        );
    }
    // Unknown parameter names and a missing scenario are usage errors too.
    adhfit()
        .arg("fit")
        .arg(data("tests/data/good_small.csv"))
        .args(["--scenario", scenario().as_str(), "--free", "nonsense"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("unknown parameter"));
}

#[test]
fn synth_then_fit_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let curve = dir.path().join("c.csv");
    adhfit()
        .args([
            "synth",
            "--scenario",
            scenario().as_str(),
            "--max-load",
            "1e-6",
            "--noise",
            "1e-9",
        ])
        .args([
            "--seed",
            "3",
            "--points",
            "500",
            "--contact-offset=-2e-9",
            "-o",
        ])
        .arg(&curve)
        .assert()
        .success();
    let text = std::fs::read_to_string(&curve).unwrap();
    assert!(text.starts_with("# adhfit synth"));
    assert!(text.contains("noise sigma 1e-9 N"));
    adhfit()
        .args(["fit"])
        .arg(&curve)
        .args([
            "--scenario",
            scenario().as_str(),
            "--free",
            "F_L,W,E_star",
            "--json",
        ])
        .assert()
        .success()
        .stdout(predicate::str::contains("\"converged\": true"));
    // synth never overwrites its input.
    adhfit()
        .args([
            "synth",
            "--scenario",
            scenario().as_str(),
            "--max-load",
            "1e-6",
            "-o",
            scenario().as_str(),
        ])
        .assert()
        .code(2);
}

#[test]
fn bench_quick_writes_the_report_with_the_contract_keys() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    adhfit()
        .args(["bench", "--quick", "--output"])
        .arg(&out)
        .assert()
        .success()
        .stdout(predicate::str::contains("Cheapest setting per accuracy"));
    for f in ["bench.csv", "bench.md", "bench.svg", "bench.json"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("bench.json")).unwrap()).unwrap();
    for k in ["machine", "profile", "version", "impact", "targets"] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    let impact = v["impact"].as_array().unwrap();
    // Three models × (3 tolerances + 3 steps) in the quick ladder, none failed.
    assert_eq!(impact.len(), 18);
    for p in impact {
        for k in [
            "model",
            "method",
            "setting",
            "error",
            "time_per_impact_s",
            "force_evaluations",
        ] {
            assert!(p.get(k).is_some(), "impact.{k}");
        }
    }
    // Errors against the dopri5 1e-13 reference, checked against what the methods promise:
    // Verlet is second order, so each 8× smaller step cuts the error 64× (within 1.5×);
    // dopri5 errors fall with the tolerance and stay within 10× it from 1e-6 down (the
    // accuracy classes the table of docs/guide/impacts.md offers; at 1e-3 the step limit of
    // t_c/10 rules).
    for model in ["AnD", "AD1", "AD2"] {
        let rows = |method: &str| -> Vec<(f64, f64)> {
            impact
                .iter()
                .filter(|p| p["model"] == model && p["method"] == method)
                .map(|p| (p["setting"].as_f64().unwrap(), p["error"].as_f64().unwrap()))
                .collect()
        };
        let verlet = rows("verlet");
        assert_eq!(verlet.len(), 3);
        for w in verlet.windows(2) {
            let (dt, ratio) = (w[0].0 / w[1].0, w[0].1 / w[1].1);
            let expected = dt * dt;
            assert!(
                ratio > expected / 1.5 && ratio < expected * 1.5,
                "{model} verlet: step ÷{dt:.1} cut the error ÷{ratio:.1}, second order wants ÷{expected:.1}"
            );
        }
        let dopri = rows("dopri5");
        assert_eq!(dopri.len(), 3);
        for w in dopri.windows(2) {
            assert!(w[1].1 < w[0].1, "{model} dopri5: {w:?}");
        }
        for &(tol, err) in dopri.iter().filter(|(tol, _)| *tol <= 1e-6) {
            assert!(
                err <= 10.0 * tol,
                "{model} dopri5 tol {tol:e}: error {err:e}"
            );
        }
    }
    for k in [
        "impact_1e-6_time_s",
        "impact_1e-4_time_s",
        "jacobian6_over_f64",
        "curve_eval_2000_s",
        "fit_2000_s",
        "batch_1024_2threads_s",
    ] {
        assert!(v["targets"].get(k).is_some(), "targets.{k}");
    }
    // The quick run measures a smaller batch and does not pass it off as the 1024 figure.
    assert!(v["targets"]["batch_1024_2threads_s"].is_null());
    let svg = std::fs::read_to_string(out.join("bench.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("AD2 dopri5"));
    bench_targets_are_reported(&v, &std::fs::read_to_string(out.join("bench.md")).unwrap());
}

/// Issue 15's acceptance on a quick report `v` (and its markdown `md`): every target key in
/// `targets` and, judged, in `target_status`; the quick map not passed off as the 128 × 128
/// figure; the Hertz fits on the real curves' points with the modulus of an independent fit.
fn bench_targets_are_reported(v: &serde_json::Value, md: &str) {
    let keys = [
        "fit_hertz_6000_s",
        "fit_hertz_2000_s",
        "fit_hertz_10000_s",
        "fit_2000_s",
        "qi_map_16384_2threads_s",
        "curve_jacobian_2000_over_eval",
        "impact_1e-6_time_s",
        "impact_1e-4_time_s",
        "jacobian6_over_f64",
        "critical_velocity_simulations",
    ];
    for k in keys {
        assert!(v["targets"].get(k).is_some(), "targets.{k}");
        let e = &v["target_status"][k];
        for f in [
            "quantity", "measured", "target", "bound", "unit", "status", "factor",
        ] {
            assert!(e.get(f).is_some(), "target_status.{k}.{f}");
        }
        let status = e["status"].as_str().unwrap();
        assert!(md.contains(&format!("`{k}`")), "bench.md lists {k}");
        if k == "qi_map_16384_2threads_s" {
            assert_eq!(status, "not_measured", "the quick map is 8 × 8");
            continue;
        }
        // Measured: the factor is the figure over the target, a miss says what would close it.
        let (m, t) = (
            e["measured"].as_f64().unwrap(),
            e["target"].as_f64().unwrap(),
        );
        approx::assert_relative_eq!(e["factor"].as_f64().unwrap(), m / t, max_relative = 1e-12);
        approx::assert_relative_eq!(m, v["targets"][k].as_f64().unwrap(), max_relative = 1e-12);
        assert_eq!(status, if m <= t { "met" } else { "missed" }, "{k}");
        assert_eq!(e["to_close"].is_string(), status == "missed", "{k}");
    }
    let map = &v["qi_map"];
    assert_eq!(
        (map["nx"].as_u64(), map["curves"].as_u64()),
        (Some(8), Some(64))
    );
    assert_eq!(map["points_per_curve"].as_u64(), Some(1000));
    assert_eq!(
        v["targets"]["critical_velocity_simulations"],
        v["critical_velocity"]["simulations"]
    );
    let hertz = v["hertz"].as_array().unwrap();
    let points: Vec<u64> = hertz
        .iter()
        .map(|h| h["points"].as_u64().unwrap())
        .collect();
    assert_eq!(points, [2000, 6000, 10000]);
    // The 6000-point curve is the README's: its E is that of scipy's independent fit of
    // the same points (data/afm/force-save-example.hertz.json), as tests/it/probe.rs holds
    // `adhfit fit` to it.
    let reference: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(data("data/afm/force-save-example.hertz.json")).unwrap(),
    )
    .unwrap();
    let example = hertz
        .iter()
        .find(|h| h["file"] == "force-save-example.jpk-force")
        .unwrap();
    approx::assert_relative_eq!(
        example["youngs_modulus_pa"].as_f64().unwrap(),
        reference["youngs_modulus_pa"].as_f64().unwrap(),
        max_relative = 1e-4
    );
}

#[test]
fn bench_hertz_only_measures_the_real_curve_fits_alone() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    adhfit()
        .args(["bench", "--quick", "--hertz-only", "--output"])
        .arg(&out)
        .assert()
        .success();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("bench.json")).unwrap()).unwrap();
    assert_eq!(v["scope"], "hertz_fits");
    assert_eq!(v["impact"].as_array().map(Vec::len), Some(0));
    assert_eq!(v["hertz"].as_array().map(Vec::len), Some(3));
    for (k, e) in v["target_status"].as_object().unwrap() {
        let measured = e["status"] != "not_measured";
        assert_eq!(
            measured,
            k.starts_with("fit_hertz_"),
            "{k}: {}",
            e["status"]
        );
    }
}

#[test]
fn fit_plot_draws_every_curve_with_its_pull_off() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("fit.svg");
    adhfit()
        .arg("fit")
        .args(["0.5", "2"].map(|l| data(&format!("data/curves/silica_{l}uN.csv"))))
        .args([
            "--scenario",
            scenario().as_str(),
            "--free",
            "F_L,W,E_star",
            "--plot",
        ])
        .arg(&svg)
        .assert()
        .success();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"));
    for what in [
        "silica_0.5uN.csv",
        "silica_2uN.csv",
        "pull-off",
        "residual [nN]",
    ] {
        assert!(text.contains(what), "{what}");
    }
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "temporary file left"
    );
}

#[test]
fn batch_fits_each_curve_reports_failures_and_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let curves = dir.path().join("curves");
    std::fs::create_dir(&curves).unwrap();
    for f in ["silica_0.5uN.csv", "silica_2uN.csv"] {
        std::fs::copy(data(&format!("data/curves/{f}")), curves.join(f)).unwrap();
    }
    std::fs::copy(data("tests/data/bad_nan.csv"), curves.join("bad_nan.csv")).unwrap();
    let summary = dir.path().join("summary.csv");
    let json = dir.path().join("batch.json");
    adhfit()
        .args([
            "fit",
            "--batch",
            "--jobs",
            "2",
            "--scenario",
            scenario().as_str(),
        ])
        .args(["--free", "a_F0,F_L,k_H,E_star", "--summary"])
        .arg(&summary)
        .arg("--output")
        .arg(&json)
        .arg(&curves)
        .assert()
        .code(1)
        .stdout(predicate::str::contains(
            "3 curves: 2 good, 0 poor, 1 failed (2 converged, 1 not)",
        ))
        // Piped: no progress bar on stderr; the failed curve is named there, and only it.
        .stderr(
            predicate::str::contains("bad_nan.csv: failed: error: ")
                .and(predicate::function(|s: &str| s.lines().count() == 1)),
        );
    let csv = std::fs::read_to_string(&summary).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 4);
    assert!(lines[0].starts_with("file,status,a_F0,a_F0_std_error,F_L"));
    assert!(lines[1].contains("bad_nan.csv,failed") && lines[1].contains("line 8"));
    assert!(lines[2].contains(",converged,") && lines[3].contains(",converged,"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 3);
    assert_eq!(v[1]["report"]["converged"], true);
    // The verdict beside the optimiser's status: JSON rows and the summary's last columns.
    assert_eq!(v[0]["verdict"], "failed");
    assert_eq!(v[1]["verdict"], "good");
    assert_eq!(v[1]["report"]["status"], "good");
    assert!(lines[0].ends_with(",warnings,error,verdict,reasons"));
    assert!(lines[1].contains(",failed,\"[\"\"error: "));
    assert!(lines[2].ends_with(",good,[]") && lines[3].ends_with(",good,[]"));
}

#[test]
fn outputs_are_checked_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let curve = data("data/curves/silica_1uN.csv");
    let before = std::fs::read(&curve).unwrap();
    let fit = || {
        let mut c = adhfit();
        c.args([
            "fit",
            &curve,
            "--scenario",
            scenario().as_str(),
            "--free",
            "a_F0",
        ]);
        c
    };
    // A curve named by an experiment file is an input too, even with --force.
    let exp = data("data/experiments/silica_three_loads.toml");
    let listed = data("data/curves/silica_0.5uN.csv");
    adhfit()
        .args(["fit", "--experiment", &exp, "--force", "--curves", &listed])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("refusing to overwrite the input"));
    fit()
        .args(["--force", "--output", &curve])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("refusing to overwrite the input"));
    assert_eq!(std::fs::read(&curve).unwrap(), before);
    let missing = dir.path().join("no/such/dir/fit.json");
    fit()
        .arg("--output")
        .arg(&missing)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("does not exist"));
    let same = dir.path().join("x.json");
    fit()
        .arg("--output")
        .arg(&same)
        .arg("--curves")
        .arg(&same)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("given as two outputs"));
    assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none());
}

#[test]
fn fitting_range_flags_reach_the_fit() {
    let dir = tempfile::tempdir().unwrap();
    let points = dir.path().join("points.csv");
    let curve = data("data/curves/silica_1uN.csv");
    adhfit()
        .args([
            "fit",
            &curve,
            "--scenario",
            scenario().as_str(),
            "--free",
            "a_F0,F_L,k_H,E_star",
        ])
        .args([
            "--segment",
            "approach",
            "--max-indentation",
            "0.4e-9",
            "--quiet",
            // k_H is not determined by the approach alone: the verdict is poor.
            "--accept-poor",
        ])
        .arg("--curves")
        .arg(&points)
        .assert()
        .success();
    let csv = std::fs::read_to_string(&points).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 2000);
    let kept: Vec<&Vec<&str>> = rows.iter().filter(|r| r[11] == "1").collect();
    assert!(!kept.is_empty() && kept.len() < 1000);
    assert!(kept.iter().all(|r| r[3] == "approach"));
    for (flags, msg) in [
        (vec!["--force-window", "5:1"], "LO < HI"),
        (vec!["--force-window", "x"], "is not LO:HI"),
        (
            vec!["--segment", "sideways"],
            "use approach, retract or both",
        ),
    ] {
        adhfit()
            .args([
                "fit",
                &curve,
                "--scenario",
                scenario().as_str(),
                "--free",
                "a_F0",
            ])
            .args(flags)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(msg));
    }
}

#[test]
fn simulate_plot_draws_the_seven_figures_for_every_model() {
    let dir = tempfile::tempdir().unwrap();
    let one = dir.path().join("impact.svg");
    let figs = dir.path().join("figs");
    adhfit()
        .args(["simulate", scenario().as_str(), "--model", "all", "--plot"])
        .arg(&one)
        .arg("--plot-dir")
        .arg(&figs)
        .assert()
        .success();
    let text = std::fs::read_to_string(&one).unwrap();
    assert!(text.starts_with("<svg"));
    for fig in adhfit::plot::FIGURES {
        assert!(
            text.contains(fig.title.replace('&', "&amp;").as_str()),
            "{}",
            fig.title
        );
        let f = std::fs::read_to_string(figs.join(fig.file)).unwrap();
        assert!(f.starts_with("<svg") && f.contains("AD2") && f.contains("AnD"));
    }
    for label in [
        "time t − t_start [ns]",
        "overlap h [nm]",
        "normal force F_N [µN]",
    ] {
        assert!(text.contains(label), "{label}");
    }
    // No temporary files left; a second run refuses to overwrite without --force.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
    adhfit()
        .args(["simulate", scenario().as_str(), "--plot-dir"])
        .arg(&figs)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("give --force"));
}

#[test]
fn a_bad_setting_stops_a_batch_before_any_curve() {
    let dir = data("data/curves");
    for (flags, msg) in [
        (
            vec!["--batch", "--free", "a_F0,lambda"],
            "unknown parameter \"lambda\"",
        ),
        (vec!["--batch", "--free", "W,k_H"], "free either W or k_H"),
        (
            vec!["--free", "a_F0", "--jobs", "2"],
            "--jobs belongs to --batch",
        ),
    ] {
        adhfit()
            .args(["fit", &dir, "--scenario", scenario().as_str()])
            .args(flags)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(msg))
            .stdout(predicate::str::is_empty());
    }
}

#[test]
fn json_on_stdout_for_every_command_and_a_directory_as_a_joint_fit() {
    let out = adhfit()
        .args(["simulate", scenario().as_str(), "--model", "ad1", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["model"], "AD1");
    let out = adhfit()
        .args([
            "critical-velocity",
            scenario().as_str(),
            "--model",
            "all",
            "--json",
        ])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let ad2 = &v[2];
    assert_eq!(ad2["model"], "AD2");
    // The search on simulated impacts against sqrt(2W/m_eff) (eq. 5, docs/model.md §3).
    let (s, c) = (
        ad2["simulated_m_s"].as_f64().unwrap(),
        ad2["closed_form_m_s"].as_f64().unwrap(),
    );
    assert!((s - c).abs() < 1e-6 * c, "{s} vs {c}");
    // A directory without --batch: one joint fit over its curves.
    let dir = data("data/curves");
    let out = adhfit()
        .args([
            "fit",
            &dir,
            "--scenario",
            scenario().as_str(),
            "--free",
            "a_F0,F_L,k_H,E_star",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["experiments"].as_array().unwrap().len(), 3);
    let out = adhfit()
        .args([
            "fit",
            "--batch",
            &dir,
            "--scenario",
            scenario().as_str(),
            "--free",
            "F_L,E_star",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 3);
    assert!(rows.iter().all(|r| r["status"] == "converged"));
}

#[test]
fn stride_decimates_the_curves_read() {
    let out = adhfit()
        .args([
            "fit",
            &data("data/curves/silica_2uN.csv"),
            "--scenario",
            scenario().as_str(),
        ])
        .args(["--free", "F_L,W,E_star", "--stride", "2", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["experiments"][0]["points"], 1000);
}
