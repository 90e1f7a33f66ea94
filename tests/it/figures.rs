//! The figures: the history recorded for the impact figures (dense and faithful to the run
//! it draws), and the figures of a fit's force curves (zoomed on the contact, decimated).

use adhfit::contact::Model;
use adhfit::impact::{simulate, Options, Recorder, Start};

use crate::objective::scenario;

#[test]
fn the_recording_is_evenly_dense_in_range_and_matches_the_summary() {
    let sc = scenario();
    let start: Start<f64> = sc.start();
    let opts = Options::default();
    for model in Model::PRESETS {
        let scene = sc.scene(model).unwrap();
        let (plain, _) = simulate(&scene, &start, &opts, &mut ()).unwrap();
        let spacing = Recorder::spacing(&scene, &start, &opts).unwrap();
        assert!(spacing > 0.0);
        let mut rec = Recorder::new(&model.to_string(), spacing, scene.params.a_f0);
        let (s, _) = simulate(&scene, &start, &opts, &mut rec).unwrap();
        let r = rec.run;
        // Inside the range no two samples are farther apart than the spacing.
        for i in 1..r.t.len() {
            if r.in_range[i - 1] && r.in_range[i] {
                assert!(
                    r.t[i] - r.t[i - 1] <= spacing * (1.0 + 1e-9),
                    "{model}: gap {:e} s at t = {:e} s",
                    r.t[i] - r.t[i - 1],
                    r.t[i]
                );
            }
        }
        // The extra sample times change the steps, not the answer (tolerance 1e-9).
        let (u, u0) = (s.points.U.unwrap(), plain.points.U.unwrap());
        assert!(((u.h - u0.h) / u0.h).abs() < 1e-7, "{model}: h_U");
        let (e, e0) = (s.rebound.unwrap().e_n, plain.rebound.unwrap().e_n);
        assert!(((e - e0) / e0).abs() < 1e-7, "{model}: e_N {e} vs {e0}");
        // The recorded maximum overlap is h_U, reached at a recorded event.
        let h_max = r.h.iter().fold(f64::MIN, |a, &b| a.max(b));
        assert!(
            ((h_max - u.h) / u.h).abs() < 1e-12,
            "{model}: {h_max:e} vs {:e}",
            u.h
        );
        // In contact F_T never exceeds the recorded Coulomb limit.
        for i in 0..r.t.len() {
            if r.contact[i] {
                assert!(
                    r.f_t[i].abs() <= r.f_crit[i] * (1.0 + 1e-9) + 1e-18,
                    "{model} at {i}"
                );
            }
        }
    }
}

// The figures of a fit: `fit --plot` draws each force curve zoomed on its contact region,
// the residuals under it and the whole curve below; the series are decimated in the panels'
// pixels.

