//! Ground reaction forces per foot (its contact points summed, world
//! frame) with the friction cone's bound |fx| <= mu fz drawn either side
//! of zero, so that a force that leaves the cone shows.

use gaitlog::Side;

use crate::Gait;
use crate::error::VizError;
use crate::grid::Column;
use crate::panel::{Line, Panel};
use crate::samples::{contact_points, mode_bands, mode_guides, over_time};
use crate::style::{ACCENT, BOUND, side_colour};

/// Normal forces below this (N) carry no friction ratio.
const LOADED: f64 = 1.0;

pub(crate) fn columns(gait: &Gait, friction: f64) -> Result<Vec<Column>, VizError> {
    let s = gait.series;
    let n = s.len();
    let mut panels = Vec::new();
    for side in Side::BOTH {
        let points = contact_points(s, side)?;
        let sum = |axis: &str| -> Vec<f64> {
            let mut total = vec![0.0; n];
            for c in points
                .iter()
                .filter_map(|p| s.column(&format!("{p}_f{axis}")))
            {
                total.iter_mut().zip(c).for_each(|(t, v)| *t += v);
            }
            total
        };
        let (fx, fz) = (sum("x"), sum("z"));
        let bound = |sign: f64| fz.iter().map(|f| sign * friction * f).collect::<Vec<_>>();
        let mut p = Panel::new(
            format!("{} foot ({})", side.name(), points.join(" + ")),
            "t (s)",
            "N",
        );
        p.bands = mode_bands(s);
        p.vertical = mode_guides(s);
        p.lines
            .push(Line::new(over_time(s, &fz), side_colour(side)).labelled("normal fz"));
        p.lines
            .push(Line::new(over_time(s, &fx), ACCENT).labelled("tangential fx"));
        let cone = format!("±μ fz (μ = {friction})");
        p.lines.push(
            Line::new(over_time(s, &bound(1.0)), BOUND)
                .dashed()
                .labelled(cone),
        );
        p.lines
            .push(Line::new(over_time(s, &bound(-1.0)), BOUND).dashed());
        let ratio = fx
            .iter()
            .zip(&fz)
            .filter(|(_, z)| **z > LOADED)
            .map(|(x, z)| x.abs() / z)
            .fold(None, |m: Option<f64>, r| Some(m.map_or(r, |m| m.max(r))));
        if let Some(r) = ratio {
            p.notes
                .push(format!("peak |fx| / fz = {r:.3} (μ = {friction})"));
        }
        panels.push(p);
    }
    Ok(vec![Column {
        title: gait.label.to_string(),
        panels,
    }])
}
