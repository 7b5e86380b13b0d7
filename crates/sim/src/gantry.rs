//! The robot on a gantry: hung in the air until a controller has brought
//! its legs to the gait's first pose, then released into the plan's
//! initial state.
//!
//! Simulated drivers behind a CAN bus (`mit-sim --physics`) serve a robot
//! from the moment they start, long before a controller powers them: a
//! free robot would collapse while its drivers are still at rest, and the
//! runtime's start sequence (probe, enter motor mode, ramp the gains up,
//! move to the first pose) takes a second or more.  A real robot waits
//! for that on a gantry; so does the simulated one.  On release the whole
//! state (base and joints, positions and velocities) becomes the plan's
//! first row: the same initial condition as [`crate::track`], so that a
//! run over the bus and an offline one start alike.

use crate::config::SimConfig;
use crate::error::Result;
use crate::plan::Plan;
use crate::robot::SimRobot;
use crate::trajectory::Trajectory;

/// The base's height on the gantry, m: the legs (0.92 m from the hip roll
/// axes to the soles when straight) swing clear of the ground.
pub const GANTRY_HEIGHT: f64 = 1.0;

/// Where the robot hangs and the state it is released into.
#[derive(Debug, Clone, PartialEq)]
pub struct Gantry {
    /// Base x, z, pitch while hung.
    pub pose: [f64; 3],
    /// The plan's initial state, in the robot's coordinates.
    pub q0: Vec<f64>,
    pub v0: Vec<f64>,
}

impl Gantry {
    /// The gantry for playing `trajectory` on `robot` (a planar robot
    /// built with `config`).
    pub fn new(robot: &SimRobot, trajectory: &Trajectory, config: &SimConfig) -> Result<Self> {
        let plan = Plan::new(robot, trajectory, config)?;
        let x0 = robot.physics().dof_index("base_x")?;
        Ok(Self {
            pose: [plan.q0[x0], GANTRY_HEIGHT, 0.0],
            q0: plan.q0,
            v0: plan.v0,
        })
    }

    /// Hangs the robot (its joints where they are, at rest).
    pub fn hang(&self, robot: &mut SimRobot) -> Result<()> {
        robot.hold_base(Some(self.pose))
    }

    /// Lets go: the robot is in the plan's initial state from now on.
    pub fn release(&self, robot: &mut SimRobot) -> Result<()> {
        robot.hold_base(None)?;
        robot.set_state(&self.q0, &self.v0)
    }
}
