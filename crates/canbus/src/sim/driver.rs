//! One simulated MIT driver, as a state machine fed with frames and time.
//! No I/O and no clock of its own: `now` is passed in, so unit tests are
//! deterministic and a server can drive many drivers from one loop.

use std::time::Duration;

use super::joint::JointModel;
use crate::frame::Frame;
use crate::protocol::{
    Command, MotorRanges, Reply, ReplyExtra, Request, Special, decode_request, encode_reply,
};

/// The firmware's CAN timeout: with no frame for this long, the command is
/// zeroed (no gains, no torque).
pub const DEFAULT_WATCHDOG: Duration = Duration::from_millis(25);
/// Integration step: fine enough for kp = 500, kd = 5 on small inertias.
pub const DEFAULT_STEP: Duration = Duration::from_micros(100);
/// A driver that fell further behind than this (a stalled process) jumps
/// instead of integrating the whole gap, and counts a stall.
const MAX_CATCH_UP: Duration = Duration::from_secs(1);

/// What a driver is configured with.
#[derive(Debug, Clone, PartialEq)]
pub struct DriverParams {
    /// The id the driver listens on, and the first byte of its replies.
    pub can_id: u8,
    /// The CAN id its replies go to.
    pub master_id: u16,
    pub ranges: MotorRanges,
    /// 6 (Ben Katz's firmware) or 8 (newer AK firmware).
    pub reply_len: usize,
    /// `None` disables the watchdog.
    pub watchdog: Option<Duration>,
    /// The largest torque the driver produces, N m.
    pub torque_limit: f32,
    pub step: Duration,
}

impl DriverParams {
    /// Firmware defaults: 6-byte replies, 25 ms watchdog, torque limited to
    /// the torque range.
    pub fn new(can_id: u8, master_id: u16, ranges: MotorRanges) -> Self {
        Self {
            can_id,
            master_id,
            ranges,
            reply_len: 6,
            watchdog: Some(DEFAULT_WATCHDOG),
            torque_limit: ranges.t.max,
            step: DEFAULT_STEP,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// No torque; the state is still reported.
    Rest,
    /// The PD law with feedforward runs.
    Motor,
}

/// Counters, for tests and for `mit-sim`'s summary.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DriverStats {
    pub received: u64,
    pub commands: u64,
    pub enter: u64,
    pub exit: u64,
    pub set_zero: u64,
    /// Frames with a DLC other than 8 (answered, content ignored).
    pub malformed: u64,
    pub watchdog_trips: u64,
    pub stalls: u64,
}

pub struct SimDriver {
    params: DriverParams,
    model: Box<dyn JointModel>,
    mode: Mode,
    command: Command,
    /// Position that reads as zero (set by the set-zero frame).
    zero: f32,
    /// Torque applied in the last step.
    torque: f32,
    sim_time: Duration,
    last_rx: Option<Duration>,
    watchdog_tripped: bool,
    stats: DriverStats,
}

impl SimDriver {
    pub fn new(params: DriverParams, model: Box<dyn JointModel>) -> Self {
        Self {
            params,
            model,
            mode: Mode::Rest,
            command: Command::ZERO,
            zero: 0.0,
            torque: 0.0,
            sim_time: Duration::ZERO,
            last_rx: None,
            watchdog_tripped: false,
            stats: DriverStats::default(),
        }
    }

    pub fn params(&self) -> &DriverParams {
        &self.params
    }
    pub fn mode(&self) -> Mode {
        self.mode
    }
    /// The stored command (also stored outside motor mode, as the firmware
    /// does: entering motor mode applies whatever was sent last).
    pub fn command(&self) -> Command {
        self.command
    }
    pub fn position(&self) -> f32 {
        self.model.position() - self.zero
    }
    pub fn velocity(&self) -> f32 {
        self.model.velocity()
    }
    pub fn torque(&self) -> f32 {
        self.torque
    }
    pub fn stats(&self) -> DriverStats {
        self.stats
    }
    pub fn model(&self) -> &dyn JointModel {
        self.model.as_ref()
    }

    /// Handles a frame received on the driver's id at time `now`, and
    /// returns the reply: every frame gets one, with the state after the
    /// frame took effect.
    pub fn handle(&mut self, data: &[u8], now: Duration) -> Frame {
        self.advance(now);
        self.stats.received += 1;
        self.last_rx = Some(now);
        self.watchdog_tripped = false;
        match decode_request(data, &self.params.ranges) {
            Ok(Request::Special(Special::EnterMotorMode)) => {
                self.mode = Mode::Motor;
                self.stats.enter += 1;
            }
            Ok(Request::Special(Special::ExitMotorMode)) => {
                self.mode = Mode::Rest;
                self.torque = 0.0;
                self.stats.exit += 1;
            }
            Ok(Request::Special(Special::SetZero)) => {
                self.zero = self.model.position();
                self.stats.set_zero += 1;
            }
            Ok(Request::Command(c)) => {
                self.command = c;
                self.stats.commands += 1;
            }
            // The firmware would unpack stale buffer bytes; we keep the
            // last command instead and count the frame.
            Err(_) => self.stats.malformed += 1,
        }
        self.reply()
    }

    /// The reply frame for the current state.
    pub fn reply(&self) -> Frame {
        let extra = (self.params.reply_len == 8).then_some(ReplyExtra {
            temperature_raw: 25,
            error: 0,
        });
        let r = Reply {
            id: self.params.can_id,
            p: self.position(),
            v: self.velocity(),
            t: self.torque,
            extra,
        };
        encode_reply(&r, self.params.master_id, &self.params.ranges)
    }

    /// Sets the integration step (e.g. to the physics step of a world
    /// behind the model, which moves only once per step of its own).
    pub fn set_step(&mut self, step: Duration) {
        self.params.step = step;
    }

    /// Integrates the joint up to `now` in fixed steps.
    pub fn advance(&mut self, now: Duration) {
        self.skip_stall(now);
        while self.next_step() <= now {
            let step = self.next_step() - self.sim_time;
            self.tick(step.as_secs_f32());
            self.sim_time += step;
        }
    }

    /// When the next integration step ends.
    pub fn next_step(&self) -> Duration {
        self.sim_time + self.params.step.max(Duration::from_micros(1))
    }

    /// Jumps to `MAX_CATCH_UP` before `now` if further behind, counting a
    /// stall.
    pub(crate) fn skip_stall(&mut self, now: Duration) {
        if now.saturating_sub(self.sim_time) > MAX_CATCH_UP {
            self.sim_time = now - MAX_CATCH_UP;
            self.stats.stalls += 1;
        }
    }

    fn tick(&mut self, dt: f32) {
        if let (Some(w), Some(last)) = (self.params.watchdog, self.last_rx)
            && !self.watchdog_tripped
            && self.sim_time >= last + w
        {
            self.command = Command::ZERO;
            self.watchdog_tripped = true;
            self.stats.watchdog_trips += 1;
        }
        self.torque = match self.mode {
            Mode::Rest => 0.0,
            Mode::Motor => {
                let c = &self.command;
                let tau = c.kp * (c.p - self.position()) + c.kd * (c.v - self.velocity()) + c.t;
                let lim = self.params.torque_limit.abs();
                if tau.is_nan() {
                    0.0
                } else {
                    tau.clamp(-lim, lim)
                }
            }
        };
        self.model.step(self.torque, dt);
    }
}
