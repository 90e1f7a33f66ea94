//! The scalar type every law and the integrator are generic over.

use num_dual::DualNum;
pub use num_dual::DualStruct;

/// A real scalar: `f64`, or a num-dual dual number over `f64` (`Dual64`, `DualSVec64<N>`, ...).
///
/// Every contact law and the integrator take `T: Real`, so the same code computes values with
/// `f64` and exact derivatives with dual numbers. Branch decisions are taken on the real part
/// ([`DualStruct::re`]), so the path does not depend on the scalar type.
pub trait Real: DualNum<Primitive = f64> + Copy {}

impl<T> Real for T where T: DualNum<Primitive = f64> + Copy {}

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
