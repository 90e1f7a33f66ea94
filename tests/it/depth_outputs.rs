//! The depth profile (`--depth-profile N`, issue 28) in a map batch's tables and in the fit's
//! figure: `map.csv` and the summary gain five columns per window after their own, and
//! `--plot` a panel of E against depth whose markers sit where the report's windows say.

use std::path::Path;

use serde_json::Value;

use crate::common::{adhfit_in, num, shipped};
use crate::heatmap::texts;
use crate::tips::spot3;

const MAP: &str = "data/jpk/fmt-jpk-fd_map2x2_extracted.jpk-force-map";

/// A CSV file's header and rows.
fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = (r.records())
        .map(|x| x.unwrap().iter().map(str::to_string).collect())
        .collect();
    (header, rows)
}

/// `adhfit fit --batch MAP --radius 10e-6 --poisson 0.5 --free E` with `extra`, writing the
/// map's files, the summary and the JSON rows into `dir`: (map.csv, summary, rows).
fn batch(dir: &Path, extra: &[&str]) -> (Vec<Vec<String>>, Vec<Vec<String>>, Value) {
    let (plots, summary, rows) = (dir.join("map"), dir.join("s.csv"), dir.join("rows.json"));
    let mut c = adhfit_in(&shipped(""));
    c.args([
        "fit",
        "--batch",
        MAP,
        "--radius",
        "10e-6",
        "--poisson",
        "0.5",
        "--free",
        "E",
    ])
    .args(["--quiet", "--accept-poor", "--map-plot"])
    .arg(&plots)
    .arg("--summary")
    .arg(&summary)
    .arg("--output")
    .arg(&rows)
    .args(extra);
    c.assert().success();
    let (h, mut m) = table(&plots.join("map.csv"));
    let (sh, mut s) = table(&summary);
    m.insert(0, h);
    s.insert(0, sh);
    let v = serde_json::from_str(&std::fs::read_to_string(rows).unwrap()).unwrap();
    (m, s, v)
}

/// With `--depth-profile 3`, `map.csv` and the summary keep every column of before, in place
/// and with the same cells (the summary's warnings apart, where the profile's own is added),
/// and append per window k `depth_k_from_m`, `depth_k_to_m`,
/// `depth_k_E`, `depth_k_E_std_error`, `depth_k_points`, whose cells are each curve's
/// report's windows (the same numbers, to the last digit written).
#[test]
fn map_tables_append_the_windows_after_their_columns() {
    let dir = tempfile::tempdir().unwrap();
    let (plain, plain_summary, _) = batch(&dir.path().join("a"), &[]);
    let (map, summary, rows) = batch(&dir.path().join("b"), &["--depth-profile", "3"]);
    let names: Vec<String> = (1..=3)
        .flat_map(|k| {
            ["from_m", "to_m", "E", "E_std_error", "points"].map(|c| format!("depth_{k}_{c}"))
        })
        .collect();
    for (with, without) in [(&map, &plain), (&summary, &plain_summary)] {
        let n = without[0].len();
        assert_eq!(
            with[0][..n],
            without[0][..],
            "the columns of before, in place"
        );
        assert_eq!(with[0][n..], names[..]);
        assert_eq!(with.len(), without.len());
        for (i, (a, b)) in with.iter().zip(without).enumerate().skip(1) {
            // The same fit, the same cells, but the warnings: the profile adds its own.
            for (j, name) in without[0].iter().enumerate() {
                if name != "warnings" {
                    assert_eq!(a[j], b[j], "row {i} {name}");
                }
            }
            let windows = rows[i - 1]["report"]["experiments"][0]["depth_profile"]
                .as_array()
                .unwrap();
            assert_eq!(windows.len(), 3);
            for (k, w) in windows.iter().enumerate() {
                let cells = &a[n + 5 * k..n + 5 * k + 5];
                for (cell, key) in cells.iter().zip(["from_m", "to_m", "E", "E_std_error"]) {
                    let got: f64 = cell.parse().unwrap();
                    assert_eq!(got.to_bits(), num(&w[key]).to_bits(), "row {i} {key}");
                }
                assert_eq!(cells[4], w["points"].to_string(), "row {i} points");
            }
        }
    }
}

