//! Moving frames: the [`Bus`] trait, a SocketCAN implementation and an
//! in-process one for unit tests.

mod memory;
mod socket;

pub use memory::{MemoryBus, MemoryHub};
pub use socket::SocketCanBus;

use std::time::Instant;

use crate::error::BusError;
use crate::frame::Frame;

/// A CAN bus as the protocol layer sees it: send a frame, wait for one.
///
/// Implementations must never block past the deadline of [`Bus::recv`], and
/// must report faults (full transmit queue, bus-off) as errors instead of
/// retrying: a real-time caller decides what a fault means.
pub trait Bus: Send {
    /// Queues one frame for transmission.
    fn send(&mut self, frame: &Frame) -> Result<(), BusError>;

    /// Waits for the next frame that passes this endpoint's filter.
    /// `Ok(None)` means the deadline passed first.  An error frame on the
    /// bus is returned as an error ([`BusError::ErrorFrame`] or
    /// [`BusError::BusOff`]), and so are frames the transport lost before
    /// they were read ([`BusError::RxDropped`]); the endpoint stays usable.
    fn recv(&mut self, deadline: Instant) -> Result<Option<Frame>, BusError>;
}

impl<B: Bus + ?Sized> Bus for Box<B> {
    fn send(&mut self, frame: &Frame) -> Result<(), BusError> {
        (**self).send(frame)
    }
    fn recv(&mut self, deadline: Instant) -> Result<Option<Frame>, BusError> {
        (**self).recv(deadline)
    }
}
