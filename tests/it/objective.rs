//! The objective's dual-number Jacobian against central finite differences, for every kind of
//! experiment, and over random valid parameters (proptest).

use adhfit::afm::{synthesize, SynthOptions};
use adhfit::contact::Model;
use adhfit::fit::{
    CurveTarget, Experiment, Free, History, Kind, Measured, Objective, Observable, Quantity,
};
use adhfit::impact::{Method, Options};
use adhfit::io::Scenario;
use proptest::prelude::*;

pub(crate) fn scenario() -> Scenario {
    Scenario::load("data/scenarios/paper_silica.toml".as_ref()).expect("scenario")
}

pub(crate) fn free(qs: &[Quantity]) -> Vec<Free> {
    qs.iter()
        .map(|&quantity| Free {
            quantity,
            bounds: None,
        })
        .collect()
}

/// A synthetic curve experiment of the scenario's parameters (or `p`) at `load`.
pub(crate) fn curve(
    p: &adhfit::contact::Params<f64>,
    load: f64,
    noise: f64,
    seed: u64,
) -> Experiment {
    let opts = SynthOptions {
        max_load: load,
        noise,
        seed,
        points: 400,
        contact_offset: 0.7e-9,
        force_offset: 2e-9,
        ..SynthOptions::default()
    };
    let c = synthesize(&format!("load {load:e}"), p, Model::AD2.normal, &opts).unwrap();
    Experiment {
        name: c.name.clone(),
        weight: 1.0,
        kind: Kind::ForceCurve(CurveTarget {
            curve: c,
            sigma: Some(noise.max(1e-9)),
            baseline_slope: true,
            retract_offset: true,
            range: Default::default(),
            contact: Default::default(),
            tip: None,
            jkr: false,
            baseline: Default::default(),
            weight_cp: None,
            smoothing: None,
        }),
    }
}

/// Largest entry-wise difference between the dual and the finite-difference Jacobian,
/// relative to the largest entry of its column in either (a dropped derivative, a column of
/// zero dual parts against nonzero differences, scores 1).
fn worst(obj: &Objective, u: &[f64], step: f64) -> f64 {
    let (_, jd) = obj.jacobian(u).unwrap();
    let jf = obj.jacobian_fd(u, step).unwrap();
    let rows: Vec<bool> = (0..obj.rows()).map(|i| smooth(obj, u, i)).collect();
    compare(&jd, &jf, &rows)
}

/// The comparison of [`worst`] on given matrices; `rows[i]` says whether row `i` counts.
pub(crate) fn compare(jd: &[Vec<f64>], jf: &[Vec<f64>], rows: &[bool]) -> f64 {
    let cols = jd.first().map_or(0, |r| r.len());
    let mut worst: f64 = 0.0;
    for j in 0..cols {
        let scale = jd
            .iter()
            .zip(jf)
            .map(|(d, f)| d[j].abs().max(f[j].abs()))
            .fold(0.0, f64::max);
        if scale == 0.0 {
            // Neither has a derivative here (e.g. G_eff in a normal curve): nothing to compare.
            continue;
        }
        for i in (0..jd.len()).filter(|&i| rows[i]) {
            let d = (jd[i][j] - jf[i][j]).abs() / scale;
            if d > 1e-6 {
                eprintln!("row {i} col {j}: dual {:e} fd {:e}", jd[i][j], jf[i][j]);
            }
            worst = worst.max(d);
        }
    }
    worst
}

/// The comparison can fail: a dropped derivative (a column of the dual Jacobian zeroed) and a
/// derivative off by 1e-4 are reported, while the intact Jacobian passes.
#[test]
fn jacobian_comparison_reports_a_dropped_or_wrong_column() {
    let sc = scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    let obj = Objective::from_scenario(
        &sc,
        Model::AD2,
        free(&[Quantity::AF0, Quantity::FL, Quantity::KH, Quantity::EStar]),
        vec![curve(&p, 1e-6, 0.0, 1)],
    )
    .unwrap();
    let mut u = start_coordinates(&obj);
    u[0] += 0.05;
    u[4] += 1e-3;
    let (_, jd) = obj.jacobian(&u).unwrap();
    let jf = obj.jacobian_fd(&u, 1e-6).unwrap();
    let rows: Vec<bool> = (0..obj.rows()).map(|i| smooth(&obj, &u, i)).collect();
    assert!(compare(&jd, &jf, &rows) < 1e-6);
    for j in 0..obj.cols() {
        let mut dropped = jd.clone();
        dropped.iter_mut().for_each(|r| r[j] = 0.0);
        assert!(
            compare(&dropped, &jf, &rows) > 0.1,
            "column {j} dropped passed"
        );
        let mut off = jd.clone();
        off.iter_mut().for_each(|r| r[j] *= 1.0 + 1e-4);
        assert!(compare(&off, &jf, &rows) > 1e-5, "column {j} scaled passed");
    }
}

