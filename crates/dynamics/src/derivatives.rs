//! Exact first derivatives by forward-mode automatic differentiation
//! (frame kinematics, and a cross-check of the analytical RNEA derivatives).
//!
//! The algorithms are generic over the scalar, so running them on dual
//! numbers (`num_dual::Dual64`) along one tangent direction at a time gives
//! one exact column of a Jacobian: no finite-difference step, no truncation
//! error. The same holds one order up: running them on hyper-dual or
//! `Dual2` numbers gives exact second derivatives (the planner's Hessians).
//!
//! Derivatives with respect to `q` are taken in the tangent space (`nv`
//! columns): for a free flyer, column `k` is the derivative along
//! `q (+) t e_k`, the body-frame perturbation of Pinocchio's `integrate`.

use crate::algorithms::{crba, forward_kinematics_va, frame_kinematics, rnea_with_forces};
use crate::data::Data;
use crate::error::Result;
use crate::model::{JointKind, Model};
use crate::spatial::{Force, Scalar};
use nalgebra::{DMatrix, Vector3};
use num_dual::Dual64;

/// The workspace of the derivative algorithms: the model cast to dual
/// numbers once, its data, dual copies of the arguments and the results.
#[derive(Clone, Debug)]
pub struct DerivativeData {
    model: Model<Dual64>,
    data: Data<Dual64>,
    q: Vec<Dual64>,
    v: Vec<Dual64>,
    a: Vec<Dual64>,
    fext: Vec<Force<Dual64>>,
    plain: Data<f64>,
    /// d tau / d q (tangent space), d tau / d v, d tau / d a (= M).
    pub dtau_dq: DMatrix<f64>,
    pub dtau_dv: DMatrix<f64>,
    pub dtau_da: DMatrix<f64>,
    /// Frame derivatives: rows 0-2 linear, 3-5 angular (world aligned);
    /// position rows only 0-2 are meaningful.
    pub dpos_dq: DMatrix<f64>,
    pub dvel_dq: DMatrix<f64>,
    pub dvel_dv: DMatrix<f64>,
    pub dacc_dq: DMatrix<f64>,
    pub dacc_dv: DMatrix<f64>,
    pub dacc_da: DMatrix<f64>,
}

impl DerivativeData {
    pub fn new(model: &Model) -> Self {
        let dual = model.cast::<Dual64>();
        let data = Data::new(&dual);
        let nv = model.nv;
        let m6 = || DMatrix::zeros(6, nv);
        Self {
            data,
            q: vec![Dual64::from(0.0); model.nq],
            v: vec![Dual64::from(0.0); nv],
            a: vec![Dual64::from(0.0); nv],
            fext: vec![Force::zero(); model.njoints()],
            plain: Data::new(model),
            model: dual,
            dtau_dq: DMatrix::zeros(nv, nv),
            dtau_dv: DMatrix::zeros(nv, nv),
            dtau_da: DMatrix::zeros(nv, nv),
            dpos_dq: m6(),
            dvel_dq: m6(),
            dvel_dv: m6(),
            dacc_dq: m6(),
            dacc_dv: m6(),
            dacc_da: m6(),
        }
    }
}

fn load(dst: &mut [Dual64], src: &[f64]) {
    for (d, s) in dst.iter_mut().zip(src) {
        *d = Dual64::from(*s);
    }
}

/// Writes into `out` the configuration `q` moving along tangent direction
/// `k` at unit rate, as dual numbers.
pub fn tangent_direction<T: Scalar>(model: &Model<T>, q: &[f64], k: usize, out: &mut [Dual64]) {
    load(out, q);
    for j in &model.joints {
        if k < j.idx_v || k >= j.idx_v + j.kind.nv() {
            continue;
        }
        let c = k - j.idx_v;
        match j.kind {
            JointKind::FreeFlyer => {
                let s = j.idx_q;
                let (x, y, z, w) = (q[s + 3], q[s + 4], q[s + 5], q[s + 6]);
                if c < 3 {
                    let r = crate::model::quaternion_matrix(x, y, z, w);
                    for i in 0..3 {
                        out[s + i].eps = r[(i, c)];
                    }
                } else {
                    // d quat = quat * (e/2, 0): the body-frame rotation rate.
                    let mut e = Vector3::zeros();
                    e[c - 3] = 0.5;
                    let qv = Vector3::new(x, y, z);
                    let dv = e * w + qv.cross(&e);
                    for i in 0..3 {
                        out[s + 3 + i].eps = dv[i];
                    }
                    out[s + 6].eps = -qv.dot(&e);
                }
            }
            _ => out[j.idx_q].eps = 1.0,
        }
    }
}

