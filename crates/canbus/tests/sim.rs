//! The simulated drivers: the firmware's behaviour with explicit time, and
//! a full enter/command/exit sequence over the in-process bus.

use std::time::{Duration, Instant};

use canbus::protocol::{Command, MotorRanges, Reply, Special, decode_reply, encode_command};
use canbus::sim::{DriverParams, Mode, RigidJoint, SimDriver, SimServer};
use canbus::{Bus, BusError, BusMap, Frame, MemoryHub};

const MC: MotorRanges = MotorRanges::MINI_CHEETAH;

fn ms(n: u64) -> Duration {
    Duration::from_millis(n)
}

fn driver(watchdog: Option<Duration>) -> SimDriver {
    let mut p = DriverParams::new(7, 0, MC);
    p.watchdog = watchdog;
    SimDriver::new(p, Box::new(RigidJoint::new(0.02, 0.05, 0.0)))
}

fn send(d: &mut SimDriver, data: &[u8], now: Duration) -> Reply {
    let f = d.handle(data, now);
    assert_eq!(f.id(), 0, "replies go to the master id");
    let r = decode_reply(f.data(), &MC).unwrap();
    assert_eq!(r.id, 7);
    r
}

fn cmd(c: Command) -> [u8; 8] {
    encode_command(&c, &MC).data
}

fn hold(p: f32) -> [u8; 8] {
    cmd(Command {
        p,
        kp: 20.0,
        kd: 1.0,
        ..Command::ZERO
    })
}

#[test]
fn every_frame_gets_a_reply_and_commands_are_stored_at_rest() {
    let mut d = driver(None);
    let r = send(&mut d, &hold(1.0), ms(0));
    assert_eq!(d.mode(), Mode::Rest);
    assert!(r.p.abs() < 1e-3 && r.t.abs() < 0.01);
    // Stored although the driver is at rest, and nothing moves.
    assert!((d.command().p - 1.0).abs() < 1e-3);
    send(&mut d, &hold(1.0), ms(500));
    assert!(d.position().abs() < 1e-6);
    // Entering motor mode applies the stored command at once.
    send(&mut d, &Special::EnterMotorMode.bytes(), ms(500));
    let r = send(&mut d, &hold(1.0), ms(510));
    assert!(r.t > 5.0, "PD torque towards the target, got {}", r.t);
    // Malformed frames are answered too.
    send(&mut d, &[1, 2, 3], ms(520));
    assert_eq!(d.stats().malformed, 1);
    assert_eq!(d.stats().received, 5);
}

#[test]
fn the_pd_law_reaches_its_target() {
    let mut d = driver(None);
    send(&mut d, &Special::EnterMotorMode.bytes(), ms(0));
    let mut r = send(&mut d, &hold(1.0), ms(0));
    for i in 1..=300 {
        r = send(&mut d, &hold(1.0), ms(10 * i));
    }
    assert!((r.p - 1.0).abs() < 0.01, "p = {}", r.p);
    assert!(r.v.abs() < 0.05, "v = {}", r.v);
}

#[test]
fn torque_saturates_at_the_limit() {
    let mut p = DriverParams::new(7, 0, MC);
    p.torque_limit = 5.0;
    let mut d = SimDriver::new(p, Box::new(RigidJoint::new(0.02, 0.05, 0.0)));
    send(&mut d, &Special::EnterMotorMode.bytes(), ms(0));
    let push = cmd(Command {
        t: 15.0,
        ..Command::ZERO
    });
    send(&mut d, &push, ms(0));
    let r = send(&mut d, &push, ms(5));
    assert!((r.t - 5.0).abs() < 0.01, "t = {}", r.t);
}

#[test]
fn watchdog_zeroes_the_command_after_silence() {
    let mut d = driver(Some(ms(25)));
    let push = cmd(Command {
        t: 1.0,
        ..Command::ZERO
    });
    send(&mut d, &Special::EnterMotorMode.bytes(), ms(0));
    send(&mut d, &push, ms(0));
    d.advance(ms(20));
    assert!((d.torque() - 1.0).abs() < 0.01);
    assert_eq!(d.stats().watchdog_trips, 0);
    d.advance(ms(30));
    assert_eq!(d.command(), Command::ZERO);
    assert_eq!(d.torque(), 0.0);
    assert_eq!(d.stats().watchdog_trips, 1);
    // Still in motor mode: the next command applies again.
    assert_eq!(d.mode(), Mode::Motor);
    send(&mut d, &push, ms(40));
    d.advance(ms(45));
    assert!((d.torque() - 1.0).abs() < 0.01);
    // Frames keep it alive.
    for i in 0..10 {
        send(&mut d, &push, ms(50 + 20 * i));
    }
    assert_eq!(d.stats().watchdog_trips, 1);
}

