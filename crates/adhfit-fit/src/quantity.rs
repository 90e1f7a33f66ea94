//! The contact parameters a fit can free, how they enter [`Params`], and the coordinates the
//! optimiser works in (logarithms of the positive quantities, confined to a box by optional
//! bounds).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use adhfit_afm::io::{HysteresisValue, ProbeSample, Scenario};
use adhfit_core::contact::{compliance, effective_modulus_with, Params};
use adhfit_core::error::{Error, Result};
use adhfit_core::real::{c, Real};

/// A physical parameter that can be fitted (docs/model.md §3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Quantity {
    /// Adhesion distance a_F0 [m].
    #[serde(rename = "a_F0")]
    AF0,
    /// Adhesion force F_L [N].
    #[serde(rename = "F_L")]
    FL,
    /// Hysteresis factor k_H [-] (W = k_H a_F0 F_L follows).
    #[serde(rename = "k_H")]
    KH,
    /// Hysteresis energy W [J] (k_H follows).
    #[serde(rename = "W")]
    W,
    /// Effective modulus E* [Pa].
    #[serde(rename = "E_star")]
    EStar,
    /// Young's modulus E [Pa] with the Poisson ratios fixed: of both bodies when the scenario
    /// gives them the same material, else of the target (the sample).
    #[serde(rename = "E")]
    E,
    /// Effective shear modulus G_eff [Pa] of the tangential spring.
    #[serde(rename = "G_eff")]
    GEff,
    /// Friction coefficient µ [-].
    #[serde(rename = "mu")]
    Mu,
    /// Lateral stiffness k_lat [N/m] of the AFM lever and tip, in series with the contact in
    /// lateral force records (docs/model.md §10): shared by the lateral records that give none.
    #[serde(rename = "k_lat")]
    KLat,
    /// Work of adhesion w [J/m²] of the JKR law of a force curve (`--model jkr`, Johnson,
    /// Kendall & Roberts 1971; pull-off −(3/2)π w R).
    #[serde(rename = "w_adh")]
    WAdh,
}

impl Quantity {
    /// Every quantity, in the canonical order of reports.
    pub const ALL: [Quantity; 10] = [
        Quantity::AF0,
        Quantity::FL,
        Quantity::KH,
        Quantity::W,
        Quantity::EStar,
        Quantity::E,
        Quantity::GEff,
        Quantity::Mu,
        Quantity::KLat,
        Quantity::WAdh,
    ];

    /// The name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::AF0 => "a_F0",
            Quantity::FL => "F_L",
            Quantity::KH => "k_H",
            Quantity::W => "W",
            Quantity::EStar => "E_star",
            Quantity::E => "E",
            Quantity::GEff => "G_eff",
            Quantity::Mu => "mu",
            Quantity::KLat => "k_lat",
            Quantity::WAdh => "w_adh",
        }
    }

    /// SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::AF0 => "m",
            Quantity::FL => "N",
            Quantity::KH | Quantity::Mu => "-",
            Quantity::W => "J",
            Quantity::EStar | Quantity::E | Quantity::GEff => "Pa",
            Quantity::KLat => "N/m",
            Quantity::WAdh => "J/m^2",
        }
    }

    /// Whether the quantity changes the normal force law (and so a force curve).
    pub fn is_normal(self) -> bool {
        !matches!(self, Quantity::GEff | Quantity::Mu | Quantity::KLat)
    }
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Quantity {
    type Err = Error;
    /// The quantity of an exact name ([`Quantity::name`]: `a_F0`, `F_L`, `k_H`, `W`, `E_star`,
    /// `E`, `G_eff`, `mu`, `k_lat`, `w_adh`). Another spelling of a name (`FL`, `e_star`, `Geff`) is
    /// refused with the name it resembles, never read as it silently.
    fn from_str(s: &str) -> Result<Self> {
        let name = s.trim();
        if let Some(q) = Quantity::ALL.into_iter().find(|q| q.name() == name) {
            return Ok(q);
        }
        let fold = |x: &str| -> String {
            (x.chars())
                .filter(|c| !matches!(c, '_' | '-' | ' '))
                .collect::<String>()
                .to_lowercase()
        };
        let like = (Quantity::ALL.into_iter()).find(|q| fold(q.name()) == fold(name));
        Err(Error::setting(
            "",
            match like {
                Some(q) => format!(
                    "unknown parameter \"{name}\": parameter names are exact (case and \
                     underscores count); did you mean {}?",
                    q.name()
                ),
                None => format!(
                    "unknown parameter \"{name}\" (choose from a_F0, F_L, k_H, W, E_star, E, \
                     G_eff, mu, k_lat, w_adh)"
                ),
            },
        ))
    }
}

