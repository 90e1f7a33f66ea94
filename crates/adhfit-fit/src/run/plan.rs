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
use crate::experiment::{
    ContactPointMethod, ContactSettings, CurveTarget, Experiment, FitRange, Kind, Measured,
    RangeFrom,
};
use crate::model::FitModel;
use crate::objective::Objective;
use crate::objective::{in_scenario, Setup};
use crate::options::FitOptions;
use crate::quantity::{Bounds, Free, Quantity};
use crate::run::experiments::{entry_contact, lateral_experiments, FileExperiments};
use adhfit_afm::afm::{ForceCurve, Segments};
use adhfit_afm::io::{
    read_curve_with, read_lateral, ExperimentFile, LateralReadOptions, LateralSign, ProbeSettings,
    ReadOptions, Scenario,
};
use adhfit_core::contact::Model;
use adhfit_core::error::{Error, Result};

/// How the curves given to the plan (not those of an experiment file) are fitted and read.
#[derive(Clone, Debug)]
pub struct CurveOptions {
    /// Force noise σ [N]; `None`: estimated from each curve.
    pub noise: Option<f64>,
    /// Also fit a baseline slope [N/m].
    pub baseline_slope: bool,
    /// Also fit a separate baseline offset [N] of the retract segment (cantilever drag).
    pub retract_offset: bool,
    /// Keep points with indentation h_data − c₀ ≤ this [m] (c₀ the estimated contact point).
    pub max_indentation: Option<f64>,
    /// Keep points with lo ≤ F − f₀ ≤ hi [N] (f₀ the estimated baseline).
    pub force_window: Option<(f64, f64)>,
    /// Segments to fit; `None`: the model's default (the approach for `hertz`, both
    /// otherwise, [`FitModel::default_segments`]; the model's default is also that of an
    /// experiment file's curves that name none).
    pub segments: Option<Segments>,
    /// Spring constant [N/m] for raw AFM heights and the row stride (≥ 1; the plan refuses 0).
    pub read: ReadOptions,
    /// How the contact point is estimated (`--contact-point`; default `deviation`).
    pub contact_point: ContactPointMethod,
    /// What the fitting range is measured from (`--range-from`; default `estimate`).
    pub range_from: RangeFrom,
    /// Start value of the contact offset [m] in data coordinates (`--initial
    /// contact_offset=`), for every curve given to the plan; it replaces the estimate as the
    /// start and as the range's reference. `None`: the estimate.
    pub contact_offset: Option<f64>,
}

impl CurveOptions {
    /// The fitting range, with `segments` where none is given.
    pub fn range(&self, segments: Segments) -> FitRange {
        FitRange {
            max_indentation: self.max_indentation,
            force_window: self.force_window,
            segments: self.segments.unwrap_or(segments),
        }
    }

    /// The contact-point settings.
    pub fn contact(&self) -> ContactSettings {
        ContactSettings {
            method: self.contact_point,
            start: self.contact_offset,
            range_from: self.range_from,
        }
    }
}

impl Default for CurveOptions {
    /// Estimated noise, constant baseline, no retract offset, every point of the model's
    /// default segments, every row; the deviation contact point, the range from it.
    fn default() -> Self {
        CurveOptions {
            noise: None,
            baseline_slope: false,
            retract_offset: false,
            max_indentation: None,
            force_window: None,
            segments: None,
            read: ReadOptions {
                spring_constant: None,
                stride: 1,
                sensitivity: None,
            },
            contact_point: ContactPointMethod::Deviation,
            range_from: RangeFrom::Estimate,
            contact_offset: None,
        }
    }
}

/// The lateral force files given to the plan (`--lateral`), not those of an experiment file.
#[derive(Clone, Debug, Default)]
pub struct LateralOptions {
    /// Lateral force files (friction loops, `io::lateral`); each contact is one experiment.
    pub files: Vec<PathBuf>,
    /// Lateral stiffness [N/m] of their lever and tip (`--k-lat`): fixed, or the start of a
    /// free k_lat; `None`: a laterally rigid lever unless k_lat is free.
    pub k_lat: Option<f64>,
    /// Which body their lateral force acts on (`--lateral-sign`; default the tip).
    pub sign: LateralSign,
}

/// Whether `name` names the contact point's start among the starting values
/// (`contact_offset`, any case, with or without `_` or `-`), as `--initial contact_offset=C`
/// and Python's `initial={"contact_offset": C}` give it ([`CurveOptions::contact_offset`]).
pub fn is_contact_offset(name: &str) -> bool {
    let n: String = (name.trim().chars())
        .filter(|c| !matches!(c, '_' | '-'))
        .collect();
    n.eq_ignore_ascii_case("contactoffset")
}

