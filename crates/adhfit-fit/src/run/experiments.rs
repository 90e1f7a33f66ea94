//! The experiments and bounds of an experiment file ([`ExperimentFile`], whose layout is in
//! `io`): data files read relative to the file, targets checked, each entry turned into an
//! [`Experiment`].

use std::path::Path;

use crate::experiment::{
    ContactSettings, CurveTarget, Experiment, FitRange, History, Kind, LateralTarget, Measured,
    Observable, TipOrigin, TipWindow,
};
use crate::quantity::{Bounds, Quantity};
use adhfit_afm::afm::Segments;
use adhfit_afm::io::{
    read_curve_with, read_history, read_lateral, CurveEntry, ExperimentFile, ForceHistory,
    HistoryEntry, ImpactEntry, LateralFile, LateralReadOptions, ReadOptions,
};
use adhfit_core::error::{Error, Result};
use adhfit_core::impact::Start;

/// A curve entry's contact-point settings (`contact_point`, `contact_offset_m`,
/// `range_from`; the defaults where absent).
pub(crate) fn entry_contact(c: &CurveEntry) -> ContactSettings {
    ContactSettings {
        method: c.contact_point.unwrap_or_default(),
        method_given: c.contact_point.is_some(),
        fallback_from: None,
        start: c.contact_offset_m,
        range_from: c.range_from.unwrap_or_default(),
    }
}

/// A curve entry's window of tip positions (`range_m`): from the contact point where the
/// entry gives `range_from`, else absolute.
pub(crate) fn entry_tip_window(c: &CurveEntry) -> Option<TipWindow> {
    c.range_m.map(|[lo, hi]| TipWindow {
        lo,
        hi,
        origin: if c.range_from.is_some() {
            TipOrigin::ContactPoint
        } else {
            TipOrigin::Absolute
        },
    })
}

/// What an experiment file (its layout is `io`'s) means to a fit: its bounds and experiments.
pub trait FileExperiments {
    /// Bounds by quantity.
    fn bounds(&self, path: &Path) -> Result<Vec<(Quantity, Bounds)>>;

    /// The experiments, with data files read relative to `dir`; `gap` is the start gap [m]
    /// of impacts (the scenario's). Curves that name no segment fit both.
    fn experiments(&self, path: &Path, gap: f64) -> Result<Vec<Experiment>> {
        self.experiments_with(path, gap, Segments::Both)
    }

    /// [`FileExperiments::experiments`] with `segments` for the curves that name none (the
    /// model's default).
    fn experiments_with(
        &self,
        path: &Path,
        gap: f64,
        segments: Segments,
    ) -> Result<Vec<Experiment>>;
}

impl FileExperiments for ExperimentFile {
    fn bounds(&self, path: &Path) -> Result<Vec<(Quantity, Bounds)>> {
        self.bounds
            .iter()
            .map(|(k, [lo, hi])| {
                let q: Quantity = k.parse().map_err(|e: Error| Error::Parse {
                    path: path.to_path_buf(),
                    message: format!("bounds: {e}"),
                })?;
                Ok((q, Bounds { lo: *lo, hi: *hi }))
            })
            .collect()
    }

    fn experiments_with(
        &self,
        path: &Path,
        gap: f64,
        segments: Segments,
    ) -> Result<Vec<Experiment>> {
        let dir = path.parent().unwrap_or(Path::new("."));
        let at = |what: &str, m: String| Error::Parse {
            path: path.to_path_buf(),
            message: format!("{what}: {m}"),
        };
        let mut out = Vec::new();
        for c in &self.curve {
            out.push(curve_experiment(c, dir, segments, &at)?);
        }
        if let Some(v) = &self.critical_velocity {
            let m = Measured::new("critical_velocity", v.value_m_s, v.sigma_m_s)
                .map_err(|e| at("critical_velocity", e.to_string()))?;
            let mut e = Experiment::critical_velocity(m);
            e.weight = v.weight.unwrap_or(1.0);
            out.push(e);
        }
        for (i, m) in self.impact.iter().enumerate() {
            out.push(impact_experiment(i, m, gap, &at)?);
        }
        for h in &self.history {
            out.push(history_experiment(h, dir, gap, &at)?);
        }
        for l in &self.lateral {
            let opts = LateralReadOptions { sign: l.sign };
            let file = read_lateral(&dir.join(&l.file), &opts)?;
            for e in lateral_experiments(file, l.k_lat_n_m, l.noise_n) {
                out.push(Experiment {
                    weight: l.weight.unwrap_or(1.0),
                    ..e
                });
            }
        }
        Ok(out)
    }
}

/// The error of an experiment file's key `what` (a parse error naming the file).
type At<'a> = dyn Fn(&str, String) -> Error + 'a;

