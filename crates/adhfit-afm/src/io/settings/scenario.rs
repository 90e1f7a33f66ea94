//! Scenario files (TOML): materials, contact parameters, impact and integration settings, all SI
//! with the unit in the field name. Validated on load; errors name the field and the reason.
//! Closed choices (`target.kind`, `impact.scene`, `integration.method`) are enums: an unknown
//! value is refused by the TOML reader, naming the file, line and column.

use adhfit_core::contact::{
    effective_modulus, mindlin_shear_modulus, non_negative, positive, Model, Params,
};
use adhfit_core::error::{Error, Result};
use adhfit_core::impact::{
    Geometry, Method, Options, Scene, Start, DEFAULT_TOLERANCE, DEFAULT_VERLET_FRACTION,
};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A scenario as written in the TOML file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name.
    #[serde(default)]
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// The impacting particle.
    pub particle: Body,
    /// What it hits.
    pub target: Target,
    /// Adhesion, hysteresis and friction.
    pub contact: Contact,
    /// Initial condition.
    #[serde(default)]
    pub impact: Impact,
    /// Integration settings.
    #[serde(default)]
    pub integration: Integration,
}

/// A sphere.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Radius [m].
    pub radius_m: f64,
    /// Density [kg/m³]; give this or `mass_kg`.
    pub density_kg_m3: Option<f64>,
    /// Mass [kg]; give this or `density_kg_m3`.
    pub mass_kg: Option<f64>,
    /// Moment of inertia [kg m²]; default (2/5) m R².
    pub inertia_kg_m2: Option<f64>,
    /// Young's modulus [Pa].
    pub youngs_modulus_pa: f64,
    /// Poisson ratio [-], −1 < ν ≤ 0.5.
    pub poisson_ratio: f64,
}

/// The target: an elastic plane or a second sphere.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Target {
    /// `plane` (default) or `sphere`.
    #[serde(default)]
    pub kind: TargetKind,
    /// Young's modulus [Pa].
    pub youngs_modulus_pa: f64,
    /// Poisson ratio [-].
    pub poisson_ratio: f64,
    /// Radius [m] (sphere only).
    pub radius_m: Option<f64>,
    /// Density [kg/m³] (sphere only; or `mass_kg`).
    pub density_kg_m3: Option<f64>,
    /// Mass [kg] (sphere only).
    pub mass_kg: Option<f64>,
}

/// What the particle hits (`target.kind`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TargetKind {
    /// An elastic half-space.
    #[default]
    Plane,
    /// A second sphere (normal impacts only).
    Sphere,
}

/// Contact parameters (docs/model.md §3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    /// Adhesion distance a_F0 [m].
    pub adhesion_distance_m: f64,
    /// Adhesion force F_L [N].
    pub adhesion_force_n: f64,
    /// Hysteresis energy W [J] per cycle; give this or `hysteresis_factor`.
    pub hysteresis_energy_j: Option<f64>,
    /// Hysteresis factor k_H = W/(a_F0 F_L) [-]; give this or `hysteresis_energy_j`.
    pub hysteresis_factor: Option<f64>,
    /// Effective shear modulus G_eff [Pa]; default: Mindlin's value from the materials.
    pub shear_modulus_eff_pa: Option<f64>,
    /// Effective modulus E* [Pa]; default from the two materials.
    pub effective_modulus_pa: Option<f64>,
    /// Coulomb friction coefficient µ [-].
    pub friction_coefficient: f64,
}

/// Initial condition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Impact {
    /// Normal velocity v_N0 [m/s], > 0 toward the target.
    #[serde(default = "one")]
    pub normal_velocity_m_s: f64,
    /// Tangential velocity v_T0 [m/s].
    #[serde(default)]
    pub tangential_velocity_m_s: f64,
    /// Angular velocity ω0 [rad/s] about y.
    #[serde(default)]
    pub angular_velocity_rad_s: f64,
    /// Start gap [m]; default a_F0 (the range edge).
    pub start_gap_m: Option<f64>,
    /// `oblique` (default for a plane) or `normal`.
    pub scene: Option<ImpactScene>,
}

