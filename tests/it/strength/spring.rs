//! `fit --spring-constant`: a raw cantilever height (`height_nm`) is read as the tip position
//! tip = height + F/k, so the fit of the raw file equals the fit of the same data written as
//! `tip_nm` by the test; a wrong k changes the result.

use super::independent::{curve, Law};
use adhfit::contact::{Model, NormalModel};
use assert_cmd::Command;

/// Fits `file` in `dir` (scenario copied there) with `extra` flags; the E_star and a_F0 values
/// and E_star's standard error from the JSON report.
fn fit(dir: &std::path::Path, file: &str, extra: &[&str]) -> (f64, f64, f64) {
    let out = dir.join(format!("{file}{}.json", extra.join("")));
    Command::cargo_bin("adhfit")
        .unwrap()
        .current_dir(dir)
        .args([
            "fit",
            file,
            "--scenario",
            "s.toml",
            "--free",
            "a_F0,F_L,E_star",
        ])
        .args(extra)
        .arg("--accept-poor")
        .arg("--output")
        .arg(&out)
        .assert()
        .success();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out).unwrap()).unwrap();
    let e = &v["parameters"]["E_star"];
    (
        e["value"].as_f64().unwrap(),
        v["parameters"]["a_F0"]["value"].as_f64().unwrap(),
        e["std_error"].as_f64().unwrap(),
    )
}

#[test]
fn spring_constant_turns_raw_heights_into_tip_positions() {
    let dir = tempfile::tempdir().unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::copy(
        root.join("data/scenarios/paper_silica.toml"),
        dir.path().join("s.toml"),
    )
    .unwrap();
    let sc = crate::objective::scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    let law = Law::of(&p, NormalModel::AD);
    let c = curve(&law, 1e-6, 300, 2e-9, 7, 0.5e-9, 1e-9);
    // k = 40 N/m: the deflection F/k reaches 25 nm at 1 µN, twenty times the indentation.
    let k = 40.0;
    let (mut tip, mut raw) = (
        String::from("tip_nm,force_nN,segment\n"),
        String::from("height_nm,force_nN,segment\n"),
    );
    for (i, (&h, &f)) in c.h.iter().zip(&c.force).enumerate() {
        let seg = if i < c.retract_start {
            "approach"
        } else {
            "retract"
        };
        // h = −tip (the approach moves the tip towards the sample, tip falling), height =
        // tip − F/k.
        let t = -h;
        tip += &format!("{:e},{:e},{seg}\n", t * 1e9, f * 1e9);
        raw += &format!("{:e},{:e},{seg}\n", (t - f / k) * 1e9, f * 1e9);
    }
    std::fs::write(dir.path().join("tip.csv"), tip).unwrap();
    std::fs::write(dir.path().join("raw.csv"), raw).unwrap();
    let (e_tip, a_tip, se) = fit(dir.path(), "tip.csv", &[]);
    let (e_raw, a_raw, _) = fit(dir.path(), "raw.csv", &["--spring-constant", "40"]);
    // Same data up to the rounding of height + F/k (1e-16 of 25 nm ≈ 1e-24 m): the same fit to
    // far better than its standard error.
    assert!(
        (e_raw - e_tip).abs() <= 1e-6 * e_tip,
        "E*: raw {e_raw:e} vs tip {e_tip:e}"
    );
    assert!(
        (a_raw - a_tip).abs() <= 1e-6 * a_tip,
        "a_F0: {a_raw:e} vs {a_tip:e}"
    );
    // A k 1 % too large removes 0.01 F/k = 0.25 nm of travel at 1 µN, a fifth of the
    // indentation (1.2 nm): E* must move by far more than its standard error.
    let (e_wrong, _, _) = fit(dir.path(), "raw.csv", &["--spring-constant", "40.4"]);
    assert!(
        (e_wrong - e_tip).abs() > 20.0 * se,
        "E* with a wrong k {e_wrong:e} vs {e_tip:e} ± {se:e}"
    );
}
