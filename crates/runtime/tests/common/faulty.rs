//! Simulated drivers (crates/canbus's `SimDriver`, one per joint of the bus
//! map) served on any bus, one of which misbehaves on purpose after a given
//! number of frames: it falls silent, reports a position out of range,
//! answers with another motor id, or reports an error code.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use canbus::protocol::decode_reply;
use canbus::sim::SimDriver;
use canbus::{Bus, BusMap, Frame};

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Injection {
    /// Behaves.
    None,
    /// Stops answering.
    Silent,
    /// Reports a position this far beyond its joint's upper limit, rad.
    OutOfRange(f32),
    /// Answers with this motor id in its reply.
    WrongId(u8),
    /// Puts this error code in its (8-byte) reply.
    ErrorCode(u8),
}

#[derive(Debug, Clone, Copy)]
pub struct FaultPlan {
    /// Index of the misbehaving joint in the bus map.
    pub joint: usize,
    /// Frames it answers correctly first.
    pub after_frames: u64,
    pub injection: Injection,
}

impl FaultPlan {
    pub const NONE: Self = Self {
        joint: 0,
        after_frames: 0,
        injection: Injection::None,
    };
}

/// What happened, readable while the server runs.
#[derive(Debug, Default, Clone)]
pub struct Observed {
    /// When the first bad reply was sent (or the first frame ignored).
    pub injected_at: Option<Instant>,
    pub frames: Vec<u64>,
}

pub struct Faulty {
    stop: Arc<AtomicBool>,
    observed: Arc<Mutex<Observed>>,
    thread: JoinHandle<()>,
}

impl Faulty {
    /// Serves every joint of `map` on `bus` in a thread.  `bus` must
    /// receive the drivers' command ids.
    pub fn spawn<B: Bus + 'static>(map: &BusMap, mut bus: B, plan: FaultPlan) -> Self {
        let mut drivers: Vec<SimDriver> = map
            .joints
            .iter()
            .map(|j| SimDriver::from_config(j, map))
            .collect();
        let stop = Arc::new(AtomicBool::new(false));
        let observed = Arc::new(Mutex::new(Observed {
            injected_at: None,
            frames: vec![0; drivers.len()],
        }));
        let map = map.clone();
        let (flag, obs) = (stop.clone(), observed.clone());
        let thread = std::thread::spawn(move || {
            let epoch = Instant::now();
            while !flag.load(Ordering::Relaxed) {
                if let Ok(Some(f)) = bus.recv(Instant::now() + Duration::from_millis(2)) {
                    let Some(i) = map
                        .joints
                        .iter()
                        .position(|j| u16::from(j.can_id) == f.id())
                    else {
                        continue;
                    };
                    let reply = drivers[i].handle(f.data(), epoch.elapsed());
                    let n = {
                        let mut o = lock(&obs);
                        o.frames[i] += 1;
                        o.frames[i]
                    };
                    let bad = plan.injection != Injection::None
                        && i == plan.joint
                        && n > plan.after_frames;
                    let out = if bad {
                        lock(&obs).injected_at.get_or_insert_with(Instant::now);
                        corrupt(&map, i, reply, plan.injection)
                    } else {
                        Some(reply)
                    };
                    if let Some(r) = out {
                        let _ = bus.send(&r);
                    }
                }
                for d in &mut drivers {
                    d.advance(epoch.elapsed());
                }
            }
        });
        Self {
            stop,
            observed,
            thread,
        }
    }

    pub fn observed(&self) -> Observed {
        lock(&self.observed).clone()
    }

    pub fn stop(self) -> Observed {
        self.stop.store(true, Ordering::Relaxed);
        let observed = self.observed.clone();
        let _ = self.thread.join();
        lock(&observed).clone()
    }
}

fn lock(m: &Mutex<Observed>) -> MutexGuard<'_, Observed> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// The reply a misbehaving driver sends instead of `reply` (`None`: none).
fn corrupt(map: &BusMap, i: usize, reply: Frame, inj: Injection) -> Option<Frame> {
    let j = &map.joints[i];
    let mut data = [0u8; 8];
    data[..reply.dlc()].copy_from_slice(reply.data());
    let len = reply.dlc();
    match inj {
        Injection::None => return Some(reply),
        Injection::Silent => return None,
        Injection::WrongId(id) => data[0] = id,
        Injection::ErrorCode(code) => {
            data[7] = code;
            return Frame::new(reply.id(), &data[..8]).ok();
        }
        Injection::OutOfRange(by) => {
            let mut r = decode_reply(reply.data(), &j.ranges).ok()?;
            r.p = j.motor_position(j.limits.max + by);
            return Some(canbus::protocol::encode_reply(&r, j.master_id, &j.ranges));
        }
    }
    Frame::new(reply.id(), &data[..len]).ok()
}
