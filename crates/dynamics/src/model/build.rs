//! Building a [`Model`] from URDF text: validation, the root joint, locked
//! joints, and merging of links fixed to their parent.

use super::{Frame, FrameKind, Joint, JointKind, Model};
use crate::error::{DynamicsError, Result};
use crate::spatial::{Inertia, Se3};
use nalgebra::{DVector, Matrix3, SymmetricEigen, Vector3};
use std::collections::HashMap;

/// How the URDF's root link is attached to the world.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum RootJoint {
    /// Welded to the world.
    #[default]
    Fixed,
    /// x, z and pitch in the sagittal XZ plane: three joints `base_x`,
    /// `base_z` (prismatic) and `base_pitch` (revolute about y), so that
    /// `v` holds world-frame `x`, `z` rates and the pitch rate.
    Planar,
    /// Six degrees of freedom (joint `base`, Pinocchio's convention).
    FreeFlyer,
}

/// Builds the model of a URDF with the chosen root; `locks` holds joints
/// frozen at a value (they become fixed).
pub fn build_model(urdf: &str, root: RootJoint, locks: &[(String, f64)]) -> Result<Model> {
    let robot =
        urdf_rs::read_from_string(urdf).map_err(|e| DynamicsError::UrdfParse(e.to_string()))?;
    let topology = Topology::new(&robot)?;
    for link in &robot.links {
        check_inertial(link)?;
    }
    for j in &robot.joints {
        if let urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic = j.joint_type
            && j.limit.lower > j.limit.upper
        {
            return Err(DynamicsError::InvalidLimits {
                joint: j.name.clone(),
                lower: j.limit.lower,
                upper: j.limit.upper,
            });
        }
    }
    let mut lock_map = HashMap::new();
    for (name, value) in locks {
        let j = robot
            .joints
            .iter()
            .find(|j| &j.name == name)
            .ok_or_else(|| DynamicsError::UnknownLockedJoint(name.clone()))?;
        use urdf_rs::JointType as T;
        if !matches!(j.joint_type, T::Revolute | T::Continuous | T::Prismatic) {
            return Err(DynamicsError::UnlockableJoint(name.clone()));
        }
        lock_map.insert(name.as_str(), *value);
    }

    let mut b = Builder {
        robot: &robot,
        topology: &topology,
        locks: &lock_map,
        joints: Vec::new(),
        frames: Vec::new(),
        limits: Vec::new(),
    };
    let base = b.add_root(root);
    b.add_link(topology.root, base, Se3::identity())?;

    let Builder {
        joints,
        frames,
        limits,
        ..
    } = b;
    let mut names = HashMap::new();
    for f in &frames {
        if names.insert(f.name.clone(), ()).is_some() {
            return Err(DynamicsError::DuplicateFrame(f.name.clone()));
        }
    }
    let nq = joints.iter().map(|j| j.kind.nq()).sum();
    let nv = joints.iter().map(|j| j.kind.nv()).sum();
    let mut lo = DVector::zeros(nq);
    let mut hi = DVector::zeros(nq);
    let mut vel = DVector::zeros(nv);
    let mut eff = DVector::zeros(nv);
    for (j, l) in joints.iter().zip(&limits) {
        for k in 0..j.kind.nq() {
            lo[j.idx_q + k] = l.lower;
            hi[j.idx_q + k] = l.upper;
        }
        for k in 0..j.kind.nv() {
            vel[j.idx_v + k] = l.velocity;
            eff[j.idx_v + k] = l.effort;
        }
    }
    Ok(Model {
        name: robot.name.clone(),
        nq,
        nv,
        joints,
        frames,
        gravity: Model::standard_gravity(),
        lower_position_limit: lo,
        upper_position_limit: hi,
        velocity_limit: vel,
        effort_limit: eff,
        root,
        locked: locks.to_vec(),
        urdf: urdf.to_string(),
    })
}

/// Parent/child relations of the URDF, validated.
struct Topology {
    root: usize,
    /// For each link, the URDF joints whose parent it is.
    children: Vec<Vec<usize>>,
    link_index: HashMap<String, usize>,
}

