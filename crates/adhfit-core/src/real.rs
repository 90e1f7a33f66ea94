//! The scalar type every law and the integrator are generic over.
//!
//! With the feature `dual`, [`Real`] is every num-dual dual number over `f64` (and `f64`
//! itself), so the same code computes values with `f64` and exact derivatives with dual
//! numbers. Without it, [`Real`] is this crate's own trait with the operations the laws use,
//! implemented for `f64` alone: the crate then links no Apache-2.0-only crate (nalgebra and
//! simba come with num-dual), as a GPL-2 DEM plugin needs. The feature only adds types; the
//! methods of the trait without it are a subset of num-dual's `DualNum`, with the same names
//! and the same results for `f64`, so code that compiles without it compiles with it.

#[cfg(feature = "dual")]
pub use num_dual::DualStruct;

/// A real scalar: `f64`, or a num-dual dual number over `f64` (`Dual64`, `DualSVec64<N>`, ...).
///
/// Every contact law and the integrator take `T: Real`, so the same code computes values with
/// `f64` and exact derivatives with dual numbers. Branch decisions are taken on the real part
/// ([`DualStruct::re`]), so the path does not depend on the scalar type.
#[cfg(feature = "dual")]
pub trait Real: num_dual::DualNum<Primitive = f64> + Copy {}

#[cfg(feature = "dual")]
impl<T> Real for T where T: num_dual::DualNum<Primitive = f64> + Copy {}

/// A real scalar: without the feature `dual`, `f64` alone (see the module documentation).
///
/// Every contact law and the integrator take `T: Real`. Branch decisions are taken on the real
/// part ([`Real::re`]), so the path does not depend on the scalar type.
#[cfg(not(feature = "dual"))]
pub trait Real:
    num_traits::Signed
    + num_traits::NumOps<f64>
    + num_traits::NumAssignOps
    + num_traits::NumAssignOps<f64>
    + Copy
    + From<f64>
    + PartialOrd
    + PartialOrd<f64>
    + std::iter::Sum
    + std::fmt::Debug
    + std::fmt::Display
    + 'static
{
    /// The real part.
    fn re(&self) -> f64;
    /// `1/x`.
    fn recip(&self) -> Self;
    /// `x^n`, integer `n`.
    fn powi(&self, n: i32) -> Self;
    /// `x^n`, real `n`.
    fn powf(&self, n: f64) -> Self;
    /// `√x`.
    fn sqrt(&self) -> Self;
    /// `∛x`.
    fn cbrt(&self) -> Self;
    /// `eˣ`.
    fn exp(&self) -> Self;
    /// `ln x`.
    fn ln(&self) -> Self;
    /// `sin x`.
    fn sin(&self) -> Self;
    /// `cos x`.
    fn cos(&self) -> Self;
    /// `atan x`.
    fn atan(&self) -> Self;
    /// `tanh x`.
    fn tanh(&self) -> Self;
}

#[cfg(not(feature = "dual"))]
impl Real for f64 {
    #[inline]
    fn re(&self) -> f64 {
        *self
    }
    #[inline]
    fn recip(&self) -> Self {
        f64::recip(*self)
    }
    #[inline]
    fn powi(&self, n: i32) -> Self {
        f64::powi(*self, n)
    }
    #[inline]
    fn powf(&self, n: f64) -> Self {
        f64::powf(*self, n)
    }
    #[inline]
    fn sqrt(&self) -> Self {
        f64::sqrt(*self)
    }
    #[inline]
    fn cbrt(&self) -> Self {
        f64::cbrt(*self)
    }
    #[inline]
    fn exp(&self) -> Self {
        f64::exp(*self)
    }
    #[inline]
    fn ln(&self) -> Self {
        f64::ln(*self)
    }
    #[inline]
    fn sin(&self) -> Self {
        f64::sin(*self)
    }
    #[inline]
    fn cos(&self) -> Self {
        f64::cos(*self)
    }
    #[inline]
    fn atan(&self) -> Self {
        f64::atan(*self)
    }
    #[inline]
    fn tanh(&self) -> Self {
        f64::tanh(*self)
    }
}

/// The sign of the real part: 1, -1 or 0.
#[inline]
pub fn sign_re<T: Real>(x: T) -> f64 {
    let r = x.re();
    if r > 0.0 {
        1.0
    } else if r < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// `|x|`, branching on the real part (the derivative of `|x|` at 0 is taken as 0).
#[inline]
pub fn abs_re<T: Real>(x: T) -> T {
    x * sign_re(x)
}

/// A constant lifted into `T` (zero derivative part).
#[inline]
pub fn c<T: Real>(x: f64) -> T {
    T::from(x)
}
