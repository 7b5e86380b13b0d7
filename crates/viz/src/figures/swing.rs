//! The swing feet's heel and toe paths, from the model's forward
//! kinematics: height against distance moved since lift-off, both feet
//! laid over each other, with the plan's height bound.

use gaitlog::Robot;

use crate::error::VizError;
use crate::grid::Column;
use crate::kinematics::swing_paths;
use crate::panel::{Guide, Line, Panel};
use crate::style::{BOUND, overlay_width, side_colour};
use crate::{Gait, Supports};

pub(crate) fn columns(gait: &Gait, robot: &Robot, bound: f64) -> Result<Vec<Column>, VizError> {
    let supports: &Supports = &gait.supports;
    let paths = swing_paths(gait.series, robot, supports)?.paths;
    let mut p = Panel::new("swing feet", "forward since lift-off (m)", "height (m)");
    for path in &paths {
        let mut line = Line::new(path.path.clone(), side_colour(path.side))
            .width(overlay_width(path.side))
            .labelled(path.point.replace('_', " "));
        if !path.point.ends_with("heel") {
            line = line.dashed();
        }
        p.lines.push(line);
        let peak = path
            .path
            .iter()
            .map(|q| q.1)
            .fold(f64::NEG_INFINITY, f64::max);
        p.notes.push(format!("{}: highest {peak:.3} m", path.point));
    }
    p.horizontal.push(Guide {
        at: bound,
        colour: BOUND,
        label: Some(format!("height bound {bound:.2} m")),
    });
    p.horizontal.push(Guide {
        at: 0.0,
        colour: crate::style::GUIDE,
        label: None,
    });
    Ok(vec![Column {
        title: gait.label.to_string(),
        panels: vec![p],
    }])
}
