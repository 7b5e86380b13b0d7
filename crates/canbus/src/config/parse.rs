//! From TOML text to a validated [`BusMap`]: the raw serde shapes, and the
//! checks that turn a bad file into an error naming the joint and the key.

use std::collections::HashMap;
use std::path::Path;

use serde::Deserialize;

use super::{BusMap, JointConfig, JointSim, SimSettings};
use crate::error::ConfigError;
use crate::protocol::{PRESETS, Range, preset};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMap {
    #[serde(default)]
    bus: RawBus,
    #[serde(default)]
    sim: SimSettings,
    #[serde(default)]
    joint: Vec<RawJoint>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawBus {
    bitrate: Option<u32>,
    #[serde(default)]
    master_id: u16,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJoint {
    name: String,
    can_id: u8,
    master_id: Option<u16>,
    preset: String,
    reply_len: Option<usize>,
    #[serde(default = "one")]
    direction: f32,
    #[serde(default)]
    zero_offset: f32,
    #[serde(default = "one")]
    gear_ratio: f32,
    rated_torque: f32,
    limits: [f32; 2],
    kp: f32,
    kd: f32,
    #[serde(default)]
    ranges: RawRanges,
    #[serde(default)]
    sim: JointSim,
}

fn one() -> f32 {
    1.0
}

/// Per-joint overrides of the preset, each `[min, max]`.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawRanges {
    p: Option<[f32; 2]>,
    v: Option<[f32; 2]>,
    kp: Option<[f32; 2]>,
    kd: Option<[f32; 2]>,
    t: Option<[f32; 2]>,
}

/// Parses and validates a bus map; `path` only names the source in messages.
pub(super) fn bus_map(text: &str, path: &Path) -> Result<BusMap, ConfigError> {
    let raw: RawMap = toml::from_str(text).map_err(|e| ConfigError::Parse {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    if raw.joint.is_empty() {
        return Err(ConfigError::Empty);
    }
    if !(raw.sim.watchdog_ms >= 0.0 && raw.sim.watchdog_ms.is_finite()) {
        return Err(invalid("[sim]", "watchdog_ms", "must be 0 or more"));
    }
    if raw.sim.step_us == 0 || raw.sim.step_us > 10_000 {
        return Err(invalid("[sim]", "step_us", "must be 1 to 10000"));
    }
    let joints = raw
        .joint
        .into_iter()
        .map(|j| joint(j, raw.bus.master_id))
        .collect::<Result<Vec<_>, _>>()?;
    let mut names = HashMap::new();
    let mut ids: HashMap<u8, &str> = HashMap::new();
    for j in &joints {
        if names.insert(j.name.as_str(), ()).is_some() {
            return Err(ConfigError::DuplicateName {
                name: j.name.clone(),
            });
        }
        if let Some(first) = ids.insert(j.can_id, &j.name) {
            return Err(ConfigError::DuplicateCanId {
                can_id: j.can_id.into(),
                first: first.to_string(),
                second: j.name.clone(),
            });
        }
    }
    // Many joints may share a master id, but a driver listening on a
    // master id would take the other drivers' replies for commands.
    for j in &joints {
        if let Some(k) = joints.iter().find(|k| u16::from(k.can_id) == j.master_id) {
            return Err(ConfigError::DuplicateCanId {
                can_id: j.master_id,
                first: format!("{} (master id)", j.name),
                second: k.name.clone(),
            });
        }
    }
    Ok(BusMap {
        bitrate: raw.bus.bitrate,
        sim: raw.sim,
        joints,
    })
}

fn invalid(joint: &str, field: &'static str, reason: impl Into<String>) -> ConfigError {
    ConfigError::Invalid {
        joint: joint.to_string(),
        field,
        reason: reason.into(),
    }
}

fn finite(j: &str, field: &'static str, x: f32) -> Result<f32, ConfigError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(invalid(j, field, "must be a finite number"))
    }
}

fn joint(r: RawJoint, bus_master: u16) -> Result<JointConfig, ConfigError> {
    let n = r.name.as_str();
    if n.is_empty() {
        return Err(invalid("(unnamed)", "name", "must not be empty"));
    }
    let p = preset(&r.preset).ok_or_else(|| ConfigError::UnknownPreset {
        joint: r.name.clone(),
        preset: r.preset.clone(),
        known: PRESETS
            .iter()
            .map(|p| p.name)
            .collect::<Vec<_>>()
            .join(", "),
    })?;
    let mut ranges = p.ranges;
    let o = &r.ranges;
    for (slot, over) in [
        (&mut ranges.p, o.p),
        (&mut ranges.v, o.v),
        (&mut ranges.kp, o.kp),
        (&mut ranges.kd, o.kd),
        (&mut ranges.t, o.t),
    ] {
        if let Some([min, max]) = over {
            *slot = Range::new(min, max);
        }
    }
    ranges.validate().map_err(|source| ConfigError::Range {
        joint: r.name.clone(),
        source,
    })?;
    let master_id = r.master_id.unwrap_or(bus_master);
    if master_id > crate::frame::MAX_STANDARD_ID {
        return Err(invalid(n, "master_id", "must be a standard 11-bit id"));
    }
    if r.can_id == 0 {
        return Err(invalid(n, "can_id", "0 is not a driver id"));
    }
    let reply_len = r.reply_len.unwrap_or(p.reply_len);
    if reply_len != 6 && reply_len != 8 {
        return Err(invalid(n, "reply_len", "must be 6 or 8"));
    }
    if r.direction != 1.0 && r.direction != -1.0 {
        return Err(invalid(n, "direction", "must be 1 or -1"));
    }
    let gear = finite(n, "gear_ratio", r.gear_ratio)?;
    if gear <= 0.0 {
        return Err(invalid(n, "gear_ratio", "must be above 0"));
    }
    let limits = Range::new(
        finite(n, "limits", r.limits[0])?,
        finite(n, "limits", r.limits[1])?,
    );
    if limits.min >= limits.max {
        return Err(invalid(n, "limits", "lower limit must be below the upper"));
    }
    for (field, x) in [("kp", r.kp), ("kd", r.kd), ("rated_torque", r.rated_torque)] {
        if finite(n, field, x)? < 0.0 {
            return Err(invalid(n, field, "must not be negative"));
        }
    }
    let s = &r.sim;
    if finite(n, "sim.inertia", s.inertia)? <= 0.0 {
        return Err(invalid(n, "sim.inertia", "must be above 0"));
    }
    if finite(n, "sim.damping", s.damping)? < 0.0 {
        return Err(invalid(n, "sim.damping", "must not be negative"));
    }
    finite(n, "sim.initial_position", s.initial_position)?;
    if let Some(t) = s.torque_limit
        && !(t.is_finite() && t > 0.0)
    {
        return Err(invalid(n, "sim.torque_limit", "must be above 0"));
    }
    let j = JointConfig {
        name: r.name.clone(),
        can_id: r.can_id,
        master_id,
        preset: r.preset,
        ranges,
        reply_len,
        direction: r.direction,
        zero_offset: finite(n, "zero_offset", r.zero_offset)?,
        gear_ratio: gear,
        rated_torque: r.rated_torque,
        limits,
        kp: r.kp,
        kd: r.kd,
        sim: r.sim,
    };
    // The whole joint range must be reachable in the protocol's position
    // field, or commands near the limits would be clamped.
    for q in [limits.min, limits.max] {
        let p = j.motor_position(q);
        if !j.ranges.p.contains(p) {
            return Err(invalid(
                n,
                "limits",
                format!(
                    "joint position {q} rad is actuator position {p} rad, outside the \
                     preset's P range [{}, {}]",
                    j.ranges.p.min, j.ranges.p.max
                ),
            ));
        }
    }
    Ok(j)
}
