//! The report of a tracked run: what `dircon simulate` prints and writes to
//! `summary.json`.  Key names follow CONVENTIONS.md where the planner
//! already has them (`specific_resistance`, `peak_torque_nm`,
//! `step_length_m {left, right}`, `support_duration_s {left, right}`), so
//! a plan's summary and its simulation's compare key by key.

use crate::fall::Fall;
use crate::gait::{Side, Stance, Touchdown};
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt;

/// One value per leg; `None` when the run gave none (no step, no
/// complete support phase).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct PerSide {
    pub left: Option<f64>,
    pub right: Option<f64>,
}

impl PerSide {
    /// `|left - right| / mean`, the relative asymmetry.
    pub fn asymmetry(&self) -> Option<f64> {
        let (l, r) = (self.left?, self.right?);
        let mean = 0.5 * (l + r);
        (mean.abs() > 1e-9).then(|| (l - r).abs() / mean.abs())
    }
}

/// The step lengths of one gait cycle (a cycle holds one step per leg).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleSteps {
    pub cycle: usize,
    pub left: Option<f64>,
    pub right: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PeakTorque {
    pub overall: f64,
    pub joint: String,
    pub joints: BTreeMap<String, f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    pub fell: bool,
    pub fall: Option<Fall>,
    /// Cycles asked for, and whole cycles played before the end or a fall.
    pub cycles: usize,
    pub completed_cycles: usize,
    pub cycle_time_s: f64,
    pub simulated_s: f64,
    pub physics_step_s: f64,
    /// Base x travelled, against `cycles` times the planned stride.
    pub distance_m: f64,
    pub planned_distance_m: f64,
    pub distance_ratio: Option<f64>,
    pub stride_m: f64,
    /// RMS of simulated minus planned position at the 100 Hz samples, rad.
    pub tracking_rms_rad: BTreeMap<String, f64>,
    pub tracking_rms_max_rad: f64,
    /// Mean step length per leg (see [`crate::gait`]), m.
    pub step_length_m: PerSide,
    pub step_length_asymmetry: Option<f64>,
    pub step_lengths_per_cycle: Vec<CycleSteps>,
    /// Mean duration of the complete stance phases of each foot, s.
    pub support_duration_s: PerSide,
    pub peak_torque_nm: PeakTorque,
    /// `E` of equation 9: integral of sum |tau omega| dt, J.
    pub energy_j: f64,
    /// `E / (M g d)`, with `d` the distance walked.
    pub specific_resistance: Option<f64>,
    pub touchdowns: Vec<Touchdown>,
    pub stances: Vec<Stance>,
}

/// Mean step length of a side, and the steps by cycle.
pub(crate) fn steps(touchdowns: &[Touchdown], cycle_time: f64) -> (PerSide, Vec<CycleSteps>) {
    let mean = |side: Side| {
        let v: Vec<f64> = touchdowns
            .iter()
            .filter(|t| t.foot == side)
            .map(|t| t.step_length_m)
            .collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    let mut per_cycle: Vec<CycleSteps> = Vec::new();
    for t in touchdowns {
        let cycle = (t.time_s / cycle_time).floor().max(0.0) as usize;
        if per_cycle.last().is_none_or(|c| c.cycle != cycle) {
            per_cycle.push(CycleSteps {
                cycle,
                left: None,
                right: None,
            });
        }
        if let Some(c) = per_cycle.last_mut() {
            match t.foot {
                Side::Left => c.left = Some(t.step_length_m),
                Side::Right => c.right = Some(t.step_length_m),
            }
        }
    }
    (
        PerSide {
            left: mean(Side::Left),
            right: mean(Side::Right),
        },
        per_cycle,
    )
}

/// Mean duration of each foot's complete stance phases.
pub(crate) fn support_durations(stances: &[Stance]) -> PerSide {
    let mean = |side: Side| {
        let v: Vec<f64> = stances
            .iter()
            .filter(|s| s.foot == side && s.complete)
            .filter_map(|s| Some(s.end_s? - s.start_s))
            .collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    PerSide {
        left: mean(Side::Left),
        right: mean(Side::Right),
    }
}

fn opt(x: Option<f64>, unit: &str) -> String {
    x.map_or("-".to_string(), |v| format!("{v:.4} {unit}"))
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.fall {
            Some(fall) => writeln!(
                f,
                "FELL at t = {:.3} s (cycle {}): {}",
                fall.time_s,
                (fall.time_s / self.cycle_time_s) as usize,
                fall.description
            )?,
            None => writeln!(f, "walked {} cycles without falling", self.completed_cycles)?,
        }
        writeln!(
            f,
            "distance      {:.4} m of {:.4} m planned ({} x {:.4} m){}",
            self.distance_m,
            self.planned_distance_m,
            self.cycles,
            self.stride_m,
            self.distance_ratio
                .map_or(String::new(), |r| format!(", {:.1} %", 100.0 * r))
        )?;
        writeln!(
            f,
            "step length   left {}  right {}  asymmetry {}",
            opt(self.step_length_m.left, "m"),
            opt(self.step_length_m.right, "m"),
            self.step_length_asymmetry
                .map_or("-".into(), |a| format!("{:.1} %", 100.0 * a))
        )?;
        writeln!(
            f,
            "support       left {}  right {}",
            opt(self.support_duration_s.left, "s"),
            opt(self.support_duration_s.right, "s")
        )?;
        writeln!(
            f,
            "peak torque   {:.3} N m ({})",
            self.peak_torque_nm.overall, self.peak_torque_nm.joint
        )?;
        writeln!(
            f,
            "energy        {:.3} J, specific resistance {}",
            self.energy_j,
            self.specific_resistance
                .map_or("-".into(), |s| format!("{s:.3}"))
        )?;
        writeln!(f, "tracking RMS (rad):")?;
        for (name, rms) in &self.tracking_rms_rad {
            writeln!(f, "  {name:<18} {rms:.5}")?;
        }
        Ok(())
    }
}
