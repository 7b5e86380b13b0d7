//! The run's time series, in memory and free of any file format: planned
//! and simulated joint states, base state, foot contacts and ground forces,
//! and every link's pose, one sample per 100 Hz set-point (the conventions'
//! `/joint_states`, `/reference`, `/tf`, `/contact_forces` rate).  Plots,
//! CSV and MCAP writers read it.

use crate::robot::{BaseState, SimRobot};
use serde::Serialize;

/// One link's world pose: position (m) and unit quaternion (x, y, z, w).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinkPose {
    pub position: [f64; 3],
    pub quaternion: [f64; 4],
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LogSample {
    /// Simulated time, s (the set-point's time: it applies from here on).
    pub t: f64,
    /// The plan's set-point for each logged joint: position, velocity,
    /// torque (the feedforward before scaling).
    pub q_plan: Vec<f64>,
    pub v_plan: Vec<f64>,
    pub tau_plan: Vec<f64>,
    /// The simulated joint state at `t`, and the torque applied in the
    /// step that ended at `t`.
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub tau: Vec<f64>,
    /// The planned base (with the cycle's stride added) and the simulated
    /// one.
    pub base_plan: Option<BaseState>,
    pub base: Option<BaseState>,
    /// Feet on the ground (debounced), left then right.
    pub foot_contact: [bool; 2],
    /// The ground's force on each collision link, world frame, N.
    pub link_forces: Vec<[f64; 3]>,
    /// Pose of every frame in [`SimLog::frames`].
    pub frames: Vec<LinkPose>,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct SimLog {
    /// The logged joints (every actuated joint of the robot), in order.
    pub joints: Vec<String>,
    /// The collision links, in the order of `LogSample::link_forces`.
    pub links: Vec<String>,
    /// Every URDF link frame, in the order of `LogSample::frames`.
    pub frames: Vec<String>,
    pub samples: Vec<LogSample>,
}

impl SimLog {
    pub fn new(robot: &SimRobot) -> Self {
        let names = robot.dof_names();
        Self {
            joints: robot
                .actuated()
                .iter()
                .map(|&i| names[i].to_string())
                .collect(),
            links: robot.link_names().iter().map(|s| s.to_string()).collect(),
            frames: robot
                .physics()
                .model()
                .frames
                .iter()
                .map(|f| f.name.clone())
                .collect(),
            samples: Vec::new(),
        }
    }

    /// The poses of every frame of the robot now.
    pub fn frame_poses(robot: &SimRobot) -> Vec<LinkPose> {
        let physics = robot.physics();
        (0..physics.model().frames.len())
            .filter_map(|f| physics.frame_placement(f).ok())
            .map(|(p, r)| {
                let q = nalgebra::UnitQuaternion::from_matrix(&r);
                LinkPose {
                    position: [p.x, p.y, p.z],
                    quaternion: [q.i, q.j, q.k, q.w],
                }
            })
            .collect()
    }

    /// A joint's simulated and planned positions over the run, for plots.
    pub fn joint_series(&self, name: &str) -> Option<(Vec<f64>, Vec<f64>, Vec<f64>)> {
        let k = self.joints.iter().position(|j| j == name)?;
        Some((
            self.samples.iter().map(|s| s.t).collect(),
            self.samples.iter().map(|s| s.q_plan[k]).collect(),
            self.samples.iter().map(|s| s.q[k]).collect(),
        ))
    }
}
