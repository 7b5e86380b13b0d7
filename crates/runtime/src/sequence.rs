//! The run's sequence, as a state machine with no I/O and no clock: each
//! period the loop hands it the period index and what the drivers said,
//! and it answers with one action per driver.  Time is counted in periods,
//! so a skipped slot skips time (the plan follows the wall clock) instead
//! of stretching it.
//!
//! ```text
//! Probe -> Enter -> Hold -> Approach -> Stream -> Stand -> RampDown -> Exit -> Done
//!   |        |       \________\___________\______/   (signal)            ^
//!   |        +-> Damping (fault, anywhere) -------------------------------+
//!   +-> Exit (refused: a driver missing or out of range; or a signal)
//! ```

use canbus::BusMap;
use canbus::protocol::Range;
use serde::Serialize;

use crate::config::{Periods, Settings, StandPose};
use crate::plan::{Plan, Sample};
use crate::trajectory::SAMPLE_PERIOD;

/// Measured positions this close outside the range still count as inside
/// at the start (a few quantisation steps of the reply).
const PROBE_TOLERANCE: f32 = 1e-3;
/// Transitions one period can chain (e.g. a zero ramp time); a bound, so
/// that no configuration can spin.
const MAX_CHAIN: usize = 10;
/// Notices kept between two drains; the buffer never grows.
const NOTICE_CAPACITY: usize = 32;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Zero-gain commands: read every driver's state, move nothing.
    Probe,
    /// Enter motor mode (the zero-gain command stored during the probe
    /// applies, so entering produces no torque).
    Enter,
    /// Hold the measured pose while the gains ramp up.
    Hold,
    /// Move to the trajectory's first pose.
    Approach,
    /// Play the trajectory, cycle after cycle.
    Stream,
    /// Move to the standing pose.
    Stand,
    /// Ramp the gains down to damping at the standing pose.
    RampDown,
    /// After a fault: kp = 0 and a small kd, then exit.
    Damping,
    /// Exit motor mode on every driver.
    Exit,
    Done,
}

impl Phase {
    pub fn name(self) -> &'static str {
        match self {
            Self::Probe => "probe",
            Self::Enter => "enter",
            Self::Hold => "hold",
            Self::Approach => "approach",
            Self::Stream => "stream",
            Self::Stand => "stand",
            Self::RampDown => "ramp_down",
            Self::Damping => "damping",
            Self::Exit => "exit",
            Self::Done => "done",
        }
    }
}

/// A joint-side target: the MIT command before gear, direction and
/// encoding (paper eq. 8: tau = kp (q - q_meas) + kd (v - v_meas) + tau_ff).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Setpoint {
    pub q: f32,
    pub v: f32,
    pub kp: f32,
    pub kd: f32,
    pub tau: f32,
}

/// What one driver is sent in one period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    /// Nothing (e.g. it has confirmed exit).
    Idle,
    /// A zero-gain, zero-torque command: reads the state.
    Zero,
    Enter,
    Exit,
    Command(Setpoint),
}

/// Why the run did not start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Refusal {
    /// `count` drivers never answered; `joint` is the first of them.
    Missing {
        joint: usize,
        count: usize,
    },
    OutOfRange {
        joint: usize,
        q: f32,
    },
}

impl Refusal {
    pub fn joint(&self) -> usize {
        match *self {
            Self::Missing { joint, .. } | Self::OutOfRange { joint, .. } => joint,
        }
    }

    pub fn describe(&self, map: &BusMap) -> String {
        let name = |j: usize| map.joints.get(j).map_or("?", |c| c.name.as_str());
        match *self {
            Self::Missing { joint, count } => {
                let c = map.joints.get(joint).map_or(0, |c| c.can_id);
                format!(
                    "refusing to start: {count} driver(s) did not answer, the first {} (CAN id \
                     {c}); is the robot powered and the bus connected?",
                    name(joint)
                )
            }
            Self::OutOfRange { joint, q } => {
                let r = map.joints.get(joint).map(|c| c.limits);
                format!(
                    "refusing to start: {} is at {q:.3} rad, outside its range [{:.3}, {:.3}]",
                    name(joint),
                    r.map_or(f32::NAN, |r| r.min),
                    r.map_or(f32::NAN, |r| r.max)
                )
            }
        }
    }
}

