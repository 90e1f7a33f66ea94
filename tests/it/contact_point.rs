//! Contact points (issue "Contact point"): the estimators chosen with `--contact-point`, a
//! start value `--initial contact_offset=`, a fitting range that follows the fitted contact
//! point (`--range-from fitted`) and the report's `contact_point`, on synthetic Hertz curves
//! written to temporary CSV files. The defect: on a tilted baseline the deviation estimate is
//! microns early, so `--max-indentation` keeps baseline only and E is not determined.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use adhfit::afm::{estimate, ContactPointMethod};
use adhfit::io::read_curve;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde_json::Value;

/// Probe radius R [m].
const RADIUS: f64 = 5e-6;
/// The sample's Young's modulus E [Pa] (ν = 0.5: E* = E / 0.75, rigid probe).
const E: f64 = 1000.0;
/// White force noise σ [N].
const SIGMA: f64 = 20e-12;
/// True contact point [m] in data coordinates.
const C: f64 = 2e-6;
/// Baseline tilt [N/m]: 15 σ over the 9 µm approach, so the deviation estimate's 5 σ band
/// is left microns before the contact.
const TILT: f64 = 15.0 * SIGMA / 9e-6;
/// The maximum indentation [m] of the fits.
const DEPTH: &str = "3e-7";

/// The Hertz force (4/3) E* √R δ^{3/2} [N] at indentation δ [m] (eq. 4).
fn hertz(d: f64) -> f64 {
    match d > 0.0 {
        true => 4.0 / 3.0 * (E / 0.75) * RADIUS.sqrt() * d * d.sqrt(),
        false => 0.0,
    }
}

/// A Hertz curve from C − 8 µm to C + 1 µm (3000 points) and back, baseline 0.1 nN plus
/// `slope` h, noise σ, written to `dir/name` with the distance column `column` (`h_m`: the
/// overlap; `tip_position_m`: a tip position, here +h so that the reader flips it).
fn write_curve(dir: &Path, name: &str, slope: f64, column: &str, seed: u64) -> PathBuf {
    let n = 3000;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noise = Normal::new(0.0, SIGMA).unwrap();
    let up: Vec<f64> = (0..n)
        .map(|i| C - 8e-6 + 9e-6 * i as f64 / (n - 1) as f64)
        .collect();
    let mut text = format!("{column},force_N\n");
    for &h in up.iter().chain(up.iter().rev()) {
        let f = 1e-10 + slope * h + hertz(h - C) + noise.sample(&mut rng);
        text += &format!("{h:e},{f:e}\n");
    }
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn adhfit() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("adhfit").unwrap()
}

/// Runs a Hertz fit of E on `curve` (approach, baseline slope, maximum indentation
/// [`DEPTH`]) with `extra` flags; returns the exit code, the JSON report and stderr.
fn fit(curve: &Path, extra: &[&str]) -> (i32, Value, String) {
    static RUNS: AtomicUsize = AtomicUsize::new(0);
    let out = curve.with_extension(format!("{}.json", RUNS.fetch_add(1, Ordering::Relaxed)));
    let run = adhfit()
        .arg("fit")
        .arg(curve)
        .args(["--radius", "5e-6", "--model", "hertz", "--free", "E"])
        .args(["--baseline-slope", "--max-indentation", DEPTH, "--quiet"])
        .args(extra)
        .arg("--output")
        .arg(&out)
        .arg("--force")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr).to_string();
    let code = run.status.code().unwrap();
    let json =
        std::fs::read_to_string(&out).map_or(Value::Null, |t| serde_json::from_str(&t).unwrap());
    (code, json, stderr)
}

