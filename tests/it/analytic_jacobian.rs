//! The closed-form force-curve Jacobian (`Objective::jacobian_rows`) against the dual-number
//! reference (`Objective::jacobian_dual_rows`) to 1e-10 relative, for every model a fit offers
//! (hertz, dmt, ad and the presets AnD, AD1, AD2), on paths with several loading, unloading
//! and reloading cycles, at the start coordinates (a contact point guessed at a data point: a
//! point exactly at the switch h = 0) and off them, with every nuisance; and against central
//! differences over random parameters (proptest).

use crate::objective::{compare, scenario};
use adhfit::afm::ForceCurve;
use adhfit::contact::{path_force, Model};
use adhfit::fit::{
    initial_coordinates, Bounds, CurveTarget, Experiment, FitModel, FitRange, Free, Kind,
    Objective, Quantity, Rows, Segments, Setup,
};
use proptest::prelude::*;

/// Overlaps [m] of a path of `cycles` loading cycles of growing depth, each unloaded partly,
/// reloaded past its turning point, then unloaded into detachment, re-touching once before
/// leaving the range; then a retract. `a` is the adhesion distance [m].
fn cycling_path(a: f64, cycles: usize) -> (Vec<f64>, usize) {
    let mut h: Vec<f64> = Vec::new();
    let ramp = |h: &mut Vec<f64>, from: f64, to: f64, n: usize| {
        h.extend((0..n).map(|i| from + (to - from) * i as f64 / n as f64));
    };
    for c in 0..cycles {
        let top = (1.0 + c as f64) * 0.8e-9;
        ramp(&mut h, -2.0 * a, top, 60);
        ramp(&mut h, top, 0.4 * top, 30);
        ramp(&mut h, 0.4 * top, 1.3 * top, 30);
        ramp(&mut h, 1.3 * top, -0.5 * a, 40);
        ramp(&mut h, -0.5 * a, 0.2 * top, 15);
        ramp(&mut h, 0.2 * top, -2.0 * a, 30);
    }
    let retract_start = h.len();
    ramp(&mut h, -2.0 * a, 2.5e-9, 80);
    ramp(&mut h, 2.5e-9, -2.5 * a, 80);
    // The last ramp's end point, so that the retract leaves the range.
    h.push(-2.5 * a);
    let n = h.len();
    // A retract_start past the cycles: the retract offset covers the last loop only.
    (h, retract_start.min(n - 10))
}

/// A force-curve experiment on `h` with the force of `p` under `model`, offset by
/// `offset` [m] in data coordinates, with slope and retract offset nuisances as asked.
fn experiment(
    h: Vec<f64>,
    retract_start: usize,
    f: Vec<f64>,
    nuisances: bool,
    segments: Segments,
) -> Experiment {
    let c = ForceCurve::new("cycles", h, f, retract_start).unwrap();
    Experiment {
        name: c.name.clone(),
        weight: 1.3,
        kind: Kind::ForceCurve(CurveTarget {
            curve: c,
            sigma: Some(2e-9),
            baseline_slope: nuisances,
            retract_offset: nuisances,
            range: FitRange {
                segments,
                ..Default::default()
            },
            contact: Default::default(),
            tip: None,
            jkr: false,
            baseline: Default::default(),
            weight_cp: None,
            smoothing: None,
        }),
    }
}

/// The objective of `model` with `free` free on the cycling path (several cycles), data from
/// the scenario's parameters with a contact offset and a little waviness.
fn objective(model: FitModel, free: &[Free], nuisances: bool, segments: Segments) -> Objective {
    let sc = scenario();
    let setup = Setup::Scenario {
        path: "data/scenarios/paper_silica.toml".into(),
        scenario: Box::new(sc),
    };
    let parts = setup.parts(model, free).unwrap();
    let p = parts.scene.params;
    let (h, rs) = cycling_path(p.a_f0, 3);
    let mut f = path_force(&p, model.contact().normal, &h);
    for (i, v) in f.iter_mut().enumerate() {
        *v += 1e-9 * (i as f64 * 0.37).sin() + 3e-9;
    }
    let hd: Vec<f64> = h.iter().map(|x| x + 0.4e-9).collect();
    let e = experiment(hd, rs, f, nuisances, segments);
    Objective::new(parts.set, parts.scene, parts.options, vec![e])
        .unwrap()
        .with_model(model)
}

/// Largest entry-wise difference between `a` and `b` relative to the larger of the two,
/// with an absolute floor of 1e-13 of the column's largest entry (entries that cancel to
/// rounding in one and are exactly 0 in the other).
fn worst(a: &Rows, b: &Rows) -> f64 {
    let cols = a.cols();
    let mut scale = vec![0.0f64; cols];
    for (ra, rb) in a.iter().zip(b.iter()) {
        for j in 0..cols {
            scale[j] = scale[j].max(ra[j].abs()).max(rb[j].abs());
        }
    }
    let mut worst: f64 = 0.0;
    for (i, (ra, rb)) in a.iter().zip(b.iter()).enumerate() {
        for j in 0..cols {
            let d = (ra[j] - rb[j]).abs()
                / (ra[j].abs().max(rb[j].abs()) + 1e-13 * scale[j]).max(f64::MIN_POSITIVE);
            if d > 1e-10 {
                eprintln!("row {i} col {j}: analytic {:e} dual {:e}", ra[j], rb[j]);
            }
            worst = worst.max(d);
        }
    }
    worst
}

