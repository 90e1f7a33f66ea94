//! A fit described by files and settings, as a front end gives them: [`FitPlan`] turns curve
//! files, an experiment file, a scenario, a model, free quantities with bounds, curve options
//! (noise, nuisances, fitting range, reading) and optimiser settings into an [`Objective`]
//! and [`FitOptions`]. The command line parses its flags into a plan, `--batch` runs one plan
//! per curve, and the Python bindings build the same plan; none of them repeats this logic.
//!
//! Two steps: [`FitPlan::prepare`] reads and checks everything but the curves (so that a batch
//! refuses a bad setting once instead of failing every curve), [`Prepared::objective`] then
//! reads the curves and builds the objective.

use std::path::{Path, PathBuf};

use crate::contact::model::Model;
use crate::error::{Error, Result};
use crate::fit::experiment::{CurveTarget, Experiment, FitRange, Kind, Measured};
use crate::fit::objective::Objective;
use crate::fit::options::FitOptions;
use crate::fit::quantity::{Bounds, Free, ParameterSet, Quantity};
use crate::io::experiment::ExperimentFile;
use crate::io::scenario::Scenario;
use crate::io::{read_curve_with, ReadOptions};

/// How the curves given to the plan (not those of an experiment file) are fitted and read.
#[derive(Clone, Debug, Default)]
pub struct CurveOptions {
    /// Force noise σ [N]; `None`: estimated from each curve.
    pub noise: Option<f64>,
    /// Also fit a baseline slope [N/m].
    pub baseline_slope: bool,
    /// Also fit a separate baseline offset [N] of the retract segment (cantilever drag).
    pub retract_offset: bool,
    /// Which points enter the fit.
    pub range: FitRange,
    /// Spring constant [N/m] for raw AFM heights and the row stride.
    pub read: ReadOptions,
}

/// A fit as files and settings.
#[derive(Clone, Debug, Default)]
pub struct FitPlan {
    /// Scenario with the fixed parameters; `None`: the one the experiment file names.
    pub scenario: Option<PathBuf>,
    /// Experiment file (TOML) listing curves, targets, weights, bounds.
    pub experiment: Option<PathBuf>,
    /// Contact model; `None`: the experiment file's, else AD2.
    pub model: Option<Model>,
    /// Free quantities; empty: the experiment file's list.
    pub free: Vec<Quantity>,
    /// Bounds [SI] of free quantities, replacing the experiment file's for the same quantity.
    pub bounds: Vec<(Quantity, Bounds)>,
    /// Options of the curves given to [`Prepared::objective`].
    pub curve: CurveOptions,
    /// A critical sticking velocity v ± σ [m/s] to fit as well.
    pub critical_velocity: Option<Measured>,
    /// Starting values [SI] that override the data-derived guess.
    pub initial: Vec<(Quantity, f64)>,
    /// Iteration limit per start; `None`: the experiment file's, else the default.
    pub max_iterations: Option<u64>,
    /// Number of starts; `None`: the experiment file's, else 1.
    pub starts: Option<usize>,
    /// Seed of the multi-start scan.
    pub seed: u64,
    /// Print each iteration to stderr.
    pub verbose: bool,
}

/// A plan whose settings have been read and checked: everything but the curves.
#[derive(Clone, Debug)]
pub struct Prepared<'a> {
    /// The plan.
    pub plan: &'a FitPlan,
    /// The experiment file, with its path.
    pub file: Option<(ExperimentFile, PathBuf)>,
    /// Path of the scenario used.
    pub scenario_path: PathBuf,
    /// The scenario.
    pub scenario: Scenario,
    /// The model.
    pub model: Model,
    /// The free quantities with their bounds.
    pub free: Vec<Free>,
}

/// `e` as a refusal of the scenario at `path` ("scenario PATH: why").
fn in_scenario(path: &Path) -> impl Fn(Error) -> Error + '_ {
    move |e| Error::setting(format!("scenario {}", path.display()), e.to_string())
}

