//! The robot as a rapier reduced-coordinate multibody: built from our own
//! [`dynamics::Model`] ([`build`]), read and written in that model's
//! coordinates (`q`, `v` in its velocity order: `base_x, base_z,
//! base_pitch` first with the planar root, then the joints in tree order),
//! so that the engine and the planner speak the same language.

mod build;
pub(crate) mod convert;

pub use build::BuildOptions;

use crate::error::{Result, SimError};
use convert::{to_na, vec3};
use nalgebra::{Matrix3, Vector3};
use rapier3d::prelude::*;

/// One degree of freedom of the multibody (every joint of our planar or
/// fixed-root model has exactly one).
#[derive(Debug, Clone)]
pub struct Dof {
    pub name: String,
    /// The joint's index in [`dynamics::Model::joints`].
    pub joint: usize,
    pub kind: DofKind,
    /// Joint axis in the child body's frame (unit).
    pub axis: Vector,
    pub effort_limit: f64,
    pub velocity_limit: f64,
    pub(crate) body: RigidBodyHandle,
    pub(crate) parent_body: RigidBodyHandle,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DofKind {
    Revolute,
    Prismatic,
}

impl DofKind {
    /// Where rapier keeps this kind's coordinate in a joint's 6-vector
    /// (the free axis is the joint frame's x: linear x or angular x).
    fn coord(self) -> usize {
        match self {
            Self::Prismatic => 0,
            Self::Revolute => 3,
        }
    }
}

/// The colliders of one URDF link.
#[derive(Debug, Clone)]
pub struct LinkColliders {
    pub name: String,
    pub colliders: Vec<ColliderHandle>,
}

pub struct PhysicsModel {
    pub(crate) world: PhysicsWorld,
    model: dynamics::Model,
    dofs: Vec<Dof>,
    world_body: RigidBodyHandle,
    bodies: Vec<RigidBodyHandle>,
    links: Vec<LinkColliders>,
    multibody: Option<MultibodyIndex>,
}

impl PhysicsModel {
    /// The model of our own dynamics the multibody mirrors.
    pub fn model(&self) -> &dynamics::Model {
        &self.model
    }

    /// The degrees of freedom, in the model's velocity order.
    pub fn dofs(&self) -> &[Dof] {
        &self.dofs
    }

    pub fn dof_index(&self, name: &str) -> Result<usize> {
        self.dofs
            .iter()
            .position(|d| d.name == name)
            .ok_or_else(|| SimError::UnknownJoint(name.to_string()))
    }

    pub fn links(&self) -> &[LinkColliders] {
        &self.links
    }

    /// The rapier world, for queries this crate does not wrap.
    pub fn world(&self) -> &PhysicsWorld {
        &self.world
    }

    /// The rapier world, e.g. to tune its integration parameters.
    pub fn world_mut(&mut self) -> &mut PhysicsWorld {
        &mut self.world
    }

    fn multibody(&self) -> Option<&Multibody> {
        self.world.multibody_joints.get_multibody(self.multibody?)
    }

    /// Where each coordinate sits in the multibody: its link, and its
    /// offset in the generalized vectors.  Looked up on every access,
    /// because rapier renumbers links and offsets whenever the multibody's
    /// structure changes.
    fn coordinates(&self, mb: &Multibody) -> Vec<Option<(usize, usize)>> {
        self.dofs
            .iter()
            .map(|d| {
                let l = self.world.multibody_joints.rigid_body_link(d.body)?;
                Some((l.id, mb.link(l.id)?.assembly_id()))
            })
            .collect()
    }

    /// Joint positions `q`, in the model's order.
    pub fn positions(&self) -> Vec<f64> {
        let Some(mb) = self.multibody() else {
            return vec![f64::NAN; self.dofs.len()];
        };
        self.dofs
            .iter()
            .zip(self.coordinates(mb))
            .map(|(d, c)| {
                c.and_then(|(link, _)| mb.link(link))
                    .map_or(f64::NAN, |l| f64::from(l.joint().coords()[d.kind.coord()]))
            })
            .collect()
    }

    /// Joint velocities `v`, in the model's order.
    pub fn velocities(&self) -> Vec<f64> {
        let Some(mb) = self.multibody() else {
            return vec![f64::NAN; self.dofs.len()];
        };
        let v = mb.generalized_velocity();
        self.coordinates(mb)
            .into_iter()
            .map(|c| {
                c.and_then(|(_, a)| v.get(a))
                    .map_or(f64::NAN, |x| f64::from(*x))
            })
            .collect()
    }

