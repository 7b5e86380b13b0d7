//! The whole robot behind per-joint driver models, as canbus's simulated
//! MIT drivers would use it: each driver closes its own PD loop at 100 us
//! on its handle's position and velocity, in actuator units.

mod common;

use common::URDF;
use sim::{ActuatorMap, JointHandle, RobotOptions, SharedRobot, SimRobot};

fn assert_send<T: Send>() {}

/// What one simulated driver does: PD in actuator units, saturated.
struct Driver {
    handle: JointHandle,
    target: f32,
    kp: f32,
    kd: f32,
    limit: f32,
}

impl Driver {
    fn tick(&mut self, dt: f32) {
        let t = self.kp * (self.target - self.handle.position()) - self.kd * self.handle.velocity();
        self.handle.step(t.clamp(-self.limit, self.limit), dt);
    }
}

fn robot() -> SharedRobot {
    SharedRobot::new(SimRobot::new(URDF, &RobotOptions::fixed_in_air([0.0, 0.0, 1.5])).unwrap())
}

fn drivers(shared: &SharedRobot, targets: &[(&str, f64)]) -> Vec<Driver> {
    targets
        .iter()
        .map(|&(name, q)| {
            // The ankles through a 1:20 gearbox, the right leg mirrored.
            let gear = if name.ends_with("ankle") { 20.0 } else { 1.0 };
            let direction = if name.starts_with("right_") {
                -1.0
            } else {
                1.0
            };
            let map = ActuatorMap {
                direction,
                zero_offset: 0.05,
                gear_ratio: gear,
            };
            let g2 = (gear * gear) as f32;
            Driver {
                handle: shared.joint(name, map).unwrap(),
                target: (direction * (q - 0.05) * gear) as f32,
                kp: 400.0 / g2,
                // Well damped, but the ankle's kd stays where explicit PD at
                // the 0.5 ms physics step is stable on the light foot.
                kd: if gear > 1.0 { 2.0 } else { 20.0 } / g2,
                limit: (if name.ends_with("ankle") { 38.7 } else { 13.0 } / gear) as f32,
            }
        })
        .collect()
}

const POSE: [(&str, f64); 10] = [
    ("left_hip_roll", 0.05),
    ("left_hip_yaw", 0.0),
    ("left_hip_pitch", -0.3),
    ("left_knee", 0.6),
    ("left_ankle", -0.3),
    ("right_hip_roll", -0.05),
    ("right_hip_yaw", 0.0),
    ("right_hip_pitch", 0.2),
    ("right_knee", 0.3),
    ("right_ankle", 0.1),
];

#[test]
fn drivers_in_lockstep_hold_a_pose_through_their_handles() {
    assert_send::<JointHandle>();
    let shared = robot();
    let mut ds = drivers(&shared, &POSE);
    for _ in 0..10_000 {
        for d in &mut ds {
            d.tick(1e-4);
        }
    }
    let (time, q, v) = shared.with(|r| (r.time(), r.positions().to_vec(), r.velocities().to_vec()));
    assert!((time - 1.0).abs() < 1e-6, "world time {time}");
    for (k, &(name, target)) in POSE.iter().enumerate() {
        println!(
            "{name:>16} q {:+.4} v {:+.4} target {target:+.4}",
            q[k], v[k]
        );
    }
    for (k, &(name, target)) in POSE.iter().enumerate() {
        // PD without gravity compensation sags by gravity torque / kp.
        assert!((q[k] - target).abs() < 0.02, "{name}: {} vs {target}", q[k]);
    }
    // The handles report in actuator units.
    let ankle = &ds[9];
    let expected = -(q[9] - 0.05) * 20.0;
    assert!((f64::from(ankle.handle.position()) - expected).abs() < 1e-3);
}

#[test]
fn the_world_waits_for_the_slowest_driver_and_not_for_a_dropped_one() {
    let shared = robot();
    let mut ds = drivers(&shared, &POSE[..2]);
    for _ in 0..50 {
        ds[0].tick(1e-4);
    }
    assert_eq!(
        shared.with(|r| r.time()),
        0.0,
        "one driver has not stepped yet"
    );
    for _ in 0..50 {
        ds[1].tick(1e-4);
    }
    let t = shared.with(|r| r.time());
    assert!((t - 5e-3).abs() < 1e-9, "both at 5 ms, world at {t}");
    ds.pop();
    for _ in 0..50 {
        ds[0].tick(1e-4);
    }
    let t = shared.with(|r| r.time());
    assert!(
        (t - 10e-3).abs() < 1e-9,
        "the remaining driver leads, world at {t}"
    );
}

/// The vcan set-up: the planar robot on the ground at a plan's first row,
/// the six sagittal joints driven through handles by drivers holding that
/// row, the hip roll and yaw held by the robot's own PD: it stands.
#[test]
fn a_planar_robot_at_the_plan_start_stands_on_driver_handles() {
    let model = common::planar_model();
    let q = common::crouch(&model, 0.3);
    let tau = common::static_torques(&model, &q, &common::BOTH_FEET);
    let traj = sim::Trajectory::parse(&common::hold_csv(&model, &q, &tau, 3), "stand").unwrap();
    let config = sim::SimConfig::default();
    let robot = sim::robot_at_start(URDF, &traj, &config, false).unwrap();
    let shared = SharedRobot::new(robot);
    let joints: Vec<(String, f64, f64)> = model
        .joints
        .iter()
        .skip(3)
        .map(|j| (j.name.clone(), q[j.idx_q], tau[j.idx_v]))
        .collect();
    let mut handles: Vec<(JointHandle, f32, f32, sim::Gains)> = joints
        .iter()
        .map(|(n, q, t)| {
            let h = shared.joint(n, ActuatorMap::IDENTITY).unwrap();
            (h, *q as f32, *t as f32, config.gains_for(n).unwrap())
        })
        .collect();
    for _ in 0..10_000 {
        for (h, q, t, g) in &mut handles {
            let tau = g.kp as f32 * (*q - h.position()) - g.kd as f32 * h.velocity() + *t;
            h.step(tau, 1e-4);
        }
    }
    let base = shared.with(|r| r.base()).unwrap();
    println!("{base:?}");
    assert!((shared.with(|r| r.time()) - 1.0).abs() < 1e-9);
    assert!((base.z - q[1]).abs() < 0.01 && base.pitch.abs() < 0.05 && base.x.abs() < 0.03);
}