/// Whether residual `i` is a smooth function of the coordinates within reach of the finite
/// differences: curve points farther than 1e-3 of the curve's range from the kinks of the
/// law (h = 0, where F_H ∝ h^{3/2}, and the cut-off h = −a_F0). Closer, the central
/// difference's own error (∝ (step/h)² near h^{3/2}) exceeds the 1e-6 being tested.
fn smooth(obj: &Objective, u: &[f64], i: usize) -> bool {
    let p = obj.params(u);
    for (k, e) in obj.experiments.iter().enumerate() {
        let rows = obj.rows_of(k);
        if rows.contains(&i) {
            let Kind::ForceCurve(t) = &e.kind else {
                return true;
            };
            let h = &t.curve.h;
            let span = h.iter().fold(f64::MIN, |a, &x| a.max(x))
                - h.iter().fold(f64::MAX, |a, &x| a.min(x));
            let x = h[obj.selected(k)[i - rows.start]] - obj.nuisance_values(k, u)[0];
            let m = 1e-3 * span;
            return x.abs() > m && (x + p.a_f0).abs() > m;
        }
    }
    true
}

fn start_coordinates(obj: &Objective) -> Vec<f64> {
    adhfit::fit::initial_coordinates(obj, &Default::default())
}

#[test]
fn curve_jacobian_equals_finite_differences() {
    let sc = scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    let obj = Objective::from_scenario(
        &sc,
        Model::AD2,
        free(&[Quantity::AF0, Quantity::FL, Quantity::KH, Quantity::EStar]),
        vec![curve(&p, 1e-6, 0.0, 1)],
    )
    .unwrap();
    // Off the data's own optimum, and the contact point (guessed at a data point, where the
    // force has a kink) moved between two points, so every residual is smooth nearby.
    let mut u = start_coordinates(&obj);
    u[0] += 0.05;
    u[3] -= 0.1;
    u[4] += 1e-3;
    let w = worst(&obj, &u, 1e-6);
    assert!(w < 1e-6, "worst relative difference {w:e}");
}

#[test]
fn critical_velocity_and_impact_jacobians_equal_finite_differences() {
    let sc = scenario();
    let s = sc.scene(Model::AD2).unwrap();
    let start = sc.start();
    let m = |v: f64| Measured::new("x", v, 0.01 * v.abs().max(1e-3)).unwrap();
    let experiments = vec![
        Experiment::critical_velocity(m(0.7)),
        Experiment {
            name: "impact".into(),
            weight: 2.0,
            kind: Kind::Impact {
                start,
                targets: vec![
                    (Observable::Restitution, m(0.7)),
                    (Observable::TangentialVelocity, m(0.8)),
                    (Observable::Spin, m(-3e5)),
                    (Observable::ContactDuration, m(4e-9)),
                ],
            },
        },
    ];
    let obj = Objective::from_scenario(
        &sc,
        Model::AD2,
        free(&[
            Quantity::W,
            Quantity::FL,
            Quantity::EStar,
            Quantity::GEff,
            Quantity::Mu,
            Quantity::AF0,
        ]),
        experiments,
    )
    .unwrap();
    let mut obj = obj;
    // Finite differences of an adaptive integration are only as good as its tolerance.
    obj.options = Options::new(Method::Dopri5 { tol: 1e-12 });
    let u = obj.coordinates(&s.params);
    let w = worst(&obj, &u, 1e-4);
    assert!(w < 1e-6, "worst relative difference {w:e}");
}

#[test]
fn history_jacobian_equals_finite_differences() {
    let sc = scenario();
    let start = sc.start();
    // Sample times across the contact (t_L ≈ 0.34 ns, t_A ≈ 4.33 ns) and after it (zero force).
    let t: Vec<f64> = (1..=25).map(|i| i as f64 * 0.2e-9).collect();
    let n = t.len();
    let h = History {
        start,
        t,
        f_n: Some((vec![0.0; n], 1e-7)),
        f_t: Some((vec![0.0; n], 1e-7)),
    };
    let obj = Objective::from_scenario(
        &sc,
        Model::AD2,
        free(&[Quantity::GEff, Quantity::Mu, Quantity::W]),
        vec![Experiment {
            name: "history".into(),
            weight: 1.0,
            kind: Kind::History(h),
        }],
    )
    .unwrap();
    let p = sc.scene(Model::AD2).unwrap().params;
    let mut obj = obj;
    obj.options = Options::new(Method::Dopri5 { tol: 1e-12 });
    let u = obj.coordinates(&p);
    let w = worst(&obj, &u, 1e-4);
    assert!(w < 1e-6, "worst relative difference {w:e}");
}

proptest! {
    #![proptest_config(crate::common::proptest_config(12))]
    /// Random valid parameters: the curve objective's Jacobian (four physical parameters and
    /// four nuisance) equals central differences.
    #[test]
    fn curve_jacobian_over_random_parameters(
        la in -0.7f64..0.7, lf in -0.7f64..0.7, lw in -0.7f64..0.7, le in -1.0f64..1.0,
        load in 0.2e-6f64..3e-6,
    ) {
        let sc = scenario();
        let mut p = sc.scene(Model::AD2).unwrap().params;
        p.a_f0 *= la.exp();
        p.f_l *= lf.exp();
        p.w *= lw.exp();
        p.e_star *= le.exp();
        let obj = Objective::from_scenario(
            &sc,
            Model::AD2,
            free(&[Quantity::AF0, Quantity::FL, Quantity::W, Quantity::EStar]),
            vec![curve(&p, load, 0.0, 3)],
        )
        .unwrap();
        let mut u = start_coordinates(&obj);
        u[1] += 0.03;
        u[4] += 1e-3;
        let w = worst(&obj, &u, 1e-6);
        prop_assert!(w < 1e-6, "worst relative difference {:e}", w);
    }
}
