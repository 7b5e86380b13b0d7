//! Simulated drivers backed by one physics world: the robot of a URDF in
//! crates/sim's rapier model, every driver of the bus map moving its joint
//! (`mit-sim --physics`).  The drivers keep their firmware behaviour
//! ([`SimDriver`]: watchdog, PD law at the driver's step, saturation); only
//! what the torque moves changes, from one rigid inertia per joint to the
//! whole robot on the ground, so the replies are the simulated robot's
//! joint states and `runtime --iface vcan0` walks it.
//!
//! Each driver steps at the physics step, so its PD law runs at the
//! physics rate on the state the world has at that step.
//!
//! The robot hangs on a [`Gantry`] until every driver of a planned joint
//! has been commanded the gait's first sample (position and velocity of
//! the trajectory's first row, within two quantisation steps of the
//! protocol): the runtime sends exactly that in the first period of its
//! stream, after its start sequence brought the legs to the first pose.
//! It is then released into the plan's initial state, as the offline
//! simulation starts, and watched for a fall.

use std::path::Path;
use std::time::Duration;

use serde::{Deserialize, Serialize};
use sim::{
    ActuatorMap, BaseState, Fall, FallDetector, FallReason, Gantry, SharedRobot, SimConfig,
    SimError, Trajectory, planar_robot,
};
use thiserror::Error;

use super::{JointModel, Mode, SimDriver};
use crate::config::BusMap;

/// World time between two samples of [`PhysicsSummary::base_trace`], s.
const TRACE_PERIOD: f64 = 0.01 - 1e-9;

/// One driver's joint in the shared world (actuator units).
pub struct PhysicsJoint(pub sim::JointHandle);

impl JointModel for PhysicsJoint {
    fn step(&mut self, torque: f32, dt: f32) {
        self.0.step(torque, dt);
    }
    fn position(&self) -> f32 {
        self.0.position()
    }
    fn velocity(&self) -> f32 {
        self.0.velocity()
    }
}

#[derive(Debug, Error)]
pub enum PhysicsError {
    #[error("{0}")]
    Sim(#[from] SimError),
    #[error("cannot read {what} {}: {source}", path.display())]
    Read {
        what: &'static str,
        path: std::path::PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("joint {joint} of the robot has no driver on the bus map: every joint needs one")]
    NoDriver { joint: String },
    #[error("the trajectory's joint {joint} has no driver on the bus map")]
    NotOnBus { joint: String },
}

/// The gait's first sample as one planned driver receives it (actuator
/// side) and how close a command must come to count as it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct StartCue {
    driver: usize,
    p: f32,
    v: f32,
    tol_p: f32,
    tol_v: f32,
}

/// What happened to the simulated robot, for `mit-sim`'s summary.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PhysicsSummary {
    /// Whether the gait's first sample arrived and the robot walked free.
    pub released: bool,
    /// World time of the release, s.
    pub release_time_s: Option<f64>,
    /// World time at the end, s.
    pub simulated_s: f64,
    /// Base x travelled since the release, m.
    pub distance_m: f64,
    pub fell: bool,
    /// The first fall after the release (its time is world time).
    pub fall: Option<Fall>,
    /// The base at the end.
    pub base: Option<BaseState>,
    /// The largest delay of the world behind the server's clock that the
    /// watch saw (the clock read after the world caught up with it), s: a
    /// world that cannot keep up with its clock is not the robot the
    /// controller thinks it drives.
    pub max_lag_s: f64,
    /// `[t, x, z, pitch]` of the base every 10 ms of world time from the
    /// release on: how far it had walked at any moment (e.g. at the end
    /// of the controller's stream, before it stands the robot down).
    pub base_trace: Vec<[f64; 4]>,
}

impl PhysicsSummary {
    /// Base x travelled from the release to world time `t`, m.
    pub fn distance_at(&self, t: f64) -> Option<f64> {
        let first = self.base_trace.first()?;
        let at = self.base_trace.iter().take_while(|s| s[0] <= t).last()?;
        Some(at[1] - first[1])
    }
}

