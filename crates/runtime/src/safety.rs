//! Safety: what counts as a fault, the per-driver bookkeeping that detects
//! one, and the clamping of every command to the joint's limits.
//!
//! Replies carry the motor id in their first byte and all arrive on the
//! same master id, so a reply is attributed by that byte.  Each driver has
//! a count of frames sent and not yet answered: a reply for a driver that
//! owes none (the count would go negative) means another driver answers
//! with its id.  Counting, rather than expecting "one reply in this
//! period", tolerates replies that arrive a period late on a slow machine.

use canbus::protocol::Range;
use canbus::{BusError, BusMap, JointState, Reply};
use serde::Serialize;

use crate::sequence::Setpoint;

/// Why the run was stopped.  Plain data, so that the loop can report it
/// without allocating; the logger turns it into words.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Fault {
    /// No reply for `periods` periods.
    Watchdog { joint: usize, periods: u64 },
    /// Feedback position outside the joint range plus the margin.
    OutOfRange { joint: usize, q: f32 },
    /// The driver's reply carries a non-zero error code.
    DriverError { joint: usize, code: u8 },
    /// A reply with this joint's motor id that no frame asked for.
    Unsolicited { joint: usize },
    /// A reply naming a motor id that is not on the bus map.
    UnknownMotor { id: u8 },
    /// A reply frame that cannot be decoded (length, garbage).
    BadReply { len: u8 },
    /// The bus failed.
    Bus { what: BusFault },
    /// A driver did not confirm entering motor mode.
    EnterUnconfirmed { joint: usize },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BusFault {
    TxQueueFull,
    BusOff,
    Closed,
    Io { errno: i32 },
}

impl BusFault {
    /// The fault for a bus error, or `None` for one that is only a warning.
    pub fn from_error(e: &BusError) -> Option<Self> {
        if !e.is_fault() {
            return None;
        }
        Some(match e {
            BusError::TxQueueFull { .. } => Self::TxQueueFull,
            BusError::BusOff { .. } => Self::BusOff,
            BusError::Closed => Self::Closed,
            BusError::Io { source, .. } | BusError::Open { source, .. } => Self::Io {
                errno: source.raw_os_error().unwrap_or(0),
            },
            BusError::ErrorFrame { .. } | BusError::RxDropped { .. } => Self::Io { errno: 0 },
        })
    }
}

impl Fault {
    /// The joint the fault is about, if any.
    pub fn joint(&self) -> Option<usize> {
        match *self {
            Self::Watchdog { joint, .. }
            | Self::OutOfRange { joint, .. }
            | Self::DriverError { joint, .. }
            | Self::Unsolicited { joint }
            | Self::EnterUnconfirmed { joint } => Some(joint),
            _ => None,
        }
    }

    /// A sentence for people: what happened, to which driver.
    pub fn describe(&self, map: &BusMap) -> String {
        let who = |j: usize| match map.joints.get(j) {
            Some(c) => format!("{} (CAN id {})", c.name, c.can_id),
            None => format!("joint #{j}"),
        };
        match *self {
            Self::Watchdog { joint, periods } => format!(
                "watchdog: {} has not answered for {periods} periods",
                who(joint)
            ),
            Self::OutOfRange { joint, q } => {
                let r = map.joints.get(joint).map(|c| c.limits);
                let range = r.map_or(String::new(), |r| {
                    format!(
                        ", outside its range [{:.3}, {:.3}] plus the margin",
                        r.min, r.max
                    )
                });
                format!("{} reports position {q:.3} rad{range}", who(joint))
            }
            Self::DriverError { joint, code } => {
                format!("{} reports driver error code {code}", who(joint))
            }
            Self::Unsolicited { joint } => format!(
                "a reply with the motor id of {} that no command asked for: another driver \
                 answers with its id",
                who(joint)
            ),
            Self::UnknownMotor { id } => {
                format!("a reply from motor id {id}, which is not on the bus map")
            }
            Self::BadReply { len } => format!("an undecodable reply frame ({len} bytes)"),
            Self::Bus { what } => match what {
                BusFault::TxQueueFull => {
                    "bus fault: the transmit queue is full (ENOBUFS): frames are not leaving"
                        .to_string()
                }
                BusFault::BusOff => "bus fault: the CAN controller is bus-off".to_string(),
                BusFault::Closed => "bus fault: the bus was closed".to_string(),
                BusFault::Io { errno } => format!(
                    "bus fault: I/O error ({})",
                    nix::errno::Errno::from_raw(errno)
                ),
            },
            Self::EnterUnconfirmed { joint } => {
                format!("{} did not confirm entering motor mode", who(joint))
            }
        }
    }
}

