//! The JPK writer: a `.jpk-force` written by `write_force` reads back through the native
//! reader with every value within an encoder step; a synthetic fit curve round-trips through
//! the registry to the same overlaps (so the approach moves into the sample); bad curves are
//! refused with named errors; `adhfit synth --map 3x2` writes a force map.

use std::io::{Cursor, Read};

use adhfit::afm::{synthesize, SynthOptions};
use adhfit::contact::{Model, Params};
use adhfit::io::{
    read_jpk_force, write_force, write_force_map, Calibration, JpkHeights, MapLayout, ReadOptions,
    Style, WriteCurve, WriteSegment,
};
use assert_cmd::Command;
use predicates::prelude::*;

fn cal() -> Calibration {
    Calibration {
        spring_constant: 0.05,
        sensitivity: 6e-8,
        force_range_n: 2e-8,
        height_range_m: 5e-6,
    }
}

/// The largest |a − b| in units of `step`.
fn steps(a: &[f64], b: &[f64], step: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / step)
        .fold(0.0, f64::max)
}

#[test]
fn write_force_reads_back_through_the_reader_within_an_encoder_step() {
    let n = 400;
    let t = |i: usize| i as f64 / (n - 1) as f64;
    let fa: Vec<f64> = (0..n).map(|i| 1.5e-8 * t(i).powi(3) - 2e-10).collect();
    let ha: Vec<f64> = (0..n).map(|i| 1e-6 - 2e-6 * t(i)).collect();
    let fr: Vec<f64> = fa.iter().rev().map(|f| f - 1e-10).collect();
    let hr: Vec<f64> = ha.iter().rev().copied().collect();
    let segments = [
        WriteSegment {
            style: Style::Extend,
            duration_s: 1.5,
            force_n: &fa,
            height_m: &ha,
        },
        WriteSegment {
            style: Style::Retract,
            duration_s: 1.0,
            force_n: &fr,
            height_m: &hr,
        },
    ];
    let curve = WriteCurve {
        segments: &segments,
        x_m: 1e-5,
        y_m: -2e-5,
    };
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("one.jpk-force");
    write_force(std::fs::File::create(&path).unwrap(), &cal(), &curve).unwrap();
    let back = read_jpk_force(&path, &ReadOptions::default()).unwrap();
    let c = cal();
    assert_eq!(back.spring_constant.to_bits(), 0.05f64.to_bits());
    assert_eq!(back.sensitivity.to_bits(), 6e-8f64.to_bits());
    assert_eq!(back.segments.len(), 2);
    for (s, (f, h)) in back.segments.iter().zip([(&fa, &ha), (&fr, &hr)]) {
        let style = [Style::Extend, Style::Retract][s.index];
        assert_eq!(s.style, style);
        assert!(steps(&s.force, f, c.force_step_n()) <= 0.5 + 1e-6);
        assert!(steps(&s.height_measured, h, c.height_step_m()) <= 0.5 + 1e-6);
        assert!(steps(&s.height_piezo, h, c.height_step_m()) <= 0.5 + 1e-6);
        assert_eq!(s.channels[1], "capacitiveSensorHeight");
    }
    assert_eq!(back.segments[1].duration.to_bits(), 1.0f64.to_bits());
    assert_eq!(back.segments[1].time[0].to_bits(), 1.5f64.to_bits());
}

#[test]
fn a_synthetic_curve_round_trips_to_the_same_overlaps() {
    let p = Params::reference_case();
    let opts = SynthOptions {
        points: 300,
        noise: 1e-9,
        ..SynthOptions::default()
    };
    let c = synthesize("c", &p, Model::AD2.normal, &opts).unwrap();
    let k = 2.0;
    let heights = JpkHeights::of(&c, k);
    let segments = heights.segments(&c, 1.0);
    let range = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let cal = Calibration {
        spring_constant: k,
        sensitivity: 5e-8,
        force_range_n: range(&c.force),
        height_range_m: range(&heights.height_m),
    };
    let curve = WriteCurve {
        segments: &segments,
        x_m: 0.0,
        y_m: 0.0,
    };
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("synth.jpk-force");
    write_force(std::fs::File::create(&path).unwrap(), &cal, &curve).unwrap();
    let back = adhfit::io::read_curve(&path).unwrap();
    assert_eq!(back.retract_start, c.retract_start);
    assert_eq!(back.spring_constant.map(f64::to_bits), Some(k.to_bits()));
    // h = −(height + F/k): a height step plus a force step over k.
    let tol = cal.height_step_m() + cal.force_step_n() / k;
    assert!(
        steps(&back.h, &c.h, tol) <= 1.0,
        "{}",
        steps(&back.h, &c.h, tol)
    );
    assert!(steps(&back.force, &c.force, cal.force_step_n()) <= 0.5 + 1e-6);
}

