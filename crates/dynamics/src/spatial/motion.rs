//! Spatial motion vectors (twists and spatial accelerations).

use super::small::cross3;
use super::{Force, Scalar};
use nalgebra::Vector3;

/// A spatial motion vector `[linear; angular]` expressed in some frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion<T> {
    pub linear: Vector3<T>,
    pub angular: Vector3<T>,
}

six_vector!(Motion);

impl<T: Scalar> Motion<T> {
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
