//! The sequence against ideal drivers (every frame answered, every
//! position reached): phase order, durations in periods, ramps, and the
//! ends after a signal, a fault or a refusal.

use std::path::Path;

use super::*;
use crate::config::DEFAULT_HOLD;
use crate::trajectory::TrajectoryFile;

const MAP: &str = include_str!("../../../../models/can.toml");
const JOINTS: [&str; 6] = [
    "left_hip_pitch",
    "left_knee",
    "left_ankle",
    "right_hip_pitch",
    "right_knee",
    "right_ankle",
];
/// Samples per cycle of the test trajectory.
const ROWS: usize = 12;

fn map() -> BusMap {
    BusMap::parse(MAP, Path::new("can.toml")).unwrap()
}

fn trajectory() -> TrajectoryFile {
    let mut s = String::from("t,base_x");
    for j in JOINTS {
        s += &format!(",{j}_q,{j}_v,{j}_tau");
    }
    s.push('\n');
    for i in 0..ROWS {
        let ph = i as f64 / ROWS as f64 * std::f64::consts::TAU;
        s += &format!("{},{}", i as f64 * 0.01, i as f64 * 0.001);
        for _ in JOINTS {
            s += &format!(",{},{},{}", 0.2 + 0.1 * ph.sin(), ph.cos(), 0.5 * ph.sin());
        }
        s.push('\n');
    }
    TrajectoryFile::parse(&s, Path::new("t.csv")).unwrap()
}

fn settings() -> Settings {
    Settings {
        cycles: 2,
        move_time: 0.05,
        ramp_time: 0.04,
        fault_damping_time: 0.03,
        startup_timeout: 0.05,
        confirm_periods: 2,
        hold: DEFAULT_HOLD.split(',').map(String::from).collect(),
        ..Settings::default()
    }
}

/// Ideal drivers around a sequencer.
struct Bench {
    seq: Sequencer,
    replied: Vec<bool>,
    settled: Vec<bool>,
    q: Vec<f32>,
    signals: u32,
    fault: bool,
    /// Drivers that never answer.
    dead: Vec<usize>,
    phases: Vec<(u64, Phase)>,
    k: u64,
}

impl Bench {
    fn new(s: &Settings) -> Self {
        let m = map();
        let plan = Plan::new(&m, &trajectory(), &s.hold, "can.toml").unwrap();
        let n = m.joints.len();
        Self {
            seq: Sequencer::new(plan, &m, s),
            replied: vec![false; n],
            settled: vec![true; n],
            q: vec![0.0; n],
            signals: 0,
            fault: false,
            dead: vec![],
            phases: vec![],
            k: 0,
        }
    }

    /// One period; returns its actions.
    fn step(&mut self) -> Vec<Action> {
        let inp = Inputs {
            replied: &self.replied,
            settled: &self.settled,
            q: &self.q,
            signals: self.signals,
            fault: self.fault,
        };
        self.seq.begin_period(self.k, &inp);
        let a = self.seq.actions().to_vec();
        if self.phases.last().map(|p| p.1) != Some(self.seq.phase()) {
            self.phases.push((self.k, self.seq.phase()));
        }
        for (i, act) in a.iter().enumerate() {
            let alive = !self.dead.contains(&i);
            self.settled[i] = alive || *act == Action::Idle;
            if alive && *act != Action::Idle {
                self.replied[i] = true;
            }
            if let (true, Action::Command(sp)) = (alive, act) {
                self.q[i] = sp.q;
            }
        }
        self.k += 1;
        a
    }

    fn run_to_end(&mut self) -> Vec<Vec<Action>> {
        let mut all = vec![];
        while !self.seq.is_done() {
            all.push(self.step());
            assert!(self.k < 10_000, "the sequence does not end");
        }
        all
    }

    fn names(&self) -> Vec<Phase> {
        self.phases.iter().map(|p| p.1).collect()
    }
}

#[test]
fn a_whole_run_goes_through_every_phase_in_order() {
    let mut b = Bench::new(&settings());
    let all = b.run_to_end();
    use Phase::*;
    assert_eq!(
        b.names(),
        [
            Probe, Enter, Hold, Approach, Stream, Stand, RampDown, Exit, Done
        ]
    );
    // Durations in periods: probe 1 (answers come at once), enter 1, ramp
    // 4, move 5, 2 cycles of 12, move 5, ramp 4, exit 1.
    let starts: Vec<u64> = b.phases.iter().map(|p| p.0).collect();
    assert_eq!(starts, [0, 1, 2, 6, 11, 35, 40, 44, 45]);
    assert_eq!(b.seq.outcome(), Outcome::Completed);
    // Every driver gets exactly one frame in every period but the last.
    for (k, a) in all.iter().enumerate().take(45) {
        assert!(a.iter().all(|x| *x != Action::Idle), "period {k}");
    }
    assert!(all[45].iter().all(|x| *x == Action::Idle));
}

