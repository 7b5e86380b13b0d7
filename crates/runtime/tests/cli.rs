//! The `runtime` binary on any host: its help, its refusal of bad input
//! before the bus is touched (exit 2), and whole dry runs (simulated
//! drivers inside the process): completed, interrupted by SIGINT (130),
//! killed by SIGKILL (the log readable up to its last second).

mod common;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::checks::assert_stream_matches_plan;
use common::*;
use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;
use runtime::read::read_log;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_runtime"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("run the runtime binary")
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// A directory with a good trajectory and bus map.
fn inputs(name: &str) -> (PathBuf, PathBuf, PathBuf) {
    let dir = temp_dir(name);
    let traj = write(&dir, "trajectory.csv", &gait_csv(&bus_map()));
    let cfg = write(&dir, "can.toml", BUS_MAP);
    (dir, traj, cfg)
}

#[test]
fn help_shows_every_default() {
    let o = run(&["--help"]);
    assert!(o.status.success());
    let h = text(&o);
    for d in [
        "[default: out/trajectory.csv]",
        "[default: models/can.toml]",
        "[default: 10]",
        "[default: out/runtime-YYYYMMDD-HHMMSS.mcap, UTC]",
        "[default: 2]",
        "[default: 5]",
        "[default: zero]",
        "left_hip_roll,left_hip_yaw",
    ] {
        assert!(h.contains(d), "--help lacks {d}:\n{h}");
    }
    assert_eq!(run(&["--cycles", "2"]).status.code(), Some(2), "no --iface");
}

#[test]
fn bad_input_is_refused_before_the_bus_is_opened() {
    let (dir, traj, cfg) = inputs("bad");
    let good = gait_csv(&bus_map());
    let lines: Vec<&str> = good.lines().collect();
    let truncated = good[..good.len() - 30].to_string();
    let mut bad_row: Vec<&str> = lines[5].split(',').collect();
    bad_row[8] = "NaN";
    let nan = good.replacen(lines[5], &bad_row.join(","), 1);
    let names = good.replace("left_knee_", "left_kne_");
    let slow: String = lines
        .iter()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                l.to_string()
            } else {
                let (t, rest) = l.split_once(',').unwrap();
                format!("{:.6},{rest}", t.parse::<f64>().unwrap() * 2.0)
            }
        })
        .map(|l| l + "\n")
        .collect();
    let dup = BUS_MAP.replacen("can_id = 5", "can_id = 4", 1);
    let preset = BUS_MAP.replacen("preset = \"AK80-9-v2\"", "preset = \"AK80-9\"", 1);
    let t = |name: &str, body: &str| write(&dir, name, body);
    let cases: Vec<(&str, PathBuf, PathBuf, &str)> = vec![
        (
            "missing",
            dir.join("nope.csv"),
            cfg.clone(),
            "cannot read trajectory",
        ),
        (
            "truncated",
            t("trunc.csv", &truncated),
            cfg.clone(),
            "fields where the header has",
        ),
        (
            "nan",
            t("nan.csv", &nan),
            cfg.clone(),
            "not a finite number",
        ),
        (
            "names",
            t("names.csv", &names),
            cfg.clone(),
            "not on the bus map: left_kne",
        ),
        (
            "20 ms",
            t("slow.csv", &slow),
            cfg.clone(),
            "time step 0.020000",
        ),
        (
            "duplicate id",
            traj.clone(),
            t("dup.toml", &dup),
            "both use CAN id 4",
        ),
        (
            "preset",
            traj.clone(),
            t("preset.toml", &preset),
            "unknown motor preset \"AK80-9\"",
        ),
    ];
    for (what, tr, cf, expect) in cases {
        let o = run(&[
            "--iface",
            "no-such-can0",
            "--trajectory",
            s(&tr),
            "--config",
            s(&cf),
            "--log",
            s(&dir.join("x.mcap")),
        ]);
        let out = text(&o);
        assert_eq!(o.status.code(), Some(2), "{what}: {out}");
        assert!(out.contains(expect), "{what}: expected {expect:?} in {out}");
        // Refused before the interface was even opened.
        assert!(!out.contains("CAN interface"), "{what}: {out}");
        assert!(!dir.join("x.mcap").exists(), "{what}: a log was started");
    }
    let names_err = text(&run(&[
        "--iface",
        "x",
        "--trajectory",
        s(&dir.join("names.csv")),
        "--config",
        s(&cfg),
    ]));
    assert!(
        names_err.contains("left_knee"),
        "both sides named: {names_err}"
    );
    // Good input, no such interface: that is the error then.
    let o = run(&[
        "--iface",
        "no-such-can0",
        "--trajectory",
        s(&traj),
        "--config",
        s(&cfg),
        "--log",
        s(&dir.join("y.mcap")),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o).contains("cannot open CAN interface no-such-can0"),
        "{}",
        text(&o)
    );
    // Slow time only on a virtual CAN interface: not on any other, not in
    // a dry run (whose in-process drivers keep wall time).
    let cases: [(&[&str], &str); 2] = [
        (&["--iface", "no-such-can0"], "not a virtual CAN interface"),
        (&["--dry-run"], "--slow-time needs --iface"),
    ];
    for (bus, expect) in cases {
        let o = bin()
            .args(bus)
            .args(["--slow-time", "4", "--trajectory", s(&traj)])
            .args(["--config", s(&cfg), "--log", s(&dir.join("z.mcap"))])
            .output()
            .expect("run the runtime binary");
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert!(text(&o).contains(expect), "{}", text(&o));
        assert!(!dir.join("z.mcap").exists(), "a log was started");
    }
}