impl std::fmt::Display for PhysicsSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.release_time_s, &self.fall) {
            (None, _) => write!(f, "the gait never started: the robot stayed on the gantry")?,
            (Some(t), None) => write!(
                f,
                "released at {t:.3} s, walked {:.3} m in {:.3} s without falling",
                self.distance_m,
                self.simulated_s - t
            )?,
            (Some(t), Some(fall)) => write!(
                f,
                "released at {t:.3} s, FELL at {:.3} s ({:.3} s after the release): {}",
                fall.time_s,
                fall.time_s - t,
                fall.description
            )?,
        }
        write!(
            f,
            "; world at most {:.1} ms behind the drivers' clock",
            1e3 * self.max_lag_s
        )
    }
}

/// The world behind the drivers, watched from the server loop.
pub struct PhysicsRobot {
    shared: SharedRobot,
    gantry: Gantry,
    cues: Vec<StartCue>,
    fall: FallDetector,
    summary: PhysicsSummary,
    /// What the world was built from, to measure its speed.
    urdf: String,
    config: SimConfig,
}

/// Reads a file for [`PhysicsRobot::load`], naming it in the error.
fn read(what: &'static str, path: &Path) -> Result<String, PhysicsError> {
    std::fs::read_to_string(path).map_err(|source| PhysicsError::Read {
        what,
        path: path.to_path_buf(),
        source,
    })
}

impl PhysicsRobot {
    /// The robot of the URDF at `urdf`, playing the trajectory at
    /// `trajectory`, simulated as the TOML at `config` says (built-in
    /// defaults without one), with one driver per joint of `map`.
    pub fn load(
        map: &BusMap,
        urdf: &Path,
        trajectory: &Path,
        config: Option<&Path>,
    ) -> Result<(Self, Vec<SimDriver>), PhysicsError> {
        let text = read("the URDF", urdf)?;
        let traj = Trajectory::load(trajectory).map_err(SimError::from)?;
        let config = match config {
            Some(path) => SimConfig::load(path)?,
            None => SimConfig::real_time(),
        };
        Self::new(map, &text, &traj, &config)
    }

    pub fn new(
        map: &BusMap,
        urdf: &str,
        trajectory: &Trajectory,
        config: &SimConfig,
    ) -> Result<(Self, Vec<SimDriver>), PhysicsError> {
        let mut robot = planar_robot(urdf, config)?;
        let names: Vec<String> = robot.dof_names().iter().map(|s| s.to_string()).collect();
        if let Some(&joint) = robot
            .actuated()
            .iter()
            .find(|&&i| map.joint(&names[i]).is_none())
        {
            let joint = names[joint].clone();
            return Err(PhysicsError::NoDriver { joint });
        }
        let mut cues = Vec::new();
        for t in &trajectory.joints {
            let (driver, j) = map
                .joints
                .iter()
                .enumerate()
                .find(|(_, j)| j.name == t.name)
                .ok_or_else(|| PhysicsError::NotOnBus {
                    joint: t.name.clone(),
                })?;
            let c = j.command(t.q[0] as f32, t.v[0] as f32, 0.0, 0.0, 0.0);
            cues.push(StartCue {
                driver,
                p: c.p.clamp(j.ranges.p.min, j.ranges.p.max),
                v: c.v.clamp(j.ranges.v.min, j.ranges.v.max),
                tol_p: 2.0 * j.ranges.p.step(16),
                tol_v: 2.0 * j.ranges.v.step(12),
            });
        }
        let gantry = Gantry::new(&robot, trajectory, config)?;
        let (mut q, v) = (robot.positions().to_vec(), vec![0.0; names.len()]);
        for j in &map.joints {
            q[robot.joint_index(&j.name)?] = f64::from(j.sim.initial_position);
        }
        robot.set_state(&q, &v)?;
        gantry.hang(&mut robot)?;
        let fall = FallDetector::new(&config.fall, &robot)?;
        let shared = SharedRobot::new(robot);
        let mut drivers = Vec::with_capacity(map.joints.len());
        for j in &map.joints {
            let actuator = ActuatorMap {
                direction: j.direction.into(),
                zero_offset: j.zero_offset.into(),
                gear_ratio: j.gear_ratio.into(),
            };
            let handle = shared.joint(&j.name, actuator)?;
            let mut driver = SimDriver::with_model(j, map, Box::new(PhysicsJoint(handle)));
            // The world moves once a physics step: finer driver steps
            // would evaluate the PD law again on the same state.
            driver.set_step(Duration::from_secs_f64(config.step));
            drivers.push(driver);
        }
        let me = Self {
            shared,
            gantry,
            cues,
            fall,
            summary: PhysicsSummary::default(),
            urdf: urdf.to_string(),
            config: config.clone(),
        };
        Ok((me, drivers))
    }

