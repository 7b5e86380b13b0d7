//! What "the runtime walked the simulated robot" means, for the tests that
//! drive the physics over a bus (runtime_walk.rs, vcan.rs).

use canbus::sim::physics::PhysicsSummary;

/// Checks shared with tests/vcan.rs: the robot was released when the
/// stream began, and while the stream lasted did not fall, its base (from
/// the physics) staying above the fall height and within the fall pitch,
/// and walked about the planned distance; the world kept up with the
/// drivers' clock (at most five periods behind); the runtime's log has the
/// cycles streamed, no fault, and measured joints that followed the plan.  The bound on each joint's
/// tracking RMS in the runtime's log is 0.05 rad: measured over the bus,
/// 0.010-0.017 rad (the runtime's samples lag the physics by up to a
/// period).  The robot may fall after the stream, as the runtime stands
/// it down with its legs straight.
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
    let streaming = physics.base_trace.iter().filter(|s| s[0] <= stream_end);
    let (low, pitch) = streaming.fold((f64::INFINITY, 0.0f64), |(z, p), s| {
        (z.min(s[2]), p.max(s[3].abs()))
    });
    let fall = sim::config::FallConfig::default();
    println!("while streaming: base height at least {low:.3} m, |pitch| at most {pitch:.3} rad");
    assert!(low > fall.min_base_height, "base down to {low:.3} m");
    assert!(pitch < fall.max_pitch, "base pitched to {pitch:.3} rad");
    // A world behind the drivers' clock is not the robot the runtime
    // thinks it drives: at most five 10 ms periods (measured 1.2-6.7 ms on
    // a busy host, 2.5 ms in the VM in slow time, and once 26.9 ms in the
    // VM, a stall of the emulation, the robot walking all the same; a
    // world that cannot keep up falls behind by seconds).
    assert!(
        physics.max_lag_s < 0.05,
        "the world fell {:.1} ms behind the drivers' clock",
        1e3 * physics.max_lag_s
    );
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
        assert!(rms < 0.05, "{}: tracking RMS {rms:.3} rad", j.name);
    }
}
