//! The real-time loop.  Each period: answers that came late, the
//! sequence's decision, one frame to every driver that needs one, the
//! replies until every driver has answered (or the receive window closes),
//! the watchdog, one timing record.  Everything it touches is allocated
//! before the first period; it logs by `try_send` only and never prints.

use std::sync::atomic::{AtomicU32, Ordering};
use std::time::Instant;

use canbus::error::DecodeError;
use canbus::protocol::{ClampCounts, Clamps, Command, Special};
use canbus::{Bus, BusMap, Frame};

use crate::clock::{Tick, Ticker};
use crate::config::{PERIOD_NS, Settings};
use crate::jitter::{LoopTiming, TimingSummary};
use crate::log::{
    CommandRecord, Event, EventRecord, FeedbackRecord, Finished, FrameKind, LogSender,
    PeriodRecord, Record, ReplyProblem, json::notice_event,
};
use crate::plan::Plan;
use crate::safety::{BusFault, Fault, LimitClamps, Monitor, clamp};
use crate::sequence::{Action, Inputs, Notice, Outcome, Phase, Refusal, Sequencer, Setpoint};

/// Replies are awaited until this far into the period; the rest of it is
/// slept, so the wake-up is measured every period.
const RX_WINDOW_NS: u64 = PERIOD_NS * 8 / 10;
/// Bus warnings (error frames that are not faults) logged individually;
/// later ones are only counted.
const MAX_WARNINGS_LOGGED: u64 = 10;

/// Exit codes (CONVENTIONS.md).
pub mod exit {
    pub const OK: u8 = 0;
    pub const INTERNAL: u8 = 1;
    pub const BAD_INPUT: u8 = 2;
    pub const FAULT: u8 = 4;
    pub const INTERRUPTED: u8 = 130;
}

impl Outcome {
    pub fn exit_code(self) -> u8 {
        match self {
            Self::Completed => exit::OK,
            Self::Interrupted => exit::INTERRUPTED,
            Self::Refused | Self::Fault => exit::FAULT,
        }
    }
}

/// How a run went.
#[derive(Debug, Clone)]
pub struct RunResult {
    pub outcome: Outcome,
    pub first_fault: Option<(u64, Fault)>,
    pub refusal: Option<Refusal>,
    /// (first joint, count) that did not confirm exit motor mode.
    pub exit_unconfirmed: Option<(usize, usize)>,
    pub timing: TimingSummary,
    pub dropped_log_records: u64,
    pub late_replies: u64,
    pub send_failures: u64,
    pub bus_warnings: u64,
    /// Per joint: protocol-range clamps and joint-limit clamps.
    pub clamps: Vec<ClampCounts>,
    pub limit_clamps: Vec<u64>,
    pub stream_periods: u64,
}

impl RunResult {
    pub fn exit_code(&self) -> u8 {
        self.outcome.exit_code()
    }
}

pub struct Engine<'a, B: Bus> {
    bus: B,
    map: &'a BusMap,
    seq: Sequencer,
    mon: Monitor,
    log: LogSender,
    timing: LoopTiming,
    clamps: Vec<ClampCounts>,
    limit_clamps: Vec<u64>,
    send_failures: u64,
    bus_warnings: u64,
    signals_logged: u32,
    refusal: Option<Refusal>,
    exit_unconfirmed: Option<(usize, usize)>,
    stream_periods: u64,
    max_frames: u16,
    slow_time: u32,
}

impl<'a, B: Bus> Engine<'a, B> {
    pub fn new(bus: B, map: &'a BusMap, plan: Plan, s: &Settings, log: LogSender) -> Self {
        let n = map.joints.len();
        Self {
            bus,
            map,
            seq: Sequencer::new(plan, map, s),
            mon: Monitor::new(map, s.watchdog_periods, s.range_margin),
            log,
            timing: LoopTiming::default(),
            clamps: vec![ClampCounts::default(); n],
            limit_clamps: vec![0; n],
            send_failures: 0,
            bus_warnings: 0,
            signals_logged: 0,
            refusal: None,
            exit_unconfirmed: None,
            stream_periods: 0,
            // A babbling bus must not hold the loop: a few frames per
            // driver per period at most.
            max_frames: (4 * n + 16).min(usize::from(u16::MAX)) as u16,
            slow_time: s.slow_time,
        }
    }

