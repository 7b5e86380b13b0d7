//! Records as JSON messages.  Runs in the logger thread: allocation and
//! formatting are free to happen here.  The shared topics' shapes come
//! from `gaitlog::message`; the runtime's own topics are built here.

use canbus::BusMap;
use canbus::frame::hex;
use canbus::protocol::decode_command;
use gaitlog::message;
use serde_json::{Value, json};

use super::{
    CommandRecord, Event, EventRecord, FeedbackRecord, FrameKind, PeriodRecord, ReplyProblem,
};
use crate::sequence::{Notice, Setpoint};

fn setpoint(s: &Setpoint) -> Value {
    json!({"q": s.q, "v": s.v, "kp": s.kp, "kd": s.kd, "tau": s.tau})
}

pub fn command(r: &CommandRecord, map: &BusMap) -> Value {
    let j = &map.joints[r.joint];
    let is_command = matches!(r.kind, FrameKind::Command | FrameKind::Zero);
    let actuator = is_command
        .then(|| decode_command(r.frame.data(), &j.ranges).ok())
        .flatten()
        .map(|c| json!({"p": c.p, "v": c.v, "kp": c.kp, "kd": c.kd, "t": c.t}));
    let mut clamped: Vec<String> = r.limit_clamps.names().map(String::from).collect();
    clamped.extend(
        r.encode_clamps
            .fields()
            .map(|f| format!("{f:?}").to_lowercase()),
    );
    json!({
        "k": r.k,
        "phase": r.phase.name(),
        "sample": r.sample,
        "joint": j.name,
        "can_id": j.can_id,
        "kind": r.kind.name(),
        "data": hex(r.frame.data()),
        "sent": r.sent_ok,
        "reference": (r.kind == FrameKind::Command).then(|| setpoint(&r.reference)),
        "joint_command": (r.kind == FrameKind::Command).then(|| setpoint(&r.sent)),
        "actuator": actuator,
        "clamped": clamped,
    })
}

pub fn feedback(r: &FeedbackRecord, map: &BusMap) -> Value {
    let mut v = json!({
        "k": r.k,
        "late": r.late,
        "frame_id": r.frame.id(),
        "data": hex(r.frame.data()),
        "joint": null, "can_id": null, "actuator": null, "joint_state": null,
        "temperature_raw": null, "error_code": null, "problem": null,
    });
    match &r.decoded {
        Ok((i, reply, s)) => {
            v["joint"] = json!(map.joints[*i].name);
            v["can_id"] = json!(reply.id);
            v["actuator"] = json!({"p": reply.p, "v": reply.v, "t": reply.t});
            v["joint_state"] = json!({"q": s.q, "v": s.v, "tau": s.tau});
            if let Some(e) = reply.extra {
                v["temperature_raw"] = json!(e.temperature_raw);
                v["error_code"] = json!(e.error);
            }
        }
        Err(p) => {
            v["problem"] = json!(match p {
                ReplyProblem::UnknownMotor { id } => format!("unknown motor id {id}"),
                ReplyProblem::UnexpectedCanId => "not a reply id of the bus map".to_string(),
                ReplyProblem::Malformed => "malformed reply".to_string(),
            });
        }
    }
    v
}

pub fn timing(r: &PeriodRecord, period_ns: u64) -> Value {
    json!({
        "k": r.k,
        "phase": r.phase.name(),
        "sample": r.sample,
        "period_ns": period_ns,
        "deadline_ns": r.deadline_ns,
        "wake_latency_ns": r.wake_ns.saturating_sub(r.deadline_ns),
        "compute_ns": r.end_ns.saturating_sub(r.wake_ns),
        "skipped_slots": r.skipped,
        "commands": r.commands,
        "replies": r.replies,
    })
}

/// An event as JSON; also its one-line text for the console.
pub fn event(r: &EventRecord, map: &BusMap) -> (Value, String) {
    let name = |j: usize| map.joints.get(j).map(|c| c.name.clone());
    let (kind, phase, joint, reason, detail) = match &r.event {
        Event::Start => ("start", None, None, "run started".to_string(), Value::Null),
        Event::Phase { from, to } => (
            "phase",
            Some(to.name()),
            None,
            format!("{} -> {}", from.name(), to.name()),
            Value::Null,
        ),
        Event::Fault(f) => (
            "fault",
            None,
            f.joint().and_then(name),
            format!("FAULT: {}", f.describe(map)),
            serde_json::to_value(f).unwrap_or(Value::Null),
        ),
        Event::Signal { count } => (
            "signal",
            None,
            None,
            if *count > 1 {
                "stop signal again: damping and exit at once".to_string()
            } else {
                "stop signal (SIGINT/SIGTERM): standing down".to_string()
            },
            json!({"count": count}),
        ),
        Event::Refused(rf) => (
            "refused",
            None,
            name(rf.joint()),
            rf.describe(map),
            Value::Null,
        ),
        Event::ExitUnconfirmed { joint, count } => (
            "exit_unconfirmed",
            None,
            name(*joint),
            format!(
                "{count} driver(s) did not confirm exit motor mode, the first {}",
                name(*joint).unwrap_or_default()
            ),
            Value::Null,
        ),
        Event::BusWarning { text } => ("bus_warning", None, None, text.clone(), Value::Null),
        Event::Note { text } => ("note", None, None, text.clone(), Value::Null),
        Event::Finished(f) => (
            "finished",
            None,
            None,
            format!(
                "run ended: {}, exit code {}",
                serde_json::to_value(f.outcome)
                    .ok()
                    .and_then(|v| v.as_str().map(String::from))
                    .unwrap_or_default(),
                f.exit_code
            ),
            json!({
                "outcome": f.outcome,
                "exit_code": f.exit_code,
                "first_fault": f.first_fault,
                "timing": f.timing,
                "dropped_log_messages": f.dropped,
                "late_replies": f.late_replies,
            }),
        ),
    };
    let extra = json!({"k": r.k, "phase": phase, "joint": joint});
    (message::event(r.t_ns, kind, &reason, detail, extra), reason)
}

/// The event for a sequencer notice.
pub fn notice_event(n: Notice) -> Event {
    match n {
        Notice::Phase { from, to } => Event::Phase { from, to },
        Notice::Refused(r) => Event::Refused(r),
        Notice::EnterUnconfirmed { joint } => {
            Event::Fault(crate::safety::Fault::EnterUnconfirmed { joint })
        }
        Notice::ExitUnconfirmed { joint, count } => Event::ExitUnconfirmed { joint, count },
    }
}
