//! Checks shared by the in-process and the vcan tests: the order of the
//! start and the end on the bus, the streamed commands against the plan,
//! and the safe end after a fault.

use canbus::BusMap;
use canbus::protocol::{Command, encode_command};
use runtime::Plan;
use runtime::read::LogContents;
use serde_json::Value;

use super::frames::{Seen, Sent, classify, joint_side, steps};

/// Per driver: zero-gain probes, then enter motor mode, then commands,
/// then exit motor mode as the very last frames; and across drivers: every
/// probe before any enter, every command before any exit.
pub fn assert_start_and_end_in_order(map: &BusMap, seen: &[Seen]) {
    let (mut last_probe, mut first_enter) = (0usize, usize::MAX);
    let (mut last_command, mut first_exit) = (0usize, usize::MAX);
    for j in &map.joints {
        let zero = encode_command(&Command::ZERO, &j.ranges).data;
        let mine: Vec<(usize, Sent)> = seen
            .iter()
            .enumerate()
            .filter(|(_, s)| s.frame.id() == u16::from(j.can_id))
            .map(|(n, s)| (n, classify(&s.frame)))
            .collect();
        let kinds: Vec<Sent> = mine.iter().map(|x| x.1).collect();
        let enter = kinds
            .iter()
            .position(|s| *s == Sent::Enter)
            .unwrap_or_else(|| panic!("{}: never sent enter motor mode", j.name));
        assert!(enter >= 1, "{}: no probe before enter", j.name);
        assert!(
            kinds[..enter].iter().all(|s| *s == Sent::Command(zero)),
            "{}: something other than zero-gain probes before enter",
            j.name
        );
        let exit = kinds
            .iter()
            .position(|s| *s == Sent::Exit)
            .unwrap_or_else(|| panic!("{}: never sent exit motor mode", j.name));
        assert!(
            kinds[exit..].iter().all(|s| *s == Sent::Exit),
            "{}: frames after exit motor mode",
            j.name
        );
        let commands = &kinds[enter..exit];
        let enters_done = commands.iter().position(|s| *s != Sent::Enter).unwrap_or(0);
        assert!(
            commands[enters_done..]
                .iter()
                .all(|s| matches!(s, Sent::Command(_))),
            "{}: a mode frame among the commands",
            j.name
        );
        last_probe = last_probe.max(mine[enter - 1].0);
        first_enter = first_enter.min(mine[enter].0);
        last_command = last_command.max(mine[exit - 1].0);
        first_exit = first_exit.min(mine[exit].0);
    }
    assert!(
        last_probe < first_enter,
        "a probe after an enter motor mode"
    );
    assert!(
        last_command < first_exit,
        "a command after an exit motor mode"
    );
}

/// How the streamed commands covered the plan.
#[derive(Debug, Clone, Copy)]
pub struct Streamed {
    /// Streaming periods (one command per driver in each).
    pub periods: u64,
    /// Samples never sent: their slots were skipped by a late loop.
    pub missing: u64,
}

/// The log's streamed commands: exactly one per driver per streaming
/// period, sample advancing with the period, and each frame decoding to
/// the plan (and the bus map's gains) within one quantisation step.  The
/// stream covers samples `0..samples`; every sample it left out is one
/// whose slot the clock skipped, as the log's `/timing` says: a gap in the
/// stream is the skip of the period after it, and samples left at the end
/// (their slots skipped, the stream's time was up) are at most the skip
/// of the first period after the stream.
pub fn assert_stream_matches_plan(
    map: &BusMap,
    plan: &Plan,
    log: &LogContents,
    samples: u64,
) -> Streamed {
    let stream: Vec<&Value> = log
        .topic("/command")
        .map(|m| &m.json)
        .filter(|j| j["phase"] == "stream")
        .collect();
    // (period, sample) of the first joint's stream: every joint's is the same.
    let mut clock: Vec<(u64, u64)> = Vec::new();
    for (i, j) in map.joints.iter().enumerate() {
        let mine: Vec<(u64, u64, &Value)> = stream
            .iter()
            .filter(|c| c["joint"] == j.name.as_str())
            .map(|c| (c["k"].as_u64().unwrap(), c["sample"].as_u64().unwrap(), *c))
            .collect();
        let tol = steps(j);
        for w in mine.windows(2) {
            let ((k0, s0, _), (k, s, _)) = (w[0], w[1]);
            assert!(k > k0, "{}: two commands in period {k}", j.name);
            assert_eq!(k - k0, s - s0, "{}: samples must follow the clock", j.name);
        }
        for &(_, s, c) in &mine {
            let data = hex_bytes(c["data"].as_str().unwrap());
            let got = joint_side(j, &data);
            let x = plan.sample(i, s);
            let want = [x.q, x.v, j.kp, j.kd, x.tau];
            for f in 0..5 {
                assert!(
                    (got[f] - want[f]).abs() <= tol[f],
                    "{} sample {s} field {f}: sent {} planned {} (step {})",
                    j.name,
                    got[f],
                    want[f],
                    tol[f]
                );
            }
        }
        let ks: Vec<(u64, u64)> = mine.iter().map(|&(k, s, _)| (k, s)).collect();
        if i == 0 {
            clock = ks;
        } else {
            assert_eq!(
                ks, clock,
                "{}: streamed periods differ from the first joint's",
                j.name
            );
        }
    }
    let (Some(&(_, s_first)), Some(&(k_last, s_last))) = (clock.first(), clock.last()) else {
        panic!("nothing streamed");
    };
    assert_eq!(s_first, 0, "the stream starts at its first sample");
    assert!(s_last < samples, "sample {s_last} streamed of {samples}");
    let periods = clock.len() as u64;
    let gaps = s_last + 1 - periods;
    let skipped = |k: u64| -> u64 {
        log.topic("/timing")
            .find(|m| m.json["k"].as_u64() == Some(k))
            .and_then(|m| m.json["skipped_slots"].as_u64())
            .unwrap_or_else(|| panic!("no /timing record of period {k}"))
    };
    let skipped_in_stream: u64 = clock[1..].iter().map(|&(k, _)| skipped(k)).sum();
    assert_eq!(
        gaps, skipped_in_stream,
        "gaps in the stream vs slots skipped in it"
    );
    let trailing = samples - 1 - s_last;
    if trailing > 0 {
        let after = log
            .topic("/timing")
            .filter_map(|m| m.json["k"].as_u64())
            .find(|&k| k > k_last)
            .expect("a period after the stream");
        assert!(
            trailing <= skipped(after),
            "{trailing} samples left at the end, {} slots skipped there",
            skipped(after)
        );
    }
    Streamed {
        periods,
        missing: gaps + trailing,
    }
}

