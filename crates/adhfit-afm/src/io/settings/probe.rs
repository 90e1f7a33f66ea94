//! Probe–sample files (TOML) for AFM force curves: the probe's radius and material (or
//! `rigid = true`), the sample's Young's modulus and Poisson ratio, and optional starting
//! values of the adhesion. SI, with the unit in the field name; validated on load like a
//! scenario, and errors name the file and the field. Nothing an impact needs (density,
//! velocity, friction) is asked for.
//!
//! ```toml
//! [probe]
//! shape = "paraboloid"     # default; sphere, cone, pyramid3, pyramid4, cylinder (`tip`)
//! radius_m = 5e-6          # paraboloid, sphere or cylinder radius R
//! # half_angle_deg = 17.5  # a cone's half-opening angle, a pyramid's face angle
//! rigid = true             # or youngs_modulus_pa + poisson_ratio
//! [sample]
//! youngs_modulus_pa = 3e3  # starting value when E or E_star is free
//! poisson_ratio = 0.5      # default 0.5 (incompressible: cells, gels)
//! [adhesion]               # optional starting (or fixed) values
//! adhesion_distance_m = 1e-9
//! adhesion_force_n = 1e-10
//! hysteresis_factor = 1.0  # or hysteresis_energy_j
//! ```
//!
//! The same description comes from command-line flags ([`ProbeSettings`]: `--tip`,
//! `--radius`, `--half-angle`, `--poisson`, `--probe-modulus`, `--probe-poisson`), which
//! override the file's values.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::io::settings::scenario::{poisson, read_toml};
use crate::io::settings::tip::{tip_of, TipNames};
use adhfit_core::contact::{compliance, effective_modulus_with, non_negative, positive, Tip};
use adhfit_core::error::{Error, Result};

/// A probe–sample file as written.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeFile {
    /// The probe (tip).
    #[serde(default)]
    pub probe: ProbeSection,
    /// The sample.
    #[serde(default)]
    pub sample: SampleSection,
    /// Starting (or fixed) values of the adhesion and hysteresis.
    #[serde(default)]
    pub adhesion: AdhesionSection,
}

/// `[probe]`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeSection {
    /// The tip's shape: `paraboloid` (the default), `sphere`, `cone`, `pyramid3`, `pyramid4`
    /// or `cylinder` (`adhfit_core::contact::Tip`).
    pub shape: Option<String>,
    /// Radius R [m] of the paraboloid, sphere or cylinder.
    pub radius_m: Option<f64>,
    /// The half-opening angle of a cone, the face angle of a pyramid [degrees].
    pub half_angle_deg: Option<f64>,
    /// A rigid probe (its compliance is neglected); the default without a modulus.
    pub rigid: Option<bool>,
    /// Young's modulus E_p [Pa] of an elastic probe (with `poisson_ratio`).
    pub youngs_modulus_pa: Option<f64>,
    /// Poisson ratio ν_p [-] of an elastic probe, −1 < ν ≤ 0.5.
    pub poisson_ratio: Option<f64>,
}

/// `[sample]`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SampleSection {
    /// Young's modulus E [Pa]: the fixed value, or the start when E or E_star is free.
    pub youngs_modulus_pa: Option<f64>,
    /// Poisson ratio ν [-], −1 < ν ≤ 0.5; default 0.5.
    pub poisson_ratio: Option<f64>,
}

/// `[adhesion]` (docs/model.md §3): values for the models with attraction (`dmt`, `ad`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdhesionSection {
    /// Adhesion distance a_F0 [m].
    pub adhesion_distance_m: Option<f64>,
    /// Adhesion force F_L [N].
    pub adhesion_force_n: Option<f64>,
    /// Hysteresis factor k_H = W/(a_F0 F_L) [-] (eq. 6); or `hysteresis_energy_j`.
    pub hysteresis_factor: Option<f64>,
    /// Hysteresis energy W [J] per cycle (eq. 6); or `hysteresis_factor`.
    pub hysteresis_energy_j: Option<f64>,
}

/// The probe's material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ProbeMaterial {
    /// Rigid: E* = E/(1 − ν²) of the sample alone.
    Rigid,
    /// Elastic, 1/E* = (1 − ν²)/E + (1 − ν_p²)/E_p.
    Elastic {
        /// Young's modulus E_p [Pa].
        youngs_modulus_pa: f64,
        /// Poisson ratio ν_p [-].
        poisson_ratio: f64,
    },
}