    /// Puts the robot at `q` moving at `v` (both in the model's order).
    pub fn set_state(&mut self, q: &[f64], v: &[f64]) -> Result<()> {
        check("q", q, self.dofs.len())?;
        check("v", v, self.dofs.len())?;
        let current = self.positions();
        let Some(mb) = self.multibody() else {
            return Ok(());
        };
        let coords = self.coordinates(mb);
        let Some(index) = self.multibody else {
            return Ok(());
        };
        let PhysicsWorld {
            bodies,
            multibody_joints,
            ..
        } = &mut self.world;
        let Some(mb) = multibody_joints.get_multibody_mut(index) else {
            return Ok(());
        };
        let mut disp = vec![0.0f32; mb.ndofs()];
        for (k, c) in coords.iter().enumerate() {
            if let Some((_, a)) = c {
                disp[*a] = (q[k] - current[k]) as f32;
            }
        }
        mb.apply_displacements(&disp);
        let mut gv = mb.generalized_velocity_mut();
        for (k, c) in coords.iter().enumerate() {
            if let Some((_, a)) = c {
                gv[*a] = v[k] as f32;
            }
        }
        mb.forward_kinematics(bodies, false);
        mb.update_rigid_bodies(bodies, true);
        Ok(())
    }

    /// Sets the generalised forces (joint torques, N m, or forces, N) that
    /// act during the next [`step`](Self::step)s, replacing earlier ones.
    ///
    /// Rapier has no generalised-force input for multibodies; a torque
    /// `tau` about a revolute axis is applied as `+tau` on the child body
    /// and `-tau` on the parent (a force pair at one point for a prismatic
    /// joint).  Such a pair does no work on any other joint, so it is
    /// exactly the generalised force on this joint's coordinate.
    pub fn set_joint_forces(&mut self, tau: &[f64]) -> Result<()> {
        check("tau", tau, self.dofs.len())?;
        for &b in self.bodies.iter().chain([&self.world_body]) {
            if let Some(rb) = self.world.bodies.get_mut(b) {
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
        }
        for (d, &t) in self.dofs.iter().zip(tau) {
            if t == 0.0 {
                continue;
            }
            let Some(child) = self.world.bodies.get(d.body) else {
                continue;
            };
            let axis = child.position().rotation * d.axis * t as f32;
            let point = child.position().translation;
            for (body, sign) in [(d.body, 1.0f32), (d.parent_body, -1.0)] {
                if let Some(rb) = self.world.bodies.get_mut(body) {
                    match d.kind {
                        DofKind::Revolute => rb.add_torque(axis * sign, false),
                        DofKind::Prismatic => rb.add_force_at_point(axis * sign, point, false),
                    }
                }
            }
        }
        Ok(())
    }

    /// Advances the world by `dt` seconds (one rapier step).
    pub fn step(&mut self, dt: f64) {
        self.world.integration_parameters.dt = dt as f32;
        self.world.step();
    }

    /// World position and rotation of a named frame of the model (link
    /// frames, contact frames such as `left_heel`).
    pub fn frame_placement(&self, frame: usize) -> Result<(Vector3<f64>, Matrix3<f64>)> {
        let f = self
            .model
            .frames
            .get(frame)
            .ok_or_else(|| SimError::UnknownFrame(format!("#{frame}")))?;
        let body = f.joint.map_or(self.world_body, |j| self.bodies[j]);
        let p = self
            .world
            .bodies
            .get(body)
            .map_or(Pose::IDENTITY, |rb| *rb.position());
        let r = convert::rotation_to_na(p.rotation);
        Ok((
            to_na(p.translation) + r * f.placement.translation,
            r * f.placement.rotation,
        ))
    }

    /// Total mass of the simulated bodies, kg.
    pub fn total_mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// The world-frame gravity the engine applies.
    pub fn gravity(&self) -> Vector3<f64> {
        to_na(self.world.gravity)
    }

    /// Sets gravity (e.g. zero for a kinematic check).
    pub fn set_gravity(&mut self, g: Vector3<f64>) {
        self.world.gravity = vec3(&g);
    }
}

fn check(what: &'static str, x: &[f64], expected: usize) -> Result<()> {
    if x.len() != expected {
        return Err(SimError::WrongSize {
            what,
            expected,
            got: x.len(),
        });
    }
    if let Some(index) = x.iter().position(|v| !v.is_finite()) {
        return Err(SimError::NonFinite { what, index });
    }
    Ok(())
}
