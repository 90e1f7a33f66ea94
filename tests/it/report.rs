//! The HTML report (`fit --report DIR`): one self-contained file, checked as a file (no
//! resource from a network, `map.csv` beside it) and in a real browser (headless Chromium over
//! the DevTools protocol, `browser.rs`): the report of a synthetic 32 × 32 disc map with one
//! curve whose deflection channel is cut short (a real read failure) shows a cell per curve,
//! the values of map.csv (read here with the csv crate) for the curves clicked, the reason of
//! the failed one, a filter that hides what it should, and a screenshot that is not blank; the
//! reports of the shipped JPK map and of a 128 × 128 QI-like map open; bad `--report`
//! directories are refused before any fit. The browser parts skip without a browser unless
//! `ADHFIT_REQUIRE_BROWSER=1`.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use assert_cmd::Command;
use predicates::prelude::*;
use serde_json::Value;

use crate::browser::Browser;
use crate::common::{adhfit_in, shipped};
use crate::info_convert::rewrite;

/// The curve whose approach deflection is cut short in the synthetic map (cell 21, 5).
const BROKEN: usize = 5 * 32 + 21;

/// Writes a synthetic `side` × `side` map of Hertz-like curves (`points` per segment) whose
/// modulus E* is 2 kPa in a centred disc and 20 kPa outside (`synth --pattern disc`).
fn synth_map(dir: &Path, side: usize, points: usize) -> PathBuf {
    let out = dir.join(format!("disc{side}.jpk-force-map"));
    adhfit_in(dir)
        .arg("synth")
        .arg(shipped("data/scenarios/afm_soft_sample.toml"))
        .args(["--max-load", "2e-9", "--noise", "2e-11", "--points"])
        .arg(points.to_string())
        .args([
            "--map",
            &format!("{side}x{side}"),
            "--vary",
            "E_star=2e3..2e4",
        ])
        .args(["--pattern", "disc", "-o"])
        .arg(&out)
        .assert()
        .success();
    out
}

/// `fit MAP --batch` with a Hertz model of the 5 µm probe and the given outputs.
fn fit_batch(dir: &Path, map: &Path, extra: &[&str]) -> std::process::Output {
    adhfit_in(dir)
        .arg("fit")
        .arg(map)
        .args(["--batch", "--quiet", "--radius", "5e-6", "--free", "E_star"])
        .args(["--model", "hertz", "--jobs", "2"])
        .args(extra)
        .output()
        .unwrap()
}

/// The report's page data: the JSON in its `adhfit-data` script.
fn page_data(html: &str) -> Value {
    let open = "<script type=\"application/json\" id=\"adhfit-data\">";
    let start = html.find(open).expect("the data script") + open.len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).unwrap()
}

/// Asserts that `html` loads nothing from elsewhere: no `src` or `href` that is a URL with a
/// scheme, no external script or style sheet.
fn assert_self_contained(html: &str) {
    let lower = html.to_lowercase();
    for attr in ["src=", "href="] {
        for (k, _) in lower.match_indices(attr) {
            let value = lower[k + attr.len()..].trim_start_matches(['"', '\'']);
            assert!(
                !value.starts_with("http:")
                    && !value.starts_with("https:")
                    && !value.starts_with("//"),
                "an outside resource: {}",
                &html[k..(k + 80).min(html.len())]
            );
        }
    }
    assert!(!lower.contains("<link"), "a linked resource");
    assert!(
        !lower.contains("http://") && !lower.contains("https://"),
        "a URL in the page"
    );
}

/// A value as the page writes it ("21.077 kPa", "-6.2043 nm", "9.2") in SI units: the
/// number times its prefix; `unit` is the SI unit the text must end with.
fn si(text: &str, unit: &str) -> f64 {
    let text = text.trim().trim_start_matches("± ");
    let (num, rest) = text.split_once(' ').unwrap_or((text, ""));
    let prefix = rest
        .strip_suffix(unit)
        .unwrap_or_else(|| panic!("{text}: not in {unit}"));
    let factor = match prefix {
        "" => 1.0,
        "f" => 1e-15,
        "p" => 1e-12,
        "n" => 1e-9,
        "µ" => 1e-6,
        "m" => 1e-3,
        "k" => 1e3,
        "M" => 1e6,
        "G" => 1e9,
        other => panic!("{text}: prefix {other}"),
    };
    num.replace('−', "-").parse::<f64>().unwrap() * factor
}

