//! The elastic force of an AFM tip of a given shape pressed a depth δ into a half-space
//! (issue 28): F = E* φ(δ), with E* the reduced modulus (E/(1 − ν²) for a rigid tip, eq. 6
//! of docs/model.md for a deformable one) and φ the shape's force per modulus [m²]:
//!
//! | shape | φ(δ) | source |
//! |---|---|---|
//! | paraboloid, radius R | (4/3) √R δ^{3/2} | Hertz (docs/model.md eq. 4) |
//! | sphere, radius R | R² [(1 + x²) artanh x − x], δ = R x artanh x, x = a/R | Sneddon 1965, eqs. 6.13, 6.15 |
//! | cone, half-opening angle α | (2/π) tan α δ² | Love 1939; Sneddon 1965, eq. 6.4 |
//! | three-sided pyramid, face angle α | 0.8887 tan α δ² | Bilodeau 1992 |
//! | four-sided pyramid, face angle α | 0.7453 tan α δ² | Bilodeau 1992 |
//! | cylinder (flat punch), radius a | 2 a δ | Sneddon 1965, eq. 6.1 |
//!
//! The pyramids' angle is that of a face against the tip's axis, as nanite's
//! `hertz_pyr3s` and Bilodeau define it (a four-sided pyramid of face angle α has the
//! half-opening angle α across its faces, more across its edges). The exact sphere is written
//! with the contact radius a = R x: δ(a) = (a/2) ln((R + a)/(R − a)) and F(a) = (E*/2)[(a² +
//! R²) ln((R + a)/(R − a)) − 2aR]; both in x with artanh x = ½ ln((1 + x)/(1 − x)), and
//! below x = 0.1 as their power series (the closed form loses about 1/x² of its digits to
//! cancellation there). For every axisymmetric punch dF/dδ = 2 E* a (Sneddon), which gives
//! each shape's slope.

use crate::contact::normal::{hertz, hertz_slope};
use crate::real::{c, Real};

/// The shape of an AFM tip, with its size: the radius of a paraboloid, sphere or cylinder
/// [m], the half-opening angle of a cone or the face angle of a pyramid [degrees].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tip {
    /// A paraboloid of tip radius `radius_m` [m]: Hertz's law, the small-indentation limit of
    /// a sphere (valid for δ ≪ R).
    Paraboloid {
        /// Radius of curvature at the apex R [m].
        radius_m: f64,
    },
    /// A sphere of radius `radius_m` [m], exact at any indentation (Sneddon).
    Sphere {
        /// Sphere radius R [m].
        radius_m: f64,
    },
    /// A cone of half-opening angle `half_angle_deg` [degrees].
    Cone {
        /// Half-opening angle α [degrees], 0 < α < 90.
        half_angle_deg: f64,
    },
    /// A regular three-sided pyramid of face angle `face_angle_deg` [degrees].
    Pyramid3 {
        /// Angle α between a face and the axis [degrees], 0 < α < 90.
        face_angle_deg: f64,
    },
    /// A regular four-sided pyramid of face angle `face_angle_deg` [degrees].
    Pyramid4 {
        /// Angle α between a face and the axis [degrees], 0 < α < 90.
        face_angle_deg: f64,
    },
    /// A flat-ended cylinder (flat punch) of radius `radius_m` [m].
    Cylinder {
        /// Punch radius a [m].
        radius_m: f64,
    },
}

/// The cone's prefactor over tan α: 2/π (Sneddon 1965, eq. 6.4).
const CONE: f64 = 2.0 / std::f64::consts::PI;
/// The three-sided pyramid's prefactor over tan α (Bilodeau 1992).
const PYRAMID3: f64 = 0.8887;
/// The four-sided pyramid's prefactor over tan α (Bilodeau 1992).
const PYRAMID4: f64 = 0.7453;

/// Below this x = a/R the exact sphere is evaluated by its power series.
const SERIES_BELOW: f64 = 0.1;

/// Terms of the sphere's power series: x^{2k+1} with k < this; at x < 0.1 the first term
/// left out is below 1e-17 of the sum.
const SERIES_TERMS: i32 = 9;

