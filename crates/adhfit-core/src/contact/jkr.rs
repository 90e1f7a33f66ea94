//! The JKR force–indentation law of an adhesive elastic sphere (Johnson, Kendall & Roberts
//! 1971; the form of Johnson, *Contact Mechanics*, 1985, §5.5), for AFM force curves on soft,
//! adhesive samples where the Tabor parameter is large (issue 28). With the contact radius a
//! [m], the reduced modulus E* [Pa], the sphere radius R [m] and the work of adhesion w
//! [J/m²]:
//!
//! δ(a) = a²/R − √(2π w a / E*),   F(a) = 4E* a³/(3R) − √(8π w E* a³).
//!
//! In displacement control (an AFM cantilever) the contact follows the branch a ≥ a* on
//! which δ(a) rises, a*³ = π w R²/(8E*), from δ* = δ(a*) < 0 (where the tip jumps off on
//! retraction, at F = −(5/6)π w R) through the largest adhesive force −(3/2)π w R (the
//! pull-off force under load control, at a_c³ = 9π w R²/(8E*)) to the Hertz law as w → 0.
//! [`jkr_contact_radius`] inverts δ(a) on that branch.

use crate::real::{c, Real};

/// The contact radius a [m] on the stable branch of JKR (see the module documentation) at
/// indentation `delta` [m] of a sphere of radius `r` [m] with reduced modulus `e_star` [Pa]
/// and work of adhesion `w` [J/m²]; `None` below the branch's least indentation δ* (the tip
/// has jumped off). With u = √a, δ = u⁴/R − β u (β = √(2πw/E*)) rises and is convex for
/// u ≥ u* (4u*³ = βR): Newton from above the root in f64, then one Newton step in `T` for
/// the root's exact derivatives in δ, w, E* and R.
pub fn jkr_contact_radius<T: Real>(delta: T, r: T, e_star: T, w: T) -> Option<T> {
    let (d, rr, e, ww) = (delta.re(), r.re(), e_star.re(), w.re());
    let beta = (2.0 * std::f64::consts::PI * ww / e).sqrt();
    let u_star = (beta * rr / 4.0).cbrt();
    let g = |u: f64| u.powi(4) / rr - beta * u - d;
    if g(u_star) > 0.0 {
        return None;
    }
    // Above the root: u⁴ = R(δ + βu) is met below any u with u⁴ ≥ R(|δ| + βu), e.g. the
    // largest of u*, (2R|δ|)^¼ and (2Rβ)^⅓.
    let mut u = u_star
        .max((2.0 * rr * d.abs()).powf(0.25))
        .max((2.0 * rr * beta).cbrt());
    for _ in 0..100 {
        let step = g(u) / (4.0 * u.powi(3) / rr - beta);
        let next = (u - step).max(u_star);
        let done = (u - next).abs() <= 4.0 * f64::EPSILON * u;
        u = next;
        if done {
            break;
        }
    }
    let ut = c::<T>(u);
    let beta_t = (w * (2.0 * std::f64::consts::PI) / e_star).sqrt();
    let slope = 4.0 * u.powi(3) / rr - beta;
    let ut = if slope > 0.0 {
        ut - (ut.powi(4) / r - beta_t * ut - delta) / slope
    } else {
        ut
    };
    Some(ut * ut)
}

/// The JKR force F [N] (positive = repulsive) at contact radius `a` [m]: 4E*a³/(3R) −
/// √(8π w E* a³).
pub fn jkr_force<T: Real>(a: T, r: T, e_star: T, w: T) -> T {
    let a3 = a * a * a;
    e_star * a3 * 4.0 / (r * 3.0) - (w * e_star * a3 * (8.0 * std::f64::consts::PI)).sqrt()
}

/// The JKR force [N] at indentation `delta` [m] on the stable branch (see
/// [`jkr_contact_radius`]); `None` below its least indentation (out of contact).
pub fn jkr_force_at<T: Real>(delta: T, r: T, e_star: T, w: T) -> Option<T> {
    jkr_contact_radius(delta, r, e_star, w).map(|a| jkr_force(a, r, e_star, w))
}

