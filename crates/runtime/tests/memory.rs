//! Whole runs in one process, over canbus's in-process bus: the runtime's
//! loop, simulated drivers in a thread, a tap that sees every frame.  The
//! same checks as on vcan (tests/vcan.rs), runnable on any host.

mod common;

use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use canbus::{BusMap, MemoryHub};
use clap::Parser;
use common::checks::*;
use common::faulty::{FaultPlan, Faulty, Injection, Observed};
use common::frames::{Seen, assert_log_holds_the_bus, collect};
use common::*;
use runtime::config::PERIOD_NS;
use runtime::log::writer::{self, RunInfo};
use runtime::read::{LogContents, read_log};
use runtime::{Engine, Outcome, Plan, RunResult, app, cli::Cli, meta};

enum Trigger {
    None,
    Signal(Duration),
    TxQueueFull(Duration, Duration),
    BusOff(Duration),
}

struct Run {
    map: BusMap,
    plan: Plan,
    result: RunResult,
    seen: Vec<Seen>,
    log: LogContents,
    observed: Observed,
}

/// One run at a time: each is a 100 Hz loop with its drivers' threads, and
/// nine of them side by side on a two-core machine starve one another
/// into watchdog faults (seen once in a full `cargo test`).
static ONE_RUN_AT_A_TIME: Mutex<()> = Mutex::new(());

fn run(cycles: u32, extra: &[&str], fault: FaultPlan, trigger: Trigger) -> Run {
    let _alone = ONE_RUN_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let map = bus_map();
    let dir = temp_dir("memory");
    let traj = write(&dir, "trajectory.csv", &gait_csv(&map));
    let cfg = write(&dir, "can.toml", BUS_MAP);
    let log_path = dir.join("run.mcap");
    let mut argv: Vec<String> = ["runtime", "--dry-run", "--mass", "18.532"]
        .map(String::from)
        .to_vec();
    for (k, v) in [
        ("--trajectory", &traj),
        ("--config", &cfg),
        ("--log", &log_path),
    ] {
        argv.extend([k.to_string(), v.display().to_string()]);
    }
    argv.extend(quick_args(cycles));
    argv.extend(extra.iter().map(|s| s.to_string()));
    let cli = Cli::parse_from(argv);
    let p = app::prepare(&cli.run).expect("inputs are good");

    let hub = MemoryHub::new();
    let mut tap = hub.tap();
    let drivers = Faulty::spawn(&p.map, hub.endpoint(&p.map.command_ids()), fault);
    let bus = hub.endpoint(&p.map.reply_ids());
    let info = RunInfo {
        map: p.map.clone(),
        period_ns: PERIOD_NS,
        metadata: meta::run_metadata(&p, "memory"),
        urdf: None,
    };
    let (log, handle) = writer::start(&p.log_path, info).expect("log");
    let stop = Arc::new(AtomicBool::new(false));
    let tap_thread = {
        let stop = stop.clone();
        std::thread::spawn(move || {
            collect(
                &mut tap,
                &stop,
                Duration::from_millis(200),
                Duration::from_secs(120),
            )
        })
    };
    let signals = Arc::new(AtomicU32::new(0));
    {
        let (signals, hub) = (signals.clone(), hub.clone());
        std::thread::spawn(move || match trigger {
            Trigger::None => {}
            Trigger::Signal(after) => {
                std::thread::sleep(after);
                signals.store(1, Ordering::SeqCst);
            }
            Trigger::TxQueueFull(after, during) => {
                std::thread::sleep(after);
                hub.set_tx_queue_full(true);
                std::thread::sleep(during);
                hub.set_tx_queue_full(false);
            }
            Trigger::BusOff(after) => {
                std::thread::sleep(after);
                hub.inject_bus_off();
            }
        });
    }
    let engine = Engine::new(bus, &p.map, p.plan.clone(), &p.settings, log);
    let (result, _bus) = engine.run(&signals);
    handle.finish().expect("the log is written");
    stop.store(true, Ordering::SeqCst);
    let seen = tap_thread.join().expect("tap");
    let observed = drivers.stop();
    let log = read_log(&p.log_path).expect("the log reads back");
    assert_eq!(log.damage, None, "a finished log reads whole");
    assert_eq!(result.dropped_log_records, 0);
    Run {
        map,
        plan: p.plan,
        result,
        seen,
        log,
        observed,
    }
}