/// Per-driver state as the loop sees it.
pub struct Monitor {
    limits: Vec<Range>,
    watchdog: u64,
    outstanding: Vec<i64>,
    last_reply: Vec<u64>,
    replied: Vec<bool>,
    settled: Vec<bool>,
    q: Vec<f32>,
    state: Vec<Option<JointState>>,
    /// One fault per driver is reported; more would only flood the log.
    latched: Vec<bool>,
    bus_latched: bool,
    armed: bool,
    fault: Option<(u64, Fault)>,
    pub late_replies: u64,
}

impl Monitor {
    pub fn new(map: &BusMap, watchdog_periods: u32, margin: f32) -> Self {
        let n = map.joints.len();
        Self {
            limits: map
                .joints
                .iter()
                .map(|j| Range::new(j.limits.min - margin, j.limits.max + margin))
                .collect(),
            watchdog: u64::from(watchdog_periods),
            outstanding: vec![0; n],
            last_reply: vec![0; n],
            replied: vec![false; n],
            settled: vec![true; n],
            q: vec![0.0; n],
            state: vec![None; n],
            latched: vec![false; n],
            bus_latched: false,
            armed: false,
            fault: None,
            late_replies: 0,
        }
    }

    /// Starts the watchdog and the range checks (after the probe, whose
    /// own checks refuse the start instead).  Silence is counted from `k`.
    pub fn arm(&mut self, k: u64) {
        if !self.armed {
            self.armed = true;
            self.last_reply.fill(k);
        }
    }

    pub fn replied(&self) -> &[bool] {
        &self.replied
    }
    pub fn settled(&self) -> &[bool] {
        &self.settled
    }
    pub fn all_settled(&self) -> bool {
        self.settled.iter().all(|&s| s)
    }
    pub fn q(&self) -> &[f32] {
        &self.q
    }
    pub fn state(&self, joint: usize) -> Option<JointState> {
        self.state[joint]
    }
    /// The first fault and the period it was detected in.
    pub fn fault(&self) -> Option<(u64, Fault)> {
        self.fault
    }

    pub fn sent(&mut self, joint: usize) {
        self.outstanding[joint] += 1;
        self.settled[joint] = false;
    }

    /// Records a decoded reply from `joint` in period `k`; returns a fault
    /// it reveals (each driver reports at most one).
    pub fn reply(&mut self, joint: usize, k: u64, r: &Reply, s: JointState) -> Option<Fault> {
        if self.outstanding[joint] == 0 {
            // Not this driver's state: keep it out of the bookkeeping.
            return self.raise(k, Some(joint), Fault::Unsolicited { joint });
        }
        self.replied[joint] = true;
        self.last_reply[joint] = k;
        self.q[joint] = s.q;
        self.state[joint] = Some(s);
        self.outstanding[joint] -= 1;
        self.settled[joint] = self.outstanding[joint] == 0;
        if let Some(e) = r.extra
            && e.error != 0
        {
            return self.raise(
                k,
                Some(joint),
                Fault::DriverError {
                    joint,
                    code: e.error,
                },
            );
        }
        if self.armed && !self.limits[joint].contains(s.q) {
            return self.raise(k, Some(joint), Fault::OutOfRange { joint, q: s.q });
        }
        None
    }

    /// A fault not tied to one driver's bookkeeping (bus, undecodable
    /// frame); `None` if such a fault was already reported.
    pub fn other(&mut self, k: u64, f: Fault) -> Option<Fault> {
        let joint = match f {
            Fault::EnterUnconfirmed { joint } => Some(joint),
            _ => None,
        };
        self.raise(k, joint, f)
    }

    /// The end of period `k`: the watchdog.
    pub fn end_period(&mut self, k: u64) -> Option<Fault> {
        if !self.armed {
            return None;
        }
        for j in 0..self.outstanding.len() {
            let silent = k.saturating_sub(self.last_reply[j]);
            if self.outstanding[j] > 0 && silent >= self.watchdog && !self.latched[j] {
                return self.raise(
                    k,
                    Some(j),
                    Fault::Watchdog {
                        joint: j,
                        periods: silent,
                    },
                );
            }
        }
        None
    }

    fn raise(&mut self, k: u64, joint: Option<usize>, f: Fault) -> Option<Fault> {
        let latch = match joint {
            Some(j) => &mut self.latched[j],
            None => &mut self.bus_latched,
        };
        if *latch {
            return None;
        }
        *latch = true;
        self.fault.get_or_insert((k, f));
        Some(f)
    }
}

/// Which joint limits a setpoint was clamped to (bits).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LimitClamps(pub u8);

impl LimitClamps {
    pub const Q: u8 = 1;
    pub const TAU: u8 = 2;
    pub const GAIN: u8 = 4;
    pub const NON_FINITE: u8 = 8;

    pub fn is_empty(self) -> bool {
        self.0 == 0
    }
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        [
            (Self::Q, "q"),
            (Self::TAU, "tau"),
            (Self::GAIN, "gain"),
            (Self::NON_FINITE, "non_finite"),
        ]
        .into_iter()
        .filter(move |(b, _)| self.0 & b != 0)
        .map(|(_, n)| n)
    }
}

