//! Tracking synthetic trajectories with the default gains: stances held on
//! the ground (both feet, one foot), a foot put down (one touchdown), and
//! a swing-leg motion in the air with the base fixed.  Tolerances are the
//! measured values (printed) with a margin of 2 to 3.

mod common;

use common::{BOTH_FEET, URDF, crouch, hold_csv, left_stance, planar_model, static_torques};
use dynamics::RootJoint;
use sim::gait::Side;
use sim::{RobotOptions, SetPoint, SimConfig, SimRobot, Trajectory, track};

fn stance(q: &nalgebra::DVector<f64>, points: &[&str]) -> Trajectory {
    let model = planar_model();
    let tau = static_torques(&model, q, points);
    Trajectory::parse(&hold_csv(&model, q, &tau, 21), "stance").unwrap()
}

/// The settings the stances are held at: the offline defaults, and the
/// real-time ones of the physics behind simulated drivers (1 ms, one
/// solver iteration: `SimConfig::real_time`), which must hold them as well.
fn settings() -> [(&'static str, SimConfig); 2] {
    [
        ("default", SimConfig::default()),
        ("real time", SimConfig::real_time()),
    ]
}

/// Crouched on both feet for 2 s (measured: RMS 0.0020 rad, base drift
/// 7 mm, no foot event; at the real-time settings RMS 0.0022 rad).
#[test]
fn crouched_stance_is_held_for_two_seconds() {
    for (name, config) in settings() {
        println!("{name} settings:");
        crouched_stance(&config);
    }
}

fn crouched_stance(config: &SimConfig) {
    let q = crouch(&planar_model(), 0.3);
    let out = track(URDF, &stance(&q, &BOTH_FEET), config).unwrap();
    let r = &out.report;
    println!("{r}");
    assert!(!r.fell, "{:?}", r.fall);
    assert!((r.simulated_s - 2.0).abs() < 1e-6);
    assert_eq!(r.completed_cycles, 10);
    assert!(
        r.tracking_rms_max_rad < 5e-3,
        "RMS {}",
        r.tracking_rms_max_rad
    );
    let end = out.log.samples.last().unwrap().base.unwrap();
    println!("base at the end {end:?}");
    assert!(end.x.abs() < 0.02 && (end.z - q[1]).abs() < 0.005 && end.pitch.abs() < 0.02);
    assert!(r.touchdowns.is_empty(), "{:?}", r.touchdowns);
    assert!(
        out.log
            .samples
            .iter()
            .skip(5)
            .all(|s| s.foot_contact == [true, true])
    );
    // The ground carries the robot: about 18.5 kg on the feet.
    let s = out.log.samples.last().unwrap();
    let fz: f64 = s.link_forces.iter().map(|f| f[2]).sum();
    assert!((fz - 18.532 * 9.81).abs() < 5.0, "ground force {fz} N");
}

/// On the left foot, the right one lifted, for 2 s (measured: RMS 0.011
/// rad, at the real-time settings 0.011); the right foot never touches.
#[test]
fn one_leg_stance_is_held() {
    for (name, config) in settings() {
        println!("{name} settings:");
        one_leg_stance(&config);
    }
}

fn one_leg_stance(config: &SimConfig) {
    let q = left_stance(&planar_model(), 0.15, 0.35);
    let out = track(URDF, &stance(&q, &BOTH_FEET[..2]), config).unwrap();
    let r = &out.report;
    println!("{r}");
    assert!(!r.fell, "{:?}", r.fall);
    assert!(
        r.tracking_rms_max_rad < 0.03,
        "RMS {}",
        r.tracking_rms_max_rad
    );
    assert!(r.touchdowns.is_empty());
    assert!(
        out.log
            .samples
            .iter()
            .skip(5)
            .all(|s| s.foot_contact == [true, false])
    );
}

/// Why the PD law runs at the physics rate: the same one-leg stance with
/// each torque computed once per 10 ms and held falls (measured at 0.53 s).
#[test]
fn torque_held_for_ten_milliseconds_falls() {
    let q = left_stance(&planar_model(), 0.15, 0.35);
    let config = SimConfig {
        pd_every_step: false,
        ..SimConfig::default()
    };
    let r = track(URDF, &stance(&q, &BOTH_FEET[..2]), &config)
        .unwrap()
        .report;
    println!("{r}");
    assert!(r.fell);
}

/// The right foot lowered from the one-leg stance onto the ground, stood
/// on, and lifted again: one touchdown next to the left foot, at the
/// planned time, and one complete right stance of the planned duration.
#[test]
fn a_foot_put_down_and_lifted_is_one_step() {
    let model = planar_model();
    let mut csv = String::new();
    for r in 0..180 {
        let t = r as f64 * 0.01;
        // Down between 0.3 s and 0.6 s, on the ground until 1.2 s, up
        // again by 1.5 s: a periodic cycle.
        let s = ((t - 0.3) / 0.3).min((1.5 - t) / 0.3).clamp(0.0, 1.0);
        let q = left_stance(&model, 0.15, 0.35 - 0.2 * s);
        let points: &[&str] = if s < 1.0 { &BOTH_FEET[..2] } else { &BOTH_FEET };
        let one = hold_csv(&model, &q, &static_torques(&model, &q, points), 1);
        let mut lines = one.lines();
        let header = lines.next().unwrap();
        if r == 0 {
            csv += header;
            csv += "\n";
        }
        let row = lines.next().unwrap();
        csv += &format!("{t:.2}{}\n", &row[row.find(',').unwrap()..]);
    }
    let traj = Trajectory::parse(&csv, "put down").unwrap();
    let config = SimConfig {
        cycles: 1,
        ..SimConfig::default()
    };
    let r = track(URDF, &traj, &config).unwrap().report;
    println!("{r}\n{:?}\n{:?}", r.touchdowns, r.stances);
    assert!(!r.fell, "{:?}", r.fall);
    assert_eq!(r.touchdowns.len(), 1, "{:?}", r.touchdowns);
    let td = &r.touchdowns[0];
    assert_eq!(td.foot, Side::Right);
    assert!(
        (0.5..0.65).contains(&td.time_s),
        "touchdown at {}",
        td.time_s
    );
    assert!(td.step_length_m.abs() < 0.02, "step {}", td.step_length_m);
    assert_eq!(r.step_length_m.right, Some(td.step_length_m));
    assert_eq!(r.step_length_m.left, None);
    let right = r.support_duration_s.right.expect("a complete right stance");
    assert!((right - 0.65).abs() < 0.1, "right stance {right} s");
    assert_eq!(
        r.support_duration_s.left, None,
        "the left stance never ends"
    );
}

/// A swing-leg motion in the air, base fixed: set-points at 100 Hz with the
/// inverse-dynamics torque as feedforward, through the stepping interface.
/// Measured: RMS 5.4e-3 to 6.3e-3 rad on the moving joints, which is the
/// half-sample lag of set-points held for 10 ms (RMS speed x 5 ms); the
/// hip roll and yaw, held at zero, 5e-9 rad.
#[test]
fn swing_leg_motion_in_the_air_is_tracked() {
    let mut robot = SimRobot::new(URDF, &RobotOptions::fixed_in_air([0.0, 0.0, 1.5])).unwrap();
    let model = dynamics::build_model(URDF, RootJoint::Fixed, &[]).unwrap();
    let mut data = dynamics::Data::new(&model);
    let config = SimConfig::default();
    let n = model.nv;
    let w = 2.0 * std::f64::consts::PI / 1.0;
    // Hip pitch, knee and ankle of both legs, half a cycle apart.
    let reference = |t: f64| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (mut q, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for (side, phase) in [("left_", 0.0), ("right_", std::f64::consts::PI)] {
            let p = w * t + phase;
            for (joint, amp, offset, shift) in [
                ("hip_pitch", 0.25, 0.0, 0.0),
                ("knee", 0.3, 0.5, 1.0),
                ("ankle", 0.2, -0.2, 0.5),
            ] {
                let k = model.joint_id(&format!("{side}{joint}")).unwrap();
                q[k] = offset + amp * (p + shift).sin();
                v[k] = amp * w * (p + shift).cos();
                a[k] = -amp * w * w * (p + shift).sin();
            }
        }
        (q, v, a)
    };
    let (q0, v0, _) = reference(0.0);
    robot.set_state(&q0, &v0).unwrap();
    let names = robot
        .dof_names()
        .iter()
        .map(|s| s.to_string())
        .collect::<Vec<_>>();
    let mut sq = vec![0.0; n];
    let samples = 200;
    for k in 0..samples {
        let t = k as f64 * 0.01;
        let (q, v, a) = reference(t);
        let tau = dynamics::rnea(&model, &mut data, &q, &v, &a)
            .unwrap()
            .clone();
        for j in 0..n {
            assert!(
                tau[j].abs() < model.effort_limit[j],
                "the reference needs {} N m",
                tau[j]
            );
        }
        for j in 0..n {
            let e = robot.positions()[j] - q[j];
            sq[j] += e * e;
            let g = config.gains_for(&names[j]).unwrap();
            let sp = SetPoint {
                q: q[j],
                v: v[j],
                kp: g.kp,
                kd: g.kd,
                tau: tau[j],
            };
            robot.set_setpoint(j, sp).unwrap();
        }
        for _ in 0..20 {
            robot.step().unwrap();
        }
    }
    assert!((robot.time() - 2.0).abs() < 1e-6);
    for j in 0..n {
        let rms = (sq[j] / samples as f64).sqrt();
        println!("{:>16} RMS {rms:.2e} rad", names[j]);
        assert!(rms < 1.5e-2, "{} RMS {rms}", names[j]);
    }
}
