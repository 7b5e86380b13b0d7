//! What a plan looks like: `plots/` (the figures of the paper's Figures
//! 4, 5 and 10, and the symmetry at a glance), `walk.gif` (the stick figure
//! over several cycles) and `plan.mcap` (Foxglove: the URDF, link
//! transforms every 10 ms, joint states and contact forces), all from the
//! same series as `trajectory.csv`.

use super::PlannedGait;
use super::output::trajectory_csv;
use gaitlog::{GaitSeries, Mode, PlanLogOptions, Robot};
use std::path::{Path, PathBuf};
use viz::{FigureOptions, Gait};

/// Cycles in the animation and in the MCAP log.
pub const CYCLES: usize = 3;

/// The plan as the figures' series: the CSV's columns, the modes with
/// their feet on the ground, the period and the stride.
pub fn series(plan: &PlannedGait) -> Result<GaitSeries, gaitlog::SeriesError> {
    let modes = plan
        .trajectory
        .modes
        .iter()
        .zip(&plan.gait.spec.modes)
        .map(|(mt, spec)| {
            let on = |side: &str| spec.contacts.iter().any(|c| c.name.starts_with(side));
            Mode {
                name: spec.name.clone(),
                start: mt.start,
                end: mt.end(),
                left_contact: on("left_"),
                right_contact: on("right_"),
            }
        })
        .collect();
    GaitSeries::from_csv(&trajectory_csv(plan))?
        .with_modes(modes)?
        .with_cycle(plan.trajectory.duration(), plan.gait.config.stride_m)
}

fn options(plan: &PlannedGait) -> FigureOptions {
    FigureOptions {
        friction: plan.gait.config.friction,
        swing_height_bound: plan.gait.config.swing_height_max_m,
    }
}

/// Writes `dir/plots/*`, `dir/walk.gif` and `dir/plan.mcap`.
pub fn write_visuals(plan: &PlannedGait, dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let s = series(plan)?;
    let robot = Robot::planar_for(&plan.model.urdf, &s)?;
    let gait = Gait::new(plan.summary.gait, &s)?;
    let mut files = viz::write_plan_figures(&gait, &robot, &options(plan), &dir.join("plots"))?;
    files.push(viz::write_plan_animation(
        &gait,
        &robot,
        CYCLES,
        &dir.join("walk.gif"),
    )?);
    let log = gaitlog::write_plan_mcap(
        &dir.join("plan.mcap"),
        &s,
        &robot,
        &PlanLogOptions {
            cycles: CYCLES,
            urdf_path: String::new(),
        },
    )?;
    files.push(log.path);
    Ok(files)
}

/// Writes the side-by-side figures of two plans into `dir`.
pub fn write_comparison(
    symmetric: &PlannedGait,
    baseline: &PlannedGait,
    dir: &Path,
) -> anyhow::Result<Vec<PathBuf>> {
    let (a, b) = (series(symmetric)?, series(baseline)?);
    let robot = Robot::planar_for(&symmetric.model.urdf, &a)?;
    let (ga, gb) = (Gait::new("symmetric", &a)?, Gait::new("baseline", &b)?);
    Ok(viz::write_compare_figures(
        [&ga, &gb],
        &robot,
        &options(symmetric),
        dir,
    )?)
}
