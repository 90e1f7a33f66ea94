//! The Tabor parameter of a fitted adhesive contact, μ_T = (R W_a² / (E*² z₀³))^{1/3}: which
//! adhesion theory the contact falls under. DMT (μ_T < 0.1: stiff, small, weakly adhering
//! spheres) is where this model's attraction (docs/model.md §4, a DMT-type force outside a Hertz
//! contact) holds; JKR (μ_T > 5: soft, large, strongly adhering) is where it does not (the
//! adhesion deforms the contact itself, the pull-off is 1.5 π R W_a instead of 2 π R W_a, and a
//! fitted E* and F_L are biased); between them is the Maugis–Dugdale transition.
//!
//! The paper's attraction maps onto Tabor's quantities as follows (stated in every report):
//! - **W_a = F_L / (2π R)**: the work of adhesion from the DMT pull-off F_L = 2π R W_a
//!   (docs/model.md §3: F_L = 4π γ R with W_a = 2γ);
//! - **z₀ = a_F0**: the equilibrium separation, which docs/model.md §3 identifies with the adhesion
//!   distance ("range of the attraction, separation of force equilibrium").

use serde::Serialize;

/// Below this μ_T the contact is DMT-like.
pub(crate) const DMT_LIMIT: f64 = 0.1;
/// Above this μ_T the contact is JKR-like: this model does not hold.
pub(crate) const JKR_LIMIT: f64 = 5.0;

/// The mapping of the paper's parameters onto Tabor's, as the report states it.
pub(crate) const MAPPING: &str =
    "W_a = F_L/(2 pi R) (DMT pull-off), z0 = a_F0 (separation of force \
                           equilibrium)";

/// The adhesion regime of a Tabor parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Regime {
    /// μ_T < 0.1: this model's regime.
    Dmt,
    /// 0.1 ≤ μ_T ≤ 5: Maugis–Dugdale transition.
    Transition,
    /// μ_T > 5: JKR; the DMT-type model does not hold.
    Jkr,
}

/// The report's `tabor`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Tabor {
    /// μ_T [1].
    pub value: f64,
    /// Its regime: `dmt`, `transition` or `jkr`.
    pub regime: Regime,
    /// Work of adhesion W_a = F_L/(2π R) [J/m²].
    pub work_of_adhesion_j_m2: f64,
    /// Equilibrium separation z₀ = a_F0 [m].
    pub z0_m: f64,
    /// The mapping used ([`MAPPING`]).
    pub mapping: &'static str,
    /// Whether the fit determines μ_T: every free value it depends on (R, E*, F_L, a_F0) has
    /// a standard error below half its value. An undetermined μ_T is reported but does not
    /// warn.
    pub determined: bool,
}

/// The Tabor parameter of a contact of effective radius `r` [m], effective modulus `e_star`
/// [Pa], adhesion force `f_l` [N] and adhesion distance `a_f0` [m]; `None` where a value is
/// not positive and finite (no adhesion).
pub fn tabor(r: f64, e_star: f64, f_l: f64, a_f0: f64) -> Option<Tabor> {
    let ok = |x: f64| x.is_finite() && x > 0.0;
    if !(ok(r) && ok(e_star) && ok(f_l) && ok(a_f0)) {
        return None;
    }
    let w_a = f_l / (2.0 * std::f64::consts::PI * r);
    let value = (r * w_a * w_a / (e_star * e_star * a_f0.powi(3))).cbrt();
    let regime = if value < DMT_LIMIT {
        Regime::Dmt
    } else if value <= JKR_LIMIT {
        Regime::Transition
    } else {
        Regime::Jkr
    };
    value.is_finite().then_some(Tabor {
        value,
        regime,
        work_of_adhesion_j_m2: w_a,
        z0_m: a_f0,
        mapping: MAPPING,
        determined: true,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_silica_is_dmt_and_a_soft_sticky_probe_jkr() {
        // docs/model.md §8: R = 0.6 µm, E* = 38.616 GPa, F_L = 5 nN, a_F0 = 0.336 nm.
        // W_a = 5e-9/(2π 0.6e-6) = 1.3263e-3 J/m²; μ_T = (0.6e-6 W_a²/(E*² a³))^{1/3}.
        let t = tabor(0.6e-6, 38.616e9, 5e-9, 0.336e-9).unwrap();
        let w_a = 5e-9 / (2.0 * std::f64::consts::PI * 0.6e-6);
        assert!((t.work_of_adhesion_j_m2 - w_a).abs() < 1e-18);
        let by_hand = (0.6e-6 * w_a * w_a / (38.616e9f64.powi(2) * 0.336e-9f64.powi(3))).cbrt();
        assert!((t.value - by_hand).abs() < 1e-12 * by_hand);
        assert!((t.value - 0.026523).abs() < 1e-5, "{}", t.value);
        assert_eq!(t.regime, Regime::Dmt);
        // A 5 µm sphere on a 1 kPa gel with 1 nN of adhesion over 1 nm: deep in JKR.
        let soft = tabor(5e-6, 1.33e3, 1e-9, 1e-9).unwrap();
        assert_eq!(soft.regime, Regime::Jkr);
        assert!(tabor(5e-6, 1e3, 0.0, 1e-9).is_none());
    }
}
