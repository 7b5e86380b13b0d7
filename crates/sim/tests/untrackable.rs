//! A gait that cannot be tracked falls, and the report says so: the
//! crouched stance that the default gains hold (tests/tracking.rs), with
//! every gain cut to a tenth and no feedforward.  Measured: it falls at
//! 0.87 s, the base pitching backward past the 0.6 rad threshold.

mod common;

use common::{BOTH_FEET, URDF, crouch, hold_csv, planar_model, static_torques};
use sim::{FallReason, SimConfig, Trajectory, track};

fn stance() -> Trajectory {
    let model = planar_model();
    let q = crouch(&model, 0.3);
    let tau = static_torques(&model, &q, &BOTH_FEET);
    Trajectory::parse(&hold_csv(&model, &q, &tau, 21), "stance").unwrap()
}

#[test]
fn gains_cut_to_a_tenth_without_feedforward_fall() {
    let mut config = SimConfig::default();
    config.scale_gains(0.1);
    config.feedforward = 0.0;
    let out = track(URDF, &stance(), &config).unwrap();
    let r = &out.report;
    println!("{r}");
    assert!(r.fell);
    let fall = r.fall.as_ref().unwrap();
    assert!(fall.time_s > 0.0 && fall.time_s < 2.0);
    assert!(
        matches!(
            fall.reason,
            FallReason::BaseTooLow { .. }
                | FallReason::Pitch { .. }
                | FallReason::LinkContact { .. }
        ),
        "{:?}",
        fall.reason
    );
    // The run stops at the fall, and the report covers only what ran.
    assert!((r.simulated_s - fall.time_s).abs() < 1e-9);
    assert!(r.completed_cycles < r.cycles);
    assert!((out.log.samples.last().unwrap().t - fall.time_s).abs() <= 0.01);
    // summary.json says it in words too.
    let json = serde_json::to_value(r).unwrap();
    assert_eq!(json["fell"], true);
    assert!(json["fall"]["description"].as_str().unwrap().len() > 10);
    assert!(json["fall"]["reason"]["kind"].is_string());
}

/// With `stop_on_fall = false` the run goes on, and the first fall is the
/// one reported.
#[test]
fn the_first_fall_is_reported_when_the_run_goes_on() {
    let mut config = SimConfig::default();
    config.scale_gains(0.1);
    config.feedforward = 0.0;
    config.fall.stop_on_fall = false;
    config.cycles = 6;
    let r = track(URDF, &stance(), &config).unwrap().report;
    assert!(r.fell);
    assert!(r.fall.as_ref().unwrap().time_s < 1.2);
    assert!(
        (r.simulated_s - 1.2).abs() < 1e-6,
        "ran {} s",
        r.simulated_s
    );
}