impl Topology {
    fn new(robot: &urdf_rs::Robot) -> Result<Self> {
        let link_index: HashMap<String, usize> = robot
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.clone(), i))
            .collect();
        let mut children = vec![Vec::new(); robot.links.len()];
        let mut parents_of: Vec<Vec<String>> = vec![Vec::new(); robot.links.len()];
        for (ji, j) in robot.joints.iter().enumerate() {
            let p = *link_index.get(&j.parent.link).ok_or_else(|| {
                DynamicsError::MissingParentLink {
                    joint: j.name.clone(),
                    link: j.parent.link.clone(),
                }
            })?;
            let c =
                *link_index
                    .get(&j.child.link)
                    .ok_or_else(|| DynamicsError::MissingChildLink {
                        joint: j.name.clone(),
                        link: j.child.link.clone(),
                    })?;
            children[p].push(ji);
            parents_of[c].push(j.name.clone());
        }
        for (l, ps) in parents_of.iter().enumerate() {
            if ps.len() > 1 {
                return Err(DynamicsError::KinematicLoop {
                    link: robot.links[l].name.clone(),
                    joints: ps.clone(),
                });
            }
        }
        let roots: Vec<usize> = (0..robot.links.len())
            .filter(|&l| parents_of[l].is_empty())
            .collect();
        let root = match roots.as_slice() {
            [r] => *r,
            [] => return Err(DynamicsError::NoRoot),
            _ => {
                return Err(DynamicsError::SeveralRoots(
                    roots.iter().map(|&r| robot.links[r].name.clone()).collect(),
                ));
            }
        };
        // With one parent per link and one root, a link not reached from the
        // root sits on a cycle of its own.
        let mut seen = vec![false; robot.links.len()];
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            seen[l] = true;
            for &ji in &children[l] {
                stack.push(link_index[&robot.joints[ji].child.link]);
            }
        }
        if let Some(l) = seen.iter().position(|s| !s) {
            return Err(DynamicsError::KinematicLoop {
                link: robot.links[l].name.clone(),
                joints: parents_of[l].clone(),
            });
        }
        Ok(Self {
            root,
            children,
            link_index,
        })
    }
}

struct Limits {
    lower: f64,
    upper: f64,
    velocity: f64,
    effort: f64,
}

struct Builder<'a> {
    robot: &'a urdf_rs::Robot,
    topology: &'a Topology,
    locks: &'a HashMap<&'a str, f64>,
    joints: Vec<Joint<f64>>,
    frames: Vec<Frame<f64>>,
    limits: Vec<Limits>,
}

