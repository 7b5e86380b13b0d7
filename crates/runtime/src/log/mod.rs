//! The run's log.  The real-time loop only ever `try_send`s plain records
//! into a bounded channel (a full channel drops the record and counts it:
//! the loop never waits for the disk); a logger thread turns them into
//! JSON and writes the MCAP file ([`writer`]).  Topics and message shapes
//! follow CONVENTIONS.md ([`json`], [`schema`]).

pub mod json;
pub mod schema;
pub mod writer;

use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};

use canbus::protocol::Clamps;
use canbus::{Frame, JointState, Reply};

use crate::jitter::TimingSummary;
use crate::safety::{Fault, LimitClamps};
use crate::sequence::{Outcome, Phase, Refusal, Setpoint};

/// Records the channel holds: at 10 drivers about 25 records a period, so
/// this is several seconds of a stalled disk.
pub const CHANNEL_CAPACITY: usize = 16_384;

/// What a frame sent to a driver was.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameKind {
    /// Zero gains and torque: reads the state.
    Zero,
    Enter,
    Exit,
    Command,
}

impl FrameKind {
    pub fn name(self) -> &'static str {
        match self {
            Self::Zero => "zero",
            Self::Enter => "enter_motor_mode",
            Self::Exit => "exit_motor_mode",
            Self::Command => "command",
        }
    }
}

/// A frame sent to one driver.
#[derive(Debug, Clone, Copy)]
pub struct CommandRecord {
    pub k: u64,
    pub t_ns: u64,
    pub joint: usize,
    pub phase: Phase,
    pub sample: Option<u64>,
    pub kind: FrameKind,
    pub frame: Frame,
    /// Joint side, as the sequence asked for it.
    pub reference: Setpoint,
    /// Joint side, after clamping to the joint's limits.
    pub sent: Setpoint,
    pub limit_clamps: LimitClamps,
    /// Fields the protocol's ranges clamped.
    pub encode_clamps: Clamps,
    /// The bus accepted the frame.
    pub sent_ok: bool,
}

/// Why a received frame could not be attributed to a driver.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReplyProblem {
    UnknownMotor { id: u8 },
    UnexpectedCanId,
    Malformed,
}

/// A frame received on a reply id.
#[derive(Debug, Clone, Copy)]
pub struct FeedbackRecord {
    pub k: u64,
    pub t_ns: u64,
    pub frame: Frame,
    pub decoded: Result<(usize, Reply, JointState), ReplyProblem>,
    /// Received before this period's commands went out: an answer to an
    /// earlier period.
    pub late: bool,
}

/// One period's timing and position in the plan.
#[derive(Debug, Clone, Copy)]
pub struct PeriodRecord {
    pub k: u64,
    pub deadline_ns: u64,
    pub wake_ns: u64,
    pub end_ns: u64,
    pub skipped: u64,
    pub phase: Phase,
    pub sample: Option<u64>,
    pub cycle_len: u64,
    pub base_x: Option<f32>,
    pub commands: u16,
    pub replies: u16,
}

#[derive(Debug, Clone)]
pub enum Event {
    Start,
    Phase {
        from: Phase,
        to: Phase,
    },
    Fault(Fault),
    Signal {
        count: u32,
    },
    Refused(Refusal),
    ExitUnconfirmed {
        joint: usize,
        count: usize,
    },
    /// A bus error that is not a fault: an error frame, or frames the
    /// kernel dropped from the socket's full receive queue (text made by
    /// the bus layer).
    BusWarning {
        text: String,
    },
    /// Set-up facts worth keeping (real-time scheduling, warnings).
    Note {
        text: String,
    },
    Finished(Box<Finished>),
}

/// The end of a run, sent once after the loop.
#[derive(Debug, Clone)]
pub struct Finished {
    pub outcome: Outcome,
    pub exit_code: u8,
    pub first_fault: Option<Fault>,
    pub timing: TimingSummary,
    pub dropped: u64,
    pub late_replies: u64,
}

#[derive(Debug, Clone)]
pub struct EventRecord {
    pub k: u64,
    pub t_ns: u64,
    pub event: Event,
}

#[derive(Debug, Clone)]
pub enum Record {
    Command(CommandRecord),
    Feedback(FeedbackRecord),
    Period(PeriodRecord),
    Event(EventRecord),
}

/// The loop's end of the channel.
pub struct LogSender {
    tx: SyncSender<Record>,
    dropped: u64,
}

impl LogSender {
    /// Never blocks; a full channel (or a dead logger) drops the record.
    pub fn send(&mut self, r: Record) {
        match self.tx.try_send(r) {
            Ok(()) => {}
            Err(TrySendError::Full(_) | TrySendError::Disconnected(_)) => self.dropped += 1,
        }
    }

    /// Blocks until the record is queued: for use outside the loop only.
    pub fn send_blocking(&mut self, r: Record) {
        if self.tx.send(r).is_err() {
            self.dropped += 1;
        }
    }

    pub fn dropped(&self) -> u64 {
        self.dropped
    }
}

/// A channel of `capacity` records.
pub fn channel(capacity: usize) -> (LogSender, Receiver<Record>) {
    let (tx, rx) = sync_channel(capacity);
    (LogSender { tx, dropped: 0 }, rx)
}
