//! A map batch on the shipped JPK force map (3 curves of a 25 × 25 grid, sparse curve numbers):
//! `map.csv` holds a row per curve with the positions and grid indices afmformats reads (the
//! expected JSON, an independent reader), the summary gains them too, and one heat map per
//! quantity is drawn with a cell per curve, coloured by the fitted value (checked on the
//! structure and on pixels rendered by resvg).

use std::path::Path;

use adhfit::plot::viridis;
use serde_json::Value;

use crate::heatmap::{assert_pixel, cells_of, render, texts};

const MAP: &str = "data/jpk/fmt-jpk-fd_map-data-reference-points.jpk-force-map";

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn map_batch_writes_map_csv_and_one_heat_map_per_quantity() {
    let dir = tempfile::tempdir().unwrap();
    let (plots, summary) = (dir.path().join("plots"), dir.path().join("summary.csv"));
    let out = assert_cmd::Command::cargo_bin("adhfit")
        .unwrap()
        .current_dir(root())
        .args(["fit", MAP, "--batch", "--quiet"])
        .args(["--scenario", "data/scenarios/cellhesion_map.toml"])
        .args(["--free", "E_star", "--baseline-slope", "--retract-offset"])
        .arg("--map-plot")
        .arg(&plots)
        .arg("--summary")
        .arg(&summary)
        .output()
        .unwrap();
    // Every fit ran (0 good, 3 poor: these curves misfit a Hertz–DMT law beyond their noise).
    assert!(matches!(out.status.code(), Some(0 | 3)), "{out:?}");
    let want: Value = serde_json::from_str(
        &std::fs::read_to_string(root().join(format!("{MAP}.expected.json"))).unwrap(),
    )
    .unwrap();
    let curves = want["curves"].as_array().unwrap();
    // map.csv: a row per curve, in the file's order, at afmformats' positions and grid cells.
    let mut r = csv::Reader::from_path(plots.join("map.csv")).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    for col in [
        "index",
        "x_m",
        "y_m",
        "ix",
        "iy",
        "status",
        "E_star",
        "E_star_std_error",
        "contact_point_m",
        "baseline_n",
        "rms_n",
        "r2",
    ] {
        assert!(header.iter().any(|h| h == col), "{col}: {header:?}");
    }
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), curves.len());
    let mut e_star = Vec::new();
    for (i, (row, w)) in rows.iter().zip(curves).enumerate() {
        assert_eq!(row[col("index")], i.to_string());
        let num = |c: &str| row[col(c)].parse::<f64>().unwrap();
        assert_eq!(
            num("x_m").to_bits(),
            w["position_x"].as_f64().unwrap().to_bits()
        );
        assert_eq!(
            num("y_m").to_bits(),
            w["position_y"].as_f64().unwrap().to_bits()
        );
        assert_eq!(row[col("ix")], w["grid_index_x"].to_string());
        assert_eq!(row[col("iy")], w["grid_index_y"].to_string());
        assert_eq!(&row[col("status")], "converged", "{row:?}");
        e_star.push(num("E_star"));
        // The quality rating, 0–10 to one decimal, and the model of the fit.
        let q = num("quality");
        assert!(
            (0.0..=10.0).contains(&q) && (10.0 * q).fract() == 0.0,
            "{q}"
        );
        assert_eq!(&row[col("model")], "AD2");
    }
    // The summary CSV carries the same places.
    let mut s = csv::Reader::from_path(&summary).unwrap();
    let sh: Vec<String> = s.headers().unwrap().iter().map(String::from).collect();
    for c in [
        "index",
        "x_m",
        "y_m",
        "ix",
        "iy",
        "contact_point_m",
        "baseline_n",
        "quality",
        "model",
    ] {
        assert!(sh.iter().any(|h| h == c), "{c}: {sh:?}");
    }
    assert_eq!(s.records().count(), curves.len());
    // One name per column: every column of map.csv is named the same in the summary.
    for c in &header {
        assert!(
            sh.contains(c),
            "map.csv's {c} is not a column of the summary: {sh:?}"
        );
    }
    // One heat map per quantity: a cell per curve, none failed, titled, and the cells of the
    // lowest and highest E* rendered in the colour map's end colours.
    for q in [
        "E_star",
        "contact_point",
        "pull_off_force",
        "max_indentation",
        "r2",
        "rms_over_noise",
        "quality",
    ] {
        let svg = std::fs::read_to_string(plots.join(format!("{q}.svg"))).unwrap();
        let cells = cells_of(&svg);
        assert_eq!(cells.len(), curves.len(), "{q}");
        assert!(cells.iter().all(|c| !c.failed), "{q}");
        assert!(texts(&svg).iter().any(|t| t == q), "{q}: title");
    }
    let svg = std::fs::read_to_string(plots.join("E_star.svg")).unwrap();
    let cells = cells_of(&svg);
    let pixels = render(&svg);
    let lo = (0..3)
        .min_by(|&a, &b| e_star[a].total_cmp(&e_star[b]))
        .unwrap();
    let hi = (0..3)
        .max_by(|&a, &b| e_star[a].total_cmp(&e_star[b]))
        .unwrap();
    // Beside the centre: a poor fit's cell carries a dot there.
    let aside = |c: &crate::heatmap::Cell| (c.centre().0 + 0.4 * c.w, c.centre().1);
    assert_pixel(&pixels, aside(&cells[lo]), viridis(0.0), 2, "lowest E*");
    assert_pixel(&pixels, aside(&cells[hi]), viridis(1.0), 2, "highest E*");
}

