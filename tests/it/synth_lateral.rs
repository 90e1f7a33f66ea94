//! `adhfit synth --lateral-loads`: lateral records in the contract's CSV layout whose steady
//! loops have docs/model.md §10's closed forms (plateaus ±F_c, friction work
//! 4 F_c (A − F_c/k_eff)).

use std::collections::BTreeMap;

/// A record's load [N] and its samples (x [m], F_T [N]).
type Record = (f64, Vec<(f64, f64)>);

fn root(p: &str) -> String {
    format!("{}/{p}", env!("CARGO_MANIFEST_DIR"))
}

/// `adhfit synth` with the paper's silica scenario.
fn silica_synth() -> assert_cmd::Command {
    let mut c = assert_cmd::Command::cargo_bin("adhfit").unwrap();
    c.args([
        "synth",
        "--scenario",
        &root("data/scenarios/paper_silica.toml"),
    ]);
    c
}

#[test]
fn synthetic_lateral_records_follow_the_closed_form_loop() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("lat.csv");
    let (amplitude, k_lat, n) = (20e-9, 10.0, 400);
    silica_synth()
        .args([
            "--lateral-loads",
            "20e-9,100e-9",
            "--amplitude",
            "20e-9",
            "--cycles",
            "3",
        ])
        .args([
            "--points",
            &n.to_string(),
            "--k-lat",
            &k_lat.to_string(),
            "--model",
            "ad2",
        ])
        .arg("-o")
        .arg(&out)
        .assert()
        .success();
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(
        lines.next().unwrap(),
        "contact,record,x_m,force_lat_N,force_normal_N"
    );
    // Rows by (contact, record): a fresh contact per record.
    let mut records: BTreeMap<(usize, usize), Record> = BTreeMap::new();
    for l in lines {
        let c: Vec<&str> = l.split(',').collect();
        let key = (c[0].parse().unwrap(), c[1].parse().unwrap());
        let (x, f, load): (f64, f64, f64) = (
            c[2].parse().unwrap(),
            c[3].parse().unwrap(),
            c[4].parse().unwrap(),
        );
        records.entry(key).or_insert((load, vec![])).1.push((x, f));
    }
    assert_eq!(
        records.keys().copied().collect::<Vec<_>>(),
        [(0, 0), (1, 1)]
    );
    // The paper's silica (docs/model.md §8): R = 0.6 µm, E* = 38.616 GPa, G_eff = 5.838 GPa,
    // µ = 0.3, F_L = 5 nN. On the loading branch h = ((F_N + F_L)/K)^{2/3}, K = (4/3) E* sqrt(R);
    // k_T = 8 G_eff sqrt(R h); AD2's limit F_c = µ (F_N + F_L).
    let (r, e_star, g, mu, f_l): (f64, f64, f64, f64, f64) = (0.6e-6, 38.616e9, 5.838e9, 0.3, 5e-9);
    for (load, samples) in records.values() {
        let k = 4.0 / 3.0 * e_star * r.sqrt();
        let h = ((load + f_l) / k).powf(2.0 / 3.0);
        let k_t = 8.0 * g * (r * h).sqrt();
        let k_eff = 1.0 / (1.0 / k_t + 1.0 / k_lat);
        let f_c = mu * (load + f_l);
        assert!(amplitude > f_c / k_eff, "the ramp must slide");
        // The last (steady) cycle: plateaus at ±F_c.
        let cycle = &samples[samples.len() - n - 1..];
        let (lo, hi) = cycle
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &(_, f)| (a.min(f), b.max(f)));
        assert!(
            (hi / f_c - 1.0).abs() < 1e-9 && (lo / f_c + 1.0).abs() < 1e-9,
            "{lo} {hi} {f_c}"
        );
        // Friction work −∮ F dx (trapezoid rule) = 4 F_c (A − F_c/k_eff); each of the four
        // kinks costs at most k_eff Δx²/8 of the rule.
        let work: f64 = cycle
            .windows(2)
            .map(|w| -0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
            .sum();
        let want = 4.0 * f_c * (amplitude - f_c / k_eff);
        let dx = 4.0 * amplitude / n as f64;
        assert!(
            (work - want).abs() <= 0.5 * k_eff * dx * dx + 1e-12 * want,
            "work {work:e} vs {want:e}"
        );
    }
}

#[test]
fn lateral_synth_refuses_curve_flags_and_unholdable_loads() {
    let run = |args: &[&str]| {
        let dir = tempfile::tempdir().unwrap();
        silica_synth()
            .args(args)
            .arg("-o")
            .arg(dir.path().join("x.csv"))
            .output()
            .unwrap()
    };
    let out = run(&["--lateral-loads", "20e-9", "--max-load", "1e-6"]);
    assert_eq!(out.status.code(), Some(2));
    // A load below −F_L cannot be held on the loading branch of a fresh contact.
    let out = run(&["--lateral-loads", "-6e-9"]);
    assert_ne!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stderr).contains("record 0"));
    // Neither a load nor a curve: --max-load is asked for.
    let out = run(&[]);
    assert_eq!(out.status.code(), Some(2));
}

/// What `synth --lateral-loads` writes, the lateral reader reads back: the same contacts and
/// records, loads, positions and forces bit for bit (shortest round-trip floats).
#[test]
fn synthetic_records_read_back_bit_for_bit() {
    use adhfit::afm::{synthesize_lateral, write_lateral_csv, LateralSynthOptions};
    use adhfit::contact::Model;
    use adhfit::io::{read_lateral, LateralReadOptions, Scenario};
    let sc = Scenario::load(root("data/scenarios/paper_silica.toml").as_ref()).unwrap();
    let p = sc.scene(Model::AD1).unwrap().params;
    let opts = LateralSynthOptions {
        loads: vec![20e-9, 100e-9, 50e-9],
        within_contact: true,
        noise: 1e-10,
        force_offset: 2e-10,
        k_lat: Some(30.0),
        ..LateralSynthOptions::default()
    };
    let records = synthesize_lateral(&p, Model::AD1, &opts).unwrap();
    let mut buf = Vec::new();
    write_lateral_csv(&records, &mut buf).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("lat.csv");
    std::fs::write(&path, buf).unwrap();
    let file = read_lateral(&path, &LateralReadOptions::default()).unwrap();
    assert_eq!(file.contacts.len(), 1);
    let read = &file.contacts[0].records;
    assert_eq!(read.len(), records.len());
    for (r, w) in read.iter().zip(&records) {
        assert_eq!(r.id, w.record.to_string());
        assert_eq!(r.load.to_bits(), w.load.to_bits());
        assert!(r
            .x
            .iter()
            .zip(&w.x)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
        assert!(r
            .force
            .iter()
            .zip(&w.force)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
    }
}
