//! What an export writes: the contact parameters of a scene (from a scenario, with the fitted
//! values of a fit report put in), the model, the impact speed the time step is chosen for,
//! and the fit's standard errors and correlations where there was a fit.

use adhfit_afm::io::Scenario;
use adhfit_core::contact::Model;
use adhfit_core::impact::{Geometry, Scene, Start};
use adhfit_core::{Error, Result};
use serde_json::Value;

/// The fitted parameters' spread: values, standard errors and correlations in the order of
/// the fit's free parameters (the fit's coordinates are their logarithms).
#[derive(Clone, Debug, PartialEq)]
pub struct Spread {
    /// The free parameters' names (`a_F0`, `F_L`, `W`, `k_H`, `E_star`, `G_eff`, `mu`).
    pub names: Vec<String>,
    /// Their fitted values [SI].
    pub values: Vec<f64>,
    /// Their standard errors [SI] (`None`: not determined).
    pub std_errors: Vec<Option<f64>>,
    /// Their correlation matrix.
    pub correlation: Vec<Vec<f64>>,
}

/// A calibration to hand to a DEM engine.
#[derive(Clone, Debug, PartialEq)]
pub struct Calibration {
    /// The scene with the calibrated parameters.
    pub scene: Scene<f64>,
    /// The start of the scene's impact (the time step is chosen for its speed).
    pub start: Start<f64>,
    /// The particle radius R [m] (the sphere of the scene).
    pub radius: f64,
    /// Where the calibration came from (for the files' headers).
    pub source: String,
    /// The fit's spread, for a fit report.
    pub spread: Option<Spread>,
}

impl Calibration {
    /// A scenario's scene under `model`.
    pub fn from_scenario(sc: &Scenario, model: Model, source: &str) -> Result<Self> {
        let scene = sc.scene(model)?;
        Ok(Calibration {
            start: sc.start(),
            radius: scene.params.lever,
            scene,
            source: source.to_string(),
            spread: None,
        })
    }

    /// A fit report's values (JSON as `adhfit fit --output` writes it) put into the
    /// scenario's scene; the model is the report's preset (AnD, AD1, AD2) or `ad` as AD1,
    /// `dmt` and `hertz` as AnD, unless `model` is given.
    pub fn from_fit_report(
        json: &str,
        sc: &Scenario,
        model: Option<Model>,
        source: &str,
    ) -> Result<Self> {
        let bad = |m: String| Error::Parse {
            path: source.into(),
            message: m,
        };
        let v: Value = serde_json::from_str(json).map_err(|e| bad(format!("not JSON: {e}")))?;
        let params = v
            .get("parameters")
            .and_then(Value::as_object)
            .ok_or_else(|| bad("no \"parameters\": not a fit report".into()))?;
        let model = match model {
            Some(m) => m,
            None => match v.get("model").and_then(Value::as_str) {
                Some("AnD" | "hertz" | "dmt") => Model::AND,
                Some("AD1" | "ad") => Model::AD1,
                Some("AD2") => Model::AD2,
                Some("jkr") => return Err(bad(jkr_refusal(&v))),
                other => return Err(bad(format!("model {other:?} is not a contact model"))),
            },
        };
        let mut cal = Calibration::from_scenario(sc, model, source)?;
        let mut spread = Spread {
            names: vec![],
            values: vec![],
            std_errors: vec![],
            correlation: vec![],
        };
        let mut k_h = None;
        for (name, est) in params {
            let value = est
                .get("value")
                .and_then(Value::as_f64)
                .ok_or_else(|| bad(format!("parameters.{name}: no value")))?;
            let p = &mut cal.scene.params;
            match name.as_str() {
                "a_F0" => p.a_f0 = value,
                "F_L" => p.f_l = value,
                "W" => p.w = value,
                "k_H" => k_h = Some(value),
                "E_star" => p.e_star = value,
                "G_eff" => p.g_eff = value,
                "mu" => p.mu = value,
                other => {
                    return Err(bad(format!(
                        "parameters.{other}: the export takes a_F0, F_L, W, k_H, E_star, \
                         G_eff and mu (refit with E_star free instead of E)"
                    )))
                }
            }
            spread.names.push(name.clone());
            spread.values.push(value);
            spread
                .std_errors
                .push(est.get("std_error").and_then(Value::as_f64));
        }
        if let Some(k) = k_h {
            let p = &mut cal.scene.params;
            p.w = k * p.a_f0 * p.f_l;
        }
        let n = spread.names.len();
        spread.correlation = match v.get("correlation").and_then(Value::as_array) {
            Some(rows) if rows.len() == n => rows
                .iter()
                .map(|r| {
                    let r: Vec<f64> = r
                        .as_array()
                        .map(|a| a.iter().filter_map(Value::as_f64).collect())
                        .unwrap_or_default();
                    (r.len() == n)
                        .then_some(r)
                        .ok_or_else(|| bad("correlation: not a square matrix".into()))
                })
                .collect::<Result<_>>()?,
            _ => return Err(bad("correlation: missing or of the wrong size".into())),
        };
        cal.scene.params.validate()?;
        cal.spread = Some(spread);
        Ok(cal)
    }

    /// Whether the scene is two spheres (else a sphere on a plane: the wall fix).
    pub fn spheres(&self) -> bool {
        self.scene.geometry == Geometry::NormalSpheres
    }

    /// The normal impact speed the time step is chosen for [m/s]: the scene's arrival speed.
    pub fn v_max(&self) -> f64 {
        self.scene.arrival_speed(&self.start)
    }

    /// The Hertz contact time t_c at [`Calibration::v_max`] [s] (docs/model.md §8).
    pub fn contact_time(&self) -> f64 {
        self.scene.params.hertz_contact_time(self.v_max())
    }

    /// The time-step rule: min(t_c/50, a_F0/(5 v_max)) [s].
    pub fn time_step(&self) -> f64 {
        (self.contact_time() / 50.0).min(self.scene.params.a_f0 / (5.0 * self.v_max()))
    }
}

/// Why a JKR fit (`--model jkr`) is not exported, naming its regime and the nearest law a
/// DEM engine has: LAMMPS' `granular` `jkr` with γ = w_adh/2 (its pull-off 3πγR is JKR's
/// (3/2)π w R).
fn jkr_refusal(report: &Value) -> String {
    let w = (report.pointer("/parameters/w_adh/value")).and_then(Value::as_f64);
    let gamma = w.map_or("w_adh/2".to_string(), |w| format!("{:.6e} J/m^2", w / 2.0));
    format!(
        "model jkr: the fit is in the JKR regime (the work of adhesion w_adh deforms the \
         contact), which adhfit's DEM law (the paper's DMT-type attraction outside a Hertz \
         contact) does not carry; LAMMPS' pair_style granular takes it as `jkr E eta nu \
         gamma` with gamma = {gamma} (pull-off 3 pi gamma R = (3/2) pi w_adh R), E = 2 E* \
         (1 - nu^2); or refit with --model dmt or ad to export the paper's law"
    )
}