#[test]
fn the_stream_plays_the_plan_and_the_ramps_start_and_end_where_they_should() {
    let mut b = Bench::new(&settings());
    let all = b.run_to_end();
    let m = map();
    let knee = m.joints.iter().position(|j| j.name == "left_knee").unwrap();
    let roll = m
        .joints
        .iter()
        .position(|j| j.name == "left_hip_roll")
        .unwrap();
    let cmd = |k: usize, j: usize| match all[k][j] {
        Action::Command(sp) => sp,
        a => panic!("period {k}: {a:?}"),
    };
    assert_eq!(all[0][knee], Action::Zero);
    assert_eq!(all[1][knee], Action::Enter);
    // Hold: the measured pose (0), gains ramping up to the bus map's.
    assert_eq!(cmd(2, knee).kp, 10.0);
    assert_eq!((cmd(5, knee).kp, cmd(5, knee).kd), (40.0, 1.0));
    // The approach ends exactly on the first sample.
    let plan = b.seq.plan();
    assert!((cmd(10, knee).q - plan.sample(knee, 0).q).abs() < 1e-6);
    // Streaming: sample s at period 11 + s, two cycles.
    for s in 0..24u64 {
        let sp = cmd(11 + s as usize, knee);
        let x = plan.sample(knee, s);
        assert_eq!((sp.q, sp.v, sp.tau), (x.q, x.v, x.tau), "sample {s}");
        assert_eq!(cmd(11 + s as usize, roll).q, 0.0, "held at zero");
    }
    // Standing pose is zero; the ramp down ends in damping.
    assert!(cmd(39, knee).q.abs() < 1e-6);
    let last = cmd(43, knee);
    assert_eq!((last.kp, last.kd), (0.0, 0.5));
    assert_eq!(all[44][knee], Action::Exit);
}

#[test]
fn a_signal_stands_down_from_where_the_robot_is() {
    let mut b = Bench::new(&settings());
    for _ in 0..20 {
        b.step();
    }
    b.signals = 1;
    let all = b.run_to_end();
    use Phase::*;
    assert_eq!(
        b.names(),
        [
            Probe, Enter, Hold, Approach, Stream, Stand, RampDown, Exit, Done
        ]
    );
    assert_eq!(b.phases[5].0, 20, "stands down in the period of the signal");
    assert_eq!(b.seq.outcome(), Outcome::Interrupted);
    assert_eq!(b.seq.outcome().exit_code(), 130);
    // 5 stand + 4 ramp + 1 exit periods after the signal.
    assert_eq!(all.len(), 10 + 1);
}

#[test]
fn a_second_signal_damps_at_once() {
    let mut b = Bench::new(&settings());
    for _ in 0..20 {
        b.step();
    }
    b.signals = 1;
    b.step();
    b.signals = 2;
    b.run_to_end();
    use Phase::*;
    assert_eq!(&b.names()[5..], [Stand, Damping, Exit, Done]);
}

#[test]
fn a_fault_damps_then_exits_within_the_stated_bound() {
    let mut b = Bench::new(&settings());
    for _ in 0..20 {
        b.step();
    }
    b.fault = true;
    let all = b.run_to_end();
    use Phase::*;
    assert_eq!(&b.names()[4..], [Stream, Damping, Exit, Done]);
    // Damping for 3 periods, then every driver gets exit motor mode.
    for a in &all[..3] {
        assert!(a.iter().all(|x| matches!(
            x,
            Action::Command(Setpoint { kp, kd, .. }) if *kp == 0.0 && *kd == 0.5
        )));
    }
    assert!(all[3].iter().all(|x| *x == Action::Exit));
    assert_eq!(b.seq.outcome(), Outcome::Fault);
}

#[test]
fn a_missing_driver_refuses_the_start() {
    let mut b = Bench::new(&settings());
    b.dead = vec![3];
    let all = b.run_to_end();
    use Phase::*;
    assert_eq!(b.names(), [Probe, Exit, Done]);
    assert_eq!(b.seq.outcome(), Outcome::Refused);
    // 5 probe periods, then exit (repeated to the silent one), nothing else.
    assert!(
        all.iter()
            .flatten()
            .all(|a| matches!(a, Action::Zero | Action::Exit | Action::Idle))
    );
    let mut notices = vec![];
    b.seq.drain_notices(|n| notices.push(n));
    assert!(notices.contains(&Notice::Refused(Refusal::Missing { joint: 3, count: 1 })));
    assert!(notices.contains(&Notice::ExitUnconfirmed { joint: 3, count: 1 }));
}

#[test]
fn a_driver_out_of_its_range_refuses_the_start() {
    let mut b = Bench::new(&settings());
    b.step();
    b.q[4] = 2.0;
    b.run_to_end();
    assert_eq!(b.names(), [Phase::Probe, Phase::Exit, Phase::Done]);
    let mut notices = vec![];
    b.seq.drain_notices(|n| notices.push(n));
    assert!(notices.contains(&Notice::Refused(Refusal::OutOfRange { joint: 4, q: 2.0 })));
}

#[test]
fn skipped_slots_skip_samples_instead_of_stretching_time() {
    let mut b = Bench::new(&settings());
    let mut samples = vec![];
    while !b.seq.is_done() {
        b.step();
        if let Some(s) = b.seq.sample() {
            samples.push(s);
        }
        if b.k == 15 {
            b.k += 3; // three slots lost
        }
    }
    assert_eq!(samples.len(), 24 - 3);
    assert_eq!(&samples[3..6], &[3, 7, 8]);
}
