//! The JSON messages of the shared topics ([`crate::topic`]), built in one
//! place so that a plan, a simulation and a run write the same shapes.
//! Writers add fields of their own through `extra` objects.

use nalgebra::Isometry3;
use serde_json::{Value, json};

/// Foxglove's time: seconds and nanoseconds.
pub fn timestamp(t_ns: u64) -> Value {
    json!({"sec": t_ns / 1_000_000_000, "nsec": t_ns % 1_000_000_000})
}

/// Log time of `t` seconds on the log's clock (negative times clamp to 0).
pub fn nanoseconds(t: f64) -> u64 {
    (t.max(0.0) * 1e9).round() as u64
}

/// `value` with the fields of the object `extra` added (anything else in
/// `extra` is ignored).
pub fn merged(mut value: Value, extra: Value) -> Value {
    if let (Some(o), Value::Object(e)) = (value.as_object_mut(), extra) {
        o.extend(e);
    }
    value
}

/// `foxglove.JointStates` from (name, position, velocity, effort), in
/// `f64` or `f32` (the runtime's).
pub fn joint_states<'a, N: Into<f64>>(
    t_ns: u64,
    joints: impl IntoIterator<Item = (&'a str, N, N, N)>,
    extra: Value,
) -> Value {
    let joints: Vec<Value> = joints
        .into_iter()
        .map(|(name, q, v, tau)| {
            let (q, v, tau) = (q.into(), v.into(), tau.into());
            json!({"name": name, "position": q, "velocity": v, "effort": tau})
        })
        .collect();
    merged(
        json!({"timestamp": timestamp(t_ns), "joints": joints}),
        extra,
    )
}

/// The `/robot_description` message.
pub fn robot_description(urdf: &str, path: &str) -> Value {
    json!({"urdf": urdf, "path": path})
}

/// One `foxglove.FrameTransform`: `child` placed in `parent`.
pub fn frame_transform(t_ns: u64, parent: &str, child: &str, pose: &Isometry3<f64>) -> Value {
    let p = pose.translation.vector;
    let r = pose.rotation.quaternion();
    json!({
        "timestamp": timestamp(t_ns),
        "parent_frame_id": parent,
        "child_frame_id": child,
        "translation": {"x": p.x, "y": p.y, "z": p.z},
        "rotation": {"x": r.i, "y": r.j, "z": r.k, "w": r.w},
    })
}

/// `foxglove.FrameTransforms` from (parent, child, pose of child in parent).
pub fn frame_transforms<'a>(
    t_ns: u64,
    transforms: impl IntoIterator<Item = (&'a str, &'a str, Isometry3<f64>)>,
) -> Value {
    let list: Vec<Value> = transforms
        .into_iter()
        .map(|(parent, child, pose)| frame_transform(t_ns, parent, child, &pose))
        .collect();
    json!({"transforms": list})
}

/// One contact point's force (and position, when known), world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactForce<'a> {
    pub name: &'a str,
    pub position: Option<[f64; 3]>,
    pub force: [f64; 3],
}

/// The `/contact_forces` message.
pub fn contact_forces<'a>(
    t_ns: u64,
    contacts: impl IntoIterator<Item = ContactForce<'a>>,
) -> Value {
    let xyz = |v: [f64; 3]| json!({"x": v[0], "y": v[1], "z": v[2]});
    let list: Vec<Value> = contacts
        .into_iter()
        .map(|c| json!({"name": c.name, "position": c.position.map(xyz), "force": xyz(c.force)}))
        .collect();
    json!({"timestamp": timestamp(t_ns), "frame_id": "world", "contacts": list})
}

/// An `/events` message: what happened (`kind`) and why, in words.
pub fn event(t_ns: u64, kind: &str, reason: &str, detail: Value, extra: Value) -> Value {
    let base = json!({
        "t": t_ns as f64 * 1e-9,
        "kind": kind,
        "reason": reason,
        "detail": detail,
    });
    merged(base, extra)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_states_carry_time_joints_and_extras() {
        let v = joint_states(1_500_000_000, [("a", 0.25f32, 0.0, 1.0)], json!({"k": 3}));
        assert_eq!(v["timestamp"], json!({"sec": 1, "nsec": 500_000_000}));
        assert_eq!(v["joints"][0]["position"], 0.25);
        assert_eq!(v["k"], 3);
    }

    #[test]
    fn a_transform_carries_a_unit_quaternion() {
        let pose = Isometry3::new(
            nalgebra::Vector3::new(1.0, 2.0, 3.0),
            nalgebra::Vector3::y() * 0.5,
        );
        let v = frame_transform(0, "world", "base_link", &pose);
        let r = &v["rotation"];
        let n: f64 = ["x", "y", "z", "w"]
            .iter()
            .map(|k| r[k].as_f64().unwrap().powi(2))
            .sum();
        assert!((n - 1.0).abs() < 1e-12);
        assert_eq!(v["translation"]["z"], 3.0);
        assert!((r["y"].as_f64().unwrap() - 0.25f64.sin()).abs() < 1e-12);
    }
}
