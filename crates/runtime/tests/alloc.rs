//! The real-time loop does not allocate: a whole run of 1 cycle and one of
//! 3 cycles make exactly the same number of allocations in the loop's
//! thread (set-up and teardown only), so the ~150 extra periods made none.
//! The bus is a loopback whose simulated drivers answer inside `send`
//! into a fixed ring (`common/loopback.rs`), so it allocates nothing
//! itself; the log channel's receiver is drained by another thread.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::Path;
use std::sync::atomic::AtomicU32;

use canbus::BusMap;
use common::loopback::Loopback;
use common::*;
use runtime::{Engine, Outcome, Plan, TrajectoryFile};

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<u64> = const { Cell::new(0) };
}

struct Counting;

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static A: Counting = Counting;

/// Allocations made by the loop's thread over a whole run of `cycles`.
fn allocations(map: &BusMap, traj: &TrajectoryFile, cycles: u32) -> u64 {
    let settings = quick_settings(cycles);
    let plan = Plan::new(map, traj, &settings.hold, "can.toml").unwrap();
    let bus = Loopback::new(map);
    let (log, rx) = runtime::log::channel(runtime::log::CHANNEL_CAPACITY);
    let drain = std::thread::spawn(move || rx.iter().count());
    let (map, settings) = (map.clone(), settings.clone());
    let counted = std::thread::spawn(move || {
        let engine = Engine::new(bus, &map, plan, &settings, log);
        let signals = AtomicU32::new(0);
        COUNTING.with(|c| c.set(true));
        let (result, _) = engine.run(&signals);
        COUNTING.with(|c| c.set(false));
        assert_eq!(result.outcome, Outcome::Completed);
        assert_eq!(result.dropped_log_records, 0);
        COUNT.with(Cell::get)
    })
    .join()
    .unwrap();
    assert!(drain.join().unwrap() > 0);
    counted
}

#[test]
fn the_loop_allocates_nothing_per_period() {
    let map = bus_map();
    let traj = TrajectoryFile::parse(&gait_csv(&map), Path::new("t.csv")).unwrap();
    let one = allocations(&map, &traj, 1);
    let three = allocations(&map, &traj, 3);
    assert_eq!(
        one,
        three,
        "{} more allocations for 144 more periods",
        three as i64 - one as i64
    );
    eprintln!("allocations outside the periods (set-up, end of run): {one}");
}