/// Something the loop should log.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Notice {
    Phase {
        from: Phase,
        to: Phase,
    },
    Refused(Refusal),
    /// A driver did not confirm enter motor mode: a fault.
    EnterUnconfirmed {
        joint: usize,
    },
    /// `count` drivers did not confirm exit motor mode; `joint` is the first.
    ExitUnconfirmed {
        joint: usize,
        count: usize,
    },
}

/// How the run ends; later variants take precedence.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    Completed,
    Interrupted,
    Refused,
    Fault,
}

/// What the drivers said, as the loop's safety monitor saw it.
pub struct Inputs<'a> {
    /// The driver has answered at least once.
    pub replied: &'a [bool],
    /// Every frame sent to the driver has been answered.
    pub settled: &'a [bool],
    /// Latest measured position, joint side.
    pub q: &'a [f32],
    /// Stop signals received so far.
    pub signals: u32,
    /// A fault has been detected (latched).
    pub fault: bool,
}

pub struct Sequencer {
    plan: Plan,
    limits: Vec<Range>,
    gains: Vec<(f32, f32)>,
    stand: Vec<f32>,
    first: Vec<Sample>,
    damping_kd: f32,
    per: Periods,
    stream_len: u64,
    phase: Phase,
    start: u64,
    outcome: Outcome,
    signals_seen: u32,
    start_pose: Vec<f32>,
    from: Vec<Setpoint>,
    last: Vec<Setpoint>,
    special_sent: Vec<bool>,
    confirmed: Vec<bool>,
    actions: Vec<Action>,
    sample: Option<u64>,
    notices: Vec<Notice>,
}

impl Sequencer {
    pub fn new(plan: Plan, map: &BusMap, s: &Settings) -> Self {
        let n = map.joints.len();
        let first: Vec<Sample> = (0..n).map(|j| plan.sample(j, 0)).collect();
        let stand = match s.stand {
            StandPose::Zero => vec![0.0; n],
            StandPose::First => first.iter().map(|x| x.q).collect(),
        };
        Self {
            limits: map.joints.iter().map(|j| j.limits).collect(),
            gains: map.joints.iter().map(|j| (j.kp, j.kd)).collect(),
            stream_len: u64::from(s.cycles) * plan.cycle_len() as u64,
            plan,
            stand,
            first,
            damping_kd: s.damping_kd,
            per: s.periods(),
            phase: Phase::Probe,
            start: 0,
            outcome: Outcome::Completed,
            signals_seen: 0,
            start_pose: vec![0.0; n],
            from: vec![Setpoint::default(); n],
            last: vec![Setpoint::default(); n],
            special_sent: vec![false; n],
            confirmed: vec![false; n],
            actions: vec![Action::Idle; n],
            sample: None,
            notices: Vec::with_capacity(NOTICE_CAPACITY),
        }
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }
    /// The stream sample of the current period, while streaming.
    pub fn sample(&self) -> Option<u64> {
        self.sample
    }
    pub fn actions(&self) -> &[Action] {
        &self.actions
    }
    pub fn outcome(&self) -> Outcome {
        self.outcome
    }
    pub fn plan(&self) -> &Plan {
        &self.plan
    }
    pub fn is_done(&self) -> bool {
        self.phase == Phase::Done
    }

    /// Hands the notices since the last call to `f`.
    pub fn drain_notices(&mut self, mut f: impl FnMut(Notice)) {
        for n in self.notices.drain(..) {
            f(n);
        }
    }

