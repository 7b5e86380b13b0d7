//! The joint kinds of the kinematic tree and their motion models.

use crate::spatial::small::cross3;
use crate::spatial::{Motion, Scalar, Se3};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// What a joint lets its child do relative to its parent.
///
/// Every kind has a motion subspace `S` that is constant in the joint's own
/// (child) frame, so the joint's bias acceleration `c_J` is zero: the
/// algorithms rely on it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind<T> {
    /// Rotation about a unit axis of the joint frame; `nq = nv = 1`.
    Revolute { axis: Vector3<T> },
    /// Translation along a unit axis of the joint frame; `nq = nv = 1`.
    Prismatic { axis: Vector3<T> },
    /// Six degrees of freedom, Pinocchio's convention: `q = [p; quaternion
    /// x y z w]` (`nq = 7`), `v = [linear; angular]` in the child's frame
    /// (`nv = 6`).
    FreeFlyer,
}

impl<T: Scalar> JointKind<T> {
    pub fn nq(&self) -> usize {
        match self {
            Self::FreeFlyer => 7,
            _ => 1,
        }
    }

    pub fn nv(&self) -> usize {
        match self {
            Self::FreeFlyer => 6,
            _ => 1,
        }
    }

    /// The single column of `S` for one-degree-of-freedom joints.
    #[inline]
    pub fn axis_motion(&self) -> Option<Motion<T>> {
        match self {
            Self::Revolute { axis } => Some(Motion::new(Vector3::zeros(), *axis)),
            Self::Prismatic { axis } => Some(Motion::new(*axis, Vector3::zeros())),
            Self::FreeFlyer => None,
        }
    }

    /// Column `k` of `S` expressed through `placement` (`placement.act(S_k)`),
    /// skipping the products with the column's zero half: a revolute axis
    /// has no linear part, a free flyer's columns are unit vectors. The
    /// result is the same to the last bit (the skipped terms are exact
    /// zeros).
    #[inline]
    pub fn subspace_column_through(&self, k: usize, placement: &Se3<T>) -> Motion<T> {
        let r = &placement.rotation;
        let p = &placement.translation;
        match self {
            Self::Revolute { axis } => {
                let w = r * axis;
                Motion::new(cross3(p, &w), w)
            }
            Self::Prismatic { axis } => Motion::new(r * axis, Vector3::zeros()),
            Self::FreeFlyer if k < 3 => Motion::new(r.column(k).into_owned(), Vector3::zeros()),
            Self::FreeFlyer => {
                let w: Vector3<T> = r.column(k - 3).into_owned();
                Motion::new(cross3(p, &w), w)
            }
        }
    }

    /// `placement * M_J(q)`: a revolute joint's `M_J` has no translation, so
    /// the product keeps `placement`'s translation as it is (bit for bit
    /// what the full product gives, as `R 0 + t = t`) and only the
    /// rotations are multiplied.
    #[inline]
    pub fn placed_transform(&self, placement: &Se3<T>, q: &[T]) -> Se3<T> {
        match self {
            Self::Revolute { axis } => {
                let joint = Se3::from_axis_angle(axis, q[0]);
                Se3::new(placement.rotation * joint.rotation, placement.translation)
            }
            _ => *placement * self.transform(q),
        }
    }

    /// The joint's own placement `M_J(q)` (child relative to the joint origin).
    #[inline]
    pub fn transform(&self, q: &[T]) -> Se3<T> {
        match self {
            Self::Revolute { axis } => Se3::from_axis_angle(axis, q[0]),
            Self::Prismatic { axis } => Se3::from_translation(*axis * q[0]),
            Self::FreeFlyer => Se3::new(
                quaternion_matrix(q[3], q[4], q[5], q[6]),
                Vector3::new(q[0], q[1], q[2]),
            ),
        }
    }

    /// The joint velocity `S v` in the child's frame.
    #[inline]
    pub fn velocity(&self, v: &[T]) -> Motion<T> {
        match self.axis_motion() {
            Some(s) => s * v[0],
            None => Motion::new(
                Vector3::new(v[0], v[1], v[2]),
                Vector3::new(v[3], v[4], v[5]),
            ),
        }
    }

    /// The generalised force `S^T f` of a spatial force in the child's frame.
    #[inline]
    pub fn project(&self, f: &crate::spatial::Force<T>, out: &mut [T]) {
        match self.axis_motion() {
            Some(s) => out[0] = s.dot(f),
            None => {
                for k in 0..3 {
                    out[k] = f.linear[k];
                    out[k + 3] = f.angular[k];
                }
            }
        }
    }
}

/// The rotation matrix of a (unit) quaternion given as x, y, z, w.
#[inline]
pub fn quaternion_matrix<T: Scalar>(x: T, y: T, z: T, w: T) -> Matrix3<T> {
    UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z))
        .to_rotation_matrix()
        .into_inner()
}