/// The report's only curve's nuisance entry.
fn curve_of(json: &Value) -> &Value {
    json["nuisance"]
        .as_object()
        .unwrap()
        .values()
        .next()
        .unwrap()
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The defect and its fix: with the default estimate (deviation) the range measured from a
/// contact point microns early keeps baseline only, and the verdict is poor (baseline_only,
/// exit 3). The piecewise and gradient estimates with the range following the fitted
/// contact point recover E within 4 of its standard errors and the contact point within 4
/// of its own (the fitted value's scatter is its standard error: the twin experiment's noise
/// is white and σ is estimated from the detrended baseline).
#[test]
fn a_tilted_baseline_needs_a_tilt_robust_estimate_and_a_following_range() {
    let dir = tempfile::tempdir().unwrap();
    let curve = write_curve(dir.path(), "tilt.csv", TILT, "h_m", 1);
    let (code, json, stderr) = fit(&curve, &[]);
    assert_eq!(code, 3, "{stderr}");
    assert_eq!(json["status"], "poor");
    let reasons: Vec<&str> = (json["reasons"].as_array().unwrap().iter())
        .map(|r| r.as_str().unwrap())
        .collect();
    assert!(
        reasons.iter().any(|r| r.starts_with("baseline_only")),
        "{reasons:?}"
    );
    let cp = &curve_of(&json)["contact_point"];
    assert_eq!(cp["method"], "deviation");
    // The estimate is microns early (tip = −h for an overlap column).
    let early = C - (-num(&cp["estimate_tip_position_m"]));
    assert!(early > 1e-6, "deviation estimate only {early:e} m early");
    for method in ["piecewise", "gradient"] {
        let (code, json, stderr) = fit(
            &curve,
            &["--contact-point", method, "--range-from", "fitted"],
        );
        assert_eq!(code, 0, "{method}: {stderr}");
        assert_eq!(json["status"], "good", "{method}");
        let e = &json["parameters"]["E"];
        let (value, se) = (num(&e["value"]), num(&e["std_error"]));
        assert!(
            (value - E).abs() < 4.0 * se && se < 0.1 * E,
            "{method}: E = {value} ± {se}"
        );
        let n = curve_of(&json);
        let cp = &n["contact_point"];
        assert_eq!(cp["method"], method);
        assert_eq!(cp["range_from"], "fitted");
        assert!(cp["range_rounds"].as_u64().unwrap() >= 1);
        let c = num(&n["contact_offset"]);
        let se_c = num(&n["std_errors"]["contact_offset"]);
        assert!((c - C).abs() < 4.0 * se_c, "{method}: c = {c:e} ± {se_c:e}");
    }
}

/// The `contact_point` object has exactly the contracted keys; the fitted tip position is
/// the contact offset in tip coordinates (−h for an overlap column, +h for a tip-position
/// column the reader flipped, so the file's own coordinate); the estimate is the library's
/// estimator run on the curve as read with the report's noise, and the shift is fitted −
/// estimate, for every method.
#[test]
fn the_report_states_the_contact_point_in_tip_coordinates_and_its_shift() {
    let dir = tempfile::tempdir().unwrap();
    let keys = [
        "estimate_tip_position_m",
        "method",
        "range_from",
        "range_rounds",
        "shift_m",
        "std_error_m",
        "tip_position_m",
    ];
    for (column, sign) in [("h_m", -1.0), ("tip_position_m", 1.0)] {
        let curve = write_curve(dir.path(), &format!("{column}.csv"), TILT, column, 2);
        let read = read_curve(&curve).unwrap();
        for method in ContactPointMethod::ALL {
            let (code, json, stderr) = fit(&curve, &["--contact-point", method.name()]);
            assert!(code == 0 || code == 3, "{stderr}");
            let n = curve_of(&json);
            let cp = &n["contact_point"];
            let mut got: Vec<&str> = cp.as_object().unwrap().keys().map(|k| k.as_str()).collect();
            got.sort_unstable();
            assert_eq!(got, keys, "{column}, {method:?}");
            assert_eq!(cp["method"], method.name());
            assert_eq!(cp["range_from"], "estimate");
            assert_eq!(cp["range_rounds"], 1);
            let c = num(&n["contact_offset"]);
            assert_eq!(num(&cp["tip_position_m"]), sign * c, "{column}");
            let est = estimate(&read, num(&n["noise"]), method).contact_m;
            let want = sign * est;
            let tol = 1e-12 * want.abs();
            let e = num(&cp["estimate_tip_position_m"]);
            assert!(
                (e - want).abs() <= tol,
                "{column}, {method:?}: {e:e} vs {want:e}"
            );
            let shift = num(&cp["tip_position_m"]) - e;
            assert!(
                (num(&cp["shift_m"]) - shift).abs() <= tol,
                "{column}, {method:?}"
            );
            match cp["std_error_m"].as_f64() {
                Some(s) => assert_eq!(s, num(&n["std_errors"]["contact_offset"])),
                None => assert!(n["std_errors"]["contact_offset"].is_null()),
            }
        }
    }
}

/// Which approach points a `--curves` CSV marks as fitted, with their data positions.
fn in_fit(points: &Path) -> Vec<(f64, bool)> {
    let text = std::fs::read_to_string(points).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (seg, x, fit) = (col("segment"), col("x"), col("in_fit"));
    lines
        .map(|l| l.split(',').collect::<Vec<&str>>())
        .filter(|f| f[seg] == "approach")
        .map(|f| (f[x].parse().unwrap(), f[fit] == "1"))
        .collect()
}

/// A range measured from the estimate keeps the approach points with h − c_est ≤ the maximum
/// indentation; one that follows the fitted contact point keeps those with h − c_fit ≤ it
/// (the last fit's own contact point: the ranges settled), after more than one fit. The
/// deviation estimate of a flat curve lies where the Hertz force reaches 5 σ, 86 nm past the
/// contact, so the two ranges differ.
#[test]
fn a_following_range_is_measured_from_the_fitted_contact_point() {
    let dir = tempfile::tempdir().unwrap();
    let curve = write_curve(dir.path(), "flat.csv", 0.0, "h_m", 3);
    let depth: f64 = DEPTH.parse().unwrap();
    let mut offsets = Vec::new();
    for from in ["estimate", "fitted"] {
        let points = dir.path().join(format!("{from}.points.csv"));
        let points_flag = points.to_str().unwrap();
        let (code, json, stderr) = fit(&curve, &["--range-from", from, "--curves", points_flag]);
        assert_eq!(code, 0, "{from}: {stderr}");
        let n = curve_of(&json);
        let cp = &n["contact_point"];
        assert_eq!(cp["range_from"], from);
        let reference = match from {
            "estimate" => -num(&cp["estimate_tip_position_m"]),
            _ => num(&n["contact_offset"]),
        };
        let rounds = cp["range_rounds"].as_u64().unwrap();
        assert!(
            if from == "estimate" {
                rounds == 1
            } else {
                rounds >= 2
            },
            "{from}: {rounds} fits"
        );
        let warned = (json["warnings"].as_array().unwrap().iter())
            .any(|w| w.as_str().unwrap().starts_with("range_from"));
        assert!(!warned, "{}", json["warnings"]);
        for (h, fitted) in in_fit(&points) {
            assert_eq!(fitted, h - reference <= depth, "{from}: h = {h:e}");
        }
        offsets.push(reference);
    }
    // The estimate lies past the contact, the followed range's reference near it.
    assert!(
        offsets[0] - C > 20e-9 && (offsets[1] - C).abs() < 20e-9,
        "{offsets:?}"
    );
}

/// A start value is the contact point's start and the range's reference (method "given");
/// a non-finite or unparsable one, an unknown method and an unknown range reference exit 2
/// naming the flag or the choices.
#[test]
fn a_start_value_is_honoured_and_bad_values_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let curve = write_curve(dir.path(), "tilt.csv", TILT, "h_m", 4);
    let start = 1.95e-6;
    let points = dir.path().join("given.points.csv");
    let (code, json, stderr) = fit(
        &curve,
        &[
            "--initial",
            &format!("contact_offset={start:e},E=900"),
            "--curves",
            points.to_str().unwrap(),
        ],
    );
    assert_eq!(code, 0, "{stderr}");
    let cp = &curve_of(&json)["contact_point"];
    assert_eq!(cp["method"], "given");
    assert_eq!(num(&cp["estimate_tip_position_m"]), -start);
    // E starts at its own value (through its logarithm: within rounding).
    let e0 = num(&json["parameters"]["E"]["initial"]);
    assert!((e0 / 900.0 - 1.0).abs() < 1e-12, "{e0}");
    let depth: f64 = DEPTH.parse().unwrap();
    for (h, fitted) in in_fit(&points) {
        assert_eq!(fitted, h - start <= depth, "h = {h:e}");
    }
    for (flags, want) in [
        (
            vec!["--initial", "contact_offset=inf"],
            "--initial contact_offset",
        ),
        (
            vec!["--initial", "contact_offset=nan"],
            "--initial contact_offset",
        ),
        (vec!["--initial", "contact_offset=x"], "not a number"),
        (
            vec!["--contact-point", "tangent"],
            "deviation, gradient or piecewise",
        ),
        (vec!["--range-from", "later"], "estimate or fitted"),
    ] {
        let (code, _, stderr) = fit(&curve, &flags);
        assert_eq!(code, 2, "{flags:?}: {stderr}");
        assert!(stderr.contains(want), "{flags:?}: {stderr}");
    }
}