/// The filled window markers of a figure: the centres of the filled circles of radius 4 in
/// the panel's blue that sit on an error bar's own circle (the legend's sample sits on none).
fn markers(svg: &str) -> Vec<(f64, f64)> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let circles: Vec<(f64, f64, bool)> = (doc.descendants())
        .filter(|n| n.has_tag_name("circle") && n.attribute("r") == Some("4"))
        .map(|n| {
            let at = |a: &str| n.attribute(a).unwrap().parse::<f64>().unwrap();
            (at("cx"), at("cy"), n.attribute("fill") == Some("#285AC8"))
        })
        .collect();
    (circles.iter())
        .filter(|c| c.2)
        .filter(|c| circles.iter().any(|o| !o.2 && o.0 == c.0 && o.1 == c.1))
        .map(|c| (c.0, c.1))
        .collect()
}

/// `--plot` with `--depth-profile 5` adds a 320-px panel under the curve's three: its title,
/// its E axis in kPa, the whole fit's E in the legend, and a marker per window at an affine
/// image of (mid-depth, E) of the report's windows (within 1.5 px, the SVG's rounding to
/// whole pixels), shallowest left; without the flag the figure has no such panel.
#[test]
fn the_figure_shows_e_against_depth_where_the_report_puts_it() {
    let dir = tempfile::tempdir().unwrap();
    let (svg, plain) = (dir.path().join("fit.svg"), dir.path().join("plain.svg"));
    let plot = |extra: &[&str], svg: &Path| {
        let mut args = vec!["--radius", "10e-6", "--plot", svg.to_str().unwrap()];
        args.extend(extra);
        let (code, v, err) = spot3(&args);
        assert_eq!(code, Some(0), "{err}");
        v
    };
    let v = plot(&["--depth-profile", "5"], &svg);
    plot(&[], &plain);
    let text = std::fs::read_to_string(&svg).unwrap();
    let plain = std::fs::read_to_string(&plain).unwrap();
    let height = |s: &str| {
        let doc = roxmltree::Document::parse(s).unwrap();
        doc.root_element().attribute("height").unwrap().to_string()
    };
    assert_eq!(
        (height(&plain), height(&text)),
        ("900".into(), "1220".into())
    );
    let e = num(&v["parameters"]["E"]["value"]);
    let t: Vec<String> = texts(&text).iter().map(|s| s.trim().to_string()).collect();
    for want in [
        "modulus against depth".to_string(),
        "E [kPa]".to_string(),
        format!("whole fit: E = {:.2} kPa", e / 1e3),
    ] {
        assert!(t.contains(&want), "{want}: {t:?}");
    }
    assert!(!texts(&plain)
        .iter()
        .any(|s| s.trim() == "modulus against depth"));
    let windows = v["experiments"][0]["depth_profile"].as_array().unwrap();
    let want: Vec<(f64, f64)> = (windows.iter())
        .map(|w| (0.5 * (num(&w["from_m"]) + num(&w["to_m"])), num(&w["E"])))
        .collect();
    let got = markers(&text);
    assert_eq!(got.len(), want.len(), "{got:?}");
    // The affine map through the first and last markers places the others.
    let (a, b) = (0, want.len() - 1);
    let sx = (got[b].0 - got[a].0) / (want[b].0 - want[a].0);
    let sy = (got[b].1 - got[a].1) / (want[b].1 - want[a].1);
    assert!(sx > 0.0 && sy < 0.0, "depth rightwards, E upwards");
    for (g, w) in got.iter().zip(&want) {
        let x = got[a].0 + sx * (w.0 - want[a].0);
        let y = got[a].1 + sy * (w.1 - want[a].1);
        assert!(
            (g.0 - x).abs() < 1.5 && (g.1 - y).abs() < 1.5,
            "{g:?} against ({x}, {y})"
        );
    }
}
