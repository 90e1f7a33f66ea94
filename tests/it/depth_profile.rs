//! `--depth-profile N` (issue 28): the modulus in N windows of the indentation, each against
//! an independent computation of its linear least squares on a real curve, and the χ² test
//! of homogeneity on synthetic curves of one modulus and of a modulus that grows with depth.

use std::path::Path;

use serde_json::Value;

use crate::common::{json_run, num, shipped};
use adhfit::io::read_curve;

const SPOT3: &str = "data/jpk/fmt-jpk-fd_spot3-0192.jpk-force";

/// `adhfit fit FILE --radius R --poisson 0.5 --model hertz --free E --json` with `extra`:
/// (exit code, JSON report or `Null`, stderr).
fn fit(file: &Path, radius: &str, extra: &[&str]) -> (Option<i32>, Value, String) {
    let file = file.to_str().unwrap();
    let flags = [
        "fit",
        file,
        "--radius",
        radius,
        "--poisson",
        "0.5",
        "--model",
        "hertz",
    ];
    json_run(flags.iter().chain(&["--free", "E", "--json"]).chain(extra))
}

/// On spot3-0192 (whole approach, R = 10 µm, ν = 0.5) the five windows tile the indentation
/// from 0 to the reported maximum, and each E and its standard error are those of the linear
/// least squares of the window's points at the reported contact point and baseline, computed
/// here from the file's points with Hertz's law written out: E = (1 − ν²) Σ gᵢ yᵢ / Σ gᵢ²,
/// g = (4/3) √R δ^{3/2}, y = F − f₀; its error (1 − ν²) √(Σ (yᵢ − E* gᵢ)² / (n − 1) / Σ gᵢ²)
/// times the noise's inflation (the weights 1/σ cancel).
#[test]
fn each_window_is_the_linear_least_squares_of_its_points() {
    let (code, v, err) = fit(Path::new(SPOT3), "10e-6", &["--depth-profile", "5"]);
    assert_eq!(code, Some(0), "{err}");
    let n = &v["nuisance"][SPOT3];
    let (c, f0) = (num(&n["contact_offset"]), num(&n["force_offset"]));
    let inflation = num(&n["std_error_inflation"]);
    let deepest = num(&n["max_indentation_m"]);
    let windows = v["experiments"][0]["depth_profile"].as_array().unwrap();
    assert_eq!(windows.len(), 5);
    let curve = read_curve(&shipped(SPOT3)).unwrap();
    let (h, force) = (
        &curve.h[..curve.retract_start],
        &curve.force[..curve.retract_start],
    );
    let kappa = 4.0 / 3.0 * 10e-6f64.sqrt();
    let mut at = 0.0;
    for w in windows {
        let (from, to) = (num(&w["from_m"]), num(&w["to_m"]));
        assert!(
            (from - at).abs() < 1e-18,
            "windows not contiguous at {from:e}"
        );
        at = to;
        let pts: Vec<(f64, f64)> = (h.iter().zip(force))
            .map(|(&h, &f)| (h - c, f - f0))
            .filter(|&(d, _)| d > from && d <= to)
            .map(|(d, y)| (kappa * d * d.sqrt(), y))
            .collect();
        assert_eq!(w["points"].as_u64().unwrap() as usize, pts.len());
        let (gy, gg) = (pts.iter()).fold((0.0, 0.0), |(a, b), (g, y)| (a + g * y, b + g * g));
        let e_star = gy / gg;
        let ssr: f64 = pts.iter().map(|(g, y)| (y - e_star * g).powi(2)).sum();
        let se = inflation * (ssr / (pts.len() - 1) as f64 / gg).sqrt();
        let (e, got_se) = (num(&w["E"]), num(&w["E_std_error"]));
        assert!(
            (e / (0.75 * e_star) - 1.0).abs() < 1e-9,
            "{from:e}: E {e} against {}",
            0.75 * e_star
        );
        assert!(
            (got_se / (0.75 * se) - 1.0).abs() < 1e-6,
            "{from:e}: {got_se} against {}",
            0.75 * se
        );
    }
    assert!((at - deepest).abs() < 1e-18, "{at:e} against {deepest:e}");
}

