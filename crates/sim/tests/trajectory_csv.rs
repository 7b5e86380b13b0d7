//! The trajectory reader (CONVENTIONS.md): what it accepts and what it
//! says about files it refuses.

use sim::trajectory::{SAMPLE_PERIOD, TrajectoryError};
use sim::{SimConfig, SimError, Trajectory, track};

const URDF: &str = include_str!("../../../models/biped.urdf");

/// `n` rows of a walking-like cycle `period` samples long: base advancing
/// at 0.25 m/s, one joint moving periodically.
fn cycle(n: usize, period: usize, joint: &str) -> String {
    let mut s = format!(
        "t,base_x,base_z,base_pitch,base_vx,base_vz,base_pitch_rate,{joint}_q,{joint}_v,{joint}_tau,\
         left_heel_fx,left_heel_fz\n"
    );
    for i in 0..n {
        let t = i as f64 * SAMPLE_PERIOD;
        let q = 0.1 * (i as f64 * 2.0 * std::f64::consts::PI / period as f64).cos();
        s += &format!("{t:.2},{:.4},0.88,0,0.25,0,0,{q:.6},0,0,0,90\n", 0.25 * t);
    }
    s
}

fn parse(text: &str) -> Result<Trajectory, TrajectoryError> {
    Trajectory::parse(text, "t.csv")
}

#[test]
fn an_open_cycle_loads() {
    let t = parse(&cycle(72, 72, "left_knee")).unwrap();
    assert_eq!((t.rows(), t.cycle_len(), t.closed), (72, 72, false));
    assert_eq!(t.joints[0].name, "left_knee");
    assert_eq!(t.contacts.len(), 2);
    assert_eq!(t.base.len(), 6);
    assert!((t.cycle_time() - 0.72).abs() < 1e-12);
    // 71 steps of 2.5 mm cover 0.1775 m; the 72nd closes the cycle.
    assert!((t.stride().unwrap() - 0.18).abs() < 1e-3);
    assert_eq!(t.row_of(73), (1, 1));
}

#[test]
fn a_closed_cycle_does_not_play_its_last_row_twice() {
    let t = parse(&cycle(73, 72, "left_knee")).unwrap();
    assert!(t.closed);
    assert_eq!(t.cycle_len(), 72);
    assert!((t.stride().unwrap() - 0.18).abs() < 1e-9);
}

#[test]
fn windows_line_ends_and_blank_lines_are_fine() {
    let text = cycle(10, 10, "left_knee").replace('\n', "\r\n") + "\r\n\r\n";
    assert_eq!(parse(&text).unwrap().rows(), 10);
}

#[test]
fn bad_files_say_what_is_wrong_and_where() {
    let e = |s: &str| parse(s).unwrap_err().to_string();
    assert!(e("").contains("empty"));
    assert!(e("x,a_q,a_v,a_tau\n0,0,0,0\n").contains("first column"));
    assert!(e("t,a_q,a_v\n0,0,0\n0.01,0,0\n").contains("no a_tau"));
    assert!(e("t,a_pos\n").contains("\"a_pos\""));
    assert!(e("t,a_q,a_q\n").contains("twice"));
    assert!(e("t,base_x\n0,0\n").contains("no joint columns"));
    assert!(e("t,a_q,a_v,a_tau\n0,0,0,0\n0.01,0,0\n").contains("t.csv:3: 3 fields"));
    assert!(e("t,a_q,a_v,a_tau\n0,0,0,0\n0.01,NaN,0,0\n").contains("t.csv:3: column a_q is NaN"));
    assert!(e("t,a_q,a_v,a_tau\n0,0,0,0\n0.01,x,0,0\n").contains("\"x\" is not a number"));
    assert!(e("t,a_q,a_v,a_tau\n0,0,0,0\n").contains("at least 2"));
    assert!(e("t,a_q,a_v,a_tau\n0.5,0,0,0\n0.51,0,0,0\n").contains("starts at 0.5"));
    assert!(
        e("t,a_q,a_v,a_tau\n0,0,0,0\n0.01,0,0,0\n0.03,0,0,0\n")
            .contains("t.csv:4: time step 0.020000")
    );
    let jump = e("t,a_q,a_v,a_tau\n0,0,0,0\n0.01,0.1,0,0\n0.02,0.2,0,0\n0.03,0.3,0,0\n");
    assert!(
        jump.contains("not periodic") && jump.contains("a jumps by 0.3000"),
        "{jump}"
    );
}

#[test]
fn a_missing_file_names_its_path() {
    let e = Trajectory::load(std::path::Path::new("/nonexistent/trajectory.csv")).unwrap_err();
    assert!(e.to_string().contains("/nonexistent/trajectory.csv"));
}

#[test]
fn the_tracker_refuses_what_it_cannot_play() {
    let config = SimConfig {
        cycles: 1,
        ..SimConfig::default()
    };
    let unknown = parse(&cycle(10, 10, "tail")).unwrap();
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
    let ok = parse(&cycle(10, 10, "left_knee")).unwrap();
    let e = track(URDF, &ok, &typo).err().unwrap().to_string();
    assert!(e.contains("gains.kneee"), "{e}");
    let bad_urdf = track("<robot name='x'><link name='a'/>", &ok, &config)
        .err()
        .unwrap();
    assert!(bad_urdf.to_string().contains("URDF"), "{bad_urdf}");
}
