//! A map's curves decoded in one pass per curve (`CurveFile::meta_and_curve`, the path of a
//! batch, whose threads decode and fit curves side by side) give what `meta` then `curve`
//! give, the errors of damaged entries included, and a parallel batch over the map gives the
//! rows made one by one, in order, from those two calls.
//!
//! The map: `adhfit synth --map 3x2` (six curves), then rewritten with damaged entries: curve 1
//! without segment 0's deflection channel (a data error, its headers intact), curve 2 with
//! segment 1's header emptied of its keys (a header error), curve 3 with both (the data error
//! comes first in the walk, the header error makes its metadata unreadable).

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use adhfit::fit::{fit_batch, fit_row, FitModel, FitPlan, Quantity};
use adhfit::io::{CurveFile, ProbeSettings, ReadOptions};
use serde_json::Value;

/// Segment 0's deflection channel of curve `n`.
fn deflection(n: usize) -> String {
    format!("index/{n}/segments/0/channels/vDeflection.dat")
}

/// Segment 1's header of curve `n`.
fn header1(n: usize) -> String {
    format!("index/{n}/segments/1/segment-header.properties")
}

/// A 3 × 2 synthetic map in `dir`, rewritten with the damaged entries of the module's
/// description.
fn damaged_map(dir: &Path) -> PathBuf {
    let good = dir.join("good.jpk-force-map");
    assert_cmd::Command::cargo_bin("adhfit")
        .unwrap()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "synth",
            "data/scenarios/paper_silica.toml",
            "--max-load",
            "1e-6",
        ])
        .args(["--noise", "1e-9", "--points", "200", "--map", "3x2", "-o"])
        .arg(&good)
        .assert()
        .success();
    let mut z = zip::ZipArchive::new(std::fs::File::open(&good).unwrap()).unwrap();
    let out = dir.join("damaged.jpk-force-map");
    let mut w = zip::ZipWriter::new(std::fs::File::create(&out).unwrap());
    let opts = zip::write::SimpleFileOptions::default();
    let (mut dropped, mut emptied) = (0, 0);
    for i in 0..z.len() {
        let mut f = z.by_index(i).unwrap();
        let name = f.name().to_string();
        let mut bytes = Vec::new();
        f.read_to_end(&mut bytes).unwrap();
        if name == deflection(1) || name == deflection(3) {
            dropped += 1;
            continue;
        }
        if name == header1(2) || name == header1(3) {
            emptied += 1;
            bytes = b"unrelated.key=1\n".to_vec();
        }
        if name.ends_with('/') {
            w.add_directory(name.trim_end_matches('/'), opts).unwrap();
        } else {
            w.start_file(name, opts).unwrap();
            w.write_all(&bytes).unwrap();
        }
    }
    w.finish().unwrap();
    assert_eq!((dropped, emptied), (2, 2), "the damage was applied");
    out
}

#[test]
fn one_pass_decoding_gives_what_meta_then_curve_give() {
    let dir = tempfile::tempdir().unwrap();
    let map = damaged_map(dir.path());
    let file = CurveFile::open(&map, &ReadOptions::default()).unwrap();
    assert_eq!(file.len(), 6);
    let mut failed = Vec::new();
    for i in 0..file.len() {
        let (meta, curve) = file.meta_and_curve(i);
        assert_eq!(meta, file.meta(i).ok(), "curve {i}: metadata");
        match (curve, file.curve(i)) {
            (Ok(a), Ok(b)) => assert_eq!(a, b, "curve {i}"),
            (Err(a), Err(b)) => {
                assert_eq!(a.to_string(), b.to_string(), "curve {i}: error");
                failed.push(i);
            }
            (a, b) => panic!("curve {i}: {:?} against {:?}", a.err(), b.err()),
        }
    }
    assert_eq!(
        failed,
        [1, 2, 3],
        "the damaged curves fail, the others read"
    );
    // What each damage gives: the data error where the channel is missing (also on curve 3,
    // whose later header is broken too), the header's error on curve 2.
    let err = |i: usize| file.meta_and_curve(i).1.unwrap_err().to_string();
    assert!(err(1).contains("index/1/segments/0/"), "{}", err(1));
    assert!(err(2).contains(&header1(2)), "{}", err(2));
    assert!(err(3).contains("index/3/segments/0/"), "{}", err(3));
    assert!(!err(3).contains(&header1(3)), "{}", err(3));
    assert!(
        file.meta_and_curve(1).0.is_some(),
        "curve 1's headers are intact"
    );
    assert!(
        file.meta_and_curve(3).0.is_none(),
        "curve 3's segment 1 header is not"
    );
}

/// `v` without its wall times (the only figures two runs of the same fit do not share).
fn without_wall_times(mut v: Value) -> Value {
    fn strip(v: &mut Value) {
        match v {
            Value::Object(m) => {
                m.remove("wall_time_s");
                m.values_mut().for_each(strip);
            }
            Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    strip(&mut v);
    v
}

#[test]
fn a_parallel_map_batch_gives_the_rows_made_one_by_one() {
    let dir = tempfile::tempdir().unwrap();
    let map = damaged_map(dir.path());
    let plan = FitPlan {
        probe: ProbeSettings {
            radius_m: Some(5e-6),
            sample_poisson: Some(0.5),
            ..ProbeSettings::default()
        },
        model: Some(FitModel::Hertz),
        free: vec![Quantity::E],
        ..FitPlan::default()
    };
    let prepared = plan.prepare().unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let rows = pool.install(|| fit_batch(&prepared, std::slice::from_ref(&map), &()));
    // One by one: the metadata, then the curve, then its fit or the failure, in file order.
    let file = CurveFile::open(&map, &plan.curve.read).unwrap();
    assert_eq!(rows.len(), file.len());
    for (i, row) in rows.iter().enumerate() {
        let meta = file.meta(i).ok();
        assert_eq!(row.index, i);
        assert_eq!(row.file, file.name(i));
        assert_eq!(
            (row.x_m, row.y_m, row.grid),
            (
                meta.as_ref().and_then(|m| m.x_m),
                meta.as_ref().and_then(|m| m.y_m),
                meta.as_ref().and_then(|m| m.grid)
            ),
            "curve {i}: place"
        );
        match file.curve(i) {
            Ok(c) => {
                let serial = fit_row(&prepared, c, i, meta.as_ref());
                assert_eq!(
                    without_wall_times(serde_json::to_value(row).unwrap()),
                    without_wall_times(serde_json::to_value(&serial).unwrap()),
                    "curve {i}"
                );
            }
            Err(e) => {
                assert_eq!(
                    row.error.as_deref(),
                    Some(e.with_causes().as_str()),
                    "curve {i}"
                );
                assert!(row.report.is_none() && row.values.is_none(), "curve {i}");
            }
        }
    }
}
