//! The few 3-vector operations the fixed-step law needs, on plain arrays so that they work for
//! every [`Real`] (dual numbers too).

use crate::real::Real;

/// A 3-vector [unit of its quantity].
pub type Vec3<T> = [T; 3];

/// a · b.
#[inline]
pub(super) fn dot<T: Real>(a: &Vec3<T>, b: &Vec3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// a × b.
#[inline]
pub(super) fn cross<T: Real>(a: &Vec3<T>, b: &Vec3<T>) -> Vec3<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// s a.
#[inline]
pub(super) fn scale<T: Real>(a: &Vec3<T>, s: T) -> Vec3<T> {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// a + s b.
#[inline]
pub(super) fn add_scaled<T: Real>(a: &Vec3<T>, s: T, b: &Vec3<T>) -> Vec3<T> {
    [a[0] + b[0] * s, a[1] + b[1] * s, a[2] + b[2] * s]
}

/// The part of `a` in the plane normal to the unit vector `n`: a − (a·n) n.
#[inline]
pub(super) fn tangential<T: Real>(a: &Vec3<T>, n: &Vec3<T>) -> Vec3<T> {
    add_scaled(a, -dot(a, n), n)
}