/// Which motion an impact on a plane simulates (`impact.scene`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ImpactScene {
    /// Normal and tangential motion with rotation (planes only).
    Oblique,
    /// Normal motion only.
    Normal,
}

fn one() -> f64 {
    1.0
}

impl Default for Impact {
    fn default() -> Self {
        Impact {
            normal_velocity_m_s: 1.0,
            tangential_velocity_m_s: 0.0,
            angular_velocity_rad_s: 0.0,
            start_gap_m: None,
            scene: None,
        }
    }
}

/// Integration settings.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Integration {
    /// `dopri5` (default) or `verlet`.
    pub method: Option<IntegrationMethod>,
    /// Verlet time step [s]; default 1/4000 of the Hertz contact time.
    pub time_step_s: Option<f64>,
    /// Dormand–Prince tolerance [-]; default 1e-9.
    pub tolerance: Option<f64>,
    /// Simulated time limit [s].
    pub max_time_s: Option<f64>,
}

/// The integration method (`integration.method`); its accuracy setting is
/// `integration.tolerance` (Dormand–Prince) or `integration.time_step_s` (Verlet).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IntegrationMethod {
    /// Adaptive Dormand–Prince 5(4) (the default).
    Dopri5,
    /// Velocity Verlet with a fixed step.
    Verlet,
}

impl Scenario {
    /// Reads and validates a scenario file.
    pub fn load(path: &Path) -> Result<Self> {
        let s: Scenario = read_toml(path)?;
        s.scene(Model::AD2).map_err(|e| match e {
            Error::InvalidParameter { field, reason } => Error::Parse {
                path: path.to_path_buf(),
                message: format!("{field}: {reason}"),
            },
            e => e,
        })?;
        Ok(s)
    }

    /// The scene for `model`, validated.
    pub fn scene(&self, model: Model) -> Result<Scene<f64>> {
        let b = &self.particle;
        positive("particle.radius_m", b.radius_m)?;
        let m1 = mass("particle", b.radius_m, b.density_kg_m3, b.mass_kg)?;
        positive("particle.youngs_modulus_pa", b.youngs_modulus_pa)?;
        poisson("particle.poisson_ratio", b.poisson_ratio)?;
        let tg = &self.target;
        positive("target.youngs_modulus_pa", tg.youngs_modulus_pa)?;
        poisson("target.poisson_ratio", tg.poisson_ratio)?;
        let inertia = match b.inertia_kg_m2 {
            Some(i) => {
                positive("particle.inertia_kg_m2", i)?;
                i
            }
            None => 0.4 * m1 * b.radius_m * b.radius_m,
        };
        let (geometry, r_eff, m_eff, z0) = self.geometry(m1)?;
        let c = &self.contact;
        positive("contact.adhesion_distance_m", c.adhesion_distance_m)?;
        non_negative("contact.adhesion_force_n", c.adhesion_force_n)?;
        non_negative("contact.friction_coefficient", c.friction_coefficient)?;
        let w = hysteresis_energy(c)?;
        let (e_star, g_eff) = self.moduli()?;
        let params = Params {
            r_eff,
            m_eff,
            inertia,
            lever: b.radius_m,
            e_star,
            g_eff,
            mu: c.friction_coefficient,
            a_f0: c.adhesion_distance_m,
            f_l: c.adhesion_force_n,
            w,
            k_lat: f64::INFINITY,
            w_adh: 0.0,
        };
        params.validate()?;
        let scene = Scene {
            params,
            model,
            geometry,
            z0,
        };
        scene.validate_start(&self.start())?;
        if let Some(t) = self.integration.max_time_s {
            positive("integration.max_time_s", t)?;
        }
        Ok(scene)
    }