/// After the fault of period `fault_k`: every driver is sent only damping
/// commands (kp = 0, kd = `kd`) for at most `damping` periods, then exit
/// motor mode, which is its last frame; returns the largest number of
/// periods from the fault to a driver's first exit frame.
pub fn assert_damped_then_exit(
    map: &BusMap,
    log: &LogContents,
    fault_k: u64,
    damping: u64,
    kd: f32,
) -> u64 {
    let mut worst = 0;
    for j in &map.joints {
        let after: Vec<&Value> = log
            .topic("/command")
            .map(|m| &m.json)
            .filter(|c| c["joint"] == j.name.as_str() && c["k"].as_u64().unwrap() > fault_k)
            .collect();
        let exit = after
            .iter()
            .position(|c| c["kind"] == "exit_motor_mode")
            .unwrap_or_else(|| panic!("{}: no exit motor mode after the fault", j.name));
        assert!(exit as u64 <= damping, "{}: {exit} damping periods", j.name);
        let tol = steps(j);
        for c in &after[..exit] {
            let got = joint_side(j, &hex_bytes(c["data"].as_str().unwrap()));
            assert!(
                got[2].abs() <= tol[2],
                "{}: kp {} while damping",
                j.name,
                got[2]
            );
            assert!(
                (got[3] - kd).abs() <= tol[3],
                "{}: kd {} while damping",
                j.name,
                got[3]
            );
            assert!(
                got[4].abs() <= tol[4],
                "{}: torque {} while damping",
                j.name,
                got[4]
            );
        }
        assert!(
            after[exit..].iter().all(|c| c["kind"] == "exit_motor_mode"),
            "{}: frames after exit",
            j.name
        );
        worst = worst.max(after[exit]["k"].as_u64().unwrap() - fault_k);
    }
    worst
}

/// After a stop signal in period `k`: every driver's last command is the
/// end of the ramp down (kp near 0, kd the damping gain), and its exit
/// motor mode comes within `bound` periods of the signal, stretched by the
/// slots the loop skipped in between: a phase begins in the first period
/// the loop runs after the last one ends, so slots skipped at a phase's
/// boundary delay every phase after it. In the QEMU VM the exits came 52
/// and 53 periods after the signal in two of six runs on 2026-12-20,
/// against a bound of 51.
pub fn assert_ramped_down_then_exit(map: &BusMap, log: &LogContents, k: u64, bound: u64) {
    for j in &map.joints {
        let mine: Vec<&Value> = log
            .topic("/command")
            .map(|m| &m.json)
            .filter(|c| c["joint"] == j.name.as_str())
            .collect();
        let exit = mine
            .iter()
            .position(|c| c["kind"] == "exit_motor_mode")
            .unwrap_or_else(|| panic!("{}: no exit motor mode", j.name));
        assert!(exit > 0);
        let last = joint_side(j, &hex_bytes(mine[exit - 1]["data"].as_str().unwrap()));
        let tol = steps(j);
        // A slot skipped at the very end leaves one ramp step to go.
        assert!(
            last[2] <= 0.1 * j.kp + tol[2],
            "{}: last kp {}",
            j.name,
            last[2]
        );
        assert!(
            last[3] <= j.kd.max(0.5) + tol[3],
            "{}: last kd {}",
            j.name,
            last[3]
        );
        assert_eq!(mine[exit - 1]["phase"], "ramp_down", "{}", j.name);
        let at = mine[exit]["k"].as_u64().unwrap();
        let late = skipped_between(log, k, at);
        assert!(
            at <= k + bound + late,
            "{}: exit {} periods after the signal, {late} slots skipped",
            j.name,
            at - k
        );
    }
}

/// Slots the loop skipped after period `from`, up to period `to`: a bound
/// stated in periods stretches by the time the loop itself was late.
pub fn skipped_between(log: &LogContents, from: u64, to: u64) -> u64 {
    log.topic("/timing")
        .filter(|m| m.json["k"].as_u64().is_some_and(|k| k > from && k <= to))
        .filter_map(|m| m.json["skipped_slots"].as_u64())
        .sum()
}

/// The first fault event: (period, kind, joint).
pub fn first_fault(log: &LogContents) -> Option<(u64, String, Option<String>)> {
    log.topic("/events")
        .find(|m| m.json["kind"] == "fault")
        .map(|m| {
            (
                m.json["k"].as_u64().unwrap_or(0),
                m.json["detail"]["kind"].as_str().unwrap_or("").to_string(),
                m.json["joint"].as_str().map(String::from),
            )
        })
}

pub fn hex_bytes(s: &str) -> Vec<u8> {
    s.split_whitespace()
        .map(|b| u8::from_str_radix(b, 16).expect("hex byte"))
        .collect()
}
