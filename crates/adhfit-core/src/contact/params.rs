//! Contact and body parameters in SI units, generic over the scalar so that any of them can carry
//! derivative parts.

use crate::error::{Error, Result};
use crate::real::{c, Real};

/// Everything the contact laws and the equations of motion need, already reduced to effective
/// quantities (docs/model.md §2–3). All SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params<T> {
    /// Effective radius R_eff [m] (R for a sphere on a plane).
    pub r_eff: T,
    /// Effective mass m_eff [kg] of the normal (and tangential) motion.
    pub m_eff: T,
    /// Moment of inertia I [kg m²] about the centre (rotation only in the oblique scene).
    pub inertia: T,
    /// Lever arm R [m] of the tangential force about the centre (the particle radius).
    pub lever: T,
    /// Effective modulus E* [Pa], 1/E* = (1−ν1²)/E1 + (1−ν2²)/E2.
    pub e_star: T,
    /// Effective shear modulus G_eff [Pa] of the tangential spring (eq. 13).
    pub g_eff: T,
    /// Coulomb friction coefficient µ [-].
    pub mu: T,
    /// Adhesion distance a_F0 [m]: range of the attraction.
    pub a_f0: T,
    /// Adhesion (jump-in) force F_L [N] at h = 0.
    pub f_l: T,
    /// Hysteresis energy W [J] dissipated per AD contact cycle (eq. 6).
    pub w: T,
    /// Lateral stiffness k_lat [N/m] of the AFM lever and tip in series with the contact's
    /// tangential spring in lateral force records (docs/model.md §10 "Cantilever in series");
    /// `f64::INFINITY` is a laterally rigid lever. No impact reads it.
    pub k_lat: T,
    /// Work of adhesion w [J/m²] of the JKR law of a force curve (`contact::jkr`, Johnson,
    /// Kendall & Roberts 1971): read only by that law (`--model jkr`); 0 elsewhere, and no
    /// DEM law or simulation reads it.
    pub w_adh: T,
}

impl<T: Real> Params<T> {
    /// Applies `f` to every field (e.g. to take real parts, or to seed dual parts).
    pub fn map<U>(&self, f: impl Fn(T) -> U) -> Params<U> {
        Params {
            r_eff: f(self.r_eff),
            m_eff: f(self.m_eff),
            inertia: f(self.inertia),
            lever: f(self.lever),
            e_star: f(self.e_star),
            g_eff: f(self.g_eff),
            mu: f(self.mu),
            a_f0: f(self.a_f0),
            f_l: f(self.f_l),
            w: f(self.w),
            k_lat: f(self.k_lat),
            w_adh: f(self.w_adh),
        }
    }

    /// The real parts.
    pub fn re(&self) -> Params<f64> {
        self.map(|x| x.re())
    }

    /// The hysteresis factor k_H = W / (a_F0 F_L) (eq. 6), or `None` where F_L = 0.
    pub fn k_h(&self) -> Option<T> {
        (self.f_l.re() > 0.0).then(|| self.w / (self.a_f0 * self.f_l))
    }

    /// Hertz prefactor K = (4/3) E* sqrt(R_eff) [N/m^1.5] (eq. 4).
    pub fn hertz_k(&self) -> T {
        self.e_star * self.r_eff.sqrt() * c::<T>(4.0 / 3.0)
    }

    /// Critical sticking velocity sqrt(2W/m_eff) [m/s] (eq. 5).
    pub fn critical_velocity(&self) -> T {
        (self.w * 2.0 / self.m_eff).sqrt()
    }
}

impl Params<f64> {
    /// The reference case of docs/model.md §8: silica sphere, R = 0.6 µm, ρ = 2201 kg/m³ on a
    /// silica plane (E = 75 GPa, ν = 0.17), µ = 0.3, a_F0 = 0.336 nm, F_L = 5 nN, W = 0.5 fJ,
    /// G_eff = 5.838 GPa, I = (2/5) m R².
    pub fn reference_case() -> Self {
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
            k_lat: f64::INFINITY,
            w_adh: 0.0,
        }
    }

    /// Checks the physical ranges (docs/model.md §3); `field` names use the scenario's spelling.
    pub fn validate(&self) -> Result<()> {
        positive("r_eff", self.r_eff)?;
        positive("m_eff", self.m_eff)?;
        positive("inertia", self.inertia)?;
        positive("lever", self.lever)?;
        positive("e_star", self.e_star)?;
        positive("g_eff", self.g_eff)?;
        non_negative("mu", self.mu)?;
        positive("a_f0", self.a_f0)?;
        non_negative("f_l", self.f_l)?;
        non_negative("w", self.w)?;
        non_negative("w_adh", self.w_adh)?;
        if self.k_lat.is_nan() || self.k_lat <= 0.0 {
            return Err(Error::param(
                "k_lat",
                format!("must be > 0 (infinite: a rigid lever; got {})", self.k_lat),
            ));
        }
        Ok(())
    }

    /// Hertz-only maximum overlap (5 m v² / (4K))^{2/5} [m] at normal speed `v` (docs/model.md §8).
    pub fn hertz_max_overlap(&self, v: f64) -> f64 {
        (5.0 * self.m_eff * v * v / (4.0 * self.hertz_k())).powf(0.4)
    }

    /// Hertz-only contact time 2.9432 h_max / v [s] at normal speed `v` (docs/model.md §8).
    pub fn hertz_contact_time(&self, v: f64) -> f64 {
        HERTZ_TIME_FACTOR * self.hertz_max_overlap(v) / v
    }
}

