//! Kinematics of a point fixed on a body (a contact frame's origin) and
//! their exact first derivatives, in closed form.
//!
//! With `S_j` a joint's world-frame twist, `w_j` its angular part and
//! `J_j = v_j + w_j x p` the point Jacobian's column, the derivative of a
//! column with respect to another coordinate is
//! `T[j][k] = dJ_j/dq_k = w_a x J_b` with `a` the ancestor and `b` the
//! descendant of the two (the support of a body is a chain, so any two of
//! its joints are ordered). Velocity, acceleration and all their
//! derivatives are sums over `T`:
//!
//! * `pdot = J v`, `d pdot/dq_m = sum_j T[j][m] v_j`;
//! * `pddot = J a + sum_jk T[j][k] v_j v_k`, `d pddot/dv_m = 2 sum_k T[m][k] v_k`,
//!   `d pddot/dq_m = sum_j T[j][m] a_j + sum_jk dT[j][k]/dq_m v_j v_k`,
//!   where `dT[j][k]/dq_m = [m <= a] (w_m x w_a) x J_b + w_a x T[b][m]`;
//! * the generalised force of a world-fixed force `f` at the point is
//!   `J^T f`, with `d(J^T f)_j/dq_m = T[j][m] . f`.
//!
//! Restricted to chains of one-degree-of-freedom joints (a fixed or planar
//! root), where coordinates commute; that is what the planner uses. Being
//! generic over the scalar, dual numbers differentiate it once more.

use crate::data::Data;
use crate::error::{DynamicsError, Result};
use crate::model::{JointKind, Model};
use crate::spatial::Scalar;
use crate::spatial::small::cross3;
use nalgebra::{DMatrix, Vector3};

/// A point's kinematics and derivatives, plus the workspace that makes
/// them; built once per (model, frame).
#[derive(Clone, Debug)]
pub struct PointKinematics<T> {
    pub frame: usize,
    pub position: Vector3<T>,
    pub velocity: Vector3<T>,
    pub acceleration: Vector3<T>,
    /// 3 x nv: d position/dq = d velocity/dv = d acceleration/da.
    pub jacobian: DMatrix<T>,
    pub dvel_dq: DMatrix<T>,
    pub dacc_dq: DMatrix<T>,
    pub dacc_dv: DMatrix<T>,
    /// Velocity indices of the support, root first.
    chain: Vec<usize>,
    chain_joint: Vec<usize>,
    lin: Vec<Vector3<T>>,
    ang: Vec<Vector3<T>>,
    /// `T[j][k]`, row-major over chain positions.
    t: Vec<Vector3<T>>,
    /// Workspace of [`point_kinematics`]: its sums `omega` and `u`.
    omega: Vec<Vector3<T>>,
    u: Vec<Vector3<T>>,
}

impl<T: Scalar> PointKinematics<T> {
    pub fn new(model: &Model<T>, frame: usize) -> Result<Self> {
        let f = model
            .frames
            .get(frame)
            .ok_or_else(|| DynamicsError::UnknownFrame(format!("#{frame}")))?;
        let mut chain = Vec::new();
        let mut chain_joint = Vec::new();
        let mut joint = f.joint;
        while let Some(j) = joint {
            let jj = &model.joints[j];
            if let JointKind::FreeFlyer = jj.kind {
                return Err(DynamicsError::UnsupportedJoint {
                    joint: jj.name.clone(),
                    kind: "free_flyer (point derivatives need one-DoF joints)".into(),
                });
            }
            chain.push(jj.idx_v);
            chain_joint.push(j);
            joint = jj.parent;
        }
        chain.reverse();
        chain_joint.reverse();
        let l = chain.len();
        let m = || DMatrix::zeros(3, model.nv);
        Ok(Self {
            frame,
            position: Vector3::zeros(),
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
            jacobian: m(),
            dvel_dq: m(),
            dacc_dq: m(),
            dacc_dv: m(),
            chain,
            chain_joint,
            lin: vec![Vector3::zeros(); l],
            ang: vec![Vector3::zeros(); l],
            t: vec![Vector3::zeros(); l * l],
            omega: vec![Vector3::zeros(); l],
            u: vec![Vector3::zeros(); l],
        })
    }

    /// Velocity indices the point depends on, root first.
    pub fn support(&self) -> &[usize] {
        &self.chain
    }

    /// Adds `scale * d(J^T f)/dq` into the nv x nv matrix `out`, for a
    /// force `f` fixed in the world and applied at the point.
    pub fn add_jt_force_derivative(&self, f: &Vector3<T>, scale: T, out: &mut DMatrix<T>) {
        let l = self.chain.len();
        for j in 0..l {
            for m in 0..l {
                let d = self.t[j * l + m].dot(f) * scale;
                out[(self.chain[j], self.chain[m])] += d;
            }
        }
    }

