//! One contact of an AFM lateral force file (friction loops, docs/model.md §10) as an experiment
//! (`lateral_curve`): its records' lateral forces against the quasi-static lateral path
//! ([`lateral_path`]) at the fit's parameters, with G_eff, µ, F_L (and the normal law) and
//! the lever's lateral stiffness k_lat entering.
//!
//! Nuisance coordinates, in order:
//! - v, the initial tangential force of the fresh contact as f_init = F_c,1 tanh(v) (F_c,1 the
//!   first record's friction limit): always inside the Coulomb cone, so its Jacobian column
//!   does not vanish at a clip (it vanishes once the first slip has wiped the spring's
//!   memory, where the data do not determine it);
//! - one lateral force offset [N] per record (the signal's zero drifts with the load), which
//!   enters linearly.
//!
//! The lever: the experiment's own k_lat where its file gives one, else the fit's k_lat
//! ([`Params::k_lat`]: fixed by `--k-lat`, free, or infinite for a laterally rigid lever).

use serde::Serialize;

use crate::experiment::measurement::{
    Clues, Context, LateralClue, LinearColumn, Measurement, PointColumns, Values,
};
use adhfit_afm::afm::{loop_height, noise_estimate, stick_slope};
use adhfit_afm::io::LateralFileContact;
use adhfit_core::contact::{
    friction_force, lateral_path, Branch, LateralContact, LoadControl, Params, RecordResponse,
};
use adhfit_core::error::{Error, Result};
use adhfit_core::real::{c, Real};

/// One contact of a lateral file, with how its lever and noise are known.
#[derive(Clone, Debug)]
pub struct LateralTarget {
    /// The file the contact was read from.
    pub file: std::path::PathBuf,
    /// The contact: its records (held load, base positions [m], lateral forces [N] on the
    /// tip) in measurement order.
    pub contact: LateralFileContact,
    /// Lateral stiffness [N/m] of this record's lever and tip where known (an experiment
    /// file's `k_lat_n_m`); `None`: the fit's k_lat.
    pub k_lat: Option<f64>,
    /// Lateral force noise σ [N]; `None`: estimated from second differences of the records.
    pub sigma: Option<f64>,
}

/// A record's fitted state, for the report (`experiments[].lateral.records`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RecordFit {
    /// The record's id in the file.
    pub record: String,
    /// Normal load set point F_N* [N].
    pub load_n: f64,
    /// The normal branch it is held on: `loading` or `unloading` (a load lowered within
    /// the contact, docs/model.md §10).
    pub branch: &'static str,
    /// Overlap h [m] at the held load.
    pub overlap_m: f64,
    /// Fitted friction limit F_c [N].
    pub friction_n: f64,
    /// Half the measured loop's height [N] (the friction force the data show).
    pub measured_friction_n: f64,
    /// Tangential contact stiffness k_T = 8 G_eff sqrt(R h) [N/m] (eq. 13).
    pub contact_stiffness_n_m: f64,
    /// Stick slope k_eff [N/m] (k_T in series with k_lat).
    pub stick_slope_n_m: f64,
    /// Fitted lateral force offset [N].
    pub force_offset_n: f64,
    /// Fraction [1] of the samples that slip (a Coulomb clip acted).
    pub slip_fraction: f64,
    /// Number of samples that slip.
    pub slipped_samples: usize,
}

/// A lateral experiment's fitted state (`experiments[].lateral`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LateralFit {
    /// The contact's id in the file.
    pub contact: String,
    /// Lateral stiffness [N/m] of lever and tip used (`null`: laterally rigid).
    pub k_lat_n_m: Option<f64>,
    /// Where k_lat came from: `file` (the experiment's), `fit` (free or `--k-lat`) or
    /// `rigid`.
    pub k_lat_from: &'static str,
    /// Fitted initial tangential force f_init [N] of the fresh contact.
    pub initial_force_n: f64,
    /// Lateral force noise σ [N] used to weigh the records.
    pub noise_n: f64,
    /// Per record.
    pub records: Vec<RecordFit>,
}

impl LateralTarget {
    /// Number of values (samples over all records).
    fn len(&self) -> usize {
        self.contact.records.iter().map(|r| r.force.len()).sum()
    }