/// The hysteresis as given: W [J] or k_H [-] (one determines the other, eq. 6).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HysteresisValue {
    /// W [J].
    Energy(f64),
    /// k_H [-].
    Factor(f64),
}

/// A validated probe–sample description: what a force-curve fit needs, and nothing else.
#[derive(Clone, Debug, PartialEq)]
pub struct ProbeSample {
    /// The tip's shape and size.
    pub tip: Tip,
    /// Probe radius R [m]: R_eff of a paraboloid or sphere on a plane, a cylinder's radius;
    /// [`SHARP_TIP_RADIUS`] for a cone or pyramid, whose force law has no radius.
    pub radius_m: f64,
    /// The probe's material.
    pub probe: ProbeMaterial,
    /// Sample Young's modulus E [Pa], where given.
    pub sample_modulus_pa: Option<f64>,
    /// Sample Poisson ratio ν [-], −1 < ν ≤ 0.5.
    pub sample_poisson: f64,
    /// Adhesion distance a_F0 [m], where given.
    pub adhesion_distance_m: Option<f64>,
    /// Adhesion force F_L [N], where given.
    pub adhesion_force_n: Option<f64>,
    /// Hysteresis W or k_H, where given.
    pub hysteresis: Option<HysteresisValue>,
    /// Where the description came from, for errors: the file, or "the command line".
    pub source: String,
}

/// The scene's R [m] of a cone or pyramid: their laws read no radius, and the checks that
/// measure an indentation against R read the tip ([`ProbeSample::validity_depth`]).
pub const SHARP_TIP_RADIUS: f64 = 1.0;

/// The default sample Poisson ratio: 0.5, incompressible (cells, gels, most soft samples).
pub(super) const DEFAULT_SAMPLE_POISSON: f64 = 0.5;

/// A probe–sample description as a front end gives it: an optional file and values that
/// override it (the flags `--radius`, `--poisson`, `--probe-modulus`, `--probe-poisson`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ProbeSettings {
    /// Probe–sample file (`--probe`).
    pub file: Option<PathBuf>,
    /// The tip's shape (`--tip`).
    pub tip: Option<String>,
    /// Probe radius R [m] (`--radius`).
    pub radius_m: Option<f64>,
    /// A cone's half-opening angle or a pyramid's face angle [degrees] (`--half-angle`).
    pub half_angle_deg: Option<f64>,
    /// Sample Poisson ratio ν [-] (`--poisson`).
    pub sample_poisson: Option<f64>,
    /// Probe Young's modulus E_p [Pa] (`--probe-modulus`); without it the probe is rigid.
    pub probe_modulus_pa: Option<f64>,
    /// Probe Poisson ratio ν_p [-] (`--probe-poisson`).
    pub probe_poisson: Option<f64>,
}

impl ProbeSettings {
    /// Whether anything is given.
    pub fn is_given(&self) -> bool {
        *self != ProbeSettings::default()
    }

    /// Reads the file (if any), applies the overrides and validates the result. Errors name
    /// the file and its field, or the flag.
    pub fn resolve(&self) -> Result<ProbeSample> {
        let (mut f, source) = match &self.file {
            Some(p) => (read_toml::<ProbeFile>(p)?, p.display().to_string()),
            None => (ProbeFile::default(), String::new()),
        };
        // A field is named by the flag when a flag gave it, else by the file's key.
        let mut names = Names::default();
        if let Some(t) = &self.tip {
            f.probe.shape = Some(t.clone());
            names.tip.shape = "--tip";
        }
        if let Some(r) = self.radius_m {
            f.probe.radius_m = Some(r);
            names.tip.radius = "--radius";
        }
        if let Some(a) = self.half_angle_deg {
            f.probe.half_angle_deg = Some(a);
            names.tip.angle = "--half-angle";
        }
        if let Some(n) = self.sample_poisson {
            f.sample.poisson_ratio = Some(n);
            names.sample_poisson = "--poisson";
        }
        if let Some(e) = self.probe_modulus_pa {
            f.probe.youngs_modulus_pa = Some(e);
            f.probe.rigid = None;
            names.probe_modulus = "--probe-modulus";
        }
        if let Some(n) = self.probe_poisson {
            f.probe.poisson_ratio = Some(n);
            names.probe_poisson = "--probe-poisson";
        }
        let source = if source.is_empty() {
            "the command line".to_string()
        } else {
            source
        };
        f.validate(&names, &source)
            .map_err(|e| match (&self.file, e) {
                (Some(p), Error::InvalidParameter { field, reason })
                    if !field.starts_with("--") =>
                {
                    Error::Parse {
                        path: p.clone(),
                        message: format!("{field}: {reason}"),
                    }
                }
                (_, Error::InvalidParameter { field, reason }) => Error::setting(field, reason),
                (_, e) => e,
            })
    }
}

