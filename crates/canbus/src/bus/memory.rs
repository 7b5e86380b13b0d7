//! An in-process CAN bus: every frame sent on one endpoint reaches every
//! other endpoint whose filter accepts it, as on a real bus (the sender does
//! not see its own frames).  Faults can be injected.

use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Instant;

use super::Bus;
use crate::error::BusError;
use crate::frame::Frame;

/// What travels to an endpoint.
enum Delivery {
    Frame(Frame),
    BusOff,
}

struct Port {
    id: usize,
    /// `None` accepts every id.
    filter: Option<Vec<u16>>,
    tx: Sender<Delivery>,
}

#[derive(Default)]
struct Hub {
    ports: Vec<Port>,
    next_id: usize,
    /// While set, every send fails as a full transmit queue would.
    tx_full: bool,
}

/// The shared medium.  Cheap to clone; endpoints keep it alive.
#[derive(Clone, Default)]
pub struct MemoryHub {
    inner: Arc<Mutex<Hub>>,
}

impl MemoryHub {
    pub fn new() -> Self {
        Self::default()
    }

    /// An endpoint that receives frames with one of `rx_ids`.
    pub fn endpoint(&self, rx_ids: &[u16]) -> MemoryBus {
        self.attach(Some(rx_ids.to_vec()))
    }

    /// An endpoint that receives every frame, like `candump`.
    pub fn tap(&self) -> MemoryBus {
        self.attach(None)
    }

    fn attach(&self, filter: Option<Vec<u16>>) -> MemoryBus {
        let (tx, rx) = mpsc::channel();
        let mut hub = self.lock();
        let id = hub.next_id;
        hub.next_id += 1;
        hub.ports.push(Port { id, filter, tx });
        MemoryBus {
            hub: self.clone(),
            id,
            rx,
        }
    }

    /// Makes every endpoint's next `recv` report bus-off.
    pub fn inject_bus_off(&self) {
        for p in &self.lock().ports {
            let _ = p.tx.send(Delivery::BusOff);
        }
    }

    /// While `full`, every send fails with [`BusError::TxQueueFull`].
    pub fn set_tx_queue_full(&self, full: bool) {
        self.lock().tx_full = full;
    }

    fn lock(&self) -> MutexGuard<'_, Hub> {
        // A panic while holding the lock leaves plain data behind; go on.
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }
}

/// One node on a [`MemoryHub`].
pub struct MemoryBus {
    hub: MemoryHub,
    id: usize,
    rx: Receiver<Delivery>,
}

impl Bus for MemoryBus {
    fn send(&mut self, frame: &Frame) -> Result<(), BusError> {
        let mut hub = self.hub.lock();
        if hub.tx_full {
            return Err(BusError::TxQueueFull {
                iface: "memory".into(),
            });
        }
        // Endpoints that were dropped are removed as they are found.
        hub.ports.retain(|p| {
            let wanted = p.id != self.id
                && p.filter
                    .as_ref()
                    .is_none_or(|ids| ids.contains(&frame.id()));
            !wanted || p.tx.send(Delivery::Frame(*frame)).is_ok()
        });
        Ok(())
    }

    fn recv(&mut self, deadline: Instant) -> Result<Option<Frame>, BusError> {
        let wait = deadline.saturating_duration_since(Instant::now());
        match self.rx.recv_timeout(wait) {
            Ok(Delivery::Frame(f)) => Ok(Some(f)),
            Ok(Delivery::BusOff) => Err(BusError::BusOff {
                iface: "memory".into(),
            }),
            Err(RecvTimeoutError::Timeout) => Ok(None),
            Err(RecvTimeoutError::Disconnected) => Err(BusError::Closed),
        }
    }
}

impl Drop for MemoryBus {
    fn drop(&mut self) {
        let id = self.id;
        self.hub.lock().ports.retain(|p| p.id != id);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    fn soon() -> Instant {
        Instant::now() + Duration::from_millis(100)
    }

    #[test]
    fn frames_reach_matching_endpoints_only() {
        let hub = MemoryHub::new();
        let mut a = hub.endpoint(&[0]);
        let mut b = hub.endpoint(&[1]);
        let mut tap = hub.tap();
        let f = Frame::new(1, &[1, 2, 3]).unwrap();
        a.send(&f).unwrap();
        assert_eq!(b.recv(soon()).unwrap(), Some(f));
        assert_eq!(tap.recv(soon()).unwrap(), Some(f));
        assert_eq!(a.recv(Instant::now()).unwrap(), None);
        // The sender does not hear itself, even when its filter matches.
        b.send(&f).unwrap();
        assert_eq!(b.recv(Instant::now()).unwrap(), None);
    }

    #[test]
    fn faults_are_reported() {
        let hub = MemoryHub::new();
        let mut a = hub.endpoint(&[]);
        hub.set_tx_queue_full(true);
        let f = Frame::new(1, &[]).unwrap();
        assert!(matches!(a.send(&f), Err(BusError::TxQueueFull { .. })));
        hub.set_tx_queue_full(false);
        a.send(&f).unwrap();
        hub.inject_bus_off();
        let e = a.recv(soon()).unwrap_err();
        assert!(matches!(e, BusError::BusOff { .. }) && e.is_fault());
    }
}
