//! The reusable workspace of the algorithms: allocated once per model, then
//! overwritten by every call so that no algorithm allocates.

use crate::model::Model;
use crate::spatial::{Force, Inertia, InertiaAtOrigin, Motion, Scalar, Se3};
use nalgebra::{DMatrix, DVector, Matrix6, Vector3, Vector6};

/// Per-call results and scratch space, sized for one model.
#[derive(Clone, Debug)]
pub struct Data<T> {
    /// Placement of each joint in its parent's frame, at the current q.
    pub li_m_i: Vec<Se3<T>>,
    /// Placement of each joint in the world.
    pub o_m_i: Vec<Se3<T>>,
    /// Placement of each frame in the world.
    pub o_m_f: Vec<Se3<T>>,
    /// Spatial velocity of each body, in its joint's frame.
    pub v: Vec<Motion<T>>,
    /// Spatial acceleration of each body, in its joint's frame (RNEA and
    /// ABA include the gravity offset; kinematics does not).
    pub a: Vec<Motion<T>>,
    /// Spatial force each body receives from its parent, in its frame.
    pub f: Vec<Force<T>>,
    /// Joint torques (RNEA, nonlinear effects, gravity).
    pub tau: DVector<T>,
    /// Joint accelerations (ABA).
    pub ddq: DVector<T>,
    /// The joint-space mass matrix (CRBA), both triangles filled.
    pub mass_matrix: DMatrix<T>,
    /// Composite rigid-body inertias in the world frame (CRBA).
    pub composite: Vec<InertiaAtOrigin<T>>,
    /// Motion-subspace columns in the world frame, per velocity
    /// coordinate (CRBA).
    pub world_subspace: Vec<Motion<T>>,
    /// Articulated inertias and bias forces (ABA).
    pub(crate) ia: Vec<Matrix6<T>>,
    pub(crate) pa: Vec<Vector6<T>>,
    pub(crate) u_cols: Vec<Matrix6<T>>,
    pub(crate) d_inv: Vec<Matrix6<T>>,
    pub(crate) u_tau: Vec<Vector6<T>>,
    pub(crate) c: Vec<Motion<T>>,
    /// Centre of mass of the whole robot, its velocity, and its Jacobian
    /// (3 x nv).
    pub com: Vector3<T>,
    pub vcom: Vector3<T>,
    pub jacobian_com: DMatrix<T>,
    /// A frame Jacobian (6 x nv), scratch for frame algorithms.
    pub jacobian: DMatrix<T>,
    /// Derivatives of inverse dynamics (tangent space for q).
    pub dtau_dq: DMatrix<T>,
    pub dtau_dv: DMatrix<T>,
    pub dtau_da: DMatrix<T>,
    /// `d2 (mu . tau) / dv2` of the last
    /// [`rnea_velocity_hessian`](crate::rnea_velocity_hessian).
    pub velocity_hessian: DMatrix<T>,
    pub(crate) deriv: DerivativeWorkspace<T>,
}

/// World-frame quantities of the analytical derivative pass.
#[derive(Clone, Debug)]
pub(crate) struct DerivativeWorkspace<T> {
    pub ov: Vec<Motion<T>>,
    pub oa: Vec<Motion<T>>,
    /// Spatial inertias, then subtree sums (composite inertias).
    pub y: Vec<Matrix6<T>>,
    /// The `B` matrices, then their subtree sums.
    pub b: Vec<Matrix6<T>>,
    /// Body forces, then subtree sums.
    pub f: Vec<Force<T>>,
    /// World-frame motion subspace columns, per velocity coordinate.
    pub s: Vec<Motion<T>>,
    pub ys: Vec<Vector6<T>>,
    pub bts: Vec<Vector6<T>>,
    /// Joints are in depth-first order: joint `i`'s subtree is `i..end[i]`.
    pub subtree_end: Vec<usize>,
    /// The velocity Hessian's pass: each body's world inertia, its
    /// velocity with the joints moving at `mu`, the momenta of those
    /// velocities summed over its subtree, and per column on the path to
    /// the body being visited, `W x s` and `I s`.
    pub world_inertia: Vec<Inertia<T>>,
    pub mu_velocity: Vec<Motion<T>>,
    pub mu_momentum: Vec<Force<T>>,
    pub path: Vec<usize>,
    pub path_cross: Vec<Motion<T>>,
    pub path_momentum: Vec<Force<T>>,
}

impl<T: Scalar> Data<T> {
    pub fn new(model: &Model<T>) -> Self {
        let n = model.njoints();
        Self {
            li_m_i: vec![Se3::identity(); n],
            o_m_i: vec![Se3::identity(); n],
            o_m_f: vec![Se3::identity(); model.frames.len()],
            v: vec![Motion::zero(); n],
            a: vec![Motion::zero(); n],
            f: vec![Force::zero(); n],
            tau: DVector::zeros(model.nv),
            ddq: DVector::zeros(model.nv),
            mass_matrix: DMatrix::zeros(model.nv, model.nv),
            composite: vec![InertiaAtOrigin::zero(); n],
            world_subspace: vec![Motion::zero(); model.nv],
            ia: vec![Matrix6::zeros(); n],
            pa: vec![Vector6::zeros(); n],
            u_cols: vec![Matrix6::zeros(); n],
            d_inv: vec![Matrix6::zeros(); n],
            u_tau: vec![Vector6::zeros(); n],
            c: vec![Motion::zero(); n],
            com: Vector3::zeros(),
            vcom: Vector3::zeros(),
            jacobian_com: DMatrix::zeros(3, model.nv),
            jacobian: DMatrix::zeros(6, model.nv),
            dtau_dq: DMatrix::zeros(model.nv, model.nv),
            dtau_dv: DMatrix::zeros(model.nv, model.nv),
            dtau_da: DMatrix::zeros(model.nv, model.nv),
            velocity_hessian: DMatrix::zeros(model.nv, model.nv),
            deriv: DerivativeWorkspace {
                ov: vec![Motion::zero(); n],
                oa: vec![Motion::zero(); n],
                y: vec![Matrix6::zeros(); n],
                b: vec![Matrix6::zeros(); n],
                f: vec![Force::zero(); n],
                s: vec![Motion::zero(); model.nv],
                ys: vec![Vector6::zeros(); model.nv],
                bts: vec![Vector6::zeros(); model.nv],
                subtree_end: subtree_ends(model),
                world_inertia: vec![Inertia::zero(); n],
                mu_velocity: vec![Motion::zero(); n],
                mu_momentum: vec![Force::zero(); n],
                path: Vec::with_capacity(model.nv),
                path_cross: vec![Motion::zero(); model.nv],
                path_momentum: vec![Force::zero(); model.nv],
            },
        }
    }
}

/// One past the last joint of each joint's subtree, joints being in
/// depth-first order (as [`crate::build_model`] makes them).
fn subtree_ends<T: Scalar>(model: &Model<T>) -> Vec<usize> {
    let n = model.njoints();
    let mut end: Vec<usize> = (1..=n).collect();
    for i in (0..n).rev() {
        if let Some(p) = model.joints[i].parent {
            end[p] = end[p].max(end[i]);
        }
    }
    end
}
