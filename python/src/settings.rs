//! The settings of a fit as the Python layer passes them (a dict whose keys are the command
//! line's flags with `_` for `-`), parsed into the library's [`FitPlan`] as `cli/fit.rs`
//! parses the flags: the plan then checks every value with the flags' names.

use std::path::PathBuf;

use adhfit::fit::{
    is_contact_offset, Baseline, Bounds, ContactPointMethod, CurveOptions, FitModel, FitPlan,
    LateralOptions, Measured, Quantity, RangeFrom, Segments, TipOrigin, TipWindow,
};
use adhfit::io::{LateralSign, ProbeSettings, ReadOptions};
use pyo3::prelude::*;

use crate::errors::{setting, OrPy};

/// The settings dict (every key present; `None` where not given: the library's default, the
/// command line's when its flag is not given).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
pub struct Settings {
    scenario: Option<PathBuf>,
    probe_file: Option<PathBuf>,
    /// `--tip` (`tip=` of `Probe`).
    #[pyo3(default)]
    tip: Option<String>,
    radius: Option<f64>,
    /// `--half-angle` [degrees] (`half_angle=` of `Probe`).
    #[pyo3(default)]
    half_angle: Option<f64>,
    poisson: Option<f64>,
    probe_modulus: Option<f64>,
    probe_poisson: Option<f64>,
    experiment: Option<PathBuf>,
    model: Option<String>,
    free: Vec<String>,
    bounds: Vec<(String, f64, f64)>,
    initial: Vec<(String, f64)>,
    noise: Option<f64>,
    baseline_slope: bool,
    /// `--baseline fit|fixed` (`baseline=`).
    #[pyo3(default)]
    baseline: Option<String>,
    /// `--weight-cp DIST_M` (`weight_cp=`).
    #[pyo3(default)]
    weight_cp: Option<f64>,
    /// `--smooth-height` (`smooth_height=`).
    #[pyo3(default)]
    smooth_height: bool,
    retract_offset: bool,
    max_indentation: Option<f64>,
    force_window: Option<(f64, f64)>,
    /// `--range LO:HI` [m] (`range_m=`): tip positions, from the contact point where
    /// `range_from` is given.
    range_m: Option<(f64, f64)>,
    segment: Option<String>,
    contact_point: Option<String>,
    range_from: Option<String>,
    stride: Option<usize>,
    spring_constant: Option<f64>,
    sensitivity: Option<f64>,
    vcrit: Option<(f64, Option<f64>)>,
    lateral: Vec<PathBuf>,
    k_lat: Option<f64>,
    lateral_sign: Option<String>,
    starts: Option<usize>,
    seed: Option<u64>,
    max_iterations: Option<u64>,
    /// The stricter verdict (`strict=True`): a misfit beyond the noise makes a fit poor.
    #[pyo3(default)]
    strict: bool,
    /// `--depth-profile N` (`depth_profile=`).
    #[pyo3(default)]
    depth_profile: Option<usize>,
}

impl Settings {
    /// The plan of these settings.
    pub fn plan(&self) -> PyResult<FitPlan> {
        let quantity = |n: &str| n.parse::<Quantity>().or_py();
        let free = (self.free.iter())
            .map(|n| quantity(n))
            .collect::<PyResult<_>>()?;
        let mut bounds: Vec<(Quantity, Bounds)> = Vec::new();
        for (n, lo, hi) in &self.bounds {
            let q = quantity(n)?;
            bounds.retain(|(b, _)| *b != q);
            bounds.push((q, Bounds { lo: *lo, hi: *hi }));
        }
        let (mut contact_offset, mut initial) = (None, Vec::new());
        for (n, v) in &self.initial {
            match is_contact_offset(n) {
                true => contact_offset = Some(*v),
                false => initial.push((quantity(n)?, *v)),
            }
        }
        let model = (self.model.as_deref())
            .map(|m| m.parse::<FitModel>().map_err(|e| setting("model", e)))
            .transpose()?;
        let segments = (self.segment.as_deref())
            .map(|s| s.parse::<Segments>().or_py())
            .transpose()?;
        let contact_point = (self.contact_point.as_deref())
            .map(|s| s.parse::<ContactPointMethod>().or_py())
            .transpose()?;
        let range_from = (self.range_from.as_deref())
            .map(|s| s.parse::<RangeFrom>().or_py())
            .transpose()?;
        let lateral_sign = (self.lateral_sign.as_deref())
            .map(|s| {
                s.parse::<LateralSign>()
                    .map_err(|e| setting("lateral_sign", e))
            })
            .transpose()?;
        let baseline = baseline_mode(self.baseline.as_deref())?;
        let critical_velocity = match self.vcrit {
            Some((v, s)) => Some(Measured::critical_velocity("--vcrit", v, s).or_py()?),
            None => None,
        };
        Ok(FitPlan {
            scenario: self.scenario.clone(),
            probe: ProbeSettings {
                file: self.probe_file.clone(),
                tip: self.tip.clone(),
                radius_m: self.radius,
                half_angle_deg: self.half_angle,
                sample_poisson: self.poisson,
                probe_modulus_pa: self.probe_modulus,
                probe_poisson: self.probe_poisson,
            },
            experiment: self.experiment.clone(),
            model,
            free,
            bounds,
            curve: CurveOptions {
                noise: self.noise,
                baseline_slope: self.baseline_slope,
                baseline,
                weight_cp: self.weight_cp,
                smooth_height: self.smooth_height,
                retract_offset: self.retract_offset,
                max_indentation: self.max_indentation,
                force_window: self.force_window,
                tip_window: self.range_m.map(|(lo, hi)| TipWindow {
                    lo,
                    hi,
                    origin: if range_from.is_some() {
                        TipOrigin::ContactPoint
                    } else {
                        TipOrigin::Absolute
                    },
                }),
                segments,
                read: ReadOptions {
                    spring_constant: self.spring_constant,
                    stride: self.stride.unwrap_or(ReadOptions::DEFAULT_STRIDE),
                    sensitivity: self.sensitivity,
                },
                contact_point,
                range_from: range_from.unwrap_or_default(),
                contact_offset,
            },
            critical_velocity,
            lateral: LateralOptions {
                files: self.lateral.clone(),
                k_lat: self.k_lat,
                sign: lateral_sign.unwrap_or_default(),
            },
            initial,
            max_iterations: self.max_iterations,
            starts: self.starts,
            seed: self.seed.unwrap_or(FitPlan::DEFAULT_SEED),
            verbose: false,
            strict: self.strict,
            depth_profile: self.depth_profile,
        })
    }
}

/// `baseline=`: `"fit"` (the default) or `"fixed"` (`--baseline`).
fn baseline_mode(mode: Option<&str>) -> PyResult<Baseline> {
    match mode {
        None | Some("fit") => Ok(Baseline::Fit),
        Some("fixed") => Ok(Baseline::Fixed),
        Some(other) => Err(setting(
            "baseline",
            format!("\"{other}\" is not a baseline mode: \"fit\" or \"fixed\""),
        )),
    }
}
