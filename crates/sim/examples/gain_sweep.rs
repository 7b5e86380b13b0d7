//! How the default gains were chosen: every gain scaled by a factor, on
//! the synthetic stances of the tests (and on a planned gait if a
//! trajectory.csv is given), fell or not and the worst tracking RMS.
//!
//! `cargo run --release -p sim --example gain_sweep [-- out/trajectory.csv]`

#[path = "../tests/common/mod.rs"]
mod common;

use common::{BOTH_FEET, URDF, crouch, hold_csv, left_stance, planar_model, static_torques};
use sim::{SimConfig, Trajectory, track};

fn run(name: &str, traj: &Trajectory, cycles: usize) {
    println!("\n{name}");
    println!(
        "{:>8} {:>6} {:>4} {:>10} {:>10} {:>9}",
        "scale", "kd x", "ff", "fell at", "rms max", "dist"
    );
    for (scale, kd_extra, ff) in [
        (0.1, 1.0, 0.0),
        (0.1, 1.0, 1.0),
        (0.2, 1.0, 1.0),
        (0.5, 1.0, 0.0),
        (0.5, 1.0, 1.0),
        (1.0, 1.0, 0.0),
        (1.0, 1.0, 1.0),
        (2.0, 1.0, 1.0),
        (5.0, 1.0, 1.0),
        (10.0, 1.0, 1.0),
        (20.0, 1.0, 1.0),
        (1.0, 0.3, 1.0),
        (1.0, 3.0, 1.0),
        (1.0, 10.0, 1.0),
        (1.0, 20.0, 1.0),
        (1.0, 50.0, 1.0),
    ] {
        let mut config = SimConfig {
            cycles,
            ..SimConfig::default()
        };
        if let Ok(step) = std::env::var("SIM_STEP") {
            config.step = step.parse().unwrap();
        }
        config.scale_gains(scale);
        for g in config.gains.values_mut() {
            g.kd *= kd_extra;
        }
        config.feedforward = ff;
        let fell = |c: &SimConfig| match track(URDF, traj, c) {
            Ok(o) => (
                o.report
                    .fall
                    .as_ref()
                    .map_or("-".to_string(), |f| format!("{:.2} s", f.time_s)),
                o.report.tracking_rms_max_rad,
                o.report.distance_m,
            ),
            Err(e) => (format!("error: {e}"), f64::NAN, f64::NAN),
        };
        let (f, rms, d) = fell(&config);
        println!("{scale:>8} {kd_extra:>6} {ff:>4} {f:>10} {rms:>10.4} {d:>9.3}");
    }
    let held = SimConfig {
        cycles,
        pd_every_step: false,
        ..SimConfig::default()
    };
    let o = track(URDF, traj, &held).unwrap();
    println!(
        "default gains, torque held for 10 ms: fell {:?}, rms max {:.4}",
        o.report.fall.map(|f| f.time_s),
        o.report.tracking_rms_max_rad
    );
}

fn main() {
    let model = planar_model();
    let q = crouch(&model, 0.3);
    let stance = hold_csv(&model, &q, &static_torques(&model, &q, &BOTH_FEET), 21);
    run(
        "crouch a = 0.3 on both feet, 2 s",
        &Trajectory::parse(&stance, "crouch").unwrap(),
        10,
    );
    let q = left_stance(&model, 0.15, 0.35);
    let one = hold_csv(&model, &q, &static_torques(&model, &q, &BOTH_FEET[..2]), 21);
    run(
        "left leg stance (a = 0.15), right foot lifted, 2 s",
        &Trajectory::parse(&one, "one leg").unwrap(),
        10,
    );
    if let Some(path) = std::env::args().nth(1) {
        let traj = Trajectory::load(std::path::Path::new(&path)).unwrap();
        run(&format!("{path}, 10 cycles"), &traj, 10);
    }
}