/// Optional bounds [lo, hi] on a free parameter, in its SI unit (both > 0).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bounds {
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

/// How one free parameter maps from the optimiser's coordinate u to its value x: `x = exp(u)`,
/// and with bounds the coordinate is confined to the box `ln lo ≤ u ≤ ln hi`
/// ([`Free::limits`]), which the optimiser enforces (projected steps, `fit::levenberg`).
///
/// The coordinate is not squashed into the bounds (a logistic map of u would make the
/// Jacobian column vanish at a bound, so a fit could neither reach a bound that binds nor
/// tell it from an undetermined parameter). A coordinate outside the box, which only a caller
/// other than the optimiser can give, maps to the nearest bound, so every value is valid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Free {
    /// The quantity.
    pub quantity: Quantity,
    /// Optional bounds.
    pub bounds: Option<Bounds>,
}

/// Which bound a parameter ended at.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Bound {
    /// At its lower bound.
    Lower,
    /// At its upper bound.
    Upper,
}

impl Free {
    /// The box `(ln lo, ln hi)` of the coordinate u; `(−∞, ∞)` without bounds.
    pub fn limits(&self) -> (f64, f64) {
        match self.bounds {
            None => (f64::NEG_INFINITY, f64::INFINITY),
            Some(b) => (b.lo.ln(), b.hi.ln()),
        }
    }

    /// Value x [SI] from the coordinate u, generic so derivative parts pass through (at a
    /// bound itself the derivative is that of `exp`; beyond it, zero).
    pub fn value<T: Real>(&self, u: T) -> T {
        let (l0, l1) = self.limits();
        if u.re() < l0 {
            c::<T>(l0.exp())
        } else if u.re() > l1 {
            c::<T>(l1.exp())
        } else {
            u.exp()
        }
    }

    /// The coordinate u of the value x (clamped into the bounds).
    pub fn coordinate(&self, x: f64) -> f64 {
        let (l0, l1) = self.limits();
        x.ln().clamp(l0, l1)
    }

    /// dx/du at u.
    pub fn slope(&self, u: f64) -> f64 {
        let (l0, l1) = self.limits();
        if (l0..=l1).contains(&u) {
            u.exp()
        } else {
            0.0
        }
    }

    /// The bound the coordinate u sits at (within 1e-9 in ln x), if any.
    pub fn at_bound(&self, u: f64) -> Option<Bound> {
        let (l0, l1) = self.limits();
        if u <= l0 + 1e-9 {
            Some(Bound::Lower)
        } else if u >= l1 - 1e-9 {
            Some(Bound::Upper)
        } else {
            None
        }
    }
}

/// What the scenario holds fixed about the hysteresis when neither W nor k_H is free.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Hysteresis {
    /// W [J] is given.
    Energy,
    /// k_H [-] is given (W follows a_F0 and F_L).
    Factor(f64),
}

/// The materials behind E*, for a free Young's modulus E: 1/E* = (1 − ν²)/E + `compliance`,
/// or, for a scenario of one material on both bodies, E* = E / (2(1 − ν²)).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Materials {
    /// The other body's term (1 − ν1²)/E1 [1/Pa] of 1/E* (0 for a rigid probe).
    compliance: f64,
    /// Poisson ratio ν [-] of the body whose E is free (the sample, or both when `same`).
    nu: f64,
    /// Both bodies are of the same material and move together.
    same: bool,
    /// E* is fixed directly (a scenario's `contact.effective_modulus_pa`): E is undefined.
    fixed_e_star: bool,
}

