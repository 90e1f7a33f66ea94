//! The quasi-static lateral path (docs/model.md §10): AFM lateral force records (friction loops).
//! The sample moves laterally under the tip at a held normal load; at constant overlap the
//! tangential spring of §5 has constant stiffness, and the lateral force at each sample follows
//! from the incremental stick law with a return mapping, like
//! [`path_force`](super::path::path_force) for normal curves: no time integration, only the history
//! of the contact.
//!
//! Generic over [`Real`]: the clips select a branch on the real part, and dual numbers carry
//! that branch's derivative, so Jacobians are exact through stick/slip transitions and load
//! changes (the unloading root included, see [`super::load_control`]).

use crate::contact::load_control::{Held, LoadControl};
use crate::contact::model::{FrictionLimit, Model};
use crate::contact::normal::hertz;
use crate::contact::params::{positive, Params};
use crate::contact::tangential::{return_map, tangential_stiffness};
use crate::error::{Error, Result};
use crate::real::{c, Real};

/// One lateral record: a held normal load set point and the sampled base positions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LateralRecord<'a> {
    /// Normal load set point F_N* [N] (positive = compressive, docs/model.md §2).
    pub load: f64,
    /// Lateral base positions x_j [m] of the cantilever base relative to the sample, in
    /// sampling order (triangle ramps ±A, cycles).
    pub x: &'a [f64],
}

/// One contact: successive records within it, the first a fresh contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LateralContact<'a, T> {
    /// The initial tangential force f_init [N] of the fresh contact at its first sample (clipped
    /// to ±F_c there): a nuisance standing for −k_eff (x_first − x0), x0 the base position when
    /// contact formed (docs/model.md §10; x0 itself has no gradient once clipped).
    pub f_init: T,
    /// The records in measurement order; load changes happen between them at fixed x.
    pub records: &'a [LateralRecord<'a>],
}

/// The lateral response of one record.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordResponse<T> {
    /// The normal state at the held load (branch and overlap h [m]).
    pub held: Held<T>,
    /// Friction limit F_c [N] on this record (≥ 0), from the model's limit (docs/model.md §10).
    pub f_c: T,
    /// Tangential contact stiffness k_T = 8 G_eff sqrt(R_eff h) [N/m] (eq. 13).
    pub k_t: T,
    /// Stick slope k_eff [N/m]: k_T, or k_T in series with the lever's k_lat.
    pub k_eff: T,
    /// Lateral force F_T [N] on the tip at each sample, with the sign of docs/model.md §2 (the base
    /// moving forward under stick gives F_T < 0).
    pub force: Vec<T>,
    /// Whether a Coulomb clip acted at each sample (slip, or the clip to a lowered limit at a
    /// load change): the branch the derivatives are taken on.
    pub slipped: Vec<bool>,
}

/// Friction limit F_c [N] of a contact held at `held` (docs/model.md §10 "Limits on these
/// branches"): µ max(0, F_eff) with F_eff from `limit` (eqs. 16–18). On both holdable branches
/// F_H − F_d = F_N + F_L, so `hertz` gives µ F_H(h) = µ (F_N + F_L + F_d(h)) (it remembers the
/// maximum load) and `hertz_minus_dissipation` µ max(0, F_N + F_L), taken in that form (F_H and
/// F_d each reach µN after a high load, and their difference would lose digits).
pub fn friction_force<T: Real>(p: &Params<T>, limit: FrictionLimit, held: &Held<T>) -> T {
    let f_h = hertz(p.e_star, p.r_eff, held.h);
    let eff = match limit {
        FrictionLimit::Hertz => f_h,
        FrictionLimit::HertzMinusDissipation => p.f_l + held.load,
        FrictionLimit::HertzPlusAdhesion => f_h + p.f_l,
    };
    if eff.re() > 0.0 {
        p.mu * eff
    } else {
        T::zero()
    }
}

/// Stick slope k_eff [N/m] of the contact stiffness `k_t` [N/m] in series with the lever's
/// lateral stiffness `k_lat` [N/m]: 1/k_eff = 1/k_T + 1/k_lat; `None` is a rigid lever, k_T
/// (docs/model.md §10 "Cantilever in series").
pub fn effective_stiffness<T: Real>(k_t: T, k_lat: Option<T>) -> T {
    match k_lat {
        Some(k_lat) => k_t * k_lat / (k_t + k_lat),
        None => k_t,
    }
}

