//! Spatial algebra (Featherstone's 6-D vectors), generic over the scalar.
//!
//! Conventions follow Pinocchio so that numbers can be compared with it:
//! motion vectors are `[linear; angular]`, force vectors `[force; torque]`,
//! and a placement `aMb` maps coordinates of frame `b` into frame `a`.
//! Everything is generic over `T: RealField + Copy` so that the same code
//! runs on `f64` and on dual numbers (forward-mode differentiation).

mod force;
mod inertia;
mod motion;
mod se3;
pub mod small;

pub use force::Force;
pub use inertia::{Inertia, InertiaAtOrigin};
pub use motion::Motion;
pub use se3::Se3;

use nalgebra::{Matrix3, RealField, Vector3};

/// The scalar of every algorithm: `f64`, or a dual number over it.
pub trait Scalar: RealField + Copy {}
impl<T: RealField + Copy> Scalar for T {}

/// Converts an `f64` constant into the scalar `T`.
#[inline(always)]
pub fn cst<T: Scalar>(x: f64) -> T {
    nalgebra::convert(x)
}

/// The skew-symmetric matrix `[a]x` such that `[a]x b = a x b`.
#[inline]
pub fn skew<T: Scalar>(a: &Vector3<T>) -> Matrix3<T> {
    let z = T::zero();
    Matrix3::new(z, -a.z, a.y, a.z, z, -a.x, -a.y, a.x, z)
}
