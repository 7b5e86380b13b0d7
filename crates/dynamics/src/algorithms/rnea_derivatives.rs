//! Analytical derivatives of inverse dynamics (after Carpentier and
//! Mansard, RSS 2018), in the world frame.
//!
//! With every quantity in world coordinates, a change of `q_k` moves the
//! subtree of joint `k` rigidly with the twist `S_k`, so most terms are
//! cross products with `S_k`; what does not move rigidly is the parent's
//! velocity `v_p` and acceleration `a_p`. With `u_k = S_k x v_p`,
//! `u'_k = S_k x v_J` (`v_J` the velocity of `k`'s own body; equal to `u_k`
//! for one-degree-of-freedom joints), `w_k = S_k x a_p`, the subtree's
//! composite inertia `Y`, force `F` and `B = sum (v x* I - I v x + (I v) bar)`,
//! the derivatives for a joint column `j` and a column `k` are
//!
//! * `j` in `k`'s subtree: `dtau_j/dq_k = S_j . (Y_j (u_k x v_p - w_k) - B_j u_k)`,
//!   `dtau_j/dv_k = S_j . (B_j S_k - Y_j (u_k + u'_k))`;
//! * `j` a strict ancestor: the same with `Y_k`, `B_k`, plus `S_k x* F_k`
//!   in the q derivative;
//! * `dtau/da = M`, `M_jk = S_j . Y_k S_k` for `j` an ancestor of `k`.
//!
//! Each pair costs a few dot products, so the whole is a small multiple of
//! one RNEA. The code is generic over the scalar like the rest of the
//! crate, so dual numbers differentiate it once more.

use super::kinematics::{placements, propagate_motion};
use crate::data::Data;
use crate::error::{DynamicsError, Result};
use crate::model::Model;
use crate::spatial::small::cross3;
use crate::spatial::{Force, Inertia, Motion, Scalar, skew};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// `B = [v x*] I - I [v x] + H(I v)` of one body, with `H(h) d = d x* h`,
/// from the body's inertia (mass `m`, centre `c`, rotational inertia
/// `I_c`, all in world coordinates) rather than its 6x6 matrix
/// `[[m 1, -m C], [m C, I_c - m C C]]` (`C = [c]x`): with `[v x] = [[W,
/// V], [0, W]]`, `[v x*] = [[W, 0], [V, W]]` (`W = [w]x`, `V = [v]x`) the
/// blocks are
///
/// * top left: `m (W - W) = 0`;
/// * top right: `-m (W C - C W) - m V - [h_l]x = -[m (w x c + v) + h_l]x`;
/// * bottom left: `[m (w x c + v) - h_l]x`;
/// * bottom right: `Y + Y^T - m (V C + C V) - [h_a]x`, `Y = W (I_c - m C C)`,
///   `V C + C V = c v^T + v c^T - 2 (v . c) 1`,
///
/// from `[a]x [b]x - [b]x [a]x = [a x b]x` and `[a]x [b]x = b a^T - (a . b) 1`.
/// For dual numbers the eleven 3x3 products of the 6x6 form's blocks were
/// a quarter of a pass of these derivatives (planar biped, nine-direction
/// duals: 99 us a pass with them, 76 us without).
fn b_matrix<T: Scalar>(v: &Motion<T>, inertia: &Inertia<T>, h: &Force<T>) -> Matrix6<T> {
    let (m, c, w, vl) = (inertia.mass, &inertia.com, &v.angular, &v.linear);
    let moved = (cross3(w, c) + vl) * m;
    let (vc, cc) = (vl.dot(c), c.dot(c));
    // I_c - m C C = I_c - m (c c^T - |c|^2 1).
    let about_origin = Matrix3::from_fn(|r, k| {
        let diagonal = if r == k { m * cc } else { T::zero() };
        inertia.rotational[(r, k)] - m * c[r] * c[k] + diagonal
    });
    let y = Matrix3::from_fn(|r, k| {
        let col = Vector3::new(
            about_origin[(0, k)],
            about_origin[(1, k)],
            about_origin[(2, k)],
        );
        cross3(w, &col)[r]
    });
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&-skew(&(moved + h.linear)));
    out.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&skew(&(moved - h.linear)));
    let ha = skew(&h.angular);
    out.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&Matrix3::from_fn(|r, k| {
            let diagonal = if r == k { vc + vc } else { T::zero() };
            y[(r, k)] + y[(k, r)] - m * (c[r] * vl[k] + vl[r] * c[k] - diagonal) - ha[(r, k)]
        }));
    out
}

/// `m x` and `m^T x` written out: nalgebra's generic matrix-vector product
/// goes through column updates that, for dual numbers (the Hessians of the
/// planner differentiate this pass once more), were a quarter of the
/// planner's Hessian time (measured with perf).
#[inline]
fn mul6<T: Scalar>(m: &Matrix6<T>, x: &Vector6<T>) -> Vector6<T> {
    Vector6::from_fn(|r, _| {
        let mut acc = m[(r, 0)] * x[0];
        for c in 1..6 {
            acc += m[(r, c)] * x[c];
        }
        acc
    })
}

#[inline]
fn mul6t<T: Scalar>(m: &Matrix6<T>, x: &Vector6<T>) -> Vector6<T> {
    Vector6::from_fn(|c, _| {
        let mut acc = m[(0, c)] * x[0];
        for r in 1..6 {
            acc += m[(r, c)] * x[r];
        }
        acc
    })
}

