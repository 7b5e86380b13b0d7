//! The topics that plan, simulation and runtime logs share (CONVENTIONS.md,
//! "MCAP topics"), each defined once: its name, its schema's name and its
//! JSON schema.  `/tf`, `/joint_states` and `/reference` carry Foxglove's
//! own schema names and shapes, so that Foxglove's 3D panel and plots
//! read them with no set-up; the others are ours.  A log that writes
//! topics of its own (the runtime's `/command`) defines them as
//! [`Topic`]s too and registers them with the same writer.

/// A topic of JSON messages with a JSON-schema schema.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Topic {
    pub name: &'static str,
    pub schema_name: &'static str,
    pub schema: &'static str,
}

impl Topic {
    pub const fn new(name: &'static str, schema_name: &'static str, schema: &'static str) -> Self {
        Self {
            name,
            schema_name,
            schema,
        }
    }
}

/// Schema pieces that several schemas hold: Foxglove's time and an
/// x, y, z vector (macros, so that `concat!` can join them at compile
/// time).
macro_rules! time_schema {
    () => {
        r#"{"type": "object", "title": "time", "properties": {"sec": {"type": "integer", "minimum": 0}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}}}"#
    };
}
macro_rules! xyz_schema {
    () => {
        r#"{"type": "object", "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}}"#
    };
}

/// The URDF text, once, at time 0.
pub const ROBOT_DESCRIPTION: Topic = Topic::new(
    "/robot_description",
    "gaitlog.RobotDescription",
    r#"{
  "title": "gaitlog.RobotDescription",
  "description": "The robot's URDF, once at the start of the log.",
  "type": "object",
  "properties": {"urdf": {"type": "string"}, "path": {"type": "string"}}
}"#,
);

/// Every link's pose, every 10 ms: the root link in `world`, each other
/// link in its URDF parent link.
pub const TF: Topic = Topic::new(
    "/tf",
    "foxglove.FrameTransforms",
    concat!(
        r#"{
  "title": "foxglove.FrameTransforms",
  "description": "An array of transforms between frames: each URDF link in its parent link, the root link in world.",
  "type": "object",
  "properties": {"transforms": {"type": "array", "items": {
    "title": "foxglove.FrameTransform", "type": "object", "properties": {
      "timestamp": "#,
        time_schema!(),
        r#",
      "parent_frame_id": {"type": "string"},
      "child_frame_id": {"type": "string"},
      "translation": "#,
        xyz_schema!(),
        r#",
      "rotation": {"type": "object", "title": "foxglove.Quaternion",
        "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"}}}
  }}}}
}"#
    ),
);

const JOINT_STATES_SCHEMA: &str = concat!(
    r#"{
  "title": "foxglove.JointStates",
  "description": "The state of a set of joints at a given time. Writers may add top-level fields: the runtime's period k, phase, stream sample, cycle and base_x of the plan.",
  "type": "object",
  "properties": {
    "timestamp": "#,
    time_schema!(),
    r#",
    "joints": {"type": "array", "items": {"type": "object", "title": "foxglove.JointState",
      "properties": {
        "name": {"type": "string"},
        "position": {"type": "number", "description": "rad"},
        "velocity": {"type": "number", "description": "rad/s"},
        "effort": {"type": "number", "description": "N m"}}}},
    "k": {"type": "integer"}, "phase": {"type": "string"},
    "sample": {"type": ["integer", "null"]}, "cycle": {"type": ["integer", "null"]},
    "base_x": {"type": ["number", "null"]}
  }
}"#
);

/// The joints' measured (or simulated, or planned in a plan log) state.
pub const JOINT_STATES: Topic =
    Topic::new("/joint_states", "foxglove.JointStates", JOINT_STATES_SCHEMA);

/// The plan's joint states at the same time (simulation and runtime).
pub const REFERENCE: Topic = Topic::new("/reference", "foxglove.JointStates", JOINT_STATES_SCHEMA);

/// Ground reaction force at each contact point, world frame.
pub const CONTACT_FORCES: Topic = Topic::new(
    "/contact_forces",
    "gaitlog.ContactForces",
    concat!(
        r#"{
  "title": "gaitlog.ContactForces",
  "description": "The ground's force on each contact point (N) and the point's position (m, null if unknown), both in the world frame.",
  "type": "object",
  "properties": {
    "timestamp": "#,
        time_schema!(),
        r#",
    "frame_id": {"type": "string"},
    "contacts": {"type": "array", "items": {"type": "object", "properties": {
      "name": {"type": "string"},
      "position": {"anyOf": ["#,
        xyz_schema!(),
        r#", {"type": "null"}]},
      "force": "#,
        xyz_schema!(),
        r#"}}}
  }
}"#
    ),
);

/// Mode changes, faults, start and stop, with a human-readable reason.
pub const EVENTS: Topic = Topic::new(
    "/events",
    "gaitlog.Event",
    r#"{
  "title": "gaitlog.Event",
  "description": "Something that happened, with a human-readable reason. kind: mode (a plan's contact mode begins), start, phase, fault, signal, refused, exit_unconfirmed, bus_warning, note, finished (the runtime's).",
  "type": "object",
  "properties": {
    "t": {"type": "number", "description": "s on the log's clock"},
    "kind": {"type": "string"},
    "reason": {"type": "string"},
    "detail": {},
    "k": {"type": "integer"},
    "phase": {"type": ["string", "null"]},
    "joint": {"type": ["string", "null"]}
  }
}"#,
);

/// What a plan log carries, in this order.
pub const PLAN_TOPICS: [Topic; 5] = [ROBOT_DESCRIPTION, TF, JOINT_STATES, CONTACT_FORCES, EVENTS];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schemas_are_json_titled_by_their_name() {
        for t in PLAN_TOPICS.iter().chain([&REFERENCE]) {
            let v: serde_json::Value = serde_json::from_str(t.schema).unwrap();
            assert_eq!(v["title"], t.schema_name, "{}", t.name);
        }
    }
}