/// How each value is named in errors: the file's key, or the flag that gave it.
struct Names {
    tip: TipNames,
    sample_poisson: &'static str,
    probe_modulus: &'static str,
    probe_poisson: &'static str,
}

impl Default for Names {
    fn default() -> Self {
        Names {
            tip: TipNames {
                shape: "probe.shape",
                radius: "probe.radius_m",
                angle: "probe.half_angle_deg",
            },
            sample_poisson: "sample.poisson_ratio",
            probe_modulus: "probe.youngs_modulus_pa",
            probe_poisson: "probe.poisson_ratio",
        }
    }
}

impl ProbeFile {
    /// Reads and validates a probe–sample file.
    pub fn load(path: &Path) -> Result<ProbeSample> {
        ProbeSettings {
            file: Some(path.to_path_buf()),
            ..ProbeSettings::default()
        }
        .resolve()
    }

    fn validate(&self, n: &Names, source: &str) -> Result<ProbeSample> {
        let p = &self.probe;
        let tip = tip_of(p.shape.as_deref(), p.radius_m, p.half_angle_deg, &n.tip)?;
        let radius_m = p.radius_m.unwrap_or(SHARP_TIP_RADIUS);
        let probe =
            match (p.rigid, p.youngs_modulus_pa, p.poisson_ratio) {
                (Some(true), Some(_), _) => {
                    return Err(Error::param(
                        "probe.rigid",
                        "a rigid probe has no youngs_modulus_pa: drop one of them",
                    ))
                }
                (Some(true), None, Some(_)) => {
                    return Err(Error::param(
                        n.probe_poisson,
                        "a rigid probe has no Poisson ratio: drop it, or give its Young's modulus",
                    ))
                }
                (Some(false), None, _) => return Err(Error::param(
                    n.probe_modulus,
                    "missing: rigid = false needs the probe's youngs_modulus_pa and poisson_ratio",
                )),
                (_, None, Some(_)) => {
                    return Err(Error::param(
                        n.probe_modulus,
                        "missing: a probe Poisson ratio needs the probe's Young's modulus \
                     (--probe-modulus or probe.youngs_modulus_pa)",
                    ))
                }
                (_, None, None) => ProbeMaterial::Rigid,
                (_, Some(e), nu) => {
                    positive(n.probe_modulus, e)?;
                    let nu = nu.ok_or_else(|| {
                        Error::param(
                            n.probe_poisson,
                            "missing: an elastic probe needs its Poisson ratio \
                         (--probe-poisson or probe.poisson_ratio)",
                        )
                    })?;
                    poisson(n.probe_poisson, nu)?;
                    ProbeMaterial::Elastic {
                        youngs_modulus_pa: e,
                        poisson_ratio: nu,
                    }
                }
            };
        let s = &self.sample;
        if let Some(e) = s.youngs_modulus_pa {
            positive("sample.youngs_modulus_pa", e)?;
        }
        let sample_poisson = s.poisson_ratio.unwrap_or(DEFAULT_SAMPLE_POISSON);
        poisson(n.sample_poisson, sample_poisson)?;
        let a = &self.adhesion;
        if let Some(x) = a.adhesion_distance_m {
            positive("adhesion.adhesion_distance_m", x)?;
        }
        if let Some(x) = a.adhesion_force_n {
            non_negative("adhesion.adhesion_force_n", x)?;
        }
        let hysteresis = match (a.hysteresis_energy_j, a.hysteresis_factor) {
            (Some(_), Some(_)) => {
                return Err(Error::param(
                    "adhesion.hysteresis_energy_j",
                    "give either hysteresis_energy_j or hysteresis_factor, not both",
                ))
            }
            (Some(w), None) => {
                non_negative("adhesion.hysteresis_energy_j", w)?;
                Some(HysteresisValue::Energy(w))
            }
            (None, Some(k)) => {
                non_negative("adhesion.hysteresis_factor", k)?;
                Some(HysteresisValue::Factor(k))
            }
            (None, None) => None,
        };
        Ok(ProbeSample {
            tip,
            radius_m,
            probe,
            sample_modulus_pa: s.youngs_modulus_pa,
            sample_poisson,
            adhesion_distance_m: a.adhesion_distance_m,
            adhesion_force_n: a.adhesion_force_n,
            hysteresis,
            source: source.to_string(),
        })
    }
}

