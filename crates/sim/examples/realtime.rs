//! How fast the simulation runs, without criterion: simulated seconds per
//! wall-clock second and time per physics step, with how well the run
//! tracked, for each physics step and solver setting, on the planned gait
//! of tests/data (or a trajectory.csv given as argument).  `mit-sim
//! --physics` needs a real-time factor above 1 at its step.
//!
//! `cargo run --release -p sim --example realtime [-- out/trajectory.csv]`

#[path = "../tests/common/mod.rs"]
mod common;

use common::{PLANNED_GAIT, URDF};
use sim::{SimConfig, Trajectory, track};
use std::time::Instant;

fn main() {
    let (name, traj) = match std::env::args().nth(1) {
        Some(path) => {
            let t = Trajectory::load(std::path::Path::new(&path)).unwrap_or_else(|e| {
                eprintln!("{e}");
                std::process::exit(2)
            });
            (path, t)
        }
        None => (
            "planned gait".to_string(),
            Trajectory::parse(PLANNED_GAIT, "planned gait").unwrap(),
        ),
    };
    let cycles = (5.0 / traj.cycle_time()).ceil() as usize;
    for (step, iterations) in [(1e-3, 4), (1e-3, 2), (1e-3, 1), (5e-4, 4), (5e-4, 1)] {
        let config = SimConfig {
            step,
            solver_iterations: iterations,
            cycles,
            ..SimConfig::default()
        };
        let start = Instant::now();
        let out = track(URDF, &traj, &config).unwrap();
        let wall = start.elapsed().as_secs_f64();
        let r = &out.report;
        let sim = r.simulated_s;
        println!(
            "{name}, step {:.2} ms, {iterations} solver iterations: {sim:.1} s in {wall:.2} s, \
             real-time factor {:.1}, {:.1} us per step; {}, {:.3} of the planned distance, \
             tracking RMS max {:.4} rad",
            step * 1e3,
            sim / wall,
            1e6 * wall / (sim / step),
            if r.fell { "FELL" } else { "walked" },
            r.distance_ratio.unwrap_or(f64::NAN),
            r.tracking_rms_max_rad,
        );
    }
}
