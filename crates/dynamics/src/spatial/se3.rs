//! Rigid placements `aMb` (rotation and translation) and their action on
//! motions and forces.

use super::small::{cross3, mat3_mat3, mat3_mat3t, mat3_vec, mat3t_mat3, mat3t_vec};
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
        let kk = mat3_mat3(&k, &k);
        let (s, c) = angle.sin_cos();
        let one_minus_c = T::one() - c;
        let r = Matrix3::from_fn(|i, j| {
            let identity = if i == j { T::one() } else { T::zero() };
            identity + k[(i, j)] * s + kk[(i, j)] * one_minus_c
        });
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
        Self::new(rt, -mat3_vec(&rt, &self.translation))
    }

    /// The placement of a point given in `b` coordinates, in `a` coordinates.
    #[inline]
    pub fn act_point(&self, p: &Vector3<T>) -> Vector3<T> {
        mat3_vec(&self.rotation, p) + self.translation
    }

    /// A motion expressed in `b`, re-expressed in `a`.
    #[inline]
    pub fn act_motion(&self, m: &Motion<T>) -> Motion<T> {
        let w = mat3_vec(&self.rotation, &m.angular);
        Motion::new(
            mat3_vec(&self.rotation, &m.linear) + cross3(&self.translation, &w),
            w,
        )
    }

    /// A motion expressed in `a`, re-expressed in `b`.
    #[inline]
    pub fn act_inv_motion(&self, m: &Motion<T>) -> Motion<T> {
        let r = &self.rotation;
        Motion::new(
            mat3t_vec(r, &(m.linear - cross3(&self.translation, &m.angular))),
            mat3t_vec(r, &m.angular),
        )
    }

    /// A force expressed in `b`, re-expressed in `a`.
    #[inline]
    pub fn act_force(&self, f: &Force<T>) -> Force<T> {
        let l = mat3_vec(&self.rotation, &f.linear);
        Force::new(
            l,
            mat3_vec(&self.rotation, &f.angular) + cross3(&self.translation, &l),
        )
    }

    /// A force expressed in `a`, re-expressed in `b`.
    #[inline]
    pub fn act_inv_force(&self, f: &Force<T>) -> Force<T> {
        let r = &self.rotation;
        Force::new(
            mat3t_vec(r, &f.linear),
            mat3t_vec(r, &(f.angular - cross3(&self.translation, &f.linear))),
        )
    }

    /// An inertia expressed in `b`, re-expressed in `a`.
    pub fn act_inertia(&self, i: &Inertia<T>) -> Inertia<T> {
        let r = &self.rotation;
        Inertia::new(
            i.mass,
            mat3_vec(r, &i.com) + self.translation,
            mat3_mat3t(&mat3_mat3(r, &i.rotational), r),
        )
    }

    /// A 6x6 inertia-like matrix (motion to force) expressed in `b`,
    /// re-expressed in `a`: `X* I X^-1`, computed by 3x3 blocks (rotate,
    /// then shift the origin) instead of two 6x6 products.
    pub fn act_inertia_matrix(&self, i: &Matrix6<T>) -> Matrix6<T> {
        let r = &self.rotation;
        let rotate = |row, col| {
            let block: Matrix3<T> = i.fixed_view::<3, 3>(row, col).into_owned();
            mat3_mat3t(&mat3_mat3(r, &block), r)
        };
        let (a, b, c) = (rotate(0, 0), rotate(0, 3), rotate(3, 3));
        let px = skew(&self.translation);
        let bp = b - mat3_mat3(&a, &px);
        let cp = c - mat3t_mat3(&b, &px) + mat3_mat3(&px, &bp);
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
            mat3_mat3(&self.rotation, &o.rotation),
            self.act_point(&o.translation),
        )
    }
}
