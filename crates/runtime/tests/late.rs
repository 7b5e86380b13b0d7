//! A reply that comes in late behind a receive-queue overflow is taken as
//! late. SocketCAN reports the overflow with the first frame queued after
//! it (`SocketCanBus` returns `RxDropped` and keeps the frame for the next
//! read); the period's read of late replies must go on to that frame
//! instead of stopping at the warning, or the next read, after the
//! period's commands went out, takes a reply to the period before as the
//! answer to this one.

mod common;

use std::path::Path;
use std::sync::atomic::AtomicU32;

use common::loopback::Loopback;
use common::*;
use runtime::log::Record;
use runtime::{Engine, Outcome, Plan, TrajectoryFile};

#[test]
fn a_reply_behind_a_drop_warning_is_read_as_late() {
    let map = bus_map();
    let traj = TrajectoryFile::parse(&gait_csv(&map), Path::new("t.csv")).unwrap();
    let settings = quick_settings(1);
    let plan = Plan::new(&map, &traj, &settings.hold, "can.toml").unwrap();
    // Well into the stream, where every reply differs from the one before.
    let bus = Loopback::new(&map).holding_reply(40 * map.joints.len() as u64 + 3);
    let (log, rx) = runtime::log::channel(runtime::log::CHANNEL_CAPACITY);
    let records = std::thread::spawn(move || rx.iter().collect::<Vec<Record>>());
    let engine = Engine::new(bus, &map, plan, &settings, log);
    let (result, bus) = engine.run(&AtomicU32::new(0));
    let records = records.join().unwrap();
    assert_eq!(result.outcome, Outcome::Completed);
    let kept = bus.kept_reply().expect("the bus kept a reply back");
    let reads: Vec<(u64, bool)> = records
        .iter()
        .filter_map(|r| match r {
            Record::Feedback(f) if f.frame == kept => Some((f.k, f.late)),
            _ => None,
        })
        .collect();
    assert_eq!(reads.len(), 1, "the kept reply was read {reads:?}");
    assert!(reads[0].1, "the kept reply was read as current: {reads:?}");
    assert!(
        result.late_replies >= 1,
        "late replies counted: {}",
        result.late_replies
    );
    let warned = records.iter().any(|r| {
        matches!(r, Record::Event(e)
            if matches!(&e.event, runtime::log::Event::BusWarning { text } if text.contains("dropped")))
    });
    assert!(warned, "the drop warning was not logged");
}