impl Tip {
    /// The shape's name as the probe description and `--tip` spell it: `paraboloid`, `sphere`,
    /// `cone`, `pyramid3`, `pyramid4`, `cylinder`.
    pub fn name(&self) -> &'static str {
        match self {
            Tip::Paraboloid { .. } => "paraboloid",
            Tip::Sphere { .. } => "sphere",
            Tip::Cone { .. } => "cone",
            Tip::Pyramid3 { .. } => "pyramid3",
            Tip::Pyramid4 { .. } => "pyramid4",
            Tip::Cylinder { .. } => "cylinder",
        }
    }

    /// Why the tip's size is not physical (a radius not positive and finite, an angle not
    /// strictly between 0 and 90 degrees), or `None`.
    pub fn invalid(&self) -> Option<String> {
        match *self {
            Tip::Paraboloid { radius_m: r }
            | Tip::Sphere { radius_m: r }
            | Tip::Cylinder { radius_m: r } => (!(r.is_finite() && r > 0.0)).then(|| {
                format!(
                    "the {} radius must be a positive length [m], got {r}",
                    self.name()
                )
            }),
            Tip::Cone { half_angle_deg: a }
            | Tip::Pyramid3 { face_angle_deg: a }
            | Tip::Pyramid4 { face_angle_deg: a } => (!(a > 0.0 && a < 90.0)).then(|| {
                format!(
                    "the {} angle must lie between 0 and 90 degrees, got {a}",
                    self.name()
                )
            }),
        }
    }

    /// The prefactor k [-] of a cone's or pyramid's force k δ² at the angle `deg` [degrees].
    fn quadratic(k: f64, deg: f64) -> f64 {
        k * deg.to_radians().tan()
    }

    /// The force per reduced modulus φ(δ) = F/E* [m²] at indentation `delta` [m]; 0 for
    /// δ ≤ 0 (see the module documentation for each shape's law).
    pub fn force_per_modulus<T: Real>(&self, delta: T) -> T {
        if delta.re() <= 0.0 {
            return T::zero();
        }
        match *self {
            Tip::Paraboloid { radius_m } => hertz(T::one(), c::<T>(radius_m), delta),
            Tip::Sphere { radius_m } => {
                let x = sphere_ratio(radius_m, delta);
                sphere_force_ratio(x) * (radius_m * radius_m)
            }
            Tip::Cylinder { radius_m } => delta * (2.0 * radius_m),
            Tip::Cone { half_angle_deg: a } => delta * delta * Tip::quadratic(CONE, a),
            Tip::Pyramid3 { face_angle_deg: a } => delta * delta * Tip::quadratic(PYRAMID3, a),
            Tip::Pyramid4 { face_angle_deg: a } => delta * delta * Tip::quadratic(PYRAMID4, a),
        }
    }

    /// The contact stiffness per reduced modulus dφ/dδ = (dF/dδ)/E* = 2a [m] at indentation
    /// `delta` [m] (a the contact radius); 0 for δ ≤ 0.
    pub fn stiffness_per_modulus<T: Real>(&self, delta: T) -> T {
        if delta.re() <= 0.0 {
            return T::zero();
        }
        match *self {
            Tip::Paraboloid { radius_m } => hertz_slope(T::one(), c::<T>(radius_m), delta),
            Tip::Sphere { radius_m } => sphere_ratio(radius_m, delta) * (2.0 * radius_m),
            Tip::Cylinder { radius_m } => c::<T>(2.0 * radius_m),
            Tip::Cone { half_angle_deg: a } => delta * (2.0 * Tip::quadratic(CONE, a)),
            Tip::Pyramid3 { face_angle_deg: a } => delta * (2.0 * Tip::quadratic(PYRAMID3, a)),
            Tip::Pyramid4 { face_angle_deg: a } => delta * (2.0 * Tip::quadratic(PYRAMID4, a)),
        }
    }

    /// The deepest indentation [m] at which the law holds: R for the paraboloid (the
    /// small-indentation limit of a sphere, which needs δ ≪ R); unbounded for the exact
    /// sphere, the cylinder, the cone and the pyramids.
    pub fn validity_depth(&self) -> f64 {
        match *self {
            Tip::Paraboloid { radius_m } => radius_m,
            Tip::Sphere { .. }
            | Tip::Cylinder { .. }
            | Tip::Cone { .. }
            | Tip::Pyramid3 { .. }
            | Tip::Pyramid4 { .. } => f64::INFINITY,
        }
    }

    /// The contact radius a [m] at indentation `delta` [m] (0 for δ ≤ 0): √(Rδ) for the
    /// paraboloid, the root of δ = R x artanh x times R for the sphere, the punch radius for
    /// the cylinder, and half the stiffness per modulus for cones and pyramids (for a
    /// pyramid, the radius of the axisymmetric punch of the same force).
    pub fn contact_radius(&self, delta: f64) -> f64 {
        self.stiffness_per_modulus(delta) / 2.0
    }
}

