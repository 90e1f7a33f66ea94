//! `adhfit info` and `adhfit convert` on the shipped JPK files: info's JSON against
//! afmformats' values (`data/jpk/*.expected.json`), the table, the CSV round trip bit for bit,
//! the same fit from the converted CSV, curve selection, and errors that leave no output.

use std::path::{Path, PathBuf};

use crate::common::{adhfit_in as adhfit, shipped};
use adhfit::io::{read_curves, ReadOptions};
use predicates::prelude::*;
use serde_json::Value;

const EXAMPLE: &str = "data/jpk/force-save-example.jpk-force";
const MAP: &str = "data/jpk/fmt-jpk-fd_map-data-reference-points.jpk-force-map";
const MODIFIED: &str = "data/jpk/fmt-jpk-fd_single-modified_2023.jpk-force";
const CREEP: &str = "data/jpk/fmt-jpk-cc_pr14-brain-2021.06.30.jpk-force";
const RELAX: &str = "data/jpk/fmt-jpk-sr_cell1-0008.jpk-force";
const SCENARIO: &str = "data/scenarios/afm_soft_sample.toml";

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `info --json` of `file` with `flags`.
fn info_json(file: &Path, flags: &[&str]) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let out = adhfit(dir.path())
        .arg("info")
        .arg(file)
        .arg("--json")
        .args(flags)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// `x` and the JSON number `want` are the same f64, bit for bit.
fn same(x: &Value, want: &Value, what: &str) {
    let (x, w) = (x.as_f64().unwrap(), want.as_f64().unwrap());
    assert_eq!(x.to_bits(), w.to_bits(), "{what}: {x:e} != {w:e}");
}

/// Every JPK file with each of its expected files and the flags they were made with.
fn jpk_cases() -> Vec<(PathBuf, PathBuf, Vec<String>)> {
    let mut cases = Vec::new();
    for e in std::fs::read_dir(shipped("data/jpk")).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        let Some(stem) = name.strip_suffix(".expected.json") else {
            continue;
        };
        let (file, flags) = match stem.split_once(".override-") {
            Some((file, over)) => {
                let mut flags = Vec::new();
                for part in over.split('-').filter(|p| !p.is_empty()) {
                    // `k10`, `s5e-8` (split at `-` too: rejoin the exponent), `s0.05`.
                    match part.split_at(1) {
                        ("k", v) => flags.extend(["--spring-constant".into(), v.to_string()]),
                        ("s", v) => flags.extend(["--sensitivity".into(), v.to_string()]),
                        (_, v) => *flags.last_mut().unwrap() += &format!("-{}{v}", &part[..1]),
                    }
                }
                (file.to_string(), flags)
            }
            None => (stem.to_string(), Vec::new()),
        };
        cases.push((
            shipped(&format!("data/jpk/{file}")),
            shipped(&format!("data/jpk/{name}")),
            flags,
        ));
    }
    cases.sort();
    cases
}

#[test]
fn info_json_matches_afmformats_on_every_jpk_file() {
    let cases = jpk_cases();
    assert_eq!(cases.len(), 15, "{cases:?}");
    let mut curves = 0;
    for (file, expected, flags) in &cases {
        let flags: Vec<&str> = flags.iter().map(String::as_str).collect();
        let v = info_json(file, &flags);
        let w: Value = serde_json::from_str(&std::fs::read_to_string(expected).unwrap()).unwrap();
        let what = expected.display();
        assert_eq!(v["file"].as_str(), Some(s(file)), "{what}");
        let ext = file.extension().unwrap().to_str().unwrap();
        assert_eq!(v["format"].as_str(), Some(ext), "{what}");
        let (got, want) = (
            v["curves"].as_array().unwrap(),
            w["curves"].as_array().unwrap(),
        );
        assert_eq!(got.len() as u64, w["n_curves"].as_u64().unwrap(), "{what}");
        assert_eq!(got.len(), want.len(), "{what}");
        for (i, (c, wc)) in got.iter().zip(want).enumerate() {
            for key in [
                "index",
                "number",
                "spring_constant_n_m",
                "sensitivity_m_v",
                "x_m",
                "y_m",
                "grid",
                "imaging_mode",
                "segments",
            ] {
                assert!(c.get(key).is_some(), "{what} curve {i}: no {key}");
            }
            assert_eq!(c["index"].as_u64(), Some(i as u64));
            assert_eq!(c["number"], wc["enum"], "{what} curve {i}");
            same(&c["x_m"], &wc["position_x"], "x");
            same(&c["y_m"], &wc["position_y"], "y");
            match wc.get("grid_index_x") {
                Some(x) => assert_eq!(c["grid"], serde_json::json!([x, wc["grid_index_y"]])),
                None => assert!(c["grid"].is_null(), "{what}"),
            }
            same(&c["spring_constant_n_m"], &wc["spring_constant"], "k");
            same(&c["sensitivity_m_v"], &wc["sensitivity"], "sensitivity");
            assert_eq!(c["imaging_mode"], wc["metadata"]["imaging mode"], "{what}");
            let segs = c["segments"].as_array().unwrap();
            let wsegs = wc["segments"].as_array().unwrap();
            assert_eq!(segs.len(), wsegs.len(), "{what}");
            for (sg, ws) in segs.iter().zip(wsegs) {
                assert_eq!(sg["name"], ws["style"], "{what}");
                assert_eq!(sg["points"], ws["num_points"], "{what}");
                same(&sg["duration_s"], &ws["duration"], "duration");
            }
            curves += 1;
        }
    }
    assert_eq!(curves, 23);
}