impl Materials {
    /// E* [Pa] from E [Pa] (generic so derivative parts pass through).
    fn e_star<T: Real>(&self, e: T) -> T {
        if self.same {
            e / (2.0 * (1.0 - self.nu * self.nu))
        } else {
            effective_modulus_with(e, self.nu, self.compliance)
        }
    }

    /// E [Pa] from E* [Pa].
    fn e<T: Real>(&self, e_star: T) -> T {
        if self.same {
            e_star * (2.0 * (1.0 - self.nu * self.nu))
        } else {
            (e_star.recip() - self.compliance).recip() * (1.0 - self.nu * self.nu)
        }
    }
}

/// The parameters of a fit: the free ones (in order) and the fixed rest from a scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterSet {
    /// Fixed values of everything (from the scenario), SI.
    pub base: Params<f64>,
    /// The free parameters, in the order of the optimiser's coordinates.
    pub free: Vec<Free>,
    hysteresis: Hysteresis,
    materials: Materials,
}

/// Rejects an empty list, duplicates, bad bounds, W together with k_H and E together with
/// E_star.
fn check_free_list(free: &[Free]) -> Result<()> {
    if free.is_empty() {
        return Err(Error::setting(
            "",
            "no free parameters: name some with --free",
        ));
    }
    for (i, f) in free.iter().enumerate() {
        if free[..i].iter().any(|g| g.quantity == f.quantity) {
            return Err(Error::setting("", format!("{} is named twice", f.quantity)));
        }
        if let Some(b) = f.bounds {
            if !(b.lo > 0.0 && b.hi > b.lo && b.hi.is_finite()) {
                return Err(Error::setting(
                    format!("bounds of {}", f.quantity),
                    format!("need 0 < lo < hi < ∞ (got {} .. {})", b.lo, b.hi),
                ));
            }
        }
    }
    let has = |q| free.iter().any(|f: &Free| f.quantity == q);
    if has(Quantity::W) && has(Quantity::KH) {
        return Err(Error::setting(
            "",
            "free either W or k_H, not both (W = k_H a_F0 F_L)",
        ));
    }
    if has(Quantity::E) && has(Quantity::EStar) {
        return Err(Error::setting("", "free either E or E_star, not both"));
    }
    Ok(())
}

impl ParameterSet {
    /// Free `free` (with optional bounds) on top of the scenario's values. Rejects duplicates,
    /// W together with k_H, E together with E_star, and a free E where the scenario fixes E*.
    pub fn new(scenario: &Scenario, base: Params<f64>, free: Vec<Free>) -> Result<Self> {
        check_free_list(&free)?;
        let has = |q| free.iter().any(|f: &Free| f.quantity == q);
        let (p, t, k) = (&scenario.particle, &scenario.target, &scenario.contact);
        let same = p.youngs_modulus_pa.to_bits() == t.youngs_modulus_pa.to_bits()
            && p.poisson_ratio.to_bits() == t.poisson_ratio.to_bits();
        let materials = Materials {
            compliance: compliance(p.youngs_modulus_pa, p.poisson_ratio),
            nu: if same {
                p.poisson_ratio
            } else {
                t.poisson_ratio
            },
            same,
            fixed_e_star: k.effective_modulus_pa.is_some(),
        };
        if has(Quantity::E) && materials.fixed_e_star {
            return Err(Error::setting(
                "",
                "E is free but the scenario sets contact.effective_modulus_pa: free E_star \
                 instead, or remove it from the scenario",
            ));
        }
        let hysteresis = match k.hysteresis_factor {
            Some(kh) => Hysteresis::Factor(kh),
            None => Hysteresis::Energy,
        };
        Ok(ParameterSet {
            base,
            free,
            hysteresis,
            materials,
        })
    }

