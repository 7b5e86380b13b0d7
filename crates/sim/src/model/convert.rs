//! Conversions between our dynamics' types (nalgebra, f64) and rapier's
//! (glam, f32).  Rapier is built for f32; every conversion goes through
//! here so that the precision loss has one address.

use dynamics::spatial::Se3;
use nalgebra::{Matrix3, Vector3};
use rapier3d::math::{Matrix, Pose, Rotation, Vector};

pub fn vec3(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

pub fn to_na(v: Vector) -> Vector3<f64> {
    Vector3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

pub fn mat3(m: &Matrix3<f64>) -> Matrix {
    let c = |j: usize| Vector::new(m[(0, j)] as f32, m[(1, j)] as f32, m[(2, j)] as f32);
    Matrix::from_cols(c(0), c(1), c(2))
}

pub fn rotation(m: &Matrix3<f64>) -> Rotation {
    // Through f64 so that the quaternion is as exact as f32 allows.
    let q = nalgebra::UnitQuaternion::from_matrix(m);
    Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize()
}

pub fn pose(p: &Se3<f64>) -> Pose {
    Pose::from_parts(vec3(&p.translation), rotation(&p.rotation))
}

/// Rotation matrix of a rapier rotation, in f64.
pub fn rotation_to_na(r: Rotation) -> Matrix3<f64> {
    let m = Matrix::from_quat(r);
    Matrix3::from_fn(|i, j| f64::from(m.col(j)[i]))
}
