//! Tests on a real SocketCAN bus (a vcan interface): the simulated drivers
//! run in another process (`mit-sim`), this process is the client.
//!
//! Every test calls `canbus::vcan::test_interface()` first (skip, or fail
//! under `REQUIRE_VCAN=1`).  The tests are tolerant of slow emulation: they
//! count frames and check their order and content, with generous timeouts.
//! `MIT_SIM_BIN` overrides the path of the `mit-sim` binary.

use std::io::{BufRead, BufReader, Read};
use std::path::PathBuf;
use std::process::{Child, Command as Process, Stdio};
use std::sync::Mutex;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use canbus::config::BusMap;
use canbus::protocol::{Command, Reply, Special, encode_command};
use canbus::{Bus, Frame, SocketCanBus};
use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;

/// The robot's own bus map, compiled in: the VM that runs these tests has
/// only the test binary and mit-sim, not the source tree.
const BUS_MAP: &str = include_str!("../../../models/can.toml");
const REPLY_TIMEOUT: Duration = Duration::from_secs(5);
const START_TIMEOUT: Duration = Duration::from_secs(60);

/// The tests share one interface; run them one at a time so that their
/// frames cannot meet.
static SERIAL: Mutex<()> = Mutex::new(());

fn sim_bin() -> PathBuf {
    std::env::var_os("MIT_SIM_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_mit-sim")))
}

fn bus_map() -> BusMap {
    BusMap::parse(BUS_MAP, "models/can.toml".as_ref()).expect("models/can.toml is valid")
}

/// mit-sim in a child process; killed if the test panics.
struct Sim {
    child: Child,
    stderr: Option<std::thread::JoinHandle<String>>,
}

impl Sim {
    fn start(iface: &str, name: &str, extra: &[&str]) -> Sim {
        let dir = std::env::temp_dir().join(format!("canbus-vcan-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let config = dir.join(format!("{name}.toml"));
        std::fs::write(&config, BUS_MAP).expect("write bus map");
        let mut child = Process::new(sim_bin())
            .args(["--iface", iface, "--config"])
            .arg(&config)
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {}: {e}", sim_bin().display()));
        let stdout = child.stdout.take().expect("stdout");
        let mut stderr = child.stderr.take().expect("stderr");
        let stderr = std::thread::spawn(move || {
            let mut s = String::new();
            let _ = stderr.read_to_string(&mut s);
            s
        });
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if line.starts_with("mit-sim: ready") {
                    let _ = tx.send(line);
                }
            }
        });
        let mut sim = Sim {
            child,
            stderr: Some(stderr),
        };
        if rx.recv_timeout(START_TIMEOUT).is_err() {
            let _ = sim.child.kill();
            let _ = sim.child.wait();
            let err = sim.stderr.take().map(|h| h.join().unwrap_or_default());
            panic!(
                "mit-sim did not get ready; stderr: {}",
                err.unwrap_or_default()
            );
        }
        sim
    }

    /// SIGTERM, then the exit code and stderr.
    fn stop(mut self) -> (Option<i32>, String) {
        let pid = Pid::from_raw(self.child.id() as i32);
        kill(pid, Signal::SIGTERM).expect("SIGTERM mit-sim");
        let end = Instant::now() + Duration::from_secs(30);
        let status = loop {
            if let Some(s) = self.child.try_wait().expect("wait") {
                break s;
            }
            assert!(Instant::now() < end, "mit-sim did not stop after SIGTERM");
            std::thread::sleep(Duration::from_millis(20));
        };
        let err = self.stderr.take().map(|h| h.join().unwrap_or_default());
        (status.code(), err.unwrap_or_default())
    }
}

