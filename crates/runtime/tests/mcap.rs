//! The log file itself: a finished log reads whole with the mcap crate's
//! strict reader and with Foxglove's Python `mcap` package, carries the
//! topics, schemas and metadata of CONVENTIONS.md, and a log cut anywhere
//! (a killed process) reads up to the cut and recovers into a whole file.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use common::*;
use mcap::read::{MessageStream, Summary};
use runtime::read::{read_log, recover};
use sha2::{Digest, Sha256};

/// One finished dry-run log (with a URDF) shared by the tests.
fn finished_log() -> &'static (PathBuf, PathBuf) {
    static LOG: OnceLock<(PathBuf, PathBuf)> = OnceLock::new();
    LOG.get_or_init(|| {
        let dir = temp_dir("mcap");
        let traj = write(&dir, "trajectory.csv", &gait_csv(&bus_map()));
        let cfg = write(&dir, "can.toml", BUS_MAP);
        let urdf = write(
            &dir,
            "robot.urdf",
            include_str!("../../../models/biped.urdf"),
        );
        let log = dir.join("run.mcap");
        let p = |p: &Path| p.display().to_string();
        let o = Command::new(env!("CARGO_BIN_EXE_runtime"))
            .args(["--dry-run", "--trajectory", &p(&traj), "--config", &p(&cfg)])
            .args(["--urdf", &p(&urdf), "--log", &p(&log)])
            .args(quick_args(1))
            .output()
            .expect("run the runtime");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        (log, traj)
    })
}

#[test]
fn a_finished_log_reads_whole_with_every_topic_schema_and_metadata() {
    let (log, traj) = finished_log();
    let buf = std::fs::read(log).unwrap();
    let mut schemas = std::collections::BTreeMap::new();
    let mut count = 0u64;
    for m in MessageStream::new(&buf).expect("strict reader") {
        let m = m.expect("every message reads");
        let s = m.channel.schema.as_ref().expect("a schema");
        assert_eq!(m.channel.message_encoding, "json");
        assert_eq!(s.encoding, "jsonschema");
        schemas.insert(m.channel.topic.clone(), s.name.clone());
        serde_json::from_slice::<serde_json::Value>(&m.data).expect("JSON messages");
        count += 1;
    }
    let summary = Summary::read(&buf).unwrap().expect("a summary");
    assert_eq!(summary.stats.unwrap().message_count, count);
    for (topic, schema) in [
        ("/command", "runtime.Command"),
        ("/feedback", "runtime.Feedback"),
        ("/reference", "foxglove.JointStates"),
        ("/joint_states", "foxglove.JointStates"),
        ("/timing", "runtime.Timing"),
        ("/events", "gaitlog.Event"),
        ("/robot_description", "gaitlog.RobotDescription"),
    ] {
        assert_eq!(
            schemas.get(topic).map(String::as_str),
            Some(schema),
            "{topic}"
        );
    }
    let l = read_log(log).unwrap();
    let run = &l.metadata["run"];
    let sha = Sha256::digest(std::fs::read(traj).unwrap());
    let sha: String = sha.iter().map(|b| format!("{b:02x}")).collect();
    assert_eq!(run["trajectory_sha256"], sha);
    assert_eq!(run["config"], BUS_MAP);
    assert_eq!(run["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(run["robot_mass_kg"].parse::<f64>().unwrap().round(), 19.0);
    assert!(l.metadata["run_end"]["outcome"].contains("completed"));
    let js = l.topic("/joint_states").next().unwrap();
    assert!(js.json["timestamp"]["nsec"].is_u64());
    assert_eq!(js.json["joints"].as_array().unwrap().len(), 10);
}

#[test]
fn a_log_cut_anywhere_reads_up_to_the_cut_and_recovers() {
    let (log, _) = finished_log();
    let buf = std::fs::read(log).unwrap();
    let whole = read_log(log).unwrap();
    let dir = temp_dir("cut");
    for frac in [0.25, 0.5, 0.75, 0.99] {
        let cut = dir.join(format!("cut-{frac}.mcap"));
        std::fs::write(&cut, &buf[..(buf.len() as f64 * frac) as usize]).unwrap();
        let l = read_log(&cut).unwrap();
        assert!(l.damage.is_some(), "{frac}");
        assert!(
            l.metadata.contains_key("run"),
            "{frac}: metadata comes first"
        );
        let n = l.messages.len();
        // Past the data section (into the summary) every message survives.
        assert!(n > 0 && n <= whole.messages.len(), "{frac}: {n}");
        assert!(frac > 0.9 || n < whole.messages.len(), "{frac}: {n}");
        for (a, b) in l.messages.iter().zip(&whole.messages) {
            assert_eq!(
                (&a.topic, a.log_time),
                (&b.topic, b.log_time),
                "{frac}: a prefix"
            );
        }
        let fixed = dir.join(format!("fixed-{frac}.mcap"));
        let r = recover(&cut, &fixed).unwrap();
        assert_eq!(r.messages as usize, n);
        let f = read_log(&fixed).unwrap();
        assert_eq!((f.damage, f.messages.len()), (None, n), "{frac}");
    }
}

/// Foxglove's own reader (PyPI `mcap`), through gaitlog's check (skipped,
/// saying so, where python3 or the package is missing, unless
/// REQUIRE_PYTHON_MCAP=1).
#[test]
fn foxglove_python_reader_reads_the_log() {
    let (log, _) = finished_log();
    let Some(v) = gaitlog::python::read_with_python(log).unwrap() else {
        return;
    };
    let l = read_log(log).unwrap();
    for topic in [
        "/command",
        "/feedback",
        "/reference",
        "/joint_states",
        "/timing",
        "/events",
    ] {
        assert_eq!(
            v["counts"][topic].as_u64(),
            Some(l.topic(topic).count() as u64),
            "{topic}"
        );
    }
    assert_eq!(v["schemas"]["/joint_states"], "foxglove.JointStates");
    assert_eq!(
        v["meta"]["run"]["trajectory_sha256"].as_str(),
        Some(l.metadata["run"]["trajectory_sha256"].as_str())
    );
}
