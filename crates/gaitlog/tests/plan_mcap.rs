//! `plan.mcap` of a real plan (the symmetric gait `dircon plan` wrote,
//! kept in tests/data) read back with the mcap crate's strict reader and
//! with Foxglove's Python reader: the topics, schemas and message counts
//! of CONVENTIONS.md, link poses that agree with the series, and feet on
//! the ground where the plan says they push on it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use gaitlog::synthetic::SyntheticGait;
use gaitlog::{GaitSeries, LogError, Mode, PlanLogOptions, Robot, RobotError, write_plan_mcap};
use mcap::read::{MessageStream, Summary};
use serde_json::Value;

const URDF: &str = include_str!("../../../models/biped.urdf");
const SYMMETRIC: &str = include_str!("data/symmetric.csv");

fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("gaitlog")
        .join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The plan's modes as its solution.json gives them.
fn symmetric_plan() -> GaitSeries {
    let mode = |name: &str, start: f64, end: f64, left: bool| Mode {
        name: name.into(),
        start,
        end,
        left_contact: left,
        right_contact: !left,
    };
    let (t1, t2) = (0.16954657157896674, 0.5295465715789667);
    GaitSeries::from_csv(SYMMETRIC)
        .unwrap()
        .with_modes(vec![
            mode("left_support_0", 0.0, t1, true),
            mode("right_support", t1, t2, false),
            mode("left_support_2", t2, 0.72, true),
        ])
        .unwrap()
}

struct Read {
    schemas: BTreeMap<String, String>,
    messages: BTreeMap<String, Vec<(u64, Value)>>,
}

fn read(path: &Path) -> Read {
    let buf = std::fs::read(path).unwrap();
    let mut r = Read {
        schemas: BTreeMap::new(),
        messages: BTreeMap::new(),
    };
    let mut total = 0;
    for m in MessageStream::new(&buf).expect("the strict reader opens it") {
        let m = m.expect("every message reads");
        let s = m.channel.schema.as_ref().expect("a schema");
        assert_eq!(
            (m.channel.message_encoding.as_str(), s.encoding.as_str()),
            ("json", "jsonschema")
        );
        r.schemas.insert(m.channel.topic.clone(), s.name.clone());
        let v: Value = serde_json::from_slice(&m.data).expect("JSON");
        r.messages
            .entry(m.channel.topic.clone())
            .or_default()
            .push((m.log_time, v));
        total += 1;
    }
    let summary = Summary::read(&buf).unwrap().expect("a summary section");
    assert_eq!(summary.stats.unwrap().message_count, total);
    r
}

fn written(name: &str, cycles: usize) -> (PathBuf, GaitSeries) {
    let series = symmetric_plan();
    let robot = Robot::planar_for(URDF, &series).unwrap();
    let path = out_dir(name).join("plan.mcap");
    let options = PlanLogOptions {
        cycles,
        urdf_path: "models/biped.urdf".into(),
    };
    let log = write_plan_mcap(&path, &series, &robot, &options).unwrap();
    assert_eq!(log.samples, 72 * cycles + 1);
    (path, series)
}

#[test]
fn the_plan_log_has_every_topic_schema_and_count() {
    let (path, _) = written("counts", 2);
    let r = read(&path);
    let expected = [
        ("/robot_description", "gaitlog.RobotDescription", 1),
        ("/tf", "foxglove.FrameTransforms", 145),
        ("/joint_states", "foxglove.JointStates", 145),
        ("/contact_forces", "gaitlog.ContactForces", 145),
        ("/events", "gaitlog.Event", 6),
    ];
    assert_eq!(r.schemas.len(), expected.len(), "{:?}", r.schemas);
    for (topic, schema, count) in expected {
        assert_eq!(r.schemas[topic], schema, "{topic}");
        assert_eq!(r.messages[topic].len(), count, "{topic}");
    }
    assert_eq!(r.messages["/robot_description"][0].1["urdf"], URDF);
    // Every link every 10 ms, stamped with its log time.
    let links = URDF.matches("<link ").count();
    for (i, (t, m)) in r.messages["/tf"].iter().enumerate() {
        assert_eq!(*t, i as u64 * 10_000_000);
        let tf = m["transforms"].as_array().unwrap();
        assert_eq!(tf.len(), links);
        assert_eq!(tf[0]["timestamp"]["nsec"].as_u64(), Some(t % 1_000_000_000));
    }
    let events: Vec<&str> = r.messages["/events"]
        .iter()
        .map(|(_, e)| e["reason"].as_str().unwrap())
        .collect();
    assert!(
        events[1].contains("right touch-down, left lift-off"),
        "{events:?}"
    );
    let js = &r.messages["/joint_states"][10].1;
    assert_eq!(js["joints"].as_array().unwrap().len(), 6);
}

fn vec3(v: &Value) -> [f64; 3] {
    ["x", "y", "z"].map(|k| v[k].as_f64().unwrap())
}

