//! Spatial force vectors (wrenches).

use nalgebra::Vector3;

/// A spatial force `[force; torque]`, the torque taken about the frame's origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Force<T> {
    pub linear: Vector3<T>,
    pub angular: Vector3<T>,
}

six_vector!(Force);
