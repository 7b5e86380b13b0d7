//! Forward kinematics: joint placements, and optionally body velocities and
//! accelerations.

use crate::data::Data;
use crate::error::Result;
use crate::model::Model;
use crate::spatial::{Motion, Scalar};

/// Updates `li_m_i` and `o_m_i` of every joint for configuration `q`.
pub fn forward_kinematics<T: Scalar>(model: &Model<T>, data: &mut Data<T>, q: &[T]) -> Result<()> {
    model.check_q(q)?;
    placements(model, data, q);
    Ok(())
}

/// Placements, plus body velocities and accelerations (no gravity) in each
/// joint's frame.
pub fn forward_kinematics_va<T: Scalar>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    v: &[T],
    a: &[T],
) -> Result<()> {
    model.check_q(q)?;
    model.check_len("v", v, model.nv)?;
    model.check_len("a", a, model.nv)?;
    placements(model, data, q);
    propagate_motion(model, data, Some(v), Some(a), Motion::zero());
    Ok(())
}

pub(crate) fn placements<T: Scalar>(model: &Model<T>, data: &mut Data<T>, q: &[T]) {
    for (i, j) in model.joints.iter().enumerate() {
        let m = j.kind.placed_transform(&j.placement, &q[j.idx_q..]);
        data.li_m_i[i] = m;
        data.o_m_i[i] = match j.parent {
            Some(p) => data.o_m_i[p] * m,
            None => m,
        };
    }
}

/// Velocities and accelerations down the tree (`None`: zero), the world moving with
/// acceleration `a_world` (minus gravity for the dynamics algorithms).
pub(crate) fn propagate_motion<T: Scalar>(
    model: &Model<T>,
    data: &mut Data<T>,
    v: Option<&[T]>,
    a: Option<&[T]>,
    a_world: Motion<T>,
) {
    for (i, j) in model.joints.iter().enumerate() {
        let vj = v.map_or(Motion::zero(), |v| j.kind.velocity(&v[j.idx_v..]));
        let aj = a.map_or(Motion::zero(), |a| j.kind.velocity(&a[j.idx_v..]));
        let m = &data.li_m_i[i];
        let (vp, ap) = match j.parent {
            Some(p) => (data.v[p], data.a[p]),
            None => (Motion::zero(), a_world),
        };
        let vi = m.act_inv_motion(&vp) + vj;
        data.v[i] = vi;
        data.a[i] = m.act_inv_motion(&ap) + aj + vi.cross(&vj);
    }
}