    /// Decides period `k` (`k` grows; gaps are skipped slots).
    pub fn begin_period(&mut self, k: u64, inp: &Inputs) {
        if matches!(self.phase, Phase::Enter | Phase::Exit) {
            for i in 0..self.actions.len() {
                self.confirmed[i] |= self.special_sent[i] && inp.settled[i];
            }
        }
        if inp.fault && self.outcome != Outcome::Fault {
            self.outcome = Outcome::Fault;
            if !matches!(self.phase, Phase::Damping | Phase::Exit | Phase::Done) {
                self.goto(Phase::Damping, k);
            }
        }
        if inp.signals > self.signals_seen {
            let first = self.signals_seen == 0;
            self.signals_seen = inp.signals;
            self.outcome = self.outcome.max(Outcome::Interrupted);
            match self.phase {
                Phase::Probe | Phase::Enter => self.goto(Phase::Exit, k),
                Phase::Hold | Phase::Approach | Phase::Stream => self.goto(Phase::Stand, k),
                // A second signal while standing down: stop at once.
                Phase::Stand | Phase::RampDown if !first => self.goto(Phase::Damping, k),
                _ => {}
            }
        }
        for _ in 0..MAX_CHAIN {
            if !self.advance(k, inp) {
                break;
            }
        }
        self.act(k, inp);
    }

    fn goto(&mut self, to: Phase, k: u64) {
        self.notice(Notice::Phase {
            from: self.phase,
            to,
        });
        self.phase = to;
        self.start = k;
        self.from.copy_from_slice(&self.last);
        self.special_sent.fill(false);
        self.confirmed.fill(false);
    }

    fn notice(&mut self, n: Notice) {
        if self.notices.len() < self.notices.capacity() {
            self.notices.push(n);
        }
    }

    /// Ends the current phase when it is due; true if it changed.
    fn advance(&mut self, k: u64, inp: &Inputs) -> bool {
        let el = k - self.start;
        let p = &self.per;
        let next = match self.phase {
            Phase::Probe if inp.replied.iter().all(|&r| r) => {
                let out = (0..self.limits.len()).find(|&i| {
                    let r = self.limits[i];
                    !(inp.q[i] >= r.min - PROBE_TOLERANCE && inp.q[i] <= r.max + PROBE_TOLERANCE)
                });
                if let Some(joint) = out {
                    self.refuse(Refusal::OutOfRange {
                        joint,
                        q: inp.q[joint],
                    });
                    Phase::Exit
                } else {
                    self.start_pose.copy_from_slice(inp.q);
                    Phase::Enter
                }
            }
            Phase::Probe if el >= u64::from(p.probe) => {
                let missing = inp.replied.iter().filter(|&&r| !r).count();
                let joint = inp.replied.iter().position(|&r| !r).unwrap_or(0);
                self.refuse(Refusal::Missing {
                    joint,
                    count: missing,
                });
                Phase::Exit
            }
            Phase::Enter if self.confirmed.iter().all(|&c| c) => Phase::Hold,
            Phase::Enter if el >= u64::from(p.confirm) => {
                let joint = self.confirmed.iter().position(|&c| !c).unwrap_or(0);
                self.notice(Notice::EnterUnconfirmed { joint });
                self.outcome = Outcome::Fault;
                Phase::Damping
            }
            Phase::Hold if el >= u64::from(p.ramp) => Phase::Approach,
            Phase::Approach if el >= u64::from(p.moving) => Phase::Stream,
            Phase::Stream if el >= self.stream_len => Phase::Stand,
            Phase::Stand if el >= u64::from(p.moving) => Phase::RampDown,
            Phase::RampDown if el >= u64::from(p.ramp) => Phase::Exit,
            Phase::Damping if el >= u64::from(p.damping) => Phase::Exit,
            Phase::Exit if self.confirmed.iter().all(|&c| c) => Phase::Done,
            Phase::Exit if el >= u64::from(p.confirm) => {
                let count = self.confirmed.iter().filter(|&&c| !c).count();
                let joint = self.confirmed.iter().position(|&c| !c).unwrap_or(0);
                self.notice(Notice::ExitUnconfirmed { joint, count });
                Phase::Done
            }
            _ => return false,
        };
        self.goto(next, k);
        true
    }