/// artanh x [-] for 0 ≤ x < 1: the series Σ x^{2k+1}/(2k+1) below [`SERIES_BELOW`], else
/// ½ ln((1 + x)/(1 − x)).
fn artanh<T: Real>(x: T) -> T {
    if x.re() >= SERIES_BELOW {
        return ((x + 1.0) / (-x + 1.0)).ln() * 0.5;
    }
    let x2 = x * x;
    let mut term = x;
    let mut sum = x;
    for k in 1..SERIES_TERMS {
        term *= x2;
        sum += term / f64::from(2 * k + 1);
    }
    sum
}

/// The sphere's (1 + x²) artanh x − x [-]: F/(E* R²) at x = a/R. Below [`SERIES_BELOW`] its
/// series Σ_{k≥1} 4k/(4k² − 1) x^{2k+1} (the closed form cancels there).
fn sphere_force_ratio<T: Real>(x: T) -> T {
    if x.re() >= SERIES_BELOW {
        return (x * x + 1.0) * artanh(x) - x;
    }
    let x2 = x * x;
    let mut term = x;
    let mut sum = T::zero();
    for k in 1..SERIES_TERMS {
        term *= x2;
        let k = f64::from(k);
        sum += term * (4.0 * k / (4.0 * k * k - 1.0));
    }
    sum
}