fn knee(map: &BusMap) -> usize {
    map.joints
        .iter()
        .position(|j| j.name == "left_knee")
        .unwrap()
}

#[test]
fn two_cycles_stream_one_command_per_driver_per_period() {
    let r = run(2, &[], FaultPlan::NONE, Trigger::None);
    assert_eq!(
        r.result.outcome,
        Outcome::Completed,
        "first fault {:?}",
        r.result.first_fault
    );
    assert_eq!(r.result.exit_code(), 0);
    assert_start_and_end_in_order(&r.map, &r.seen);
    // Two cycles of 72 samples: one command per driver per period, a slot
    // the loop missed (a loaded host) skipping its sample.
    let streamed = assert_stream_matches_plan(&r.map, &r.plan, &r.log, 2 * ROWS as u64);
    assert!(streamed.missing <= 10, "{streamed:?}");
    assert_eq!(r.result.stream_periods, streamed.periods);
    assert_log_holds_the_bus(&r.map, &r.log, &r.seen);
    // The drivers counted the same traffic as the tap.
    let frames: u64 = r.observed.frames.iter().sum();
    assert_eq!(frames, r.log.topic("/command").count() as u64);

    let rep = runtime::report::report(&r.log);
    assert_eq!(rep.outcome.as_deref(), Some("completed"));
    assert!(rep.faults.is_empty());
    for j in rep
        .joints
        .iter()
        .filter(|j| PLANAR.contains(&j.name.as_str()))
    {
        let rms = j.tracking_rms_rad.unwrap();
        assert!(rms < 0.05, "{}: tracking RMS {rms}", j.name);
        assert!(j.peak_torque_nm > 0.0, "{}", j.name);
    }
    let d = rep.distance_m.unwrap();
    assert!(
        (d - STRIDE_M * streamed.periods as f64 / ROWS as f64).abs() < 0.01,
        "{d}"
    );
    let sr = rep.specific_resistance.unwrap();
    assert!(sr > 0.0 && sr.is_finite(), "{sr}");
}

#[test]
fn a_signal_mid_run_stands_down_ramps_to_damping_and_exits() {
    let r = run(
        5,
        &[],
        FaultPlan::NONE,
        Trigger::Signal(Duration::from_millis(1500)),
    );
    assert_eq!(r.result.outcome, Outcome::Interrupted);
    assert_eq!(r.result.exit_code(), 130);
    assert_start_and_end_in_order(&r.map, &r.seen);
    let k = r
        .log
        .topic("/events")
        .find(|m| m.json["kind"] == "signal")
        .and_then(|m| m.json["k"].as_u64())
        .expect("the signal is in the log");
    let phases: Vec<&str> = r
        .log
        .topic("/events")
        .filter(|m| m.json["kind"] == "phase")
        .filter_map(|m| m.json["phase"].as_str())
        .collect();
    assert!(
        phases.ends_with(&["stand", "ramp_down", "exit", "done"]),
        "{phases:?}"
    );
    // 0.3 s to stand, 0.2 s to ramp down: exit within 50 periods plus one.
    assert_ramped_down_then_exit(&r.map, &r.log, k, 30 + 20 + 1);
}

/// A misbehaving driver in mid-stream; returns the run and the fault's
/// (period, kind, joint).
fn fault_run(injection: Injection) -> (Run, u64, String, Option<String>) {
    let map = bus_map();
    let plan = FaultPlan {
        joint: knee(&map),
        after_frames: 100,
        injection,
    };
    let r = run(3, &[], plan, Trigger::None);
    assert_eq!(r.result.outcome, Outcome::Fault, "{injection:?}");
    assert_eq!(r.result.exit_code(), 4);
    let (k, kind, joint) = first_fault(&r.log).expect("a fault event");
    assert!(r.observed.injected_at.is_some());
    // Damping for 0.2 s (20 periods), then exit: within 22 periods.
    let worst = assert_damped_then_exit(&r.map, &r.log, k, 20, 0.5);
    let late = skipped_between(&r.log, k, k + worst);
    assert!(
        worst <= 22 + late,
        "exit {worst} periods after the fault, {late} skipped"
    );
    // Nothing the bus carried is missing from the log.
    assert_log_holds_the_bus(&r.map, &r.log, &r.seen);
    (r, k, kind, joint)
}

