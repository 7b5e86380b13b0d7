//! Rigid-body spatial inertias.

use super::small::{cross3, mat3_mat3, mat3_mat3t, mat3_vec};
use super::{Force, Motion, Scalar, Se3, skew};
use nalgebra::{Matrix3, Matrix6, Vector3};
use std::ops::{Add, AddAssign};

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
        let f = (v.linear - cross3(&self.com, &v.angular)) * self.mass;
        Force::new(
            f,
            mat3_vec(&self.rotational, &v.angular) + cross3(&self.com, &f),
        )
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
            .copy_from(&(self.rotational - mat3_mat3(&c, &c) * m));
        out
    }
}

/// An inertia about its frame's origin: mass, first moment `m c` and the
/// rotational inertia about the origin (not the centre of mass). Why a
/// second form: bodies expressed in one frame then add entry by entry,
/// which is what the world-frame CRBA's subtree sums need; [`Inertia`]'s
/// sum must find the joint centre of mass first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InertiaAtOrigin<T> {
    pub mass: T,
    pub first_moment: Vector3<T>,
    pub rotational: Matrix3<T>,
}

impl<T: Scalar> InertiaAtOrigin<T> {
    pub fn zero() -> Self {
        Self {
            mass: T::zero(),
            first_moment: Vector3::zeros(),
            rotational: Matrix3::zeros(),
        }
    }

    /// The body `inertia` (in frame `b`) in frame `a`, given `a_m_b`.
    #[inline]
    pub fn from_body(inertia: &Inertia<T>, a_m_b: &Se3<T>) -> Self {
        let r = &a_m_b.rotation;
        let c = mat3_vec(r, &inertia.com) + a_m_b.translation;
        let m = inertia.mass;
        let rotated = mat3_mat3t(&mat3_mat3(r, &inertia.rotational), r);
        // Parallel axes: I_o = I_c + m (|c|^2 1 - c c^T), entry by entry
        // (nalgebra's matrix sums and scalings go through iterators).
        let shift = c.norm_squared() * m;
        let rotational = Matrix3::from_fn(|a, b| {
            let diagonal = if a == b { shift } else { T::zero() };
            rotated[(a, b)] - c[a] * c[b] * m + diagonal
        });
        Self {
            mass: m,
            first_moment: c * m,
            rotational,
        }
    }

    /// The spatial momentum of the body moving with twist `v` (both about
    /// the origin): `[m v - h x w; I_o w + h x v]`.
    #[inline]
    pub fn apply(&self, v: &Motion<T>) -> Force<T> {
        let h = &self.first_moment;
        Force::new(
            v.linear * self.mass - cross3(h, &v.angular),
            mat3_vec(&self.rotational, &v.angular) + cross3(h, &v.linear),
        )
    }
}

impl<T: Scalar> AddAssign for InertiaAtOrigin<T> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        self.mass += o.mass;
        for k in 0..3 {
            self.first_moment[k] += o.first_moment[k];
        }
        for (a, b) in self
            .rotational
            .as_mut_slice()
            .iter_mut()
            .zip(o.rotational.as_slice())
        {
            *a += *b;
        }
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