/// A fit as files and settings.
#[derive(Clone, Debug, Default)]
pub struct FitPlan {
    /// Scenario with the fixed parameters; `None`: the one the experiment file names, or
    /// the probe description. Refused together with a probe description.
    pub scenario: Option<PathBuf>,
    /// Probe–sample description for force curves (`--probe FILE`, `--radius`, ...), instead
    /// of a scenario: nothing an impact needs is asked for.
    pub probe: ProbeSettings,
    /// Experiment file (TOML) listing curves, targets, weights, bounds.
    pub experiment: Option<PathBuf>,
    /// Model; `None`: the experiment file's, else with a probe description `hertz` when no
    /// adhesion parameter (a_F0, F_L, k_H, W) is free and `auto` when one is, else (a
    /// scenario) AD2.
    pub model: Option<FitModel>,
    /// Free quantities; empty: the experiment file's list.
    pub free: Vec<Quantity>,
    /// Bounds [SI] of free quantities, replacing the experiment file's for the same quantity.
    pub bounds: Vec<(Quantity, Bounds)>,
    /// Options of the curves given to [`Prepared::objective`].
    pub curve: CurveOptions,
    /// A critical sticking velocity v ± σ [m/s] to fit as well.
    pub critical_velocity: Option<Measured>,
    /// Lateral force records to fit as well.
    pub lateral: LateralOptions,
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

/// What the settings of a curve are called where they are given: the command line's flags
/// or an experiment file's keys, for the errors that refuse them.
struct Names {
    noise: &'static str,
    stride: &'static str,
    spring_constant: &'static str,
    sensitivity: &'static str,
    max_indentation: &'static str,
    force_window: &'static str,
    contact_offset: &'static str,
}

/// The flags of `adhfit fit` (and the Python keywords of the same names).
const FLAGS: Names = Names {
    noise: "--noise",
    stride: "--stride",
    spring_constant: "--spring-constant",
    sensitivity: "--sensitivity",
    max_indentation: "--max-indentation",
    force_window: "--force-window",
    contact_offset: "--initial contact_offset",
};

/// The keys of a `[[curve]]` of an experiment file.
const FILE_KEYS: Names = Names {
    noise: "noise_n",
    stride: "stride",
    spring_constant: "spring_constant_n_m",
    sensitivity: "sensitivity_m_v",
    max_indentation: "max_indentation_m",
    force_window: "force_window_n",
    contact_offset: "contact_offset_m",
};

/// Checks the settings of a curve: a noise σ > 0 [N], a stride ≥ 1, a spring constant > 0
/// [N/m], a maximum indentation > 0 [m], a force window LO < HI [N] and a contact-point start
/// [m], all finite where given. `names` names them in the errors, `prefix` (e.g. the
/// experiment file and curve) goes before the name.
fn check_curve(
    noise: Option<f64>,
    read: &ReadOptions,
    range: &FitRange,
    contact: &ContactSettings,
    names: &Names,
    prefix: &str,
) -> Result<()> {
    let refuse =
        |name: &str, reason: String| Err(Error::setting(format!("{prefix}{name}"), reason));
    if let Some(c) = contact.start {
        if !c.is_finite() {
            return refuse(
                names.contact_offset,
                format!(
                    "the contact point's start must be a finite position [m] in data \
                     coordinates, as the report's contact_offset (got {c:e})"
                ),
            );
        }
    }
    if let Some(s) = noise {
        if !(s.is_finite() && s > 0.0) {
            return refuse(
                names.noise,
                format!("the force noise σ must be a finite number > 0 N (got {s:e})"),
            );
        }
    }
    if read.stride == 0 {
        return refuse(
            names.stride,
            "the stride must be ≥ 1 (1 keeps every row, N every N-th)".into(),
        );
    }
    if let Some(k) = read.spring_constant {
        if !(k.is_finite() && k > 0.0) {
            return refuse(
                names.spring_constant,
                format!("the spring constant must be a finite number > 0 N/m (got {k:e})"),
            );
        }
    }
    if let Some(s) = read.sensitivity {
        if !(s.is_finite() && s > 0.0) {
            return refuse(
                names.sensitivity,
                format!("the sensitivity must be a finite number > 0 m/V (got {s:e})"),
            );
        }
    }
    if let Some(m) = range.max_indentation {
        if !(m.is_finite() && m > 0.0) {
            return refuse(
                names.max_indentation,
                format!("the maximum indentation must be a finite length > 0 m (got {m:e})"),
            );
        }
    }
    if range.force_window.is_some() {
        if let Err(e) = range.validate() {
            return refuse(names.force_window, e.to_string());
        }
    }
    Ok(())
}

/// Checks the starting values and bounds against the free quantities: every one named must
/// be free, a start must be finite and > 0 (the fit works in its logarithm) and inside the
/// quantity's bounds. `bounds_from` says where each bound was given (flag or file).
fn check_starts_and_bounds(
    initial: &[(Quantity, f64)],
    bounds: &[(Quantity, Bounds, String)],
    free: &[Free],
) -> Result<()> {
    let names: Vec<&str> = free.iter().map(|f| f.quantity.name()).collect();
    let not_free = |what: &str, q: Quantity| {
        Error::setting(
            what,
            format!(
                "{q} is not free (free: {}): add it to the free parameters or drop its {}",
                names.join(", "),
                if what == "--initial" {
                    "starting value"
                } else {
                    "bounds"
                }
            ),
        )
    };
    for (q, _, from) in bounds {
        if !free.iter().any(|f| f.quantity == *q) {
            return Err(not_free(from, *q));
        }
    }
    for &(q, x) in initial {
        let Some(f) = free.iter().find(|f| f.quantity == q) else {
            return Err(not_free("--initial", q));
        };
        if !(x.is_finite() && x > 0.0) {
            return Err(Error::setting(
                "--initial",
                format!(
                    "{q} = {x:e}: a starting value must be a finite number > 0 {} (the fit works \
                     in ln {q})",
                    q.unit()
                ),
            ));
        }
        if let Some(b) = f.bounds {
            if !(b.lo <= x && x <= b.hi) {
                return Err(Error::setting(
                    "--initial",
                    format!(
                        "{q} = {x:e} {} is outside its bounds {:e} .. {:e}",
                        q.unit(),
                        b.lo,
                        b.hi
                    ),
                ));
            }
        }
    }
    Ok(())
}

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
        let file = match &self.experiment {
            Some(p) => Some((ExperimentFile::load(p)?, p.clone())),
            None => None,
        };
        if let Some((f, p)) = &file {
            for c in &f.curve {
                let read = ReadOptions {
                    spring_constant: c.spring_constant_n_m,
                    stride: c.stride.unwrap_or(1),
                    sensitivity: c.sensitivity_m_v,
                };
                let range = FitRange {
                    max_indentation: c.max_indentation_m,
                    force_window: c.force_window_n.map(|[lo, hi]| (lo, hi)),
                    segments: c.segment.unwrap_or_default(),
                };
                let prefix = format!("{} curve {}: ", p.display(), c.file.display());
                check_curve(
                    c.noise_n,
                    &read,
                    &range,
                    &entry_contact(c),
                    &FILE_KEYS,
                    &prefix,
                )?;
            }
            if f.fit.as_ref().and_then(|s| s.starts) == Some(0) {
                return Err(Error::setting(
                    format!("{}: fit.starts", p.display()),
                    "the number of starts must be ≥ 1",
                ));
            }
        }
        let setup = self.setup(file.as_ref())?;
        if let Some(k) = self.lateral.k_lat {
            check_lateral_stiffness(k).map_err(|e| Error::setting("--k-lat", e))?;
        }
        let mut lateral = Vec::new();
        for path in &self.lateral.files {
            let opts = LateralReadOptions {
                sign: self.lateral.sign,
            };
            lateral.extend(lateral_experiments(read_lateral(path, &opts)?, None, None));
        }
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
        let adhesion_free = quantities
            .iter()
            .any(|q| matches!(q, Quantity::AF0 | Quantity::FL | Quantity::KH | Quantity::W));
        let file_model = match &file {
            Some((f, p)) => (f.model.as_deref())
                .map(|n| {
                    n.parse::<FitModel>()
                        .map_err(|e| Error::setting(format!("{}: model", p.display()), e))
                })
                .transpose()?,
            None => None,
        };
        let model = match (self.model, file_model) {
            (Some(m), _) => m,
            (None, Some(m)) => m,
            // With adhesion free the data choose among the nested models.
            (None, None) => match &setup {
                Setup::Probe(_) if adhesion_free => FitModel::Auto,
                Setup::Probe(_) => FitModel::Hertz,
                Setup::Scenario { .. } => FitModel::Preset(Model::AD2),
            },
        };
        model.check_free(&quantities)?;
        if quantities.contains(&Quantity::KLat) && !fit_lever {
            return Err(Error::setting(
                "--free",
                "k_lat is free but no lateral record uses it: give lateral force files \
                 (--lateral, or [[lateral]] entries without k_lat_n_m)",
            ));
        }
        // Each bound with where it was given (the file's key or the flag).
        let mut bounds: Vec<(Quantity, Bounds, String)> = match &file {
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
        let free: Vec<Free> = quantities
            .into_iter()
            .map(|quantity| {
                let bounds = bounds.iter().find(|(q, _, _)| *q == quantity).map(|b| b.1);
                Free { quantity, bounds }
            })
            .collect();
        for (q, b, from) in &bounds {
            if !(b.lo > 0.0 && b.hi > b.lo && b.hi.is_finite()) {
                return Err(Error::setting(
                    from.as_str(),
                    format!("{q}: need 0 < LO < HI < ∞ (got {} .. {})", b.lo, b.hi),
                ));
            }
        }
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
        let candidates = match (model, &setup) {
            // With a scenario, `auto` compares the friction limits on the lateral records.
            (FitModel::Auto, Setup::Scenario { .. }) => FitModel::limits()
                .into_iter()
                .map(|m| (m, free.clone()))
                .collect(),
            (FitModel::Auto, _) => auto_candidates(&setup, &free),
            (m, _) => vec![(m, free.clone())],
        };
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
        for curve in curves {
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
        };
        Ok((obj, opts))
    }
}
