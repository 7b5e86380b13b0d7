//! The composite rigid-body algorithm for the joint-space mass matrix.
//!
//! Written in the world frame, as Pinocchio's default: every body inertia
//! and every motion-subspace column is expressed once in world
//! coordinates, the subtree sums are then plain sums, and each entry
//! `M[a, c] = S_a . (Y_c S_c)` is one dot product, where the local-frame
//! form carries each column's force up the tree one transform per
//! ancestor.

use super::kinematics::placements;
use crate::data::Data;
use crate::error::Result;
use crate::model::Model;
use crate::spatial::{InertiaAtOrigin, Scalar};
use nalgebra::DMatrix;

/// The mass matrix `M(q)`, symmetric, both triangles filled.
pub fn crba<'d, T: Scalar>(
    model: &Model<T>,
    data: &'d mut Data<T>,
    q: &[T],
) -> Result<&'d DMatrix<T>> {
    model.check_q(q)?;
    placements(model, data, q);
    for (i, j) in model.joints.iter().enumerate() {
        let o = &data.o_m_i[i];
        data.composite[i] = InertiaAtOrigin::from_body(&j.inertia, o);
        for k in 0..j.kind.nv() {
            data.world_subspace[j.idx_v + k] = j.kind.subspace_column_through(k, o);
        }
    }
    for (i, j) in model.joints.iter().enumerate().rev() {
        if let Some(p) = j.parent {
            let child = data.composite[i];
            data.composite[p] += child;
        }
    }
    let nv = model.nv;
    let m = data.mass_matrix.as_mut_slice();
    m.fill(T::zero());
    // Upper triangle, one column at a time (ancestors come first in the
    // velocity order, so every row written is at most `col`), in the
    // column-major storage directly: 2-D indexing costs two bound checks
    // a write.
    for (i, j) in model.joints.iter().enumerate() {
        for col in j.idx_v..j.idx_v + j.kind.nv() {
            let f = data.composite[i].apply(&data.world_subspace[col]);
            let column = &mut m[col * nv..(col + 1) * nv];
            let own = j.idx_v..col + 1;
            for (entry, s) in column[own.clone()]
                .iter_mut()
                .zip(&data.world_subspace[own])
            {
                *entry = s.dot(&f);
            }
            let mut anc = j.parent;
            while let Some(a) = anc {
                let ja = &model.joints[a];
                let rows = ja.idx_v..ja.idx_v + ja.kind.nv();
                for (entry, s) in column[rows.clone()]
                    .iter_mut()
                    .zip(&data.world_subspace[rows])
                {
                    *entry = s.dot(&f);
                }
                anc = ja.parent;
            }
        }
    }
    data.mass_matrix.fill_lower_triangle_with_upper_triangle();
    Ok(&data.mass_matrix)
}
