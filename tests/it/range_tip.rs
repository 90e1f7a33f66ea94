//! Issue 28's fit settings on a real curve (JPK spot3-0192, nanite's test file): the maximum
//! indentation of the approach, the retract's apart.

use assert_cmd::Command;
use serde_json::Value;

use crate::common::{json_run, num, shipped};
use adhfit::io::read_curve;

const SPOT3: &str = "data/jpk/fmt-jpk-fd_spot3-0192.jpk-force";

/// `adhfit fit SPOT3 --radius 10e-6 --model hertz --free E --json` with `extra`: (exit
/// code, JSON report or `Null`, stderr).
pub(crate) fn spot3(extra: &[&str]) -> (Option<i32>, Value, String) {
    let args = [
        "fit", SPOT3, "--radius", "10e-6", "--model", "hertz", "--free", "E", "--json",
    ];
    json_run(args.iter().chain(extra))
}

/// The deepest indentation [m] of tip positions `tips` past the contact point `cp` [m, tip
/// position], for tip positions that fall into the sample at `sign` = −1.
fn deepest(tips: impl Iterator<Item = f64>, cp: f64, sign: f64) -> f64 {
    tips.map(|t| (t - cp) / sign)
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn the_maximum_indentation_is_the_approachs_and_the_retracts_is_reported_apart() {
    let curve = read_curve(&shipped(SPOT3)).unwrap();
    let sign = curve.tip_sign.unwrap_or(-1.0);
    let tips: Vec<f64> = curve.h.iter().map(|&h| curve.tip_position(h)).collect();
    let (approach, retract) = tips.split_at(curve.retract_start);
    for (segment, fitted_retract) in [("approach", false), ("both", true)] {
        let (code, v, err) = spot3(&["--segment", segment]);
        assert_eq!(code, Some(0), "{segment}: {err}");
        let n = &v["nuisance"][SPOT3];
        let cp = num(&n["contact_point"]["tip_position_m"]);
        let want = deepest(approach.iter().copied(), cp, sign);
        let got = num(&n["max_indentation_m"]);
        assert!(
            (got - want).abs() < 1e-15,
            "{segment}: {got:e} against {want:e}"
        );
        let r = &n["max_indentation_retract_m"];
        if fitted_retract {
            let want_r = deepest(retract.iter().copied(), cp, sign);
            assert!(
                (num(r) - want_r).abs() < 1e-15,
                "{segment}: {r} against {want_r:e}"
            );
            // On this curve the retract's tip position reaches 6.6 nm deeper (the deflection
            // F/k at the turning point differs): the reason they are reported apart.
            assert!(
                (num(r) - got - 6.6e-9).abs() < 0.1e-9,
                "{r} against {got:e}"
            );
        } else {
            assert!(r.is_null(), "approach-only fit: {r}");
        }
    }
}

/// `--range LO:HI` in absolute tip positions against nanite 4.2.3's `range_type =
/// "absolute"` fit of the same ranges (`scripts/nanite_range_reference.py`): the same points,
/// and E equal to the minimum of nanite's sum of squares on them to 1e-3 (lmfit's own stop is
/// within 1e-4 of it here).
#[test]
fn a_range_of_tip_positions_fits_nanites_points_at_nanites_minimum() {
    let path = shipped(&format!("{SPOT3}.nanite-range.json"));
    let reference: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let ranges = reference["ranges"].as_array().unwrap();
    assert_eq!(ranges.len(), 2);
    for r in ranges {
        let (lo, hi) = (num(&r["range_m"][0]), num(&r["range_m"][1]));
        let (code, v, err) = spot3(&["--range", &format!("{lo:e}:{hi:e}")]);
        assert_eq!(code, Some(0), "{lo:e}:{hi:e}: {err}");
        assert_eq!(v["experiments"][0]["points"], r["points"], "{lo:e}:{hi:e}");
        let e = num(&v["parameters"]["E"]["value"]);
        let best = num(&r["minimum_youngs_modulus_pa"]);
        assert!(
            (e / best - 1.0).abs() < 1e-3,
            "{lo:e}:{hi:e}: E {e} against {best}"
        );
        let nanite = num(&r["youngs_modulus_pa"]);
        assert!(
            (nanite / best - 1.0).abs() < 1e-3,
            "nanite {nanite} against {best}"
        );
        let cp = num(&v["nuisance"][SPOT3]["contact_point"]["tip_position_m"]);
        let want = num(&r["minimum_contact_point_m"]);
        assert!(
            (cp - want).abs() < 1e-9,
            "{lo:e}:{hi:e}: cp {cp:e} against {want:e}"
        );
    }
}

/// With `--range-from fitted` the range is relative to the fitted contact point (nanite's
/// "relative cp"): the kept points are those within the range of the reported contact point,
/// which is a fixed point of the refits.
#[test]
fn a_range_from_the_fitted_contact_point_keeps_the_points_around_it() {
    let (lo, hi) = (-0.1e-6, 0.15e-6);
    let (code, v, err) = spot3(&["--range", "-0.1e-6:0.15e-6", "--range-from", "fitted"]);
    assert_eq!(code, Some(0), "{err}");
    let cp = &v["nuisance"][SPOT3]["contact_point"];
    assert_eq!(cp["range_from"], "fitted");
    let at = num(&cp["tip_position_m"]);
    let curve = read_curve(&shipped(SPOT3)).unwrap();
    let (approach, _) = curve.approach();
    let inside = (approach.iter())
        .map(|&h| curve.tip_position(h) - at)
        .filter(|x| (lo..=hi).contains(x))
        .count();
    let points = v["experiments"][0]["points"].as_u64().unwrap() as usize;
    // The range was chosen from the contact point of the last but one fit; the last moved
    // it by less than a point's spacing (about 2 nm here), at most a point at each end.
    assert!(
        points.abs_diff(inside) <= 2,
        "{points} points, {inside} around {at:e}"
    );
}

#[test]
fn bad_ranges_exit_2_naming_the_flag() {
    for (range, says) in [
        ("2e-6:1e-6", "LO < HI"),
        ("1e-6:1e-6", "LO < HI"),
        ("nan:1e-6", "not a number"),
        ("1e-6", "not LO:HI"),
        ("1e-3:2e-3", "keeps 0 of its 4000 points"),
    ] {
        let (code, _, err) = spot3(&["--range", range]);
        assert_eq!(code, Some(2), "{range}: {err}");
        assert!(
            err.contains("--range") && err.contains(says),
            "{range}: {err}"
        );
    }
}

/// The experiment file's `range_m = [LO, HI]` is `--range`: absolute tip positions, from the
/// contact point where the entry gives `range_from`; an inverted one is refused naming the
/// file's key.
#[test]
fn an_experiment_files_range_m_is_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let run = |keys: &str| {
        let toml = dir.path().join("exp.toml");
        let text = format!(
            "model = \"hertz\"\nfree = [\"E\"]\n[[curve]]\nfile = {:?}\nsegment = \
             \"approach\"\n{keys}\n",
            shipped(SPOT3).display().to_string()
        );
        std::fs::write(&toml, text).unwrap();
        let out = Command::cargo_bin("adhfit")
            .unwrap()
            .args(["fit", "--radius", "10e-6", "--json", "--experiment"])
            .arg(&toml)
            .output()
            .unwrap();
        let v: Value = serde_json::from_slice(&out.stdout).unwrap_or(Value::Null);
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        (out.status.code(), v, err)
    };
    let e = |v: &Value| num(&v["parameters"]["E"]["value"]);
    for (keys, flags) in [
        (
            "range_m = [17.95e-6, 18.2e-6]",
            vec!["--range", "17.95e-6:18.2e-6"],
        ),
        (
            "range_m = [-0.1e-6, 0.15e-6]\nrange_from = \"fitted\"",
            vec!["--range", "-0.1e-6:0.15e-6", "--range-from", "fitted"],
        ),
    ] {
        let (code, file, err) = run(keys);
        assert_eq!(code, Some(0), "{keys}: {err}");
        let (code, flag, err) = spot3(&flags);
        assert_eq!(code, Some(0), "{flags:?}: {err}");
        assert_eq!(
            file["experiments"][0]["points"],
            flag["experiments"][0]["points"]
        );
        assert!((e(&file) / e(&flag) - 1.0).abs() < 1e-12, "{keys}");
    }
    let (code, _, err) = run("range_m = [18.2e-6, 17.95e-6]");
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("range_m") && err.contains("LO < HI"), "{err}");
}