/// `--map-plot` on curves without positions writes `map.csv` and says why there is no map;
/// the flag belongs to `--batch`.
#[test]
fn map_plot_needs_positions_and_batch() {
    let dir = tempfile::tempdir().unwrap();
    let run = |extra: &[&str]| {
        assert_cmd::Command::cargo_bin("adhfit")
            .unwrap()
            .current_dir(root())
            .args(["fit", "data/curves/silica_2uN.csv"])
            .args([
                "--scenario",
                "data/scenarios/paper_silica.toml",
                "--free",
                "E_star",
            ])
            .arg("--map-plot")
            .arg(dir.path().join("p"))
            .args(extra)
            .output()
            .unwrap()
    };
    let out = run(&[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--map-plot belongs to --batch"));
    let out = run(&["--batch", "--quiet"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no curve has a position"), "{err}");
    assert!(dir.path().join("p/map.csv").exists());
}

/// `--map-scale log` draws the heat maps of positive quantities on a log scale (the contact
/// point, which can be ≤ 0, stays linear and says so where it is), and every map marks the
/// curves by their verdict: poor ones dotted, failed ones grey, with a legend entry each.
#[test]
fn map_scale_log_and_verdict_marks() {
    let dir = tempfile::tempdir().unwrap();
    let (plots, summary) = (dir.path().join("plots"), dir.path().join("s.csv"));
    let out = assert_cmd::Command::cargo_bin("adhfit")
        .unwrap()
        .current_dir(root())
        .args([
            "fit", MAP, "--batch", "--quiet", "--radius", "5e-6", "--free", "E",
        ])
        .args(["--map-scale", "log", "--map-plot"])
        .arg(&plots)
        .arg("--summary")
        .arg(&summary)
        .output()
        .unwrap();
    let mut s = csv::Reader::from_path(&summary).unwrap();
    let h: Vec<String> = s.headers().unwrap().iter().map(String::from).collect();
    let rows: Vec<csv::StringRecord> = s.records().map(Result::unwrap).collect();
    let column = |name: &str| -> Vec<String> {
        let i = h.iter().position(|c| c == name).unwrap();
        rows.iter().map(|r| r[i].to_string()).collect()
    };
    let verdicts = column("verdict");
    assert_eq!(verdicts.len(), 3);
    // The batch exits with its worst verdict (failed 1, poor 3, good 0).
    let worst = if verdicts.iter().any(|v| v == "failed") {
        1
    } else if verdicts.iter().any(|v| v == "poor") {
        3
    } else {
        0
    };
    assert_eq!(out.status.code(), Some(worst), "{verdicts:?} {out:?}");
    let svg = std::fs::read_to_string(plots.join("E.svg")).unwrap();
    let t = texts(&svg);
    assert!(
        t.iter()
            .any(|s| s.starts_with("E (") && s.ends_with(", log scale)")),
        "{t:?}"
    );
    let poor = verdicts.iter().filter(|v| *v == "poor").count();
    let failed = verdicts.iter().filter(|v| *v == "failed").count();
    assert!(t.contains(&format!("poor: {poor} of 3")), "{t:?}");
    assert!(t.contains(&format!("failed: {failed} of 3")), "{t:?}");
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let classes: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect"))
        .filter_map(|n| n.attribute("class"))
        .filter(|c| c.starts_with("cell"))
        .collect();
    for (v, c) in verdicts.iter().zip(&classes) {
        let want = match v.as_str() {
            "poor" => "cell poor",
            "failed" => "cell failed",
            _ => "cell",
        };
        assert_eq!(*c, want, "{verdicts:?} {classes:?}");
    }
    // The contact point may be negative: its map is linear, and says why.
    let svg = std::fs::read_to_string(plots.join("contact_point.svg")).unwrap();
    let t = texts(&svg);
    let log = t.iter().any(|s| s.ends_with("log scale)"));
    let note = t.iter().any(|s| s.contains("linear scale"));
    let positive = (column("contact_point_m").iter())
        .filter(|v| !v.is_empty())
        .all(|v| v.parse::<f64>().unwrap() > 0.0);
    assert_eq!((log, note), (positive, !positive), "{t:?}");
    // --map-scale belongs to --map-plot.
    assert_cmd::Command::cargo_bin("adhfit")
        .unwrap()
        .current_dir(root())
        .args([
            "fit",
            MAP,
            "--batch",
            "--radius",
            "5e-6",
            "--free",
            "E",
            "--map-scale",
            "log",
        ])
        .assert()
        .code(2);
}