/// The binary, run from the repository root (it only reads the shipped data; every output
/// goes to a temporary directory).
fn adhfit() -> assert_cmd::Command {
    let mut c = assert_cmd::Command::cargo_bin("adhfit").unwrap();
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

const TAB: &str = "data/afm/force-save-example.tab";

/// The shipped 8400-point JPK curve (its afmformats export), fitted with Hertz: the figure
/// (1.69 MB before the zoom and the decimation) stays below 300 KB, has its contact-point
/// marker, overview and zoom window, with axes in the units of the data; and the zoom of
/// the fitted curve, computed with an independent Hertz model from the fitted E*, contact
/// offset and force offset, holds the contact point and the deepest indentation but not the
/// 27 µm of baseline before them.
#[test]
fn fit_plot_of_a_real_curve_zooms_on_the_contact_and_stays_small() {
    use adhfit::plot::FittedCurve;
    let dir = tempfile::tempdir().unwrap();
    let (svg, json) = (dir.path().join("fit.svg"), dir.path().join("fit.json"));
    adhfit()
        .args([
            "fit", TAB, "--radius", "5e-6", "--model", "hertz", "--free", "E",
        ])
        .arg("--accept-poor")
        .arg("--plot")
        .arg(&svg)
        .arg("--output")
        .arg(&json)
        .assert()
        .success();
    let size = std::fs::metadata(&svg).unwrap().len();
    assert!(size < 300_000, "{size} bytes");
    let text = std::fs::read_to_string(&svg).unwrap();
    // Forces up to 5.3 nN, overlaps of ±3 µm in the zoom and −27 µm in the overview.
    for what in [
        "contact point",
        "whole curve",
        "zoom window",
        "force [nN]",
        "overlap h − c [µm]",
        "data outside the fitting range",
    ] {
        assert!(text.contains(what), "{what}");
    }
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let nuisance = v["nuisance"].as_object().unwrap().values().next().unwrap();
    let c = nuisance["contact_offset"].as_f64().unwrap();
    let f0 = nuisance["force_offset"].as_f64().unwrap();
    let e_star = v["derived"]["E_star"]["value"].as_f64().unwrap();
    let curve = adhfit::io::read_curve(std::path::Path::new(TAB)).unwrap();
    let x: Vec<f64> = curve.h.iter().map(|h| h - c).collect();
    let force: Vec<f64> = curve.force.iter().map(|f| f - f0).collect();
    // Hertz: F = (4/3) E* √R δ^{3/2} for δ > 0.
    let model: Vec<f64> = x
        .iter()
        .map(|&d| {
            if d > 0.0 {
                4.0 / 3.0 * e_star * 5e-6f64.sqrt() * d * d.sqrt()
            } else {
                0.0
            }
        })
        .collect();
    let zoom = FittedCurve {
        overlap: &x,
        force: &force,
        model: &model,
        retract_start: curve.retract_start,
    }
    .zoom();
    let (lo, hi) = x
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(lo < -25e-6 && hi > 2e-6, "the curve: {lo:e} to {hi:e} m");
    assert!(zoom.contains(0.0) && zoom.contains(hi), "{zoom:?}");
    assert!(zoom.lo > lo / 4.0, "{zoom:?} keeps most of the baseline");
}

/// The shipped synthetic AD2 curve at 1 µN (data/curves/silica_1uN.csv, made with F_L = 5 nN,
/// W = 5e-16 J, a_F0 = 0.336 nm, contact offset 1 nm; its deepest point is at 1.8595 nm, so
/// h_U = 0.8595 nm): the figure marks the model's pull-off with the force of docs/model.md §9,
/// F_A = F_L + 2W/(a_F0 + h_U) = 841.5 nN, within the 1 % the fit's scatter allows.
#[test]
fn fit_plot_marks_the_pull_off_of_an_adhesive_curve() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("fit.svg");
    adhfit()
        .args(["fit", "data/curves/silica_1uN.csv"])
        .args(["--scenario", "data/scenarios/paper_silica.toml"])
        .args(["--free", "a_F0,F_L,k_H,E_star", "--plot"])
        .arg(&svg)
        .assert()
        .success();
    let text = std::fs::read_to_string(&svg).unwrap();
    for what in [
        "contact point",
        "whole curve",
        "residual [nN]",
        "force [µN]",
    ] {
        assert!(text.contains(what), "{what}");
    }
    let label = "model pull-off F_A = ";
    let at = text.find(label).expect("pull-off label") + label.len();
    let value: String = text[at..].chars().take_while(|c| *c != '<').collect();
    let nn: f64 = value
        .trim()
        .strip_suffix(" nN")
        .expect(&value)
        .parse()
        .unwrap();
    let h_u = 1.8595205e-9 - 1e-9;
    let f_a = 5e-9 + 2.0 * 5e-16 / (0.336e-9 + h_u);
    assert!((nn * 1e-9 - f_a).abs() < 0.01 * f_a, "{nn} nN vs {f_a:e} N");
}

/// The size of the figure follows its pixels, not the curve's points: a synthetic curve of
/// 2 × 20 000 points (20 times the shipped ones) still draws below 300 KB.
#[test]
fn fit_plot_size_follows_the_pixels_not_the_points() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, svg) = (dir.path().join("big.csv"), dir.path().join("big.svg"));
    let scenario = ["--scenario", "data/scenarios/paper_silica.toml"];
    adhfit()
        .arg("synth")
        .args(scenario)
        .args([
            "--max-load",
            "1e-6",
            "--noise",
            "2e-9",
            "--points",
            "20000",
            "-o",
        ])
        .arg(&csv)
        .assert()
        .success();
    adhfit()
        .arg("fit")
        .arg(&csv)
        .args(scenario)
        .args(["--free", "a_F0,F_L,k_H,E_star", "--plot"])
        .arg(&svg)
        .assert()
        .success();
    let size = std::fs::metadata(&svg).unwrap().len();
    assert!(size < 300_000, "{size} bytes for 40 000 points");
}