/// The Hertz contact-time factor: t_c = HERTZ_TIME_FACTOR · h_max / v, with
/// HERTZ_TIME_FACTOR = 2 ∫₀¹ dx / sqrt(1 − x^{5/2}) = (4/5) B(2/5, 1/2)
/// = (4/5) Γ(2/5) Γ(1/2) / Γ(9/10) = 2.94327518... (docs/model.md §8 rounds it to 2.9432).
pub const HERTZ_TIME_FACTOR: f64 = 2.943_275_184_324_705;

/// Rejects a value that is not finite and > 0.
pub fn positive(field: &str, x: f64) -> Result<()> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(Error::param(
            field,
            format!("must be finite and > 0 (got {x})"),
        ))
    }
}

/// Rejects a value that is not finite and ≥ 0.
pub fn non_negative(field: &str, x: f64) -> Result<()> {
    if x.is_finite() && x >= 0.0 {
        Ok(())
    } else {
        Err(Error::param(
            field,
            format!("must be finite and ≥ 0 (got {x})"),
        ))
    }
}

/// Effective modulus from two materials: 1/E* = (1−ν1²)/E1 + (1−ν2²)/E2 [Pa].
pub fn effective_modulus(e1: f64, nu1: f64, e2: f64, nu2: f64) -> f64 {
    effective_modulus_with(e1, nu1, compliance(e2, nu2))
}

/// A body's term (1 − ν²)/E [1/Pa] of 1/E* (0 for a rigid body, E = ∞).
pub fn compliance(e: f64, nu: f64) -> f64 {
    (1.0 - nu * nu) / e
}

/// Effective modulus E* [Pa] of a body of Young's modulus `e` [Pa] and Poisson ratio `nu`
/// against another of compliance `other` [1/Pa] ([`compliance`]): 1/E* = (1−ν²)/E + other.
/// Generic, so that a free E's derivative parts pass through.
pub fn effective_modulus_with<T: Real>(e: T, nu: f64, other: f64) -> T {
    (e.recip() * (1.0 - nu * nu) + other).recip()
}

/// Mindlin's effective shear modulus for two materials,
/// 1/G* = (2−ν1)/G1 + (2−ν2)/G2 with G = E/(2(1+ν)) (docs/model.md §3: the default G_eff).
pub fn mindlin_shear_modulus(e1: f64, nu1: f64, e2: f64, nu2: f64) -> f64 {
    let g1 = e1 / (2.0 * (1.0 + nu1));
    let g2 = e2 / (2.0 * (1.0 + nu2));
    1.0 / ((2.0 - nu1) / g1 + (2.0 - nu2) / g2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn reference_effective_moduli() {
        // docs/model.md §3: E* = 38.616 GPa; Mindlin G = 8.757 GPa for E = 75 GPa, ν = 0.17.
        assert_relative_eq!(
            effective_modulus(75e9, 0.17, 75e9, 0.17),
            38.616e9,
            max_relative = 1e-4,
            epsilon = 0.0
        );
        assert_relative_eq!(
            mindlin_shear_modulus(75e9, 0.17, 75e9, 0.17),
            8.757e9,
            max_relative = 1e-3,
            epsilon = 0.0
        );
    }

    #[test]
    fn hertz_time_factor_is_the_integral() {
        // 2 ∫₀¹ dx / sqrt(1 − x^{5/2}) by substitution x = 1 − u², midpoint rule in u.
        let n = 2_000_000;
        let mut s = 0.0;
        for i in 0..n {
            let u = (i as f64 + 0.5) / n as f64;
            let x: f64 = 1.0 - u * u;
            s += 2.0 * u / (1.0 - x.powf(2.5)).sqrt();
        }
        assert_relative_eq!(
            2.0 * s / n as f64,
            HERTZ_TIME_FACTOR,
            max_relative = 1e-6,
            epsilon = 0.0
        );
    }
}
