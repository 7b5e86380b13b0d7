//! Spatial force vectors (wrenches).

use super::Scalar;
use nalgebra::{Vector3, Vector6};
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A spatial force `[force; torque]`, the torque taken about the frame's origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Force<T> {
    pub linear: Vector3<T>,
    pub angular: Vector3<T>,
}

impl<T: Scalar> Force<T> {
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
}

impl<T: Scalar> Add for Force<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.linear + o.linear, self.angular + o.angular)
    }
}

impl<T: Scalar> AddAssign for Force<T> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        self.linear += o.linear;
        self.angular += o.angular;
    }
}

impl<T: Scalar> Sub for Force<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.linear - o.linear, self.angular - o.angular)
    }
}

impl<T: Scalar> SubAssign for Force<T> {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        self.linear -= o.linear;
        self.angular -= o.angular;
    }
}

impl<T: Scalar> Neg for Force<T> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::new(-self.linear, -self.angular)
    }
}

impl<T: Scalar> Mul<T> for Force<T> {
    type Output = Self;
    #[inline]
    fn mul(self, s: T) -> Self {
        Self::new(self.linear * s, self.angular * s)
    }
}
