//! A bus whose simulated drivers answer inside `send`, into a fixed ring
//! (so that it allocates nothing itself), and which can keep one reply
//! back to deliver it the way a SocketCAN endpoint delivers the first frame
//! after a receive-queue overflow: the drop warning first, the frame at the
//! next read.

use std::time::Instant;

use canbus::sim::SimDriver;
use canbus::{Bus, BusError, BusMap, Frame};

const RING: usize = 64;

/// Where the kept-back reply is.
#[derive(Debug, Clone, Copy)]
enum Held {
    /// The reply to this many more frames sent goes through first.
    After(u64),
    /// Kept back while the current read empties the ring.
    Kept(Frame),
    /// Due: the next read reports the drop.
    Due(Frame),
    /// Reported: the next read returns it.
    Pending(Frame),
    Delivered,
}

pub struct Loopback {
    drivers: Vec<SimDriver>,
    ring: [Option<Frame>; RING],
    head: usize,
    len: usize,
    epoch: Instant,
    held: Held,
    kept: Option<Frame>,
}

impl Loopback {
    /// Drivers for every joint of `map`, every reply delivered.
    pub fn new(map: &BusMap) -> Self {
        Self {
            drivers: map
                .joints
                .iter()
                .map(|j| SimDriver::from_config(j, map))
                .collect(),
            ring: [None; RING],
            head: 0,
            len: 0,
            epoch: Instant::now(),
            held: Held::Delivered,
            kept: None,
        }
    }

    /// The reply to frame number `after + 1` sent is kept back until the
    /// read after the one that found the ring empty, which gets
    /// [`BusError::RxDropped`] first.
    pub fn holding_reply(mut self, after: u64) -> Self {
        self.held = Held::After(after);
        self
    }

    /// The reply that was kept back, once it was.
    pub fn kept_reply(&self) -> Option<Frame> {
        self.kept
    }

    /// Queues a reply for the next reads (dropped when the ring is full).
    fn push(&mut self, reply: Frame) {
        if self.len < RING {
            self.ring[(self.head + self.len) % RING] = Some(reply);
            self.len += 1;
        }
    }
}

impl Bus for Loopback {
    fn send(&mut self, f: &Frame) -> Result<(), BusError> {
        let Some(d) = self
            .drivers
            .iter_mut()
            .find(|d| u16::from(d.params().can_id) == f.id())
        else {
            return Ok(());
        };
        let reply = d.handle(f.data(), self.epoch.elapsed());
        match self.held {
            Held::After(0) => {
                self.held = Held::Kept(reply);
                self.kept = Some(reply);
            }
            Held::After(n) => {
                self.held = Held::After(n - 1);
                self.push(reply);
            }
            _ => self.push(reply),
        }
        Ok(())
    }

    fn recv(&mut self, _deadline: Instant) -> Result<Option<Frame>, BusError> {
        match self.held {
            Held::Due(f) => {
                self.held = Held::Pending(f);
                return Err(BusError::RxDropped {
                    iface: "loopback".into(),
                    dropped: 1,
                });
            }
            Held::Pending(f) => {
                self.held = Held::Delivered;
                return Ok(Some(f));
            }
            _ => {}
        }
        if self.len == 0 {
            if let Held::Kept(f) = self.held {
                self.held = Held::Due(f);
            }
            return Ok(None);
        }
        let f = self.ring[self.head].take();
        self.head = (self.head + 1) % RING;
        self.len -= 1;
        Ok(f)
    }
}
