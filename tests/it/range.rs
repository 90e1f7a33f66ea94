//! Fitting ranges: points outside a curve's range leave the fit untouched, while the whole
//! path is still simulated (so the retract branch keeps the maximum overlap reached).

use adhfit::afm::features;
use adhfit::contact::Model;
use adhfit::fit::{fit, Experiment, FitOptions, FitRange, Kind, Objective, Quantity, Segments};

use crate::objective::{curve, free, scenario};

const NORMAL: [Quantity; 4] = [Quantity::AF0, Quantity::FL, Quantity::KH, Quantity::EStar];

/// A noise-free curve whose points deeper than 60 % of its maximum indentation (past the
/// estimated contact point) are corrupted by +30 % of the force, and that indentation [m].
fn corrupted(load: f64, seed: u64) -> (Experiment, f64) {
    let p = scenario().scene(Model::AD2).unwrap().params;
    let mut e = curve(&p, load, 0.0, seed);
    let Kind::ForceCurve(t) = &mut e.kind else {
        unreachable!()
    };
    t.baseline_slope = false;
    t.retract_offset = false;
    let ft = features(&t.curve, 1e-9);
    let m = 0.6 * ft.h_u;
    for (h, f) in t.curve.h.iter().zip(t.curve.force.iter_mut()) {
        if h - ft.contact > m {
            *f *= 1.3;
        }
    }
    (e, m)
}

fn fitted(ex: Vec<Experiment>) -> (Objective, adhfit::fit::FitReport) {
    let sc = scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    let obj = Objective::from_scenario(&sc, Model::AD2, free(&NORMAL), ex).unwrap();
    let initial = NORMAL
        .iter()
        .enumerate()
        .map(|(i, &q)| (q, obj.set.value_of(&p, q) * [1.5, 0.7][i % 2]))
        .collect();
    let r = fit(
        &obj,
        &FitOptions {
            initial,
            ..FitOptions::default()
        },
    )
    .unwrap();
    (obj, r)
}

fn worst_relative_error(obj: &Objective, r: &adhfit::fit::FitReport) -> f64 {
    let p = scenario().scene(Model::AD2).unwrap().params;
    NORMAL
        .iter()
        .map(|&q| {
            let truth = obj.set.value_of(&p, q);
            let v = r
                .parameters
                .iter()
                .find(|(n, _)| n == q.name())
                .unwrap()
                .1
                .value;
            ((v - truth) / truth).abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn points_beyond_the_maximum_indentation_do_not_enter_the_fit() {
    let (mut a, ma) = corrupted(0.5e-6, 1);
    let (mut b, mb) = corrupted(2e-6, 2);
    // Unmasked, the corruption biases the fit: the test below can fail.
    let (obj, r) = fitted(vec![a.clone(), b.clone()]);
    assert!(
        worst_relative_error(&obj, &r) > 1e-2,
        "the corruption should bias an unmasked fit"
    );
    for (e, m) in [(&mut a, ma), (&mut b, mb)] {
        if let Kind::ForceCurve(t) = &mut e.kind {
            t.range = FitRange {
                max_indentation: Some(m),
                ..FitRange::default()
            };
        }
    }
    let (obj, r) = fitted(vec![a, b]);
    assert!(r.converged, "{}", r.reason);
    // The kept points include the unloading below 60 % of h_U, whose branch depends on the
    // maximum overlap reached in the excluded part: only a simulation of the whole path
    // fits them to 1e-6.
    let err = worst_relative_error(&obj, &r);
    assert!(err < 1e-6, "masked fit off by {err:e}");
    for (k, ex) in r.experiments.iter().enumerate() {
        let Kind::ForceCurve(t) = &obj.experiments[k].kind else {
            unreachable!()
        };
        assert_eq!(ex.points, obj.selected(k).len());
        assert!(ex.points < t.curve.h.len() && ex.points > t.curve.h.len() / 4);
    }
}

#[test]
fn a_retract_only_fit_recovers_the_hysteresis() {
    let p = scenario().scene(Model::AD2).unwrap().params;
    let ex: Vec<Experiment> = [(0.5e-6, 3), (2e-6, 4)]
        .into_iter()
        .map(|(l, s)| {
            let mut e = curve(&p, l, 0.0, s);
            if let Kind::ForceCurve(t) = &mut e.kind {
                t.baseline_slope = false;
                t.retract_offset = false;
                t.range.segments = Segments::Retract;
            }
            e
        })
        .collect();
    let (obj, r) = fitted(ex);
    assert!(r.converged, "{}", r.reason);
    let Kind::ForceCurve(t) = &obj.experiments[0].kind else {
        unreachable!()
    };
    assert_eq!(obj.selected(0)[0], t.curve.retract_start);
    assert_eq!(
        r.experiments[0].points,
        t.curve.h.len() - t.curve.retract_start
    );
    // The retract alone carries k_H through the unloading and the pull-off; a_F0 and F_L
    // are left to the jump-off tail, so only the well-determined ones are checked tightly.
    let kh = r
        .parameters
        .iter()
        .find(|(n, _)| n == "k_H")
        .unwrap()
        .1
        .value;
    let truth = obj.set.value_of(&p, Quantity::KH);
    assert!(
        ((kh - truth) / truth).abs() < 1e-4,
        "k_H {kh:e} vs {truth:e}"
    );
}

#[test]
fn a_range_that_keeps_too_few_points_is_refused_with_the_estimate() {
    let p = scenario().scene(Model::AD2).unwrap().params;
    let mut e = curve(&p, 1e-6, 0.0, 5);
    if let Kind::ForceCurve(t) = &mut e.kind {
        t.range.force_window = Some((1e3, 2e3));
    }
    let err = Objective::from_scenario(&scenario(), Model::AD2, free(&NORMAL), vec![e])
        .unwrap_err()
        .to_string();
    assert!(err.contains("fitting range keeps 0 of"), "{err}");
    assert!(err.contains("estimated contact point"), "{err}");
}
