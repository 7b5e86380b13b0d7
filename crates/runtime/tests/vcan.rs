//! The runtime on a real SocketCAN bus (vcan): the `runtime` binary in one
//! process, simulated drivers in another (`mit-sim`) or, for fault
//! injection, in this one, and a raw socket here that sees every frame.
//!
//! Every test calls `canbus::vcan::test_interface()` first (skip, or fail
//! under `REQUIRE_VCAN=1`) and holds `SERIAL`, as the tests share the
//! interface.  They count frames and check order and content; the only
//! clocks they read are generous timeouts, so they hold in an emulated VM.
//! `MIT_SIM_BIN` overrides where `mit-sim` is (default: beside the runtime
//! binary, where `cargo test -p canbus -p runtime` and the VM put it).

mod common;

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use canbus::{BusMap, SocketCanBus};
use common::checks::*;
use common::faulty::{FaultPlan, Faulty, Injection};
use common::frames::{Seen, Sent, assert_log_holds_the_bus, collect, per_driver};
use common::*;
use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;
use runtime::read::read_log;

static SERIAL: Mutex<()> = Mutex::new(());
/// Watchdog for these runs: 250 ms, so a slow emulator's late replies are
/// not taken for a dead driver (the fault tests still trip it).
const WATCHDOG: &str = "25";
/// Periods an enter/exit-motor-mode frame waits for its confirmation in
/// these runs: 250 ms for the same reason (with the default's 50 ms, a
/// driver under the emulator once confirmed entering too late).
const CONFIRM: &str = "25";
const START_TIMEOUT: Duration = Duration::from_secs(60);
const RUN_TIMEOUT: Duration = Duration::from_secs(120);

fn serial() -> MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

fn mit_sim() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("MIT_SIM_BIN") {
        return Some(PathBuf::from(p));
    }
    let p = Path::new(env!("CARGO_BIN_EXE_runtime")).with_file_name("mit-sim");
    p.exists().then_some(p)
}

/// The simulated drivers: `mit-sim` in its own process, or (when it was
/// not built, or for fault injection) canbus's SimDriver in this one.
enum Drivers {
    Process(Child, Option<JoinHandle<String>>),
    InProcess(Faulty),
}

impl Drivers {
    fn start(iface: &str, dir: &Path, extra: &[&str], config: &str) -> Drivers {
        let Some(bin) = mit_sim() else {
            eprintln!("mit-sim not found beside the runtime (set MIT_SIM_BIN): drivers in-process");
            return Self::faulty(iface, FaultPlan::NONE);
        };
        let cfg = write(dir, "sim.toml", config);
        let mut child = Command::new(&bin)
            .args(["--iface", iface, "--config", cfg.to_str().unwrap()])
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {}: {e}", bin.display()));
        let mut err = child.stderr.take().unwrap();
        let err = std::thread::spawn(move || {
            let mut s = String::new();
            let _ = err.read_to_string(&mut s);
            s
        });
        let ready = lines_of(child.stdout.take().unwrap());
        if wait_for(&ready, "mit-sim: ready", START_TIMEOUT).is_none() {
            let _ = child.kill();
            panic!("mit-sim did not get ready");
        }
        Drivers::Process(child, Some(err))
    }

    fn faulty(iface: &str, plan: FaultPlan) -> Drivers {
        let map = bus_map();
        let bus = SocketCanBus::open(iface, &map.command_ids()).expect("drivers' socket");
        Drivers::InProcess(Faulty::spawn(&map, bus, plan))
    }

    /// Stops them; mit-sim's per-driver summary, if it was mit-sim.
    fn stop(self) -> Option<String> {
        match self {
            Drivers::Process(mut child, err) => {
                let _ = kill(Pid::from_raw(child.id() as i32), Signal::SIGTERM);
                let _ = child.wait();
                err.and_then(|h| h.join().ok())
            }
            Drivers::InProcess(f) => {
                f.stop();
                None
            }
        }
    }
}

fn lines_of(r: impl Read + Send + 'static) -> Receiver<String> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for l in BufReader::new(r).lines().map_while(Result::ok) {
            if tx.send(l).is_err() {
                break;
            }
        }
    });
    rx
}

fn wait_for(rx: &Receiver<String>, prefix: &str, limit: Duration) -> Option<Instant> {
    let end = Instant::now() + limit;
    while let Ok(l) = rx.recv_timeout(end.saturating_duration_since(Instant::now())) {
        if l.starts_with(prefix) {
            return Some(Instant::now());
        }
    }
    None
}

/// A raw socket on every id of the bus map, collecting in a thread.
struct Tap {
    stop: Arc<AtomicBool>,
    thread: JoinHandle<Vec<Seen>>,
}

