//! The base over the cycle: height, pitch and forward speed, the modes
//! shaded.

use crate::Gait;
use crate::error::VizError;
use crate::grid::Column;
use crate::panel::{Line, Panel};
use crate::samples::{mode_bands, mode_guides, over_time};
use crate::style::ACCENT;

pub(crate) fn columns(gait: &Gait) -> Result<Vec<Column>, VizError> {
    let s = gait.series;
    let mut panels = Vec::new();
    for (column, title, unit) in [
        ("base_z", "height", "m"),
        ("base_pitch", "pitch", "rad"),
        ("base_vx", "forward speed", "m/s"),
    ] {
        let values = s.require(column)?;
        let mut p = Panel::new(format!("{title} ({column})"), "t (s)", unit);
        p.bands = mode_bands(s);
        p.vertical = mode_guides(s);
        p.lines.push(Line::new(over_time(s, values), ACCENT));
        // Over one cycle: a closing row would count its start twice.
        let cycle = &values[..s.cycle_len()];
        let mean = cycle.iter().sum::<f64>() / cycle.len() as f64;
        p.notes.push(format!("mean {mean:.4} {unit}"));
        panels.push(p);
    }
    if s.period > 0.0 {
        let speed = s.stride / s.period;
        panels[2]
            .notes
            .push(format!("stride / period = {speed:.4} m/s"));
    }
    Ok(vec![Column {
        title: gait.label.to_string(),
        panels,
    }])
}
