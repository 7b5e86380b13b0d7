//! Kinetic and potential energy.

use super::kinematics::{placements, propagate_motion};
use crate::data::Data;
use crate::error::Result;
use crate::model::Model;
use crate::spatial::{Motion, Scalar};

/// `1/2 v^T M(q) v`, summed body by body.
pub fn kinetic_energy<T: Scalar>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    v: &[T],
) -> Result<T> {
    model.check_q(q)?;
    model.check_len("v", v, model.nv)?;
    placements(model, data, q);
    propagate_motion(model, data, Some(v), None, Motion::zero());
    let half: T = crate::spatial::cst(0.5);
    Ok(model
        .joints
        .iter()
        .enumerate()
        .fold(T::zero(), |e, (i, j)| {
            e + data.v[i].dot(&j.inertia.apply(&data.v[i])) * half
        }))
}

/// The gravitational potential energy, zero at world height zero.
pub fn potential_energy<T: Scalar>(model: &Model<T>, data: &mut Data<T>, q: &[T]) -> Result<T> {
    model.check_q(q)?;
    placements(model, data, q);
    let g = model.gravity.linear;
    Ok(model
        .joints
        .iter()
        .enumerate()
        .fold(T::zero(), |e, (i, j)| {
            let c = data.o_m_i[i].act_point(&j.inertia.com);
            e - g.dot(&c) * j.inertia.mass
        }))
}
