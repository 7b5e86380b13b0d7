//! The topics of a runtime log and the JSON schemas of their messages
//! (CONVENTIONS.md, "MCAP topics").  `/joint_states` and `/reference` use
//! Foxglove's own `foxglove.JointStates` schema name and shape, so that
//! Foxglove plots them as joint states; the others are ours.

pub const COMMAND: &str = "/command";
pub const FEEDBACK: &str = "/feedback";
pub const REFERENCE: &str = "/reference";
pub const JOINT_STATES: &str = "/joint_states";
pub const TIMING: &str = "/timing";
pub const EVENTS: &str = "/events";
pub const ROBOT_DESCRIPTION: &str = "/robot_description";

/// Metadata record names.
pub const META_RUN: &str = "run";
pub const META_RUN_END: &str = "run_end";

/// (topic, schema name, JSON schema).
pub fn topics() -> [(&'static str, &'static str, &'static str); 7] {
    [
        (COMMAND, "runtime.Command", COMMAND_SCHEMA),
        (FEEDBACK, "runtime.Feedback", FEEDBACK_SCHEMA),
        (REFERENCE, "foxglove.JointStates", JOINT_STATES_SCHEMA),
        (JOINT_STATES, "foxglove.JointStates", JOINT_STATES_SCHEMA),
        (TIMING, "runtime.Timing", TIMING_SCHEMA),
        (EVENTS, "runtime.Event", EVENT_SCHEMA),
        (ROBOT_DESCRIPTION, "runtime.RobotDescription", ROBOT_SCHEMA),
    ]
}

const JOINT_STATES_SCHEMA: &str = r#"{
  "title": "foxglove.JointStates",
  "description": "The state of a set of joints at a given time. /reference adds the period k, phase, stream sample and base_x of the plan.",
  "type": "object",
  "properties": {
    "timestamp": {"type": "object", "title": "time",
      "properties": {"sec": {"type": "integer", "minimum": 0}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}}},
    "joints": {"type": "array", "items": {"type": "object", "title": "foxglove.JointState",
      "properties": {
        "name": {"type": "string"},
        "position": {"type": "number", "description": "rad"},
        "velocity": {"type": "number", "description": "rad/s"},
        "effort": {"type": "number", "description": "N m"}}}},
    "k": {"type": "integer"}, "phase": {"type": "string"},
    "sample": {"type": ["integer", "null"]}, "base_x": {"type": ["number", "null"]}
  }
}"#;

const COMMAND_SCHEMA: &str = r#"{
  "title": "runtime.Command",
  "description": "A frame sent to one MIT driver. reference: joint side as planned; joint_command: joint side after the joint limits; actuator: the frame decoded with the driver's ranges (what it receives).",
  "type": "object",
  "properties": {
    "k": {"type": "integer"}, "phase": {"type": "string"},
    "sample": {"type": ["integer", "null"]},
    "joint": {"type": "string"}, "can_id": {"type": "integer"},
    "kind": {"enum": ["zero", "enter_motor_mode", "exit_motor_mode", "command"]},
    "data": {"type": "string", "description": "frame bytes, hex"},
    "sent": {"type": "boolean"},
    "reference": {"type": ["object", "null"], "properties": {"q": {"type": "number"}, "v": {"type": "number"}, "kp": {"type": "number"}, "kd": {"type": "number"}, "tau": {"type": "number"}}},
    "joint_command": {"type": ["object", "null"], "properties": {"q": {"type": "number"}, "v": {"type": "number"}, "kp": {"type": "number"}, "kd": {"type": "number"}, "tau": {"type": "number"}}},
    "actuator": {"type": ["object", "null"], "properties": {"p": {"type": "number"}, "v": {"type": "number"}, "kp": {"type": "number"}, "kd": {"type": "number"}, "t": {"type": "number"}}},
    "clamped": {"type": "array", "items": {"type": "string"}}
  }
}"#;

const FEEDBACK_SCHEMA: &str = r#"{
  "title": "runtime.Feedback",
  "description": "A frame received on a reply id, decoded: actuator units and joint side.",
  "type": "object",
  "properties": {
    "k": {"type": "integer"}, "late": {"type": "boolean"},
    "frame_id": {"type": "integer"}, "data": {"type": "string"},
    "joint": {"type": ["string", "null"]}, "can_id": {"type": ["integer", "null"]},
    "actuator": {"type": ["object", "null"], "properties": {"p": {"type": "number"}, "v": {"type": "number"}, "t": {"type": "number"}}},
    "joint_state": {"type": ["object", "null"], "properties": {"q": {"type": "number"}, "v": {"type": "number"}, "tau": {"type": "number"}}},
    "temperature_raw": {"type": ["integer", "null"]}, "error_code": {"type": ["integer", "null"]},
    "problem": {"type": ["string", "null"]}
  }
}"#;

const TIMING_SCHEMA: &str = r#"{
  "title": "runtime.Timing",
  "description": "One loop period: deadline, wake-up latency, compute time (ns), slots skipped before it.",
  "type": "object",
  "properties": {
    "k": {"type": "integer"}, "phase": {"type": "string"}, "sample": {"type": ["integer", "null"]},
    "period_ns": {"type": "integer"}, "deadline_ns": {"type": "integer"},
    "wake_latency_ns": {"type": "integer"}, "compute_ns": {"type": "integer"},
    "skipped_slots": {"type": "integer"}, "commands": {"type": "integer"}, "replies": {"type": "integer"}
  }
}"#;

const EVENT_SCHEMA: &str = r#"{
  "title": "runtime.Event",
  "description": "Start, phase changes, faults, signals, refusals and the end of a run, with a human-readable reason.",
  "type": "object",
  "properties": {
    "k": {"type": "integer"},
    "kind": {"enum": ["start", "phase", "fault", "signal", "refused", "exit_unconfirmed", "bus_warning", "note", "finished"]},
    "phase": {"type": ["string", "null"]},
    "joint": {"type": ["string", "null"]},
    "reason": {"type": "string"},
    "detail": {}
  }
}"#;

const ROBOT_SCHEMA: &str = r#"{
  "title": "runtime.RobotDescription",
  "type": "object",
  "properties": {"urdf": {"type": "string"}, "path": {"type": "string"}}
}"#;

#[cfg(test)]
mod tests {
    #[test]
    fn schemas_are_json() {
        for (_, _, s) in super::topics() {
            let v: serde_json::Value = serde_json::from_str(s).unwrap();
            assert!(v["title"].is_string());
        }
    }
}