impl Tap {
    fn open(iface: &str, map: &BusMap) -> Tap {
        let mut ids = map.command_ids();
        ids.extend(map.reply_ids());
        // Frames for ids nobody should use (a driver answering as 42).
        ids.push(42);
        let mut bus = SocketCanBus::open(iface, &ids).expect("tap socket");
        let stop = Arc::new(AtomicBool::new(false));
        let flag = stop.clone();
        let thread = std::thread::spawn(move || {
            collect(&mut bus, &flag, Duration::from_millis(300), RUN_TIMEOUT)
        });
        Tap { stop, thread }
    }

    fn finish(self) -> Vec<Seen> {
        self.stop.store(true, Ordering::SeqCst);
        self.thread.join().expect("tap thread")
    }
}

/// The runtime, started; its stdout lines arrive on `out`.
struct Runtime {
    child: Child,
    out: Receiver<String>,
    err: JoinHandle<String>,
    log: PathBuf,
}

fn start_runtime(iface: &str, dir: &Path, cycles: u32, extra: &[&str]) -> Runtime {
    let traj = write(dir, "trajectory.csv", &gait_csv(&bus_map()));
    let cfg = write(dir, "can.toml", BUS_MAP);
    let log = dir.join("run.mcap");
    let mut child = Command::new(env!("CARGO_BIN_EXE_runtime"))
        .args(["--iface", iface, "--watchdog-periods", WATCHDOG])
        .args(["--confirm-periods", CONFIRM])
        .args([
            "--trajectory",
            traj.to_str().unwrap(),
            "--config",
            cfg.to_str().unwrap(),
        ])
        .args(["--log", log.to_str().unwrap()])
        .args(quick_args(cycles))
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start the runtime");
    let out = lines_of(child.stdout.take().unwrap());
    let mut e = child.stderr.take().unwrap();
    let err = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = e.read_to_string(&mut s);
        s
    });
    Runtime {
        child,
        out,
        err,
        log,
    }
}

impl Runtime {
    /// Waits for the line printed just before the loop starts.
    fn wait_started(&self) -> Instant {
        wait_for(&self.out, "runtime: 10 drivers on", START_TIMEOUT).expect("the runtime starts")
    }

