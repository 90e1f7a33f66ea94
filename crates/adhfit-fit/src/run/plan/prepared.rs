//! A plan whose settings are checked ([`Prepared`]): the models it runs, and the objective of
//! its curves.

use std::path::PathBuf;

use crate::experiment::{CurveTarget, Experiment, Kind};
use crate::model::FitModel;
use crate::objective::Objective;
use crate::objective::{in_scenario, Setup};
use crate::options::FitOptions;
use crate::quantity::{Free, Quantity};
use crate::run::experiments::FileExperiments;
use crate::run::plan::options::FitPlan;
use adhfit_afm::afm::{smooth_height, ForceCurve, Segments};
use adhfit_afm::io::{read_curve_with, ExperimentFile};
use adhfit_core::error::{Error, Result};

/// A plan whose settings have been read and checked: everything but the curves.
#[derive(Clone, Debug)]
pub struct Prepared<'a> {
    /// The plan.
    pub plan: &'a FitPlan,
    /// The experiment file, with its path.
    pub file: Option<(ExperimentFile, PathBuf)>,
    /// The scenario or probe description.
    pub setup: Setup,
    /// The model.
    pub model: FitModel,
    /// The free quantities with their bounds (for `auto`, those of its richest candidate).
    pub free: Vec<Free>,
    /// The models the fit runs, each with its free quantities: the model alone, or for
    /// `auto` the nested sequence `hertz`, `dmt`, `ad` ([`auto_candidates`]), or with a
    /// scenario and lateral records the friction limits AD1 and AD2.
    pub candidates: Vec<(FitModel, Vec<Free>)>,
    /// The experiments of the plan's lateral files (one per contact).
    pub lateral: Vec<Experiment>,
}

/// The candidates of `auto`: `hertz`, `dmt` and `ad`, each with the free quantities it has.
/// The given ones it lacks are left out (a_F0, F_L, k_H, W for `hertz`; k_H, W for `dmt`);
/// the ones it needs and neither the given list nor the description holds are added: a_F0 and
/// F_L for `dmt` and `ad`, k_H for `ad` (a scenario holds every value, so nothing is added).
/// A `hertz` candidate with nothing free is left out.
pub(crate) fn auto_candidates(setup: &Setup, free: &[Free]) -> Vec<(FitModel, Vec<Free>)> {
    let mut out = Vec::new();
    for model in FitModel::nested() {
        let mut f: Vec<Free> = (free.iter())
            .filter(|x| model.check_free(&[x.quantity]).is_ok())
            .copied()
            .collect();
        if let Setup::Probe(p) = setup {
            let has = |f: &[Free], q: &[Quantity]| f.iter().any(|x| q.contains(&x.quantity));
            let mut need = Vec::new();
            if model != FitModel::Hertz {
                if p.adhesion_distance_m.is_none() && !has(&f, &[Quantity::AF0]) {
                    need.push(Quantity::AF0);
                }
                if p.adhesion_force_n.is_none() && !has(&f, &[Quantity::FL]) {
                    need.push(Quantity::FL);
                }
            }
            if model == FitModel::Ad
                && p.hysteresis.is_none()
                && !has(&f, &[Quantity::KH, Quantity::W])
            {
                need.push(Quantity::KH);
            }
            f.extend(need.into_iter().map(|quantity| Free {
                quantity,
                bounds: None,
            }));
        }
        if !f.is_empty() {
            out.push((model, f));
        }
    }
    out
}

impl Prepared<'_> {
    /// Reads `curves` (one experiment each, with the plan's curve options), adds the
    /// experiment file's experiments and the critical velocity, and builds the objective and
    /// the optimiser options.
    pub fn objective(&self, curves: &[PathBuf]) -> Result<(Objective, FitOptions)> {
        self.objective_for(self.read(curves)?)
    }

    /// Reads `curves` with the plan's reading options (spring constant, sensitivity, stride).
    pub fn read(&self, curves: &[PathBuf]) -> Result<Vec<ForceCurve>> {
        let read = |p: &PathBuf| read_curve_with(p, &self.plan.curve.read);
        curves.iter().map(read).collect()
    }

    /// [`Prepared::objective`] for curves already read (a map's, one at a time); for `auto`
    /// the objective of its richest candidate (`fit::select::fit_curves` fits them all).
    pub fn objective_for(&self, curves: Vec<ForceCurve>) -> Result<(Objective, FitOptions)> {
        let (model, free) = match self.candidates.last() {
            Some((m, f)) => (*m, f.as_slice()),
            None => (self.model, self.free.as_slice()),
        };
        self.objective_on(curves, model, free, self.model.default_segments())
    }

    /// [`Prepared::objective_for`] with `model` and `free` instead of the plan's (a candidate
    /// of `auto`) and `segments` where the plan gives none: `auto` fits its candidates on the
    /// same points, and a chosen `hertz` on the approach, as `--model hertz` fits it.
    pub fn objective_on(
        &self,
        curves: Vec<ForceCurve>,
        model: FitModel,
        free: &[Free],
        segments: Segments,
    ) -> Result<(Objective, FitOptions)> {
        let plan = self.plan;
        let o = &plan.curve;
        let mut experiments = Vec::new();
        for mut curve in curves {
            let smoothing = match o.smooth_height {
                true => Some(smooth_height(&mut curve).map_err(|e| {
                    Error::experiment(&curve.name, format!("--smooth-height: {e}"))
                })?),
                false => None,
            };
            experiments.push(Experiment {
                name: curve.name.clone(),
                weight: 1.0,
                kind: Kind::ForceCurve(CurveTarget {
                    curve,
                    sigma: o.noise,
                    baseline_slope: o.baseline_slope,
                    retract_offset: o.retract_offset,
                    range: o.range(segments),
                    contact: o.contact(),
                    tip: None,
                    jkr: model.is_jkr(),
                    baseline: o.baseline,
                    weight_cp: o.weight_cp,
                    smoothing,
                }),
            });
        }
        if let Some((f, p)) = &self.file {
            let gap = match &self.setup {
                Setup::Scenario { scenario, .. } => scenario.start().gap,
                // Impacts are refused with a probe description; the gap is unused.
                Setup::Probe(_) => 0.0,
            };
            experiments.extend(f.experiments_with(p, gap, segments)?);
        }
        if let Some(tip) = self.setup.tip_law() {
            for e in &mut experiments {
                if let Kind::ForceCurve(t) = &mut e.kind {
                    t.tip = Some(tip);
                }
            }
        }
        if let Some(v) = plan.critical_velocity {
            experiments.push(Experiment::critical_velocity(v));
        }
        experiments.extend(self.lateral.iter().cloned());
        let mut parts = self.setup.parts(model, free)?;
        if let Some(k) = plan.lateral.k_lat {
            parts.set.base.k_lat = k;
            parts.scene.params.k_lat = k;
        }
        let obj = Objective::new(parts.set, parts.scene, parts.options, experiments)
            .map_err(|e| match &self.setup {
                Setup::Scenario { path, .. } => in_scenario(path)(e),
                Setup::Probe(_) => e,
            })?
            .with_model(model);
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
            nuisance: Vec::new(),
            verbose: plan.verbose,
            strict: plan.strict,
            depth_profile: plan.depth_profile,
        };
        Ok((obj, opts))
    }
}