    /// Free `free` on top of `base` for a probe–sample description: E is the sample's
    /// Young's modulus with its ν and the probe fixed (1/E* = (1 − ν²)/E + (1 − ν_p²)/E_p,
    /// the probe term 0 when rigid); k_H is held fixed where the description gives it
    /// (W follows a_F0 and F_L), else W.
    pub fn for_probe(probe: &ProbeSample, base: Params<f64>, free: Vec<Free>) -> Result<Self> {
        check_free_list(&free)?;
        let materials = Materials {
            compliance: probe.probe_compliance(),
            nu: probe.sample_poisson,
            same: false,
            fixed_e_star: false,
        };
        let hysteresis = match probe.hysteresis {
            Some(HysteresisValue::Factor(k)) => Hysteresis::Factor(k),
            _ => Hysteresis::Energy,
        };
        Ok(ParameterSet {
            base,
            free,
            hysteresis,
            materials,
        })
    }

    /// The elastic-only variant (eq. 4, docs/model.md §4, `--model hertz`): F_L = W = 0 held fixed.
    pub fn elastic_only(mut self) -> Self {
        self.base.f_l = 0.0;
        self.base.w = 0.0;
        self.hysteresis = Hysteresis::Energy;
        self
    }

    /// Whether E and E* convert into each other (E is defined: no E* fixed directly).
    pub fn has_youngs_modulus(&self) -> bool {
        !self.materials.fixed_e_star
    }

    /// Number of free parameters.
    pub fn len(&self) -> usize {
        self.free.len()
    }

    /// Whether nothing is free (never true for a constructed set).
    pub fn is_empty(&self) -> bool {
        self.free.is_empty()
    }

    /// The coordinate index of `q` if it is free.
    pub fn position(&self, q: Quantity) -> Option<usize> {
        self.free.iter().position(|f| f.quantity == q)
    }

    /// The current value [SI] of `q` in `p` (k_H from W; E from E* by the material rule).
    pub fn value_of<T: Real>(&self, p: &Params<T>, q: Quantity) -> T {
        match q {
            Quantity::AF0 => p.a_f0,
            Quantity::FL => p.f_l,
            Quantity::KH => p.k_h().unwrap_or(T::zero()),
            Quantity::W => p.w,
            Quantity::EStar => p.e_star,
            Quantity::E => self.materials.e(p.e_star),
            Quantity::GEff => p.g_eff,
            Quantity::Mu => p.mu,
            Quantity::KLat => p.k_lat,
            Quantity::WAdh => p.w_adh,
        }
    }

    /// The parameters with the free ones set to the values `x` (SI, in the order of `free`).
    pub fn params<T: Real>(&self, x: &[T]) -> Params<T> {
        let mut p = self.base.map(c::<T>);
        let mut k_h = None;
        for (f, &v) in self.free.iter().zip(x) {
            match f.quantity {
                Quantity::AF0 => p.a_f0 = v,
                Quantity::FL => p.f_l = v,
                Quantity::KH => k_h = Some(v),
                Quantity::W => p.w = v,
                Quantity::EStar => p.e_star = v,
                Quantity::E => p.e_star = self.materials.e_star(v),
                Quantity::GEff => p.g_eff = v,
                Quantity::Mu => p.mu = v,
                Quantity::KLat => p.k_lat = v,
                Quantity::WAdh => p.w_adh = v,
            }
        }
        let w_free = self.free.iter().any(|f| f.quantity == Quantity::W);
        match (k_h, self.hysteresis) {
            (Some(k), _) => p.w = k * p.a_f0 * p.f_l,
            (None, Hysteresis::Factor(k)) if !w_free => p.w = p.a_f0 * p.f_l * k,
            _ => {}
        }
        p
    }