fn dry_run(dir: &Path, traj: &Path, cfg: &Path, cycles: u32) -> (Child, PathBuf) {
    let log = dir.join("run.mcap");
    let child = bin()
        .args([
            "--dry-run",
            "--trajectory",
            s(traj),
            "--config",
            s(cfg),
            "--log",
            s(&log),
        ])
        .args(quick_args(cycles))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start a dry run");
    (child, log)
}

fn wait(mut child: Child, limit: Duration) -> Output {
    let end = Instant::now() + limit;
    while child.try_wait().expect("wait").is_none() {
        if Instant::now() > end {
            let _ = child.kill();
            panic!("the runtime did not end within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("output")
}

#[test]
fn a_dry_run_completes_and_its_log_reports() {
    let (dir, traj, cfg) = inputs("dry");
    let (child, log) = dry_run(&dir, &traj, &cfg, 1);
    let o = wait(child, Duration::from_secs(60));
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let out = text(&o);
    // A busy machine may skip a slot; the trajectory stays on the clock,
    // so the samples left out are those of the slots skipped (the log
    // says which slots were skipped where).
    let streamed =
        assert_stream_matches_plan(&bus_map(), &plan(), &read_log(&log).unwrap(), ROWS as u64)
            .periods;
    assert!(
        out.contains(&format!("COMPLETED: {streamed} streaming periods")),
        "{out}"
    );
    assert!(out.contains("wake-up latency p50"), "{out}");
    assert!(out.contains("overruns"), "{out}");
    let r = run(&["report", s(&log)]);
    assert!(r.status.success(), "{}", text(&r));
    assert!(text(&r).contains("outcome: completed"), "{}", text(&r));
    let j = run(&["report", "--json", s(&log)]);
    let v: serde_json::Value = serde_json::from_slice(&j.stdout).expect("report --json is JSON");
    assert_eq!(v["joints"].as_array().unwrap().len(), 10);
    assert!(v["specific_resistance"].is_null(), "no mass without a URDF");
    assert_eq!(
        run(&["report", s(&dir.join("none.mcap"))]).status.code(),
        Some(2)
    );
}

/// A pipe whose reader has gone.
fn gone() -> Stdio {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    Stdio::from(writer)
}

/// Standard output a pipe whose reader has gone (`runtime ... | head`):
/// the run completes and the report is written as far as anyone reads it,
/// neither of them a panic reported as an internal error.
#[test]
fn a_reader_that_has_gone_is_no_error() {
    let (dir, traj, cfg) = inputs("gone");
    let log = dir.join("run.mcap");
    let o = bin()
        .args(["--dry-run", "--trajectory", s(&traj), "--config", s(&cfg)])
        .args(["--log", s(&log)])
        .args(quick_args(1))
        .stdout(gone())
        .output()
        .expect("run the runtime binary");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(!err.contains("internal error"), "{err}");
    assert!(read_log(&log).is_ok(), "the run's log is whole");
    for args in [vec!["report", s(&log)], vec!["report", "--json", s(&log)]] {
        let r = bin().args(&args).stdout(gone()).output().expect("report");
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(0), "{args:?}: {err}");
        assert!(!err.contains("internal error"), "{args:?}: {err}");
    }
}

/// Standard error a pipe whose reader has gone (`runtime ... 2>&1 | tee`,
/// the `tee` killed): bad input is still refused with exit 2, and a run
/// interrupted by SIGINT still stands down and exits 130. With
/// `eprintln!` the first panicked, and the second's signal thread
/// panicked in the middle of the run, and the panic hook with it, which
/// aborted the process.
#[test]
fn a_standard_error_that_has_gone_is_no_panic() {
    let (dir, traj, cfg) = inputs("stderr-gone");
    let o = bin()
        .args(["--dry-run", "--trajectory", s(&dir.join("none.csv"))])
        .args(["--config", s(&cfg)])
        .stderr(gone())
        .output()
        .expect("run the runtime binary");
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    let log = dir.join("run.mcap");
    let child = bin()
        .args(["--dry-run", "--trajectory", s(&traj), "--config", s(&cfg)])
        .args(["--log", s(&log)])
        .args(quick_args(20))
        .stdout(Stdio::piped())
        .stderr(gone())
        .spawn()
        .expect("start a dry run");
    std::thread::sleep(Duration::from_millis(1500));
    kill(Pid::from_raw(child.id() as i32), Signal::SIGINT).expect("SIGINT");
    let o = wait(child, Duration::from_secs(30));
    assert_eq!(o.status.code(), Some(130), "{}", text(&o));
    let l = read_log(&log).unwrap();
    let r = runtime::report::report(&l);
    assert_eq!(r.outcome.as_deref(), Some("interrupted"));
}

#[test]
fn sigint_during_a_dry_run_stands_down_and_exits_130() {
    let (dir, traj, cfg) = inputs("sigint");
    let (child, log) = dry_run(&dir, &traj, &cfg, 20);
    std::thread::sleep(Duration::from_millis(1500));
    kill(Pid::from_raw(child.id() as i32), Signal::SIGINT).expect("SIGINT");
    let o = wait(child, Duration::from_secs(30));
    assert_eq!(o.status.code(), Some(130), "{}", text(&o));
    assert!(text(&o).contains("INTERRUPTED"), "{}", text(&o));
    let l = read_log(&log).unwrap();
    assert_eq!(l.damage, None);
    let r = runtime::report::report(&l);
    assert_eq!(r.outcome.as_deref(), Some("interrupted"));
    let map = bus_map();
    let k = l
        .topic("/events")
        .find(|m| m.json["kind"] == "signal")
        .and_then(|m| m.json["k"].as_u64())
        .expect("signal event");
    common::checks::assert_ramped_down_then_exit(&map, &l, k, 30 + 20 + 1);
}

#[test]
fn a_killed_run_leaves_a_log_readable_up_to_its_last_second() {
    let (dir, traj, cfg) = inputs("kill");
    let started = Instant::now();
    let (child, log) = dry_run(&dir, &traj, &cfg, 50);
    std::thread::sleep(Duration::from_millis(2600));
    let killed_after = started.elapsed();
    kill(Pid::from_raw(child.id() as i32), Signal::SIGKILL).expect("SIGKILL");
    let o = wait(child, Duration::from_secs(10));
    assert_eq!(o.status.code(), None, "killed by a signal");
    let l = read_log(&log).unwrap();
    assert!(l.damage.is_some(), "a killed log has no end");
    let last = l.messages.iter().map(|m| m.log_time).max().unwrap_or(0);
    let lost = killed_after.as_secs_f64() - last as f64 * 1e-9;
    assert!(
        lost < 1.2,
        "{lost:.2} s lost (the log must lose at most about a second)"
    );
    assert!(l.topic("/command").count() > 1000);
    assert!(l.metadata.contains_key("run"));
    // Recovered into a complete file with the same messages.
    let fixed = dir.join("fixed.mcap");
    let r = run(&["recover", s(&log), s(&fixed)]);
    assert!(r.status.success(), "{}", text(&r));
    let f = read_log(&fixed).unwrap();
    assert_eq!(f.damage, None, "the recovered file is whole");
    assert_eq!(f.messages.len(), l.messages.len());
    assert_eq!(f.metadata.get("run"), l.metadata.get("run"));
    let rep = run(&["report", s(&fixed)]);
    assert!(text(&rep).contains("outcome: unknown"), "{}", text(&rep));
}