/// An approach of E* = F/((4/3) √R δ^{3/2}) growing as `growth` · δ/δ_max above 2 kPa (0: one
/// modulus), R = 5 µm, contact at 0, 1500 points to 0.5 µm, with a deterministic noise of
/// standard deviation 1 pN (a Weyl sequence, uniform), written as CSV into `dir`.
fn synthetic(dir: &Path, growth: f64) -> std::path::PathBuf {
    let path = dir.join(format!("growth-{growth}.csv"));
    let mut text = String::from("h_m,force_N,segment\n");
    let (n, deepest) = (1500, 0.5e-6);
    for i in 0..n {
        let h = -1e-6 + 1.5e-6 * i as f64 / (n - 1) as f64;
        let d = h.max(0.0);
        let e_star = 2e3 * (1.0 + growth * d / deepest);
        let u = (i as f64 * 0.618_033_988_749_895).fract() - 0.5;
        let f = e_star * 4.0 / 3.0 * 5e-6f64.sqrt() * d * d.sqrt() + 12f64.sqrt() * 1e-12 * u;
        text.push_str(&format!("{h:e},{f:e},approach\n"));
    }
    std::fs::write(&path, text).unwrap();
    path
}

/// One modulus passes the χ² test of homogeneity (every window within its errors, no
/// warning); a modulus that doubles over the indentation fails it (`depth_dependent`, a
/// warning: the verdict stays good). (The windows' E need not rise there: the whole fit moves
/// the contact point to make up for the growth, and the windows are measured from it.)
#[test]
fn a_modulus_that_grows_with_depth_is_flagged_and_one_modulus_is_not() {
    let dir = tempfile::tempdir().unwrap();
    for (growth, flagged) in [(0.0, false), (1.0, true)] {
        let file = synthetic(dir.path(), growth);
        let (code, v, err) = fit(&file, "5e-6", &["--depth-profile", "4", "--noise", "1e-12"]);
        assert_eq!(code, Some(0), "{growth}: {err}");
        let warned = v["warnings"]
            .to_string()
            .contains("varies with the indentation");
        assert_eq!(warned, flagged, "{growth}: {}", v["warnings"]);
        let e: Vec<f64> = (v["experiments"][0]["depth_profile"]
            .as_array()
            .unwrap()
            .iter())
        .map(|w| num(&w["E"]))
        .collect();
        assert_eq!(e.len(), 4);
        if !flagged {
            // E = E* (1 − ν²) = 1.5 kPa in every window, to the noise.
            assert!(e.iter().all(|x| (x / 1.5e3 - 1.0).abs() < 1e-2), "{e:?}");
        }
    }
}

