//! The runtime walks the simulated robot, in one process: the runtime's
//! real-time loop streams the planned gait over canbus's in-process bus to
//! simulated MIT drivers backed by this crate's physics (what `mit-sim
//! --physics` serves on vcan; tests/vcan.rs runs that with the binaries).
//! Runs on any host, at real time: 3 cycles take about 4 s.

mod common;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU32};

use canbus::MemoryHub;
use canbus::sim::SimServer;
use canbus::sim::physics::{PhysicsRobot, PhysicsSummary};
use clap::Parser;
use common::walk::assert_walked;
use common::{PLANNED_GAIT, URDF, bus_map_for};
use runtime::config::PERIOD_NS;
use runtime::log::writer::{self, RunInfo};
use runtime::{Engine, Outcome, app, cli::Cli, meta};

/// Cycles streamed.
const CYCLES: u32 = 3;

struct Walk {
    physics: PhysicsSummary,
    report: runtime::report::Report,
    cycle_s: f64,
    stride_m: f64,
}

fn walk() -> Walk {
    let dir = std::env::temp_dir().join(format!("sim-runtime-walk-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let traj = dir.join("trajectory.csv");
    std::fs::write(&traj, PLANNED_GAIT).unwrap();
    let cfg = dir.join("can.toml");
    let gait = sim::Trajectory::parse(PLANNED_GAIT, "planned gait").unwrap();
    std::fs::write(&cfg, bus_map_for(&gait)).unwrap();
    let log_path = dir.join("run.mcap");
    let argv: Vec<String> = [
        "runtime",
        "--dry-run",
        "--mass",
        "18.532",
        "--cycles",
        &CYCLES.to_string(),
        "--trajectory",
        &traj.display().to_string(),
        "--config",
        &cfg.display().to_string(),
        "--log",
        &log_path.display().to_string(),
    ]
    .map(String::from)
    .to_vec();
    let p = app::prepare(&Cli::parse_from(argv).run).expect("inputs are good");

    let hub = MemoryHub::new();
    let (mut physics, drivers) =
        PhysicsRobot::new(&p.map, URDF, &gait, &sim::SimConfig::real_time()).expect("the physics");
    let mut server = SimServer::new(drivers);
    let mut drivers_bus = hub.endpoint(&p.map.command_ids());
    let stop = Arc::new(AtomicBool::new(false));
    let serving = {
        let stop = stop.clone();
        std::thread::spawn(move || {
            server
                .serve_with(&mut drivers_bus, &stop, &mut |now, d| physics.watch(now, d))
                .expect("the drivers serve");
            physics
        })
    };
    let info = RunInfo {
        map: p.map.clone(),
        period_ns: PERIOD_NS,
        metadata: meta::run_metadata(&p, "memory"),
        urdf: None,
    };
    let (log, handle) = writer::start(&p.log_path, info).expect("log");
    let engine = Engine::new(
        hub.endpoint(&p.map.reply_ids()),
        &p.map,
        p.plan.clone(),
        &p.settings,
        log,
    );
    let (result, _bus) = engine.run(&AtomicU32::new(0));
    handle.finish().expect("the log is written");
    stop.store(true, std::sync::atomic::Ordering::SeqCst);
    let physics = serving
        .join()
        .expect("the drivers' thread")
        .summary()
        .clone();
    assert_eq!(result.outcome, Outcome::Completed, "{result:?}");
    Walk {
        physics,
        report: runtime::report::report_file(&log_path).expect("the log reads back"),
        cycle_s: gait.cycle_time(),
        stride_m: gait.stride().unwrap(),
    }
}

#[test]
fn the_runtime_walks_the_simulated_robot_three_cycles() {
    let w = walk();
    assert_walked(&w.physics, &w.report, w.cycle_s, w.stride_m, CYCLES);
}
