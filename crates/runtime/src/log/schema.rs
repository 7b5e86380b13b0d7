//! The topics of a runtime log (CONVENTIONS.md, "MCAP topics").  The
//! topics every log shares (`/joint_states`, `/reference`, `/events`,
//! `/robot_description`) are defined once in `gaitlog`; the runtime's own
//! (`/command`, `/feedback`, `/timing`) are defined here, the same way.

use gaitlog::Topic;
pub use gaitlog::topic::{EVENTS, JOINT_STATES, REFERENCE, ROBOT_DESCRIPTION};

/// Metadata record names.
pub const META_RUN: &str = "run";
pub const META_RUN_END: &str = "run_end";

pub const COMMAND: Topic = Topic::new("/command", "runtime.Command", COMMAND_SCHEMA);
pub const FEEDBACK: Topic = Topic::new("/feedback", "runtime.Feedback", FEEDBACK_SCHEMA);
pub const TIMING: Topic = Topic::new("/timing", "runtime.Timing", TIMING_SCHEMA);

/// Every topic of a runtime log, in registration order.
pub const TOPICS: [Topic; 7] = [
    COMMAND,
    FEEDBACK,
    REFERENCE,
    JOINT_STATES,
    TIMING,
    EVENTS,
    ROBOT_DESCRIPTION,
];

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

#[cfg(test)]
mod tests {
    #[test]
    fn schemas_are_json_titled_by_their_name() {
        for t in super::TOPICS {
            let v: serde_json::Value = serde_json::from_str(t.schema).unwrap();
            assert_eq!(v["title"], t.schema_name, "{}", t.name);
        }
    }
}
