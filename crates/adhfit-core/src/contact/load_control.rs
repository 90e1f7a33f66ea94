//! The normal state of a contact under load control (docs/model.md §10 "Normal state"): the overlap
//! h a held normal load set point F_N* gives, with the history of the contact (the running
//! maximum overlap h_U). Only branches with dF_N/dh > 0 can be held: the loading branch (eq. 3)
//! and the AD unloading branch (eq. 8); the approach and detachment branches snap.
//!
//! The loading branch has a closed form. The AD unloading branch is solved as a bracketed root
//! in f64 on the scaled overlap u = h/h_U ∈ [0, 1], then polished by two Newton steps in the
//! scalar type, so that dual parts are those of the implicit function theorem (exact).

use crate::contact::model::NormalModel;
use crate::contact::normal::{
    dissipation_amplitude, dissipation_force, hertz, hertz_slope, Branch,
};
use crate::contact::params::Params;
use crate::real::{c, Real};
use std::fmt;

/// A held normal load: the branch it sits on (with its history) and its overlap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Held<T> {
    /// The held normal load set point F_N* [N].
    pub load: f64,
    /// The normal branch: [`Branch::Loading`], or [`Branch::Unloading`] with the contact's
    /// running maximum overlap h_U [m] and hysteresis amplitude F_d0 [N] (0 for AnD, which
    /// follows the loading curve both ways).
    pub branch: Branch<T>,
    /// Overlap h [m] (> 0) at which the normal force equals the set point.
    pub h: T,
}

/// A load set point that the contact cannot hold on its current branch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unholdable {
    /// The refused set point F_N* [N].
    pub load: f64,
    /// The branch's bound [N]: loads must exceed it (−F_L on the loading curve,
    /// −F_L − F_d0 on the AD unloading branch, whose end h = 0 is the pull-off).
    pub bound: f64,
    /// Whether the load was lowered within the contact onto the AD unloading branch.
    pub unloading: bool,
}

impl fmt::Display for Unholdable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.load.is_finite() {
            return write!(f, "the normal load set point {} N is not finite", self.load);
        }
        let branch = match self.unloading {
            true => {
                "the AD unloading branch of this contact holds only loads above the \
                     pull-off"
            }
            false => "the loading curve holds only loads above −F_L",
        };
        write!(
            f,
            "the normal load set point {:e} N cannot be held: {branch} ({:e} N)",
            self.load, self.bound
        )
    }
}

/// The load history of one contact under load control (docs/model.md §10): fresh, then each set
/// point in turn. A load above the running maximum (or the first) loads the contact to a new h_U; a
/// lowered load follows the AD unloading branch of the current h_U, or for AnD the loading curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadControl<T> {
    model: NormalModel,
    /// Running maximum load [N] (None: fresh contact).
    max_load: Option<f64>,
    /// Running maximum overlap h_U [m].
    h_u: T,
}

impl<T: Real> LoadControl<T> {
    /// A fresh contact (no load applied yet) with normal law `model`.
    pub fn fresh(model: NormalModel) -> Self {
        LoadControl {
            model,
            max_load: None,
            h_u: T::zero(),
        }
    }

    /// The running maximum overlap h_U [m] (0 for a fresh contact).
    pub fn max_overlap(&self) -> T {
        self.h_u
    }

    /// Moves the contact to the set point `load` F_N* [N] and returns its state, or refuses a
    /// load the branch cannot hold (it would snap off). The contact is unchanged on refusal.
    pub fn hold(&mut self, p: &Params<T>, load: f64) -> Result<Held<T>, Unholdable> {
        let f_l = p.f_l.re();
        let refuse = |bound: f64, unloading: bool| Unholdable {
            load,
            bound,
            unloading,
        };
        if !load.is_finite() {
            return Err(refuse(-f_l, false));
        }
        let lowered = self.max_load.is_some_and(|m| load < m);
        if !lowered || self.model == NormalModel::AnD {
            if load <= -f_l {
                return Err(refuse(-f_l, false));
            }
            let h = loading_overlap(p, load);
            let branch = if lowered {
                Branch::Unloading {
                    h_u: self.h_u,
                    f_d0: T::zero(),
                }
            } else {
                self.max_load = Some(load);
                self.h_u = h;
                Branch::Loading
            };
            return Ok(Held { load, branch, h });
        }
        let f_d0 = dissipation_amplitude(p.w, p.a_f0, self.h_u);
        let bound = -f_l - f_d0.re();
        if load <= bound {
            return Err(refuse(bound, true));
        }
        let h = unloading_overlap(p, self.h_u, f_d0, load);
        Ok(Held {
            load,
            branch: Branch::Unloading {
                h_u: self.h_u,
                f_d0,
            },
            h,
        })
    }
}

/// Overlap on the loading branch at load `load` [N]: h = ((F_N + F_L)/K)^{2/3} [m] with
/// K = (4/3) E* sqrt(R_eff) (eq. 3 inverted, docs/model.md §10). Needs F_N > −F_L (else 0).
pub fn loading_overlap<T: Real>(p: &Params<T>, load: f64) -> T {
    let s = (p.f_l + load) / p.hertz_k();
    if s.re() <= 0.0 {
        return T::zero();
    }
    let r = s.cbrt();
    r * r
}

