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
//! The physics must keep up with the bus: at least three times as fast as
//! the drivers' clock (its speed under emulation varies by a third with
//! the host's load, and walking costs more than the measurement on the
//! gantry).  The test measures it first (as `mit-sim` does), and where it
//! is slower than that (QEMU's emulation, the VM of `cargo xtask test`,
//! runs it at 0.3 to 0.45 x real time) both binaries run in slow time (`--slow-time N`, N the smallest whole factor
//! that gives the margin): their clocks, the runtime's 100 Hz loop, the
//! drivers' integration and watchdogs and the physics run N times slower
//! than wall time, the same for all, so the run is the 100 Hz run on the
//! run's clock.  The test prints the factor, and checks that the world
//! never fell behind the drivers' clock.  Besides the walk it reads the
//! runtime's MCAP log back with the mcap crate: every topic of the
//! runtime's layout, and one command and one reply per driver, one
//! reference, measured state and timing record per period of the stream
//! (but for a slot the loop skipped as late and logged so: at most two).

mod common;

use std::collections::BTreeMap;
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
/// The run takes about 9 s on its clock (start sequence, 3 cycles, stand
/// down); this, times the slow-time factor.
const RUN_TIMEOUT: Duration = Duration::from_secs(60);
/// Stream samples the loop may lose to skipped slots (1 % of the walk's).
const MAX_LOST_SAMPLES: u64 = 2;
/// The physics must run at least this much faster than the drivers' clock.
const MIN_REAL_TIME_FACTOR: f64 = 3.0;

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

/// The slow-time factor for physics that runs `rtf` times faster than
/// real time here: 1 (real time) where it is fast enough.
fn slow_time_for(rtf: f64) -> u32 {
    (MIN_REAL_TIME_FACTOR / rtf).ceil().max(1.0) as u32
}

/// One `/timing` record: phase, stream sample, slots skipped before it.
type TimingRecord = (String, Option<u64>, u64);

/// The runtime's log read once: messages by topic and, for those that have
/// one, the runtime's phase; and the `/timing` records by slot `k`.
fn log_tally(
    log: &Path,
) -> (
    BTreeMap<(String, String), usize>,
    BTreeMap<u64, TimingRecord>,
) {
    let buf = std::fs::read(log).expect("the runtime's log");
    let (mut counts, mut timing) = (BTreeMap::new(), BTreeMap::new());
    for m in mcap::MessageStream::new(&buf).expect("an MCAP file") {
        let m = m.expect("every message reads");
        let j: serde_json::Value = serde_json::from_slice(&m.data).expect("JSON");
        let phase = j["phase"].as_str().unwrap_or("").to_string();
        if m.channel.topic == "/timing" {
            let k = j["k"].as_u64().expect("every timing record names its slot");
            let skipped = j["skipped_slots"].as_u64().expect("skipped_slots");
            timing.insert(k, (phase.clone(), j["sample"].as_u64(), skipped));
        }
        *counts.entry((m.channel.topic.clone(), phase)).or_default() += 1;
    }
    (counts, timing)
}

/// The stream's periods the loop ran, from its timing records: the samples
/// 0, 1, ... of `planned` periods in order, each once, where every missing
/// sample is one the loop logged as a skipped slot (a late slot is
/// skipped, its sample with it, rather than run late; under QEMU's
/// emulation the host's scheduler now and then costs one), and no more
/// than [`MAX_LOST_SAMPLES`] of them.
fn streamed_periods(timing: &BTreeMap<u64, TimingRecord>, planned: u64) -> Result<u64, String> {
    // The sample due next once the stream began; its end seen.
    let (mut next, mut ended) = (None, false);
    let (mut ran, mut lost) = (0, 0);
    for (&k, (phase, sample, skipped)) in timing {
        let skipped = *skipped;
        match (phase == "stream", next) {
            (true, _) => {
                if ended {
                    return Err(format!("slot {k}: streaming again after the stream ended"));
                }
                let due = next.unwrap_or(0);
                let s = sample.ok_or(format!("slot {k}: a stream period without its sample"))?;
                if s < due {
                    return Err(format!("slot {k}: sample {s} after sample {due}"));
                }
                // The stream's first slot is its sample 0 whatever came
                // before it; later, every missing sample a skipped slot.
                let gap = s - due;
                if gap != if next.is_some() { skipped } else { 0 } {
                    return Err(format!(
                        "slot {k}: {gap} samples missing before it, {skipped} slots skipped"
                    ));
                }
                (ran, lost, next) = (ran + 1, lost + gap, Some(s + 1));
            }
            (false, Some(due)) if !ended => {
                // The stream ended: every sample ran or was skipped.
                let gap = planned.saturating_sub(due);
                if gap > skipped {
                    return Err(format!(
                        "the stream ended at slot {k} after sample {due} of {planned}"
                    ));
                }
                (lost, ended) = (lost + gap, true);
            }
            _ => {}
        }
    }
    if !ended {
        return Err("the stream never ended".to_string());
    }
    if ran + lost != planned {
        return Err(format!(
            "{ran} stream periods ran and {lost} were lost, of {planned}"
        ));
    }
    if lost > MAX_LOST_SAMPLES {
        return Err(format!("{lost} stream samples lost to skipped slots"));
    }
    if lost > 0 {
        println!("{lost} stream samples lost to skipped slots");
    }
    Ok(ran)
}