/// The work of adhesion w [J/m²] whose largest adhesive force (3/2)π w R (see the module
/// documentation) is `pull_off` [N] for a sphere of radius `r` [m]: a start of a JKR fit from a
/// curve's pull-off.
pub fn jkr_work_of_adhesion(pull_off: f64, r: f64) -> f64 {
    pull_off / (1.5 * std::f64::consts::PI * r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    /// A colloidal probe on a soft adhesive gel: R = 5 µm, E* = 20 kPa, w = 1 mJ/m².
    const R: f64 = 5e-6;
    const E: f64 = 20e3;
    const W: f64 = 1e-3;

    #[test]
    fn the_radius_inverts_the_indentation_on_the_stable_branch() {
        let a_star = (PI * W * R * R / (8.0 * E)).cbrt();
        for k in [1.0001, 1.5, 3.0, 10.0, 40.0] {
            let a = k * a_star;
            let delta = a * a / R - (2.0 * PI * W * a / E).sqrt();
            let back = jkr_contact_radius(delta, R, E, W).unwrap();
            assert_relative_eq!(back, a, max_relative = 1e-10);
        }
        // Below the jump-off indentation δ* there is no contact.
        let d_star = a_star * a_star / R - (2.0 * PI * W * a_star / E).sqrt();
        assert!(d_star < 0.0);
        assert!(jkr_contact_radius(d_star * 1.001, R, E, W).is_none());
        assert!(jkr_contact_radius(d_star * 0.999, R, E, W).is_some());
        // Where the tip jumps off the force is −(5/6)π w R.
        let f = jkr_force_at(d_star * (1.0 - 1e-12), R, E, W).unwrap();
        assert_relative_eq!(f, -5.0 / 6.0 * PI * W * R, max_relative = 1e-4);
    }

    #[test]
    fn the_largest_adhesive_force_is_three_halves_pi_w_r() {
        // Scanned over the indentation, independently of the closed form's a_c.
        let a_star = (PI * W * R * R / (8.0 * E)).cbrt();
        let d_star = a_star * a_star / R - (2.0 * PI * W * a_star / E).sqrt();
        let least = (0..=20_000)
            .map(|i| d_star * (1.0 - 2.0 * f64::from(i) / 20_000.0))
            .filter_map(|d| jkr_force_at(d, R, E, W))
            .fold(f64::INFINITY, f64::min);
        assert_relative_eq!(least, -1.5 * PI * W * R, max_relative = 1e-6);
    }

    #[test]
    fn the_pull_off_gives_back_the_work_of_adhesion() {
        assert_relative_eq!(
            jkr_work_of_adhesion(1.5 * PI * W * R, R),
            W,
            max_relative = 1e-15
        );
    }

    #[test]
    fn without_adhesion_it_is_hertz() {
        for delta in [1e-9, 50e-9, 1e-6] {
            let hertz = 4.0 / 3.0 * E * R.sqrt() * delta * delta.sqrt();
            let f = jkr_force_at(delta, R, E, 0.0).unwrap();
            assert_relative_eq!(f, hertz, max_relative = 1e-12);
        }
        assert!(jkr_force_at(-1e-12, R, E, 0.0).is_none());
    }

    #[cfg(feature = "dual")]
    #[test]
    fn dual_numbers_give_the_derivatives_in_delta_and_w() {
        use num_dual::Dual64;
        let f = |d: f64, w: f64| jkr_force_at(d, R, E, w).unwrap();
        for d in [-20e-9, 10e-9, 300e-9] {
            let dd = jkr_force_at(Dual64::new(d, 1.0), R.into(), E.into(), W.into()).unwrap();
            let dw = jkr_force_at(d.into(), R.into(), E.into(), Dual64::new(W, 1.0)).unwrap();
            let (hd, hw) = (1e-4 * d.abs(), 1e-6 * W);
            let fd_d = (f(d + hd, W) - f(d - hd, W)) / (2.0 * hd);
            let fd_w = (f(d, W + hw) - f(d, W - hw)) / (2.0 * hw);
            assert_relative_eq!(dd.re, f(d, W), max_relative = 1e-14);
            assert_relative_eq!(dd.eps, fd_d, max_relative = 1e-6);
            assert_relative_eq!(dw.eps, fd_w, max_relative = 1e-6);
        }
    }
}
