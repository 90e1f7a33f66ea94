//! Where the fixed parameters of a fit come from: a scenario (impact data, joint fits) or a
//! probe–sample description (AFM force curves), and how either becomes the parameter set,
//! scene and integration options of an [`Objective`](crate::Objective).

use std::path::{Path, PathBuf};

use crate::model::FitModel;
use crate::quantity::{Free, ParameterSet, Quantity};
use adhfit_afm::io::{HysteresisValue, ProbeSample, Scenario};
use adhfit_core::contact::{Params, Tip};
use adhfit_core::error::{Error, Result};
use adhfit_core::impact::{Geometry, Method, Options, Scene, DEFAULT_TOLERANCE};

/// Where the fixed parameters of a fit come from.
#[derive(Clone, Debug)]
pub enum Setup {
    /// A scenario file (materials, contact, impact and integration settings).
    Scenario {
        /// Its path.
        path: PathBuf,
        /// The scenario (boxed: it is much larger than a probe description).
        scenario: Box<Scenario>,
    },
    /// A probe–sample description (force curves only).
    Probe(ProbeSample),
}

/// What an objective is built from.
#[derive(Clone, Debug)]
pub struct Parts {
    /// Free and fixed parameters.
    pub set: ParameterSet,
    /// The scene (its parameters are the fixed base).
    pub scene: Scene<f64>,
    /// Integration options (impact experiments only).
    pub options: Options,
}

/// Starting value of a free a_F0 [m] that the description does not give: 1 nm.
pub(crate) const START_ADHESION_DISTANCE: f64 = 1e-9;
/// Starting value of a free F_L [N] that the description does not give: 10 pN (not 0: the
/// fit works in ln F_L).
pub(crate) const START_ADHESION_FORCE: f64 = 1e-11;
/// Starting value of a free k_H [-] (or W = k_H a_F0 F_L) that the description does not
/// give: 1.
pub(crate) const START_HYSTERESIS_FACTOR: f64 = 1.0;
/// Stand-in sample modulus [Pa] when E or E_star is free and no start is given: 1 TPa,
/// stiffer than any sample, so that the check of the curve's force scale against
/// (4/3) E* R² is as lenient as physics allows. The fit starts from the data's loading
/// slope, not from this.
pub(crate) const STAND_IN_MODULUS: f64 = 1e12;

/// `e` as a refusal of the scenario at `path` ("scenario PATH: why"); a refused experiment
/// stays the experiment's.
pub(crate) fn in_scenario(path: &Path) -> impl Fn(Error) -> Error + '_ {
    move |e| match e {
        Error::Experiment { .. } => e,
        e => Error::setting(format!("scenario {}", path.display()), e.to_string()),
    }
}

impl Setup {
    /// The tip law of a probe description where it is not the paraboloid
    /// ([`ProbeSample::tip_law`]); a scenario's bodies are spheres of the contact model.
    pub fn tip_law(&self) -> Option<Tip> {
        match self {
            Setup::Probe(p) => p.tip_law(),
            Setup::Scenario { .. } => None,
        }
    }

    /// The parameter set, scene and options for `model` with `free` free. `hertz` holds
    /// F_L = W = 0 (eq. 4 alone, docs/model.md §4) whatever the scenario or description says.
    pub fn parts(&self, model: FitModel, free: &[Free]) -> Result<Parts> {
        let q: Vec<Quantity> = free.iter().map(|f| f.quantity).collect();
        let mut parts = match self {
            Setup::Scenario { path, scenario } => {
                let mut scene = scenario.scene(model.contact()).map_err(in_scenario(path))?;
                let options = scenario.options(&scene).map_err(in_scenario(path))?;
                if model.elastic() {
                    scene.params.f_l = 0.0;
                    scene.params.w = 0.0;
                }
                let set = ParameterSet::new(scenario, scene.params, free.to_vec())?;
                Parts {
                    set,
                    scene,
                    options,
                }
            }
            Setup::Probe(probe) => {
                for bad in [Quantity::GEff, Quantity::Mu, Quantity::KLat] {
                    if q.contains(&bad) {
                        return Err(Error::setting(
                            "--free",
                            format!(
                                "{bad} needs tangential data (an impact or friction \
                                 experiment with a --scenario); a probe description \
                                 fits force curves"
                            ),
                        ));
                    }
                }
                let scene = quasi_static_scene(probe, model, &q)?;
                let set = ParameterSet::for_probe(probe, scene.params, free.to_vec())?;
                Parts {
                    set,
                    scene,
                    options: Options::new(Method::Dopri5 {
                        tol: DEFAULT_TOLERANCE,
                    }),
                }
            }
        };
        if model.elastic() {
            parts.set = parts.set.elastic_only();
        }
        Ok(parts)
    }
}