#[test]
fn stream_periods_are_counted_with_the_logged_skipped_slots_only() {
    // Slots 0-1 stand, 2-7 stream samples 0-5 (planned 6), 8 stands.
    let record =
        |phase: &str, sample: Option<u64>, skipped: u64| (phase.to_string(), sample, skipped);
    let run = |skip: &[(u64, u64)], end_at: u64| {
        let mut t = BTreeMap::new();
        let (mut k, mut pending) = (0, 0);
        while k <= 9 {
            if let Some(&(_, n)) = skip.iter().find(|(at, _)| *at == k) {
                (k, pending) = (k + n, n);
                continue;
            }
            let streaming = (2..end_at).contains(&k);
            let r = match streaming {
                true => record("stream", Some(k - 2), pending),
                false => record("stand", None, pending),
            };
            t.insert(k, r);
            (k, pending) = (k + 1, 0);
        }
        t
    };
    assert_eq!(streamed_periods(&run(&[], 8), 6), Ok(6));
    // One slot skipped mid-stream, and the stream's last.
    assert_eq!(streamed_periods(&run(&[(4, 1)], 8), 6), Ok(5));
    assert_eq!(streamed_periods(&run(&[(7, 1)], 8), 6), Ok(5));
    // A slot skipped just before the stream costs it nothing.
    let mut t = run(&[], 8);
    t.get_mut(&2).unwrap().2 = 1;
    assert_eq!(streamed_periods(&t, 6), Ok(6));
    // Too many lost; a sample missing that no skipped slot explains; a
    // stream cut short.
    assert!(streamed_periods(&run(&[(3, 3)], 8), 6).is_err());
    let mut t = run(&[], 8);
    t.remove(&4);
    assert!(streamed_periods(&t, 6).is_err());
    assert!(streamed_periods(&run(&[], 7), 6).is_err());
}

/// The log's topics and counts: every topic of the runtime's layout, and
/// in the stream one timing record, one reference and one measured state
/// per period, a command to every driver and its reply.
fn assert_log_counts(log: &Path, drivers: usize, stream_periods: usize) {
    let (counts, timing) = log_tally(log);
    let count = |topic: &str, phase: Option<&str>| -> usize {
        let of_phase = |p: &String| phase.is_none_or(|phase| p == phase);
        counts
            .iter()
            .filter(|((t, p), _)| t == topic && of_phase(p))
            .map(|(_, n)| n)
            .sum()
    };
    println!("log: {counts:?}");
    for topic in ["/events", "/joint_states", "/feedback"] {
        assert!(count(topic, None) > 0, "no {topic} in the log");
    }
    assert_eq!(count("/robot_description", None), 1);
    let streamed = streamed_periods(&timing, stream_periods as u64)
        .unwrap_or_else(|e| panic!("the stream's periods: {e}")) as usize;
    assert_eq!(count("/timing", Some("stream")), streamed);
    assert_eq!(count("/reference", Some("stream")), streamed);
    assert_eq!(count("/command", Some("stream")), drivers * streamed);
    // A measured state every period, and a reply to every command but
    // those of the last period (the loop stops listening).
    let (periods, commands) = (count("/timing", None), count("/command", None));
    assert!(count("/joint_states", None) + 1 >= periods);
    let replies = count("/feedback", None);
    assert!(
        replies <= commands && replies + drivers >= commands,
        "{replies} replies to {commands} commands"
    );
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

    let rtf = canbus::sim::physics::real_time_factor(URDF, &sim::SimConfig::real_time(), 200)
        .expect("the physics");
    let slow = slow_time_for(rtf);
    let slow_arg = slow.to_string();
    let mode = match slow {
        1 => format!("in real time (physics at {rtf:.2} x real time)"),
        n => format!(
            "in SLOW TIME x{n}: physics at {rtf:.2} x real time here, so mit-sim's and the \
             runtime's clocks run {n} times slower than wall time"
        ),
    };
    // Straight to the process's stderr, past the harness's capture: the
    // mode must show in the output of a passing run.
    let _ = writeln!(std::io::stderr(), "physics walk over {iface} {mode}");
    let run_timeout = RUN_TIMEOUT * slow;

    let mut sim = Command::new(binary("mit-sim", "MIT_SIM_BIN"))
        .args(["--iface", &iface, "--config", &config, "--physics"])
        .args(["--trajectory", &traj, "--slow-time", &slow_arg, "--summary"])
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
    println!("{ready}");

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
        .args(["--slow-time", &slow_arg])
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
    let code = wait(&mut rt, run_timeout, "the runtime");
    let rt_text = format!("{}{}", rt_out.join().unwrap(), rt_err.join().unwrap());
    kill(Pid::from_raw(sim.id() as i32), Signal::SIGTERM).expect("SIGTERM mit-sim");
    let sim_code = wait(&mut sim, run_timeout, "mit-sim");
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
    let stream_periods = CYCLES as usize * gait.cycle_len();
    assert_log_counts(&log_path, report.joints.len(), stream_periods);
}
