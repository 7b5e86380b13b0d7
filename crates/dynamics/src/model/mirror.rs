//! The left/right mirror map: the permutation and sign flips that take a
//! configuration to its image in the sagittal (XZ) plane.
//!
//! Partners are found by name (`left_X` <-> `right_X`); the sign follows
//! from the joint axes: reflecting through y = 0 maps an angular axis
//! `a` to `(-a_x, a_y, -a_z)` and a linear one to `(a_x, -a_y, a_z)`, so
//! roll and yaw joints change sign and pitch joints do not.

use super::{JointKind, Model};
use crate::error::Result;
use nalgebra::{DVector, Vector3};

/// For every velocity coordinate, its mirror partner and sign.
#[derive(Clone, Debug, PartialEq)]
pub struct MirrorMap {
    /// `partner[i]`: the coordinate that `i` maps to.
    pub partner: Vec<usize>,
    /// `+1` or `-1`.
    pub sign: Vec<f64>,
}

impl MirrorMap {
    /// Derives the map of a model from its joint names and axes.
    pub fn new(model: &Model) -> Result<Self> {
        let mut partner: Vec<usize> = (0..model.nv).collect();
        let mut sign = vec![1.0; model.nv];
        for (i, j) in model.joints.iter().enumerate() {
            match j.kind {
                JointKind::FreeFlyer => {
                    // vy, wx and wz change sign under the reflection.
                    for k in [1, 3, 5] {
                        sign[j.idx_v + k] = -1.0;
                    }
                }
                JointKind::Revolute { axis } | JointKind::Prismatic { axis } => {
                    let twin = twin_name(&j.name)
                        .map(|n| model.joint_id(&n))
                        .transpose()?
                        .unwrap_or(i);
                    let other = &model.joints[twin];
                    let other_axis = match other.kind {
                        JointKind::Revolute { axis } | JointKind::Prismatic { axis } => axis,
                        JointKind::FreeFlyer => axis,
                    };
                    let image = match j.kind {
                        JointKind::Revolute { .. } => Vector3::new(-axis.x, axis.y, -axis.z),
                        _ => Vector3::new(axis.x, -axis.y, axis.z),
                    };
                    partner[j.idx_v] = other.idx_v;
                    sign[j.idx_v] = if image.dot(&other_axis) >= 0.0 {
                        1.0
                    } else {
                        -1.0
                    };
                }
            }
        }
        Ok(Self { partner, sign })
    }

    /// The mirror image of a velocity-space vector (v, a, tau).
    pub fn mirror_v(&self, v: &DVector<f64>) -> DVector<f64> {
        let mut out = DVector::zeros(v.len());
        for i in 0..v.len() {
            out[self.partner[i]] = self.sign[i] * v[i];
        }
        out
    }

    /// The mirror image of a configuration.
    pub fn mirror_q(&self, model: &Model, q: &DVector<f64>) -> DVector<f64> {
        let mut out = q.clone();
        for j in &model.joints {
            match j.kind {
                JointKind::FreeFlyer => {
                    let s = j.idx_q;
                    out[s + 1] = -q[s + 1];
                    // The reflected rotation: (x, y, z, w) -> (-x, y, -z, w).
                    out[s + 3] = -q[s + 3];
                    out[s + 5] = -q[s + 5];
                }
                _ => {
                    let p = self.partner[j.idx_v];
                    let target = model
                        .joints
                        .iter()
                        .find(|o| o.idx_v == p && !matches!(o.kind, JointKind::FreeFlyer))
                        .map(|o| o.idx_q)
                        .unwrap_or(j.idx_q);
                    out[target] = self.sign[j.idx_v] * q[j.idx_q];
                }
            }
        }
        out
    }
}

/// `left_X` -> `right_X` and back; `None` for names without a side.
pub fn twin_name(name: &str) -> Option<String> {
    if let Some(rest) = name.strip_prefix("left_") {
        Some(format!("right_{rest}"))
    } else {
        name.strip_prefix("right_")
            .map(|rest| format!("left_{rest}"))
    }
}