#[test]
fn zero_windows_are_refused() {
    let (code, v, err) = fit(Path::new(SPOT3), "10e-6", &["--depth-profile", "0"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(v.is_null());
    assert!(
        err.contains("--depth-profile") && err.contains("≥ 1"),
        "{err}"
    );
}

/// `--baseline fixed` holds the force offset at the mean force of the approach before the
/// estimated contact point (computed here from the file's points and the reported estimate)
/// and reports it with `baseline = "fixed"`.
#[test]
fn a_fixed_baseline_is_the_baseline_regions_mean() {
    let (code, v, err) = fit(Path::new(SPOT3), "10e-6", &["--baseline", "fixed"]);
    assert_eq!(code, Some(0), "{err}");
    let n = &v["nuisance"][SPOT3];
    assert_eq!(n["baseline"], "fixed");
    let curve = read_curve(&shipped(SPOT3)).unwrap();
    // The estimate in data coordinates: tip positions are tip_sign · h.
    let estimate =
        curve.tip_sign.unwrap_or(-1.0) * num(&n["contact_point"]["estimate_tip_position_m"]);
    let (h, f) = curve.approach();
    let before: Vec<f64> = (h.iter().zip(f))
        .filter(|(&h, _)| h < estimate)
        .map(|(_, &f)| f)
        .collect();
    let mean = before.iter().sum::<f64>() / before.len() as f64;
    let held = num(&n["force_offset"]);
    assert!(
        (held / mean - 1.0).abs() < 1e-12,
        "{held:e} against {mean:e}"
    );
    let (code, fitted, _) = fit(Path::new(SPOT3), "10e-6", &[]);
    assert_eq!(code, Some(0));
    assert!(fitted["nuisance"][SPOT3].get("baseline").is_none());
}

/// `--baseline fixed --baseline-slope` is a drift correction: the line fitted by least squares
/// to the approach before the estimated contact point (computed here from the file's points),
/// held and reported; on a synthetic Hertz curve (E* = 2 kPa, R = 5 µm) whose baseline drifts
/// by 0.3 mN/m it gives back the drift to 1e-3 and E to 1 %, where a held mean alone misses E.
#[test]
fn a_fixed_baseline_with_a_slope_holds_the_baseline_regions_line() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("drift.csv");
    let mut text = String::from("h_m,force_N,segment\n");
    let n = 1500;
    for i in 0..n {
        let h = -2e-6 + 2.5e-6 * i as f64 / (n - 1) as f64;
        let d = h.max(0.0);
        let u = (i as f64 * 0.618_033_988_749_895).fract() - 0.5;
        let f = 2e3 * 4.0 / 3.0 * 5e-6f64.sqrt() * d * d.sqrt() + 2e-11 + 3e-4 * h + 1e-12 * u;
        text.push_str(&format!("{h:e},{f:e},approach\n"));
    }
    std::fs::write(&file, text).unwrap();
    let args = [
        "--baseline",
        "fixed",
        "--baseline-slope",
        "--noise",
        "1e-12",
    ];
    let (code, v, err) = fit(&file, "5e-6", &args);
    assert_eq!(code, Some(0), "{err}");
    let nu = &v["nuisance"][file.to_str().unwrap()];
    assert_eq!(nu["baseline"], "fixed");
    let curve = read_curve(&file).unwrap();
    let estimate =
        curve.tip_sign.unwrap_or(-1.0) * num(&nu["contact_point"]["estimate_tip_position_m"]);
    let pts: Vec<(f64, f64)> = (curve.h.iter().zip(&curve.force))
        .filter(|(&h, _)| h < estimate)
        .map(|(&h, &f)| (h, f))
        .collect();
    let m = pts.len() as f64;
    let (mh, mf) = (pts.iter()).fold((0.0, 0.0), |(a, b), (h, f)| (a + h / m, b + f / m));
    let (shh, shf) = (pts.iter()).fold((0.0, 0.0), |(a, b), (h, f)| {
        (a + (h - mh).powi(2), b + (h - mh) * (f - mf))
    });
    let slope = shf / shh;
    let (got_s, got_f) = (num(&nu["baseline_slope"]), num(&nu["force_offset"]));
    assert!(
        (got_s / slope - 1.0).abs() < 1e-9,
        "{got_s:e} against {slope:e}"
    );
    assert!((got_f / (mf - slope * mh) - 1.0).abs() < 1e-9, "{got_f:e}");
    assert!((got_s / 3e-4 - 1.0).abs() < 1e-3, "drift {got_s:e}");
    let e = num(&v["parameters"]["E"]["value"]);
    assert!((e / 1.5e3 - 1.0).abs() < 1e-2, "E {e}");
    let (_, mean_only, _) = fit(&file, "5e-6", &["--baseline", "fixed", "--noise", "1e-12"]);
    let e_mean = num(&mean_only["parameters"]["E"]["value"]);
    assert!(
        (e_mean / 1.5e3 - 1.0).abs() > 2e-2,
        "E {e_mean} with the mean alone"
    );
}
