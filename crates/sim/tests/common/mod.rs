//! Shared by the integration tests: the robot, synthetic trajectories, and
//! a reference integrator of our own dynamics.
#![allow(dead_code)]

pub mod walk;

use dynamics::{Model, RootJoint};
use nalgebra::{DMatrix, DVector};

pub const URDF: &str = include_str!("../../../../models/biped.urdf");

/// The paper's planar model (hip roll and yaw locked at zero).
pub fn planar_model() -> Model {
    let locks: Vec<(String, f64)> = [
        "left_hip_roll",
        "left_hip_yaw",
        "right_hip_roll",
        "right_hip_yaw",
    ]
    .iter()
    .map(|n| (n.to_string(), 0.0))
    .collect();
    dynamics::build_model(URDF, RootJoint::Planar, &locks).unwrap()
}

/// A crouched stance, feet flat under the hips: hip pitch -a, knee 2a,
/// ankle -a, sole at z = 0.  Returns the planar model's q.
pub fn crouch(model: &Model, a: f64) -> DVector<f64> {
    let mut q = DVector::zeros(model.nq);
    let set = |q: &mut DVector<f64>, name: &str, x: f64| {
        let j = &model.joints[model.joint_id(name).unwrap()];
        q[j.idx_q] = x;
    };
    // Hip roll axis to hip pitch axis 0.10 m, thigh and shank 0.38 m,
    // ankle axis 0.06 m above the sole (models/README.md).
    set(&mut q, "base_z", 0.1 + 2.0 * 0.38 * a.cos() + 0.06);
    for side in ["left_", "right_"] {
        set(&mut q, &format!("{side}hip_pitch"), -a);
        set(&mut q, &format!("{side}knee"), 2.0 * a);
        set(&mut q, &format!("{side}ankle"), -a);
    }
    q
}

/// The contact points of both feet.
pub const BOTH_FEET: [&str; 4] = ["left_heel", "left_toe", "right_heel", "right_toe"];

/// One-leg stance on the left foot: the left leg crouched by `a`, the
/// right foot lifted flat (hip -b, knee 2b, ankle -b with b > a).
pub fn left_stance(model: &Model, a: f64, b: f64) -> DVector<f64> {
    let mut q = crouch(model, a);
    for (name, x) in [
        ("right_hip_pitch", -b),
        ("right_knee", 2.0 * b),
        ("right_ankle", -b),
    ] {
        q[model.joints[model.joint_id(name).unwrap()].idx_q] = x;
    }
    q
}

/// The joint torques that hold `q` still on the contact points `points`
/// (heel and toe frames): `g(q) = J_c^T f + S^T tau`, with the contact
/// forces `f` (x and z per point) the least-norm solution of the base rows.
pub fn static_torques(model: &Model, q: &DVector<f64>, points: &[&str]) -> DVector<f64> {
    let mut data = dynamics::Data::new(model);
    let g = dynamics::gravity_torques(model, &mut data, q.as_slice())
        .unwrap()
        .clone();
    let mut jt = DMatrix::zeros(model.nv, 2 * points.len());
    for (k, p) in points.iter().enumerate() {
        let f = model.frame_id(p).unwrap();
        let j = dynamics::frame_jacobian(model, &mut data, q.as_slice(), f).unwrap();
        for c in 0..model.nv {
            jt[(c, 2 * k)] = j[(0, c)];
            jt[(c, 2 * k + 1)] = j[(2, c)];
        }
    }
    let f = jt.rows(0, 3).into_owned().pseudo_inverse(1e-12).unwrap() * g.rows(0, 3);
    for k in 0..points.len() {
        assert!(
            f[2 * k + 1] > 0.0,
            "{}: the ground would pull ({:.1} N)",
            points[k],
            f[2 * k + 1]
        );
    }
    let tau = &g - &jt * f;
    assert!(tau.rows(0, 3).norm() < 1e-9, "base rows not balanced");
    tau
}

/// `trajectory.csv` text (CONVENTIONS.md) of the planar model holding `q`
/// with torques `tau` for `rows` samples.
pub fn hold_csv(model: &Model, q: &DVector<f64>, tau: &DVector<f64>, rows: usize) -> String {
    let joints: Vec<&dynamics::Joint<f64>> = model.joints.iter().skip(3).collect();
    let mut s = String::from("t,base_x,base_z,base_pitch,base_vx,base_vz,base_pitch_rate");
    for j in &joints {
        s += &format!(",{0}_q,{0}_v,{0}_tau", j.name);
    }
    s += "\n";
    for r in 0..rows {
        s += &format!("{:.2},{},{},{},0,0,0", r as f64 * 0.01, q[0], q[1], q[2]);
        for j in &joints {
            s += &format!(",{},0,{}", q[j.idx_q], tau[j.idx_v]);
        }
        s += "\n";
    }
    s
}

