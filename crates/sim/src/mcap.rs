//! A simulated run as a log and as a series: the MCAP log in the layout of
//! the runtime's and the plan's (CONVENTIONS.md topics, through crates/
//! gaitlog), so that a simulated run, a real one and their plan open side
//! by side in Foxglove; and the run's columns in `trajectory.csv`'s names,
//! for the planned-against-simulated figure.
//!
//! Topics, one message per 100 Hz sample: `/tf` (every link, by forward
//! kinematics of the simulated state), `/joint_states` (simulated),
//! `/reference` (the plan's set-points), `/contact_forces` (the ground's
//! force on each link that touches it); `/robot_description` once and
//! `/events` at the start, each touchdown, a fall and the end.

use crate::log::SimLog;
use crate::report::Report;
use gaitlog::message::{self, ContactForce};
use gaitlog::topic::{CONTACT_FORCES, EVENTS, JOINT_STATES, REFERENCE, ROBOT_DESCRIPTION, TF};
use gaitlog::{GaitSeries, LogError, McapLog, Robot, RobotError, SeriesError};
use nalgebra::Isometry3;
use serde_json::{Value, json};
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

/// Why the log could not be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    #[error("the run's samples: {0}")]
    Series(#[from] SeriesError),
    #[error(transparent)]
    Log(#[from] LogError),
    #[error(transparent)]
    Robot(#[from] RobotError),
}

/// The simulated run's columns: `base_*` and `J_q, J_v, J_tau` of every
/// logged joint, one row per sample.
pub fn run_series(log: &SimLog) -> Result<GaitSeries, SeriesError> {
    let t: Vec<f64> = log.samples.iter().map(|s| s.t).collect();
    let mut columns = Vec::new();
    let base = |f: fn(&crate::BaseState) -> f64| {
        log.samples
            .iter()
            .map(|s| s.base.as_ref().map_or(0.0, f))
            .collect::<Vec<f64>>()
    };
    columns.push(("base_x".to_string(), base(|b| b.x)));
    columns.push(("base_z".to_string(), base(|b| b.z)));
    columns.push(("base_pitch".to_string(), base(|b| b.pitch)));
    for (k, name) in log.joints.iter().enumerate() {
        for (part, get) in [
            ("q", (|s, k| s.q[k]) as fn(&crate::LogSample, usize) -> f64),
            ("v", |s, k| s.v[k]),
            ("tau", |s, k| s.tau[k]),
        ] {
            let col = log.samples.iter().map(|s| get(s, k)).collect();
            columns.push((format!("{name}_{part}"), col));
        }
    }
    GaitSeries::from_columns(t, columns)
}

/// Writes the run's log to `path`; returns the messages written.
pub fn write_mcap(
    path: &Path,
    log: &SimLog,
    report: &Report,
    urdf: &str,
) -> Result<u64, WriteError> {
    let werr = |source| LogError::Write {
        path: path.to_path_buf(),
        source,
    };
    let werr = |e| WriteError::from(werr(e));
    let series = run_series(log)?;
    let robot = Robot::planar_for(urdf, &series)?;
    let file = File::create(path).map_err(|source| {
        WriteError::from(LogError::Create {
            path: path.to_path_buf(),
            source,
        })
    })?;
    let topics = [
        ROBOT_DESCRIPTION,
        TF,
        JOINT_STATES,
        REFERENCE,
        CONTACT_FORCES,
        EVENTS,
    ];
    let library = concat!("sim ", env!("CARGO_PKG_VERSION"));
    let mut out = McapLog::create(BufWriter::new(file), library, None, &topics).map_err(werr)?;
    let description = message::robot_description(urdf, "");
    out.put(ROBOT_DESCRIPTION.name, 0, &description)
        .map_err(werr)?;
    for (t, kind, reason) in events(report) {
        let ns = message::nanoseconds(t);
        let msg = message::event(ns, kind, &reason, Value::Null, json!({}));
        out.put(EVENTS.name, ns, &msg).map_err(werr)?;
    }
    let mut data = robot.workspace();
    for (row, s) in log.samples.iter().enumerate() {
        let ns = message::nanoseconds(s.t);
        let poses = robot.poses_at(&mut data, &series, row, 0.0)?;
        out.put(TF.name, ns, &transforms(&robot, &poses, ns))
            .map_err(werr)?;
        let names = log.joints.iter().map(String::as_str);
        let sim = names.clone().zip(&s.q).zip(&s.v).zip(&s.tau);
        let sim = sim.map(|(((n, &q), &v), &tau)| (n, q, v, tau));
        let msg = message::joint_states(ns, sim, json!({"sample": row}));
        out.put(JOINT_STATES.name, ns, &msg).map_err(werr)?;
        let plan = names.zip(&s.q_plan).zip(&s.v_plan).zip(&s.tau_plan);
        let plan = plan.map(|(((n, &q), &v), &tau)| (n, q, v, tau));
        let msg = message::joint_states(ns, plan, json!({"sample": row}));
        out.put(REFERENCE.name, ns, &msg).map_err(werr)?;
        let contacts = log
            .links
            .iter()
            .zip(&s.link_forces)
            .filter(|(_, f)| f[2] > 0.0);
        let contacts = contacts.map(|(name, &force)| ContactForce {
            name,
            position: None,
            force,
        });
        let msg = message::contact_forces(ns, contacts);
        out.put(CONTACT_FORCES.name, ns, &msg).map_err(werr)?;
    }
    out.finish().map_err(werr)
}

/// (time, kind, reason) of the run's events, in time order.
fn events(report: &Report) -> Vec<(f64, &'static str, String)> {
    let mut events = vec![(0.0, "start", format!("{} cycles planned", report.cycles))];
    for td in &report.touchdowns {
        let reason = format!("{:?} foot, step {:.3} m", td.foot, td.step_length_m);
        events.push((td.time_s, "touchdown", reason));
    }
    if let Some(f) = &report.fall {
        events.push((f.time_s, "fall", f.description.clone()));
    }
    events.push((
        report.simulated_s,
        "end",
        format!("{} cycles completed", report.completed_cycles),
    ));
    events.sort_by(|a, b| a.0.total_cmp(&b.0));
    events
}

/// The root link in the world, every other link in its parent (the
/// layout of every `/tf` of the project).
fn transforms(robot: &Robot, poses: &[Isometry3<f64>], ns: u64) -> Value {
    let links = robot.links();
    let list = links.iter().zip(poses).map(|(l, pose)| match l.parent {
        None => ("world", l.name.as_str(), *pose),
        Some(p) => (
            links[p].name.as_str(),
            l.name.as_str(),
            poses[p].inverse() * pose,
        ),
    });
    message::frame_transforms(ns, list)
}