    /// The lever stiffness the prediction uses: the experiment's own, else the fit's when
    /// finite, else none (rigid).
    fn lever<T: Real>(&self, p: &Params<T>) -> Option<T> {
        match self.k_lat {
            Some(k) => Some(c::<T>(k)),
            None if p.k_lat.re().is_finite() => Some(p.k_lat),
            None => None,
        }
    }

    /// The response of every record at `p` with the initial-force coordinate `v`.
    fn responses<T: Real>(
        &self,
        ctx: &Context<'_>,
        p: &Params<T>,
        v: T,
    ) -> Result<Vec<RecordResponse<T>>> {
        let records = self.contact.records();
        let at = |e: Error| Error::experiment(ctx.name, e.to_string());
        let first = records
            .first()
            .ok_or_else(|| Error::experiment(ctx.name, "the contact has no records"))?;
        let held = LoadControl::fresh(ctx.scene.model.normal)
            .hold(p, first.load)
            .map_err(|e| Error::experiment(ctx.name, format!("record 0: {e}")))?;
        let f_init = friction_force(p, ctx.scene.model.limit, &held) * v.tanh();
        let contact = LateralContact {
            f_init,
            records: &records,
        };
        lateral_path(p, ctx.scene.model, self.lever(p), &contact).map_err(at)
    }

    /// The noise σ [N]: given, else the median of the records' second-difference estimates.
    fn noise(&self) -> f64 {
        if let Some(s) = self.sigma {
            return s;
        }
        let mut s: Vec<f64> = (self.contact.records.iter())
            .map(|r| noise_estimate(&r.force))
            .collect();
        adhfit_afm::afm::median(&mut s)
    }

    /// The fitted state of every record at `p` with the nuisance values `nuisance` (v, then
    /// the offsets) and the noise σ [N] the fit weighed them with, for the report; `None`
    /// where the path cannot be evaluated.
    pub fn fit_state(
        &self,
        ctx: &Context<'_>,
        p: &Params<f64>,
        nuisance: &[f64],
        noise: f64,
    ) -> Option<LateralFit> {
        let v = *nuisance.first()?;
        let resp = self.responses(ctx, p, v).ok()?;
        let records = (self.contact.records.iter().zip(&resp).enumerate())
            .map(|(i, (rec, r))| RecordFit {
                record: rec.id.clone(),
                load_n: rec.load,
                branch: branch_name(&r.held.branch),
                overlap_m: r.held.h,
                friction_n: r.f_c,
                measured_friction_n: loop_height(&rec.force).1,
                contact_stiffness_n_m: r.k_t,
                stick_slope_n_m: r.k_eff,
                force_offset_n: nuisance.get(1 + i).copied().unwrap_or(f64::NAN),
                slip_fraction: r.slipped.iter().filter(|s| **s).count() as f64
                    / r.slipped.len().max(1) as f64,
                slipped_samples: r.slipped.iter().filter(|s| **s).count(),
            })
            .collect();
        let f_c1 = resp.first().map_or(0.0, |r| r.f_c);
        Some(LateralFit {
            contact: self.contact.id.clone(),
            k_lat_n_m: self.lever(p),
            k_lat_from: match (self.k_lat, p.k_lat.is_finite()) {
                (Some(_), _) => "file",
                (None, true) => "fit",
                (None, false) => "rigid",
            },
            initial_force_n: f_c1 * v.tanh(),
            noise_n: noise,
            records,
        })
    }
}

/// Refuses a lever's lateral stiffness k [N/m] that is not finite and > 0 (an experiment
/// file's `k_lat_n_m`, `--k-lat`); the reason otherwise.
pub(crate) fn check_lateral_stiffness(k: f64) -> std::result::Result<(), String> {
    match k.is_finite() && k > 0.0 {
        true => Ok(()),
        false => Err(format!(
            "the lever's lateral stiffness must be a finite number > 0 N/m (got {k:e})"
        )),
    }
}

/// `loading` or `unloading`.
pub(crate) fn branch_name<T>(b: &Branch<T>) -> &'static str {
    match b {
        Branch::Unloading { .. } => "unloading",
        _ => "loading",
    }
}

/// The largest |v| of the initial-force coordinate a start takes (tanh 3 ≈ 0.995 F_c).
const V_START_MAX: f64 = 3.0;

