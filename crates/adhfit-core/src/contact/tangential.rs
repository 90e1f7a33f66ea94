//! Tangential (Mindlin-type stick/slip) laws (docs/model.md §5, eqs. 10–18).

use crate::contact::model::FrictionLimit;
use crate::real::{abs_re, c, sign_re, Real};

/// Tangential stiffness k_T = 8 G_eff sqrt(R_eff h) [N/m] for h > 0, else 0 (eq. 13).
#[inline]
pub fn tangential_stiffness<T: Real>(g_eff: T, r_eff: T, h: T) -> T {
    if h.re() <= 0.0 {
        return T::zero();
    }
    g_eff * (r_eff * h).sqrt() * 8.0
}

/// The effective normal force of the friction limit and its slope along h.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Effective<T> {
    /// F_eff [N].
    pub force: T,
    /// dF_eff/dh [N/m].
    pub slope: T,
}

/// Effective normal force of the Coulomb limit (eqs. 16–18) from the Hertz force `f_h`, the
/// hysteresis force `f_d` (0 on loading and for AnD) and the adhesion force `f_l`, with slopes.
#[inline]
pub fn friction_limit<T: Real>(
    limit: FrictionLimit,
    f_h: Effective<T>,
    f_d: Effective<T>,
    f_l: T,
) -> Effective<T> {
    match limit {
        FrictionLimit::Hertz => f_h,
        FrictionLimit::HertzMinusDissipation => Effective {
            force: f_h.force - f_d.force,
            slope: f_h.slope - f_d.slope,
        },
        FrictionLimit::HertzPlusAdhesion => Effective {
            force: f_h.force + f_l,
            slope: f_h.slope,
        },
    }
}

/// Outcome of the incremental return mapping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReturnMap<T> {
    /// The new tangential force F_T [N].
    pub force: T,
    /// Whether the trial force exceeded the limit (slip).
    pub slipped: bool,
}

/// Incremental stick/slip return mapping (docs/model.md §5): trial F = F_T − k_T dδ; if
/// |trial| > F_crit, F_T = F_crit with the trial's sign (the excess is slip).
#[inline]
pub fn return_map<T: Real>(f_t: T, k_t: T, d_delta: T, f_crit: T) -> ReturnMap<T> {
    let trial = f_t - k_t * d_delta;
    let limit = if f_crit.re() > 0.0 { f_crit } else { c(0.0) };
    if abs_re(trial).re() > limit.re() {
        ReturnMap {
            force: limit * sign_re(trial),
            slipped: true,
        }
    } else {
        ReturnMap {
            force: trial,
            slipped: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn stiffness_closed_form() {
        let k: f64 = tangential_stiffness(5.838e9, 0.6e-6, 1e-9);
        assert_relative_eq!(k, 8.0 * 5.838e9 * (0.6e-6f64 * 1e-9).sqrt());
        approx::assert_abs_diff_eq!(tangential_stiffness(5.838e9, 0.6e-6, -1e-9), 0.0);
    }

    #[test]
    fn return_map_sticks_and_slips() {
        let stick = return_map(1.0, 10.0, 0.05, 2.0);
        assert!(!stick.slipped);
        assert_relative_eq!(stick.force, 0.5);
        let slip = return_map(1.0, 10.0, 0.5, 2.0);
        assert!(slip.slipped);
        assert_relative_eq!(slip.force, -2.0);
        // A zero or negative limit slides freely.
        let free = return_map(1.0, 10.0, 0.0, -1.0);
        assert!(free.slipped);
        approx::assert_abs_diff_eq!(free.force, 0.0);
    }

    #[test]
    fn limits() {
        let fh = Effective {
            force: 3.0,
            slope: 1.0,
        };
        let fd = Effective {
            force: 1.0,
            slope: -0.5,
        };
        assert_relative_eq!(friction_limit(FrictionLimit::Hertz, fh, fd, 0.5).force, 3.0);
        let e = friction_limit(FrictionLimit::HertzMinusDissipation, fh, fd, 0.5);
        assert_eq!((e.force, e.slope), (2.0, 1.5));
        let e = friction_limit(FrictionLimit::HertzPlusAdhesion, fh, fd, 0.5);
        assert_eq!((e.force, e.slope), (3.5, 1.0));
    }
}
