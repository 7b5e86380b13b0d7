//! Rigid-body spatial inertias.

use super::{Force, Motion, Scalar, skew};
use nalgebra::{Matrix3, Matrix6, Vector3};
use std::ops::Add;

/// A body's inertia: mass, centre of mass and rotational inertia about the
/// centre of mass, all in the body's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia<T> {
    pub mass: T,
    pub com: Vector3<T>,
    pub rotational: Matrix3<T>,
}

impl<T: Scalar> Inertia<T> {
    pub fn new(mass: T, com: Vector3<T>, rotational: Matrix3<T>) -> Self {
        Self {
            mass,
            com,
            rotational,
        }
    }

    pub fn zero() -> Self {
        Self::new(T::zero(), Vector3::zeros(), Matrix3::zeros())
    }

    /// The spatial momentum `I v` of the body moving with twist `v`.
    #[inline]
    pub fn apply(&self, v: &Motion<T>) -> Force<T> {
        let f = (v.linear - self.com.cross(&v.angular)) * self.mass;
        Force::new(f, self.rotational * v.angular + self.com.cross(&f))
    }

    /// The 6x6 matrix of the inertia, in `[linear; angular]` ordering.
    pub fn matrix(&self) -> Matrix6<T> {
        let m = self.mass;
        let c = skew(&self.com);
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * m));
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-c * m));
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(c * m));
        out.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(self.rotational - c * c * m));
        out
    }
}

impl<T: Scalar> Add for Inertia<T> {
    type Output = Self;
    /// The inertia of two bodies rigidly joined (both in the same frame).
    fn add(self, o: Self) -> Self {
        let mass = self.mass + o.mass;
        if mass <= T::zero() {
            return Self::zero();
        }
        let com = (self.com * self.mass + o.com * o.mass) / mass;
        let d1 = skew(&(self.com - com));
        let d2 = skew(&(o.com - com));
        let rotational = self.rotational + o.rotational - d1 * d1 * self.mass - d2 * d2 * o.mass;
        Self::new(mass, com, rotational)
    }
}

impl Inertia<f64> {
    /// Casts the scalar, e.g. from `f64` to a dual number.
    pub fn cast<U: Scalar>(&self) -> Inertia<U> {
        Inertia::new(
            super::cst(self.mass),
            self.com.map(super::cst),
            self.rotational.map(super::cst),
        )
    }
}