    /// The geometry of the scene, with the effective radius [m] and mass [kg] and the start
    /// distance of the centres z0 [m], for a particle of mass `m1` [kg]: a plane (oblique or
    /// normal, as `impact.scene` says) or a second sphere (normal only; its radius, and its
    /// density or mass, required).
    fn geometry(&self, m1: f64) -> Result<(Geometry, f64, f64, f64)> {
        let (b, tg) = (&self.particle, &self.target);
        Ok(match tg.kind {
            TargetKind::Plane => {
                let g = match self.impact.scene {
                    None | Some(ImpactScene::Oblique) => Geometry::ObliquePlane,
                    Some(ImpactScene::Normal) => Geometry::NormalPlane,
                };
                (g, b.radius_m, m1, b.radius_m)
            }
            TargetKind::Sphere => {
                if self.impact.scene == Some(ImpactScene::Oblique) {
                    return Err(Error::param(
                        "impact.scene",
                        "two spheres support only \"normal\" (got \"oblique\")",
                    ));
                }
                let r2 = tg.radius_m.ok_or_else(|| {
                    Error::param("target.radius_m", "required for a sphere target")
                })?;
                positive("target.radius_m", r2)?;
                let m2 = mass("target", r2, tg.density_kg_m3, tg.mass_kg)?;
                (
                    Geometry::NormalSpheres,
                    b.radius_m * r2 / (b.radius_m + r2),
                    m1 * m2 / (m1 + m2),
                    b.radius_m + r2,
                )
            }
        })
    }

    /// The effective modulus E* [Pa] and shear modulus G_eff [Pa]: the values given, checked,
    /// else those of the two materials.
    fn moduli(&self) -> Result<(f64, f64)> {
        let (b, tg, c) = (&self.particle, &self.target, &self.contact);
        let (e1, n1, e2, n2) = (
            b.youngs_modulus_pa,
            b.poisson_ratio,
            tg.youngs_modulus_pa,
            tg.poisson_ratio,
        );
        let e_star = match c.effective_modulus_pa {
            Some(e) => {
                positive("contact.effective_modulus_pa", e)?;
                e
            }
            None => effective_modulus(e1, n1, e2, n2),
        };
        let g_eff = match c.shear_modulus_eff_pa {
            Some(g) => {
                positive("contact.shear_modulus_eff_pa", g)?;
                g
            }
            None => mindlin_shear_modulus(e1, n1, e2, n2),
        };
        Ok((e_star, g_eff))
    }

    /// Whether the scene moves along the normal only: a sphere target (two spheres have no
    /// oblique scene) or `impact.scene = "normal"`.
    pub fn normal_only(&self) -> bool {
        self.target.kind == TargetKind::Sphere || self.impact.scene == Some(ImpactScene::Normal)
    }

    /// A warning when the initial condition has motion the scene does not simulate: a
    /// non-zero tangential [m/s] or angular [rad/s] velocity in a normal-only scene
    /// ([`Scenario::normal_only`]); it names the keys and their values. `None` otherwise.
    pub fn unused_start(&self) -> Option<String> {
        if !self.normal_only() {
            return None;
        }
        let i = &self.impact;
        let unused: Vec<String> = [
            (
                "impact.tangential_velocity_m_s",
                i.tangential_velocity_m_s,
                "m/s",
            ),
            (
                "impact.angular_velocity_rad_s",
                i.angular_velocity_rad_s,
                "rad/s",
            ),
        ]
        .into_iter()
        .filter(|(_, v, _)| *v != 0.0)
        .map(|(k, v, u)| format!("{k} = {v} {u}"))
        .collect();
        if unused.is_empty() {
            return None;
        }
        let why = match self.target.kind {
            TargetKind::Sphere => {
                "target.kind = \"sphere\": two spheres move only along the normal"
            }
            TargetKind::Plane => {
                "impact.scene = \"normal\": the particle moves only along the normal"
            }
        };
        Some(format!(
            "{why}, so {} {} not simulated",
            unused.join(" and "),
            if unused.len() == 1 { "is" } else { "are" }
        ))
    }

    /// The initial condition.
    pub fn start(&self) -> Start<f64> {
        let i = &self.impact;
        Start {
            gap: i.start_gap_m.unwrap_or(self.contact.adhesion_distance_m),
            v_n: i.normal_velocity_m_s,
            v_t: i.tangential_velocity_m_s,
            omega: i.angular_velocity_rad_s,
        }
    }

