//! The SocketCAN transport: a raw CAN socket with kernel filters on the ids
//! we listen to and error frames switched on.

use std::io;
use std::time::{Duration, Instant};

use nix::errno::Errno;
use socketcan::errors::CAN_ERR_BUSOFF;
use socketcan::id::{CAN_EFF_FLAG, CAN_ERR_MASK, CAN_RTR_FLAG, CAN_SFF_MASK};
use socketcan::{
    CanDataFrame, CanFilter, CanFrame, CanSocket, EmbeddedFrame, Id, Socket, SocketOptions,
    StandardId,
};

use super::Bus;
use crate::error::BusError;
use crate::frame::Frame;

/// How long a send may block before the queue counts as full.  SocketCAN
/// normally answers ENOBUFS at once; this bounds the other case.
const SEND_TIMEOUT: Duration = Duration::from_millis(20);

/// A raw SocketCAN socket bound to one interface.
pub struct SocketCanBus {
    sock: CanSocket,
    iface: String,
}

impl SocketCanBus {
    /// Opens `iface` and receives only standard data frames with one of
    /// `rx_ids` (an empty list receives none), plus every error frame.
    pub fn open(iface: &str, rx_ids: &[u16]) -> Result<Self, BusError> {
        let open_err = |source| BusError::Open {
            iface: iface.to_string(),
            source,
        };
        let sock = CanSocket::open(iface).map_err(open_err)?;
        // The mask covers the EFF and RTR flags, so extended-id and remote
        // frames with a matching number are filtered out too.
        let mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
        let filters: Vec<CanFilter> = rx_ids
            .iter()
            .map(|&id| CanFilter::new(u32::from(id), mask))
            .collect();
        if filters.is_empty() {
            sock.set_filter_drop_all().map_err(open_err)?;
        } else {
            sock.set_filters(&filters).map_err(open_err)?;
        }
        sock.set_error_filter(CAN_ERR_MASK).map_err(open_err)?;
        sock.set_write_timeout(SEND_TIMEOUT).map_err(open_err)?;
        Ok(Self {
            sock,
            iface: iface.to_string(),
        })
    }

    pub fn iface(&self) -> &str {
        &self.iface
    }

    fn io(&self, source: io::Error) -> BusError {
        BusError::Io {
            iface: self.iface.clone(),
            source,
        }
    }
}

impl Bus for SocketCanBus {
    fn send(&mut self, frame: &Frame) -> Result<(), BusError> {
        let id = StandardId::new(frame.id()).ok_or_else(|| {
            self.io(io::Error::new(
                io::ErrorKind::InvalidInput,
                "CAN id above 0x7FF",
            ))
        })?;
        let data = CanDataFrame::new(id, frame.data()).ok_or_else(|| {
            self.io(io::Error::new(
                io::ErrorKind::InvalidInput,
                "more than 8 bytes",
            ))
        })?;
        match self.sock.write_frame(&data) {
            Ok(()) => Ok(()),
            Err(e)
                if e.raw_os_error() == Some(Errno::ENOBUFS as i32)
                    || e.kind() == io::ErrorKind::WouldBlock =>
            {
                Err(BusError::TxQueueFull {
                    iface: self.iface.clone(),
                })
            }
            Err(e) => Err(self.io(e)),
        }
    }

    fn recv(&mut self, deadline: Instant) -> Result<Option<Frame>, BusError> {
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            // poll() counts whole milliseconds; round up so that a short
            // remainder sleeps instead of spinning.
            let wait = Duration::from_millis(left.as_micros().div_ceil(1000) as u64);
            let frame = match self.sock.read_frame_timeout(wait) {
                Ok(f) => f,
                Err(e) if e.kind() == io::ErrorKind::TimedOut => {
                    if Instant::now() >= deadline {
                        return Ok(None);
                    }
                    continue;
                }
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(self.io(e)),
            };
            match frame {
                CanFrame::Data(d) => {
                    if let Id::Standard(id) = d.id() {
                        // Cannot fail: the id is 11 bits, the data <= 8 bytes.
                        if let Ok(f) = Frame::new(id.as_raw(), d.data()) {
                            return Ok(Some(f));
                        }
                    }
                }
                CanFrame::Remote(_) => {}
                CanFrame::Error(e) => {
                    let iface = self.iface.clone();
                    if e.error_bits() & CAN_ERR_BUSOFF != 0 {
                        return Err(BusError::BusOff { iface });
                    }
                    return Err(BusError::ErrorFrame {
                        iface,
                        description: e.into_error().to_string(),
                    });
                }
            }
        }
    }
}
