//! Fit every curve of a folder on its own, in parallel, through the library: what
//! `adhfit fit --batch DIR/` does, for a force map. Each curve gets its own a_F0, F_L, k_H and
//! E* (with its own contact point and baseline); the spread across curves is compared with
//! the standard errors each fit reports.
//!
//! `cargo run --release --example batch_folder [DIR]` (default `data/curves`)

use std::path::{Path, PathBuf};

use adhfit::contact::Model;
use adhfit::fit::{fit, Experiment, FitOptions, FitReport, Free, Objective, Quantity};
use adhfit::io::{read_curve, Scenario};
use rayon::prelude::*;

fn fit_one(sc: &Scenario, path: &Path) -> Result<FitReport, adhfit::Error> {
    let free = [Quantity::AF0, Quantity::FL, Quantity::KH, Quantity::EStar]
        .map(|quantity| Free {
            quantity,
            bounds: None,
        })
        .to_vec();
    let curve = read_curve(path)?;
    let obj = Objective::from_scenario(sc, Model::AD2, free, vec![Experiment::force_curve(curve)])?;
    fit(&obj, &FitOptions::default())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or("data/curves".into()));
    let sc = Scenario::load("data/scenarios/paper_silica.toml".as_ref())?;
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    files.sort();
    // One fit per curve, on all cores; a failure is kept with its file and the rest go on.
    let results: Vec<(PathBuf, Result<FitReport, adhfit::Error>)> = files
        .par_iter()
        .map(|f| (f.clone(), fit_one(&sc, f)))
        .collect();
    println!(
        "{:<32} {:>10} {:>22} {:>22} {:>12}",
        "file", "status", "F_L [nN]", "E* [GPa]", "RMS [nN]"
    );
    let mut failed = 0;
    for (f, r) in &results {
        let name = f
            .file_name()
            .map_or(String::new(), |n| n.to_string_lossy().into_owned());
        match r {
            Ok(rep) => {
                let v = |n: &str, s: f64| {
                    let e = &rep.parameters.iter().find(|(k, _)| k == n).expect(n).1;
                    format!(
                        "{:.4} ± {:.4}",
                        e.value * s,
                        e.std_error.unwrap_or(f64::NAN) * s
                    )
                };
                let status = if rep.converged {
                    "converged"
                } else {
                    "NOT conv."
                };
                failed += usize::from(!rep.converged);
                println!(
                    "{name:<32} {status:>10} {:>22} {:>22} {:>12.4}",
                    v("F_L", 1e9),
                    v("E_star", 1e-9),
                    rep.experiments[0].rms * 1e9
                );
                for w in &rep.warnings {
                    println!("    warning: {w}");
                }
            }
            Err(e) => {
                failed += 1;
                println!("{name:<32} {:>10} {e}", "failed");
            }
        }
    }
    // The curves share the scenario's parameters (data/curves/README.md): each fit should
    // land within 3 of its own standard errors of them.
    let truth = sc.scene(Model::AD2)?.params;
    for (f, r) in &results {
        let Ok(rep) = r else { continue };
        for (n, e) in &rep.parameters {
            let q: Quantity = n.parse()?;
            let t = match q {
                Quantity::AF0 => truth.a_f0,
                Quantity::FL => truth.f_l,
                Quantity::EStar => truth.e_star,
                _ => continue,
            };
            let z = (e.value - t) / e.std_error.unwrap_or(f64::NAN);
            assert!(
                z.abs() < 3.0,
                "{}: {n} is {z:.2} standard errors off",
                f.display()
            );
        }
    }
    println!("{} curves, {failed} failed or not converged", results.len());
    assert_eq!(failed, 0);
    Ok(())
}
