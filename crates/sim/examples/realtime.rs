//! How fast the simulation runs, without criterion: simulated seconds per
//! wall-clock second and time per physics step, on the crouched stance (or
//! on a trajectory.csv given as argument).  `mit-sim --physics` needs a
//! real-time factor above 1 at the configured step.
//!
//! `cargo run --release -p sim --example realtime [-- out/trajectory.csv]`

#[path = "../tests/common/mod.rs"]
mod common;

use common::{BOTH_FEET, URDF, crouch, hold_csv, planar_model, static_torques};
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
        None => {
            let model = planar_model();
            let q = crouch(&model, 0.3);
            let csv = hold_csv(&model, &q, &static_torques(&model, &q, &BOTH_FEET), 101);
            (
                "crouched stance".to_string(),
                Trajectory::parse(&csv, "stance").unwrap(),
            )
        }
    };
    for step in [1e-3, 5e-4, 2.5e-4] {
        let config = SimConfig {
            step,
            cycles: (10.0 / traj.cycle_time()).ceil() as usize,
            ..SimConfig::default()
        };
        let start = Instant::now();
        let out = track(URDF, &traj, &config).unwrap();
        let wall = start.elapsed().as_secs_f64();
        let sim = out.report.simulated_s;
        println!(
            "{name}, step {:.2} ms: {sim:.1} s simulated in {wall:.2} s, real-time factor {:.1}, \
             {:.1} us per step{}",
            step * 1e3,
            sim / wall,
            1e6 * wall / (sim / step),
            if out.report.fell { " (fell)" } else { "" }
        );
    }
}