fn frees(qs: &[Quantity]) -> Vec<Free> {
    crate::objective::free(qs)
}

/// Every model with the parameters it can free.
fn cases() -> Vec<(FitModel, Vec<Free>)> {
    use Quantity::*;
    let adhesive = [AF0, FL, KH, EStar];
    vec![
        (FitModel::Hertz, frees(&[EStar])),
        (FitModel::Hertz, frees(&[E])),
        (FitModel::Dmt, frees(&[AF0, FL, EStar])),
        (FitModel::Ad, frees(&adhesive)),
        (FitModel::Ad, frees(&[AF0, FL, W, E])),
        (FitModel::Preset(Model::AND), frees(&adhesive)),
        (FitModel::Preset(Model::AD1), frees(&[W, EStar, FL])),
        (FitModel::Preset(Model::AD2), frees(&adhesive)),
        // Parameters a curve does not see: zero columns in both.
        (FitModel::Preset(Model::AD2), frees(&[AF0, GEff, Mu, EStar])),
    ]
}

fn check(obj: &Objective, u: &[f64], what: &str) {
    let (ra, ja) = obj.jacobian_rows(u).unwrap();
    let (rd, jd) = obj.jacobian_dual_rows(u).unwrap();
    // The closed form evaluates the f64 laws themselves; the dual numbers' real parts round
    // their divisions differently (to 1e-15).
    assert_eq!(
        ra,
        obj.residuals(u).unwrap(),
        "{what}: residuals differ from residuals()"
    );
    for (a, d) in ra.iter().zip(&rd) {
        assert!(
            (a - d).abs() <= 1e-12 * a.abs().max(1.0),
            "{what}: residual {a} vs dual {d}"
        );
    }
    let w = worst(&ja, &jd);
    assert!(w <= 1e-10, "{what}: worst relative difference {w:e}");
}

#[test]
fn closed_form_jacobian_equals_dual_numbers_for_every_model() {
    for (model, free) in cases() {
        for nuisances in [false, true] {
            for segments in [Segments::Both, Segments::Approach, Segments::Retract] {
                let obj = objective(model, &free, nuisances, segments);
                let u = initial_coordinates(&obj, &Default::default());
                let what = format!("{} {:?} {nuisances} {segments:?}", model.name(), free);
                check(&obj, &u, &format!("{what} at the start"));
                let mut v = u.clone();
                v[0] += 0.07;
                let np = obj.set.len();
                v[np] += 0.3e-3;
                check(&obj, &v, &format!("{what} moved"));
            }
        }
    }
}

#[test]
fn closed_form_jacobian_at_and_beyond_bounds() {
    // A coordinate beyond its box maps to the bound with zero derivative; at the bound the
    // derivative is that of exp: both as the dual path has them.
    let mut free = frees(&[Quantity::AF0, Quantity::FL, Quantity::KH, Quantity::EStar]);
    free[1].bounds = Some(Bounds { lo: 1e-9, hi: 1e-7 });
    let obj = objective(FitModel::Ad, &free, true, Segments::Both);
    let mut u = initial_coordinates(&obj, &Default::default());
    for x in [1e-7f64.ln(), 1e-7f64.ln() + 0.1, 1e-9f64.ln() - 0.1] {
        u[1] = x;
        check(&obj, &u, &format!("F_L coordinate {x}"));
    }
}

proptest! {
    #![proptest_config(crate::common::proptest_config(12))]
    /// Random parameters on the cycling path: the closed-form Jacobian equals the dual one
    /// and central differences (on the rows away from the kinks).
    #[test]
    fn closed_form_jacobian_over_random_parameters(
        la in -0.5f64..0.5, lf in -0.7f64..0.7, lk in -0.7f64..0.7, le in -0.7f64..0.7,
        de in -0.2f64..0.2,
    ) {
        let free = frees(&[Quantity::AF0, Quantity::FL, Quantity::KH, Quantity::EStar]);
        let obj = objective(FitModel::Ad, &free, true, Segments::Both);
        let mut u = initial_coordinates(&obj, &Default::default());
        for (x, d) in u.iter_mut().zip([la, lf, lk, le]) {
            *x += d;
        }
        u[4] += de * 1e-2;
        check(&obj, &u, "random");
        let (_, ja) = obj.jacobian(&u).unwrap();
        let jf = obj.jacobian_fd(&u, 1e-6).unwrap();
        let p = obj.params(&u);
        let Kind::ForceCurve(t) = &obj.experiments[0].kind else { unreachable!() };
        let c = obj.nuisance_values(0, &u)[0];
        // Rows whose overlap is within 1e-11 m of a kink (0, −a_F0) or whose neighbour is a
        // turning point within reach of the step are left out.
        let rows: Vec<bool> = obj.selected(0).iter().map(|&i| {
            let x = t.curve.h[i] - c;
            x.abs() > 1e-11 && (x + p.a_f0).abs() > 1e-11
        }).collect();
        let w = compare(&ja, &jf, &rows);
        prop_assert!(w < 1e-5, "worst relative difference against differences {:e}", w);
    }
}
