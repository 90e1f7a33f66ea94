//! Fit defects of issue 11: bounds that bind, settings checked before fitting, the iteration
//! limit, implausible units, and the options no other test exercised (`--initial`,
//! `--starts`, `--noise`, `--retract-offset`, exit 1).

use std::path::{Path, PathBuf};

use adhfit::contact::model::Model;
use adhfit::fit::{
    fit, Bounds, Experiment, FitOptions, FitPlan, FitReport, Free, Objective, Quantity,
};
use adhfit::io::scenario::Scenario;

const SILICA: &str = "data/scenarios/paper_silica.toml";
const CURVE_1UN: &str = "data/curves/silica_1uN.csv";

/// A plan on the silica scenario freeing `free`, with `bounds`.
fn plan(free: &[Quantity], bounds: &[(Quantity, Bounds)]) -> FitPlan {
    FitPlan {
        scenario: Some(SILICA.into()),
        free: free.to_vec(),
        bounds: bounds.to_vec(),
        ..FitPlan::default()
    }
}

/// The objective and options of `plan` on `curves`.
fn objective(plan: &FitPlan, curves: &[&str]) -> (Objective, FitOptions) {
    let curves: Vec<PathBuf> = curves.iter().map(PathBuf::from).collect();
    plan.prepare().unwrap().objective(&curves).unwrap()
}

/// The fitted value of `name`.
fn value(r: &FitReport, name: &str) -> f64 {
    r.parameters
        .iter()
        .find(|(n, _)| n == name)
        .unwrap()
        .1
        .value
}

/// The report as JSON (the `--output` layout).
fn json(r: &FitReport) -> serde_json::Value {
    serde_json::to_value(r).unwrap()
}

/// Item 1: with F_L bounded to [1, 3] nN the data want F_L ≈ 4.7 nN (the unbounded fit), so
/// the constrained minimum is on the upper bound. The fit must end there, with a cost no
/// higher than that of a fit with F_L fixed at 3 nN in the scenario (an independent objective
/// that has only a_F0 free), and report F_L as at its bound, not as undetermined.
#[test]
fn a_bound_that_binds_is_reached_and_reported() {
    let bounds = [(Quantity::FL, Bounds { lo: 1e-9, hi: 3e-9 })];
    let (obj, opts) = objective(&plan(&[Quantity::AF0, Quantity::FL], &bounds), &[CURVE_1UN]);
    let r = fit(&obj, &opts).unwrap();
    // F_L fixed at the bound in the scenario instead.
    let mut sc = Scenario::load(SILICA.as_ref()).unwrap();
    sc.contact.adhesion_force_n = 3e-9;
    let curve = adhfit::io::read_curve_with(Path::new(CURVE_1UN), &Default::default()).unwrap();
    let a_f0 = vec![Free {
        quantity: Quantity::AF0,
        bounds: None,
    }];
    let fixed_obj =
        Objective::from_scenario(&sc, Model::AD2, a_f0, vec![Experiment::force_curve(curve)])
            .unwrap();
    let fixed = fit(&fixed_obj, &FitOptions::default()).unwrap();
    assert!(fixed.converged, "{}", fixed.reason);
    assert!(
        r.cost <= fixed.cost * (1.0 + 1e-9),
        "bounded fit cost {} > cost {} with F_L fixed at the bound",
        r.cost,
        fixed.cost
    );
    let fl = value(&r, "F_L");
    assert!((fl / 3e-9 - 1.0).abs() < 1e-9, "F_L = {fl:e}");
    let j = json(&r);
    assert_eq!(j["parameters"]["F_L"]["at_bound"], "upper", "{j:#}");
    assert!(j["parameters"]["a_F0"]["at_bound"].is_null());
    assert!(r.converged, "{}", r.reason);
    assert!(
        r.warnings.iter().any(|w| w.contains("upper bound")),
        "{:?}",
        r.warnings
    );
    for w in &r.warnings {
        assert!(
            !w.contains("no experiment depends") && !w.contains("not determine"),
            "{w}"
        );
    }
    // a_F0 keeps a standard error (conditional on F_L at the bound).
    let a = &r.parameters[0].1;
    assert!(a.std_error.is_some_and(|s| s > 0.0 && s < 0.01 * a.value));
    assert!(!r.table().contains("undetermined"), "{}", r.table());
}
