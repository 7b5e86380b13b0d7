//! Building the rapier multibody from our own [`dynamics::Model`].
//!
//! Why not rapier3d-urdf: it parses with another urdf-rs major version,
//! makes one rigid body per URDF link (massless contact-frame links
//! included), has no notion of our planar root or of locked joints, and
//! its joint coordinates would have to be matched to ours by name and
//! sign anyway.  Building from `dynamics::Model` gives the engine exactly
//! the bodies our planner and the ABA cross-check see: one body per joint
//! of the model, with the inertia of every link fixed to it merged in, the
//! same joint frames, axes and coordinate signs, and the planar root as
//! the same three joints (`base_x`, `base_z` prismatic, `base_pitch`
//! revolute about y).  Collision boxes come from the URDF's `<collision>`
//! elements, attached to the body that carries their link.

use super::convert::{mat3, pose, vec3};
use super::{Dof, DofKind, LinkColliders, PhysicsModel};
use crate::error::{Result, SimError};
use crate::ground::ROBOT_GROUP;
use dynamics::spatial::Se3;
use dynamics::{JointKind, Model, RootJoint};
use nalgebra::Vector3;
use rapier3d::prelude::*;

/// How the robot is put into the world.
#[derive(Debug, Clone, PartialEq)]
pub struct BuildOptions {
    /// `Planar` (x, z, pitch free: the paper's 2-D simulation) or `Fixed`
    /// (the base welded to the world at `fixed_base_position`).
    pub root: RootJoint,
    /// URDF joints frozen at a value; they disappear from the multibody.
    pub locks: Vec<(String, f64)>,
    /// Where the base link's frame is welded with the fixed root (ignored
    /// with the planar root, whose coordinates place the base).
    pub fixed_base_position: [f64; 3],
    /// Enforce the URDF position limits as one-sided joint constraints.
    pub joint_limits: bool,
    /// Friction coefficient of the robot's collision boxes.
    pub friction: f64,
}

impl Default for BuildOptions {
    fn default() -> Self {
        Self {
            root: RootJoint::Planar,
            locks: Vec::new(),
            fixed_base_position: [0.0, 0.0, 1.0],
            joint_limits: true,
            friction: 0.6,
        }
    }
}

impl PhysicsModel {
    /// Builds the robot of `urdf` in a new, empty world (no ground: see
    /// [`crate::ground`]), at the model's neutral configuration.
    pub fn build(urdf: &str, options: &BuildOptions) -> Result<Self> {
        if options.root == RootJoint::FreeFlyer {
            return Err(SimError::UnsupportedRoot);
        }
        let model = dynamics::build_model(urdf, options.root, &options.locks)?;
        let robot =
            urdf_rs::read_from_string(urdf).map_err(|e| SimError::UrdfParse(e.to_string()))?;

        let mut world = PhysicsWorld::new();
        world.gravity = vec3(&model.gravity.linear);
        let origin = match options.root {
            RootJoint::Fixed => Se3::from_translation(Vector3::from(options.fixed_base_position)),
            _ => Se3::identity(),
        };
        let world_body = world.insert_body(RigidBodyBuilder::fixed().pose(pose(&origin)));

        // One body per joint, placed at the joint's frame at q = 0.
        let mut placements: Vec<Se3<f64>> = Vec::with_capacity(model.njoints());
        let mut bodies = Vec::with_capacity(model.njoints());
        for j in &model.joints {
            let parent = j.parent.map_or(origin, |p| placements[p]);
            let at = parent * j.placement;
            placements.push(at);
            let mprops = MassProperties::with_inertia_matrix(
                vec3(&j.inertia.com),
                j.inertia.mass as f32,
                mat3(&j.inertia.rotational),
            );
            bodies.push(
                world.insert_body(
                    RigidBodyBuilder::dynamic()
                        .pose(pose(&at))
                        .additional_mass_properties(mprops)
                        .can_sleep(false),
                ),
            );
        }

        let mut dofs = Vec::with_capacity(model.nv);
        for (i, j) in model.joints.iter().enumerate() {
            let (kind, axis) = match j.kind {
                JointKind::Revolute { axis } => (DofKind::Revolute, axis),
                JointKind::Prismatic { axis } => (DofKind::Prismatic, axis),
                JointKind::FreeFlyer => return Err(SimError::UnsupportedRoot),
            };
            let parent_body = j.parent.map_or(world_body, |p| bodies[p]);
            // Rapier's joint frames have the free axis along their x: the
            // rotation taking x to our axis, on both sides, makes rapier's
            // coordinate our q, sign included.
            let align = Rotation::from_rotation_arc(Vector::X, vec3(&axis).normalize());
            let mut frame1 = pose(&j.placement);
            frame1.rotation *= align;
            let frame2 = Pose::from_rotation(align);
            let locked = match kind {
                DofKind::Revolute => JointAxesMask::LOCKED_REVOLUTE_AXES,
                DofKind::Prismatic => JointAxesMask::LOCKED_PRISMATIC_AXES,
            };
            let mut joint = GenericJointBuilder::new(locked)
                .local_frame1(frame1)
                .local_frame2(frame2)
                .contacts_enabled(false);
            let (lo, hi) = (
                model.lower_position_limit[j.idx_q],
                model.upper_position_limit[j.idx_q],
            );
            if options.joint_limits && lo.is_finite() && hi.is_finite() {
                let axis = match kind {
                    DofKind::Revolute => JointAxis::AngX,
                    DofKind::Prismatic => JointAxis::LinX,
                };
                joint = joint.limits(axis, [lo as f32, hi as f32]);
            }
            world
                .multibody_joints
                .insert(parent_body, bodies[i], joint.build(), true)
                .ok_or_else(|| {
                    SimError::Engine(format!("joint `{}` would close a loop", j.name))
                })?;
            dofs.push(Dof {
                name: j.name.clone(),
                joint: i,
                body: bodies[i],
                parent_body,
                kind,
                axis: vec3(&axis.normalize()),
                effort_limit: model.effort_limit[j.idx_v],
                velocity_limit: model.velocity_limit[j.idx_v],
            });
        }

        let links = add_colliders(&mut world, &model, &robot, world_body, &bodies, options)?;
        let mut physics = Self {
            world,
            model,
            dofs,
            world_body,
            bodies,
            links,
            multibody: None,
        };
        physics.index_multibody();
        Ok(physics)
    }

