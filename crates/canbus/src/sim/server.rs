//! Serving simulated drivers on a bus, in the current thread or in one of
//! its own.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::SimDriver;
use crate::bus::Bus;
use crate::error::BusError;
use crate::frame::Frame;

/// How often the loop wakes without traffic, to integrate and check `stop`.
const IDLE_WAKE: Duration = Duration::from_millis(2);
/// Queued frames a stop still answers at most, so that a bus that never
/// falls silent cannot hold it.
const DRAIN_LIMIT: usize = 4096;

#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ServerStats {
    /// Frames for ids no driver has (only without kernel filters).
    pub foreign: u64,
    /// Error frames seen (not faults by themselves).
    pub error_frames: u64,
    pub last_error_frame: Option<String>,
}

pub struct SimServer {
    drivers: Vec<SimDriver>,
    stats: ServerStats,
    /// The drivers' clock runs this many times slower than wall time
    /// ([`set_slow_time`](Self::set_slow_time)).
    slow_time: u32,
}

impl SimServer {
    pub fn new(drivers: Vec<SimDriver>) -> Self {
        Self {
            drivers,
            stats: ServerStats::default(),
            slow_time: 1,
        }
    }

    /// Slow time: the drivers' clock (their integration, watchdog and what
    /// `serve_with`'s `watch` is given) runs `factor` times slower than wall
    /// time, for a physics world that cannot keep up with real time (an
    /// emulated VM); the controller on the bus must run its clock as slowly
    /// (`runtime --slow-time`).  `mit-sim` allows it on virtual interfaces
    /// only ([`crate::vcan::check_slow_time`]).
    pub fn set_slow_time(&mut self, factor: u32) {
        self.slow_time = factor.max(1);
    }

    /// The CAN ids the drivers listen on: the receive filter to open the
    /// bus with.
    pub fn command_ids(&self) -> Vec<u16> {
        self.drivers
            .iter()
            .map(|d| u16::from(d.params().can_id))
            .collect()
    }

    pub fn drivers(&self) -> &[SimDriver] {
        &self.drivers
    }

    pub fn stats(&self) -> &ServerStats {
        &self.stats
    }

    /// Answers every frame until `stop` is set or the bus faults, and then
    /// the frames already queued when it was set: a stop that comes right
    /// after the controller's last frame (while the drivers lag behind, as
    /// in an emulated VM) still leaves every frame answered and counted.
    /// Time starts at the call.
    pub fn serve(&mut self, bus: &mut dyn Bus, stop: &AtomicBool) -> Result<(), BusError> {
        self.serve_with(bus, stop, &mut |_, _| {})
    }

    /// [`serve`](Self::serve), calling `watch` with the time and the
    /// drivers after every frame and every idle wake-up: what a model behind
    /// the drivers needs to see of their commands (e.g. the physics
    /// releasing its robot once the gait starts).  The time is read after
    /// the drivers were brought up to date, so that a model too slow for
    /// the clock sees how far behind it is.
    ///
    /// Every driver is brought up to the frame's time before the addressed
    /// one answers: drivers whose joints are coupled (one physics world
    /// behind all of them) then reply with the state of the world now, not
    /// with the state at which the slowest of them last stepped it.
    pub fn serve_with(
        &mut self,
        bus: &mut dyn Bus,
        stop: &AtomicBool,
        watch: &mut dyn FnMut(Duration, &[SimDriver]),
    ) -> Result<(), BusError> {
        let epoch = Instant::now();
        let slow_time = self.slow_time;
        let clock = || epoch.elapsed() / slow_time;
        let (mut stopping, mut drained) = (false, 0);
        loop {
            stopping = stopping || stop.load(Ordering::Relaxed);
            if stopping {
                drained += 1;
                if drained > DRAIN_LIMIT {
                    return Ok(());
                }
            }
            // Once stopping, only what is queued already: no waiting.
            let wait = if stopping { Duration::ZERO } else { IDLE_WAKE };
            match bus.recv(Instant::now() + wait) {
                Ok(Some(f)) => {
                    let now = clock();
                    advance(&mut self.drivers, now);
                    self.answer(bus, &f, now)?;
                }
                Ok(None) if stopping => return Ok(()),
                Ok(None) => {}
                Err(e) if !e.is_fault() => {
                    self.stats.error_frames += 1;
                    self.stats.last_error_frame = Some(e.to_string());
                }
                Err(e) => return Err(e),
            }
            advance(&mut self.drivers, clock());
            watch(clock(), &self.drivers);
        }
    }

