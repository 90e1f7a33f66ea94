//! Force histories: the reader's units (one history in s/N, ms/nN and µs/pN reads to the same SI
//! values) and the History experiment's predictions against an independent trace of the same
//! impact (the library's `TraceWriter` observer).

use adhfit::contact::Model;
use adhfit::fit::{Experiment, History, Kind, Objective, Quantity};
use adhfit::impact::{simulate, Method, Options};
use adhfit::io::{read_history, TraceWriter};

/// One history of a rebound-like pulse, written in three unit pairs: (time unit, units of it
/// per second, force unit, units per newton). Values are exact decimal multiples so each file
/// is the same history; an inverted unit divisor (×1e3 instead of ÷1e3) moves the ms/nN and
/// µs/pN files by 1e6 and 1e12 or more.
#[test]
fn history_units_read_to_the_same_si_values() {
    let dir = tempfile::tempdir().unwrap();
    // SI truth: t in s, forces in N.
    let t: Vec<f64> = (1..=20).map(|i| f64::from(i) * 0.25e-9).collect();
    let f_n: Vec<f64> = (1..=20).map(|i| f64::from(i * (21 - i)) * 1e-8).collect();
    let f_t: Vec<f64> = (1..=20).map(|i| -f64::from(i) * 3e-9).collect();
    let mut read = Vec::new();
    for (tu, tper, fu, fper) in [
        ("s", 1.0, "N", 1.0),
        ("ms", 1e3, "nN", 1e9),
        ("us", 1e6, "pN", 1e12),
        ("ns", 1e9, "uN", 1e6),
    ] {
        let mut text = format!("t_{tu},f_n_{fu},f_t_{fu}\n");
        for i in 0..t.len() {
            text += &format!(
                "{:e},{:e},{:e}\n",
                t[i] * tper,
                f_n[i] * fper,
                f_t[i] * fper
            );
        }
        let p = dir.path().join(format!("h_{tu}.csv"));
        std::fs::write(&p, text).unwrap();
        read.push((tu, read_history(&p).unwrap()));
    }
    // Each value goes through one multiplication when written and one when read: a few ulps.
    let close = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= 1e-14 * x.abs().max(y.abs()))
    };
    for (tu, h) in &read {
        assert!(close(&h.t, &t), "{tu}: t {:?}", &h.t[..3]);
        assert!(
            close(h.f_n.as_deref().unwrap(), &f_n),
            "{tu}: f_n {:?}",
            &h.f_n.as_deref().unwrap()[..3]
        );
        assert!(close(h.f_t.as_deref().unwrap(), &f_t), "{tu}: f_t");
    }
}

/// The trace rows (t, F_N, F_T) of one run, accepted steps only (no event rows).
fn trace_of_reference_impact(opts: &Options) -> Vec<[f64; 3]> {
    let sc = crate::objective::scenario();
    let scene = sc.scene(Model::AD2).unwrap();
    let mut w = TraceWriter::new(Vec::new());
    w.set_model("AD2");
    simulate(&scene, &sc.start(), opts, &mut w).unwrap();
    let bytes = w.finish().unwrap();
    let mut r = csv::Reader::from_reader(&bytes[..]);
    let head = r.headers().unwrap().clone();
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    let (ct, cn, cf, ce) = (col("t_s"), col("f_n_N"), col("f_t_N"), col("event"));
    r.records()
        .map(|x| x.unwrap())
        .filter(|x| x[ce].is_empty())
        .map(|x| [ct, cn, cf].map(|c| x[c].parse::<f64>().unwrap()))
        .collect()
}

/// The History experiment's model values at the truth equal the forces of a trace of the same
/// reference impact at the trace's own step times, F_N and F_T. Both are dopri5 solutions at
/// rtol 1e-10, on different step grids (the history run ends a step at each sample time), so
/// they differ by the global error: a few 1e-10 of the force scale; the bound is 1e-7 of the
/// largest |F|, far below what a sample shifted by one step (forces change by ~1 % per step
/// here) or swapped F_N/F_T columns would give.
#[test]
fn history_predictions_equal_the_trace_at_its_step_times() {
    let opts = Options::new(Method::Dopri5 { tol: 1e-10 });
    let rows = trace_of_reference_impact(&opts);
    // Every 7th accepted step in contact (non-zero force), times strictly increasing.
    let picked: Vec<[f64; 3]> = rows
        .iter()
        .filter(|r| r[0] > 0.0 && r[1] != 0.0)
        .step_by(7)
        .copied()
        .collect();
    assert!(picked.len() >= 10, "{} samples", picked.len());
    let t: Vec<f64> = picked.iter().map(|r| r[0]).collect();
    let f_n: Vec<f64> = picked.iter().map(|r| r[1]).collect();
    let f_t: Vec<f64> = picked.iter().map(|r| r[2]).collect();
    assert!(f_t.iter().any(|f| f.abs() > 1e-8), "no tangential force");
    let sc = crate::objective::scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    let mut obj = Objective::from_scenario(
        &sc,
        Model::AD2,
        crate::objective::free(&[Quantity::W, Quantity::Mu]),
        vec![Experiment {
            name: "history".into(),
            weight: 1.0,
            kind: Kind::History(History {
                start: sc.start(),
                t: t.clone(),
                f_n: Some((f_n.clone(), 1e-9)),
                f_t: Some((f_t.clone(), 1e-9)),
            }),
        }],
    )
    .unwrap();
    obj.options = opts;
    let u = obj.coordinates(&p);
    let v = obj.model_values(&u).unwrap().remove(0);
    let n = t.len();
    let scale_n = f_n.iter().fold(0.0f64, |m, f| m.max(f.abs()));
    let scale_t = f_t.iter().fold(0.0f64, |m, f| m.max(f.abs()));
    for i in 0..n {
        assert!(
            (v[i] - f_n[i]).abs() <= 1e-7 * scale_n,
            "F_N at t = {:e}: history {:e}, trace {:e}",
            t[i],
            v[i],
            f_n[i]
        );
        assert!(
            (v[n + i] - f_t[i]).abs() <= 1e-7 * scale_t,
            "F_T at t = {:e}: history {:e}, trace {:e}",
            t[i],
            v[n + i],
            f_t[i]
        );
    }
}
