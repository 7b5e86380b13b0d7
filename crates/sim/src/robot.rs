//! The stepping interface: a simulated robot whose joints are driven like
//! the MIT drivers drive them.  Callers set each joint's [`Drive`] (a PD
//! set-point, or a torque) at their own rate and call [`SimRobot::step`]
//! at the physics rate; every step evaluates each driver's law on the
//! current state, saturates it at the joint's effort limit, applies it,
//! and advances rapier by one step.
//!
//! Both the offline tracker ([`crate::track`]) and the whole-robot model
//! behind simulated CAN drivers ([`crate::shared`]) are built on this.

use crate::driver::{Drive, SetPoint};
use crate::error::{Result, SimError};
use crate::ground::Ground;
use crate::model::{BuildOptions, PhysicsModel};
use dynamics::RootJoint;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// How to build a [`SimRobot`].
#[derive(Debug, Clone, PartialEq)]
pub struct RobotOptions {
    pub build: BuildOptions,
    /// A flat ground at z = 0 (off: the robot hangs in the air).
    pub ground: bool,
    /// Physics step, s.
    pub step: f64,
    /// Rapier's solver iterations (substeps) per step.
    pub solver_iterations: usize,
    /// A link touches the ground when pushed with more than this, N.
    pub contact_force_threshold: f64,
}

impl Default for RobotOptions {
    fn default() -> Self {
        Self {
            build: BuildOptions::default(),
            ground: true,
            step: 5e-4,
            solver_iterations: 4,
            contact_force_threshold: 1.0,
        }
    }
}

impl RobotOptions {
    /// The base welded at `position`, no ground: for swing-leg and engine
    /// checks.
    pub fn fixed_in_air(position: [f64; 3]) -> Self {
        let mut o = Self::default();
        o.build.root = RootJoint::Fixed;
        o.build.fixed_base_position = position;
        o.ground = false;
        o
    }
}

/// One joint's state as a driver reports it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct JointState {
    pub q: f64,
    pub v: f64,
    /// The torque applied during the last step (after saturation), N m.
    pub tau: f64,
}

/// The planar base's coordinates (x, z, pitch) and their rates.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct BaseState {
    pub x: f64,
    pub z: f64,
    pub pitch: f64,
    pub vx: f64,
    pub vz: f64,
    pub pitch_rate: f64,
}

pub struct SimRobot {
    physics: PhysicsModel,
    ground: Option<Ground>,
    step: f64,
    /// Steps taken: time is `steps * step`, without summing rounding.
    steps: u64,
    drives: Vec<Drive>,
    actuated: Vec<bool>,
    applied: Vec<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    link_forces: Vec<Vector3<f64>>,
    contact_threshold: f64,
    base: Option<[usize; 3]>,
    /// The planar base's pose while a gantry holds it (see
    /// [`SimRobot::hold_base`]).
    held_base: Option<[f64; 3]>,
}

impl SimRobot {
    pub fn new(urdf: &str, options: &RobotOptions) -> Result<Self> {
        if !(options.step > 0.0 && options.step.is_finite()) {
            return Err(SimError::ConfigInvalid(format!(
                "physics step {} s must be positive",
                options.step
            )));
        }
        let mut physics = PhysicsModel::build(urdf, &options.build)?;
        physics
            .world_mut()
            .integration_parameters
            .num_solver_iterations = options.solver_iterations.max(1);
        let ground = options
            .ground
            .then(|| Ground::add(&mut physics, options.build.friction));
        let n = physics.dofs().len();
        // Root coordinates have no actuator (effort limit 0 in the model).
        let actuated: Vec<bool> = physics
            .dofs()
            .iter()
            .map(|d| d.effort_limit > 0.0)
            .collect();
        let base = match options.build.root {
            RootJoint::Planar => Some([
                physics.dof_index("base_x")?,
                physics.dof_index("base_z")?,
                physics.dof_index("base_pitch")?,
            ]),
            _ => None,
        };
        let links = physics.links().len();
        let mut robot = Self {
            physics,
            ground,
            step: options.step,
            steps: 0,
            drives: vec![Drive::Torque(0.0); n],
            actuated,
            applied: vec![0.0; n],
            q: vec![0.0; n],
            v: vec![0.0; n],
            link_forces: vec![Vector3::zeros(); links],
            contact_threshold: options.contact_force_threshold,
            base,
            held_base: None,
        };
        robot.refresh();
        Ok(robot)
    }

    pub fn physics(&self) -> &PhysicsModel {
        &self.physics
    }

    pub fn physics_mut(&mut self) -> &mut PhysicsModel {
        &mut self.physics
    }