/// RK4 of `a = aba(q, v, 0)` for `duration` at step `h`: the reference
/// the engine is compared with.
pub fn rk4_free(
    model: &Model,
    q0: &[f64],
    v0: &[f64],
    h: f64,
    duration: f64,
) -> (DVector<f64>, DVector<f64>) {
    let mut data = dynamics::Data::new(model);
    let tau = vec![0.0; model.nv];
    let mut acc = |q: &DVector<f64>, v: &DVector<f64>| {
        dynamics::aba(model, &mut data, q.as_slice(), v.as_slice(), &tau)
            .unwrap()
            .clone()
    };
    let (mut q, mut v) = (
        DVector::from_column_slice(q0),
        DVector::from_column_slice(v0),
    );
    for _ in 0..(duration / h).round() as usize {
        let a1 = acc(&q, &v);
        let (q2, v2) = (&q + &v * (h / 2.0), &v + &a1 * (h / 2.0));
        let a2 = acc(&q2, &v2);
        let (q3, v3) = (&q + &v2 * (h / 2.0), &v + &a2 * (h / 2.0));
        let a3 = acc(&q3, &v3);
        let (q4, v4) = (&q + &v3 * h, &v + &a3 * h);
        let a4 = acc(&q4, &v4);
        q += (&v + &v2 * 2.0 + &v3 * 2.0 + &v4) * (h / 6.0);
        v += (&a1 + &a2 * 2.0 + &a3 * 2.0 + &a4) * (h / 6.0);
    }
    (q, v)
}

/// The robot's bus map (models/can.toml).
pub const BUS_MAP: &str = include_str!("../../../../models/can.toml");

/// The default symmetric gait as `dircon plan` wrote it (see
/// tests/data/README.md): an input for the tests that drive the physics
/// over a bus, where planning in the test (or in the VM) would take
/// minutes.
pub const PLANNED_GAIT: &str = include_str!("../data/symmetric_trajectory.csv");

/// `models/can.toml` made to carry `gait`: every joint's gains replaced
/// by the simulation's defaults (`SimConfig`), the damping capped at what
/// the driver's KD range carries, and a joint's velocity range widened
/// where the gait is faster than it (to 1.25 times the gait's fastest).
/// The bus map's own gains are a tenth of what the simulated robot needs
/// to walk (crates/sim README), and its ankle drivers (AK80-6 v1.0 behind
/// 20:1) carry +/-2.25 rad/s at the ankle where the planned gait reaches
/// 4.3 rad/s: the commanded velocity would be clamped, and the damping
/// would brake the ankle a third of the cycle.  Both are facts about the
/// bench configuration, not about the pipeline these tests check.
pub fn bus_map_for(gait: &sim::Trajectory) -> String {
    let map = canbus::BusMap::parse(BUS_MAP, "models/can.toml".as_ref()).expect("can.toml");
    let config = sim::SimConfig::default();
    let mut out = String::new();
    let mut joint: Option<&canbus::JointConfig> = None;
    for line in BUS_MAP.lines() {
        let key = line.split('=').next().unwrap_or("").trim();
        if key == "name" {
            let name = line.split('"').nth(1).unwrap_or("");
            joint = map.joint(name);
        }
        let gains = joint.and_then(|j| Some((j, config.gains_for(&j.name)?)));
        match (key, gains) {
            ("kp", Some((_, g))) => out += &format!("kp = {:.3}\n", g.kp),
            ("kd", Some((j, g))) => {
                let g2 = f64::from(j.gear_ratio * j.gear_ratio);
                out += &format!("kd = {:.3}\n", g.kd.min(f64::from(j.ranges.kd.max) * g2));
                let fastest = gait
                    .joint(&j.name)
                    .map_or(0.0, |t| t.v.iter().fold(0.0, |m: f64, v| m.max(v.abs())));
                let needed = 1.25 * fastest * f64::from(j.gear_ratio);
                if needed > f64::from(j.ranges.v.max) {
                    out += &format!("ranges = {{ v = [{:.1}, {:.1}] }}\n", -needed, needed);
                }
            }
            _ => {
                out += line;
                out.push('\n');
            }
        }
    }
    out
}