#[test]
fn info_without_a_spring_constant_shows_null_and_the_flag() {
    let v = info_json(&shipped(MODIFIED), &[]);
    let c = &v["curves"][0];
    assert!(c["spring_constant_n_m"].is_null(), "{c}");
    assert!(c["sensitivity_m_v"].as_f64().is_some(), "{c}");
    let dir = tempfile::tempdir().unwrap();
    adhfit(dir.path())
        .args(["info", s(&shipped(MODIFIED))])
        .assert()
        .success()
        .stdout(predicate::str::contains("jpk-force, 1 curve\n"))
        .stdout(predicate::str::contains(
            "missing: the spring constant of 1 of 1 curves",
        ))
        .stdout(predicate::str::contains("--spring-constant K [N/m]"))
        .stdout(predicate::str::contains("--sensitivity").not());
    let out = dir.path().join("out.csv");
    for cmd in [
        vec!["convert", s(&shipped(MODIFIED)), "--output", s(&out)],
        vec![
            "fit",
            s(&shipped(MODIFIED)),
            "--scenario",
            s(&shipped(SCENARIO)),
            "--free",
            "E_star",
        ],
    ] {
        adhfit(dir.path())
            .args(&cmd)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(
                "fmt-jpk-fd_single-modified_2023.jpk-force",
            ))
            .stderr(predicate::str::contains("--spring-constant"));
    }
    // Nothing written, not even the temporary file.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn info_table_lists_every_curve() {
    let dir = tempfile::tempdir().unwrap();
    let out = adhfit(dir.path())
        .args(["info", s(&shipped(MAP))])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].ends_with("jpk-force-map, 3 curves"), "{text}");
    assert!(
        lines[1].contains("x [µm]") && lines[1].contains("k [N/m]"),
        "{text}"
    );
    assert_eq!(lines.len(), 5, "{text}");
    for (line, (n, grid)) in lines[2..]
        .iter()
        .zip([(109, "9,4"), (129, "20,5"), (416, "16,16")])
    {
        for want in [
            n.to_string().as_str(),
            grid,
            "-1",
            "0.01095",
            "84.67",
            "force-distance",
        ] {
            assert!(line.contains(want), "{line:?} lacks {want}");
        }
        assert!(
            line.contains("extend 10000 pts 5 s, retract 4000 pts 2 s"),
            "{line}"
        );
    }
    assert!(!text.contains("missing"), "{text}");
}

/// Converts `file` (with `flags`) into `dir/name`; returns the CSV's path.
fn convert(dir: &Path, file: &Path, name: &str, flags: &[&str]) -> PathBuf {
    let out = dir.join(name);
    adhfit(dir)
        .args(["convert", s(file), "--output", s(&out)])
        .args(flags)
        .assert()
        .success();
    out
}

