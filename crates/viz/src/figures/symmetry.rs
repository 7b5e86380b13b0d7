//! What symmetry means, at a glance: each left-leg joint over the left
//! support phase laid over its right twin over the right support phase,
//! both from touch-down, with the RMS difference between them.  The
//! support intervals are inputs (a three-mode gait's left support wraps
//! through the cycle's end).

use gaitlog::Side;

use crate::Gait;
use crate::error::VizError;
use crate::figures::pretty;
use crate::grid::Column;
use crate::panel::{Line, Panel};
use crate::samples::{colour_of, over_interval, rms_difference, twins};
use crate::style::overlay_width;

pub(crate) fn columns(gait: &Gait) -> Result<Vec<Column>, VizError> {
    let s = gait.series;
    let pairs: Vec<_> = twins(s)
        .into_iter()
        .filter(|t| t.members.len() == 2)
        .collect();
    if pairs.is_empty() {
        return Err(VizError::input(
            "the series has no left/right joint pairs (left_J_q, right_J_q)",
        ));
    }
    let mut panels = Vec::new();
    for twin in pairs {
        let mut p = Panel::new(pretty(&twin.name), "time since touch-down (s)", "rad");
        let mut tracks = Vec::new();
        for (side, joint) in &twin.members {
            let Some(side) = side else { continue };
            let col = s.require(&format!("{joint}_q"))?;
            let points = over_interval(s, gait.supports.get(*side), col);
            let label = format!("{} over {} support", side.name(), side.name());
            let line =
                Line::new(points.clone(), colour_of(Some(*side))).width(overlay_width(*side));
            p.lines.push(line.labelled(label));
            tracks.push((*side, points));
        }
        let find = |side: Side| {
            tracks
                .iter()
                .find(|(s, _)| *s == side)
                .map(|(_, p)| p.as_slice())
        };
        if let (Some(l), Some(r)) = (find(Side::Left), find(Side::Right))
            && let Some(rms) = rms_difference(l, r)
        {
            p.notes.push(format!("RMS difference {rms:.4} rad"));
        }
        panels.push(p);
    }
    Ok(vec![Column {
        title: gait.label.to_string(),
        panels,
    }])
}
