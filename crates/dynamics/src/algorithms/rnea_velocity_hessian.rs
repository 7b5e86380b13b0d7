//! The Hessian in `v` of `mu . RNEA(q, v, a)`, in closed form.
//!
//! Inverse dynamics is quadratic in `v`, so that Hessian depends on `q` and
//! `mu` only, and it is what a planner's Hessian of the Lagrangian needs
//! for the velocity block of every dynamics row. Differences of
//! [`rnea_derivatives`](super::rnea_derivatives) along each `e_k` give it
//! too, exactly, but at the cost of `nv` derivative passes; here it is one
//! pass over the bodies with a few products per pair of columns on a path.
//!
//! In world coordinates (the derivative pass's), with `s_c` the motion
//! subspace columns, `V_i` body `i`'s velocity, `sigma_i` its joint's share
//! of it and `I_i` its inertia, the torques are paired with `mu` as
//! `mu . tau = sum_i W_i . F_i`, where `W_i = sum_{c on the path to i} mu_c
//! s_c` is the body's velocity were the joints moving at `mu`, and
//! `F_i = I_i A_i + V_i x* I_i V_i`. The parts of that sum quadratic in `v`
//! are
//!
//! * `sum_j Z_j . (V_j x sigma_j)`, from the accelerations `A_i` (their
//!   velocity product terms summed down the path), with `Z_j = sum_{i in
//!   j's subtree} I_i W_i`;
//! * `sum_i (W_i x V_i) . (I_i V_i)`, from the bias forces, by `W . (V x*
//!   h) = (W x V) . h`.
//!
//! Both are bilinear in velocities that are linear in `v` (`V_i = sum s_a
//! v_a` over the path, `sigma_j` over the joint's own columns), so their
//! Hessians are sums over pairs of columns: `(s_a x s_b) . Z_j` for `a` on
//! the path above joint `j` and `b` one of `j`'s columns (both orders), and
//! `(W_i x s_a) . (I_i s_b) + (W_i x s_b) . (I_i s_a)` for `a`, `b` on the
//! path to body `i`.

use super::kinematics::placements;
use crate::data::Data;
use crate::error::Result;
use crate::model::Model;
use crate::spatial::{Motion, Scalar};

/// `d2 (mu . RNEA(q, v, a)) / dv2` at `q` into `data.velocity_hessian`
/// (`nv x nv`, symmetric); the same for every `v`, `a`, gravity and
/// external force.
pub fn rnea_velocity_hessian<T: Scalar>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    mu: &[T],
) -> Result<()> {
    model.check_q(q)?;
    model.check_len("mu", mu, model.nv)?;
    placements(model, data, q);
    let d = &mut data.deriv;
    for (i, j) in model.joints.iter().enumerate() {
        let o = &data.o_m_i[i];
        let mut w = match j.parent {
            Some(p) => d.mu_velocity[p],
            None => Motion::zero(),
        };
        for c in 0..j.kind.nv() {
            let col = j.idx_v + c;
            d.s[col] = j.kind.subspace_column_through(c, o);
            w += d.s[col] * mu[col];
        }
        let inertia = o.act_inertia(&j.inertia);
        d.mu_momentum[i] = inertia.apply(&w);
        d.mu_velocity[i] = w;
        d.world_inertia[i] = inertia;
    }
    for (i, j) in model.joints.iter().enumerate().rev() {
        if let Some(p) = j.parent {
            let z = d.mu_momentum[i];
            d.mu_momentum[p] += z;
        }
    }
    let h = &mut data.velocity_hessian;
    h.fill(T::zero());
    for (i, j) in model.joints.iter().enumerate() {
        // The columns on the path to body i, its own joint's first.
        d.path.clear();
        let mut on_path = Some(i);
        while let Some(k) = on_path {
            let jk = &model.joints[k];
            d.path.extend(jk.idx_v..jk.idx_v + jk.kind.nv());
            on_path = jk.parent;
        }
        let (w, inertia) = (d.mu_velocity[i], &d.world_inertia[i]);
        for (k, &a) in d.path.iter().enumerate() {
            d.path_cross[k] = w.cross(&d.s[a]);
            d.path_momentum[k] = inertia.apply(&d.s[a]);
        }
        let n = d.path.len();
        for x in 0..n {
            for y in x..n {
                let value = d.path_cross[x].dot(&d.path_momentum[y])
                    + d.path_cross[y].dot(&d.path_momentum[x]);
                let (a, b) = (d.path[x], d.path[y]);
                h[(a, b)] += value;
                if a != b {
                    h[(b, a)] += value;
                }
            }
        }
        let own = j.kind.nv();
        let z = &d.mu_momentum[i];
        for &b in &d.path[..own] {
            for &a in &d.path[own..] {
                let value = d.s[a].cross(&d.s[b]).dot(z);
                h[(a, b)] += value;
                h[(b, a)] += value;
            }
        }
    }
    Ok(())
}
