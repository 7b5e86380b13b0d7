//! Recursive Newton-Euler inverse dynamics.

use super::kinematics::{placements, propagate_motion};
use crate::data::Data;
use crate::error::Result;
use crate::model::Model;
use crate::spatial::{Force, Scalar};
use nalgebra::DVector;

/// `tau = M(q) a + h(q, v)`: the torques that produce acceleration `a`.
pub fn rnea<'d, T: Scalar>(
    model: &Model<T>,
    data: &'d mut Data<T>,
    q: &[T],
    v: &[T],
    a: &[T],
) -> Result<&'d DVector<T>> {
    model.check_len("v", v, model.nv)?;
    model.check_len("a", a, model.nv)?;
    rnea_impl(model, data, q, Some(v), Some(a), None)
}

/// RNEA with external forces `fext[i]` acting on body `i`, expressed in
/// joint `i`'s frame: `tau = M a + h - sum J_i^T fext_i`.
pub fn rnea_with_forces<'d, T: Scalar>(
    model: &Model<T>,
    data: &'d mut Data<T>,
    q: &[T],
    v: &[T],
    a: &[T],
    fext: &[Force<T>],
) -> Result<&'d DVector<T>> {
    if fext.len() != model.njoints() {
        return Err(crate::DynamicsError::WrongSize {
            what: "fext",
            expected: model.njoints(),
            got: fext.len(),
        });
    }
    model.check_len("v", v, model.nv)?;
    model.check_len("a", a, model.nv)?;
    rnea_impl(model, data, q, Some(v), Some(a), Some(fext))
}

/// The nonlinear effects `h(q, v)` (Coriolis, centrifugal and gravity).
pub fn nonlinear_effects<'d, T: Scalar>(
    model: &Model<T>,
    data: &'d mut Data<T>,
    q: &[T],
    v: &[T],
) -> Result<&'d DVector<T>> {
    model.check_len("v", v, model.nv)?;
    rnea_impl(model, data, q, Some(v), None, None)
}

/// The generalised gravity `g(q)`.
pub fn gravity_torques<'d, T: Scalar>(
    model: &Model<T>,
    data: &'d mut Data<T>,
    q: &[T],
) -> Result<&'d DVector<T>> {
    rnea_impl(model, data, q, None, None, None)
}

fn rnea_impl<'d, T: Scalar>(
    model: &Model<T>,
    data: &'d mut Data<T>,
    q: &[T],
    v: Option<&[T]>,
    a: Option<&[T]>,
    fext: Option<&[Force<T>]>,
) -> Result<&'d DVector<T>> {
    model.check_q(q)?;
    placements(model, data, q);
    propagate_motion(model, data, v, a, -model.gravity);
    for (i, j) in model.joints.iter().enumerate() {
        let vi = data.v[i];
        let inertia = &j.inertia;
        let mut f = inertia.apply(&data.a[i]) + vi.cross_force(&inertia.apply(&vi));
        if let Some(fe) = fext {
            f -= fe[i];
        }
        data.f[i] = f;
    }
    for (i, j) in model.joints.iter().enumerate().rev() {
        let f = data.f[i];
        j.kind.project(
            &f,
            &mut data.tau.as_mut_slice()[j.idx_v..j.idx_v + j.kind.nv()],
        );
        if let Some(p) = j.parent {
            let fp = data.li_m_i[i].act_force(&f);
            data.f[p] += fp;
        }
    }
    Ok(&data.tau)
}