/// The experiment file's `[[curve]]` keys `contact_point`, `range_from` and
/// `contact_offset_m` do what the flags do; an unknown method is refused naming the choices.
#[test]
fn experiment_file_curves_take_the_contact_point_keys() {
    let dir = tempfile::tempdir().unwrap();
    write_curve(dir.path(), "tilt.csv", TILT, "h_m", 5);
    let run = |keys: &str| {
        let toml = dir.path().join("exp.toml");
        let text = format!(
            "free = [\"E\"]\n[[curve]]\nfile = \"tilt.csv\"\nsegment = \"approach\"\n\
             baseline_slope = true\nmax_indentation_m = {DEPTH}\n{keys}\n"
        );
        std::fs::write(&toml, text).unwrap();
        let out = dir.path().join("exp.json");
        let run = adhfit()
            .args(["fit", "--radius", "5e-6", "--model", "hertz", "--quiet"])
            .arg("--experiment")
            .arg(&toml)
            .arg("--output")
            .arg(&out)
            .arg("--force")
            .output()
            .unwrap();
        let json = std::fs::read_to_string(&out)
            .map_or(Value::Null, |t| serde_json::from_str(&t).unwrap());
        let _ = std::fs::remove_file(&out);
        (
            run.status.code().unwrap(),
            json,
            String::from_utf8_lossy(&run.stderr).to_string(),
        )
    };
    let (code, json, stderr) = run("contact_point = \"piecewise\"\nrange_from = \"fitted\"");
    assert_eq!(code, 0, "{stderr}");
    let cp = &curve_of(&json)["contact_point"];
    assert_eq!(
        (&cp["method"], &cp["range_from"]),
        (&"piecewise".into(), &"fitted".into())
    );
    let (code, json, stderr) = run("contact_offset_m = 1.95e-6");
    assert_eq!(code, 0, "{stderr}");
    let cp = &curve_of(&json)["contact_point"];
    assert_eq!(cp["method"], "given");
    assert_eq!(num(&cp["estimate_tip_position_m"]), -1.95e-6);
    let (code, _, stderr) = run("contact_point = \"tangent\"");
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("deviation, gradient or piecewise"),
        "{stderr}"
    );
    let (code, _, stderr) = run("contact_offset_m = inf");
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("contact_offset_m"), "{stderr}");
}