/// The sphere's x = a/R at indentation δ [m] of a sphere of radius `r` [m]: the root of
/// g(x) = x artanh x = δ/R in (0, 1). Safeguarded Newton in f64 within [tanh(δ/R),
/// min(√(δ/R), 1)] (g(x) ≥ x², so √(δ/R) is above the root; artanh x = (δ/R)/x ≥ δ/R for x
/// < 1, so tanh(δ/R) is below it), then one Newton step in `T`, which carries the root's
/// exact derivatives (the implicit function theorem).
fn sphere_ratio<T: Real>(r: f64, delta: T) -> T {
    let g = |x: f64| x * artanh(x);
    let slope = |x: f64| artanh(x) + x / (1.0 - x * x);
    let d = delta.re() / r;
    let (mut lo, mut hi) = (d.tanh(), d.sqrt().min(1.0));
    let mut x = if d.sqrt() < 1.0 {
        d.sqrt()
    } else {
        0.5 * (lo + hi)
    };
    for _ in 0..100 {
        let f = g(x) - d;
        if f > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let mut next = x - f / slope(x);
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        let done = (next - x).abs() <= 4.0 * f64::EPSILON * x;
        x = next;
        if done || hi - lo <= 4.0 * f64::EPSILON * hi {
            break;
        }
    }
    let xt = c::<T>(x);
    xt - (xt * artanh(xt) - delta / r) / slope(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const SHAPES: [Tip; 6] = [
        Tip::Paraboloid { radius_m: 5e-6 },
        Tip::Sphere { radius_m: 40e-9 },
        Tip::Cone {
            half_angle_deg: 17.5,
        },
        Tip::Pyramid3 {
            face_angle_deg: 20.0,
        },
        Tip::Pyramid4 {
            face_angle_deg: 35.0,
        },
        Tip::Cylinder { radius_m: 1e-6 },
    ];

    #[test]
    fn the_quadratic_shapes_follow_their_published_prefactors() {
        let d = 147e-9;
        let cone = Tip::Cone {
            half_angle_deg: 30.0,
        };
        // Sneddon's cone: (2/π) tan 30° = 0.36755...
        assert_relative_eq!(
            cone.force_per_modulus(d),
            0.367_552_596_947_861 * d * d,
            max_relative = 1e-14
        );
        let p3 = Tip::Pyramid3 {
            face_angle_deg: 45.0,
        };
        assert_relative_eq!(
            p3.force_per_modulus(d),
            0.8887 * d * d,
            max_relative = 1e-14
        );
        let p4 = Tip::Pyramid4 {
            face_angle_deg: 45.0,
        };
        assert_relative_eq!(
            p4.force_per_modulus(d),
            0.7453 * d * d,
            max_relative = 1e-14
        );
        let flat = Tip::Cylinder { radius_m: 2e-6 };
        assert_relative_eq!(flat.force_per_modulus(d), 4e-6 * d, max_relative = 1e-15);
    }

    #[test]
    fn the_sphere_is_sneddons_closed_form_and_tends_to_hertz() {
        let r = 40e-9;
        let s = Tip::Sphere { radius_m: r };
        // At a chosen contact radius a, Sneddon's δ(a) and F(a) written as published.
        for a in [0.3 * r, 0.6 * r, 0.95 * r] {
            let l = ((r + a) / (r - a)).ln();
            let delta = 0.5 * a * l;
            let f = 0.5 * ((a * a + r * r) * l - 2.0 * a * r);
            assert_relative_eq!(s.contact_radius(delta), a, max_relative = 1e-13);
            assert_relative_eq!(s.force_per_modulus(delta), f, max_relative = 1e-13);
        }
        // Small indentations: the paraboloid, with the first correction −δ/(10R) of the
        // series nanite's `sneddon_spher_approx` uses.
        let p = Tip::Paraboloid { radius_m: r };
        for d in [1e-6 * r, 1e-3 * r, 1e-2 * r] {
            let hertz = p.force_per_modulus(d);
            let ratio = s.force_per_modulus(d) / hertz;
            assert_relative_eq!(ratio, 1.0 - d / (10.0 * r), epsilon = 2.0 * (d / r).powi(2));
        }
        // Across the series' threshold the two evaluations agree.
        let d0 = r * SERIES_BELOW * artanh(SERIES_BELOW);
        let below = s.force_per_modulus(d0 * (1.0 - 1e-12));
        let above = s.force_per_modulus(d0 * (1.0 + 1e-12));
        assert_relative_eq!(below, above, max_relative = 1e-11);
    }

    #[test]
    fn the_slope_is_the_derivative_of_the_force() {
        for tip in SHAPES {
            let scale = match tip {
                Tip::Sphere { radius_m } => radius_m,
                _ => 100e-9,
            };
            for u in [0.01, 0.3, 1.0, 3.0] {
                let d = u * scale;
                let h = 1e-6 * d;
                let fd = (tip.force_per_modulus(d + h) - tip.force_per_modulus(d - h)) / (2.0 * h);
                assert_relative_eq!(tip.stiffness_per_modulus(d), fd, max_relative = 1e-7);
            }
        }
    }

    #[test]
    fn nothing_acts_outside_contact_and_sizes_are_checked() {
        for tip in SHAPES {
            let zero = |v: f64| v.to_bits() == 0;
            assert!(zero(tip.force_per_modulus(-1e-9)) && zero(tip.force_per_modulus(0.0)));
            assert!(zero(tip.stiffness_per_modulus(-1e-9)));
            assert!(tip.invalid().is_none(), "{tip:?}");
        }
        assert!(Tip::Sphere { radius_m: -1.0 }
            .invalid()
            .unwrap()
            .contains("sphere radius"));
        assert!(Tip::Cone {
            half_angle_deg: 90.0
        }
        .invalid()
        .unwrap()
        .contains("between 0 and 90"));
        assert!(Tip::Pyramid4 {
            face_angle_deg: f64::NAN
        }
        .invalid()
        .is_some());
    }

    #[cfg(feature = "dual")]
    #[test]
    fn dual_numbers_carry_the_exact_slope_through_the_sphere_root() {
        use num_dual::Dual64;
        let s = Tip::Sphere { radius_m: 40e-9 };
        for d in [1e-10, 4e-9, 40e-9, 147e-9] {
            let f = s.force_per_modulus(Dual64::new(d, 1.0));
            assert_relative_eq!(f.re, s.force_per_modulus(d), max_relative = 1e-15);
            assert_relative_eq!(f.eps, s.stiffness_per_modulus(d), max_relative = 1e-12);
        }
    }
}