    /// Runs the whole sequence.  `signals` counts SIGINT/SIGTERM (set by
    /// the caller's signal thread).  Returns the bus for inspection.
    pub fn run(mut self, signals: &AtomicU32) -> (RunResult, B) {
        let mut ticker = Ticker::slowed(PERIOD_NS, self.slow_time);
        self.event(0, 0, Event::Start);
        loop {
            let tick = ticker.wait();
            self.timing.woke(&tick, PERIOD_NS);
            if !self.period(&ticker, &tick, signals) {
                break;
            }
        }
        let timing = self
            .timing
            .summary(PERIOD_NS, ticker.overruns, ticker.skipped);
        let result = RunResult {
            outcome: self.seq.outcome(),
            first_fault: self.mon.fault(),
            refusal: self.refusal,
            exit_unconfirmed: self.exit_unconfirmed,
            timing,
            dropped_log_records: self.log.dropped(),
            late_replies: self.mon.late_replies,
            send_failures: self.send_failures,
            bus_warnings: self.bus_warnings,
            clamps: self.clamps.clone(),
            limit_clamps: self.limit_clamps.clone(),
            stream_periods: self.stream_periods,
        };
        let finished = Finished {
            outcome: result.outcome,
            exit_code: result.exit_code(),
            first_fault: result.first_fault.map(|(_, f)| f),
            timing,
            dropped: result.dropped_log_records,
            late_replies: result.late_replies,
        };
        let t = ticker.now_ns();
        self.log.send_blocking(Record::Event(EventRecord {
            k: 0,
            t_ns: t,
            event: Event::Finished(Box::new(finished)),
        }));
        (result, self.bus)
    }

    /// One period; false when the sequence is done.
    fn period(&mut self, ticker: &Ticker, tick: &Tick, signals: &AtomicU32) -> bool {
        let k = tick.k;
        let mut replies = self.receive(ticker, k, None);
        let signals = signals.load(Ordering::SeqCst);
        if signals > self.signals_logged {
            self.signals_logged = signals;
            self.event(k, tick.wake_ns, Event::Signal { count: signals });
        }
        let inputs = Inputs {
            replied: self.mon.replied(),
            settled: self.mon.settled(),
            q: self.mon.q(),
            signals,
            fault: self.mon.fault().is_some(),
        };
        self.seq.begin_period(k, &inputs);
        self.notices(k, tick.wake_ns);
        let phase = self.seq.phase();
        if !matches!(phase, Phase::Probe | Phase::Exit | Phase::Done) {
            self.mon.arm(k);
        }
        self.stream_periods += u64::from(phase == Phase::Stream);
        let commands = if phase == Phase::Done {
            0
        } else {
            self.send_all(ticker, k)
        };
        if phase != Phase::Done {
            let deadline = ticker.instant_at(tick.deadline_ns + RX_WINDOW_NS);
            replies += self.receive(ticker, k, Some(deadline));
            if let Some(f) = self.mon.end_period(k) {
                self.event(k, ticker.now_ns(), Event::Fault(f));
            }
        }
        let end_ns = ticker.now_ns();
        self.timing.worked(end_ns.saturating_sub(tick.wake_ns));
        let sample = self.seq.sample();
        self.log.send(Record::Period(PeriodRecord {
            k,
            deadline_ns: tick.deadline_ns,
            wake_ns: tick.wake_ns,
            end_ns,
            skipped: tick.skipped,
            phase,
            sample,
            cycle_len: self.seq.plan().cycle_len() as u64,
            base_x: sample.and_then(|s| self.seq.plan().base_x(s)),
            commands,
            replies,
        }));
        phase != Phase::Done
    }

    fn notices(&mut self, k: u64, t: u64) {
        let mut buf = [None; 8];
        let mut n = 0;
        self.seq.drain_notices(|x| {
            if n < buf.len() {
                buf[n] = Some(x);
                n += 1;
            }
        });
        for x in buf.into_iter().flatten() {
            match x {
                Notice::Refused(r) => self.refusal = Some(r),
                Notice::ExitUnconfirmed { joint, count } => {
                    self.exit_unconfirmed = Some((joint, count))
                }
                Notice::EnterUnconfirmed { joint } => {
                    // The monitor records it as the first fault if it is.
                    let _ = self.mon.other(k, Fault::EnterUnconfirmed { joint });
                }
                Notice::Phase { .. } => {}
            }
            self.event(k, t, notice_event(x));
        }
    }

    fn event(&mut self, k: u64, t_ns: u64, event: Event) {
        self.log.send(Record::Event(EventRecord { k, t_ns, event }));
    }

    fn fault(&mut self, k: u64, t: u64, f: Fault) {
        if let Some(f) = self.mon.other(k, f) {
            self.event(k, t, Event::Fault(f));
        }
    }