/// The scene of a quasi-static force-curve fit from a probe description, for `model` with
/// the quantities `free` free. Only what a normal force curve uses comes from the
/// description (R, E* from the sample and probe, a_F0, F_L, W); the rest are **placeholders**
/// that no force-curve prediction reads and no output shows: mass m_eff = 1 kg, moment of
/// inertia I = (2/5) m R², tangential modulus G_eff = E*, friction µ = 0, a normal-only
/// plane geometry. Values the description leaves out: a free one starts from
/// [`START_ADHESION_DISTANCE`], [`START_ADHESION_FORCE`], [`START_HYSTERESIS_FACTOR`] or
/// [`STAND_IN_MODULUS`] (the data-derived guess replaces most); a fixed one the model needs
/// is an error naming its key.
pub(crate) fn quasi_static_scene(
    probe: &ProbeSample,
    model: FitModel,
    free: &[Quantity],
) -> Result<Scene<f64>> {
    let has = |q| free.contains(&q);
    let missing = |key: &str, what: &str, q: &str| {
        Error::setting(
            format!("{}: {key}", probe.source),
            format!(
                "missing: model {model} holds {what} fixed (not in --free), so give it in the \
                 probe file, or free {q}"
            ),
        )
    };
    let e_star = match probe.sample_modulus_pa {
        Some(e) => probe.effective_modulus(e),
        None if has(Quantity::E) || has(Quantity::EStar) => STAND_IN_MODULUS,
        None => {
            return Err(missing(
                "sample.youngs_modulus_pa",
                "the sample's Young's modulus",
                "E",
            ))
        }
    };
    let attraction = !model.elastic();
    let a_f0 = match probe.adhesion_distance_m {
        Some(a) => a,
        None if !attraction || has(Quantity::AF0) => START_ADHESION_DISTANCE,
        None => {
            return Err(missing(
                "adhesion.adhesion_distance_m",
                "the adhesion distance a_F0",
                "a_F0",
            ))
        }
    };
    let f_l = match probe.adhesion_force_n {
        _ if !attraction => 0.0,
        Some(f) => f,
        // Free and not given: the start comes from the data (the jump-in depth, or half the
        // depth the noise could hide; `fit::guess`), else START_ADHESION_FORCE.
        None if has(Quantity::FL) => 0.0,
        None => {
            return Err(missing(
                "adhesion.adhesion_force_n",
                "the adhesion force F_L",
                "F_L",
            ))
        }
    };
    let hysteretic = model.contact().dissipative();
    let w = match probe.hysteresis {
        _ if !attraction => 0.0,
        Some(HysteresisValue::Energy(w)) => w,
        Some(HysteresisValue::Factor(k)) => k * a_f0 * f_l,
        None if !hysteretic || has(Quantity::KH) || has(Quantity::W) => {
            START_HYSTERESIS_FACTOR * a_f0 * f_l
        }
        None => {
            return Err(missing(
                "adhesion.hysteresis_factor",
                "the hysteresis (hysteresis_factor k_H or hysteresis_energy_j W)",
                "k_H or W",
            ))
        }
    };
    let r = probe.radius_m;
    let m = 1.0;
    let params = Params {
        r_eff: r,
        m_eff: m,
        inertia: 0.4 * m * r * r,
        lever: r,
        e_star,
        g_eff: e_star,
        mu: 0.0,
        a_f0,
        f_l,
        w,
        k_lat: f64::INFINITY,
        w_adh: 0.0,
    };
    params.validate()?;
    Ok(Scene {
        params,
        model: model.contact(),
        geometry: Geometry::NormalPlane,
        z0: r,
    })
}