/// map.csv as records keyed by column name.
fn map_rows(path: &Path) -> Vec<HashMap<String, String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            header
                .iter()
                .cloned()
                .zip(rec.iter().map(String::from))
                .collect()
        })
        .collect()
}

/// The column of `row` as a number, or None if empty.
fn cell(row: &HashMap<String, String>, col: &str) -> Option<f64> {
    let v = &row[col];
    (!v.is_empty()).then(|| v.parse().unwrap())
}

/// The text of each cell of the shown curve's values table, by the row's quantity name.
fn shown_values(b: &mut Browser) -> HashMap<String, (String, String)> {
    let v = b.eval(
        "JSON.stringify([...document.querySelectorAll('.curve table.values tbody tr')].map(\
         (tr) => [tr.dataset.name, tr.querySelector('.value').textContent, \
         tr.querySelector('.se').textContent]))",
    );
    let rows: Vec<(String, String, String)> = serde_json::from_str(v.as_str().unwrap()).unwrap();
    rows.into_iter().map(|(n, v, e)| (n, (v, e))).collect()
}

/// Clicks the map's cell (column, row) where the page says it is drawn; returns the curve
/// the page then shows.
fn click_cell(b: &mut Browser, column: usize, row: usize) -> usize {
    let at = b.eval(&format!(
        "JSON.stringify(adhfitReport.centre(adhfitReport.curveAt({column}, {row})))"
    ));
    let at: Value = serde_json::from_str(at.as_str().unwrap()).unwrap();
    b.click(at["x"].as_f64().unwrap(), at["y"].as_f64().unwrap());
    let shown = b.eval("document.querySelector('.curve').dataset.curve");
    shown.as_str().unwrap().parse().unwrap()
}

/// Clicks the element `selector` at the centre of its box.
fn click_element(b: &mut Browser, selector: &str) {
    let r = b.eval(&format!(
        "(() => {{ const e = document.querySelector('{selector}'); e.scrollIntoView(); \
         const r = e.getBoundingClientRect(); return JSON.stringify([r.x + r.width / 2, r.y + r.height / 2]); }})()"
    ));
    let xy: Vec<f64> = serde_json::from_str(r.as_str().unwrap()).unwrap();
    b.click(xy[0], xy[1]);
}

/// The canvas colour [r, g, b] at the centre of curve `i`'s cell.
fn cell_colour(b: &mut Browser, i: usize) -> Vec<u8> {
    let v = b.eval(&format!(
        "(() => {{ const m = document.getElementById('map'); const r = m.getBoundingClientRect(); \
         const c = adhfitReport.centre({i}); const s = m.width / r.width; \
         const d = m.getContext('2d').getImageData(Math.floor((c.x - r.left) * s), \
         Math.floor((c.y - r.top) * s), 1, 1).data; return JSON.stringify([d[0], d[1], d[2]]); }})()"
    ));
    serde_json::from_str(v.as_str().unwrap()).unwrap()
}

