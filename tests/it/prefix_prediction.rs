//! The fit evaluates each curve only up to its last point in the fitting range
//! (`Measurement::predict_first`: a path's force depends on the points before it only). Its
//! residuals (bit for bit), the residuals of its Jacobian pass (to rounding), and the cost the
//! fit reports (1e-12) must equal those of the whole prediction (`Objective::predictions`, which predicts every point and
//! selects afterwards), on the shipped real curves (Hertz fits, approach only: the retract is
//! no longer predicted) and the shipped synthetic ones (AD2 fits of approach and retract).

use adhfit::fit::{fit, FitModel, FitPlan, Objective, Quantity};
use adhfit::io::ProbeSettings;
use std::path::PathBuf;

/// Residuals from the whole prediction of every experiment.
fn careful_residuals(obj: &Objective, u: &[f64]) -> Vec<f64> {
    let pred = obj.predictions(u).unwrap();
    let mut r = Vec::new();
    for (k, m) in pred.iter().enumerate() {
        let (data, scale) = obj.data(k);
        r.extend((m.iter().zip(data).zip(scale)).map(|((m, d), s)| (m - d) * s));
    }
    r
}

fn check(plan: &FitPlan, files: &[&str]) {
    let prepared = plan.prepare().unwrap();
    let paths: Vec<PathBuf> = files.iter().map(PathBuf::from).collect();
    let curves = prepared.read(&paths).unwrap();
    let (obj, opts) = prepared.objective_for(curves).unwrap();
    let report = fit(&obj, &opts).unwrap();
    let u0 = adhfit::fit::initial_coordinates(&obj, &opts);
    for u in [&u0, &report.solution] {
        let careful = careful_residuals(&obj, u);
        // The f64 pass bit for bit; the dual pass's real parts to rounding (dual arithmetic
        // orders its operations differently: a last-bit difference in a residual of 0.5).
        for (name, fast, tol) in [
            ("residuals", obj.residuals(u).unwrap(), 0.0),
            ("jacobian pass", obj.jacobian_rows(u).unwrap().0, 1e-13),
        ] {
            assert_eq!(fast.len(), careful.len(), "{files:?} {name}");
            for (i, (a, b)) in fast.iter().zip(&careful).enumerate() {
                assert!(
                    (a - b).abs() <= tol * b.abs().max(1.0),
                    "{files:?} {name} row {i}: {a:e} vs {b:e}"
                );
            }
        }
    }
    let cost = 0.5
        * careful_residuals(&obj, &report.solution)
            .iter()
            .map(|r| r * r)
            .sum::<f64>();
    assert!(
        (report.cost - cost).abs() <= 1e-12 * cost,
        "{files:?}: {} vs {cost}",
        report.cost
    );
}

#[test]
fn the_shortened_prediction_equals_the_whole_one_on_the_shipped_curves() {
    let hertz = FitPlan {
        probe: ProbeSettings {
            radius_m: Some(5e-6),
            ..ProbeSettings::default()
        },
        model: Some(FitModel::Hertz),
        free: vec![Quantity::E],
        ..FitPlan::default()
    };
    for file in [
        "data/jpk/fmt-jpk-fd_spot3-0192.jpk-force",
        "data/jpk/force-save-example.jpk-force",
        "data/jpk/fmt-jpk-fd_flipsign_2015.05.22-15.31.49.352.jpk-force",
    ] {
        check(&hertz, &[file]);
    }
    let silica = FitPlan {
        scenario: Some("data/scenarios/paper_silica.toml".into()),
        free: vec![Quantity::AF0, Quantity::FL, Quantity::KH, Quantity::EStar],
        ..FitPlan::default()
    };
    check(
        &silica,
        &[
            "data/curves/silica_0.5uN.csv",
            "data/curves/silica_1uN.csv",
            "data/curves/silica_2uN.csv",
        ],
    );
}
