//! Locating an event inside a step: the root of its event function on the step map, found on
//! real parts by the Illinois variant of regula falsi ([`locate`]), then lifted to the scalar
//! type ([`lift`]) so that the event time carries the derivative parts the implicit function
//! theorem gives (τ_ε = −g_ε / g′).

use crate::real::{c, Real};

/// A located root.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Root {
    /// The root [s from the step start], on the far side of the zero.
    pub tau: f64,
    /// Evaluations of g spent (each is one step of the method).
    pub evaluations: u64,
}

/// Root of g on (0, dt] by the Illinois variant of regula falsi, given g(0) = g0, g(dt) = g1 of
/// opposite signs (or g1 = 0). Returns the end of the final bracket on the far side of the
/// root (g there is zero or past it), so the located state has crossed the event and the
/// event is not found again by the next step. Iterates until the bracket is narrower than
/// `xtol` (or 4 ulp of its end), at most 100 times.
pub(super) fn locate(mut g: impl FnMut(f64) -> f64, dt: f64, g0: f64, g1: f64, xtol: f64) -> Root {
    let mut evaluations = 0;
    if g1 == 0.0 {
        return Root {
            tau: dt,
            evaluations,
        };
    }
    let (mut a, mut fa, mut b, mut fb) = (0.0, g0, dt, g1);
    let mut side = 0;
    for _ in 0..100 {
        // Regula falsi; bisection where the secant leaves the bracket (or is undefined).
        let x = (a * fb - b * fa) / (fb - fa);
        let x = if x.is_finite() && x > a && x < b {
            x
        } else {
            0.5 * (a + b)
        };
        let fx = g(x);
        evaluations += 1;
        if fx == 0.0 {
            return Root {
                tau: x,
                evaluations,
            };
        }
        if fx.signum() == fa.signum() {
            a = x;
            fa = fx;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = x;
            fb = fx;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
        if b - a <= (4.0 * f64::EPSILON * b).max(xtol) {
            break;
        }
    }
    Root {
        tau: b,
        evaluations,
    }
}

/// Central difference (g(τ + d) − g(τ − d)) / 2d: the slope g′ of the event function at a
/// located root, for [`lift`].
pub(super) fn slope(mut g: impl FnMut(f64) -> f64, tau: f64, d: f64) -> f64 {
    (g(tau + d) - g(tau - d)) / (2.0 * d)
}

/// Lifts a real root `tau` to `T`, given the event function `g` evaluated in `T` at `tau` (its
/// real part ≈ 0, its derivative parts g_ε) and its real slope g′ there: one Newton step
/// τ ← τ − g/g′, exact for the (linear) derivative parts, τ_ε = −g_ε/g′. The real part is kept
/// at `tau`, on the located side of the root; only the derivative parts are corrected.
pub(super) fn lift<T: Real>(tau: f64, g: T, slope: f64) -> T {
    let mut tau_t: T = c(tau);
    tau_t -= g / slope;
    tau_t -= c::<T>(tau_t.re() - tau);
    tau_t
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    #[cfg(feature = "dual")]
    use num_dual::Dual64;

    #[test]
    fn linear_root_in_one_evaluation() {
        // g = 1 − 4τ on (0, 1]: the secant is exact.
        let r = locate(|x| 1.0 - 4.0 * x, 1.0, 1.0, -3.0, 0.0);
        assert_relative_eq!(r.tau, 0.25);
        assert_eq!(r.evaluations, 1);
    }

    #[test]
    fn zero_at_the_end_costs_nothing() {
        let r = locate(|_| unreachable!(), 2.0, 1.0, 0.0, 0.0);
        assert_eq!(
            r,
            Root {
                tau: 2.0,
                evaluations: 0
            }
        );
    }

    #[test]
    fn closed_form_roots_on_the_far_side() {
        // cos τ = 0 at π/2 (falling); τ² − 2 = 0 at √2 (rising); e^τ − 3 at ln 3.
        struct Case {
            g: fn(f64) -> f64,
            dt: f64,
            root: f64,
        }
        let cases = [
            Case {
                g: f64::cos,
                dt: 3.0,
                root: std::f64::consts::FRAC_PI_2,
            },
            Case {
                g: |x| x * x - 2.0,
                dt: 2.0,
                root: std::f64::consts::SQRT_2,
            },
            Case {
                g: |x| x.exp() - 3.0,
                dt: 2.0,
                root: 3f64.ln(),
            },
        ];
        for Case { g, dt, root } in cases {
            let (g0, g1) = (g(0.0), g(dt));
            let r = locate(g, dt, g0, g1, 0.0);
            assert_relative_eq!(r.tau, root, max_relative = 1e-14);
            // The end returned has crossed: g there has the sign of g(dt), or is zero.
            let gr = g(r.tau);
            assert!(gr == 0.0 || gr.signum() == g1.signum(), "{gr} vs {g1}");
        }
    }

    #[test]
    fn illinois_converges_where_plain_regula_falsi_stalls() {
        // A convex g keeps one end of plain regula falsi fixed (linear convergence); the
        // Illinois halving makes it superlinear: a root to machine precision in few steps.
        let g = |x: f64| x.powi(8) - 0.5;
        let r = locate(g, 1.0, -0.5, 0.5, 0.0);
        assert_relative_eq!(r.tau, 0.5f64.powf(0.125), max_relative = 1e-14);
        assert!(r.evaluations <= 15, "{} evaluations", r.evaluations);
    }

    #[test]
    fn xtol_is_honoured() {
        let g = |x: f64| x.powi(3) - 0.1;
        let root = 0.1f64.cbrt();
        let loose = locate(g, 1.0, -0.1, 0.9, 1e-3);
        let tight = locate(g, 1.0, -0.1, 0.9, 0.0);
        assert!(loose.evaluations < tight.evaluations);
        // The returned end is on the far side and within xtol of the root.
        assert!(loose.tau >= root && loose.tau - root <= 1e-3);
        assert_relative_eq!(tight.tau, root, max_relative = 1e-14);
    }

    #[cfg(feature = "dual")]
    #[test]
    fn lift_gives_the_implicit_derivative() {
        // g(τ; p) = τ² − p has the root τ = sqrt(p): dτ/dp = 1 / (2 sqrt(p)) = 0.25 at p = 4.
        let p = Dual64::new(4.0, 1.0);
        let tau = locate(|x| x * x - 4.0, 3.0, -4.0, 5.0, 0.0).tau;
        let g = Dual64::from(tau) * Dual64::from(tau) - p;
        let d = slope(|x| x * x - 4.0, tau, 1e-6);
        let t = lift(tau, g, d);
        assert_relative_eq!(t.re, tau);
        assert_relative_eq!(t.eps, 0.25, max_relative = 1e-9);
    }

    #[cfg(feature = "dual")]
    #[test]
    fn lift_keeps_the_real_part() {
        // Off the exact zero, the Newton step would move the real part; lift keeps it.
        let g = Dual64::new(1e-3, 2.0);
        let t = lift(1.5, g, 4.0);
        assert_relative_eq!(t.re, 1.5);
        assert_relative_eq!(t.eps, -0.5);
        assert_relative_eq!(lift(1.5, 1e-3, 4.0), 1.5);
    }
}
