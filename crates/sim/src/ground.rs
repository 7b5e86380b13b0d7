//! The flat ground and what touches it.
//!
//! The robot's colliders only collide with the ground (one collision group
//! each), never with each other: the paper's planar simulation has no
//! self-collision, and the legs are 0.2 m apart in y anyway.  Contact is
//! read from the solver's normal impulses rather than from the narrow
//! phase's manifolds alone, because rapier keeps speculative contact points
//! up to 2 cm before touching: a link "touches" when the ground pushes it.

use crate::model::PhysicsModel;
use nalgebra::Vector3;
use rapier3d::prelude::*;

pub(crate) const ROBOT_GROUP: InteractionGroups =
    InteractionGroups::new(Group::GROUP_1, Group::GROUP_2, InteractionTestMode::And);
const GROUND_GROUP: InteractionGroups =
    InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);

/// Half-size of the ground box: far more than 10 cycles of walking, thick
/// enough that no foot tunnels through it.
const GROUND_HALF: [f32; 3] = [200.0, 20.0, 0.5];

/// The ground's collider, for contact queries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Ground {
    pub collider: ColliderHandle,
}

impl Ground {
    /// Adds a flat ground with its top at `z = 0` and friction `friction`
    /// (the robot's colliders carry the same coefficient; rapier averages
    /// the two).
    pub fn add(physics: &mut PhysicsModel, friction: f64) -> Self {
        let world = &mut physics.world;
        let body = world.insert_body(RigidBodyBuilder::fixed().translation(Vector::new(
            0.0,
            0.0,
            -GROUND_HALF[2],
        )));
        let collider = world.insert_collider(
            ColliderBuilder::cuboid(GROUND_HALF[0], GROUND_HALF[1], GROUND_HALF[2])
                .friction(friction as f32)
                .restitution(0.0)
                .collision_groups(GROUND_GROUP),
            Some(body),
        );
        Self { collider }
    }

    /// The force the ground exerts on each link during the last step, in
    /// the world frame, N (normal part only: rapier reports friction
    /// impulses per contact point in solver-internal directions).
    pub fn link_forces(&self, physics: &PhysicsModel, dt: f64) -> Vec<Vector3<f64>> {
        physics
            .links()
            .iter()
            .map(|l| {
                l.colliders
                    .iter()
                    .map(|&c| self.force_on(physics, c, dt))
                    .sum()
            })
            .collect()
    }

    fn force_on(&self, physics: &PhysicsModel, collider: ColliderHandle, dt: f64) -> Vector3<f64> {
        let Some(pair) = physics
            .world
            .narrow_phase
            .contact_pair(self.collider, collider)
        else {
            return Vector3::zeros();
        };
        // The manifold normal points from collider1 to collider2.
        let sign = if pair.collider1 == self.collider {
            1.0
        } else {
            -1.0
        };
        let impulse = pair.total_impulse();
        Vector3::new(
            f64::from(impulse.x),
            f64::from(impulse.y),
            f64::from(impulse.z),
        ) * (sign / dt.max(f64::MIN_POSITIVE))
    }
}
