//! The robot's bus map, and clear errors for bad ones.

use std::path::Path;

use canbus::protocol::Reply;
use canbus::{BusMap, ConfigError};

const MAP: &str = include_str!("../../../models/can.toml");

fn parse(text: &str) -> Result<BusMap, ConfigError> {
    BusMap::parse(text, Path::new("test.toml"))
}

/// One valid joint, for building bad maps around it.
const JOINT: &str = r#"
[[joint]]
name = "left_knee"
can_id = 4
preset = "mini-cheetah"
rated_torque = 13.0
limits = [-1.0, 1.0]
kp = 40.0
kd = 1.0
"#;

#[test]
fn the_robot_map_matches_the_paper() {
    let map = parse(MAP).unwrap();
    let names: Vec<&str> = map.joints.iter().map(|j| j.name.as_str()).collect();
    let mut expected = Vec::new();
    for side in ["left", "right"] {
        for j in ["hip_roll", "hip_yaw", "hip_pitch", "knee", "ankle"] {
            expected.push(format!("{side}_{j}"));
        }
    }
    assert_eq!(names, expected);
    assert_eq!(map.reply_ids(), [0]);
    let deg = |j: &str| {
        let l = map.joint(j).unwrap().limits;
        (l.min.to_degrees().round(), l.max.to_degrees().round())
    };
    for side in ["left", "right"] {
        assert_eq!(deg(&format!("{side}_hip_roll")), (-15.0, 95.0));
        assert_eq!(deg(&format!("{side}_hip_yaw")), (-45.0, 45.0));
        assert_eq!(deg(&format!("{side}_hip_pitch")), (-47.0, 47.0));
        assert_eq!(deg(&format!("{side}_knee")), (-63.0, 63.0));
        assert_eq!(deg(&format!("{side}_ankle")), (-85.0, 85.0));
        let ankle = map.joint(&format!("{side}_ankle")).unwrap();
        assert_eq!((ankle.gear_ratio, ankle.rated_torque), (20.0, 38.7));
        let knee = map.joint(&format!("{side}_knee")).unwrap();
        assert_eq!((knee.gear_ratio, knee.rated_torque), (1.0, 13.0));
        // The rated torque fits in the actuator's torque range.
        for j in map.joints.iter() {
            assert!(
                j.rated_torque / j.gear_ratio <= j.ranges.t.max,
                "{}",
                j.name
            );
        }
    }
}

#[test]
fn joint_and_actuator_sides_convert_both_ways() {
    let map = parse(MAP).unwrap();
    let a = map.joint("right_ankle").unwrap();
    let c = a.command(0.5, 1.0, 100.0, 2.0, 10.0);
    assert_eq!(a.direction, -1.0);
    assert!((c.p + 10.0).abs() < 1e-5 && (c.v + 20.0).abs() < 1e-5);
    assert!((c.kp - 0.25).abs() < 1e-6 && (c.kd - 0.005).abs() < 1e-6);
    assert!((c.t + 0.5).abs() < 1e-6);
    let s = a.joint_state(&Reply {
        id: a.can_id,
        p: c.p,
        v: c.v,
        t: c.t,
        extra: None,
    });
    assert!((s.q - 0.5).abs() < 1e-6 && (s.v - 1.0).abs() < 1e-6 && (s.tau - 10.0).abs() < 1e-5);
}

fn err(text: &str) -> String {
    parse(text).unwrap_err().to_string()
}

#[test]
fn bad_maps_name_the_cause() {
    let unknown = JOINT.replace("mini-cheetah", "AK99-1");
    let e = parse(&unknown).unwrap_err();
    assert!(matches!(e, ConfigError::UnknownPreset { .. }), "{e}");
    assert!(e.to_string().contains("AK99-1") && e.to_string().contains("mini-cheetah"));

    let twice = format!("{JOINT}{}", JOINT.replace("left_knee", "right_knee"));
    assert!(matches!(
        parse(&twice),
        Err(ConfigError::DuplicateCanId { can_id: 4, .. })
    ));
    let same_name = format!("{JOINT}{}", JOINT.replace("can_id = 4", "can_id = 5"));
    assert!(matches!(
        parse(&same_name),
        Err(ConfigError::DuplicateName { .. })
    ));
    let on_master = JOINT.replace("can_id = 4", "can_id = 4\nmaster_id = 4");
    assert!(matches!(
        parse(&on_master),
        Err(ConfigError::DuplicateCanId { .. })
    ));

    assert!(err(&JOINT.replace("kd = 1.0", "kd = 1.0\nwheels = 3")).contains("wheels"));
    assert!(err(&JOINT.replace("kp = 40.0", "")).contains("kp"));
    assert!(err(&JOINT.replace("can_id = 4", "can_id = 4\ndirection = 2")).contains("direction"));
    assert!(err(&JOINT.replace("[-1.0, 1.0]", "[1.0, -1.0]")).contains("limits"));
    assert!(err(&JOINT.replace("kd = 1.0", "kd = -1.0")).contains("kd"));
    assert!(
        err(&JOINT.replace("can_id = 4", "can_id = 4\ngear_ratio = 0.0")).contains("gear_ratio")
    );
    // A joint range the protocol's position field cannot reach.
    let far = JOINT.replace("can_id = 4", "can_id = 4\ngear_ratio = 20.0");
    assert!(
        err(&far).contains("outside the preset's P range"),
        "{}",
        err(&far)
    );
    // ... unless the range is overridden.
    let wide = format!("{far}[joint.ranges]\np = [-30.0, 30.0]\n");
    parse(&wide).unwrap();
    let empty = format!("{JOINT}[joint.ranges]\nv = [5.0, 5.0]\n");
    assert!(matches!(parse(&empty), Err(ConfigError::Range { .. })));

    assert!(matches!(parse(""), Err(ConfigError::Empty)));
    assert!(matches!(
        parse("[[joint]\n"),
        Err(ConfigError::Parse { .. })
    ));
    assert!(err(&format!("[sim]\nstep_us = 0\n{JOINT}")).contains("step_us"));
    let e = BusMap::load(Path::new("/nonexistent/can.toml")).unwrap_err();
    assert!(
        matches!(e, ConfigError::Read { .. }) && e.to_string().contains("/nonexistent/can.toml")
    );
}

#[test]
fn frames_for_a_joint_go_to_its_driver() {
    let map = parse(MAP).unwrap();
    let j = map.joint("left_knee").unwrap();
    let (f, e) = j.command_frame(&canbus::Command::ZERO);
    assert_eq!((f.id(), f.data()), (4, &e.data[..]));
    assert!(e.clamps.is_empty());
    let f = j.special_frame(canbus::Special::EnterMotorMode);
    assert_eq!(
        (f.id(), f.data()),
        (4, &canbus::Special::EnterMotorMode.bytes()[..])
    );
}
