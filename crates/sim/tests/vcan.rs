//! The runtime walks the simulated robot over a real SocketCAN bus (vcan):
//! `runtime --iface vcan0` streams the planned gait to `mit-sim --physics`
//! in another process, whose drivers move this crate's robot; the
//! runtime's MCAP log, read back, shows every cycle streamed, no fault and
//! the measured joints on the plan, and mit-sim's summary that the robot
//! did not fall and walked the planned distance.
//!
//! The test calls `canbus::vcan::test_interface()` first (skip, or fail
//! under `REQUIRE_VCAN=1`).  The binaries are the ones beside this test's
//! directory (`cargo test` and the VM of `cargo xtask test` put them
//! there); `MIT_SIM_BIN` and `RUNTIME_BIN` override them.
//!
//! The physics must keep up with the bus in real time: mit-sim measures
//! its own speed when it starts, and on a machine where it runs slower
//! than twice real time (a VM under QEMU's emulation runs the engine's
//! floating point about 100 times slower) a walk would say nothing about
//! the gait, so the test says `physics walk over vcan NOT RUN` and why.

mod common;

use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use canbus::sim::physics::PhysicsSummary;
use common::walk::assert_walked;
use common::{PLANNED_GAIT, URDF, bus_map_for};
use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;

const CYCLES: u32 = 3;
const START_TIMEOUT: Duration = Duration::from_secs(120);
const RUN_TIMEOUT: Duration = Duration::from_secs(180);
/// Below this real-time factor the physics cannot follow the bus.
const MIN_REAL_TIME_FACTOR: f64 = 2.0;

/// A binary of the workspace: `$var`, or beside this test's directory.
fn binary(name: &str, var: &str) -> PathBuf {
    if let Some(p) = std::env::var_os(var) {
        return PathBuf::from(p);
    }
    let exe = std::env::current_exe().expect("the test's path");
    let dir = exe
        .parent()
        .and_then(Path::parent)
        .expect("target/<profile>");
    let path = dir.join(name);
    assert!(
        path.exists(),
        "{} not found (build it: cargo build -p canbus --features physics -p runtime, \
         or set {var})",
        path.display()
    );
    path
}

/// Waits up to `limit` for `child` to exit.
fn wait(child: &mut Child, limit: Duration, what: &str) -> Option<i32> {
    let end = Instant::now() + limit;
    loop {
        if let Some(s) = child.try_wait().expect("wait") {
            return s.code();
        }
        if Instant::now() > end {
            let _ = child.kill();
            panic!("{what} did not end within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn collect(mut r: impl Read + Send + 'static) -> std::thread::JoinHandle<String> {
    std::thread::spawn(move || {
        let mut s = String::new();
        let _ = r.read_to_string(&mut s);
        s
    })
}

/// The real-time factor in mit-sim's ready line.
fn real_time_factor(ready: &str) -> f64 {
    let tail = ready
        .split("real-time factor ")
        .nth(1)
        .unwrap_or_else(|| panic!("no real-time factor in {ready:?}"));
    tail.trim().parse().expect("a number")
}

#[test]
fn the_runtime_walks_the_simulated_robot_over_vcan() {
    let Some(iface) = canbus::vcan::test_interface() else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("sim-vcan-walk-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    };
    let traj = file("trajectory.csv", PLANNED_GAIT);
    let gait = sim::Trajectory::parse(PLANNED_GAIT, "planned gait").unwrap();
    let config = file("can.toml", &bus_map_for(&gait));
    file("biped.urdf", URDF);
    let summary_path = dir.join("physics.json");
    let log_path = dir.join("run.mcap");

    let mut sim = Command::new(binary("mit-sim", "MIT_SIM_BIN"))
        .args(["--iface", &iface, "--config", &config, "--physics"])
        .args(["--trajectory", &traj, "--summary"])
        .arg(&summary_path)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start mit-sim");
    let sim_err = collect(sim.stderr.take().unwrap());
    let (tx, rx) = mpsc::channel();
    let out = sim.stdout.take().unwrap();
    std::thread::spawn(move || {
        for line in BufReader::new(out).lines().map_while(Result::ok) {
            let _ = tx.send(line);
        }
    });
    let end = Instant::now() + START_TIMEOUT;
    let ready = std::iter::from_fn(|| {
        rx.recv_timeout(end.saturating_duration_since(Instant::now()))
            .ok()
    })
    .find(|l| l.starts_with("mit-sim: ready"));
    let Some(ready) = ready else {
        let _ = sim.kill();
        panic!("mit-sim did not get ready: {}", sim_err.join().unwrap());
    };
    let rtf = real_time_factor(&ready);
    if rtf < MIN_REAL_TIME_FACTOR {
        let _ = kill(Pid::from_raw(sim.id() as i32), Signal::SIGTERM);
        wait(&mut sim, RUN_TIMEOUT, "mit-sim");
        // Straight to the process's stderr, past the harness's capture: a
        // skip must show in the output of a passing run.
        let _ = writeln!(
            std::io::stderr(),
            "physics walk over {iface} NOT RUN: the physics runs at {rtf:.2} x real time \
             here (at least {MIN_REAL_TIME_FACTOR} needed; an emulated VM is this slow: run \
             it on a host with vcan or in a VM with ACCEL=kvm)"
        );
        return;
    }

    let mut rt = Command::new(binary("runtime", "RUNTIME_BIN"))
        .args([
            "--iface",
            &iface,
            "--trajectory",
            &traj,
            "--config",
            &config,
        ])
        .args(["--cycles", &CYCLES.to_string(), "--watchdog-periods", "25"])
        .arg("--log")
        .arg(&log_path)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start the runtime");
    let (rt_out, rt_err) = (
        collect(rt.stdout.take().unwrap()),
        collect(rt.stderr.take().unwrap()),
    );
    let code = wait(&mut rt, RUN_TIMEOUT, "the runtime");
    let rt_text = format!("{}{}", rt_out.join().unwrap(), rt_err.join().unwrap());
    kill(Pid::from_raw(sim.id() as i32), Signal::SIGTERM).expect("SIGTERM mit-sim");
    let sim_code = wait(&mut sim, RUN_TIMEOUT, "mit-sim");
    let sim_text = sim_err.join().unwrap();
    println!("runtime:\n{rt_text}\nmit-sim:\n{sim_text}");
    assert_eq!(code, Some(0), "the runtime's exit");
    assert_eq!(sim_code, Some(0), "mit-sim's exit");

    let physics: PhysicsSummary = serde_json::from_str(
        &std::fs::read_to_string(&summary_path).expect("mit-sim wrote its summary"),
    )
    .expect("the summary parses");
    let report = runtime::report::report_file(&log_path).expect("the runtime's log reads back");
    assert_walked(
        &physics,
        &report,
        gait.cycle_time(),
        gait.stride().unwrap(),
        CYCLES,
    );
}
