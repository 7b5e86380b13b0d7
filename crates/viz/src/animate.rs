//! Animated stick figures (GIF, plotters' gif backend): a plan walked
//! for several cycles (each shifted forward by the stride), or a
//! simulated run as it went, optionally over its plan's ghost.  The
//! camera is fixed, so the robot is seen to travel.

use std::path::{Path, PathBuf};

use gaitlog::robot::Workspace;
use gaitlog::{GaitSeries, Robot};
use nalgebra::Isometry3;
use plotters::prelude::*;

use crate::error::VizError;
use crate::font;
use crate::kinematics::{stick, stick_panel};
use crate::panel;

/// Frame size (px) and period: 25 frames a second, in real time.
pub const ANIMATION_SIZE: (u32, u32) = (800, 450);
pub const FRAME_MS: u32 = 40;
const MARGIN_X: f64 = 0.6;
const HEIGHT: (f64, f64) = (-0.05, 1.3);

/// One picture: the robot, perhaps a ghost behind it, and a caption.
pub(crate) struct Still {
    pub poses: Vec<Isometry3<f64>>,
    pub ghost: Option<Vec<Isometry3<f64>>>,
    pub title: String,
}

/// The row of one cycle nearest to cycle time `t`.
pub(crate) fn nearest_row(series: &GaitSeries, rows: usize, t: f64) -> usize {
    let t0 = series.t()[0];
    let k = series.t()[..rows].partition_point(|&s| s - t0 < t);
    match k {
        0 => 0,
        k if k >= rows => rows - 1,
        k if (series.t()[k] - t0 - t) < (t - (series.t()[k - 1] - t0)) => k,
        k => k - 1,
    }
}

/// Writes the stills as a GIF at `path`.
pub(crate) fn write_gif(robot: &Robot, stills: &[Still], path: &Path) -> Result<PathBuf, VizError> {
    font::ensure()?;
    if stills.is_empty() {
        return Err(VizError::input("an animation needs at least one frame"));
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| VizError::Create {
            path: dir.to_path_buf(),
            source,
        })?;
    }
    let xs = stills
        .iter()
        .flat_map(|s| s.poses.iter().map(|p| p.translation.vector.x));
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let drawn = |message: String| VizError::Draw {
        path: path.to_path_buf(),
        message,
    };
    let root = BitMapBackend::gif(path, ANIMATION_SIZE, FRAME_MS)
        .map_err(|e| drawn(e.to_string()))?
        .into_drawing_area();
    for still in stills {
        let mut lines = match &still.ghost {
            Some(g) => stick(robot, g, true),
            None => Vec::new(),
        };
        lines.extend(stick(robot, &still.poses, false));
        let p = stick_panel(
            still.title.clone(),
            lines,
            (lo - MARGIN_X, hi + MARGIN_X),
            HEIGHT,
        );
        root.fill(&WHITE).map_err(|e| drawn(e.to_string()))?;
        panel::draw(&root, &p).map_err(drawn)?;
        root.present().map_err(|e| drawn(e.to_string()))?;
    }
    Ok(path.to_path_buf())
}

/// Frames every [`FRAME_MS`] over `cycles` cycles of a plan.
pub(crate) fn plan_stills(
    gait: &crate::Gait,
    robot: &Robot,
    cycles: usize,
) -> Result<Vec<Still>, VizError> {
    let s = gait.series;
    robot.check(s)?;
    if s.period <= 0.0 {
        return Err(VizError::input("the plan's period is not positive"));
    }
    let rows = s.cycle_len();
    let step = FRAME_MS as f64 / 1000.0;
    let frames = (cycles as f64 * s.period / step).round() as usize;
    let mut data = robot.workspace();
    let mut out = Vec::with_capacity(frames);
    for k in 0..frames {
        let t = k as f64 * step;
        let c = (t / s.period).floor();
        let tc = t - c * s.period;
        let row = nearest_row(s, rows, tc);
        let poses = robot.poses_at(&mut data, s, row, c * s.stride)?;
        let mode = s
            .mode_at(tc)
            .map_or(String::new(), |m| format!(", {}", s.modes[m].name));
        let title = format!(
            "{}: t = {t:.2} s, cycle {} of {cycles}{mode}",
            gait.label,
            c as usize + 1
        );
        out.push(Still {
            poses,
            ghost: None,
            title,
        });
    }
    Ok(out)
}

/// Frames every [`FRAME_MS`] over a run, with the plan's ghost.
pub(crate) fn run_stills(
    label: &str,
    run: &GaitSeries,
    plan: Option<&GaitSeries>,
    robot: &Robot,
) -> Result<Vec<Still>, VizError> {
    robot.check(run)?;
    if let Some(p) = plan {
        robot.check(p)?;
    }
    let t0 = run.t()[0];
    let span = run.t()[run.len() - 1] - t0;
    let step = FRAME_MS as f64 / 1000.0;
    let frames = (span / step).floor() as usize + 1;
    let mut data = robot.workspace();
    let mut out = Vec::with_capacity(frames);
    for k in 0..frames {
        let t = k as f64 * step;
        let row = nearest_row(run, run.len(), t);
        let poses = robot.poses_at(&mut data, run, row, 0.0)?;
        let ghost = match plan {
            Some(p) => Some(planned_poses(robot, &mut data, p, t)?),
            None => None,
        };
        let behind = if plan.is_some() {
            " (plan in grey)"
        } else {
            ""
        };
        out.push(Still {
            poses,
            ghost,
            title: format!("{label}: t = {t:.2} s{behind}"),
        });
    }
    Ok(out)
}

/// The plan's pose at time `t` of a run: its cycle repeated, shifted a
/// stride a cycle, interpolated between samples.
fn planned_poses(
    robot: &Robot,
    data: &mut Workspace,
    plan: &GaitSeries,
    t: f64,
) -> Result<Vec<Isometry3<f64>>, VizError> {
    let q: Vec<f64> = robot
        .q_columns()
        .iter()
        .map(|c| plan.periodic_value(c, t).unwrap_or(0.0))
        .collect();
    Ok(robot.link_poses(data, &q)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ghost of a plan at a sample's time (in any cycle) is the
    /// sample's pose, a stride on per cycle.
    #[test]
    fn the_plan_ghost_is_the_plan_repeated() {
        let plan = gaitlog::synthetic::SyntheticGait::default()
            .series()
            .unwrap();
        let robot = Robot::planar_for(include_str!("../../../models/biped.urdf"), &plan).unwrap();
        let mut data = robot.workspace();
        for (row, cycle) in [(0, 0), (17, 0), (40, 1), (71, 2)] {
            let t = plan.t()[row] + cycle as f64 * plan.period;
            let ghost = planned_poses(&robot, &mut data, &plan, t).unwrap();
            let exact = robot
                .poses_at(&mut data, &plan, row, cycle as f64 * plan.stride)
                .unwrap();
            for (g, e) in ghost.iter().zip(&exact) {
                let d = (g.translation.vector - e.translation.vector).norm();
                assert!(d < 1e-9, "row {row} cycle {cycle}: {d}");
            }
        }
    }
}