    /// Settles the multibody once every joint is inserted: rapier creates
    /// it with a free root and only fixes the root (renumbering every
    /// coordinate) at its next kinematics update, so do that update now.
    /// Also removes rapier's default joint damping, which our model does
    /// not have.
    fn index_multibody(&mut self) {
        let Some(first) = self.dofs.first() else {
            return;
        };
        let PhysicsWorld {
            bodies,
            multibody_joints,
            ..
        } = &mut self.world;
        let Some(link) = multibody_joints.rigid_body_link(first.body).copied() else {
            return;
        };
        self.multibody = Some(link.multibody);
        if let Some(mb) = multibody_joints.get_multibody_mut(link.multibody) {
            mb.forward_kinematics(bodies, true);
            mb.update_rigid_bodies(bodies, true);
            mb.damping_mut().fill(0.0);
            mb.set_self_contacts_enabled(false);
        }
    }
}

/// The URDF's collision boxes, spheres and cylinders, on the body that
/// carries each link.  Density zero: the URDF's inertials are the mass.
fn add_colliders(
    world: &mut PhysicsWorld,
    model: &Model,
    robot: &urdf_rs::Robot,
    world_body: RigidBodyHandle,
    bodies: &[RigidBodyHandle],
    options: &BuildOptions,
) -> Result<Vec<LinkColliders>> {
    let mut out = Vec::new();
    for link in &robot.links {
        if link.collision.is_empty() {
            continue;
        }
        let frame = &model.frames[model.frame_id(&link.name)?];
        let body = frame.joint.map_or(world_body, |j| bodies[j]);
        let mut colliders = Vec::new();
        for c in &link.collision {
            let origin = Se3::from_rpy_xyz(c.origin.rpy.0, c.origin.xyz.0);
            let at = frame.placement * origin;
            let (shape, shape_rotation) = match &c.geometry {
                urdf_rs::Geometry::Box { size } => (
                    SharedShape::cuboid(
                        size.0[0] as f32 / 2.0,
                        size.0[1] as f32 / 2.0,
                        size.0[2] as f32 / 2.0,
                    ),
                    Rotation::IDENTITY,
                ),
                urdf_rs::Geometry::Sphere { radius } => {
                    (SharedShape::ball(*radius as f32), Rotation::IDENTITY)
                }
                // URDF cylinders are along z, rapier's along y.
                urdf_rs::Geometry::Cylinder { radius, length } => (
                    SharedShape::cylinder(*length as f32 / 2.0, *radius as f32),
                    Rotation::from_rotation_x(std::f32::consts::FRAC_PI_2),
                ),
                other => {
                    return Err(SimError::UnsupportedGeometry {
                        link: link.name.clone(),
                        kind: geometry_kind(other).to_string(),
                    });
                }
            };
            let mut local = pose(&at);
            local.rotation *= shape_rotation;
            let collider = ColliderBuilder::new(shape)
                .position(local)
                .density(0.0)
                .friction(options.friction as f32)
                .restitution(0.0)
                .collision_groups(ROBOT_GROUP);
            colliders.push(world.insert_collider(collider, Some(body)));
        }
        out.push(LinkColliders {
            name: link.name.clone(),
            colliders,
        });
    }
    Ok(out)
}

fn geometry_kind(g: &urdf_rs::Geometry) -> &'static str {
    match g {
        urdf_rs::Geometry::Box { .. } => "box",
        urdf_rs::Geometry::Cylinder { .. } => "cylinder",
        urdf_rs::Geometry::Capsule { .. } => "capsule",
        urdf_rs::Geometry::Sphere { .. } => "sphere",
        urdf_rs::Geometry::Mesh { .. } => "mesh",
    }
}