/// Lateral force at each sample of each record of one contact (docs/model.md §10).
///
/// Per record the normal state follows [`LoadControl`] (fresh contact and raised loads on the
/// loading branch, lowered loads on the AD unloading branch, AnD on the loading curve), F_c
/// follows [`friction_force`] and k_eff [`effective_stiffness`] with `k_lat` [N/m] (`None`: a
/// laterally rigid lever). Stick/slip is the return mapping per sample,
/// F_j = clip(F_{j−1} − k_eff (x_j − x_{j−1}), −F_c, F_c); the first sample of the contact
/// carries `contact.f_init` clipped to ±F_c. At a load change x is fixed: F_T is kept and clipped
/// to the new limit, then the next record's first sample moves from the previous record's last
/// position at the new stiffness.
///
/// Errors (never panics) name the record by its position in `contact.records` (from 0): a load
/// its branch cannot hold (F_N* ≤ −F_L on the loading curve, at or below the pull-off on the
/// unloading branch), a record with no samples, non-finite positions or f_init, parameters out
/// of range, or k_lat ≤ 0.
pub fn lateral_path<T: Real>(
    p: &Params<T>,
    model: Model,
    k_lat: Option<T>,
    contact: &LateralContact<'_, T>,
) -> Result<Vec<RecordResponse<T>>> {
    check(p, k_lat, contact)?;
    let mut control = LoadControl::fresh(model.normal);
    let mut out: Vec<RecordResponse<T>> = Vec::with_capacity(contact.records.len());
    // The last sample of the previous record: position [m] and force [N].
    let mut last: Option<(f64, T)> = None;
    for (i, rec) in contact.records.iter().enumerate() {
        let held = control
            .hold(p, rec.load)
            .map_err(|e| Error::experiment(record_name(i), e.to_string()))?;
        let f_c = friction_force(p, model.limit, &held);
        let k_t = tangential_stiffness(p.g_eff, p.r_eff, held.h);
        let k_eff = effective_stiffness(k_t, k_lat);
        let mut force = Vec::with_capacity(rec.x.len());
        let mut slipped = Vec::with_capacity(rec.x.len());
        // Entry: the force kept through the load change (or f_init), clipped to this limit.
        let (x_from, f_from) = last.unwrap_or((rec.x[0], contact.f_init));
        let entry = return_map(f_from, k_eff, T::zero(), f_c);
        let (mut x_prev, mut f_prev, mut entry_clip) = (x_from, entry.force, entry.slipped);
        for &x in rec.x {
            let step = return_map(f_prev, k_eff, c::<T>(x - x_prev), f_c);
            force.push(step.force);
            slipped.push(step.slipped || entry_clip);
            (x_prev, f_prev, entry_clip) = (x, step.force, false);
        }
        last = Some((x_prev, f_prev));
        out.push(RecordResponse {
            held,
            f_c,
            k_t,
            k_eff,
            force,
            slipped,
        });
    }
    Ok(out)
}

/// How errors name record `i` of a contact.
fn record_name(i: usize) -> String {
    format!("lateral record {i}")
}