#[test]
fn transforms_follow_the_series_and_stance_feet_stay_on_the_ground() {
    let (path, series) = written("poses", 2);
    let r = read(&path);
    let col = |name: &str, row: usize| series.column(name).unwrap()[row];
    for (k, (_, m)) in r.messages["/tf"].iter().enumerate() {
        // The last cycle keeps the closing row.
        let (cycle, row) = if k == 144 { (1, 72) } else { (k / 72, k % 72) };
        let tf = m["transforms"].as_array().unwrap();
        let find = |child: &str| tf.iter().find(|t| t["child_frame_id"] == child).unwrap();
        // The root in the world: the planar base.
        let root = find("base_link");
        assert_eq!(root["parent_frame_id"], "world");
        let p = vec3(&root["translation"]);
        assert!((p[0] - col("base_x", row) - cycle as f64 * series.stride).abs() < 1e-9);
        assert!((p[2] - col("base_z", row)).abs() < 1e-9);
        let pitch = col("base_pitch", row);
        assert!((root["rotation"]["y"].as_f64().unwrap() - (pitch / 2.0).sin()).abs() < 1e-9);
        // A joint: the knee turns the shank about y in the thigh.
        let shank = find("left_shank");
        assert_eq!(shank["parent_frame_id"], "left_thigh");
        assert!((vec3(&shank["translation"])[2] + 0.38).abs() < 1e-9);
        let q = col("left_knee_q", row);
        assert!((shank["rotation"]["y"].as_f64().unwrap() - (q / 2.0).sin()).abs() < 1e-9);
    }
    // Where the ground pushes, the point is on the ground.
    let mut loaded = 0;
    for (_, m) in &r.messages["/contact_forces"] {
        for c in m["contacts"].as_array().unwrap() {
            if vec3(&c["force"])[2] > 1.0 {
                let z = vec3(&c["position"])[2];
                assert!(z.abs() < 2e-3, "{} at z = {z}", c["name"]);
                loaded += 1;
            }
        }
    }
    assert!(loaded > 145, "{loaded}");
}

#[test]
fn bad_inputs_are_errors() {
    let series = SyntheticGait::default().series().unwrap();
    let robot = Robot::planar_for(URDF, &series).unwrap();
    // A series without a joint the model needs.
    let cols: Vec<(String, Vec<f64>)> = series
        .names()
        .filter(|n| *n != "left_knee_q")
        .map(|n| (n.to_string(), series.column(n).unwrap().to_vec()))
        .collect();
    let short = GaitSeries::from_columns(series.t().to_vec(), cols).unwrap();
    let dir = out_dir("bad");
    let e = write_plan_mcap(
        &dir.join("a.mcap"),
        &short,
        &robot,
        &PlanLogOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(e, LogError::Robot(RobotError::MissingColumn { .. })),
        "{e}"
    );
    assert!(e.to_string().contains("left_knee_q"), "{e}");
    let e = write_plan_mcap(
        &dir.join("no/such/dir/a.mcap"),
        &series,
        &robot,
        &PlanLogOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("cannot create"), "{e}");
    assert!(Robot::planar("<robot", &[]).is_err());
}

/// Foxglove's own reader (PyPI `mcap`) reads the same file.
#[test]
fn foxglove_python_reader_reads_the_plan_log() {
    let (path, _) = written("python", 1);
    let Some(v) = gaitlog::python::read_with_python(&path).unwrap() else {
        return;
    };
    for (topic, n) in [
        ("/robot_description", 1),
        ("/tf", 73),
        ("/joint_states", 73),
        ("/contact_forces", 73),
        ("/events", 3),
    ] {
        assert_eq!(v["counts"][topic].as_u64(), Some(n), "{topic}");
    }
    assert_eq!(v["schemas"]["/tf"], "foxglove.FrameTransforms");
    assert_eq!(v["meta"]["plan"]["period_s"], "0.72");
}

/// The synthetic gait is kinematically sound: by the model's forward
/// kinematics its stance foot is flat on the ground and still.
#[test]
fn the_synthetic_gait_keeps_its_stance_foot_on_the_ground() {
    let series = SyntheticGait::default().series().unwrap();
    let robot = Robot::planar_for(URDF, &series).unwrap();
    let mut data = robot.workspace();
    let heel = robot.link_index("left_heel").unwrap();
    let toe = robot.link_index("left_toe").unwrap();
    let mut stance = Vec::new();
    for row in 0..series.len() {
        let poses = robot.poses_at(&mut data, &series, row, 0.0).unwrap();
        if series.column("left_heel_fz").unwrap()[row] > 1.0 {
            let (h, t) = (
                poses[heel].translation.vector,
                poses[toe].translation.vector,
            );
            assert!(
                h.z.abs() < 1e-9 && t.z.abs() < 1e-9,
                "row {row}: {h:?} {t:?}"
            );
            stance.push(h.x);
        }
    }
    // Still within a stance: the heel (7 cm behind the ankle) stands at
    // the foothold, 0 in mode 0 and one stride on in mode 2.
    assert!(stance.len() > 30);
    let (first, last) = (stance[0], stance[stance.len() - 1]);
    assert!((first + 0.07).abs() < 1e-9 && (last - first - series.stride).abs() < 1e-9);
    assert!(
        stance
            .iter()
            .all(|x| (x - first).abs() < 1e-9 || (x - last).abs() < 1e-9)
    );
}