impl Measurement for LateralTarget {
    fn kind_name(&self) -> &'static str {
        "lateral_curve"
    }

    fn check(&self) -> std::result::Result<(), String> {
        if self.contact.records.is_empty() {
            return Err("the contact has no records".into());
        }
        if let Some(k) = self.k_lat {
            check_lateral_stiffness(k)?;
        }
        if let Some(s) = self.sigma {
            if !(s.is_finite() && s > 0.0) {
                return Err(format!(
                    "the lateral force noise σ must be a finite number > 0 N (got {s:e})"
                ));
            }
        }
        Ok(())
    }

    fn values(&self, w: f64) -> Values {
        let data: Vec<f64> = (self.contact.records.iter())
            .flat_map(|r| r.force.iter().copied())
            .collect();
        let sigma = self.noise();
        let mut nuisance_scales = vec![1.0];
        nuisance_scales.extend(
            (self.contact.records.iter()).map(|r| loop_height(&r.force).1.max(sigma).max(1e-15)),
        );
        Values {
            scale: vec![w / sigma; data.len()],
            data,
            nuisance_scales,
            noise: Some(sigma),
            noise_estimate: None,
        }
    }

    fn nuisance_count(&self) -> usize {
        1 + self.contact.records.len()
    }

    fn dual_nuisance(&self) -> usize {
        1
    }

    /// The offsets: 1 on their record's samples, 0 elsewhere.
    fn linear_columns(&self, index: &[usize]) -> Vec<LinearColumn> {
        let mut record_of = Vec::with_capacity(self.len());
        for (i, r) in self.contact.records.iter().enumerate() {
            record_of.extend(std::iter::repeat_n(i, r.force.len()));
        }
        (0..self.contact.records.len())
            .map(|i| LinearColumn {
                nuisance: 1 + i,
                derivative: (index.iter())
                    .map(|&j| f64::from(record_of.get(j) == Some(&i)))
                    .collect(),
            })
            .collect()
    }

    fn predict<T: Real>(
        &self,
        ctx: &Context<'_>,
        p: &Params<T>,
        nuis: &[T],
        out: &mut Vec<T>,
    ) -> Result<()> {
        let v = nuis.first().copied().unwrap_or(T::zero());
        let resp = self.responses(ctx, p, v)?;
        for (i, r) in resp.iter().enumerate() {
            let offset = nuis.get(1 + i).copied().unwrap_or(T::zero());
            out.extend(r.force.iter().map(|&f| f + offset));
        }
        Ok(())
    }

    /// Each record's friction and stick slope; the nuisances from the loops' centres and the
    /// first sample's place between the plateaus.
    fn clues(&self, _noise: f64, _base: &Params<f64>) -> Clues {
        let mut top = f64::NEG_INFINITY;
        let mut lateral = Vec::new();
        let mut offsets = Vec::new();
        for r in &self.contact.records {
            let (centre, half) = loop_height(&r.force);
            lateral.push(LateralClue {
                load: r.load,
                loading: r.load > top,
                friction: half,
                stick_slope: stick_slope(&r.x, &r.force, centre, half),
                k_lat: self.k_lat,
            });
            top = top.max(r.load);
            offsets.push(if centre.is_finite() { centre } else { 0.0 });
        }
        let v = match self.contact.records.first() {
            Some(r) => {
                let (centre, half) = loop_height(&r.force);
                let t = (r.force.first().copied().unwrap_or(centre) - centre) / half;
                match t.is_finite() {
                    true => t.clamp(-V_START_MAX.tanh(), V_START_MAX.tanh()).atanh(),
                    false => 0.0,
                }
            }
            None => 0.0,
        };
        let mut nuisance = vec![v];
        nuisance.extend(offsets);
        Clues {
            nuisance,
            lateral,
            ..Clues::default()
        }
    }

    fn columns(&self, i: usize, _nuisance: &[f64]) -> PointColumns {
        let mut j = i;
        for r in &self.contact.records {
            if j < r.x.len() {
                return PointColumns {
                    segment: format!("record {}", r.id),
                    x: format!("{:e}", r.x[j]),
                    x_unit: "m",
                    overlap: String::new(),
                    unit: "N",
                };
            }
            j -= r.x.len();
        }
        PointColumns {
            segment: String::new(),
            x: String::new(),
            x_unit: "m",
            overlap: String::new(),
            unit: "N",
        }
    }

    fn rms_unit(&self) -> &'static str {
        "N"
    }

    fn tangential(&self) -> bool {
        true
    }

    fn noise_estimated(&self) -> bool {
        self.sigma.is_none()
    }
}