#[test]
fn a_driver_that_stops_answering_trips_the_watchdog() {
    let (r, _, kind, joint) = fault_run(Injection::Silent);
    assert_eq!(
        (kind.as_str(), joint.as_deref()),
        ("watchdog", Some("left_knee"))
    );
    assert!(
        r.result.exit_unconfirmed.is_some(),
        "the silent driver confirms nothing"
    );
}

#[test]
fn a_driver_out_of_range_is_a_fault() {
    let (_, _, kind, joint) = fault_run(Injection::OutOfRange(0.3));
    assert_eq!(
        (kind.as_str(), joint.as_deref()),
        ("out_of_range", Some("left_knee"))
    );
}

#[test]
fn a_driver_answering_with_another_id_is_a_fault() {
    // The knee (id 4) answers as the hip pitch (id 3): two replies with id 3.
    let (_, _, kind, joint) = fault_run(Injection::WrongId(3));
    assert_eq!(
        (kind.as_str(), joint.as_deref()),
        ("unsolicited", Some("left_hip_pitch"))
    );
    let (_, _, kind, _) = fault_run(Injection::WrongId(42));
    assert_eq!(kind, "unknown_motor");
}

#[test]
fn a_driver_error_code_is_a_fault() {
    let (_, _, kind, joint) = fault_run(Injection::ErrorCode(3));
    assert_eq!(
        (kind.as_str(), joint.as_deref()),
        ("driver_error", Some("left_knee"))
    );
}

#[test]
fn a_full_transmit_queue_is_a_fault_and_the_safe_end_follows_when_it_drains() {
    let trigger = Trigger::TxQueueFull(Duration::from_millis(1200), Duration::from_millis(50));
    let r = run(3, &[], FaultPlan::NONE, trigger);
    assert_eq!(r.result.outcome, Outcome::Fault);
    let (k, kind, _) = first_fault(&r.log).unwrap();
    assert_eq!(kind, "bus");
    assert!(r.result.send_failures > 0);
    // Frames that could not be sent are logged as such; the ones that left
    // are damping, then exit.
    assert_damped_then_exit(&r.map, &r.log, k, 20, 0.5);
}

#[test]
fn bus_off_is_a_fault() {
    let r = run(
        3,
        &[],
        FaultPlan::NONE,
        Trigger::BusOff(Duration::from_millis(1200)),
    );
    assert_eq!(r.result.outcome, Outcome::Fault);
    let (k, kind, _) = first_fault(&r.log).unwrap();
    assert_eq!(kind, "bus");
    assert_damped_then_exit(&r.map, &r.log, k, 20, 0.5);
}

#[test]
fn a_missing_or_misplaced_driver_refuses_the_start_without_motor_mode() {
    let map = bus_map();
    for injection in [Injection::Silent, Injection::OutOfRange(0.5)] {
        let plan = FaultPlan {
            joint: knee(&map),
            after_frames: 0,
            injection,
        };
        let r = run(1, &["--startup-timeout", "0.2"], plan, Trigger::None);
        assert_eq!(r.result.outcome, Outcome::Refused, "{injection:?}");
        assert_eq!(r.result.exit_code(), 4);
        let refusal = r.log.topic("/events").find(|m| m.json["kind"] == "refused");
        let refusal = refusal.expect("the refusal is in the log");
        assert_eq!(refusal.json["joint"], "left_knee");
        // Nothing but probes and exit frames went out: no motor mode.
        let kinds: Vec<&str> = r
            .log
            .topic("/command")
            .filter_map(|m| m.json["kind"].as_str())
            .collect();
        assert!(
            kinds
                .iter()
                .all(|k| *k == "zero" || *k == "exit_motor_mode")
        );
    }
}
