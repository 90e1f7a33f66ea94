//! Shared fixtures for unit tests.

use crate::params::{effective_modulus, Params};

/// The reference case of MODEL.md §6 as effective parameters.
pub fn reference_params() -> Params<f64> {
    let r: f64 = 0.6e-6;
    let m = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * 2201.0;
    Params {
        r_eff: r,
        m_eff: m,
        inertia: 0.4 * m * r * r,
        lever: r,
        e_star: effective_modulus(75e9, 0.17, 75e9, 0.17),
        g_eff: 5.838e9,
        mu: 0.3,
        a_f0: 0.336e-9,
        f_l: 5e-9,
        w: 0.5e-15,
    }
}