#[test]
fn the_report_of_a_disc_map_shows_each_curve_its_values_and_failures_in_a_browser() {
    let dir = tempfile::tempdir().unwrap();
    let good = synth_map(dir.path(), 32, 200);
    // One curve's approach deflection cut short, as an interrupted copy leaves it: its
    // headers are intact (it keeps its place), its data cannot be read.
    let map = dir.path().join("broken.jpk-force-map");
    let damaged = format!("index/{BROKEN}/segments/0/channels/vDeflection.dat");
    rewrite(&good, &map, |name, bytes| match name == damaged {
        true => Some(bytes[..bytes.len() / 2 + 1].to_vec()),
        false => Some(bytes),
    });
    let report = dir.path().join("report");
    let summary = dir.path().join("summary.csv");
    let out = fit_batch(
        dir.path(),
        &map,
        &["--report", "report", "--summary", "summary.csv"],
    );
    // The broken curve fails the batch (exit 1); every other curve was fitted.
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert_self_contained(&html);
    let data = page_data(&html);
    assert_eq!(data["kind"], "batch");
    let rows = map_rows(&report.join("map.csv"));
    assert_eq!(rows.len(), 1024);
    let failed: Vec<usize> = (0..rows.len())
        .filter(|&i| rows[i]["verdict"] == "failed")
        .collect();
    assert_eq!(failed, vec![BROKEN], "the one failure is the broken curve");
    let reasons = map_rows(&summary)[BROKEN]["reasons"].clone();
    let reasons: Vec<String> = serde_json::from_str(&reasons).unwrap();
    assert!(reasons[0].contains("vDeflection"), "{reasons:?}");

    let Some(mut b) = Browser::launch(1400, 1600) else {
        return;
    };
    let took = b.open(&report.join("index.html"));
    eprintln!(
        "32 x 32 report: {} bytes, drawn in {:.2} s in headless Chromium",
        html.len(),
        took.as_secs_f64()
    );
    assert_eq!(b.eval("adhfitReport.count"), 1024);
    assert_eq!(b.eval("adhfitReport.placed()"), 1024);
    // Three curves: outside the disc, at its centre and on its rim; the values the page shows
    // for each are map.csv's (5 significant digits; errors 2; quality 2).
    for (column, row) in [(3, 28), (16, 16), (9, 14)] {
        let i = click_cell(&mut b, column, row);
        let want = &rows[i];
        assert_eq!(
            (&want["ix"], &want["iy"]),
            (&column.to_string(), &row.to_string())
        );
        let shown = shown_values(&mut b);
        for (name, col, unit) in [
            ("E_star", "E_star", "Pa"),
            ("contact_point", "contact_point_m", "m"),
            ("baseline", "baseline_n", "N"),
            ("rms", "rms_n", "N"),
        ] {
            let v = si(&shown[name].0, unit);
            let w = cell(want, col).unwrap();
            approx::assert_relative_eq!(v, w, max_relative = 1e-4);
        }
        for (name, col, unit) in [
            ("E_star", "E_star_std_error", "Pa"),
            ("contact_point", "contact_point_m_std_error", "m"),
        ] {
            let e = si(&shown[name].1, unit);
            approx::assert_relative_eq!(e, cell(want, col).unwrap(), max_relative = 0.05);
        }
        let q: f64 = shown["quality"].0.parse().unwrap();
        approx::assert_abs_diff_eq!(q, cell(want, "quality").unwrap(), epsilon = 0.051);
        let verdict = b.eval("document.querySelector('.curve .badge').textContent");
        assert_eq!(verdict, want["verdict"].as_str());
        // Its row of map.csv: row i + 1, the link relative.
        assert_eq!(
            b.eval("document.querySelector('.curve .csv-row').dataset.row"),
            (i + 1).to_string()
        );
        assert_eq!(
            b.eval("document.querySelector('.curve .csv-link').getAttribute('href')"),
            "map.csv"
        );
    }
    // The arrow keys move along the grid from the focused map.
    b.eval("document.getElementById('map').focus()");
    b.key("ArrowRight", 39);
    let i = b.eval("adhfitReport.selected()").as_u64().unwrap() as usize;
    assert_eq!(
        (&rows[i]["ix"], &rows[i]["iy"]),
        (&"10".to_string(), &"14".to_string())
    );
    let status = b.eval("document.getElementById('map-status').textContent");
    assert!(
        status.as_str().unwrap().contains("column 10, row 14"),
        "{status}"
    );
    // The failed curve: its verdict and the reason the batch gave.
    let i = click_cell(&mut b, BROKEN % 32, BROKEN / 32);
    assert_eq!(i, BROKEN);
    assert_eq!(
        b.eval("document.querySelector('.curve .badge').textContent"),
        "failed"
    );
    let shown_reasons = b.eval(
        "JSON.stringify([...document.querySelectorAll('.curve .reasons li')].map((li) => li.textContent))",
    );
    let shown_reasons: Vec<String> = serde_json::from_str(shown_reasons.as_str().unwrap()).unwrap();
    assert_eq!(shown_reasons, reasons);
    assert!(b.eval("document.querySelector('.curve .nocurve') !== null") == true);
    // The filter: without failed curves, the broken one is drawn pale and not counted.
    let before = cell_colour(&mut b, BROKEN);
    click_element(&mut b, "#show-failed");
    assert_eq!(
        b.eval("document.getElementById('show-failed').checked"),
        false
    );
    assert_eq!(b.eval("adhfitReport.shownCount()"), 1023);
    assert_eq!(
        b.eval("document.getElementById('shown').dataset.shown"),
        "1023"
    );
    assert_eq!(cell_colour(&mut b, BROKEN), vec![0xec, 0xec, 0xee]);
    assert_ne!(before, vec![0xec, 0xec, 0xee]);
    // A quality range: the curves map.csv rates at least 9 (a curve without a rating counts 0).
    b.eval(
        "(() => { const q = document.getElementById('quality-min'); q.value = '9'; \
         q.dispatchEvent(new Event('input')); })()",
    );
    let want = (rows.iter())
        .filter(|r| r["verdict"] != "failed" && cell(r, "quality").unwrap_or(0.0) >= 9.0)
        .count();
    assert!(want > 100 && want < 1023, "{want} curves rated 9 or more");
    assert_eq!(
        b.eval("adhfitReport.shownCount()").as_u64(),
        Some(want as u64)
    );
    let hist = b.eval("document.getElementById('histogram-summary').textContent");
    assert!(
        hist.as_str()
            .unwrap()
            .starts_with(&format!("{want} values of E_star")),
        "{hist}"
    );
    // A hidden curve's cell is pale; a shown one keeps its viridis colour.
    let hidden = (0..rows.len())
        .find(|&i| rows[i]["verdict"] != "failed" && cell(&rows[i], "quality").unwrap() < 9.0)
        .unwrap();
    assert_eq!(cell_colour(&mut b, hidden), vec![0xec, 0xec, 0xee]);
    // A screenshot of the page: many colours and a spread of brightness, not a blank page.
    click_element(&mut b, "#filter-reset");
    assert_eq!(b.eval("adhfitReport.shownCount()"), 1024);
    b.eval("window.scrollTo(0, 0)");
    let (w, h, rgba) = b.screenshot();
    assert_eq!((w, h), (1400, 1600));
    let lum: Vec<f64> = rgba
        .chunks(4)
        .map(|p| 0.2126 * f64::from(p[0]) + 0.7152 * f64::from(p[1]) + 0.0722 * f64::from(p[2]))
        .collect();
    let mean = lum.iter().sum::<f64>() / lum.len() as f64;
    let sd = (lum.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / lum.len() as f64).sqrt();
    let colours: std::collections::HashSet<&[u8]> = rgba.chunks(4).collect();
    assert!(
        sd > 20.0 && colours.len() > 500,
        "sd {sd:.1}, {} colours",
        colours.len()
    );
}