#[test]
fn convert_reads_back_bit_for_bit_and_fits_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let opts = ReadOptions::default();
    for (file, n) in [(EXAMPLE, 1), (MAP, 3)] {
        let csv = convert(dir.path(), &shipped(file), "c.csv", &["--force"]);
        let text = std::fs::read_to_string(&csv).unwrap();
        let header = text.lines().find(|l| !l.starts_with('#')).unwrap();
        assert_eq!(
            header,
            "curve,segment,time_s,height_measured_m,height_piezo_m,force_n,tip_position_m"
        );
        let (a, b) = (
            read_curves(&shipped(file), &opts).unwrap(),
            read_curves(&csv, &opts).unwrap(),
        );
        assert_eq!((a.len(), b.len()), (n, n));
        for (i, (a, b)) in a.iter().zip(&b).enumerate() {
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
            assert_eq!(bits(&a.h), bits(&b.h), "{file} curve {i}: h");
            assert_eq!(bits(&a.force), bits(&b.force), "{file} curve {i}: force");
            assert_eq!(a.retract_start, b.retract_start, "{file} curve {i}");
            assert_eq!(a.spring_constant, b.spring_constant, "{file} curve {i}");
            let want = match n {
                1 => s(&csv).to_string(),
                _ => format!("{}#{i}", csv.display()),
            };
            assert_eq!(b.name, want);
        }
        // info on the CSV: the JPK file's calibration, position and grid, from its comments.
        let (j, c) = (info_json(&shipped(file), &[]), info_json(&csv, &[]));
        assert_eq!(c["format"], "csv");
        for (j, c) in j["curves"]
            .as_array()
            .unwrap()
            .iter()
            .zip(c["curves"].as_array().unwrap())
        {
            for key in [
                "index",
                "spring_constant_n_m",
                "sensitivity_m_v",
                "x_m",
                "y_m",
                "grid",
            ] {
                assert_eq!(j[key], c[key], "{file}: {key}");
            }
        }
    }
    // The fit of the converted single curve: the same E*, to the last bit.
    let csv = convert(dir.path(), &shipped(EXAMPLE), "one.csv", &[]);
    let fit = |input: &Path| -> f64 {
        let out = adhfit(dir.path())
            .args(["fit", s(input), "--scenario", s(&shipped(SCENARIO))])
            .args(["--free", "E_star", "--json"])
            .output()
            .unwrap();
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        v["parameters"]["E_star"]["value"].as_f64().unwrap()
    };
    let (a, b) = (fit(&shipped(EXAMPLE)), fit(&csv));
    assert_eq!(a.to_bits(), b.to_bits(), "{a} != {b}");
    assert!((100.0..10_000.0).contains(&a), "{a}");
}

#[test]
fn convert_of_a_text_file_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let opts = ReadOptions::default();
    for file in [
        "data/afm/force-save-example.tab",
        "data/curves/silica_1uN.csv",
    ] {
        let csv = convert(dir.path(), &shipped(file), "t.csv", &["--force"]);
        let text = std::fs::read_to_string(&csv).unwrap();
        assert!(text.contains("\n0,extend,,,,"), "{file}");
        let (a, b) = (
            read_curves(&shipped(file), &opts).unwrap(),
            read_curves(&csv, &opts).unwrap(),
        );
        assert_eq!(a.len(), 1);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
        assert_eq!(bits(&a[0].h), bits(&b[0].h), "{file}");
        assert_eq!(bits(&a[0].force), bits(&b[0].force), "{file}");
        assert_eq!(a[0].retract_start, b[0].retract_start, "{file}");
        assert_eq!(a[0].spring_constant, b[0].spring_constant, "{file}");
    }
}

