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

use crate::experiment::check_lateral_stiffness;
use crate::experiment::Experiment;
use crate::model::FitModel;
use crate::objective::Setup;
use crate::quantity::{Bounds, Free, Quantity};
use crate::run::experiments::{lateral_experiments, FileExperiments};
use crate::run::plan::checks::{
    check_curve, check_file, check_starts_and_bounds, check_weight_cp, FLAGS,
};
use crate::run::plan::options::FitPlan;
use crate::run::plan::prepared::{auto_candidates, Prepared};
use adhfit_afm::afm::Segments;
use adhfit_afm::io::{read_lateral, ExperimentFile, LateralReadOptions, Scenario};
use adhfit_core::contact::Model;
use adhfit_core::error::{Error, Result};

impl FitPlan {
    /// Reads the experiment file and the scenario, resolves the model and the free quantities
    /// with their bounds, and checks their combination against the scenario (W and k_H, E and
    /// E*, ...), the curve settings (noise, stride, spring constant, fitting range; the
    /// plan's and each curve's of the experiment file), the starting values and bounds (of
    /// free quantities only, starts > 0 and inside the bounds) and the optimiser settings.
    /// Errors name the flag or the file's key.
    pub fn prepare(&self) -> Result<Prepared<'_>> {
        check_curve(
            self.curve.noise,
            &self.curve.read,
            &self.curve.range(Segments::Both),
            &self.curve.contact(),
            &FLAGS,
            "",
        )?;
        if self.starts == Some(0) {
            return Err(Error::setting(
                "--starts",
                "the number of starts must be ≥ 1",
            ));
        }
        if self.depth_profile == Some(0) {
            return Err(Error::setting(
                "--depth-profile",
                "the number of depth windows must be ≥ 1",
            ));
        }
        check_weight_cp(self.curve.weight_cp)?;
        let file = match &self.experiment {
            Some(p) => Some((ExperimentFile::load(p)?, p.clone())),
            None => None,
        };
        if let Some((f, p)) = &file {
            check_file(f, p)?;
        }
        let setup = self.setup(file.as_ref())?;
        if let Some(k) = self.lateral.k_lat {
            check_lateral_stiffness(k).map_err(|e| Error::setting("--k-lat", e))?;
        }
        let lateral = self.lateral_experiments()?;
        let file_lateral = file.as_ref().map_or(&[][..], |(f, _)| &f.lateral[..]);
        let has_lateral = !lateral.is_empty() || !file_lateral.is_empty();
        if let (true, Setup::Probe(_)) = (has_lateral, &setup) {
            return Err(Error::setting(
                "--lateral",
                "lateral force records need a --scenario (the tangential modulus G_eff, the \
                 friction coefficient and the friction limit are a scenario's), not a probe \
                 description",
            ));
        }
        // Whether any lateral record uses the fit's k_lat (gives none of its own).
        let fit_lever = !lateral.is_empty() || file_lateral.iter().any(|l| l.k_lat_n_m.is_none());
        let quantities = self.quantities(file.as_ref())?;
        let model = self.model_of(file.as_ref(), &setup, &quantities)?;
        model.check_free(&quantities)?;
        if model.is_jkr() && !quantities.contains(&Quantity::WAdh) {
            return Err(Error::setting(
                "--free",
                "model jkr fits the work of adhesion: free w_adh as well (e.g. --free E,w_adh)",
            ));
        }
        check_tip(&setup, model)?;
        if quantities.contains(&Quantity::KLat) && !fit_lever {
            return Err(Error::setting(
                "--free",
                "k_lat is free but no lateral record uses it: give lateral force files \
                 (--lateral, or [[lateral]] entries without k_lat_n_m)",
            ));
        }
        let bounds = self.bounds_with_origin(file.as_ref())?;
        let free: Vec<Free> = quantities
            .into_iter()
            .map(|quantity| {
                let bounds = bounds.iter().find(|(q, _, _)| *q == quantity).map(|b| b.1);
                Free { quantity, bounds }
            })
            .collect();
        if let (FitModel::Auto, Setup::Scenario { .. }, false) = (model, &setup, has_lateral) {
            return Err(Error::setting(
                "--model",
                "auto chooses among the force-curve models of a probe description (--radius or \
                 --probe), or with a scenario between the friction limits AD1 and AD2 on \
                 lateral records (--lateral): a scenario holds every value, so its force-curve \
                 candidates would not be nested; give hertz, dmt, ad or a preset (and, ad1, \
                 ad2), or add lateral records",
            ));
        }
        let candidates = candidates(model, &setup, &free);
        let free = candidates.last().map_or(free, |c| c.1.clone());
        check_starts_and_bounds(&self.initial, &bounds, &free)?;
        // The combination of free parameters against the scenario or probe (W and k_H, E
        // and E*, values the model needs, ...), for every model the fit runs.
        for (m, f) in &candidates {
            setup.parts(*m, f)?;
        }
        Ok(Prepared {
            plan: self,
            file,
            setup,
            model,
            free,
            candidates,
            lateral,
        })
    }

    /// The free quantities: the plan's, else the experiment file's list.
    fn quantities(&self, file: Option<&(ExperimentFile, PathBuf)>) -> Result<Vec<Quantity>> {
        let mut quantities = self.free.clone();
        if quantities.is_empty() {
            if let Some((f, _)) = file {
                quantities = f
                    .free
                    .iter()
                    .flatten()
                    .map(|n| n.parse())
                    .collect::<Result<_>>()?;
            }
        }
        Ok(quantities)
    }

    /// The experiments of the plan's lateral files (one per contact).
    fn lateral_experiments(&self) -> Result<Vec<Experiment>> {
        let mut lateral = Vec::new();
        for path in &self.lateral.files {
            let opts = LateralReadOptions {
                sign: self.lateral.sign,
            };
            lateral.extend(lateral_experiments(read_lateral(path, &opts)?, None, None));
        }
        Ok(lateral)
    }

    /// The model: the plan's, else the experiment file's, else with a probe description
    /// `jkr` when w_adh is free, `auto` when one of the paper's adhesion parameters is free
    /// and `hertz` when none is, else (a scenario) AD2. `quantities`: the free ones.
    fn model_of(
        &self,
        file: Option<&(ExperimentFile, PathBuf)>,
        setup: &Setup,
        quantities: &[Quantity],
    ) -> Result<FitModel> {
        let adhesion_free = quantities
            .iter()
            .any(|q| matches!(q, Quantity::AF0 | Quantity::FL | Quantity::KH | Quantity::W));
        let file_model = match file {
            Some((f, p)) => (f.model.as_deref())
                .map(|n| {
                    n.parse::<FitModel>()
                        .map_err(|e| Error::setting(format!("{}: model", p.display()), e))
                })
                .transpose()?,
            None => None,
        };
        Ok(match (self.model, file_model) {
            (Some(m), _) => m,
            (None, Some(m)) => m,
            // With adhesion free the data choose among the nested models.
            (None, None) => match setup {
                Setup::Probe(_) if quantities.contains(&Quantity::WAdh) => FitModel::Jkr,
                Setup::Probe(_) if adhesion_free => FitModel::Auto,
                Setup::Probe(_) => FitModel::Hertz,
                Setup::Scenario { .. } => FitModel::Preset(Model::AD2),
            },
        })
    }

    /// Each bound with where it was given (the file's key or the flag; a flag replaces the
    /// file's bound of the same quantity), checked: 0 < LO < HI < ∞.
    fn bounds_with_origin(
        &self,
        file: Option<&(ExperimentFile, PathBuf)>,
    ) -> Result<Vec<(Quantity, Bounds, String)>> {
        let mut bounds: Vec<(Quantity, Bounds, String)> = match file {
            Some((f, p)) => f
                .bounds(p)?
                .into_iter()
                .map(|(q, b)| (q, b, format!("{}: bounds", p.display())))
                .collect(),
            None => vec![],
        };
        for &(q, b) in &self.bounds {
            bounds.retain(|(x, _, _)| *x != q);
            bounds.push((q, b, "--bounds".into()));
        }
        for (q, b, from) in &bounds {
            if !(b.lo > 0.0 && b.hi > b.lo && b.hi.is_finite()) {
                return Err(Error::setting(
                    from.as_str(),
                    format!("{q}: need 0 < LO < HI < ∞ (got {} .. {})", b.lo, b.hi),
                ));
            }
        }
        Ok(bounds)
    }

    /// The scenario (the plan's, else the experiment file's) or the probe description; both
    /// together are refused, as is a probe description with experiments that need an
    /// impact scene (a critical velocity, impacts, force histories).
    fn setup(&self, file: Option<&(ExperimentFile, PathBuf)>) -> Result<Setup> {
        if self.probe.is_given() {
            let both = "a scenario and a probe description (--probe, --radius, --poisson, \
                        --probe-modulus, --probe-poisson) both give the probe and sample: give \
                        one (a scenario for impact data and joint fits, a probe for force \
                        curves)";
            if self.scenario.is_some() {
                return Err(Error::setting("--scenario", both));
            }
            if let Some((f, p)) = file {
                if f.scenario.is_some() {
                    return Err(Error::setting(format!("{}: scenario", p.display()), both));
                }
                if f.critical_velocity.is_some() || !f.impact.is_empty() || !f.history.is_empty() {
                    return Err(Error::setting(
                        p.display().to_string(),
                        "critical velocities, impacts and force histories need an impact \
                         scene: give a --scenario instead of a probe description",
                    ));
                }
            }
            if self.critical_velocity.is_some() {
                return Err(Error::setting(
                    "--vcrit",
                    "a critical velocity needs an impact scene (mass, materials): give a \
                     --scenario instead of a probe description",
                ));
            }
            return Ok(Setup::Probe(self.probe.resolve()?));
        }
        let path = match (&self.scenario, file) {
            (Some(p), _) => p.clone(),
            (None, Some((f, p))) => match &f.scenario {
                Some(s) => p.parent().unwrap_or(Path::new(".")).join(s),
                None => {
                    return Err(Error::setting(
                        "",
                        "give --scenario (the experiment file names none) or a probe \
                         description (--probe FILE or --radius R)",
                    ))
                }
            },
            (None, None) => {
                return Err(Error::setting(
                    "",
                    "give --scenario SCENARIO.toml, or for force curves a probe description \
                     (--probe FILE or --radius R)",
                ))
            }
        };
        let scenario = Scenario::load(&path)?;
        Ok(Setup::Scenario {
            path,
            scenario: Box::new(scenario),
        })
    }
}

/// The models the fit runs, each with its free quantities: `model` alone; for `auto` with a
/// scenario the friction limits AD1 and AD2 (compared on the lateral records), else the
/// nested force-curve models ([`auto_candidates`]).
fn candidates(model: FitModel, setup: &Setup, free: &[Free]) -> Vec<(FitModel, Vec<Free>)> {
    match (model, setup) {
        (FitModel::Auto, Setup::Scenario { .. }) => FitModel::limits()
            .into_iter()
            .map(|m| (m, free.to_vec()))
            .collect(),
        (FitModel::Auto, _) => auto_candidates(setup, free),
        (m, _) => vec![(m, free.to_vec())],
    }
}

/// A tip law other than the paraboloid fits the elastic law of its shape: `hertz` only.
fn check_tip(setup: &Setup, model: FitModel) -> Result<()> {
    match (setup.tip_law(), model == FitModel::Hertz) {
        (Some(tip), false) => Err(Error::setting(
            "--tip",
            format!(
                "a {} tip fits the elastic law of its shape (--model hertz, the default \
                 without free adhesion parameters); the adhesion models ({}) are those of the \
                 paraboloid (--tip paraboloid)",
                tip.name(),
                model.name()
            ),
        )),
        _ => Ok(()),
    }
}