impl Drop for Sim {
    fn drop(&mut self) {
        if let Ok(None) = self.child.try_wait() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

/// Sends `data` to driver `can_id` and waits for its reply; every reply
/// must decode and come from the driver that was addressed.
fn ask(bus: &mut SocketCanBus, map: &BusMap, can_id: u8, data: &[u8]) -> Reply {
    bus.send(&Frame::new(can_id.into(), data).unwrap())
        .expect("send");
    let deadline = Instant::now() + REPLY_TIMEOUT;
    let frame = bus
        .recv(deadline)
        .expect("receive")
        .unwrap_or_else(|| panic!("no reply from driver {can_id} within {REPLY_TIMEOUT:?}"));
    let (i, reply) = map
        .decode_reply(&frame)
        .unwrap_or_else(|e| panic!("reply {frame} to driver {can_id} does not decode: {e}"));
    assert_eq!(
        map.joints[i].can_id, can_id,
        "reply {frame} from the wrong driver"
    );
    reply
}

fn open_client(iface: &str, map: &BusMap) -> SocketCanBus {
    SocketCanBus::open(iface, &map.reply_ids()).expect("open the client socket")
}

#[test]
fn drivers_in_another_process_answer_enter_command_exit() {
    let Some(iface) = canbus::vcan::test_interface() else {
        return;
    };
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let map = bus_map();
    let mut bus = open_client(&iface, &map);
    // The watchdog has its own test; here it must not trip between two
    // rounds however slow the emulator is.
    let sim = Sim::start(&iface, "sequence", &["--watchdog-ms", "1000"]);
    let mut replies = 0;

    // Zero-gain commands read the state: every driver at rest at zero.
    for j in &map.joints {
        let e = encode_command(&Command::ZERO, &j.ranges);
        let r = ask(&mut bus, &map, j.can_id, &e.data);
        replies += 1;
        assert_eq!(r.extra.is_some(), j.reply_len == 8, "{}", j.name);
        assert!(r.p.abs() <= j.ranges.p.step(16), "{}: p = {}", j.name, r.p);
        assert!(r.t.abs() <= j.ranges.t.step(12), "{}: t = {}", j.name, r.t);
    }
    for j in &map.joints {
        ask(&mut bus, &map, j.can_id, &Special::EnterMotorMode.bytes());
        replies += 1;
    }
    // Hold a target inside each joint's range for at least a second of
    // wall time, one command per driver per round.
    let target = |j: &canbus::JointConfig| 0.2 * j.limits.max.min(-j.limits.min);
    let start = Instant::now();
    let mut last = vec![None; map.joints.len()];
    let mut rounds = 0;
    while rounds < 20 || start.elapsed() < Duration::from_secs(1) {
        for (i, j) in map.joints.iter().enumerate() {
            let c = j.command(target(j), 0.0, j.kp, j.kd, 0.0);
            let e = encode_command(&c, &j.ranges);
            assert!(e.clamps.is_empty(), "{}: {:?}", j.name, e.clamps);
            last[i] = Some(ask(&mut bus, &map, j.can_id, &e.data));
            replies += 1;
        }
        rounds += 1;
        std::thread::sleep(Duration::from_millis(10));
    }
    // The direct-drive joints have settled near their targets (the ankles'
    // gains are tiny at the actuator and they settle slowly; they must
    // only have moved the right way).
    for (j, r) in map.joints.iter().zip(&last) {
        let q = j.joint_state(r.as_ref().unwrap()).q;
        let goal = target(j);
        let tol = if j.gear_ratio == 1.0 {
            0.5 * goal.abs()
        } else {
            goal.abs()
        };
        assert!((q - goal).abs() < tol, "{}: q = {q}, target {goal}", j.name);
    }
    for j in &map.joints {
        ask(&mut bus, &map, j.can_id, &Special::ExitMotorMode.bytes());
        replies += 1;
    }
    // At rest no torque is produced.
    for j in &map.joints {
        let e = encode_command(&Command::ZERO, &j.ranges);
        let r = ask(&mut bus, &map, j.can_id, &e.data);
        replies += 1;
        assert!(r.t.abs() <= j.ranges.t.step(12), "{}: t = {}", j.name, r.t);
    }
    let (code, stderr) = sim.stop();
    assert_eq!(code, Some(0), "mit-sim exit; stderr:\n{stderr}");
    let n = map.joints.len();
    assert_eq!(replies, n * (4 + rounds));
    // Each driver counted the same traffic.
    for j in &map.joints {
        let line = stderr
            .lines()
            .find(|l| l.contains(&format!(" {} ", j.name)))
            .unwrap_or_else(|| panic!("no summary for {} in:\n{stderr}", j.name));
        let expect = format!(
            "{} frames, {} commands, 1 enter, 1 exit",
            4 + rounds,
            2 + rounds
        );
        assert!(line.contains(&expect), "{line} (expected {expect})");
    }
}

#[test]
fn watchdog_zeroes_the_command_after_silence() {
    let Some(iface) = canbus::vcan::test_interface() else {
        return;
    };
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let map = bus_map();
    let j = map.joint("left_knee").unwrap().clone();
    let mut bus = open_client(&iface, &map);
    // A long watchdog, so that a slow emulator does not trip it between
    // two frames that are 10 ms apart.
    let sim = Sim::start(
        &iface,
        "watchdog",
        &["--only", "left_knee", "--watchdog-ms", "300"],
    );
    let push = Command {
        t: 1.0,
        ..Command::ZERO
    };
    let e = encode_command(&push, &j.ranges);
    ask(&mut bus, &map, j.can_id, &Special::EnterMotorMode.bytes());
    ask(&mut bus, &map, j.can_id, &e.data);
    std::thread::sleep(Duration::from_millis(10));
    let before = ask(&mut bus, &map, j.can_id, &e.data);
    assert!(
        (before.t - 1.0).abs() < 0.02,
        "torque before silence {}",
        before.t
    );
    std::thread::sleep(Duration::from_millis(1500));
    let after = ask(&mut bus, &map, j.can_id, &e.data);
    assert!(after.t.abs() < 0.01, "torque after silence {}", after.t);
    ask(&mut bus, &map, j.can_id, &Special::ExitMotorMode.bytes());
    let (code, stderr) = sim.stop();
    assert_eq!(code, Some(0), "stderr:\n{stderr}");
    assert!(
        !stderr.contains(" 0 watchdog"),
        "the watchdog did not trip: {stderr}"
    );
}

#[test]
fn malformed_frames_still_get_replies_and_others_get_none() {
    let Some(iface) = canbus::vcan::test_interface() else {
        return;
    };
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let map = bus_map();
    let mut bus = open_client(&iface, &map);
    let sim = Sim::start(&iface, "malformed", &["--only", "left_hip_roll"]);
    // The firmware replies to every frame on its id, whatever its length.
    ask(&mut bus, &map, 1, &[1, 2, 3]);
    ask(&mut bus, &map, 1, &[]);
    // A driver that is not served does not answer.
    bus.send(&Frame::new(2, &[0; 8]).unwrap()).unwrap();
    let quiet = bus
        .recv(Instant::now() + Duration::from_millis(300))
        .unwrap();
    assert_eq!(quiet, None, "an unserved id answered");
    let (code, stderr) = sim.stop();
    assert_eq!(code, Some(0), "stderr:\n{stderr}");
    assert!(
        stderr.contains("2 frames, 0 commands, 0 enter, 0 exit, 0 zero, 2 malformed"),
        "{stderr}"
    );
}

#[test]
fn slow_time_is_allowed_on_the_test_interface() {
    let Some(iface) = canbus::vcan::test_interface() else {
        return;
    };
    canbus::vcan::check_slow_time(&iface, 8).expect("vcan is virtual");
}

/// Reads until the bus is quiet for a while: the frames' counters and the
/// drops the socket reported.
fn drain(bus: &mut SocketCanBus) -> (Vec<u32>, u64) {
    let (mut counters, mut dropped) = (Vec::new(), 0u64);
    loop {
        match bus.recv(Instant::now() + Duration::from_millis(300)) {
            Ok(Some(f)) => counters.push(u32::from_le_bytes(f.data()[..4].try_into().unwrap())),
            Ok(None) => return (counters, dropped),
            Err(canbus::BusError::RxDropped { dropped: n, .. }) => dropped += u64::from(n),
            Err(e) => panic!("unexpected bus error: {e}"),
        }
    }
}

#[test]
fn a_full_receive_queue_is_reported_with_how_many_frames_were_dropped() {
    let Some(iface) = canbus::vcan::test_interface() else {
        return;
    };
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    const ID: u16 = 0x123;
    // A CAN frame's buffer costs the receive queue far more than 128
    // bytes, so this overflows whatever the default queue size.
    let queue_bytes: u32 = std::fs::read_to_string("/proc/sys/net/core/rmem_default")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(0);
    let sent = (queue_bytes / 128).clamp(3000, 200_000);
    let mut reader = SocketCanBus::open(&iface, &[ID]).expect("open the reader");
    let mut writer = SocketCanBus::open(&iface, &[]).expect("open the writer");
    let send = |writer: &mut SocketCanBus, n: u32| {
        let frame = Frame::new(ID, &n.to_le_bytes()).unwrap();
        for _ in 0..1000 {
            match writer.send(&frame) {
                Ok(()) => return,
                Err(canbus::BusError::TxQueueFull { .. }) => {
                    std::thread::sleep(Duration::from_millis(1))
                }
                Err(e) => panic!("send {n}: {e}"),
            }
        }
        panic!("send {n}: the transmit queue stayed full");
    };
    // Far more than the reader's receive buffer holds, while it does not
    // read; paced so that the interface's own backlog never overflows
    // (drops there are the kernel's, not this socket's, and uncounted).
    for n in 0..sent {
        send(&mut writer, n);
        if n % 50 == 49 {
            std::thread::sleep(Duration::from_millis(2));
        }
    }
    let (mut counters, mut dropped) = drain(&mut reader);
    assert!(
        !counters.is_empty() && (counters.len() as u32) < sent,
        "{} of {sent} frames read: the queue did not overflow",
        counters.len()
    );
    // The drops are counted on the next frame the kernel queues.
    send(&mut writer, sent);
    let (after, more) = drain(&mut reader);
    counters.extend(after);
    dropped += more;
    assert!(dropped > 0, "no drops reported");
    assert_eq!(
        counters.len() as u64 + dropped,
        u64::from(sent) + 1,
        "{} frames read, {dropped} reported dropped",
        counters.len()
    );
    assert!(
        counters.windows(2).all(|w| w[0] < w[1]),
        "frames out of order"
    );
    assert_eq!(counters.last(), Some(&sent), "the last frame was read");
}