impl Builder<'_> {
    fn push_joint(
        &mut self,
        name: &str,
        kind: JointKind<f64>,
        parent: Option<usize>,
        placement: Se3<f64>,
        limits: Limits,
    ) -> usize {
        let (idx_q, idx_v) = self
            .joints
            .last()
            .map(|j| (j.idx_q + j.kind.nq(), j.idx_v + j.kind.nv()))
            .unwrap_or((0, 0));
        self.joints.push(Joint {
            name: name.to_string(),
            kind,
            parent,
            placement,
            inertia: Inertia::zero(),
            idx_q,
            idx_v,
        });
        self.limits.push(limits);
        self.joints.len() - 1
    }

    /// Adds the root joint(s) and returns the joint that carries the root link.
    fn add_root(&mut self, root: RootJoint) -> Option<usize> {
        let free = || Limits {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: f64::INFINITY,
            effort: 0.0,
        };
        let id = Se3::identity();
        match root {
            RootJoint::Fixed => None,
            RootJoint::FreeFlyer => {
                Some(self.push_joint("base", JointKind::FreeFlyer, None, id, free()))
            }
            RootJoint::Planar => {
                let x = self.push_joint(
                    "base_x",
                    JointKind::Prismatic { axis: Vector3::x() },
                    None,
                    id,
                    free(),
                );
                let z = self.push_joint(
                    "base_z",
                    JointKind::Prismatic { axis: Vector3::z() },
                    Some(x),
                    id,
                    free(),
                );
                Some(self.push_joint(
                    "base_pitch",
                    JointKind::Revolute { axis: Vector3::y() },
                    Some(z),
                    id,
                    free(),
                ))
            }
        }
    }

    /// Adds link `l`, carried by `joint` at `placement` in that joint's
    /// frame, and recursively everything below it.
    fn add_link(&mut self, l: usize, joint: Option<usize>, placement: Se3<f64>) -> Result<()> {
        let link = &self.robot.links[l];
        let massless = is_massless(link);
        if let (Some(j), false) = (joint, massless) {
            let inertia = placement.act_inertia(&link_inertia(link));
            self.joints[j].inertia = self.joints[j].inertia + inertia;
        }
        self.frames.push(Frame {
            name: link.name.clone(),
            joint,
            placement,
            kind: if massless {
                FrameKind::Fixed
            } else {
                FrameKind::Body
            },
        });
        for &ji in &self.topology.children[l].clone() {
            let uj = &self.robot.joints[ji];
            let child = self.topology.link_index[&uj.child.link];
            let origin = Se3::from_rpy_xyz(uj.origin.rpy.0, uj.origin.xyz.0);
            let axis = Vector3::from(uj.axis.xyz.0);
            use urdf_rs::JointType as T;
            let kind = match uj.joint_type {
                T::Fixed => None,
                T::Revolute | T::Continuous | T::Prismatic => {
                    if axis.norm() < 1e-12 {
                        return Err(DynamicsError::ZeroAxis {
                            joint: uj.name.clone(),
                        });
                    }
                    let axis = axis.normalize();
                    Some(if uj.joint_type == T::Prismatic {
                        JointKind::Prismatic { axis }
                    } else {
                        JointKind::Revolute { axis }
                    })
                }
                ref other => {
                    return Err(DynamicsError::UnsupportedJoint {
                        joint: uj.name.clone(),
                        kind: format!("{other:?}").to_lowercase(),
                    });
                }
            };
            match (kind, self.locks.get(uj.name.as_str())) {
                (None, _) => self.add_link(child, joint, placement * origin)?,
                (Some(k), Some(&value)) => {
                    let frozen = placement * origin * k.transform(&[value]);
                    self.add_link(child, joint, frozen)?
                }
                (Some(k), None) => {
                    let (lower, upper) = match uj.joint_type {
                        T::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
                        _ => (uj.limit.lower, uj.limit.upper),
                    };
                    let limits = Limits {
                        lower,
                        upper,
                        velocity: uj.limit.velocity,
                        effort: uj.limit.effort,
                    };
                    let id = self.push_joint(&uj.name, k, joint, placement * origin, limits);
                    self.add_link(child, Some(id), Se3::identity())?
                }
            }
        }
        Ok(())
    }
}

fn is_massless(link: &urdf_rs::Link) -> bool {
    let i = &link.inertial.inertia;
    link.inertial.mass.value == 0.0
        && [i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz]
            .iter()
            .all(|x| *x == 0.0)
}

fn urdf_rotational(link: &urdf_rs::Link) -> Matrix3<f64> {
    let i = &link.inertial.inertia;
    Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    )
}

/// The link's inertia in the link's frame.
fn link_inertia(link: &urdf_rs::Link) -> Inertia<f64> {
    let o = &link.inertial.origin;
    let c = Se3::from_rpy_xyz(o.rpy.0, o.xyz.0);
    let r = c.rotation;
    Inertia::new(
        link.inertial.mass.value,
        c.translation,
        r * urdf_rotational(link) * r.transpose(),
    )
}

/// A link with mass must have a positive mass and a rotational inertia that
/// is positive definite and satisfies the triangle inequalities.
fn check_inertial(link: &urdf_rs::Link) -> Result<()> {
    if is_massless(link) {
        return Ok(());
    }
    let m = link.inertial.mass.value;
    if !(m > 0.0 && m.is_finite()) {
        return Err(DynamicsError::NonPositiveMass {
            link: link.name.clone(),
            mass: m,
        });
    }
    let bad = |reason: String| DynamicsError::InvalidInertia {
        link: link.name.clone(),
        reason,
    };
    let i = urdf_rotational(link);
    if i.iter().any(|x| !x.is_finite()) {
        return Err(bad("non-finite entries".into()));
    }
    let e = SymmetricEigen::new(i).eigenvalues;
    let mut p = [e[0], e[1], e[2]];
    p.sort_by(f64::total_cmp);
    if p[0] <= 0.0 {
        return Err(bad(format!("not positive definite (eigenvalues {p:?})")));
    }
    if p[0] + p[1] < p[2] * (1.0 - 1e-9) {
        return Err(bad(format!(
            "principal moments {p:?} break the triangle inequality"
        )));
    }
    Ok(())
}