/// Clamps a joint-side setpoint to the joint's range, its rated torque and
/// non-negative gains; anything not finite becomes the safe value (the
/// range's nearest end, no torque, no gain).
pub fn clamp(sp: &Setpoint, limits: Range, rated_torque: f32) -> (Setpoint, LimitClamps) {
    let mut c = 0u8;
    let mut fix = |x: f32, lo: f32, hi: f32, safe: f32, bit: u8| {
        if !x.is_finite() {
            c |= bit | LimitClamps::NON_FINITE;
            return if x.is_nan() { safe } else { x.clamp(lo, hi) };
        }
        if x < lo || x > hi {
            c |= bit;
        }
        x.clamp(lo, hi)
    };
    let q_safe = 0.0f32.clamp(limits.min, limits.max);
    let out = Setpoint {
        q: fix(sp.q, limits.min, limits.max, q_safe, LimitClamps::Q),
        v: fix(sp.v, f32::MIN, f32::MAX, 0.0, 0),
        kp: fix(sp.kp, 0.0, f32::MAX, 0.0, LimitClamps::GAIN),
        kd: fix(sp.kd, 0.0, f32::MAX, 0.0, LimitClamps::GAIN),
        tau: fix(sp.tau, -rated_torque, rated_torque, 0.0, LimitClamps::TAU),
    };
    (out, LimitClamps(c))
}

#[cfg(test)]
mod tests {
    use super::*;
    use canbus::protocol::ReplyExtra;

    fn map() -> BusMap {
        BusMap::parse(
            include_str!("../../../models/can.toml"),
            "can.toml".as_ref(),
        )
        .unwrap()
    }

    fn reply(error: u8) -> Reply {
        Reply {
            id: 1,
            p: 0.0,
            v: 0.0,
            t: 0.0,
            extra: Some(ReplyExtra {
                temperature_raw: 25,
                error,
            }),
        }
    }

    fn at(q: f32) -> JointState {
        JointState {
            q,
            v: 0.0,
            tau: 0.0,
        }
    }

    #[test]
    fn a_second_reply_for_one_frame_is_another_driver_answering() {
        let mut m = Monitor::new(&map(), 5, 0.1);
        m.sent(0);
        assert_eq!(m.reply(0, 0, &reply(0), at(0.0)), None);
        assert!(m.all_settled());
        // A late reply is fine as long as it answers a frame that was sent.
        m.sent(0);
        m.sent(0);
        assert!(!m.settled()[0]);
        assert_eq!(m.reply(0, 2, &reply(0), at(0.0)), None);
        assert_eq!(m.reply(0, 2, &reply(0), at(0.0)), None);
        assert_eq!(
            m.reply(0, 2, &reply(0), at(0.0)),
            Some(Fault::Unsolicited { joint: 0 })
        );
        assert_eq!(m.fault(), Some((2, Fault::Unsolicited { joint: 0 })));
    }

    #[test]
    fn watchdog_range_and_error_code() {
        let mut m = Monitor::new(&map(), 3, 0.1);
        // Before arming, range and silence are the probe's business.
        m.sent(1);
        assert_eq!(m.reply(1, 0, &reply(0), at(5.0)), None);
        m.arm(10);
        m.sent(0);
        assert_eq!(m.end_period(12), None);
        assert_eq!(
            m.end_period(13),
            Some(Fault::Watchdog {
                joint: 0,
                periods: 3
            })
        );
        assert_eq!(m.end_period(14), None, "reported once");
        m.sent(1);
        assert_eq!(
            m.reply(1, 14, &reply(0), at(5.0)),
            Some(Fault::OutOfRange { joint: 1, q: 5.0 })
        );
        m.sent(2);
        assert_eq!(
            m.reply(2, 14, &reply(7), at(0.0)),
            Some(Fault::DriverError { joint: 2, code: 7 })
        );
        // The first fault stays the first.
        assert!(matches!(m.fault(), Some((13, Fault::Watchdog { .. }))));
    }

    #[test]
    fn clamping_keeps_commands_inside_the_limits() {
        let r = Range::new(-1.0, 1.0);
        let sp = Setpoint {
            q: 2.0,
            v: 1.0,
            kp: -1.0,
            kd: f32::NAN,
            tau: -20.0,
        };
        let (out, c) = clamp(&sp, r, 13.0);
        assert_eq!(
            (out.q, out.v, out.kp, out.kd, out.tau),
            (1.0, 1.0, 0.0, 0.0, -13.0)
        );
        assert_eq!(
            c.names().collect::<Vec<_>>(),
            ["q", "tau", "gain", "non_finite"]
        );
        let (_, c) = clamp(&Setpoint::default(), r, 13.0);
        assert!(c.is_empty());
    }
}