    fn refuse(&mut self, r: Refusal) {
        self.notice(Notice::Refused(r));
        self.outcome = self.outcome.max(Outcome::Refused);
    }

    fn act(&mut self, k: u64, inp: &Inputs) {
        let el = k - self.start;
        let dt = SAMPLE_PERIOD as f32;
        self.sample = (self.phase == Phase::Stream).then_some(el);
        for i in 0..self.actions.len() {
            let (kp, kd) = self.gains[i];
            let from = self.from[i];
            let a = match self.phase {
                Phase::Probe => Action::Zero,
                Phase::Enter | Phase::Exit if !self.confirmed[i] => {
                    self.special_sent[i] = true;
                    if self.phase == Phase::Enter {
                        Action::Enter
                    } else {
                        Action::Exit
                    }
                }
                Phase::Enter => Action::Command(Setpoint {
                    q: self.start_pose[i],
                    ..Setpoint::default()
                }),
                Phase::Hold => {
                    let f = fraction(el + 1, self.per.ramp);
                    Action::Command(Setpoint {
                        q: self.start_pose[i],
                        v: 0.0,
                        kp: kp * f,
                        kd: kd * f,
                        tau: 0.0,
                    })
                }
                Phase::Approach => {
                    let n = self.per.moving;
                    let (s, ds) = smooth(fraction(el + 1, n), n as f32 * dt);
                    let to = self.first[i];
                    Action::Command(Setpoint {
                        q: from.q + (to.q - from.q) * s,
                        v: (to.q - from.q) * ds,
                        kp,
                        kd,
                        tau: to.tau * s,
                    })
                }
                Phase::Stream => {
                    let x = self.plan.sample(i, el);
                    Action::Command(Setpoint {
                        q: x.q,
                        v: x.v,
                        kp,
                        kd,
                        tau: x.tau,
                    })
                }
                Phase::Stand => {
                    let n = self.per.moving;
                    let (s, ds) = smooth(fraction(el + 1, n), n as f32 * dt);
                    let to = self.stand[i];
                    Action::Command(Setpoint {
                        q: from.q + (to - from.q) * s,
                        v: (to - from.q) * ds,
                        kp: from.kp,
                        kd: from.kd,
                        tau: from.tau * (1.0 - s),
                    })
                }
                Phase::RampDown => {
                    let f = fraction(el + 1, self.per.ramp);
                    Action::Command(Setpoint {
                        q: self.stand[i],
                        v: 0.0,
                        kp: from.kp * (1.0 - f),
                        kd: from.kd + (self.damping_kd - from.kd) * f,
                        tau: 0.0,
                    })
                }
                Phase::Damping => Action::Command(Setpoint {
                    q: inp.q[i],
                    v: 0.0,
                    kp: 0.0,
                    kd: self.damping_kd,
                    tau: 0.0,
                }),
                Phase::Exit | Phase::Done => Action::Idle,
            };
            if let Action::Command(sp) = a {
                self.last[i] = sp;
            }
            self.actions[i] = a;
        }
    }
}

/// `a / n`, at most 1; 1 for an empty ramp.
fn fraction(a: u64, n: u32) -> f32 {
    if n == 0 {
        1.0
    } else {
        (a as f32 / n as f32).min(1.0)
    }
}

/// Minimum-jerk blend: s(x) = 10x^3 - 15x^4 + 6x^5 and ds/dt for a move of
/// `duration` seconds; it starts and ends at rest with no jump in
/// acceleration.
fn smooth(x: f32, duration: f32) -> (f32, f32) {
    let s = x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
    let ds = 30.0 * x * x * (1.0 - x) * (1.0 - x);
    let ds = if duration > 0.0 { ds / duration } else { 0.0 };
    (s, ds)
}

#[cfg(test)]
mod tests;
