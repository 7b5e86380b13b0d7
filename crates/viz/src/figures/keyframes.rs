//! A strip of stick figures at the cycle's transitions and each foot's
//! mid-swing (the paper's Figures 5 and 10), from the model's forward
//! kinematics, one metre as long across as up.

use gaitlog::Robot;

use crate::Gait;
use crate::error::VizError;
use crate::grid::Column;
use crate::kinematics::{key_frames, stick, stick_panel, swing_paths};

/// Half the width of ground each frame shows around the base, m, and
/// the height shown (the reference biped stands 1.2 m).
const HALF_WIDTH: f64 = 0.55;
const HEIGHT: (f64, f64) = (-0.05, 1.3);

pub(crate) fn columns(gait: &Gait, robot: &Robot) -> Result<Vec<Column>, VizError> {
    let s = gait.series;
    if s.modes.is_empty() {
        return Err(VizError::input("key frames need the series' contact modes"));
    }
    let peaks = swing_paths(s, robot, &gait.supports)?.peaks;
    let mut data = robot.workspace();
    let t0 = s.t()[0];
    let mut panels = Vec::new();
    for f in key_frames(s, &peaks) {
        let poses = robot.poses_at(&mut data, s, f.row, 0.0)?;
        let x = s.require("base_x")?[f.row];
        let t = s.t()[f.row] - t0;
        let title = format!("t = {t:.2} s: {}", f.label);
        let p = stick_panel(
            title,
            stick(robot, &poses, false),
            (x - HALF_WIDTH, x + HALF_WIDTH),
            HEIGHT,
        );
        panels.push(p);
    }
    Ok(vec![Column {
        title: gait.label.to_string(),
        panels,
    }])
}