#[test]
fn convert_selects_one_curve_and_refuses_an_index_past_the_last() {
    let dir = tempfile::tempdir().unwrap();
    let csv = convert(dir.path(), &shipped(MAP), "one.csv", &["--curve", "1"]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<&str> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .collect();
    assert_eq!(rows.len(), 14000);
    assert!(rows.iter().all(|r| r.starts_with("1,")));
    let opts = ReadOptions::default();
    let map = read_curves(&shipped(MAP), &opts).unwrap();
    let one = read_curves(&csv, &opts).unwrap();
    assert_eq!(one.len(), 1);
    assert_eq!(
        (one[0].h == map[1].h, one[0].force == map[1].force),
        (true, true)
    );
    let out = dir.path().join("none.csv");
    adhfit(dir.path())
        .args([
            "convert",
            s(&shipped(MAP)),
            "--output",
            s(&out),
            "--curve",
            "3",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "fmt-jpk-fd_map-data-reference-points.jpk-force-map",
        ))
        .stderr(predicate::str::contains(
            "has 3 curves (0 to 2), no curve 3",
        ));
    assert!(!out.exists());
}

#[test]
fn a_failed_convert_leaves_what_was_there() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("keep.csv");
    std::fs::write(&out, "old").unwrap();
    // Without --force the existing file is refused before any work.
    adhfit(dir.path())
        .args(["convert", s(&shipped(EXAMPLE)), "--output", s(&out)])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--force"));
    // With --force, a curve that cannot be read leaves the old file, and no temporary file.
    adhfit(dir.path())
        .args([
            "--force",
            "convert",
            s(&shipped(MODIFIED)),
            "--output",
            s(&out),
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--spring-constant"));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "old");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    // With the flag it converts, and the CSV records the spring constant given.
    convert(
        dir.path(),
        &shipped(MODIFIED),
        "keep.csv",
        &["--force", "--spring-constant", "12"],
    );
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.contains("# curve 0: spring_constant_n_m = 1.2e1;"),
        "{}",
        &text[..400]
    );
}

#[test]
fn creep_and_relaxation_curves_are_shown_and_converted_but_not_fitted() {
    let dir = tempfile::tempdir().unwrap();
    for (file, mode) in [(CREEP, "creep-compliance"), (RELAX, "stress-relaxation")] {
        let v = info_json(&shipped(file), &[]);
        assert_eq!(v["curves"][0]["imaging_mode"], mode);
        let csv = convert(dir.path(), &shipped(file), "cc.csv", &["--force"]);
        let text = std::fs::read_to_string(&csv).unwrap();
        assert!(text.contains("\n0,pause,"), "{file}");
        for input in [shipped(file), csv] {
            adhfit(dir.path())
                .args([
                    "fit",
                    s(&input),
                    "--scenario",
                    s(&shipped(SCENARIO)),
                    "--free",
                    "E_star",
                ])
                .assert()
                .code(2)
                .stderr(predicate::str::contains(format!("is a {mode} curve")))
                .stderr(predicate::str::contains(
                    "force–distance fitting needs extend/retract segments",
                ));
        }
    }
}

/// A copy of the JPK file `src` at `dst` in which `edit` may change or drop each entry (its
/// name and bytes; `None` drops it), the others copied as they are.
pub(crate) fn rewrite(src: &Path, dst: &Path, edit: impl Fn(&str, Vec<u8>) -> Option<Vec<u8>>) {
    use std::io::{Read, Write};
    let mut z = zip::ZipArchive::new(std::fs::File::open(src).unwrap()).unwrap();
    let mut w = zip::ZipWriter::new(std::fs::File::create(dst).unwrap());
    let opts = zip::write::SimpleFileOptions::default();
    for i in 0..z.len() {
        let mut e = z.by_index(i).unwrap();
        let name = e.name().to_string();
        if e.is_dir() {
            w.add_directory(name, opts).unwrap();
            continue;
        }
        let mut bytes = Vec::new();
        e.read_to_end(&mut bytes).unwrap();
        if let Some(bytes) = edit(&name, bytes) {
            w.start_file(name, opts).unwrap();
            w.write_all(&bytes).unwrap();
        }
    }
    w.finish().unwrap();
}

/// `info` checks that each curve's data are there: a channel entry cut short or missing is
/// listed with the entry and the sizes, in the table and the JSON, and the command exits 2;
/// an intact file says what was checked.
#[test]
fn info_finds_truncated_and_missing_data() {
    let dir = tempfile::tempdir().unwrap();
    let (short, gone) = (
        dir.path().join("short.jpk-force-map"),
        dir.path().join("gone.jpk-force-map"),
    );
    // Curve 1 (index/129/) of the map: its retract's force channel cut to half; or missing.
    let target = "index/129/segments/1/channels/vDeflection.dat";
    rewrite(&shipped(MAP), &short, |name, b| {
        Some(match name == target {
            true => b[..b.len() / 2].to_vec(),
            false => b,
        })
    });
    rewrite(&shipped(MAP), &gone, |name, b| {
        (name != target).then_some(b)
    });

    let out = adhfit(dir.path())
        .args(["info", s(&short)])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let table = String::from_utf8(out.stdout).unwrap();
    // Every curve is listed, then what is wrong.
    assert!(
        table
            .lines()
            .next()
            .unwrap()
            .ends_with("jpk-force-map, 3 curves"),
        "{table}"
    );
    assert!(
        table.contains("data: 1 of 3 curves have missing or truncated data"),
        "{table}"
    );
    assert!(
        table.contains("curve 1: ") && table.contains(target),
        "{table}"
    );
    assert!(
        table.contains("bytes, but the segment header declares 4000 points"),
        "{table}"
    );
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("short.jpk-force-map") && err.contains("1 of 3 curves"),
        "{err}"
    );

    let out = adhfit(dir.path())
        .args(["info", "--json", s(&gone)])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let curves = v["curves"].as_array().unwrap();
    assert_eq!(curves.len(), 3);
    assert!(curves[0]["data_error"].is_null() && curves[2]["data_error"].is_null());
    let why = curves[1]["data_error"].as_str().unwrap();
    assert!(why.contains("no channel for column \"force\""), "{why}");

    // The intact map: exit 0, no note.
    let out = adhfit(dir.path())
        .args(["info", s(&shipped(MAP))])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(!String::from_utf8(out.stdout).unwrap().contains("data:"));
    let v = info_json(&shipped(MAP), &[]);
    assert!(v["curves"]
        .as_array()
        .unwrap()
        .iter()
        .all(|c| c["data_error"].is_null()));
}