#[test]
fn the_reports_of_the_jpk_map_and_a_128_by_128_map_open() {
    let dir = tempfile::tempdir().unwrap();
    // The shipped JPK map: 3 curves of a 25 × 25 grid (the map test's fit).
    let jpk = dir.path().join("jpk");
    let out = adhfit_in(&shipped(""))
        .args([
            "fit",
            "data/jpk/fmt-jpk-fd_map-data-reference-points.jpk-force-map",
        ])
        .args([
            "--batch",
            "--quiet",
            "--scenario",
            "data/scenarios/cellhesion_map.toml",
        ])
        .args([
            "--free",
            "E_star",
            "--baseline-slope",
            "--retract-offset",
            "--report",
        ])
        .arg(&jpk)
        .output()
        .unwrap();
    assert!(matches!(out.status.code(), Some(0 | 3)), "{out:?}");
    let jpk_html = std::fs::read_to_string(jpk.join("index.html")).unwrap();
    assert_self_contained(&jpk_html);
    let grid = &page_data(&jpk_html)["grid"];
    assert_eq!(
        (grid["nx"].as_u64(), grid["ny"].as_u64()),
        (Some(25), Some(25))
    );
    // A 128 × 128 map of 400-point curves.
    let big = synth_map(dir.path(), 128, 200);
    let out = fit_batch(dir.path(), &big, &["--report", "big"]);
    assert!(matches!(out.status.code(), Some(0 | 3)), "{out:?}");
    let big_html = dir.path().join("big/index.html");
    let bytes = std::fs::metadata(&big_html).unwrap().len();
    let Some(mut b) = Browser::launch(1400, 1600) else {
        return;
    };
    let took = b.open(&jpk.join("index.html"));
    eprintln!(
        "JPK map report: {} bytes, drawn in {:.2} s",
        jpk_html.len(),
        took.as_secs_f64()
    );
    assert_eq!(b.eval("adhfitReport.placed()"), 3);
    let took = b.open(&big_html);
    eprintln!(
        "128 x 128 report: {bytes} bytes, drawn in {:.2} s",
        took.as_secs_f64()
    );
    assert_eq!(b.eval("adhfitReport.placed()"), 16384);
    // The zoom and residual panels, and the whole curve where the zoom leaves some out.
    let panels = b.eval("document.querySelectorAll('.curve canvas').length");
    assert!(panels == 2 || panels == 3, "{panels} panels");
}