#[test]
fn exit_stops_the_torque_and_set_zero_rezeroes() {
    let mut d = driver(None);
    send(&mut d, &Special::EnterMotorMode.bytes(), ms(0));
    for i in 0..100 {
        send(&mut d, &hold(0.5), ms(10 * i));
    }
    let r = send(&mut d, &Special::ExitMotorMode.bytes(), ms(1000));
    assert_eq!(d.mode(), Mode::Rest);
    assert!((r.p - 0.5).abs() < 0.05);
    d.advance(ms(1100));
    assert_eq!(d.torque(), 0.0);
    let r = send(&mut d, &Special::SetZero.bytes(), ms(1100));
    assert!(r.p.abs() < 1e-3, "p after set-zero = {}", r.p);
    assert_eq!(
        (d.stats().enter, d.stats().exit, d.stats().set_zero),
        (1, 1, 1)
    );
}

/// A client on one endpoint, the robot's drivers on another, a tap that
/// counts everything.
#[test]
fn sequence_over_the_in_process_bus() {
    let map = BusMap::parse(
        include_str!("../../../models/can.toml"),
        "can.toml".as_ref(),
    )
    .unwrap();
    let hub = MemoryHub::new();
    let server = SimServer::from_config(&map);
    let sim = server.spawn(hub.endpoint(&map.command_ids()));
    let mut client = hub.endpoint(&map.reply_ids());
    let mut tap = hub.tap();

    let mut ask = |can_id: u8, data: &[u8]| {
        client
            .send(&Frame::new(can_id.into(), data).unwrap())
            .unwrap();
        let f = client
            .recv(Instant::now() + Duration::from_secs(5))
            .unwrap()
            .expect("a reply");
        let (i, r) = map.decode_reply(&f).unwrap();
        assert_eq!(map.joints[i].can_id, can_id);
        r
    };
    for j in &map.joints {
        ask(j.can_id, &Special::EnterMotorMode.bytes());
    }
    for _ in 0..5 {
        for j in &map.joints {
            let c = j.command(0.1, 0.0, j.kp, j.kd, 0.0);
            ask(j.can_id, &encode_command(&c, &j.ranges).data);
        }
    }
    for j in &map.joints {
        ask(j.can_id, &Special::ExitMotorMode.bytes());
    }
    let (server, result) = sim.stop();
    result.unwrap();
    for d in server.drivers() {
        let s = d.stats();
        assert_eq!((s.received, s.commands, s.enter, s.exit), (7, 5, 1, 1));
        assert_eq!(d.mode(), Mode::Rest);
    }
    // Every frame on the bus, in order: request, reply, request, reply...
    let mut seen = Vec::new();
    while let Some(f) = tap.recv(Instant::now()).unwrap() {
        seen.push(f);
    }
    assert_eq!(seen.len(), 2 * 7 * map.joints.len());
    for pair in seen.chunks(2) {
        assert_eq!(pair[1].id(), 0);
        assert_eq!(u16::from(pair[1].data()[0]), pair[0].id());
    }
}

#[test]
fn server_stops_on_a_bus_fault() {
    let hub = MemoryHub::new();
    let sim = SimServer::new(vec![driver(None)]).spawn(hub.endpoint(&[7]));
    hub.inject_bus_off();
    let deadline = Instant::now() + Duration::from_secs(5);
    while !sim.is_finished() && Instant::now() < deadline {
        std::thread::sleep(ms(5));
    }
    let (_, result) = sim.stop();
    assert!(matches!(result, Err(BusError::BusOff { .. })), "{result:?}");
}

#[test]
fn a_stop_still_answers_the_frames_already_queued() {
    let hub = MemoryHub::new();
    let mut server = SimServer::new(vec![driver(None)]);
    let mut bus = hub.endpoint(&[7]);
    let mut client = hub.endpoint(&[0]);
    for _ in 0..5 {
        client.send(&Frame::new(7, &hold(0.0)).unwrap()).unwrap();
    }
    // Stopped before it starts: it serves only what is queued, and ends.
    let stop = std::sync::atomic::AtomicBool::new(true);
    server.serve(&mut bus, &stop).unwrap();
    assert_eq!(server.drivers()[0].stats().received, 5);
    let mut replies = 0;
    while client.recv(Instant::now()).unwrap().is_some() {
        replies += 1;
    }
    assert_eq!(replies, 5);
}
