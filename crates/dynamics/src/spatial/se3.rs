//! Rigid placements `aMb` (rotation and translation) and their action on
//! motions and forces.

use super::{Force, Inertia, Motion, Scalar, cst, skew};
use nalgebra::{Matrix3, Matrix6, Vector3};
use std::ops::Mul;

/// A rigid placement: `p_a = rotation * p_b + translation`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Se3<T> {
    pub rotation: Matrix3<T>,
    pub translation: Vector3<T>,
}

impl<T: Scalar> Se3<T> {
    pub fn new(rotation: Matrix3<T>, translation: Vector3<T>) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    pub fn identity() -> Self {
        Self::new(Matrix3::identity(), Vector3::zeros())
    }

    pub fn from_translation(translation: Vector3<T>) -> Self {
        Self::new(Matrix3::identity(), translation)
    }

    /// The rotation by `angle` about the unit `axis` (Rodrigues' formula).
    pub fn from_axis_angle(axis: &Vector3<T>, angle: T) -> Self {
        // Not the cheaper c I + s [a]x + (1 - c) a a^T: it rounds
        // differently in the last bit, and BENCHMARKS.md (Dynamics) says
        // what that did to the gait's solve before its KKT refinement.
        let k = skew(axis);
        let (s, c) = angle.sin_cos();
        let r = Matrix3::identity() + k * s + k * k * (T::one() - c);
        Self::new(r, Vector3::zeros())
    }

    /// Roll-pitch-yaw as URDF writes them: R = Rz(yaw) Ry(pitch) Rx(roll).
    pub fn from_rpy_xyz(rpy: [f64; 3], xyz: [f64; 3]) -> Self {
        let (sr, cr) = rpy[0].sin_cos();
        let (sp, cp) = rpy[1].sin_cos();
        let (sy, cy) = rpy[2].sin_cos();
        let r = Matrix3::new(
            cy * cp,
            cy * sp * sr - sy * cr,
            cy * sp * cr + sy * sr,
            sy * cp,
            sy * sp * sr + cy * cr,
            sy * sp * cr - cy * sr,
            -sp,
            cp * sr,
            cp * cr,
        );
        Self::new(r.map(cst), Vector3::new(xyz[0], xyz[1], xyz[2]).map(cst))
    }

    pub fn inverse(&self) -> Self {
        let rt = self.rotation.transpose();
        Self::new(rt, -(rt * self.translation))
    }

    /// The placement of a point given in `b` coordinates, in `a` coordinates.
    #[inline]
    pub fn act_point(&self, p: &Vector3<T>) -> Vector3<T> {
        self.rotation * p + self.translation
    }

    /// A motion expressed in `b`, re-expressed in `a`.
    #[inline]
    pub fn act_motion(&self, m: &Motion<T>) -> Motion<T> {
        let w = self.rotation * m.angular;
        Motion::new(self.rotation * m.linear + self.translation.cross(&w), w)
    }

    /// A motion expressed in `a`, re-expressed in `b`.
    #[inline]
    pub fn act_inv_motion(&self, m: &Motion<T>) -> Motion<T> {
        let rt = self.rotation.transpose();
        Motion::new(
            rt * (m.linear - self.translation.cross(&m.angular)),
            rt * m.angular,
        )
    }

    /// A force expressed in `b`, re-expressed in `a`.
    #[inline]
    pub fn act_force(&self, f: &Force<T>) -> Force<T> {
        let l = self.rotation * f.linear;
        Force::new(l, self.rotation * f.angular + self.translation.cross(&l))
    }

    /// A force expressed in `a`, re-expressed in `b`.
    #[inline]
    pub fn act_inv_force(&self, f: &Force<T>) -> Force<T> {
        let rt = self.rotation.transpose();
        Force::new(
            rt * f.linear,
            rt * (f.angular - self.translation.cross(&f.linear)),
        )
    }

    /// An inertia expressed in `b`, re-expressed in `a`.
    pub fn act_inertia(&self, i: &Inertia<T>) -> Inertia<T> {
        let r = &self.rotation;
        Inertia::new(
            i.mass,
            r * i.com + self.translation,
            r * i.rotational * r.transpose(),
        )
    }

    /// A 6x6 inertia-like matrix (motion to force) expressed in `b`,
    /// re-expressed in `a`: `X* I X^-1`, computed by 3x3 blocks (rotate,
    /// then shift the origin) instead of two 6x6 products.
    pub fn act_inertia_matrix(&self, i: &Matrix6<T>) -> Matrix6<T> {
        let r = &self.rotation;
        let rt = r.transpose();
        let a: Matrix3<T> = r * i.fixed_view::<3, 3>(0, 0) * rt;
        let b: Matrix3<T> = r * i.fixed_view::<3, 3>(0, 3) * rt;
        let c: Matrix3<T> = r * i.fixed_view::<3, 3>(3, 3) * rt;
        let px = skew(&self.translation);
        let bp = b - a * px;
        let cp = c - b.transpose() * px + px * bp;
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&a);
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&bp);
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&bp.transpose());
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&cp);
        out
    }

    /// The 6x6 matrix that maps motions of `b` to motions of `a`.
    pub fn action_matrix(&self) -> Matrix6<T> {
        let mut x = Matrix6::zeros();
        let r = &self.rotation;
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(r);
        x.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(skew(&self.translation) * r));
        x
    }
}

impl Se3<f64> {
    /// Casts the scalar, e.g. from `f64` to a dual number.
    pub fn cast<U: Scalar>(&self) -> Se3<U> {
        Se3::new(self.rotation.map(cst), self.translation.map(cst))
    }
}

impl<T: Scalar> Mul for Se3<T> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Se3::new(
            self.rotation * o.rotation,
            self.rotation * o.translation + self.translation,
        )
    }
}
