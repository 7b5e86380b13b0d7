//! Spatial motion vectors (twists and spatial accelerations).

use super::small::cross3;
use super::{Force, Scalar};
use nalgebra::{Vector3, Vector6};
use std::ops::{Add, AddAssign, Mul, Neg, Sub};

/// A spatial motion vector `[linear; angular]` expressed in some frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion<T> {
    pub linear: Vector3<T>,
    pub angular: Vector3<T>,
}

impl<T: Scalar> Motion<T> {
    pub fn new(linear: Vector3<T>, angular: Vector3<T>) -> Self {
        Self { linear, angular }
    }

    pub fn zero() -> Self {
        Self::new(Vector3::zeros(), Vector3::zeros())
    }

    pub fn from_vector(v: &Vector6<T>) -> Self {
        Self::new(v.fixed_rows::<3>(0).into(), v.fixed_rows::<3>(3).into())
    }

    pub fn to_vector(&self) -> Vector6<T> {
        let l = &self.linear;
        let a = &self.angular;
        Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
    }

    /// The motion cross product `self x m` (derivative of `m` moving with `self`).
    #[inline]
    pub fn cross(&self, m: &Motion<T>) -> Motion<T> {
        Motion::new(
            cross3(&self.angular, &m.linear) + cross3(&self.linear, &m.angular),
            cross3(&self.angular, &m.angular),
        )
    }

    /// The dual cross product `self x* f`.
    #[inline]
    pub fn cross_force(&self, f: &Force<T>) -> Force<T> {
        Force::new(
            cross3(&self.angular, &f.linear),
            cross3(&self.angular, &f.angular) + cross3(&self.linear, &f.linear),
        )
    }

    /// The power `m . f` of a force along this motion.
    #[inline]
    pub fn dot(&self, f: &Force<T>) -> T {
        self.linear.dot(&f.linear) + self.angular.dot(&f.angular)
    }
}

impl<T: Scalar> Add for Motion<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.linear + o.linear, self.angular + o.angular)
    }
}

impl<T: Scalar> AddAssign for Motion<T> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        self.linear += o.linear;
        self.angular += o.angular;
    }
}

impl<T: Scalar> Sub for Motion<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.linear - o.linear, self.angular - o.angular)
    }
}

impl<T: Scalar> Neg for Motion<T> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::new(-self.linear, -self.angular)
    }
}

impl<T: Scalar> Mul<T> for Motion<T> {
    type Output = Self;
    #[inline]
    fn mul(self, s: T) -> Self {
        Self::new(self.linear * s, self.angular * s)
    }
}
