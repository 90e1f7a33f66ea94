//! `adhfit bench --peers`: the comparison with nanite written into bench.json and bench.md, with
//! a stand-in for the Python side (a shell script that speaks the `--serve` protocol of
//! scripts/nanite_compare.py with fixed answers), and reported as not measured, without
//! failing, where no Python with nanite runs. The figures are checked against what the
//! stand-in answered and against the bench's own Hertz fits (`hertz`, measured apart).

use std::path::Path;

use serde_json::Value;

fn adhfit() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("adhfit").unwrap()
}

/// bench.json and bench.md of `bench --quick --hertz-only --peers ARGS` into `out`.
fn run(out: &Path, args: &[&str]) -> (Value, String) {
    adhfit()
        .args(["bench", "--quick", "--hertz-only", "--peers", "--output"])
        .arg(out)
        .args(args)
        .assert()
        .success();
    let v =
        serde_json::from_str(&std::fs::read_to_string(out.join("bench.json")).unwrap()).unwrap();
    (v, std::fs::read_to_string(out.join("bench.md")).unwrap())
}

#[test]
fn without_a_python_with_nanite_the_comparison_is_reported_as_not_measured() {
    let dir = tempfile::tempdir().unwrap();
    let (v, md) = run(
        &dir.path().join("r"),
        &["--python", "/nonexistent/python-for-adhfit"],
    );
    let p = &v["peers"];
    assert_eq!(p["measured"], false);
    let reason = p["reason"].as_str().unwrap();
    assert!(
        reason.contains("cannot run /nonexistent/python-for-adhfit"),
        "{reason}"
    );
    assert!(p["curves"].as_array().unwrap().is_empty() && p["min_speedup"].is_null());
    assert_eq!(
        v["target_status"]["peer_speedup_min"]["status"],
        "not_measured"
    );
    assert!(
        md.contains("## Against nanite (--peers)\n\nNot measured: no Python with nanite"),
        "{md}"
    );
    // The rest of the report is there as without --peers.
    assert_eq!(v["hertz"].as_array().map(Vec::len), Some(3));
}

#[test]
fn peer_flags_need_peers_and_the_scopes_exclude_each_other() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        &["--python", "python3"][..],
        &["--peer-rounds", "2"],
        &["--hertz-only", "--map-only"],
        &["--peers", "--peer-repeats", "0"],
    ] {
        adhfit()
            .args(["bench", "--output"])
            .arg(dir.path().join("r"))
            .args(args)
            .assert()
            .code(2);
    }
    assert!(!dir.path().join("r").exists(), "nothing written");
}

#[cfg(unix)]
#[test]
fn the_table_holds_both_sides_as_measured() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let fake = dir.path().join("fake-python");
    std::fs::write(
        &fake,
        r#"#!/bin/sh
echo '{"ready": true, "nanite_version": "0.0-stand-in", "lmfit_version": "0", "afmformats_version": "0", "python": "0"}'
while read -r line; do
  echo '{"file": "f", "points": 1999, "times_s": [0.004, 0.002, 0.003], "youngs_modulus_pa": 1000.0, "contact_point_m": 0.0, "baseline_n": 0.0, "nfev": 37, "model_evaluations": 40, "reference_youngs_modulus_pa": 800.0}'
done
"#,
    )
    .unwrap();
    std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
    let (v, md) = run(
        &dir.path().join("r"),
        &[
            "--python",
            fake.to_str().unwrap(),
            "--peer-rounds",
            "2",
            "--peer-repeats",
            "3",
        ],
    );
    let p = &v["peers"];
    assert_eq!(p["measured"], true, "{p}");
    assert_eq!(p["nanite_version"], "0.0-stand-in");
    assert_eq!(
        (p["rounds"].as_u64(), p["repeats"].as_u64()),
        (Some(2), Some(3))
    );
    let curves = p["curves"].as_array().unwrap();
    let hertz = v["hertz"].as_array().unwrap();
    assert_eq!(curves.len(), 3);
    let mut slowest = f64::INFINITY;
    for (c, h) in curves.iter().zip(hertz) {
        let f = |k: &str| c[k].as_f64().unwrap();
        assert_eq!(c["file"], h["file"]);
        assert_eq!(c["points"], h["points"]);
        assert_eq!(c["nanite_points"], 1999);
        // The stand-in's calls, 4, 2 and 3 ms in each round: the median is 3 ms.
        approx::assert_relative_eq!(f("nanite_median_s"), 0.003, max_relative = 1e-12);
        let speedup = 0.003 / f("adhfit_median_s");
        approx::assert_relative_eq!(f("speedup"), speedup, max_relative = 1e-12);
        slowest = slowest.min(speedup);
        // adhfit's modulus is that of the bench's own Hertz fit of the curve.
        let e = h["youngs_modulus_pa"].as_f64().unwrap();
        approx::assert_relative_eq!(f("adhfit_youngs_modulus_pa"), e, max_relative = 1e-12);
        approx::assert_relative_eq!(
            f("modulus_relative_difference"),
            (1000.0 - e).abs() / e,
            max_relative = 1e-9
        );
        approx::assert_relative_eq!(f("nanite_vs_reference"), 0.25, max_relative = 1e-12);
        approx::assert_relative_eq!(
            f("adhfit_vs_reference"),
            (e - 800.0).abs() / 800.0,
            max_relative = 1e-9
        );
        assert_eq!(
            (
                c["nanite_nfev"].as_u64(),
                c["nanite_model_evaluations"].as_u64()
            ),
            (Some(37), Some(40))
        );
        assert_eq!(c["adhfit_iterations"], h["iterations"]);
        assert_eq!(c["adhfit_cost_evaluations"], h["cost_evaluations"]);
        assert_eq!(c["adhfit_gradient_evaluations"], h["gradient_evaluations"]);
        assert_eq!(c["nanite_round_medians_s"].as_array().unwrap().len(), 2);
        let row = format!(
            "| {} | {} | 3.00 ms |",
            h["file"].as_str().unwrap(),
            h["points"]
        );
        assert!(md.contains(&row), "{row} in\n{md}");
    }
    approx::assert_relative_eq!(
        p["min_speedup"].as_f64().unwrap(),
        slowest,
        max_relative = 1e-12
    );
    let t = &v["target_status"]["peer_speedup_min"];
    approx::assert_relative_eq!(
        t["measured"].as_f64().unwrap(),
        slowest,
        max_relative = 1e-12
    );
    approx::assert_relative_eq!(
        t["factor"].as_f64().unwrap(),
        5.0 / slowest,
        max_relative = 1e-12
    );
    assert_eq!(t["bound"], "at_least");
    assert_eq!(t["status"], if slowest >= 5.0 { "met" } else { "missed" });
    assert!(md.contains("`peer_speedup_min`"), "{md}");
}