/// A `[[curve]]` entry's experiment: its file read relative to `dir`, on the entry's segments
/// (else `segments`), its range checked.
fn curve_experiment(
    c: &CurveEntry,
    dir: &Path,
    segments: Segments,
    at: &At<'_>,
) -> Result<Experiment> {
    let opts = ReadOptions {
        spring_constant: c.spring_constant_n_m,
        stride: c.stride.unwrap_or(1),
        sensitivity: c.sensitivity_m_v,
    };
    let curve = read_curve_with(&dir.join(&c.file), &opts)?;
    let segments = c.segment.unwrap_or(segments);
    let range = FitRange {
        max_indentation: c.max_indentation_m,
        force_window: c.force_window_n.map(|[lo, hi]| (lo, hi)),
        tip_window: entry_tip_window(c),
        segments,
    };
    range
        .validate()
        .map_err(|e| at(&format!("curve {}", c.file.display()), e.to_string()))?;
    Ok(Experiment {
        name: curve.name.clone(),
        weight: c.weight.unwrap_or(1.0),
        kind: Kind::ForceCurve(CurveTarget {
            curve,
            sigma: c.noise_n,
            baseline_slope: c.baseline_slope,
            retract_offset: c.retract_offset,
            range,
            contact: entry_contact(c),
            tip: None,
            jkr: false,
            baseline: Default::default(),
            weight_cp: None,
            smoothing: None,
        }),
    })
}

/// The `[[impact]]` entry `i`'s experiment: its observables with their σ, from the start gap
/// `gap` [m].
fn impact_experiment(i: usize, m: &ImpactEntry, gap: f64, at: &At<'_>) -> Result<Experiment> {
    let name = m.name.clone().unwrap_or(format!("impact {}", i + 1));
    let mut targets = Vec::new();
    for (obs, v) in [
        (Observable::Restitution, m.restitution),
        (
            Observable::TangentialVelocity,
            m.rebound_tangential_velocity_m_s,
        ),
        (Observable::Spin, m.rebound_angular_velocity_rad_s),
        (Observable::ContactDuration, m.contact_duration_s),
    ] {
        if let Some([value, sigma]) = v {
            let what = format!("impact[{i}].{}", obs.name());
            let meas = Measured::new(&what, value, sigma).map_err(|e| at(&what, e.to_string()))?;
            targets.push((obs, meas));
        }
    }
    Ok(Experiment {
        name,
        weight: m.weight.unwrap_or(1.0),
        kind: Kind::Impact {
            start: Start {
                gap,
                v_n: m.normal_velocity_m_s,
                v_t: m.tangential_velocity_m_s,
                omega: m.angular_velocity_rad_s,
            },
            targets,
        },
    })
}

/// A `[[history]]` entry's experiment: its file read relative to `dir`, each force column with
/// its σ, from the start gap `gap` [m].
fn history_experiment(h: &HistoryEntry, dir: &Path, gap: f64, at: &At<'_>) -> Result<Experiment> {
    let file = dir.join(&h.file);
    let ForceHistory { t, f_n, f_t } = read_history(&file)?;
    let pair = |v: Option<Vec<f64>>, s: Option<f64>, col: &str| match (v, s) {
        (Some(v), Some(s)) => Ok(Some((v, s))),
        (None, _) => Ok(None),
        (Some(_), None) => Err(at(
            "history",
            format!(
                "{} has a {col} column: give its sigma_{col}_n",
                file.display()
            ),
        )),
    };
    Ok(Experiment {
        name: h.file.display().to_string(),
        weight: h.weight.unwrap_or(1.0),
        kind: Kind::History(History {
            start: Start {
                gap,
                v_n: h.normal_velocity_m_s,
                v_t: h.tangential_velocity_m_s,
                omega: h.angular_velocity_rad_s,
            },
            t,
            f_n: pair(f_n, h.sigma_f_n_n, "f_n")?,
            f_t: pair(f_t, h.sigma_f_t_n, "f_t")?,
        }),
    })
}

/// One experiment per contact of the lateral file `file` (named "FILE contact ID"), with the
/// lever's lateral stiffness `k_lat` [N/m] where known and the noise `sigma` [N] where given.
pub(crate) fn lateral_experiments(
    file: LateralFile,
    k_lat: Option<f64>,
    sigma: Option<f64>,
) -> Vec<Experiment> {
    let path = file.path.display().to_string();
    (file.contacts.into_iter())
        .map(|contact| Experiment {
            name: format!("{path} contact {}", contact.id),
            weight: 1.0,
            kind: Kind::Lateral(LateralTarget {
                file: file.path.clone(),
                contact,
                k_lat,
                sigma,
            }),
        })
        .collect()
}