    /// Called by the server after every frame and idle wake-up (`now`: the
    /// server's clock): releases the robot when the gait starts, then looks
    /// for a fall.
    pub fn watch(&mut self, now: Duration, drivers: &[SimDriver]) {
        let s = &mut self.summary;
        let (gantry, fall, cues) = (&self.gantry, &self.fall, &self.cues);
        let diverged = self.shared.diverged();
        self.shared.with(|robot| {
            let t = robot.time();
            s.max_lag_s = s.max_lag_s.max(now.as_secs_f64() - t);
            s.simulated_s = t;
            s.base = robot.base();
            if !s.released {
                if cues.iter().all(|c| cue_met(c, drivers)) && gantry.release(robot).is_ok() {
                    s.released = true;
                    s.release_time_s = Some(t);
                    if let Some(b) = robot.base() {
                        s.base_trace.push([t, b.x, b.z, b.pitch]);
                    }
                }
                return;
            }
            s.distance_m = robot.base().map_or(0.0, |b| b.x) - gantry.pose[0];
            if let Some(b) = robot.base()
                && s.base_trace.last().is_none_or(|l| t >= l[0] + TRACE_PERIOD)
            {
                s.base_trace.push([t, b.x, b.z, b.pitch]);
            }
            if s.fall.is_none() {
                let reason = if diverged {
                    Some(FallReason::Diverged)
                } else {
                    fall.check(robot)
                };
                s.fall = reason.map(|r| Fall::new(t, r));
                s.fell = s.fall.is_some();
            }
        });
    }

    /// The physics step, s.
    pub fn step(&self) -> f64 {
        self.config.step
    }

    /// [`real_time_factor`] of this world's robot and settings.
    pub fn real_time_factor(&self, steps: u32) -> Result<f64, SimError> {
        real_time_factor(&self.urdf, &self.config, steps)
    }

    pub fn summary(&self) -> &PhysicsSummary {
        &self.summary
    }

    /// Writes the summary as JSON to `path`.
    pub fn write_summary(&self, path: &Path) -> std::io::Result<()> {
        let json = serde_json::to_string_pretty(&self.summary).map_err(std::io::Error::other)?;
        std::fs::write(path, json + "\n")
    }
}

/// Whether the driver of `c` is in motor mode, with gains, commanded the
/// gait's first sample.
fn cue_met(c: &StartCue, drivers: &[SimDriver]) -> bool {
    drivers.get(c.driver).is_some_and(|d| {
        let cmd = d.command();
        d.mode() == Mode::Motor
            && cmd.kp > 0.0
            && (cmd.p - c.p).abs() <= c.tol_p
            && (cmd.v - c.v).abs() <= c.tol_v
    })
}

/// How many times faster than real time the world of `urdf` steps under
/// `config` here, measured on `steps` steps of the robot on its gantry:
/// `mit-sim` prints it when it starts, so that a run on a machine too
/// slow for the physics (an emulated VM) is known as such.
pub fn real_time_factor(urdf: &str, config: &SimConfig, steps: u32) -> Result<f64, SimError> {
    let mut robot = planar_robot(urdf, config)?;
    robot.hold_base(Some([0.0, sim::gantry::GANTRY_HEIGHT, 0.0]))?;
    let start = std::time::Instant::now();
    for _ in 0..steps {
        robot.step()?;
    }
    let wall = start.elapsed().as_secs_f64().max(1e-9);
    Ok(f64::from(steps) * config.step / wall)
}
