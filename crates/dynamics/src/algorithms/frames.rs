//! Placements, velocities, accelerations and Jacobians of named frames.
//!
//! Velocities and Jacobians are "local world aligned", as Pinocchio calls
//! it: at the frame's origin, in the world's orientation, which is what a
//! contact constraint `phi(q) = 0, J v = 0, J a + Jdot v = 0` needs.

use super::kinematics::placements;
use crate::data::Data;
use crate::error::{DynamicsError, Result};
use crate::model::Model;
use crate::spatial::small::cross3;
use crate::spatial::{Motion, Scalar, Se3};
use nalgebra::{DMatrix, Matrix3, Vector3};

/// Where a frame is and how it moves, in world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameKinematics<T> {
    pub position: Vector3<T>,
    pub rotation: Matrix3<T>,
    /// Linear velocity of the origin and angular velocity.
    pub velocity: Motion<T>,
    /// Classical (not spatial) linear acceleration of the origin, and
    /// angular acceleration; with `a = 0` it is the bias `Jdot v`.
    pub acceleration: Motion<T>,
}

fn check_frame<T: Scalar>(model: &Model<T>, frame: usize) -> Result<()> {
    if frame >= model.frames.len() {
        return Err(DynamicsError::UnknownFrame(format!("#{frame}")));
    }
    Ok(())
}

/// A frame's world placement from the joint placements in `data` (after
/// any of the kinematics or dynamics algorithms).
pub fn frame_placement<T: Scalar>(
    model: &Model<T>,
    data: &Data<T>,
    frame: usize,
) -> Result<Se3<T>> {
    check_frame(model, frame)?;
    let f = &model.frames[frame];
    Ok(match f.joint {
        Some(j) => data.o_m_i[j] * f.placement,
        None => f.placement,
    })
}

/// Updates `data.o_m_f` for every frame from the joint placements.
pub fn update_frame_placements<T: Scalar>(model: &Model<T>, data: &mut Data<T>) {
    for (k, f) in model.frames.iter().enumerate() {
        data.o_m_f[k] = match f.joint {
            Some(j) => data.o_m_i[j] * f.placement,
            None => f.placement,
        };
    }
}

/// A frame's kinematics from the last [`forward_kinematics_va`](super::forward_kinematics_va).
pub fn frame_kinematics<T: Scalar>(
    model: &Model<T>,
    data: &Data<T>,
    frame: usize,
) -> Result<FrameKinematics<T>> {
    let o_m_f = frame_placement(model, data, frame)?;
    let f = &model.frames[frame];
    let (vf, af) = match f.joint {
        Some(j) => (
            f.placement.act_inv_motion(&data.v[j]),
            f.placement.act_inv_motion(&data.a[j]),
        ),
        None => (Motion::zero(), Motion::zero()),
    };
    let r = o_m_f.rotation;
    let classical = af.linear + cross3(&vf.angular, &vf.linear);
    Ok(FrameKinematics {
        position: o_m_f.translation,
        rotation: r,
        velocity: Motion::new(r * vf.linear, r * vf.angular),
        acceleration: Motion::new(r * classical, r * af.angular),
    })
}

/// The frame's 6 x nv Jacobian (local world aligned) at `q`, in `data.jacobian`.
pub fn frame_jacobian<'d, T: Scalar>(
    model: &Model<T>,
    data: &'d mut Data<T>,
    q: &[T],
    frame: usize,
) -> Result<&'d DMatrix<T>> {
    model.check_q(q)?;
    check_frame(model, frame)?;
    placements(model, data, q);
    let p = frame_placement(model, data, frame)?.translation;
    data.jacobian.fill(T::zero());
    let mut joint = model.frames[frame].joint;
    while let Some(k) = joint {
        let jk = &model.joints[k];
        for c in 0..jk.kind.nv() {
            let o_s = jk.kind.subspace_column_through(c, &data.o_m_i[k]);
            let lin = o_s.linear + cross3(&o_s.angular, &p);
            let col = jk.idx_v + c;
            for r in 0..3 {
                data.jacobian[(r, col)] = lin[r];
                data.jacobian[(r + 3, col)] = o_s.angular[r];
            }
        }
        joint = jk.parent;
    }
    Ok(&data.jacobian)
}