#[test]
fn the_unit_check_measures_the_indentation_from_the_chosen_contact_point() {
    // A baseline tilted by 100 σ over the approach: the deviation estimate is microns early,
    // so the indentation past it passes for more than the probe radius. Until issue 24 the
    // curve was refused as a unit slip (exit 2) although its file states its unit (h_m); now
    // the default estimate gives way to one whose range is consistent, which the report
    // names (`fallback_from`), and the fit recovers E. Measured from the piecewise estimate
    // (or a start value) the indentation is the true 1 µm, and the curve is fitted.
    let dir = tempfile::tempdir().unwrap();
    let steep = write_curve(dir.path(), "steep.csv", 100.0 * SIGMA / 9e-6, "h_m", 5);
    let (code, v, err) = fit(&steep, &[]);
    assert!(code == 0 || code == 3, "{code} {err}");
    let cp = &curve_of(&v)["contact_point"];
    assert_eq!(cp["fallback_from"], "deviation", "{cp}");
    assert_ne!(cp["method"], "deviation", "{cp}");
    let e = &v["parameters"]["E"];
    let (value, se) = (num(&e["value"]), num(&e["std_error"]));
    assert!((value - E).abs() < 4.0 * se, "fallback: E {value} ± {se}");
    let warned = v["warnings"].as_array().unwrap().iter();
    assert!(
        warned
            .into_iter()
            .any(|w| w.as_str().unwrap().contains("was used")),
        "{v}"
    );
    for extra in [
        &["--contact-point", "piecewise", "--range-from", "fitted"][..],
        &["--initial", "contact_offset=2e-6", "--range-from", "fitted"][..],
    ] {
        let (code, v, err) = fit(&steep, extra);
        assert!(code == 0 || code == 3, "{extra:?}: {code} {err}");
        let e = &v["parameters"]["E"];
        let (value, se) = (num(&e["value"]), num(&e["std_error"]));
        assert!((value - E).abs() < 4.0 * se, "{extra:?}: E {value} ± {se}");
    }
}
