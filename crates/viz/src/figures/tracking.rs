//! Planned against simulated joint positions over a run (the paper's
//! Figure 6): one panel per joint, the plan (repeating cycle after cycle)
//! dashed under the simulation, with the RMS tracking error.

use gaitlog::{GaitSeries, Side};

use crate::error::VizError;
use crate::figures::pretty;
use crate::grid::Column;
use crate::panel::{Guide, Line, Panel};
use crate::samples::{colour_of, over_time, rms_difference, twins};
use crate::style::{BODY, GUIDE};

pub(crate) fn columns(plan: &GaitSeries, run: &GaitSeries) -> Result<Vec<Column>, VizError> {
    let rows = twins(plan);
    if rows.is_empty() {
        return Err(VizError::input("the plan has no joint columns (J_q)"));
    }
    let t0 = run.t()[0];
    let end = run.t()[run.len() - 1] - t0;
    let cycles = if plan.period > 0.0 {
        (end / plan.period).ceil() as usize
    } else {
        0
    };
    let boundaries: Vec<Guide> = (0..cycles)
        .flat_map(|c| {
            plan.modes
                .iter()
                .map(move |m| m.start + c as f64 * plan.period)
        })
        .filter(|&t| t > 0.0 && t <= end)
        .map(|at| Guide {
            at,
            colour: GUIDE,
            label: None,
        })
        .collect();
    let mut out = Vec::new();
    for side in Side::BOTH {
        let mut panels = Vec::new();
        for twin in &rows {
            let Some((_, joint)) = twin.members.iter().find(|(s, _)| *s == Some(side)) else {
                continue;
            };
            let name = format!("{joint}_q");
            let measured = over_time(run, run.require(&name)?);
            plan.require(&name)?;
            let planned: Vec<(f64, f64)> = measured
                .iter()
                .filter_map(|&(t, _)| Some((t, plan.periodic_value(&name, t)?)))
                .collect();
            let mut p = Panel::new(
                format!("{} {}", side.name(), pretty(&twin.name)),
                "t (s)",
                "rad",
            );
            p.vertical = boundaries.clone();
            p.lines
                .push(Line::new(planned.clone(), BODY).dashed().labelled("plan"));
            p.lines
                .push(Line::new(measured.clone(), colour_of(Some(side))).labelled("simulated"));
            if let Some(rms) = rms_difference(&measured, &planned) {
                p.notes.push(format!("RMS tracking error {rms:.4} rad"));
            }
            panels.push(p);
        }
        out.push(Column {
            title: format!("{} leg", side.name()),
            panels,
        });
    }
    Ok(out)
}
