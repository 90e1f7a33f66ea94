//! Height smoothing (`--smooth-height`, issue 28) against nanite 4.2.3's `smooth_height` on
//! spot3-0192 (`scripts/nanite_smooth_reference.py`): the smoothed tip positions bit for bit,
//! the windows, and the fit of the smoothed approach.

use serde_json::Value;

use crate::common::{num, shipped};
use crate::tips::spot3;

const SPOT3: &str = "data/jpk/fmt-jpk-fd_spot3-0192.jpk-force";

/// The tip positions (−x of the `--curves` table, whose x is the overlap h = −tip) of
/// `adhfit fit SPOT3 --radius 10e-6 --poisson 0.5 --free E --json` with `extra`, and its
/// report.
fn fitted_tips(extra: &[&str]) -> (Vec<f64>, Value) {
    let dir = tempfile::tempdir().unwrap();
    let table = dir.path().join("points.csv");
    let path = table.to_str().unwrap();
    let mut args = vec!["--radius", "10e-6", "--curves", path];
    args.extend(extra);
    let (code, v, err) = spot3(&args);
    assert_eq!(code, Some(0), "{err}");
    let text = std::fs::read_to_string(&table).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let x = header.iter().position(|&c| c == "x").unwrap();
    let tips = lines
        .map(|l| -l.split(',').nth(x).unwrap().parse::<f64>().unwrap())
        .collect();
    (tips, v)
}

/// Every smoothed tip position of both segments is nanite's to the last bit (the median
/// picks data values and the spreading of equal neighbours is the same arithmetic in the same
/// order), the windows are nanite's (15 on the approach; the retract's doubled to 31), and the
/// fit of the smoothed approach gives nanite's E within 1e-3 (lmfit's default stop) and its
/// contact point within 0.1 nm. Unsmoothed, the same 1443 points differ from nanite's
/// smoothed ones that nanite's smoothing moved.
#[test]
fn the_smoothed_height_is_nanites() {
    let path = shipped(&format!("{SPOT3}.nanite-smooth.json"));
    let reference: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let want: Vec<f64> = (reference["smoothed_tip_position_m"].as_array().unwrap())
        .iter()
        .map(num)
        .collect();
    let (tips, v) = fitted_tips(&["--smooth-height"]);
    assert_eq!(tips.len(), want.len());
    for (i, (a, b)) in tips.iter().zip(&want).enumerate() {
        assert_eq!(
            a.to_bits(),
            b.to_bits(),
            "point {i}: {a:e} against nanite's {b:e}"
        );
    }
    let n = &v["nuisance"][SPOT3];
    assert_eq!(
        n["smooth_height"]["approach_window"],
        reference["approach_window"]
    );
    assert_eq!(
        n["smooth_height"]["retract_window"],
        reference["retract_window"]
    );
    let fit = &reference["fit"];
    let e = num(&v["parameters"]["E"]["value"]);
    let nanite = num(&fit["youngs_modulus_pa"]);
    assert!((e / nanite - 1.0).abs() < 1e-3, "E {e} against {nanite}");
    let cp = num(&n["contact_point"]["tip_position_m"]);
    let want_cp = num(&fit["contact_point_m"]);
    assert!(
        (cp - want_cp).abs() < 1e-10,
        "cp {cp:e} against {want_cp:e}"
    );
    let (raw, plain) = fitted_tips(&[]);
    let moved = raw.iter().zip(&want).filter(|(a, b)| a != b).count();
    assert_eq!(moved as u64, reference["changed_points"].as_u64().unwrap());
    assert!(plain["nuisance"][SPOT3].get("smooth_height").is_none());
}