    /// `T[j][k]` for chain positions `j`, `k`.
    #[inline]
    fn tt(&self, j: usize, k: usize) -> Vector3<T> {
        self.t[j * self.chain.len() + k]
    }
}

/// Updates the first-order part of `pk`: its position, Jacobian and the
/// products `T` that [`PointKinematics::add_jt_force_derivative`] needs
/// (O(chain^2)); the joint placements in `data` must be those of the
/// current `q`. What the dynamics rows need; the velocity, acceleration
/// and their derivatives ([`point_kinematics`], O(chain^2)) only the
/// contact rows.
pub fn point_jacobian<T: Scalar>(
    model: &Model<T>,
    data: &Data<T>,
    pk: &mut PointKinematics<T>,
) -> Result<()> {
    let p = super::frame_placement(model, data, pk.frame)?.translation;
    let l = pk.chain.len();
    for c in 0..l {
        let jj = &model.joints[pk.chain_joint[c]];
        let o_s = jj
            .kind
            .subspace_column_through(0, &data.o_m_i[pk.chain_joint[c]]);
        pk.ang[c] = o_s.angular;
        pk.lin[c] = o_s.linear + cross3(&o_s.angular, &p);
    }
    for j in 0..l {
        for k in 0..l {
            let (lo, hi) = if j <= k { (j, k) } else { (k, j) };
            pk.t[j * l + k] = cross3(&pk.ang[lo], &pk.lin[hi]);
        }
    }
    pk.position = p;
    pk.jacobian.fill(T::zero());
    for m in 0..l {
        for r in 0..3 {
            pk.jacobian[(r, pk.chain[m])] = pk.lin[m][r];
        }
    }
    Ok(())
}

/// Updates `pk` at velocity `v` and acceleration `a`; the joint placements
/// in `data` must be those of the current `q` (after any kinematics or
/// dynamics algorithm).
pub fn point_kinematics<T: Scalar>(
    model: &Model<T>,
    data: &Data<T>,
    pk: &mut PointKinematics<T>,
    v: &[T],
    a: &[T],
) -> Result<()> {
    model.check_len("v", v, model.nv)?;
    model.check_len("a", a, model.nv)?;
    point_jacobian(model, data, pk)?;
    let l = pk.chain.len();
    let vc = |c: usize| v[pk.chain[c]];
    let ac = |c: usize| a[pk.chain[c]];
    pk.velocity = Vector3::zeros();
    pk.acceleration = Vector3::zeros();
    for c in 0..l {
        pk.velocity += pk.lin[c] * vc(c);
        pk.acceleration += pk.lin[c] * ac(c);
        for d in 0..l {
            pk.acceleration += pk.tt(c, d) * (vc(c) * vc(d));
        }
    }
    for m in [&mut pk.dvel_dq, &mut pk.dacc_dq, &mut pk.dacc_dv] {
        m.fill(T::zero());
    }
    let two: T = crate::spatial::cst(2.0);
    // The velocity-squared part of d pddot/dq_m, sum over pairs (a <= b) of
    // the pair's weight (2 off the diagonal) times v_a v_b dT[a][b]/dq_m,
    // split by the module's formula into two sums that factor:
    //   sum_b omega_b x T[b][m], omega_b = v_b (v_b w_b + 2 sum_{a<b} v_a w_a),
    //   sum_{a>=m} (w_m x w_a) x u_a, u_a = v_a (v_a J_a + 2 sum_{b>a} v_b J_b),
    // O(chain^2) instead of the pairs' O(chain^3).
    let mut prefix = Vector3::zeros();
    for b in 0..l {
        pk.omega[b] = (pk.ang[b] * vc(b) + prefix * two) * vc(b);
        prefix += pk.ang[b] * vc(b);
    }
    let mut suffix = Vector3::zeros();
    for a in (0..l).rev() {
        pk.u[a] = (pk.lin[a] * vc(a) + suffix * two) * vc(a);
        suffix += pk.lin[a] * vc(a);
    }
    for m in 0..l {
        let col = pk.chain[m];
        let mut dv_q = Vector3::zeros();
        let mut da_v = Vector3::zeros();
        let mut da_q = Vector3::zeros();
        for c in 0..l {
            dv_q += pk.tt(c, m) * vc(c);
            da_v += pk.tt(m, c) * (vc(c) * two);
            da_q += pk.tt(c, m) * ac(c) + cross3(&pk.omega[c], &pk.tt(c, m));
        }
        for a in m..l {
            da_q += cross3(&cross3(&pk.ang[m], &pk.ang[a]), &pk.u[a]);
        }
        for r in 0..3 {
            pk.dvel_dq[(r, col)] = dv_q[r];
            pk.dacc_dv[(r, col)] = da_v[r];
            pk.dacc_dq[(r, col)] = da_q[r];
        }
    }
    Ok(())
}