    /// Sends this period's frames; returns how many.
    fn send_all(&mut self, ticker: &Ticker, k: u64) -> u16 {
        let mut count = 0;
        for i in 0..self.map.joints.len() {
            let action = self.seq.actions()[i];
            let j = &self.map.joints[i];
            let (kind, frame, reference, sent, limits, encoded) = match action {
                Action::Idle => continue,
                Action::Zero => {
                    let (f, e) = j.command_frame(&Command::ZERO);
                    let z = Setpoint::default();
                    (FrameKind::Zero, f, z, z, LimitClamps::default(), e.clamps)
                }
                Action::Enter | Action::Exit => {
                    let (kind, s) = if action == Action::Enter {
                        (FrameKind::Enter, Special::EnterMotorMode)
                    } else {
                        (FrameKind::Exit, Special::ExitMotorMode)
                    };
                    let z = Setpoint::default();
                    let f = j.special_frame(s);
                    (kind, f, z, z, LimitClamps::default(), Clamps::default())
                }
                Action::Command(sp) => {
                    let (s, lc) = clamp(&sp, j.limits, j.rated_torque);
                    let (f, e) = j.command_frame(&j.command(s.q, s.v, s.kp, s.kd, s.tau));
                    self.clamps[i].record(&e);
                    self.limit_clamps[i] += u64::from(!lc.is_empty());
                    (FrameKind::Command, f, sp, s, lc, e.clamps)
                }
            };
            let sent_ok = self.send(ticker, k, &frame);
            if sent_ok {
                self.mon.sent(i);
                count += 1;
            }
            self.log.send(Record::Command(CommandRecord {
                k,
                t_ns: ticker.now_ns(),
                joint: i,
                phase: self.seq.phase(),
                sample: self.seq.sample(),
                kind,
                frame,
                reference,
                sent,
                limit_clamps: limits,
                encode_clamps: encoded,
                sent_ok,
            }));
        }
        count
    }

    fn send(&mut self, ticker: &Ticker, k: u64, frame: &Frame) -> bool {
        match self.bus.send(frame) {
            Ok(()) => true,
            Err(e) => {
                self.send_failures += 1;
                if let Some(what) = BusFault::from_error(&e) {
                    self.fault(k, ticker.now_ns(), Fault::Bus { what });
                }
                false
            }
        }
    }

    /// Receives replies: with `deadline`, until every driver has answered
    /// or it passes; without, only what is already queued (late replies).
    ///
    /// A warning does not end a read of late replies: SocketCAN reports a
    /// receive-queue overflow with the first frame queued after it, which
    /// the bus keeps for the next read. Stopping there left that frame, a
    /// reply to an earlier period, to the read after this period's
    /// commands, which took it as the answer to them.
    fn receive(&mut self, ticker: &Ticker, k: u64, deadline: Option<Instant>) -> u16 {
        let late = deadline.is_none();
        let mut n = 0u16;
        let mut warnings = 0u16;
        while n.saturating_add(warnings) < self.max_frames {
            if !late && self.mon.all_settled() {
                break;
            }
            let dl = deadline.unwrap_or_else(Instant::now);
            match self.bus.recv(dl) {
                Ok(Some(frame)) => {
                    n += 1;
                    self.on_frame(frame, k, ticker.now_ns(), late);
                }
                Ok(None) => break,
                Err(e) => {
                    if let Some(what) = BusFault::from_error(&e) {
                        self.fault(k, ticker.now_ns(), Fault::Bus { what });
                        break;
                    }
                    self.bus_warnings += 1;
                    warnings += 1;
                    if self.bus_warnings <= MAX_WARNINGS_LOGGED {
                        let text = e.to_string();
                        self.event(k, ticker.now_ns(), Event::BusWarning { text });
                    }
                    if !late && Instant::now() >= dl {
                        break;
                    }
                }
            }
        }
        n
    }

    fn on_frame(&mut self, frame: Frame, k: u64, t: u64, late: bool) {
        let mut fault = None;
        let decoded = match self.map.decode_reply(&frame) {
            Ok((i, reply)) => {
                let s = self.map.joints[i].joint_state(&reply);
                fault = self.mon.reply(i, k, &reply, s);
                self.mon.late_replies += u64::from(late);
                Ok((i, reply, s))
            }
            Err(DecodeError::UnknownMotor { id }) => {
                fault = self.mon.other(k, Fault::UnknownMotor { id });
                Err(ReplyProblem::UnknownMotor { id })
            }
            Err(DecodeError::UnexpectedCanId { .. }) => Err(ReplyProblem::UnexpectedCanId),
            Err(_) => {
                let len = frame.dlc() as u8;
                fault = self.mon.other(k, Fault::BadReply { len });
                Err(ReplyProblem::Malformed)
            }
        };
        self.log.send(Record::Feedback(FeedbackRecord {
            k,
            t_ns: t,
            frame,
            decoded,
            late,
        }));
        if let Some(f) = fault {
            self.event(k, t, Event::Fault(f));
        }
    }
}