#[test]
fn a_single_fit_and_a_folder_have_pages_without_a_map() {
    let dir = tempfile::tempdir().unwrap();
    let args = |c: &mut Command| {
        c.args([
            "fit",
            "data/jpk/force-save-example.jpk-force",
            "--radius",
            "5e-6",
        ])
        .args(["--poisson", "0.5", "--free", "E"]);
    };
    let mut c = adhfit_in(&shipped(""));
    args(&mut c);
    let out = c
        .arg("--json")
        .arg("--report")
        .arg(dir.path().join("one"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let json: Value = serde_json::from_slice(&out.stdout).unwrap();
    let html = std::fs::read_to_string(dir.path().join("one/index.html")).unwrap();
    assert_self_contained(&html);
    let data = page_data(&html);
    assert_eq!(data["kind"], "fit");
    assert!(
        !dir.path().join("one/map.csv").exists(),
        "a fit's report has no map.csv"
    );
    let e = json["parameters"]["E"]["value"].as_f64().unwrap();
    // A folder of curves without positions: a list instead of the map.
    adhfit_in(&shipped(""))
        .args(["fit", "data/curves/", "--batch", "--quiet"])
        .args([
            "--scenario",
            "data/scenarios/paper_silica.toml",
            "--free",
            "a_F0,F_L,k_H,E_star",
        ])
        .arg("--report")
        .arg(dir.path().join("folder"))
        .assert()
        .success();
    let folder = std::fs::read_to_string(dir.path().join("folder/index.html")).unwrap();
    assert!(page_data(&folder)["grid"].is_null());
    let Some(mut b) = Browser::launch(1200, 1400) else {
        return;
    };
    b.open(&dir.path().join("folder/index.html"));
    assert_eq!(
        b.eval("document.getElementById('map-section').hidden"),
        true
    );
    assert_eq!(
        b.eval("document.querySelectorAll('#curve-list button').length"),
        3
    );
    click_element(&mut b, "#curve-list li:nth-child(3) button");
    assert_eq!(
        b.eval("document.querySelector('.curve').dataset.curve"),
        "2"
    );
    let name = b.eval("document.querySelector('.curve h2').textContent");
    assert!(name.as_str().unwrap().ends_with("silica_2uN.csv"), "{name}");
    b.open(&dir.path().join("one/index.html"));
    assert_eq!(b.eval("document.querySelectorAll('.curve').length"), 1);
    assert_eq!(
        b.eval("document.getElementById('map-section').hidden"),
        true
    );
    let shown = b.eval("document.querySelector('#fit-values tr[data-name=E] .value').textContent");
    approx::assert_relative_eq!(si(shown.as_str().unwrap(), "Pa"), e, max_relative = 1e-4);
}

#[test]
fn a_report_directory_that_cannot_be_written_is_refused_before_the_fit() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a-file");
    std::fs::write(&file, "keep").unwrap();
    let run = |report: &Path, batch: bool| {
        let mut c = adhfit_in(&shipped(""));
        c.args([
            "fit",
            "data/jpk/force-save-example.jpk-force",
            "--radius",
            "5e-6",
        ])
        .args(["--free", "E"]);
        if batch {
            c.arg("--batch");
        }
        c.arg("--report").arg(report).assert()
    };
    for batch in [false, true] {
        // A file where the directory should be, and a directory under a file.
        run(&file, batch)
            .code(2)
            .stderr(predicate::str::contains("--report"))
            .stderr(predicate::str::contains("not a directory"));
        run(&file.join("sub"), batch)
            .code(2)
            .stderr(predicate::str::contains("--report"))
            .stderr(predicate::str::contains("cannot be created"));
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "nothing else written"
        );
    }
    // An existing report is not replaced without --force.
    let r = dir.path().join("r");
    std::fs::create_dir(&r).unwrap();
    std::fs::write(r.join("index.html"), "old").unwrap();
    run(&r, true)
        .code(2)
        .stderr(predicate::str::contains("--force"));
    assert_eq!(
        std::fs::read_to_string(r.join("index.html")).unwrap(),
        "old"
    );
    assert!(!r.join("map.csv").exists());
    // `--report` needs its directory.
    Command::cargo_bin("adhfit")
        .unwrap()
        .args(["fit", "x.jpk-force", "--report"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--report"));
}