    /// Integration options from the file, with defaults (the Verlet step defaults to
    /// [`DEFAULT_VERLET_FRACTION`] of the Hertz contact time of `scene`).
    pub fn options(&self, scene: &Scene<f64>) -> Result<Options> {
        let g = &self.integration;
        let method = match g.method.unwrap_or(IntegrationMethod::Dopri5) {
            IntegrationMethod::Dopri5 => {
                if g.time_step_s.is_some() {
                    return Err(Error::param(
                        "integration.time_step_s",
                        "applies to method \"verlet\"; dopri5 takes integration.tolerance",
                    ));
                }
                let tol = g.tolerance.unwrap_or(DEFAULT_TOLERANCE);
                positive("integration.tolerance", tol)?;
                Method::Dopri5 { tol }
            }
            IntegrationMethod::Verlet if g.tolerance.is_some() => {
                return Err(Error::param(
                    "integration.tolerance",
                    "applies to method \"dopri5\"; verlet takes integration.time_step_s",
                ))
            }
            IntegrationMethod::Verlet => Method::Verlet {
                dt: match g.time_step_s {
                    Some(dt) => {
                        positive("integration.time_step_s", dt)?;
                        dt
                    }
                    None => DEFAULT_VERLET_FRACTION * scene.contact_time_scale(&self.start())?,
                },
            },
        };
        let mut o = Options::new(method);
        o.max_time = g.max_time_s;
        Ok(o)
    }
}

/// Reads a TOML file into `T`; errors name the file (and the parser's line and column).
pub(crate) fn read_toml<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    toml::from_str(&text).map_err(|e| Error::Parse {
        path: path.to_path_buf(),
        message: e.to_string().trim_end().to_string(),
    })
}

/// The hysteresis energy W [J] of `c`: `hysteresis_energy_j`, or `hysteresis_factor` k_H times
/// a_F0 F_L; exactly one of them must be given, non-negative.
fn hysteresis_energy(c: &Contact) -> Result<f64> {
    Ok(match (c.hysteresis_energy_j, c.hysteresis_factor) {
        (Some(w), None) => {
            non_negative("contact.hysteresis_energy_j", w)?;
            w
        }
        (None, Some(k)) => {
            non_negative("contact.hysteresis_factor", k)?;
            k * c.adhesion_distance_m * c.adhesion_force_n
        }
        (Some(_), Some(_)) => {
            return Err(Error::param(
                "contact.hysteresis_energy_j",
                "give either hysteresis_energy_j or hysteresis_factor, not both",
            ))
        }
        (None, None) => {
            return Err(Error::param(
                "contact.hysteresis_energy_j",
                "missing: give hysteresis_energy_j (W) or hysteresis_factor (k_H)",
            ))
        }
    })
}

fn mass(who: &str, r: f64, rho: Option<f64>, m: Option<f64>) -> Result<f64> {
    match (rho, m) {
        (Some(rho), None) => {
            positive(&format!("{who}.density_kg_m3"), rho)?;
            Ok(4.0 / 3.0 * std::f64::consts::PI * r * r * r * rho)
        }
        (None, Some(m)) => {
            positive(&format!("{who}.mass_kg"), m)?;
            Ok(m)
        }
        (Some(_), Some(_)) => Err(Error::param(
            &format!("{who}.mass_kg"),
            "give either density_kg_m3 or mass_kg, not both",
        )),
        (None, None) => Err(Error::param(
            &format!("{who}.density_kg_m3"),
            "missing: give density_kg_m3 or mass_kg",
        )),
    }
}

/// Rejects a Poisson ratio outside (−1, 0.5]: ν = 0.5 (incompressible: cells, gels,
/// rubbers) is allowed, since no formula of the model divides by 1 − 2ν (E* = E/(1 − ν²),
/// G = E/(2(1 + ν)) and Mindlin's 1/G* = (2 − ν1)/G1 + (2 − ν2)/G2 are all finite there);
/// ν > 0.5 would mean a negative bulk modulus E/(3(1 − 2ν)), ν ≤ −1 a negative shear modulus.
pub(crate) fn poisson(field: &str, nu: f64) -> Result<()> {
    if nu.is_finite() && nu > -1.0 && nu <= 0.5 {
        Ok(())
    } else {
        Err(Error::param(
            field,
            format!(
                "must be in (−1, 0.5] (got {nu}): above 0.5 the bulk modulus E/(3(1 − 2ν)) \
                 would be negative, at −1 or below the shear modulus E/(2(1 + ν))"
            ),
        ))
    }
}
