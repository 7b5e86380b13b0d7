//! Serving simulated drivers on a bus, in the current thread or in one of
//! its own.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::SimDriver;
use crate::bus::Bus;
use crate::error::BusError;

/// How often the loop wakes without traffic, to integrate and check `stop`.
const IDLE_WAKE: Duration = Duration::from_millis(2);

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
}

impl SimServer {
    pub fn new(drivers: Vec<SimDriver>) -> Self {
        Self {
            drivers,
            stats: ServerStats::default(),
        }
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

    /// Answers every frame until `stop` is set or the bus faults.  Time
    /// starts at the call.
    pub fn serve(&mut self, bus: &mut dyn Bus, stop: &AtomicBool) -> Result<(), BusError> {
        self.serve_with(bus, stop, &mut |_, _| {})
    }

    /// [`serve`](Self::serve), calling `watch` with the time and the
    /// drivers after every frame and every idle wake-up: what a model behind
    /// the drivers needs to see of their commands (e.g. the physics
    /// releasing its robot once the gait starts).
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
        while !stop.load(Ordering::Relaxed) {
            match bus.recv(Instant::now() + IDLE_WAKE) {
                Ok(Some(f)) => {
                    let now = epoch.elapsed();
                    for d in &mut self.drivers {
                        d.advance(now);
                    }
                    match self
                        .drivers
                        .iter_mut()
                        .find(|d| u16::from(d.params().can_id) == f.id())
                    {
                        Some(d) => bus.send(&d.handle(f.data(), now))?,
                        None => self.stats.foreign += 1,
                    }
                }
                Ok(None) => {}
                Err(e) if !e.is_fault() => {
                    self.stats.error_frames += 1;
                    self.stats.last_error_frame = Some(e.to_string());
                }
                Err(e) => return Err(e),
            }
            let now = epoch.elapsed();
            for d in &mut self.drivers {
                d.advance(now);
            }
            watch(now, &self.drivers);
        }
        Ok(())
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
