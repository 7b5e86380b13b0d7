//! The composite rigid-body algorithm for the joint-space mass matrix.

use super::kinematics::placements;
use crate::data::Data;
use crate::error::Result;
use crate::model::Model;
use crate::spatial::{Motion, Scalar};
use nalgebra::{DMatrix, Vector6};

/// The mass matrix `M(q)`, symmetric, both triangles filled.
pub fn crba<'d, T: Scalar>(
    model: &Model<T>,
    data: &'d mut Data<T>,
    q: &[T],
) -> Result<&'d DMatrix<T>> {
    model.check_q(q)?;
    placements(model, data, q);
    for (i, j) in model.joints.iter().enumerate() {
        data.composite[i] = j.inertia;
    }
    data.mass_matrix.fill(T::zero());
    for (i, j) in model.joints.iter().enumerate().rev() {
        for k in 0..j.kind.nv() {
            let s = j.kind.axis_motion().unwrap_or_else(|| unit_motion(k));
            let col = j.idx_v + k;
            let mut f = data.composite[i].apply(&s);
            let mut anc = i;
            loop {
                let ja = &model.joints[anc];
                let mut block = [T::zero(); 6];
                ja.kind.project(&f, &mut block);
                for (r, value) in block.iter().take(ja.kind.nv()).enumerate() {
                    data.mass_matrix[(ja.idx_v + r, col)] = *value;
                    data.mass_matrix[(col, ja.idx_v + r)] = *value;
                }
                match ja.parent {
                    Some(p) => {
                        f = data.li_m_i[anc].act_force(&f);
                        anc = p;
                    }
                    None => break,
                }
            }
        }
        if let Some(p) = j.parent {
            let moved = data.li_m_i[i].act_inertia(&data.composite[i]);
            data.composite[p] = data.composite[p] + moved;
        }
    }
    Ok(&data.mass_matrix)
}

/// The k-th unit motion (a column of a free flyer's motion subspace).
pub(crate) fn unit_motion<T: Scalar>(k: usize) -> Motion<T> {
    let mut e = Vector6::zeros();
    e[k] = T::one();
    Motion::from_vector(&e)
}