    /// Exit code and all output.
    fn wait(mut self) -> (Option<i32>, String) {
        let end = Instant::now() + RUN_TIMEOUT;
        let status = loop {
            if let Some(s) = self.child.try_wait().expect("wait") {
                break s;
            }
            if Instant::now() > end {
                let _ = self.child.kill();
                panic!("the runtime did not end");
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        let mut out: Vec<String> = self.out.try_iter().collect();
        std::thread::sleep(Duration::from_millis(50));
        out.extend(self.out.try_iter());
        let err = self.err.join().unwrap_or_default();
        (status.code(), format!("{}\n{err}", out.join("\n")))
    }

    fn signal(&self, s: Signal) {
        kill(Pid::from_raw(self.child.id() as i32), s).expect("signal the runtime");
    }
}

fn last_frame_is_exit(map: &BusMap, seen: &[Seen]) {
    for (j, frames) in map.joints.iter().zip(per_driver(map, seen)) {
        assert_eq!(frames.last().map(|f| f.1), Some(Sent::Exit), "{}", j.name);
    }
}

#[test]
fn two_cycles_stream_with_one_command_per_driver_per_period() {
    let Some(iface) = canbus::vcan::test_interface() else {
        return;
    };
    let _s = serial();
    let (map, dir) = (bus_map(), temp_dir("vcan-stream"));
    let tap = Tap::open(&iface, &map);
    let drivers = Drivers::start(&iface, &dir, &[], BUS_MAP);
    let rt = start_runtime(&iface, &dir, 2, &[]);
    let log_path = rt.log.clone();
    let (code, out) = rt.wait();
    let seen = tap.finish();
    let summary = drivers.stop();
    assert_eq!(code, Some(0), "{out}");
    assert_start_and_end_in_order(&map, &seen);
    let log = read_log(&log_path).expect("the log");
    assert_eq!(log.damage, None);
    let streamed = assert_stream_matches_plan(&map, &plan(), &log, 2 * ROWS as u64);
    assert_log_holds_the_bus(&map, &log, &seen);
    // Every frame on the bus reached the driver it was for: mit-sim
    // counted them too.
    if let Some(summary) = summary {
        for (j, frames) in map.joints.iter().zip(per_driver(&map, &seen)) {
            let line = summary
                .lines()
                .find(|l| l.contains(&format!(" {} ", j.name)))
                .unwrap_or_else(|| panic!("no mit-sim summary for {}: {summary}", j.name));
            let want = format!("{} frames", frames.len());
            assert!(line.contains(&want), "{line} (expected {want})");
        }
    }
    eprintln!(
        "vcan stream: {} periods streamed, {} samples skipped; {out}",
        streamed.periods, streamed.missing
    );
}

#[test]
fn sigint_mid_run_stands_down_and_exits_motor_mode_on_every_driver() {
    let Some(iface) = canbus::vcan::test_interface() else {
        return;
    };
    let _s = serial();
    let (map, dir) = (bus_map(), temp_dir("vcan-sigint"));
    let tap = Tap::open(&iface, &map);
    let drivers = Drivers::start(&iface, &dir, &[], BUS_MAP);
    let rt = start_runtime(&iface, &dir, 20, &[]);
    rt.wait_started();
    // Streaming starts 0.52 s in (probe, enter, 0.2 s ramp, 0.3 s move).
    std::thread::sleep(Duration::from_millis(1500));
    rt.signal(Signal::SIGINT);
    let log_path = rt.log.clone();
    let (code, out) = rt.wait();
    let seen = tap.finish();
    drivers.stop();
    assert_eq!(code, Some(130), "{out}");
    let log = read_log(&log_path).unwrap();
    let k = log
        .topic("/events")
        .find(|m| m.json["kind"] == "signal")
        .and_then(|m| m.json["k"].as_u64())
        .expect("the signal is in the log");
    let streamed = log
        .topic("/timing")
        .filter(|m| m.json["phase"] == "stream")
        .count();
    assert!(
        streamed > 10,
        "the signal came mid-stream ({streamed} periods streamed)"
    );
    // Stated bound: 0.3 s to stand + 0.2 s ramp down to damping, then exit:
    // every driver's exit within 51 periods of the signal.
    assert_ramped_down_then_exit(&map, &log, k, 51);
    assert_start_and_end_in_order(&map, &seen);
    last_frame_is_exit(&map, &seen);
    assert_log_holds_the_bus(&map, &log, &seen);
}

/// A driver of this process misbehaving mid-stream; the runtime must damp
/// every driver and exit motor mode, log the fault and exit 4.
fn fault_over_vcan(injection: Injection, kind: &str, joint: &str) {
    let Some(iface) = canbus::vcan::test_interface() else {
        return;
    };
    let _s = serial();
    let (map, dir) = (bus_map(), temp_dir("vcan-fault"));
    let knee = map
        .joints
        .iter()
        .position(|j| j.name == "left_knee")
        .unwrap();
    let tap = Tap::open(&iface, &map);
    let plan = FaultPlan {
        joint: knee,
        after_frames: 100,
        injection,
    };
    let drivers = Drivers::faulty(&iface, plan);
    let rt = start_runtime(&iface, &dir, 4, &[]);
    let log_path = rt.log.clone();
    let (code, out) = rt.wait();
    let seen = tap.finish();
    drivers.stop();
    assert_eq!(code, Some(4), "{injection:?}: {out}");
    assert!(out.contains("FAULT:"), "{out}");
    let log = read_log(&log_path).unwrap();
    assert_eq!(log.damage, None);
    let (k, got, who) = first_fault(&log).expect("the fault is in the log");
    assert_eq!(
        (got.as_str(), who.as_deref()),
        (kind, Some(joint)),
        "{injection:?}"
    );
    // Stated bound: damping for 0.2 s (20 periods), exit motor mode to
    // every driver within 22 periods of the period the fault was seen in.
    let worst = assert_damped_then_exit(&map, &log, k, 20, 0.5);
    let late = skipped_between(&log, k, k + worst);
    assert!(
        worst <= 22 + late,
        "{injection:?}: exit {worst} periods after the fault, {late} slots skipped"
    );
    last_frame_is_exit(&map, &seen);
    assert_start_and_end_in_order(&map, &seen);
    // Nothing the bus carried before (or after) the fault is missing.
    assert_log_holds_the_bus(&map, &log, &seen);
}

#[test]
fn a_driver_that_stops_answering_is_damped_and_stopped() {
    fault_over_vcan(Injection::Silent, "watchdog", "left_knee");
}

#[test]
fn a_driver_answering_out_of_range_is_damped_and_stopped() {
    fault_over_vcan(Injection::OutOfRange(0.3), "out_of_range", "left_knee");
}

#[test]
fn a_driver_answering_with_another_id_is_damped_and_stopped() {
    fault_over_vcan(Injection::WrongId(3), "unsolicited", "left_hip_pitch");
}

#[test]
fn bad_input_sends_nothing() {
    let Some(iface) = canbus::vcan::test_interface() else {
        return;
    };
    let _s = serial();
    let (map, dir) = (bus_map(), temp_dir("vcan-bad"));
    let tap = Tap::open(&iface, &map);
    let good = gait_csv(&map);
    let cfg = write(&dir, "can.toml", BUS_MAP);
    let traj = write(&dir, "good.csv", &good);
    let preset = BUS_MAP.replacen("preset = \"AK80-6-v1.0\"", "preset = \"AK80-6\"", 1);
    let cases = [
        ("missing", dir.join("missing.csv"), cfg.clone()),
        (
            "truncated",
            write(&dir, "trunc.csv", &good[..good.len() / 2]),
            cfg.clone(),
        ),
        (
            "names",
            write(&dir, "names.csv", &good.replace("right_knee", "right_kne")),
            cfg.clone(),
        ),
        (
            "duplicate id",
            traj.clone(),
            write(
                &dir,
                "dup.toml",
                &BUS_MAP.replacen("can_id = 5", "can_id = 4", 1),
            ),
        ),
        ("preset", traj, write(&dir, "preset.toml", &preset)),
    ];
    for (what, t, c) in &cases {
        let o = Command::new(env!("CARGO_BIN_EXE_runtime"))
            .args(["--iface", &iface, "--trajectory", t.to_str().unwrap()])
            .args(["--config", c.to_str().unwrap()])
            .args(["--log", dir.join("never.mcap").to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{what}: {err}");
        assert!(err.contains("runtime: error:"), "{what}: {err}");
    }
    let seen = tap.finish();
    assert!(seen.is_empty(), "{} frames sent on bad input", seen.len());
}

#[test]
fn a_missing_or_misplaced_driver_refuses_the_start() {
    let Some(iface) = canbus::vcan::test_interface() else {
        return;
    };
    if mit_sim().is_none() {
        eprintln!("mit-sim not found: refusal over vcan NOT RUN (covered in tests/memory.rs)");
        return;
    }
    let _s = serial();
    let map = bus_map();
    let all_but_knee: Vec<&str> = map
        .joints
        .iter()
        .map(|j| j.name.as_str())
        .filter(|n| *n != "left_knee")
        .collect();
    let only = all_but_knee.join(",");
    // The knee's simulated joint starts bent beyond its range.
    let (head, knee) = BUS_MAP.split_at(BUS_MAP.find("name = \"left_knee\"").unwrap());
    let bent = head.to_string()
        + &knee.replacen(
            "damping = 0.05 }",
            "damping = 0.05, initial_position = 1.5 }",
            1,
        );
    for (extra, config, expect) in [
        (
            vec!["--only", only.as_str()],
            BUS_MAP.to_string(),
            "did not answer",
        ),
        (vec![], bent, "outside its range"),
    ] {
        let dir = temp_dir("vcan-refuse");
        let tap = Tap::open(&iface, &map);
        let drivers = Drivers::start(&iface, &dir, &extra, &config);
        let rt = start_runtime(&iface, &dir, 1, &["--startup-timeout", "0.5"]);
        let (code, out) = rt.wait();
        let seen = tap.finish();
        drivers.stop();
        assert_eq!(code, Some(4), "{out}");
        assert!(out.contains(expect) && out.contains("left_knee"), "{out}");
        let modes = per_driver(&map, &seen)
            .into_iter()
            .flatten()
            .filter(|f| f.1 == Sent::Enter)
            .count();
        assert_eq!(modes, 0, "no driver may enter motor mode");
    }
}

#[test]
fn a_killed_runtime_leaves_a_log_recoverable_to_its_last_second() {
    let Some(iface) = canbus::vcan::test_interface() else {
        return;
    };
    let _s = serial();
    let (map, dir) = (bus_map(), temp_dir("vcan-kill"));
    let drivers = Drivers::start(&iface, &dir, &[], BUS_MAP);
    let rt = start_runtime(&iface, &dir, 50, &[]);
    let started = rt.wait_started();
    std::thread::sleep(Duration::from_millis(2500));
    let ran = started.elapsed();
    rt.signal(Signal::SIGKILL);
    let log_path = rt.log.clone();
    let (code, _) = rt.wait();
    drivers.stop();
    assert_eq!(code, None, "killed");
    let log = read_log(&log_path).unwrap();
    assert!(log.damage.is_some());
    let last = log.messages.iter().map(|m| m.log_time).max().unwrap_or(0);
    let lost = ran.as_secs_f64() - last as f64 * 1e-9;
    // Chunks close every 0.5 s; an emulator's slow logger gets slack.
    assert!(lost < 1.5, "{lost:.2} s of the run lost from the log");
    let fixed = dir.join("fixed.mcap");
    let o = Command::new(env!("CARGO_BIN_EXE_runtime"))
        .args([
            "recover",
            log_path.to_str().unwrap(),
            fixed.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success());
    let f = read_log(&fixed).unwrap();
    assert_eq!((&f.damage, f.messages.len()), (&None, log.messages.len()));
    assert!(f.topic("/command").count() >= map.joints.len() * 100);
}
