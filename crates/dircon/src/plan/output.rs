//! The files of `dircon plan` (CONVENTIONS.md): `trajectory.csv` at 100
//! Hz, `solution.json` (every knot of every mode, by name) and
//! `summary.json`.

use super::PlannedGait;
use crate::transcription::Trajectory;
use serde_json::{Map, Value, json};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
// The layout's names and period are the reader's (gaitlog), so that what
// is written here is what the simulator and the runtime read.
use gaitlog::trajectory::{BASE_COLUMNS, SAMPLE_PERIOD};

/// The base's positions among `BASE_COLUMNS`; its rates follow them.
const BASE: &[&str] = BASE_COLUMNS.split_at(3).0;
const CONTACT_POINTS: [&str; 4] = ["left_heel", "left_toe", "right_heel", "right_toe"];

/// The name of each force slot of mode `m`, as `frame.axis`.
fn slot_names(plan: &PlannedGait, m: usize) -> Vec<(String, &'static str)> {
    plan.problem().layout.slots[m]
        .iter()
        .map(|s| (plan.model.frames[s.frame].name.clone(), s.axis.name()))
        .collect()
}

/// The sample times of one cycle: every 10 ms from 0, and the period
/// itself when it falls on the grid (so that the file closes the cycle).
pub fn sample_times(duration: f64) -> Vec<f64> {
    // Durations come from solved time steps: 0.72 may be 0.7199999999.
    let n = (duration / SAMPLE_PERIOD + 1e-6).floor() as usize;
    (0..=n).map(|k| k as f64 * SAMPLE_PERIOD).collect()
}

/// `trajectory.csv`: `t`, the base, `J_q, J_v, J_tau` per actuated joint,
/// then the heel and toe forces (`_fx`, `_fz`; zero off the ground; the
/// horizontal force of a flat foot is carried by its heel row).
pub fn trajectory_csv(plan: &PlannedGait) -> String {
    let model = &plan.model;
    let names = model.velocity_names();
    let actuated = &plan.gait.spec.actuated;
    let mut header = vec!["t".to_string()];
    header.extend(BASE_COLUMNS.map(String::from));
    for j in actuated {
        header.extend(["q", "v", "tau"].map(|s| format!("{j}_{s}")));
    }
    for p in CONTACT_POINTS {
        header.extend(["fx", "fz"].map(|s| format!("{p}_{s}")));
    }
    let mut out = header.join(",");
    out.push('\n');
    let traj: &Trajectory = &plan.trajectory;
    let base_index: Vec<usize> = BASE
        .iter()
        .map(|b| names.iter().position(|n| n == b).unwrap_or(0))
        .collect();
    for t in sample_times(traj.duration()) {
        let (q, v) = traj.state(t);
        let u = traj.input(t);
        let (mode, forces) = traj.forces(t);
        let mut row = vec![t];
        row.extend(base_index.iter().map(|&i| q[i]));
        row.extend(base_index.iter().map(|&i| v[i]));
        for (j, &i) in plan.problem().actuated_v.iter().enumerate() {
            row.extend([q[i], v[i], u[j]]);
        }
        let slots = slot_names(plan, mode);
        for p in CONTACT_POINTS {
            for axis in ["x", "z"] {
                let f = slots
                    .iter()
                    .position(|(frame, a)| frame == p && *a == axis)
                    .map_or(0.0, |s| forces[s]);
                row.push(f);
            }
        }
        let line: Vec<String> = row.iter().map(|x| format!("{x:.9}")).collect();
        let _ = writeln!(out, "{}", line.join(","));
    }
    out
}

fn named(names: &[String], values: &[f64]) -> Value {
    let m: Map<String, Value> = names
        .iter()
        .zip(values)
        .map(|(n, v)| (n.clone(), json!(v)))
        .collect();
    Value::Object(m)
}

/// `solution.json`: per mode its time step, start, and every knot (q, v,
/// a by coordinate name; u by joint; forces by `frame.axis`), the
/// collocation-point forces and velocity corrections, the impulses and the
/// extra variables (footholds, slack).
pub fn solution_json(plan: &PlannedGait) -> Value {
    let names = plan.model.velocity_names();
    let actuated = &plan.gait.spec.actuated;
    let traj = &plan.trajectory;
    let modes: Vec<Value> = traj
        .modes
        .iter()
        .enumerate()
        .map(|(m, mt)| {
            let slots: Vec<String> = slot_names(plan, m)
                .into_iter()
                .map(|(f, a)| format!("{f}.{a}"))
                .collect();
            let knots: Vec<Value> = mt
                .knots
                .iter()
                .map(|k| {
                    json!({
                        "t": k.t,
                        "q": named(&names, k.q.as_slice()),
                        "v": named(&names, k.v.as_slice()),
                        "a": named(&names, k.a.as_slice()),
                        "u": named(actuated, k.u.as_slice()),
                        "lambda": named(&slots, k.lambda.as_slice()),
                    })
                })
                .collect();
            json!({
                "name": plan.gait.spec.modes[m].name,
                "h": mt.h,
                "start": mt.start,
                "end": mt.end(),
                "knots": knots,
                "lambda_bar": mt.lambda_bar.iter().map(|l| named(&slots, l.as_slice())).collect::<Vec<_>>(),
                "gamma": mt.gamma.iter().map(|g| named(&slots, g.as_slice())).collect::<Vec<_>>(),
            })
        })
        .collect();
    let impulses: Vec<Value> = traj
        .impulses
        .iter()
        .enumerate()
        .map(|(t, imp)| {
            let slots: Vec<String> = slot_names(plan, t + 1)
                .into_iter()
                .map(|(f, a)| format!("{f}.{a}"))
                .collect();
            named(&slots, imp.as_slice())
        })
        .collect();
    let extras: Map<String, Value> = traj
        .extras
        .iter()
        .map(|(n, v)| (n.clone(), json!(v)))
        .collect();
    json!({
        "gait": plan.summary.gait,
        "modes": modes,
        "impulses": impulses,
        "extras": extras,
    })
}

/// Writes the three files into `dir` (created if missing); returns their
/// paths.
pub fn write_all(plan: &PlannedGait, dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let files = [
        ("trajectory.csv", trajectory_csv(plan)),
        (
            "solution.json",
            serde_json::to_string_pretty(&solution_json(plan)).map_err(std::io::Error::other)?,
        ),
        (
            "summary.json",
            serde_json::to_string_pretty(&plan.summary).map_err(std::io::Error::other)?,
        ),
    ];
    let mut paths = Vec::new();
    for (name, text) in files {
        let path = dir.join(name);
        std::fs::write(&path, text)?;
        paths.push(path);
    }
    Ok(paths)
}
