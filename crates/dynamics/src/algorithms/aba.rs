//! The articulated-body algorithm for forward dynamics.

use super::kinematics::placements;
use crate::data::Data;
use crate::error::{DynamicsError, Result};
use crate::model::{JointKind, Model};
use crate::spatial::{Force, Motion, Scalar};
use nalgebra::{DVector, Matrix6, Vector6};

/// The accelerations `a = M^-1 (tau - h)` produced by joint torques `tau`.
pub fn aba<'d, T: Scalar>(
    model: &Model<T>,
    data: &'d mut Data<T>,
    q: &[T],
    v: &[T],
    tau: &[T],
) -> Result<&'d DVector<T>> {
    aba_impl(model, data, q, v, tau, None)
}

/// ABA with external forces `fext[i]` on body `i`, in joint `i`'s frame.
pub fn aba_with_forces<'d, T: Scalar>(
    model: &Model<T>,
    data: &'d mut Data<T>,
    q: &[T],
    v: &[T],
    tau: &[T],
    fext: &[Force<T>],
) -> Result<&'d DVector<T>> {
    if fext.len() != model.njoints() {
        return Err(DynamicsError::WrongSize {
            what: "fext",
            expected: model.njoints(),
            got: fext.len(),
        });
    }
    aba_impl(model, data, q, v, tau, Some(fext))
}

fn aba_impl<'d, T: Scalar>(
    model: &Model<T>,
    data: &'d mut Data<T>,
    q: &[T],
    v: &[T],
    tau: &[T],
    fext: Option<&[Force<T>]>,
) -> Result<&'d DVector<T>> {
    model.check_q(q)?;
    model.check_len("v", v, model.nv)?;
    model.check_len("tau", tau, model.nv)?;
    placements(model, data, q);

    // Pass 1: velocities, velocity-product accelerations, bias forces.
    for (i, j) in model.joints.iter().enumerate() {
        let vj = j.kind.velocity(&v[j.idx_v..]);
        let vp = j.parent.map_or(Motion::zero(), |p| data.v[p]);
        let vi = data.li_m_i[i].act_inv_motion(&vp) + vj;
        data.v[i] = vi;
        data.c[i] = vi.cross(&vj);
        data.ia[i] = j.inertia.matrix();
        let mut pa = vi.cross_force(&j.inertia.apply(&vi));
        if let Some(fe) = fext {
            pa -= fe[i];
        }
        data.pa[i] = pa.to_vector();
    }

    // Pass 2: articulated inertias and bias forces, leaves to root.
    for (i, j) in model.joints.iter().enumerate().rev() {
        let ia = data.ia[i];
        let pa = data.pa[i];
        let tau_j = &tau[j.idx_v..];
        let (u, d_inv, u_tau) = match j.kind.axis_motion() {
            Some(s) => {
                let s = s.to_vector();
                let u = ia * s;
                let d = s.dot(&u);
                let mut um = Matrix6::zeros();
                um.set_column(0, &u);
                let mut dm = Matrix6::zeros();
                dm[(0, 0)] = T::one() / d;
                let mut ut = Vector6::zeros();
                ut[0] = tau_j[0] - s.dot(&pa);
                (um, dm, ut)
            }
            None => {
                // A singular articulated inertia (a massless subtree) has no
                // forward dynamics: NaN says so rather than a silent zero.
                let nan = T::zero() / T::zero();
                let d_inv = ia
                    .try_inverse()
                    .unwrap_or_else(|| Matrix6::from_element(nan));
                let ut = Vector6::from_column_slice(&tau_j[..6]) - pa;
                (ia, d_inv, ut)
            }
        };
        data.u_cols[i] = u;
        data.d_inv[i] = d_inv;
        data.u_tau[i] = u_tau;
        if let Some(p) = j.parent {
            let c = data.c[i].to_vector();
            let (ia_a, pa_a) = match j.kind {
                JointKind::FreeFlyer => {
                    let ud = u * d_inv;
                    let ia_a = ia - ud * u.transpose();
                    (ia_a, pa + ia_a * c + ud * u_tau)
                }
                _ => {
                    let u0 = u.column(0);
                    let ia_a = ia - u0 * (u0.transpose() * d_inv[(0, 0)]);
                    (ia_a, pa + ia_a * c + u0 * (u_tau[0] * d_inv[(0, 0)]))
                }
            };
            data.ia[p] += data.li_m_i[i].act_inertia_matrix(&ia_a);
            let fp = data.li_m_i[i].act_force(&Force::from_vector(&pa_a));
            data.pa[p] += fp.to_vector();
        }
    }

    // Pass 3: accelerations, root to leaves.
    for (i, j) in model.joints.iter().enumerate() {
        let ap = j.parent.map_or(-model.gravity, |p| data.a[p]);
        let a_in = (data.li_m_i[i].act_inv_motion(&ap) + data.c[i]).to_vector();
        let u = &data.u_cols[i];
        let a_out = match j.kind {
            JointKind::FreeFlyer => {
                let qdd = data.d_inv[i] * (data.u_tau[i] - u.transpose() * a_in);
                data.ddq.as_mut_slice()[j.idx_v..j.idx_v + 6].copy_from_slice(qdd.as_slice());
                a_in + qdd
            }
            _ => {
                let qdd = (data.u_tau[i][0] - u.column(0).dot(&a_in)) * data.d_inv[i][(0, 0)];
                data.ddq[j.idx_v] = qdd;
                let s = j
                    .kind
                    .axis_motion()
                    .map(|m| m.to_vector())
                    .unwrap_or_else(Vector6::zeros);
                a_in + s * qdd
            }
        };
        data.a[i] = Motion::from_vector(&a_out);
    }
    Ok(&data.ddq)
}
