//! A trajectory mapped onto the simulated robot: which trajectory joint
//! drives which robot joint, with which gains, from which initial state;
//! and every driver's set-point at a row.  Names are checked here, so that
//! a plan for another robot or a typo in the gains is an error, not a
//! joint silently held at zero.

use crate::config::SimConfig;
use crate::driver::SetPoint;
use crate::error::{Result, SimError};
use crate::robot::{BaseState, SimRobot};
use crate::trajectory::{BASE_COLUMNS, Trajectory};

/// The trajectory mapped onto the robot's joints.
pub(crate) struct Plan<'a> {
    pub trajectory: &'a Trajectory,
    /// Every actuated joint of the robot, and the trajectory's joint
    /// driving it (`None`: held at zero).
    pub joints: Vec<usize>,
    pub tracks: Vec<Option<usize>>,
    gains: Vec<(f64, f64)>,
    base: Vec<&'a [f64]>,
    /// The initial state, robot order (base included).
    pub q0: Vec<f64>,
    pub v0: Vec<f64>,
}

impl<'a> Plan<'a> {
    pub fn new(robot: &SimRobot, trajectory: &'a Trajectory, config: &SimConfig) -> Result<Self> {
        let names: Vec<String> = robot.dof_names().iter().map(|s| s.to_string()).collect();
        for j in &trajectory.joints {
            if robot.joint_index(&j.name).is_err() {
                return Err(SimError::UnknownTrajectoryJoint(j.name.clone()));
            }
        }
        check_gain_names(robot, config)?;
        let base = BASE_COLUMNS
            .iter()
            .map(|&c| {
                trajectory
                    .base_column(c)
                    .ok_or(SimError::MissingBaseColumn(c))
            })
            .collect::<Result<Vec<_>>>()?;
        let joints = robot.actuated();
        let mut tracks = Vec::new();
        let mut gains = Vec::new();
        for &j in &joints {
            let name = &names[j];
            tracks.push(trajectory.joints.iter().position(|t| &t.name == name));
            let g = config.gains_for(name).ok_or_else(|| {
                SimError::ConfigInvalid(format!("no gains for joint {name} (gains.{name})"))
            })?;
            gains.push((g.kp, g.kd));
        }
        let mut q0 = vec![0.0; names.len()];
        let mut v0 = vec![0.0; names.len()];
        for (k, coord) in ["base_x", "base_z", "base_pitch"].iter().enumerate() {
            let i = robot.physics().dof_index(coord)?;
            q0[i] = base[k][0];
            v0[i] = base[k + 3][0];
        }
        for (&j, t) in joints.iter().zip(&tracks) {
            if let Some(t) = t {
                q0[j] = trajectory.joints[*t].q[0];
                v0[j] = trajectory.joints[*t].v[0];
            }
        }
        Ok(Self {
            trajectory,
            joints,
            tracks,
            gains,
            base,
            q0,
            v0,
        })
    }

    /// Every actuated joint's set-point at trajectory row `row`.
    pub fn setpoints(&self, row: usize, feedforward: f64) -> Vec<SetPoint> {
        self.tracks
            .iter()
            .zip(&self.gains)
            .map(|(t, &(kp, kd))| match t {
                Some(t) => {
                    let j = &self.trajectory.joints[*t];
                    SetPoint {
                        q: j.q[row],
                        v: j.v[row],
                        kp,
                        kd,
                        tau: feedforward * j.tau[row],
                    }
                }
                None => SetPoint::hold(0.0, kp, kd),
            })
            .collect()
    }

    pub fn base_at(&self, row: usize, dx: f64) -> BaseState {
        let b = |k: usize| self.base[k][row];
        BaseState {
            x: b(0) + dx,
            z: b(1),
            pitch: b(2),
            vx: b(3),
            vz: b(4),
            pitch_rate: b(5),
        }
    }
}

/// Every gain key must name a joint of the URDF (locked ones included),
/// in full or without its side prefix: a typo would silently use defaults.
fn check_gain_names(robot: &SimRobot, config: &SimConfig) -> Result<()> {
    let model = robot.physics().model();
    let known: Vec<&str> = model
        .joints
        .iter()
        .map(|j| j.name.as_str())
        .chain(model.locked.iter().map(|(n, _)| n.as_str()))
        .collect();
    for key in config.gains.keys() {
        let matches = known.iter().any(|n| {
            n == key || [n.strip_prefix("left_"), n.strip_prefix("right_")].contains(&Some(key))
        });
        if !matches {
            return Err(SimError::ConfigInvalid(format!(
                "gains.{key}: no joint of the robot is called `{key}` (with or without left_/right_)"
            )));
        }
    }
    Ok(())
}
