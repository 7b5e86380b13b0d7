//! What went over the bus, read back: frames seen by a tap, sorted per
//! driver, decoded to joint side, and checked against the plan and the log.

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use canbus::protocol::{Special, decode_command};
use canbus::{Bus, BusMap, Frame, JointConfig};
use runtime::read::LogContents;
use serde_json::Value;

/// A frame and when the tap saw it.
#[derive(Debug, Clone, Copy)]
pub struct Seen {
    pub at: Instant,
    pub frame: Frame,
}

/// What one driver was sent, in order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sent {
    Command([u8; 8]),
    Enter,
    Exit,
    Other,
}

/// Receives from `tap` until `stop` is set and then `quiet` passes without
/// a frame (or `limit` passes).
pub fn collect(
    tap: &mut dyn Bus,
    stop: &AtomicBool,
    quiet: Duration,
    limit: Duration,
) -> Vec<Seen> {
    let mut out = Vec::new();
    let end = Instant::now() + limit;
    while Instant::now() < end {
        match tap.recv(Instant::now() + quiet) {
            Ok(Some(frame)) => out.push(Seen {
                at: Instant::now(),
                frame,
            }),
            Ok(None) if stop.load(Ordering::SeqCst) => break,
            _ => {}
        }
    }
    out
}

/// What a frame to a driver is.
pub fn classify(frame: &Frame) -> Sent {
    match (Special::from_bytes(frame.data()), frame.data().try_into()) {
        (Some(Special::EnterMotorMode), _) => Sent::Enter,
        (Some(Special::ExitMotorMode), _) => Sent::Exit,
        (None, Ok(d)) => Sent::Command(d),
        _ => Sent::Other,
    }
}

/// Frames addressed to each driver (by its CAN id), classified.
pub fn per_driver(map: &BusMap, seen: &[Seen]) -> Vec<Vec<(Instant, Sent)>> {
    let mut out = vec![Vec::new(); map.joints.len()];
    for s in seen {
        if let Some(i) = map
            .joints
            .iter()
            .position(|j| u16::from(j.can_id) == s.frame.id())
        {
            out[i].push((s.at, classify(&s.frame)));
        }
    }
    out
}

/// The replies the tap saw (frames on a master id), in order.
pub fn replies(map: &BusMap, seen: &[Seen]) -> Vec<Frame> {
    let ids = map.reply_ids();
    seen.iter()
        .filter(|s| ids.contains(&s.frame.id()))
        .map(|s| s.frame)
        .collect()
}

/// A command frame decoded to joint side: (q, v, kp, kd, tau).
pub fn joint_side(j: &JointConfig, data: &[u8]) -> [f32; 5] {
    let c = decode_command(data, &j.ranges).expect("an 8-byte command");
    let (g, d) = (j.gear_ratio, j.direction);
    [
        d * c.p / g + j.zero_offset,
        d * c.v / g,
        c.kp * g * g,
        c.kd * g * g,
        d * c.t * g,
    ]
}

/// One quantisation step of each joint-side field, with a little slack
/// for single-precision rounding.
pub fn steps(j: &JointConfig) -> [f32; 5] {
    let r = &j.ranges;
    let g = j.gear_ratio;
    let s = |x: f32| x * 1.01 + 1e-5;
    [
        s(r.p.step(16) / g),
        s(r.v.step(12) / g),
        s(r.kp.step(12) * g * g),
        s(r.kd.step(12) * g * g),
        s(r.t.step(12) * g),
    ]
}

/// The data bytes of the log's `/command` messages per joint name, in order.
pub fn logged_commands(log: &LogContents) -> HashMap<String, Vec<Value>> {
    let mut out: HashMap<String, Vec<Value>> = HashMap::new();
    for m in log.topic("/command") {
        let name = m.json["joint"].as_str().unwrap_or("?").to_string();
        out.entry(name).or_default().push(m.json.clone());
    }
    out
}

/// Frame bytes as the log writes them.
pub fn hex(data: &[u8]) -> String {
    canbus::frame::hex(data)
}

/// Checks that the log holds every frame the tap saw, commands per driver
/// and replies in order, byte for byte, and nothing else.  Replies that
/// came after the runtime's last frame on the bus may be missing from the
/// log's end: a driver lagging behind (an emulated VM's stall) answers
/// after the runtime stopped waiting; every reply before that frame was in
/// the runtime's socket when it last read it.
pub fn assert_log_holds_the_bus(map: &BusMap, log: &LogContents, seen: &[Seen]) {
    let context = log_context(log);
    let logged = logged_commands(log);
    for (j, sent) in map.joints.iter().zip(per_driver(map, seen)) {
        let on_bus: Vec<String> = sent
            .iter()
            .map(|(_, s)| match s {
                Sent::Command(d) => hex(d),
                Sent::Enter => hex(&Special::EnterMotorMode.bytes()),
                Sent::Exit => hex(&Special::ExitMotorMode.bytes()),
                Sent::Other => "?".into(),
            })
            .collect();
        let in_log: Vec<String> = logged
            .get(&j.name)
            .map(|v| {
                v.iter()
                    .filter(|m| m["sent"] == true)
                    .map(|m| m["data"].as_str().unwrap_or("").to_string())
                    .collect()
            })
            .unwrap_or_default();
        assert_eq!(
            on_bus.len(),
            in_log.len(),
            "{}: frames on the bus vs commands in the log; {context}",
            j.name
        );
        assert!(
            on_bus == in_log,
            "{}: the log differs from the bus; {context}",
            j.name
        );
    }
    let command_ids = map.command_ids();
    let last_command = seen
        .iter()
        .rposition(|s| command_ids.contains(&s.frame.id()))
        .expect("the runtime sent something");
    let before_last_command = replies(map, &seen[..last_command]).len();
    let on_bus: Vec<String> = replies(map, seen).iter().map(|f| hex(f.data())).collect();
    let in_log: Vec<String> = log
        .topic("/feedback")
        .map(|m| m.json["data"].as_str().unwrap_or("").to_string())
        .collect();
    if let Some(n) = (0..in_log.len().min(on_bus.len())).find(|&n| in_log[n] != on_bus[n]) {
        panic!(
            "reply {n} of {} on the bus is {}, in the log {} (logged in period {}); {context}",
            on_bus.len(),
            on_bus[n],
            in_log[n],
            log.topic("/feedback")
                .nth(n)
                .map_or(Value::Null, |m| m.json["k"].clone())
        );
    }
    assert!(
        in_log.len() <= on_bus.len() && in_log.len() >= before_last_command,
        "{} replies on the bus ({before_last_command} before the runtime's last frame), \
         {} in the log; {context}",
        on_bus.len(),
        in_log.len()
    );
}

/// What the log says of how the run went, for a failure message: its
/// events and the final counts.
fn log_context(log: &LogContents) -> String {
    let events: Vec<String> = log
        .topic("/events")
        .map(|m| {
            let j = &m.json;
            match j["kind"].as_str() {
                Some("finished") => format!("finished {}", j["detail"]),
                _ => format!("k {} {}", j["k"], j["reason"].as_str().unwrap_or("?")),
            }
        })
        .collect();
    format!("log events: [{}]", events.join("; "))
}