fn check(model: &Model, q: &[f64], v: &[f64], a: &[f64]) -> Result<()> {
    model.check_q(q)?;
    model.check_len("v", v, model.nv)?;
    model.check_len("a", a, model.nv)
}

/// The derivatives of inverse dynamics (with optional external forces, in
/// each joint's frame) into `dtau_dq`, `dtau_dv` and `dtau_da`, by dual
/// numbers: a cross-check of the analytical
/// [`rnea_derivatives`](crate::rnea_derivatives).
pub fn rnea_derivatives_ad(
    model: &Model,
    dd: &mut DerivativeData,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    fext: Option<&[Force<f64>]>,
) -> Result<()> {
    check(model, q, v, a)?;
    for (d, f) in dd.fext.iter_mut().enumerate() {
        *f = match fext {
            Some(fe) => Force::new(
                fe[d].linear.map(Dual64::from),
                fe[d].angular.map(Dual64::from),
            ),
            None => Force::zero(),
        };
    }
    load(&mut dd.v, v);
    load(&mut dd.a, a);
    for k in 0..model.nv {
        tangent_direction(&dd.model, q, k, &mut dd.q);
        let tau = rnea_with_forces(&dd.model, &mut dd.data, &dd.q, &dd.v, &dd.a, &dd.fext)?;
        for (r, t) in tau.iter().enumerate() {
            dd.dtau_dq[(r, k)] = t.eps;
        }
    }
    load(&mut dd.q, q);
    for k in 0..model.nv {
        dd.v[k].eps = 1.0;
        let tau = rnea_with_forces(&dd.model, &mut dd.data, &dd.q, &dd.v, &dd.a, &dd.fext)?;
        for (r, t) in tau.iter().enumerate() {
            dd.dtau_dv[(r, k)] = t.eps;
        }
        dd.v[k].eps = 0.0;
    }
    dd.dtau_da.copy_from(crba(model, &mut dd.plain, q)?);
    Ok(())
}

/// The derivatives of a frame's position, velocity and classical
/// acceleration (world aligned) with respect to q, v and a.
pub fn frame_derivatives(
    model: &Model,
    dd: &mut DerivativeData,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    frame: usize,
) -> Result<()> {
    check(model, q, v, a)?;
    load(&mut dd.v, v);
    load(&mut dd.a, a);
    let fill = |m: &mut DMatrix<f64>, k: usize, lin: &Vector3<Dual64>, ang: &Vector3<Dual64>| {
        for r in 0..3 {
            m[(r, k)] = lin[r].eps;
            m[(r + 3, k)] = ang[r].eps;
        }
    };
    for k in 0..model.nv {
        tangent_direction(&dd.model, q, k, &mut dd.q);
        forward_kinematics_va(&dd.model, &mut dd.data, &dd.q, &dd.v, &dd.a)?;
        let fk = frame_kinematics(&dd.model, &dd.data, frame)?;
        fill(&mut dd.dpos_dq, k, &fk.position, &Vector3::zeros());
        fill(
            &mut dd.dvel_dq,
            k,
            &fk.velocity.linear,
            &fk.velocity.angular,
        );
        fill(
            &mut dd.dacc_dq,
            k,
            &fk.acceleration.linear,
            &fk.acceleration.angular,
        );
    }
    load(&mut dd.q, q);
    for k in 0..model.nv {
        dd.v[k].eps = 1.0;
        forward_kinematics_va(&dd.model, &mut dd.data, &dd.q, &dd.v, &dd.a)?;
        let fk = frame_kinematics(&dd.model, &dd.data, frame)?;
        fill(
            &mut dd.dvel_dv,
            k,
            &fk.velocity.linear,
            &fk.velocity.angular,
        );
        fill(
            &mut dd.dacc_dv,
            k,
            &fk.acceleration.linear,
            &fk.acceleration.angular,
        );
        dd.v[k].eps = 0.0;
    }
    for k in 0..model.nv {
        dd.a[k].eps = 1.0;
        forward_kinematics_va(&dd.model, &mut dd.data, &dd.q, &dd.v, &dd.a)?;
        let fk = frame_kinematics(&dd.model, &dd.data, frame)?;
        fill(
            &mut dd.dacc_da,
            k,
            &fk.acceleration.linear,
            &fk.acceleration.angular,
        );
        dd.a[k].eps = 0.0;
    }
    Ok(())
}
