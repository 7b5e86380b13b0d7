//! What the tracker refuses among files the trajectory reader accepts
//! (the reader's own checks are tested in gaitlog, which owns it).

use sim::trajectory::{BASE_COLUMNS, SAMPLE_PERIOD, TrajectoryError};
use sim::{SimConfig, SimError, Trajectory, track};

const URDF: &str = include_str!("../../../models/biped.urdf");

/// A second of standing still: every base column, one joint.
fn hold(joint: &str) -> String {
    let mut s = format!(
        "t,{},{joint}_q,{joint}_v,{joint}_tau\n",
        BASE_COLUMNS.join(",")
    );
    for i in 0..100 {
        s += &format!("{:.2},0,0.88,0,0,0,0,0,0,0\n", i as f64 * SAMPLE_PERIOD);
    }
    s
}

fn parse(text: &str) -> Result<Trajectory, TrajectoryError> {
    Trajectory::parse(text, "t.csv")
}

#[test]
fn the_tracker_refuses_what_it_cannot_play() {
    let config = SimConfig {
        cycles: 1,
        ..SimConfig::default()
    };
    let unknown = parse(&hold("tail")).unwrap();
    assert!(
        matches!(track(URDF, &unknown, &config), Err(SimError::UnknownTrajectoryJoint(j)) if j == "tail")
    );
    let no_base = parse("t,left_knee_q,left_knee_v,left_knee_tau\n0,0,0,0\n0.01,0,0,0\n").unwrap();
    assert!(matches!(
        track(URDF, &no_base, &config),
        Err(SimError::MissingBaseColumn("base_x"))
    ));
    let mut typo = config.clone();
    typo.gains
        .insert("kneee".into(), sim::Gains { kp: 1.0, kd: 0.0 });
    let ok = parse(&hold("left_knee")).unwrap();
    let e = track(URDF, &ok, &typo).err().unwrap().to_string();
    assert!(e.contains("gains.kneee"), "{e}");
    let bad_urdf = track("<robot name='x'><link name='a'/>", &ok, &config)
        .err()
        .unwrap();
    assert!(bad_urdf.to_string().contains("URDF"), "{bad_urdf}");
}
