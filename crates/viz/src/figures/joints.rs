//! Joint positions and torques over the cycle, one row per joint with
//! its twin, the contact modes shaded and their boundaries dashed (the
//! paper's Figure 4).

use crate::Gait;
use crate::error::VizError;
use crate::figures::pretty;
use crate::grid::Column;
use crate::panel::{Line, Panel};
use crate::samples::{colour_of, mode_bands, mode_guides, over_time, twins};

pub(crate) fn columns(gait: &Gait) -> Result<Vec<Column>, VizError> {
    let s = gait.series;
    let rows = twins(s);
    if rows.is_empty() {
        return Err(VizError::input("the series has no joint columns (J_q)"));
    }
    let mut out = Vec::new();
    for (part, what, unit) in [("q", "positions", "rad"), ("tau", "torques", "N m")] {
        let mut panels = Vec::new();
        for twin in &rows {
            let mut p = Panel::new(pretty(&twin.name), "t (s)", unit);
            p.bands = mode_bands(s);
            p.vertical = mode_guides(s);
            for (side, joint) in &twin.members {
                let col = s.require(&format!("{joint}_{part}"))?;
                let label = side.map_or(joint.as_str(), |sd| sd.name());
                p.lines
                    .push(Line::new(over_time(s, col), colour_of(*side)).labelled(label));
            }
            panels.push(p);
        }
        out.push(Column {
            title: format!(
                "{}: joint {what} (shaded: left / right support)",
                gait.label
            ),
            panels,
        });
    }
    Ok(out)
}