    /// Simulated time since the start, s.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.step
    }

    pub fn step_size(&self) -> f64 {
        self.step
    }

    /// Names of every coordinate, in the model's velocity order.
    pub fn dof_names(&self) -> Vec<&str> {
        self.physics
            .dofs()
            .iter()
            .map(|d| d.name.as_str())
            .collect()
    }

    /// Indices of the actuated joints (every coordinate but the root's).
    pub fn actuated(&self) -> Vec<usize> {
        (0..self.actuated.len())
            .filter(|&i| self.actuated[i])
            .collect()
    }

    pub fn joint_index(&self, name: &str) -> Result<usize> {
        let i = self.physics.dof_index(name)?;
        if self.actuated[i] {
            Ok(i)
        } else {
            Err(SimError::UnknownJoint(format!(
                "{name} (a root coordinate, not actuated)"
            )))
        }
    }

    /// The joint's effort limit, N m (0 for a root coordinate or an
    /// index out of range: no torque).
    pub fn effort_limit(&self, joint: usize) -> f64 {
        self.physics
            .dofs()
            .get(joint)
            .map_or(0.0, |d| d.effort_limit)
    }

    /// Sets what drives `joint` from the next step on.
    pub fn set_drive(&mut self, joint: usize, drive: Drive) -> Result<()> {
        if joint >= self.drives.len() || !self.actuated[joint] {
            return Err(SimError::UnknownJoint(format!("#{joint}")));
        }
        self.drives[joint] = drive;
        Ok(())
    }

    pub fn set_setpoint(&mut self, joint: usize, setpoint: SetPoint) -> Result<()> {
        self.set_drive(joint, Drive::Pd(setpoint))
    }

    pub fn drive(&self, joint: usize) -> Option<Drive> {
        self.drives.get(joint).copied()
    }

    /// Holds the planar base still at `pose` (x, z, pitch), as a gantry
    /// holds a robot that is not yet walking: after every step the base is
    /// put back there at rest, while the joints move freely.  `None`
    /// releases it.  Simulated drivers need this: the robot must not fall
    /// while the drivers are still unpowered, before a controller has
    /// brought the legs to the gait's first pose.
    pub fn hold_base(&mut self, pose: Option<[f64; 3]>) -> Result<()> {
        let Some(base) = self.base else {
            return Err(SimError::ConfigInvalid(
                "only a planar base can be held by a gantry".into(),
            ));
        };
        if let Some(p) = pose {
            if let Some(i) = p.iter().position(|x| !x.is_finite()) {
                return Err(SimError::NonFinite {
                    what: "gantry pose",
                    index: i,
                });
            }
            let (mut q, mut v) = (self.q.clone(), self.v.clone());
            for (k, &i) in base.iter().enumerate() {
                q[i] = p[k];
                v[i] = 0.0;
            }
            self.set_state(&q, &v)?;
        }
        self.held_base = pose;
        Ok(())
    }

    /// Whether a gantry holds the base.
    pub fn base_held(&self) -> bool {
        self.held_base.is_some()
    }

    /// Puts the robot at `q`, `v` (model order, root included).
    pub fn set_state(&mut self, q: &[f64], v: &[f64]) -> Result<()> {
        self.physics.set_state(q, v)?;
        self.refresh();
        Ok(())
    }

    /// One physics step: every driver's law on the current state, limits,
    /// rapier.  A non-finite state afterwards is an error (the run cannot
    /// continue), reported with its time.
    pub fn step(&mut self) -> Result<()> {
        for i in 0..self.drives.len() {
            self.applied[i] = if self.actuated[i] {
                self.drives[i].torque(self.q[i], self.v[i], self.effort_limit(i))
            } else {
                0.0
            };
        }
        self.physics.set_joint_forces(&self.applied)?;
        self.physics.step(self.step);
        self.steps += 1;
        self.refresh();
        if let (Some(pose), Some(base)) = (self.held_base, self.base) {
            for (k, &i) in base.iter().enumerate() {
                self.q[i] = pose[k];
                self.v[i] = 0.0;
            }
            let (q, v) = (self.q.clone(), self.v.clone());
            self.physics.set_state(&q, &v)?;
            self.refresh();
        }
        if self.q.iter().chain(&self.v).any(|x| !x.is_finite()) {
            return Err(SimError::Diverged { time: self.time() });
        }
        if let Some(g) = &self.ground {
            self.link_forces = g.link_forces(&self.physics, self.step);
        }
        Ok(())
    }

    fn refresh(&mut self) {
        self.q = self.physics.positions();
        self.v = self.physics.velocities();
    }

    pub fn positions(&self) -> &[f64] {
        &self.q
    }

    pub fn velocities(&self) -> &[f64] {
        &self.v
    }

    /// Torques applied during the last step, model order (0 on the root).
    pub fn applied_torques(&self) -> &[f64] {
        &self.applied
    }

    pub fn joint_state(&self, joint: usize) -> JointState {
        JointState {
            q: self.q.get(joint).copied().unwrap_or(f64::NAN),
            v: self.v.get(joint).copied().unwrap_or(f64::NAN),
            tau: self.applied.get(joint).copied().unwrap_or(f64::NAN),
        }
    }

    /// The planar base, if the root is planar.
    pub fn base(&self) -> Option<BaseState> {
        let [x, z, p] = self.base?;
        Some(BaseState {
            x: self.q[x],
            z: self.q[z],
            pitch: self.q[p],
            vx: self.v[x],
            vz: self.v[z],
            pitch_rate: self.v[p],
        })
    }

    /// Names of the links with collision geometry, in the order of
    /// [`link_forces`](Self::link_forces).
    pub fn link_names(&self) -> Vec<&str> {
        self.physics
            .links()
            .iter()
            .map(|l| l.name.as_str())
            .collect()
    }

    /// The ground's (normal) force on each link during the last step, N.
    pub fn link_forces(&self) -> &[Vector3<f64>] {
        &self.link_forces
    }

    /// Whether the ground pushes link `link` (index in
    /// [`link_names`](Self::link_names)) harder than the threshold.
    pub fn touches(&self, link: usize) -> bool {
        self.link_forces
            .get(link)
            .is_some_and(|f| f.norm() > self.contact_threshold)
    }

    /// A frame's world position (link frames, contact frames), m.
    pub fn frame_position(&self, name: &str) -> Result<Vector3<f64>> {
        let f = self.physics.model().frame_id(name)?;
        Ok(self.physics.frame_placement(f)?.0)
    }
}