impl FitPlan {
    /// Reads the experiment file and the scenario, resolves the model and the free quantities
    /// with their bounds, and checks their combination against the scenario (W and k_H, E and
    /// E*, ...).
    pub fn prepare(&self) -> Result<Prepared<'_>> {
        let file = match &self.experiment {
            Some(p) => Some((ExperimentFile::load(p)?, p.clone())),
            None => None,
        };
        let scenario_path = match (&self.scenario, &file) {
            (Some(p), _) => p.clone(),
            (None, Some((f, p))) => match &f.scenario {
                Some(s) => p.parent().unwrap_or(Path::new(".")).join(s),
                None => {
                    return Err(Error::setting(
                        "",
                        "give --scenario (the experiment file names none)",
                    ))
                }
            },
            (None, None) => return Err(Error::setting("", "give --scenario SCENARIO.toml")),
        };
        let scenario = Scenario::load(&scenario_path)?;
        let model = match (self.model, file.as_ref().and_then(|(f, _)| f.model)) {
            (Some(m), _) | (None, Some(m)) => m,
            (None, None) => Model::AD2,
        };
        let mut quantities = self.free.clone();
        if quantities.is_empty() {
            if let Some((f, _)) = &file {
                quantities = f
                    .free
                    .iter()
                    .flatten()
                    .map(|n| n.parse())
                    .collect::<Result<_>>()?;
            }
        }
        let mut bounds: Vec<(Quantity, Bounds)> = match &file {
            Some((f, p)) => f.bounds(p)?,
            None => vec![],
        };
        for &(q, b) in &self.bounds {
            bounds.retain(|(x, _)| *x != q);
            bounds.push((q, b));
        }
        let free: Vec<Free> = quantities
            .into_iter()
            .map(|quantity| {
                let bounds = bounds.iter().find(|(q, _)| *q == quantity).map(|b| b.1);
                Free { quantity, bounds }
            })
            .collect();
        // The combination of free parameters against the scenario (W and k_H, E and E*, ...).
        let base = scenario
            .scene(model)
            .map_err(in_scenario(&scenario_path))?
            .params;
        ParameterSet::new(&scenario, base, free.clone())?;
        Ok(Prepared {
            plan: self,
            file,
            scenario_path,
            scenario,
            model,
            free,
        })
    }
}

impl Prepared<'_> {
    /// Reads `curves` (one experiment each, with the plan's curve options), adds the
    /// experiment file's experiments and the critical velocity, and builds the objective and
    /// the optimiser options.
    pub fn objective(&self, curves: &[PathBuf]) -> Result<(Objective, FitOptions)> {
        let plan = self.plan;
        let o = &plan.curve;
        let mut experiments = Vec::new();
        for p in curves {
            let curve = read_curve_with(p, &o.read)?;
            experiments.push(Experiment {
                name: curve.name.clone(),
                weight: 1.0,
                kind: Kind::ForceCurve(CurveTarget {
                    curve,
                    sigma: o.noise,
                    baseline_slope: o.baseline_slope,
                    retract_offset: o.retract_offset,
                    range: o.range,
                }),
            });
        }
        if let Some((f, p)) = &self.file {
            experiments.extend(f.experiments(p, self.scenario.start().gap)?);
        }
        if let Some(v) = plan.critical_velocity {
            experiments.push(Experiment::critical_velocity(v));
        }
        let obj =
            Objective::from_scenario(&self.scenario, self.model, self.free.clone(), experiments)
                .map_err(in_scenario(&self.scenario_path))?;
        let section = self
            .file
            .as_ref()
            .and_then(|(f, _)| f.fit.clone())
            .unwrap_or_default();
        let defaults = FitOptions::default();
        let opts = FitOptions {
            max_iterations: plan
                .max_iterations
                .or(section.max_iterations)
                .unwrap_or(defaults.max_iterations),
            starts: plan.starts.or(section.starts).unwrap_or(defaults.starts),
            seed: plan.seed,
            initial: plan.initial.clone(),
            verbose: plan.verbose,
        };
        Ok((obj, opts))
    }
}
