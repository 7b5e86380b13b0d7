//! The bus map (`models/can.toml`): which joint is which driver, with what
//! ranges, and how joint quantities map to the actuator's.
//!
//! Joint side (URDF, trajectories) and actuator side (the protocol) differ
//! by a direction sign, a zero offset and a gear ratio:
//! `q = direction * p / gear + zero_offset`, `tau = direction * gear * t`,
//! gains scale with `gear^2`.

mod parse;

use std::path::Path;
use std::time::Duration;

use serde::Deserialize;

use crate::error::{ConfigError, DecodeError};
use crate::frame::Frame;
use crate::protocol::{
    Command, EncodedCommand, MotorRanges, Range, Reply, Special, decode_reply, encode_command,
};
use crate::sim::{DEFAULT_STEP, DEFAULT_WATCHDOG};

/// Settings of the simulated drivers (`[sim]`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimSettings {
    /// Silence after which a driver zeroes its command; 0 disables.
    #[serde(default = "default_watchdog_ms")]
    pub watchdog_ms: f64,
    /// Integration step of the joint models, microseconds.
    #[serde(default = "default_step_us")]
    pub step_us: u64,
}

fn default_watchdog_ms() -> f64 {
    DEFAULT_WATCHDOG.as_secs_f64() * 1e3
}
fn default_step_us() -> u64 {
    DEFAULT_STEP.as_micros() as u64
}

impl Default for SimSettings {
    fn default() -> Self {
        Self {
            watchdog_ms: default_watchdog_ms(),
            step_us: default_step_us(),
        }
    }
}

impl SimSettings {
    pub fn watchdog(&self) -> Option<Duration> {
        (self.watchdog_ms > 0.0).then(|| Duration::from_secs_f64(self.watchdog_ms / 1e3))
    }
    pub fn step(&self) -> Duration {
        Duration::from_micros(self.step_us)
    }
}

/// The simulated mechanics of one joint (`[joint.sim]`), actuator side.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSim {
    /// kg m^2 at the actuator output.
    #[serde(default = "default_inertia")]
    pub inertia: f32,
    /// N m s/rad at the actuator output.
    #[serde(default = "default_damping")]
    pub damping: f32,
    /// Joint-side position the simulation starts at, rad.
    #[serde(default)]
    pub initial_position: f32,
    /// Torque saturation of the driver, N m; default the preset's T_MAX.
    #[serde(default)]
    pub torque_limit: Option<f32>,
}

fn default_inertia() -> f32 {
    0.02
}
fn default_damping() -> f32 {
    0.05
}

impl Default for JointSim {
    fn default() -> Self {
        Self {
            inertia: default_inertia(),
            damping: default_damping(),
            initial_position: 0.0,
            torque_limit: None,
        }
    }
}

/// One joint's driver, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct JointConfig {
    /// The URDF joint name.
    pub name: String,
    pub can_id: u8,
    pub master_id: u16,
    pub preset: String,
    /// The preset's ranges with this joint's overrides applied.
    pub ranges: MotorRanges,
    pub reply_len: usize,
    /// +1 or -1.
    pub direction: f32,
    /// Joint angle at which the actuator reads zero, rad.
    pub zero_offset: f32,
    /// Reduction between actuator output and joint (1 when direct).
    pub gear_ratio: f32,
    /// Rated torque at the joint, N m.
    pub rated_torque: f32,
    /// Joint range, rad.
    pub limits: Range,
    /// Default gains at the joint, N m/rad and N m s/rad.
    pub kp: f32,
    pub kd: f32,
    pub sim: JointSim,
}

/// Joint-side state from a reply.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointState {
    pub q: f32,
    pub v: f32,
    pub tau: f32,
}

impl JointConfig {
    /// Actuator position for joint position `q`.
    pub fn motor_position(&self, q: f32) -> f32 {
        self.direction * (q - self.zero_offset) * self.gear_ratio
    }

    /// The actuator command for a joint-side target: positions, velocities
    /// and torques through direction and gear, gains divided by `gear^2`.
    pub fn command(&self, q: f32, v: f32, kp: f32, kd: f32, tau: f32) -> Command {
        let g = self.gear_ratio;
        Command {
            p: self.motor_position(q),
            v: self.direction * v * g,
            kp: kp / (g * g),
            kd: kd / (g * g),
            t: self.direction * tau / g,
        }
    }

    /// The frame for an actuator command, and what encoding clamped.
    pub fn command_frame(&self, c: &Command) -> (Frame, EncodedCommand) {
        let e = encode_command(c, &self.ranges);
        (Frame::from_parts(self.can_id.into(), e.data, 8), e)
    }

    /// The frame for a special (mode) command to this joint's driver.
    pub fn special_frame(&self, s: Special) -> Frame {
        Frame::from_parts(self.can_id.into(), s.bytes(), 8)
    }

    /// Joint-side state from an actuator reply.
    pub fn joint_state(&self, r: &Reply) -> JointState {
        let g = self.gear_ratio;
        JointState {
            q: self.direction * r.p / g + self.zero_offset,
            v: self.direction * r.v / g,
            tau: self.direction * r.t * g,
        }
    }
}

/// The whole bus map.
#[derive(Debug, Clone, PartialEq)]
pub struct BusMap {
    pub bitrate: Option<u32>,
    pub sim: SimSettings,
    pub joints: Vec<JointConfig>,
}

impl BusMap {
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses and validates; `path` only names the source in messages.
    pub fn parse(text: &str, path: &Path) -> Result<Self, ConfigError> {
        parse::bus_map(text, path)
    }

    pub fn joint(&self, name: &str) -> Option<&JointConfig> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// Index of the joint whose driver has CAN id `can_id`.
    pub fn index_of_can_id(&self, can_id: u8) -> Option<usize> {
        self.joints.iter().position(|j| j.can_id == can_id)
    }

    /// The distinct ids replies arrive on: the filter for the runtime.
    pub fn reply_ids(&self) -> Vec<u16> {
        let mut ids: Vec<u16> = self.joints.iter().map(|j| j.master_id).collect();
        ids.sort_unstable();
        ids.dedup();
        ids
    }

    /// The ids the drivers listen on: the filter for simulated drivers.
    pub fn command_ids(&self) -> Vec<u16> {
        self.joints.iter().map(|j| u16::from(j.can_id)).collect()
    }

    /// Decodes a reply received from the bus: which joint it is from and
    /// what it says.  Errors name the problem: a CAN id that is no master
    /// id, a motor id that is not on the map (or replies to another master),
    /// a wrong DLC.
    pub fn decode_reply(&self, frame: &Frame) -> Result<(usize, Reply), DecodeError> {
        if !self.joints.iter().any(|j| j.master_id == frame.id()) {
            return Err(DecodeError::UnexpectedCanId { can_id: frame.id() });
        }
        let Some(&id) = frame.data().first() else {
            return Err(DecodeError::WrongDlc {
                frame: "reply",
                got: 0,
                expected: "6 or 8",
            });
        };
        let i = self
            .joints
            .iter()
            .position(|j| j.can_id == id && j.master_id == frame.id())
            .ok_or(DecodeError::UnknownMotor { id })?;
        Ok((i, decode_reply(frame.data(), &self.joints[i].ranges)?))
    }
}
