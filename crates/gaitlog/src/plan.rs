//! `plan.mcap`: a planned gait as a log that plays in Foxglove with no
//! set-up: the URDF, every link's pose every sample (10 ms), the joint
//! states, the contact forces and an event at each mode change, on the
//! same topics as simulation and runtime logs, so that a run lays over
//! its plan.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use nalgebra::Isometry3;
use serde_json::{Value, json};

use crate::error::LogError;
use crate::message::{self, ContactForce};
use crate::robot::Robot;
use crate::series::GaitSeries;
use crate::topic::{CONTACT_FORCES, EVENTS, JOINT_STATES, PLAN_TOPICS, ROBOT_DESCRIPTION, TF};
use crate::writer::McapLog;

/// The name of the metadata record of a plan log.
pub const META_PLAN: &str = "plan";
/// The frame the root link is placed in.
pub const WORLD_FRAME: &str = "world";

/// How the plan is laid out in the log.
#[derive(Debug, Clone)]
pub struct PlanLogOptions {
    /// Cycles laid end to end (each shifted forward by the stride), so
    /// that a playback shows walking rather than one step.
    pub cycles: usize,
    /// Where the URDF came from, for `/robot_description` (may be empty).
    pub urdf_path: String,
}

impl Default for PlanLogOptions {
    fn default() -> Self {
        Self {
            cycles: 1,
            urdf_path: String::new(),
        }
    }
}

/// What was written.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanLog {
    pub path: PathBuf,
    /// Samples per topic (`/tf`, `/joint_states`, `/contact_forces`).
    pub samples: usize,
    pub events: usize,
    pub messages: u64,
}

/// Writes `series` (one cycle of a plan, with its modes) moved by
/// `robot` to `path`.
pub fn write_plan_mcap(
    path: &Path,
    series: &GaitSeries,
    robot: &Robot,
    options: &PlanLogOptions,
) -> Result<PlanLog, LogError> {
    robot.check(series)?;
    let werr = |source| LogError::Write {
        path: path.to_path_buf(),
        source,
    };
    let file = File::create(path).map_err(|source| LogError::Create {
        path: path.to_path_buf(),
        source,
    })?;
    let library = concat!("gaitlog ", env!("CARGO_PKG_VERSION"));
    let mut log =
        McapLog::create(BufWriter::new(file), library, None, &PLAN_TOPICS).map_err(werr)?;
    log.metadata(META_PLAN, plan_metadata(series, options))
        .map_err(werr)?;
    let description = message::robot_description(robot.urdf(), &options.urdf_path);
    log.put(ROBOT_DESCRIPTION.name, 0, &description)
        .map_err(werr)?;

    let cycles = options.cycles.max(1);
    let n = series.cycle_len();
    let t0 = series.t()[0];
    let mut data = robot.workspace();
    let (mut samples, mut events) = (0, 0);
    for c in 0..cycles {
        let offset = c as f64 * series.stride;
        let shift = c as f64 * series.period;
        let mut modes = series.modes.iter().enumerate().peekable();
        let rows = if c + 1 == cycles { series.len() } else { n };
        for row in 0..rows {
            let t = series.t()[row] - t0;
            while let Some((m, mode)) = modes.next_if(|(_, m)| m.start <= t + 1e-9) {
                let t_ns = message::nanoseconds(mode.start + shift);
                log.put(EVENTS.name, t_ns, &mode_event(series, m, c, t_ns))
                    .map_err(werr)?;
                events += 1;
            }
            let t_ns = message::nanoseconds(t + shift);
            let poses = robot.poses_at(&mut data, series, row, offset)?;
            log.put(TF.name, t_ns, &transforms(robot, &poses, t_ns))
                .map_err(werr)?;
            let extra = json!({"sample": row, "cycle": c, "base_x": series.column("base_x").map(|x| x[row] + offset)});
            log.put(
                JOINT_STATES.name,
                t_ns,
                &joint_states(series, row, t_ns, extra),
            )
            .map_err(werr)?;
            if let Some(v) = contact_forces(series, robot, &poses, row, t_ns) {
                log.put(CONTACT_FORCES.name, t_ns, &v).map_err(werr)?;
            }
            samples += 1;
        }
    }
    let messages = log.finish().map_err(werr)?;
    Ok(PlanLog {
        path: path.to_path_buf(),
        samples,
        events,
        messages,
    })
}

fn plan_metadata(series: &GaitSeries, options: &PlanLogOptions) -> BTreeMap<String, String> {
    let modes: Vec<Value> = series
        .modes
        .iter()
        .map(|m| json!({"name": m.name, "start": m.start, "end": m.end, "left_contact": m.left_contact, "right_contact": m.right_contact}))
        .collect();
    [
        ("period_s", series.period.to_string()),
        ("stride_m", series.stride.to_string()),
        ("cycles", options.cycles.max(1).to_string()),
        ("samples_per_cycle", series.cycle_len().to_string()),
        ("modes", Value::Array(modes).to_string()),
        ("version", env!("CARGO_PKG_VERSION").to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect()
}

/// The root link in the world; every other link in its parent link.
fn transforms(robot: &Robot, poses: &[Isometry3<f64>], t_ns: u64) -> Value {
    let links = robot.links();
    let list = links.iter().zip(poses).map(|(l, pose)| match l.parent {
        None => (WORLD_FRAME, l.name.as_str(), *pose),
        Some(p) => (
            links[p].name.as_str(),
            l.name.as_str(),
            poses[p].inverse() * pose,
        ),
    });
    message::frame_transforms(t_ns, list)
}

fn joint_states(series: &GaitSeries, row: usize, t_ns: u64, extra: Value) -> Value {
    let joints = series.joint_names();
    let value = |j: &str, part: &str| {
        series
            .column(&format!("{j}_{part}"))
            .map_or(0.0, |c| c[row])
    };
    let states = joints
        .iter()
        .map(|j| (j.as_str(), value(j, "q"), value(j, "v"), value(j, "tau")));
    message::joint_states(t_ns, states, extra)
}

/// `None` when the series carries no forces.
fn contact_forces(
    series: &GaitSeries,
    robot: &Robot,
    poses: &[Isometry3<f64>],
    row: usize,
    t_ns: u64,
) -> Option<Value> {
    let contacts = series.contact_names();
    if contacts.is_empty() {
        return None;
    }
    let part = |c: &str, axis: &str| {
        series
            .column(&format!("{c}_f{axis}"))
            .map_or(0.0, |f| f[row])
    };
    let list = contacts.iter().map(|c| ContactForce {
        name: c,
        position: robot.link_index(c).map(|i| {
            let p = poses[i].translation.vector;
            [p.x, p.y, p.z]
        }),
        force: [part(c, "x"), part(c, "y"), part(c, "z")],
    });
    Some(message::contact_forces(t_ns, list))
}

fn mode_event(series: &GaitSeries, m: usize, cycle: usize, t_ns: u64) -> Value {
    let mode = &series.modes[m];
    let reason = format!("{} begins: {}", mode.name, series.transition(m));
    let detail = json!({
        "mode": m, "name": mode.name, "cycle": cycle,
        "left_contact": mode.left_contact, "right_contact": mode.right_contact,
    });
    message::event(t_ns, "mode", &reason, detail, Value::Null)
}