impl ProbeSample {
    /// The tip law where it is not the paraboloid of R_eff that the contact model of
    /// docs/model.md §4 carries (with its adhesion): a sphere, cone, pyramid or cylinder,
    /// whose elastic force E* φ(δ) replaces the Hertz force.
    pub fn tip_law(&self) -> Option<Tip> {
        (!matches!(self.tip, Tip::Paraboloid { .. })).then_some(self.tip)
    }

    /// The probe's compliance term (1 − ν_p²)/E_p [1/Pa] of 1/E* (0 for a rigid probe).
    pub fn probe_compliance(&self) -> f64 {
        match self.probe {
            ProbeMaterial::Rigid => 0.0,
            ProbeMaterial::Elastic {
                youngs_modulus_pa: e,
                poisson_ratio: nu,
            } => compliance(e, nu),
        }
    }

    /// E* [Pa] for a sample modulus `e` [Pa]: 1/E* = (1 − ν²)/E + (1 − ν_p²)/E_p
    /// (docs/model.md §3).
    pub fn effective_modulus(&self, e: f64) -> f64 {
        effective_modulus_with(e, self.sample_poisson, self.probe_compliance())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn write(text: &str) -> (tempfile::TempDir, PathBuf) {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("probe.toml");
        std::fs::write(&p, text).unwrap();
        (d, p)
    }

    #[test]
    fn a_file_with_a_rigid_probe_and_incompressible_sample() {
        let (_d, p) = write(
            "[probe]\nradius_m = 5e-6\nrigid = true\n[sample]\nyoungs_modulus_pa = 3e3\n\
             poisson_ratio = 0.5\n[adhesion]\nadhesion_force_n = 1e-10\nhysteresis_factor = 1.0\n",
        );
        let s = ProbeFile::load(&p).unwrap();
        assert_eq!(s.probe, ProbeMaterial::Rigid);
        assert_relative_eq!(s.effective_modulus(3e3), 4e3, max_relative = 1e-14);
        assert_eq!(s.hysteresis, Some(HysteresisValue::Factor(1.0)));
    }

    #[test]
    fn flags_override_the_file_and_an_elastic_probe_adds_its_compliance() {
        let (_d, p) = write("[probe]\nradius_m = 1e-6\n[sample]\npoisson_ratio = 0.3\n");
        let s = ProbeSettings {
            file: Some(p),
            radius_m: Some(2e-6),
            sample_poisson: Some(0.5),
            probe_modulus_pa: Some(1e5),
            probe_poisson: Some(0.0),
            ..Default::default()
        }
        .resolve()
        .unwrap();
        assert_relative_eq!(s.radius_m, 2e-6);
        // 1/E* = 0.75/3e4 + 1/1e5 = 3.5e-5.
        assert_relative_eq!(s.effective_modulus(3e4), 1.0 / 3.5e-5, max_relative = 1e-12);
    }

    #[test]
    fn bad_fields_are_named_with_the_file() {
        for (text, field) in [
            ("[probe]\nradius_m = -1.0\n", "probe.radius_m"),
            (
                "[probe]\nradius_m = 1e-6\n[sample]\npoisson_ratio = 0.6\n",
                "sample.poisson_ratio",
            ),
            (
                "[probe]\nradius_m = 1e-6\nrigid = true\nyoungs_modulus_pa = 1e9\n",
                "probe.rigid",
            ),
            ("[probe]\nradius_m = 1e-6\nradius = 2\n", "radius"),
            ("[sample]\npoisson_ratio = 0.5\n", "probe.radius_m"),
        ] {
            let (_d, p) = write(text);
            let e = ProbeFile::load(&p).unwrap_err().to_string();
            assert!(e.contains(&p.display().to_string()), "{e}");
            assert!(e.contains(field), "{field}: {e}");
        }
        let e = ProbeSettings {
            radius_m: Some(1e-6),
            sample_poisson: Some(0.51),
            ..Default::default()
        }
        .resolve()
        .unwrap_err()
        .to_string();
        assert!(e.contains("--poisson") && e.contains("bulk modulus"), "{e}");
    }
}