    /// The addressed driver's answer to `f`, sent; a frame for no driver
    /// is counted.
    fn answer(&mut self, bus: &mut dyn Bus, f: &Frame, now: Duration) -> Result<(), BusError> {
        match self
            .drivers
            .iter_mut()
            .find(|d| u16::from(d.params().can_id) == f.id())
        {
            Some(d) => bus.send(&d.handle(f.data(), now)),
            None => {
                self.stats.foreign += 1;
                Ok(())
            }
        }
    }

    /// Serves in a new thread until [`SimHandle::stop`].
    pub fn spawn<B: Bus + 'static>(mut self, mut bus: B) -> SimHandle {
        let stop = Arc::new(AtomicBool::new(false));
        let flag = stop.clone();
        let thread = std::thread::spawn(move || {
            let r = self.serve(&mut bus, &flag);
            (self, r)
        });
        SimHandle { stop, thread }
    }
}

/// Brings every driver up to `now` in lockstep, one integration step at a
/// time with every driver in turn.  When one physics world stands behind
/// all of them (it steps once every driver has passed its next step), each
/// driver then closes its PD loop on the world as it moves, at the physics
/// rate; advanced one after another, the first would integrate the whole
/// time since the last frame on the state the world had at its start (a
/// torque held for that long, which this robot's light feet do not stand:
/// crates/sim's README).
fn advance(drivers: &mut [SimDriver], now: Duration) {
    for d in drivers.iter_mut() {
        d.skip_stall(now);
    }
    while let Some(t) = drivers.iter().map(SimDriver::next_step).min()
        && t <= now
    {
        for d in drivers.iter_mut() {
            d.advance(t);
        }
    }
}

/// A server running in its own thread.
pub struct SimHandle {
    stop: Arc<AtomicBool>,
    thread: JoinHandle<(SimServer, Result<(), BusError>)>,
}

impl SimHandle {
    /// Stops the server and hands back the drivers (to inspect their state)
    /// and how serving ended.
    pub fn stop(self) -> (SimServer, Result<(), BusError>) {
        self.stop.store(true, Ordering::Relaxed);
        match self.thread.join() {
            Ok(r) => r,
            Err(p) => std::panic::resume_unwind(p),
        }
    }

    pub fn is_finished(&self) -> bool {
        self.thread.is_finished()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::MotorRanges;
    use crate::sim::{DriverParams, JointModel};
    use std::sync::Mutex;

    /// Records which driver stepped, in order.
    struct Recorder(usize, Arc<Mutex<Vec<usize>>>);

    impl JointModel for Recorder {
        fn step(&mut self, _: f32, _: f32) {
            self.1.lock().unwrap().push(self.0);
        }
        fn position(&self) -> f32 {
            0.0
        }
        fn velocity(&self) -> f32 {
            0.0
        }
    }

    #[test]
    fn drivers_are_advanced_in_lockstep() {
        let order = Arc::new(Mutex::new(Vec::new()));
        let mut drivers: Vec<SimDriver> = (0..3)
            .map(|i| {
                let mut p = DriverParams::new(i as u8 + 1, 0, MotorRanges::MINI_CHEETAH);
                p.step = Duration::from_millis(1);
                SimDriver::new(p, Box::new(Recorder(i, order.clone())))
            })
            .collect();
        advance(&mut drivers, Duration::from_micros(2500));
        assert_eq!(*order.lock().unwrap(), [0, 1, 2, 0, 1, 2]);
    }
}