    /// The values [SI] of the free parameters in `p`.
    pub fn values(&self, p: &Params<f64>) -> Vec<f64> {
        self.free
            .iter()
            .map(|f| self.value_of(p, f.quantity))
            .collect()
    }

    /// Whether `q` is free.
    pub fn is_free(&self, q: Quantity) -> bool {
        self.free.iter().any(|f| f.quantity == q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn transforms_round_trip_and_slope_is_the_derivative() {
        for bounds in [
            None,
            Some(Bounds {
                lo: 1e-10,
                hi: 1e-8,
            }),
        ] {
            let f = Free {
                quantity: Quantity::AF0,
                bounds,
            };
            let x = 3.3e-10;
            let u = f.coordinate(x);
            assert_relative_eq!(f.value(u), x, max_relative = 1e-12, epsilon = 0.0);
            let d = 1e-6;
            let fd = (f.value(u + d) - f.value(u - d)) / (2.0 * d);
            assert_relative_eq!(f.slope(u), fd, max_relative = 1e-8, epsilon = 0.0);
            let dual = f.value(num_dual::Dual64::new(u, 1.0));
            assert_relative_eq!(dual.eps, f.slope(u), max_relative = 1e-12, epsilon = 0.0);
        }
        // Far outside the bulk of the bounds the map saturates without inf or NaN.
        let f = Free {
            quantity: Quantity::FL,
            bounds: Some(Bounds {
                lo: 1e-12,
                hi: 1e-9,
            }),
        };
        for u in [-800.0, -50.0, 50.0, 800.0] {
            let d = f.value(num_dual::Dual64::new(u, 1.0));
            assert!(
                d.re.is_finite() && d.eps.is_finite() && f.slope(u).is_finite(),
                "{u}"
            );
        }
    }

    /// At a bound the value is the bound and the slope that of exp (a fit can tell a bound
    /// that binds from a parameter the data do not determine); beyond it the value stays at
    /// the bound.
    #[test]
    fn a_bound_keeps_its_slope() {
        let f = Free {
            quantity: Quantity::FL,
            bounds: Some(Bounds { lo: 1e-9, hi: 3e-9 }),
        };
        let (l0, l1) = f.limits();
        assert_relative_eq!(f.value(l1), 3e-9, max_relative = 1e-14, epsilon = 0.0);
        assert_relative_eq!(f.slope(l1), 3e-9, max_relative = 1e-14, epsilon = 0.0);
        assert_relative_eq!(f.slope(l0), 1e-9, max_relative = 1e-14, epsilon = 0.0);
        assert_eq!(f.at_bound(l1), Some(Bound::Upper));
        assert_eq!(f.at_bound(l0), Some(Bound::Lower));
        assert_eq!(f.at_bound(0.5 * (l0 + l1)), None);
        assert_relative_eq!(f.value(l1 + 5.0), 3e-9, max_relative = 1e-14, epsilon = 0.0);
        assert_relative_eq!(f.coordinate(1e-6), l1, max_relative = 1e-14, epsilon = 0.0);
    }

    /// Names are exact (issue 24: `--free E,FL` was read as F_L without a word); another
    /// spelling is refused with the name it resembles.
    #[test]
    fn names_are_exact_and_other_spellings_are_refused_with_the_name() {
        for q in Quantity::ALL {
            assert_eq!(q.name().parse::<Quantity>().unwrap(), q);
            assert_eq!(format!(" {} ", q.name()).parse::<Quantity>().unwrap(), q);
        }
        for (s, want) in [
            ("aF0", "a_F0"),
            ("FL", "F_L"),
            ("kH", "k_H"),
            ("e_star", "E_star"),
            ("Geff", "G_eff"),
            ("MU", "mu"),
        ] {
            let e = s.parse::<Quantity>().unwrap_err().to_string();
            assert!(e.contains(&format!("did you mean {want}?")), "{s}: {e}");
        }
        let e = "nope".parse::<Quantity>().unwrap_err().to_string();
        assert!(e.contains("choose from"), "{e}");
    }
}
