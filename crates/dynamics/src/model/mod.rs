//! The immutable robot model: a kinematic tree of joints carrying bodies,
//! plus named frames. Built once (from a URDF), then shared by every
//! algorithm call; per-call storage lives in [`crate::Data`].

mod build;
mod joint;
mod mirror;

pub use build::{RootJoint, build_model};
pub use joint::{JointKind, quaternion_matrix};
pub use mirror::MirrorMap;

use crate::error::{DynamicsError, Result};
use crate::spatial::{Inertia, Motion, Scalar, Se3, cst};
use nalgebra::{DVector, Vector3};

/// A joint of the tree and the body it carries.
#[derive(Clone, Debug)]
pub struct Joint<T> {
    pub name: String,
    pub kind: JointKind<T>,
    /// The parent joint (`None`: the world).
    pub parent: Option<usize>,
    /// Placement of this joint's frame in its parent's frame at `q = 0`.
    pub placement: Se3<T>,
    /// Inertia of the body this joint moves (links fixed to it merged in),
    /// in this joint's frame.
    pub inertia: Inertia<T>,
    pub idx_q: usize,
    pub idx_v: usize,
}

/// What a named frame stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameKind {
    /// The frame of a URDF link.
    Body,
    /// A fixed frame (a massless URDF link such as a contact point).
    Fixed,
}

/// A named frame rigidly attached to a joint (or to the world).
#[derive(Clone, Debug)]
pub struct Frame<T> {
    pub name: String,
    /// The joint that carries it (`None`: fixed to the world).
    pub joint: Option<usize>,
    /// Placement in the carrying joint's frame.
    pub placement: Se3<T>,
    pub kind: FrameKind,
}

/// The model: joints in topological order (parents before children),
/// frames, limits and gravity. Immutable once built.
#[derive(Clone, Debug)]
pub struct Model<T = f64> {
    pub name: String,
    pub nq: usize,
    pub nv: usize,
    pub joints: Vec<Joint<T>>,
    pub frames: Vec<Frame<T>>,
    /// Spatial gravity acceleration (linear part `[0, 0, -9.81]`).
    pub gravity: Motion<T>,
    pub lower_position_limit: DVector<f64>,
    pub upper_position_limit: DVector<f64>,
    pub velocity_limit: DVector<f64>,
    pub effort_limit: DVector<f64>,
    /// The root joint the caller chose.
    pub root: RootJoint,
    /// Joints of the URDF locked at a value, in the order given.
    pub locked: Vec<(String, f64)>,
    /// The URDF text the model was built from.
    pub urdf: String,
}

impl<T: Scalar> Model<T> {
    /// Number of joints (bodies) in the tree.
    pub fn njoints(&self) -> usize {
        self.joints.len()
    }

    pub fn joint_id(&self, name: &str) -> Result<usize> {
        self.joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| DynamicsError::UnknownJoint(name.to_string()))
    }

    pub fn frame_id(&self, name: &str) -> Result<usize> {
        self.frames
            .iter()
            .position(|f| f.name == name)
            .ok_or_else(|| DynamicsError::UnknownFrame(name.to_string()))
    }

    /// The names of the velocity coordinates, in order (a free flyer gives
    /// six: `NAME_vx` .. `NAME_wz`).
    pub fn velocity_names(&self) -> Vec<String> {
        let mut out = Vec::with_capacity(self.nv);
        for j in &self.joints {
            match j.kind {
                JointKind::FreeFlyer => {
                    for s in ["vx", "vy", "vz", "wx", "wy", "wz"] {
                        out.push(format!("{}_{s}", j.name));
                    }
                }
                _ => out.push(j.name.clone()),
            }
        }
        out
    }

    /// Total mass of the bodies the joints carry.
    pub fn total_mass(&self) -> T {
        self.joints
            .iter()
            .fold(T::zero(), |m, j| m + j.inertia.mass)
    }

    /// The configuration with every joint at zero (unit quaternion for a
    /// free flyer), clamped into the joint limits.
    pub fn neutral(&self) -> DVector<T> {
        let mut q = DVector::zeros(self.nq);
        for j in &self.joints {
            match j.kind {
                JointKind::FreeFlyer => q[j.idx_q + 6] = T::one(),
                _ => {
                    let lo = self.lower_position_limit[j.idx_q];
                    let hi = self.upper_position_limit[j.idx_q];
                    q[j.idx_q] = cst(0.0f64.clamp(lo.min(hi), hi.max(lo)));
                }
            }
        }
        q
    }

    /// Checks a vector's length and finiteness at the door of an algorithm.
    pub(crate) fn check_len(&self, what: &'static str, x: &[T], expected: usize) -> Result<()> {
        if x.len() != expected {
            return Err(DynamicsError::WrongSize {
                what,
                expected,
                got: x.len(),
            });
        }
        if let Some(index) = x.iter().position(|v| !v.is_finite()) {
            return Err(DynamicsError::NonFinite { what, index });
        }
        Ok(())
    }

    /// Checks a configuration: length, finiteness, unit quaternions.
    pub(crate) fn check_q(&self, q: &[T]) -> Result<()> {
        self.check_len("q", q, self.nq)?;
        for j in &self.joints {
            if let JointKind::FreeFlyer = j.kind {
                let quat = &q[j.idx_q + 3..j.idx_q + 7];
                let n2 = quat.iter().fold(T::zero(), |s, x| s + *x * *x);
                let norm: f64 = n2.sqrt().to_subset_unchecked();
                if (norm - 1.0).abs() > 1e-6 {
                    return Err(DynamicsError::NonUnitQuaternion { norm });
                }
            }
        }
        Ok(())
    }
}

impl Model<f64> {
    /// The same model over another scalar (e.g. a dual number), as
    /// Pinocchio's `model.cast<S>()`.
    pub fn cast<U: Scalar>(&self) -> Model<U> {
        let cast_kind = |k: &JointKind<f64>| match k {
            JointKind::Revolute { axis } => JointKind::Revolute {
                axis: axis.map(cst),
            },
            JointKind::Prismatic { axis } => JointKind::Prismatic {
                axis: axis.map(cst),
            },
            JointKind::FreeFlyer => JointKind::FreeFlyer,
        };
        Model {
            name: self.name.clone(),
            nq: self.nq,
            nv: self.nv,
            joints: self
                .joints
                .iter()
                .map(|j| Joint {
                    name: j.name.clone(),
                    kind: cast_kind(&j.kind),
                    parent: j.parent,
                    placement: j.placement.cast(),
                    inertia: j.inertia.cast(),
                    idx_q: j.idx_q,
                    idx_v: j.idx_v,
                })
                .collect(),
            frames: self
                .frames
                .iter()
                .map(|f| Frame {
                    name: f.name.clone(),
                    joint: f.joint,
                    placement: f.placement.cast(),
                    kind: f.kind,
                })
                .collect(),
            gravity: Motion::new(self.gravity.linear.map(cst), self.gravity.angular.map(cst)),
            lower_position_limit: self.lower_position_limit.clone(),
            upper_position_limit: self.upper_position_limit.clone(),
            velocity_limit: self.velocity_limit.clone(),
            effort_limit: self.effort_limit.clone(),
            root: self.root,
            locked: self.locked.clone(),
            urdf: self.urdf.clone(),
        }
    }

    /// Standard gravity, `9.81 m/s^2` down the world's z axis.
    pub fn standard_gravity() -> Motion<f64> {
        Motion::new(Vector3::new(0.0, 0.0, -9.81), Vector3::zeros())
    }
}
