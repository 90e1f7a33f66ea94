//! Closed-form potentials of the normal branches (integrals of docs/model.md §4), used for the
//! stuck verdict and the energy bookkeeping. U(h) is the work the normal force does on the
//! sphere from h to the range edge h = −a_F0 along the named path (U = ∫_{−a_F0}^{h} F_N dh):
//! a particle at rest at h reaches the edge with kinetic energy U(h) if U(h) > 0.

use crate::contact::params::Params;
use crate::real::{c, Real};

/// Potential of the attraction `F a²/(a+|h|)²` for −a_F0 ≤ h ≤ 0 with F = F_L (approach) or
/// F_L + F_d0 (detachment): −F a_F0² (1/(a_F0 − h) − 1/(2 a_F0)) [J]; 0 at the edge and
/// −F a_F0/2 at h = 0.
#[inline]
pub fn approach_potential<T: Real>(f: T, a_f0: T, h: T) -> T {
    -f * a_f0 * a_f0 * ((a_f0 - h).recip() - (a_f0 * 2.0).recip())
}

/// Potential along the way out from an unloading state at overlap 0 ≤ h ≤ h_U:
/// ∫_{−a}^{0} detachment + ∫_{0}^{h} (F_H − F_L − F_d) dh'
/// = −(F_L+F_d0) a/2 + (2/5) K h^{5/2} − F_L h − F_d0 (h_U h − h²/2)/h_U [J].
/// At h = h_U it equals (2/5) K h_U^{5/2} − F_L (h_U + a/2) − W_cycle, where
/// W_cycle = F_d0 (a + h_U)/2 (= W for AD, 0 for AnD); the particle escapes iff it is > 0.
#[inline]
pub fn outgoing_potential<T: Real>(p: &Params<T>, h_u: T, f_d0: T, h: T) -> T {
    let k = p.hertz_k();
    let elastic = k * h * h * h.sqrt() * c::<T>(0.4);
    let hyst = if h_u.re() > 0.0 {
        f_d0 * (h_u * h - h * h * 0.5) / h_u
    } else {
        T::zero()
    };
    -(p.f_l + f_d0) * p.a_f0 * 0.5 + elastic - p.f_l * h - hyst
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::normal::{dissipation_amplitude, normal_force, Branch};
    use crate::contact::params::Params;
    use approx::assert_relative_eq;

    fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
        let n = 20_000;
        let dx = (b - a) / n as f64;
        let mut s = f(a) + f(b);
        for i in 1..n {
            s += f(a + i as f64 * dx) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * dx / 3.0
    }

    #[test]
    fn potentials_are_integrals_of_the_force() {
        let p = Params::reference_case();
        let h_u = 1.3e-9;
        let f_d0 = dissipation_amplitude(p.w, p.a_f0, h_u);
        let app = simpson(|h| normal_force(&p, &Branch::Approach, h), -p.a_f0, -0.1e-9);
        assert_relative_eq!(
            approach_potential(p.f_l, p.a_f0, -0.1e-9),
            app,
            max_relative = 1e-10,
            epsilon = 0.0
        );
        let out = simpson(
            |h| normal_force(&p, &Branch::Detachment { f_d0 }, h),
            -p.a_f0,
            0.0,
        ) + simpson(
            |h| normal_force(&p, &Branch::Unloading { h_u, f_d0 }, h),
            0.0,
            0.7e-9,
        );
        assert_relative_eq!(
            outgoing_potential(&p, h_u, f_d0, 0.7e-9),
            out,
            max_relative = 1e-9,
            epsilon = 0.0
        );
    }

    #[test]
    fn loop_dissipates_w_for_any_h_u() {
        // In: approach + loading to h_U; out: the outgoing potential. Difference = W (eq. 6–7).
        let p = Params::reference_case();
        for h_u in [1e-12, 1e-10, 1.3e-9, 20e-9] {
            let f_d0 = dissipation_amplitude(p.w, p.a_f0, h_u);
            let k = p.hertz_k();
            let u_in = -p.f_l * p.a_f0 * 0.5 + 0.4 * k * h_u.powf(2.5) - p.f_l * h_u;
            let u_out = outgoing_potential(&p, h_u, f_d0, h_u);
            assert_relative_eq!(u_in - u_out, p.w, max_relative = 1e-9, epsilon = 0.0);
        }
    }
}
