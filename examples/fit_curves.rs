//! Fit the shipped synthetic AFM curves (three loads) through the library: read the curves,
//! free four parameters on top of the scenario, fit, and print the report.
//!
//! `cargo run --release --example fit_curves`

use adhfit::contact::Model;
use adhfit::fit::{fit, Experiment, FitOptions, Free, Objective, Quantity};
use adhfit::io::{read_curve, Scenario};

fn main() -> Result<(), adhfit::Error> {
    let scenario = Scenario::load("data/scenarios/paper_silica.toml".as_ref())?;
    let mut experiments = Vec::new();
    for load in ["0.5", "1", "2"] {
        let path = format!("data/curves/silica_{load}uN.csv");
        experiments.push(Experiment::force_curve(read_curve(path.as_ref())?));
    }
    let free = [Quantity::AF0, Quantity::FL, Quantity::KH, Quantity::EStar]
        .map(|quantity| Free {
            quantity,
            bounds: None,
        })
        .to_vec();
    let objective = Objective::from_scenario(&scenario, Model::AD2, free, experiments)?;
    let report = fit(&objective, &FitOptions::default())?;
    print!("{}", report.table());
    // The curves were made with the scenario's own values (data/curves/README.md).
    let truth = scenario.scene(Model::AD2)?.params;
    for (name, e) in &report.parameters {
        let q: Quantity = name.parse()?;
        let t = objective.set.value_of(&truth, q);
        let z = (e.value - t) / e.std_error.unwrap_or(f64::NAN);
        println!("{name}: truth {t:.6e}, fitted − truth = {z:+.2} standard errors");
        assert!(z.abs() < 3.0, "{name} outside 3 standard errors");
    }
    assert!(report.converged);
    Ok(())
}
