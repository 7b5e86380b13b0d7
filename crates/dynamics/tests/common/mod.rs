//! Shared helpers of the dynamics tests: the reference biped and random states.
#![allow(dead_code)]

use dynamics::{Model, RootJoint, build_model};
use nalgebra::DVector;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

pub const BIPED: &str = include_str!("../../../../models/biped.urdf");

/// The hip roll and yaw joints locked at zero: the paper's planar model.
pub fn planar_locks() -> Vec<(String, f64)> {
    [
        "left_hip_roll",
        "left_hip_yaw",
        "right_hip_roll",
        "right_hip_yaw",
    ]
    .iter()
    .map(|n| (n.to_string(), 0.0))
    .collect()
}

pub fn planar_biped() -> Model {
    build_model(BIPED, RootJoint::Planar, &planar_locks()).unwrap()
}

pub fn free_biped() -> Model {
    build_model(BIPED, RootJoint::FreeFlyer, &[]).unwrap()
}

pub fn rng(seed: u64) -> StdRng {
    StdRng::seed_from_u64(seed)
}

/// A random configuration inside the joint limits (unit quaternion for a
/// free flyer).
pub fn random_q(model: &Model, rng: &mut StdRng) -> DVector<f64> {
    let mut q = DVector::zeros(model.nq);
    for j in &model.joints {
        match j.kind {
            dynamics::JointKind::FreeFlyer => {
                for k in 0..3 {
                    q[j.idx_q + k] = rng.random_range(-1.0..1.0);
                }
                let quat: Vec<f64> = (0..4).map(|_| rng.random_range(-1.0..1.0)).collect();
                let n = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
                for k in 0..4 {
                    q[j.idx_q + 3 + k] = quat[k] / n;
                }
            }
            _ => {
                let lo = model.lower_position_limit[j.idx_q].max(-1.0);
                let hi = model.upper_position_limit[j.idx_q].min(1.0);
                q[j.idx_q] = rng.random_range(lo..hi);
            }
        }
    }
    q
}

pub fn random_vec(n: usize, scale: f64, rng: &mut StdRng) -> DVector<f64> {
    DVector::from_fn(n, |_, _| rng.random_range(-scale..scale))
}

/// `q (+) dq` for small tangent steps: exact on 1-DoF joints; on a free
/// flyer, the body-frame exponential of the translation and rotation.
pub fn integrate(model: &Model, q: &DVector<f64>, dq: &DVector<f64>) -> DVector<f64> {
    let mut out = q.clone();
    for j in &model.joints {
        match j.kind {
            dynamics::JointKind::FreeFlyer => {
                let s = j.idx_q;
                let quat = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                    q[s + 6],
                    q[s + 3],
                    q[s + 4],
                    q[s + 5],
                ));
                let v = nalgebra::Vector3::new(dq[j.idx_v], dq[j.idx_v + 1], dq[j.idx_v + 2]);
                let w = nalgebra::Vector3::new(dq[j.idx_v + 3], dq[j.idx_v + 4], dq[j.idx_v + 5]);
                let iso = nalgebra::Isometry3::from_parts(
                    nalgebra::Translation3::new(q[s], q[s + 1], q[s + 2]),
                    quat,
                ) * se3_exp(&v, &w);
                for k in 0..3 {
                    out[s + k] = iso.translation.vector[k];
                }
                let r = iso.rotation.quaternion();
                out[s + 3] = r.i;
                out[s + 4] = r.j;
                out[s + 5] = r.k;
                out[s + 6] = r.w;
            }
            _ => out[j.idx_q] += dq[j.idx_v],
        }
    }
    out
}

/// The SE(3) exponential of a twist (v, w).
fn se3_exp(v: &nalgebra::Vector3<f64>, w: &nalgebra::Vector3<f64>) -> nalgebra::Isometry3<f64> {
    let theta = w.norm();
    let rot = nalgebra::UnitQuaternion::from_scaled_axis(*w);
    let k = dynamics::spatial::skew(w);
    let vmat = if theta < 1e-9 {
        nalgebra::Matrix3::identity() + k * 0.5
    } else {
        nalgebra::Matrix3::identity()
            + k * ((1.0 - theta.cos()) / (theta * theta))
            + k * k * ((theta - theta.sin()) / (theta * theta * theta))
    };
    nalgebra::Isometry3::from_parts(nalgebra::Translation3::from(vmat * v), rot)
}
