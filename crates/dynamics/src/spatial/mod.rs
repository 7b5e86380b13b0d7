//! Spatial algebra (Featherstone's 6-D vectors), generic over the scalar.
//!
//! Conventions follow Pinocchio so that numbers can be compared with it:
//! motion vectors are `[linear; angular]`, force vectors `[force; torque]`,
//! and a placement `aMb` maps coordinates of frame `b` into frame `a`.
//! Everything is generic over `T: RealField + Copy` so that the same code
//! runs on `f64` and on dual numbers (forward-mode differentiation).

/// The vector-space part that motions and forces share: construction
/// from and into `[linear; angular]` 6-vectors, sums, differences,
/// negation and scaling. What tells them apart (the cross products, the
/// pairing `m . f`, how a placement acts) stays with each type.
macro_rules! six_vector {
    ($name:ident) => {
        impl<T: $crate::spatial::Scalar> $name<T> {
            pub fn new(linear: nalgebra::Vector3<T>, angular: nalgebra::Vector3<T>) -> Self {
                Self { linear, angular }
            }

            pub fn zero() -> Self {
                Self::new(nalgebra::Vector3::zeros(), nalgebra::Vector3::zeros())
            }

            pub fn from_vector(v: &nalgebra::Vector6<T>) -> Self {
                Self::new(v.fixed_rows::<3>(0).into(), v.fixed_rows::<3>(3).into())
            }

            pub fn to_vector(&self) -> nalgebra::Vector6<T> {
                let (l, a) = (&self.linear, &self.angular);
                nalgebra::Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
            }
        }

        impl<T: $crate::spatial::Scalar> std::ops::Add for $name<T> {
            type Output = Self;
            #[inline]
            fn add(self, o: Self) -> Self {
                Self::new(self.linear + o.linear, self.angular + o.angular)
            }
        }

        impl<T: $crate::spatial::Scalar> std::ops::AddAssign for $name<T> {
            #[inline]
            fn add_assign(&mut self, o: Self) {
                self.linear += o.linear;
                self.angular += o.angular;
            }
        }

        impl<T: $crate::spatial::Scalar> std::ops::Sub for $name<T> {
            type Output = Self;
            #[inline]
            fn sub(self, o: Self) -> Self {
                Self::new(self.linear - o.linear, self.angular - o.angular)
            }
        }

        impl<T: $crate::spatial::Scalar> std::ops::SubAssign for $name<T> {
            #[inline]
            fn sub_assign(&mut self, o: Self) {
                self.linear -= o.linear;
                self.angular -= o.angular;
            }
        }

        impl<T: $crate::spatial::Scalar> std::ops::Neg for $name<T> {
            type Output = Self;
            #[inline]
            fn neg(self) -> Self {
                Self::new(-self.linear, -self.angular)
            }
        }

        impl<T: $crate::spatial::Scalar> std::ops::Mul<T> for $name<T> {
            type Output = Self;
            #[inline]
            fn mul(self, s: T) -> Self {
                Self::new(self.linear * s, self.angular * s)
            }
        }
    };
}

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