/// Overlap on the AD unloading branch of maximum overlap `h_u` [m] and amplitude `f_d0` [N] at
/// load `load` [N]: the root in (0, h_U] of F_H(h) − F_L − F_d0 (h_U − h)/h_U = F_N (eq. 8,
/// docs/model.md §10). The function is increasing in h, so the root is unique where
/// −F_L − F_d0 < F_N ≤ F_H(h_U) − F_L; outside that range the nearer end of [0, h_U] is returned.
pub fn unloading_overlap<T: Real>(p: &Params<T>, h_u: T, f_d0: T, load: f64) -> T {
    let (e, r, f_l, d0, hu) = (p.e_star.re(), p.r_eff.re(), p.f_l.re(), f_d0.re(), h_u.re());
    if hu <= 0.0 {
        return T::zero();
    }
    // f64 solve in u = h/h_U: g(u) = F_H(u h_U) − F_L − F_d0 (1 − u) − F_N, g' > 0.
    let g = |u: f64| {
        let h = u * hu;
        (
            hertz(e, r, h) - f_l - d0 * (1.0 - u) - load,
            hu * hertz_slope(e, r, h) + d0,
        )
    };
    let Some(u) = bracketed_root(g, 0.0, 1.0) else {
        return if g(0.0).0 >= 0.0 { T::zero() } else { h_u };
    };
    // Two Newton steps in T from the f64 root: the real part is polished, the dual parts are
    // −(∂g/∂θ)/(∂g/∂h), the implicit function theorem's.
    let mut h = c::<T>(u * hu);
    for _ in 0..2 {
        let res = hertz(p.e_star, p.r_eff, h) - p.f_l - dissipation_force(f_d0, h_u, h) - load;
        let slope = hertz_slope(p.e_star, p.r_eff, h) + f_d0 / h_u;
        h -= res / slope;
    }
    h
}

/// Root of an increasing function `g` (value, slope) bracketed by g(lo) < 0 < g(hi):
/// safeguarded Newton (a bisection step whenever Newton leaves the bracket), to the last bit of
/// the bracket. `None` if the ends do not bracket a sign change.
fn bracketed_root(g: impl Fn(f64) -> (f64, f64), mut lo: f64, mut hi: f64) -> Option<f64> {
    let (g_lo, g_hi) = (g(lo).0, g(hi).0);
    if g_lo >= 0.0 || g_hi <= 0.0 {
        return match (g_lo == 0.0, g_hi == 0.0) {
            (true, _) => Some(lo),
            (_, true) => Some(hi),
            _ => None,
        };
    }
    let mut x = hi;
    for _ in 0..200 {
        let (v, s) = g(x);
        if v == 0.0 {
            return Some(x);
        }
        if v < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - v / s;
        let next = if s > 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - x).abs() <= 4.0 * f64::EPSILON * x.abs().max(f64::MIN_POSITIVE) {
            return Some(next);
        }
        x = next;
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn loading_inverts_hertz() {
        let p = Params::reference_case();
        for load in [-4e-9, 0.0, 3e-9, 300e-9] {
            let h: f64 = loading_overlap(&p, load);
            assert_relative_eq!(
                hertz(p.e_star, p.r_eff, h) - p.f_l,
                load,
                max_relative = 1e-12,
                epsilon = 1e-22
            );
        }
    }

    #[test]
    fn unloading_root_solves_eq_8() {
        let p = Params::reference_case();
        let h_u = loading_overlap(&p, 100e-9);
        let f_d0 = dissipation_amplitude(p.w, p.a_f0, h_u);
        for load in [99e-9, 50e-9, 0.0, -5e-9, -p.f_l - 0.9 * f_d0] {
            let h: f64 = unloading_overlap(&p, h_u, f_d0, load);
            assert!(h > 0.0 && h < h_u, "{load:e}: {h:e}");
            let f = hertz(p.e_star, p.r_eff, h) - p.f_l - dissipation_force(f_d0, h_u, h);
            approx::assert_abs_diff_eq!(f, load, epsilon = 1e-15 * (100e-9 + f_d0));
        }
    }

    #[test]
    fn history_and_refusals() {
        let p = Params::reference_case();
        let mut c = LoadControl::<f64>::fresh(NormalModel::AD);
        assert!(c.hold(&p, -p.f_l).is_err());
        let first = c.hold(&p, 50e-9).unwrap();
        assert_eq!(first.branch, Branch::Loading);
        let h_u = c.max_overlap();
        let down = c.hold(&p, 20e-9).unwrap();
        assert!(matches!(down.branch, Branch::Unloading { .. }) && down.h < h_u);
        // Back up to the maximum: the loading branch at the same h_U.
        let up = c.hold(&p, 50e-9).unwrap();
        assert_eq!(up.branch, Branch::Loading);
        assert_relative_eq!(up.h, h_u, max_relative = 1e-15, epsilon = 0.0);
        let f_d0 = dissipation_amplitude(p.w, p.a_f0, h_u);
        let e = c.hold(&p, -p.f_l - f_d0).unwrap_err();
        assert!(e.unloading && e.to_string().contains("pull-off"), "{e}");
        assert!(c.hold(&p, f64::NAN).is_err());
        // Refusals leave the history alone; AnD lowered below −F_L is refused.
        assert_relative_eq!(c.max_overlap(), h_u);
        let mut a = LoadControl::<f64>::fresh(NormalModel::AnD);
        a.hold(&p, 50e-9).unwrap();
        assert!(a.hold(&p, -p.f_l - 1e-12).is_err());
    }
}
