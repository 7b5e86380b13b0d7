//! What "the runtime walked the simulated robot" means, for the tests that
//! drive the physics over a bus (runtime_walk.rs, vcan.rs).

use canbus::sim::physics::PhysicsSummary;

/// Checks shared with tests/vcan.rs: the robot was released when the
/// stream began, did not fall while it lasted, walked about the planned
/// distance; the runtime's log has the cycles streamed, no fault, and
/// measured joints that followed the plan.  The bound on each joint's
/// tracking RMS in the runtime's log is 0.15 rad: measured over the bus,
/// hip and knee 0.010-0.015 rad, right ankle 0.011, left ankle 0.027 to
/// 0.11 from run to run (the runtime's samples lag the physics by up to a
/// period, and the left ankle's error varies with where in the physics
/// step the release falls; not understood further).
pub fn assert_walked(
    physics: &PhysicsSummary,
    report: &runtime::report::Report,
    cycle_s: f64,
    stride_m: f64,
    cycles: u32,
) {
    println!("physics: {physics}");
    let release = physics.release_time_s.expect("the robot was released");
    let stream_end = release + f64::from(cycles) * cycle_s;
    if let Some(f) = &physics.fall {
        assert!(
            f.time_s >= stream_end,
            "fell {:.3} s into the stream of {:.3} s: {}",
            f.time_s - release,
            stream_end - release,
            f.description
        );
    }
    let walked = physics.distance_at(stream_end).expect("a base trace");
    let planned = f64::from(cycles) * stride_m;
    println!("walked {walked:.3} m of {planned:.3} m planned over the stream");
    assert!(
        (walked - planned).abs() <= 0.2 * planned,
        "walked {walked:.3} m, planned {planned:.3} m"
    );
    assert!(report.faults.is_empty(), "{:?}", report.faults);
    let streamed = report.cycles_streamed.unwrap_or(0.0);
    assert!(
        (streamed - f64::from(cycles)).abs() < 0.05,
        "{streamed} cycles streamed"
    );
    for j in &report.joints {
        println!("  {:<16} tracking RMS {:?} rad", j.name, j.tracking_rms_rad);
        let rms = j.tracking_rms_rad.expect("measured samples");
        assert!(rms < 0.15, "{}: tracking RMS {rms:.3} rad", j.name);
    }
}