/// Refuses inputs the path cannot use (the docs/model.md §3 ranges of [`Params::validate`]).
fn check<T: Real>(p: &Params<T>, k_lat: Option<T>, contact: &LateralContact<'_, T>) -> Result<()> {
    p.re().validate()?;
    if let Some(k) = k_lat {
        positive("k_lat", k.re())?;
    }
    let f_init = contact.f_init.re();
    if !f_init.is_finite() {
        return Err(Error::param(
            "f_init",
            format!("must be finite (got {f_init})"),
        ));
    }
    for (i, rec) in contact.records.iter().enumerate() {
        if rec.x.is_empty() {
            return Err(Error::experiment(record_name(i), "has no samples"));
        }
        if let Some(j) = rec.x.iter().position(|x| !x.is_finite()) {
            return Err(Error::experiment(
                record_name(i),
                format!("base position {j} is not finite ({})", rec.x[j]),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::load_control::loading_overlap;
    use approx::{assert_abs_diff_eq, assert_relative_eq};

    fn ramp(from: f64, to: f64, n: usize) -> Vec<f64> {
        (0..=n)
            .map(|i| from + (to - from) * i as f64 / n as f64)
            .collect()
    }

    #[test]
    fn series_stiffness() {
        assert_relative_eq!(effective_stiffness(300.0, Some(100.0)), 75.0);
        assert_relative_eq!(effective_stiffness(300.0, None), 300.0);
    }

    #[test]
    fn first_ramp_sticks_then_slides() {
        // From x = 0 with f_init = 0: F = max(−F_c, −k_T x), F_c = µ (F_N + F_L) on loading.
        let p = Params::reference_case();
        let x = ramp(0.0, 0.2e-9, 200);
        let rec = [LateralRecord { load: 30e-9, x: &x }];
        let contact = LateralContact {
            f_init: 0.0,
            records: &rec,
        };
        let r = &lateral_path(&p, Model::AD1, None, &contact).unwrap()[0];
        let k_t = 8.0 * p.g_eff * (p.r_eff * loading_overlap(&p, 30e-9)).sqrt();
        assert_relative_eq!(r.k_t, k_t, max_relative = 1e-14, epsilon = 0.0);
        assert_relative_eq!(
            r.f_c,
            p.mu * (30e-9 + p.f_l),
            max_relative = 1e-13,
            epsilon = 0.0
        );
        for (j, (&f, &xj)) in r.force.iter().zip(&x).enumerate() {
            let expect = (-k_t * xj).max(-r.f_c);
            assert_abs_diff_eq!(f, expect, epsilon = 1e-12 * r.f_c);
            assert_eq!(r.slipped[j], -k_t * xj < -r.f_c, "sample {j}");
        }
    }

    #[test]
    fn f_init_is_clipped_and_load_changes_clip_without_rescaling() {
        let p = Params::reference_case();
        let at = [0.0; 3];
        let recs = [
            LateralRecord {
                load: 100e-9,
                x: &at,
            },
            LateralRecord {
                load: 20e-9,
                x: &at,
            },
            LateralRecord {
                load: 50e-9,
                x: &at,
            },
        ];
        let contact = LateralContact {
            f_init: -1.0,
            records: &recs,
        };
        let r = lateral_path(&p, Model::AD2, None, &contact).unwrap();
        // f_init beyond the limit sits at −F_c(100 nN); lowering the load clips to −F_c(20 nN);
        // raising it keeps the force (|F| below the new limit, no rescaling by k_T).
        let f_c = |load: f64| p.mu * (load + p.f_l);
        assert_relative_eq!(r[0].force[0], -f_c(100e-9), max_relative = 1e-13);
        assert!(r[0].slipped[0] && !r[0].slipped[1]);
        assert_relative_eq!(r[1].force[0], -f_c(20e-9), max_relative = 1e-12);
        assert!(r[1].slipped[0]);
        assert_relative_eq!(r[2].force[0], -f_c(20e-9), max_relative = 1e-12);
        assert!(!r[2].slipped[0]);
    }

    #[test]
    fn refusals_name_the_record() {
        let p = Params::reference_case();
        let x = [0.0, 1e-10];
        let msg = |recs: &[LateralRecord<'_>], k_lat: Option<f64>, f_init: f64| {
            let contact = LateralContact {
                f_init,
                records: recs,
            };
            lateral_path(&p, Model::AD1, k_lat, &contact)
                .unwrap_err()
                .to_string()
        };
        let ok = LateralRecord { load: 10e-9, x: &x };
        let low = LateralRecord {
            load: -p.f_l,
            x: &x,
        };
        assert!(msg(&[low], None, 0.0).contains("lateral record 0"));
        let deep = LateralRecord { load: -1e-5, x: &x };
        let m = msg(&[ok, deep], None, 0.0);
        assert!(
            m.contains("lateral record 1") && m.contains("pull-off"),
            "{m}"
        );
        let empty = LateralRecord { load: 1e-9, x: &[] };
        assert!(msg(&[ok, empty], None, 0.0).contains("lateral record 1"));
        let nan = LateralRecord {
            load: 1e-9,
            x: &[0.0, f64::NAN],
        };
        assert!(msg(&[nan], None, 0.0).contains("not finite"));
        assert!(msg(&[ok], Some(0.0), 0.0).contains("k_lat"));
        assert!(msg(&[ok], None, f64::INFINITY).contains("f_init"));
    }
}