/// The derivatives of `tau = RNEA(q, v, a, fext)` into `data.dtau_dq`
/// (tangent space), `data.dtau_dv` and `data.dtau_da` (= M); `fext[i]` is
/// a force on body `i` fixed in joint `i`'s frame.
pub fn rnea_derivatives<T: Scalar>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    v: &[T],
    a: &[T],
    fext: Option<&[Force<T>]>,
) -> Result<()> {
    model.check_q(q)?;
    model.check_len("v", v, model.nv)?;
    model.check_len("a", a, model.nv)?;
    if let Some(fe) = fext
        && fe.len() != model.njoints()
    {
        return Err(DynamicsError::WrongSize {
            what: "fext",
            expected: model.njoints(),
            got: fe.len(),
        });
    }
    placements(model, data, q);
    propagate_motion(model, data, Some(v), Some(a), -model.gravity);

    // World-frame body quantities and their subtree sums.
    let d = &mut data.deriv;
    for (i, j) in model.joints.iter().enumerate() {
        let o = &data.o_m_i[i];
        let ov = o.act_motion(&data.v[i]);
        let oa = o.act_motion(&data.a[i]);
        let oi = o.act_inertia(&j.inertia);
        let h = oi.apply(&ov);
        let mut f = oi.apply(&oa) + ov.cross_force(&h);
        if let Some(fe) = fext {
            f -= o.act_force(&fe[i]);
        }
        d.ov[i] = ov;
        d.oa[i] = oa;
        d.y[i] = oi.matrix();
        d.b[i] = b_matrix(&ov, &oi, &h);
        d.f[i] = f;
        for c in 0..j.kind.nv() {
            d.s[j.idx_v + c] = j.kind.subspace_column_through(c, o);
        }
    }
    for (i, j) in model.joints.iter().enumerate().rev() {
        if let Some(p) = j.parent {
            // A parent comes before its children: add in place, without
            // copying the 6x6 matrices (for dual numbers, kilobytes each).
            let add = |m: &mut [Matrix6<T>]| {
                let (parents, rest) = m.split_at_mut(i);
                parents[p] += &rest[0];
            };
            add(&mut d.y);
            add(&mut d.b);
            let fi = d.f[i];
            d.f[p] += fi;
        }
    }
    // Per column j: Y_j S_j and B_j^T S_j of its own joint's subtree.
    for (i, j) in model.joints.iter().enumerate() {
        for c in 0..j.kind.nv() {
            let col = j.idx_v + c;
            let s = d.s[col].to_vector();
            d.ys[col] = mul6(&d.y[i], &s);
            d.bts[col] = mul6t(&d.b[i], &s);
        }
    }
    data.tau_from_derivatives(model);

    let d = &data.deriv;
    let (dq, dv, da) = (&mut data.dtau_dq, &mut data.dtau_dv, &mut data.dtau_da);
    dq.fill(T::zero());
    dv.fill(T::zero());
    da.fill(T::zero());
    for (jk, joint_k) in model.joints.iter().enumerate() {
        let (vp, ap) = match joint_k.parent {
            Some(p) => (d.ov[p], d.oa[p]),
            None => (Motion::zero(), -model.gravity),
        };
        let end = d.subtree_end[jk];
        for ck in 0..joint_k.kind.nv() {
            let k = joint_k.idx_v + ck;
            let sk = d.s[k];
            let u = sk.cross(&vp);
            let u2 = sk.cross(&d.ov[jk]);
            let w = sk.cross(&ap);
            let g = (u.cross(&vp) - w).to_vector();
            let uu = (u + u2).to_vector();
            let (uv, skv) = (u.to_vector(), sk.to_vector());
            // Columns j in k's subtree (its own joint included).
            for ji in jk..end {
                let jj = &model.joints[ji];
                for cj in 0..jj.kind.nv() {
                    let col = jj.idx_v + cj;
                    let (ys, bts) = (&d.ys[col], &d.bts[col]);
                    dq[(col, k)] = ys.dot(&g) - bts.dot(&uv);
                    dv[(col, k)] = bts.dot(&skv) - ys.dot(&uu);
                }
            }
            // Strict ancestors of k's joint.
            let phi =
                sk.cross_force(&d.f[jk]).to_vector() + mul6(&d.y[jk], &g) - mul6(&d.b[jk], &uv);
            let psi = mul6(&d.b[jk], &skv) - mul6(&d.y[jk], &uu);
            let ysk = d.ys[k];
            for ci in 0..joint_k.kind.nv() {
                let col = joint_k.idx_v + ci;
                da[(col, k)] = d.s[col].to_vector().dot(&ysk);
            }
            let mut anc = joint_k.parent;
            while let Some(ai) = anc {
                let ja = &model.joints[ai];
                for ca in 0..ja.kind.nv() {
                    let col = ja.idx_v + ca;
                    let sj: Vector6<T> = d.s[col].to_vector();
                    dq[(col, k)] = sj.dot(&phi);
                    dv[(col, k)] = sj.dot(&psi);
                    let m = sj.dot(&ysk);
                    da[(col, k)] = m;
                    da[(k, col)] = m;
                }
                anc = ja.parent;
            }
        }
    }
    Ok(())
}

impl<T: Scalar> Data<T> {
    /// `tau_j = S_j . F_j`, a by-product of the derivative pass.
    fn tau_from_derivatives(&mut self, model: &Model<T>) {
        for (i, j) in model.joints.iter().enumerate() {
            for c in 0..j.kind.nv() {
                let col = j.idx_v + c;
                self.tau[col] = self.deriv.s[col].dot(&self.deriv.f[i]);
            }
        }
    }
}
