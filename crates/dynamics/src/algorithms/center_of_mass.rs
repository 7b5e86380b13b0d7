//! The centre of mass of the whole robot, its velocity and its Jacobian.

use super::kinematics::{placements, propagate_motion};
use crate::data::Data;
use crate::error::Result;
use crate::model::Model;
use crate::spatial::small::cross3;
use crate::spatial::{Motion, Scalar};
use nalgebra::{DMatrix, Vector3};

/// The centre of mass and its velocity, into `data.com` and `data.vcom`.
pub fn center_of_mass<T: Scalar>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    v: &[T],
) -> Result<(Vector3<T>, Vector3<T>)> {
    model.check_q(q)?;
    model.check_len("v", v, model.nv)?;
    placements(model, data, q);
    propagate_motion(model, data, Some(v), None, Motion::zero());
    let mut mc = Vector3::zeros();
    let mut mv = Vector3::zeros();
    for (i, j) in model.joints.iter().enumerate() {
        let y = &j.inertia;
        let o = &data.o_m_i[i];
        mc += o.act_point(&y.com) * y.mass;
        let vi = &data.v[i];
        mv += o.rotation * (vi.linear + cross3(&vi.angular, &y.com)) * y.mass;
    }
    let m = model.total_mass();
    data.com = mc / m;
    data.vcom = mv / m;
    Ok((data.com, data.vcom))
}

/// The 3 x nv Jacobian of the centre of mass, into `data.jacobian_com`.
pub fn jacobian_center_of_mass<'d, T: Scalar>(
    model: &Model<T>,
    data: &'d mut Data<T>,
    q: &[T],
) -> Result<&'d DMatrix<T>> {
    model.check_q(q)?;
    placements(model, data, q);
    data.jacobian_com.fill(T::zero());
    let total = model.total_mass();
    for (i, j) in model.joints.iter().enumerate() {
        let y = &j.inertia;
        if y.mass <= T::zero() {
            continue;
        }
        let c = data.o_m_i[i].act_point(&y.com);
        let w = y.mass / total;
        let mut k = Some(i);
        while let Some(a) = k {
            let ja = &model.joints[a];
            for col in 0..ja.kind.nv() {
                let o_s = ja.kind.subspace_column_through(col, &data.o_m_i[a]);
                let lin = (o_s.linear + cross3(&o_s.angular, &c)) * w;
                for r in 0..3 {
                    data.jacobian_com[(r, ja.idx_v + col)] += lin[r];
                }
            }
            k = ja.parent;
        }
    }
    Ok(&data.jacobian_com)
}