#[test]
fn bad_curves_and_layouts_are_refused_by_name() {
    let (f, h) = ([0.0, 1e-9, 3e-8], [0.0, 1e-7, 2e-7]);
    let seg = WriteSegment {
        style: Style::Extend,
        duration_s: 1.0,
        force_n: &f,
        height_m: &h,
    };
    let curve = WriteCurve {
        segments: std::slice::from_ref(&seg),
        x_m: 0.0,
        y_m: 0.0,
    };
    let e = write_force(Cursor::new(Vec::new()), &cal(), &curve).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("curves[0].segments[0].force_n[2]") && msg.contains("range"),
        "{msg}"
    );
    let short = WriteSegment {
        height_m: &h[..2],
        force_n: &f[..1],
        ..seg
    };
    let curve = WriteCurve {
        segments: std::slice::from_ref(&short),
        ..curve
    };
    assert!(write_force(Cursor::new(Vec::new()), &cal(), &curve).is_err());
    let bad = Calibration {
        spring_constant: 0.0,
        ..cal()
    };
    let msg = write_force(Cursor::new(Vec::new()), &bad, &curve)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("spring_constant"), "{msg}");
    let layout = MapLayout::centred(2, 1, 1e-6);
    let ok = WriteSegment {
        force_n: &f[..2],
        height_m: &h[..2],
        ..seg
    };
    let c = WriteCurve {
        segments: std::slice::from_ref(&ok),
        x_m: 0.0,
        y_m: 0.0,
    };
    let msg = write_force_map(Cursor::new(Vec::new()), &cal(), &layout, [c, c, c])
        .unwrap_err()
        .to_string();
    assert!(msg.contains("curves[2]") && msg.contains("full"), "{msg}");
    let empty = write_force_map(Cursor::new(Vec::new()), &cal(), &layout, []);
    assert!(empty.is_err());
    let none = MapLayout::centred(0, 1, 1e-6);
    assert!(write_force_map(Cursor::new(Vec::new()), &cal(), &none, [c]).is_err());
}

#[test]
fn synth_map_writes_a_jpk_force_map() {
    let dir = tempfile::tempdir().unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenario = root.join("data/scenarios/afm_soft_sample.toml");
    let out = dir.path().join("m.jpk-force-map");
    let synth = || {
        let mut c = Command::cargo_bin("adhfit").unwrap();
        c.current_dir(dir.path())
            .arg("synth")
            .arg("--scenario")
            .arg(&scenario);
        c.args(["--max-load", "2e-9", "--points", "50", "--noise", "1e-11"]);
        c
    };
    synth()
        .args([
            "--map",
            "3x2",
            "--pitch",
            "2e-6",
            "--vary",
            "E_star=1e3..5e3",
        ])
        .arg("-o")
        .arg(&out)
        .assert()
        .success()
        .stdout(predicate::str::contains("3x2 curves of 100 points"));
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&out).unwrap()).unwrap();
    let mut text = |name: &str| {
        let mut s = String::new();
        zip.by_name(name).unwrap().read_to_string(&mut s).unwrap();
        s
    };
    let top = text("header.properties");
    for line in [
        "type=force-scan-map",
        "force-scan-map.position-pattern.grid.ilength=3",
        "force-scan-map.position-pattern.grid.jlength=2",
        "force-scan-map.position-pattern.grid.ulength=6e-6",
    ] {
        assert!(top.contains(line), "{line} in {top}");
    }
    let shared = text("shared-data/header.properties");
    assert!(shared.contains("lcd-info.1.conversion-set.conversion.force.scaling.multiplier=0.1\n"));
    let c5 = text("index/5/header.properties");
    // Cell (2, 1) of a 6 µm × 4 µm grid centred on 0: its centre (2, 1) µm.
    let value = |key: &str| -> f64 {
        let line = c5.lines().find(|l| l.starts_with(key)).unwrap();
        line[key.len() + 1..].parse().unwrap()
    };
    let x = value("force-scan-series.header.position.x");
    let y = value("force-scan-series.header.position.y");
    approx::assert_relative_eq!(x, 2e-6, max_relative = 1e-12);
    approx::assert_relative_eq!(y, 1e-6, max_relative = 1e-12);
    let names: Vec<String> = zip.file_names().map(str::to_string).collect();
    for n in 0..6 {
        for d in ["", "segments/", "segments/0/", "segments/1/"] {
            assert!(names.contains(&format!("index/{n}/{d}")), "index/{n}/{d}");
        }
        let dat = format!("index/{n}/segments/1/channels/vDeflection.dat");
        assert_eq!(zip.by_name(&dat).unwrap().size(), 50 * 4);
    }
    assert!(!names.iter().any(|n| n.starts_with("index/6/")));
    // No temporary file is left; the map is not written over without --force, and needs
    // its suffix; --vary belongs to --map.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    synth()
        .args(["--map", "3x2", "-o"])
        .arg(&out)
        .assert()
        .code(2);
    synth()
        .args(["--map", "3x2", "-o", "m.csv"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(".jpk-force-map"));
    synth()
        .args(["--vary", "E_star=1e3..5e3", "-o", "c.csv"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--map"));
    synth()
        .args([
            "--map",
            "3x2",
            "--vary",
            "mu=0.1..0.2",
            "-o",
            "n.jpk-force-map",
        ])
        .assert()
        .code(2);
}
