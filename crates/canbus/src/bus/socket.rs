//! The SocketCAN transport: a raw CAN socket with kernel filters on the ids
//! we listen to, error frames switched on, and the kernel's count of the
//! frames it dropped from a full receive queue (`SO_RXQ_OVFL`) read with
//! every frame, so that an overflow is reported instead of silent.

use std::io::{self, IoSliceMut};
use std::os::fd::{AsFd, AsRawFd};
use std::time::{Duration, Instant};

use nix::errno::Errno;
use nix::poll::{PollFd, PollFlags, PollTimeout, poll};
use nix::sys::socket::{ControlMessageOwned, MsgFlags, recvmsg, setsockopt, sockopt};
use socketcan::errors::CAN_ERR_BUSOFF;
use socketcan::id::{CAN_EFF_FLAG, CAN_ERR_FLAG, CAN_ERR_MASK, CAN_RTR_FLAG, CAN_SFF_MASK};
use socketcan::{
    CanDataFrame, CanErrorFrame, CanFilter, CanSocket, EmbeddedFrame, Socket, SocketOptions,
    StandardId,
};

use super::Bus;
use crate::error::BusError;
use crate::frame::Frame;

/// How long a send may block before the queue counts as full.  SocketCAN
/// normally answers ENOBUFS at once; this bounds the other case.
const SEND_TIMEOUT: Duration = Duration::from_millis(20);

/// Bytes of a classic `struct can_frame`: the id word, the length, three
/// bytes of padding and reserved fields, eight data bytes.
const CAN_MTU: usize = 16;

/// One frame as read from the socket.
enum Received {
    Data(Frame),
    Error(CanErrorFrame),
    /// Remote and extended-id frames: not ours.
    Other,
}

/// A raw SocketCAN socket bound to one interface.
pub struct SocketCanBus {
    sock: CanSocket,
    iface: String,
    /// The kernel's drop count when we last read it (it counts from the
    /// socket's creation and wraps at 2^32).
    kernel_drops: u32,
    /// A frame read together with a higher drop count: the drops are
    /// reported first, the frame by the next `recv`.
    pending: Option<Received>,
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
        setsockopt(&sock, sockopt::RxqOvfl, &1).map_err(|e| open_err(e.into()))?;
        Ok(Self {
            sock,
            iface: iface.to_string(),
            kernel_drops: 0,
            pending: None,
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
        while let Some(received) = self.next(deadline)? {
            match received {
                Received::Data(f) => return Ok(Some(f)),
                Received::Other => {}
                Received::Error(e) => {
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
        Ok(None)
    }
}

impl SocketCanBus {
    /// The next frame of any kind, the one kept behind a drop report
    /// first; `None` once `deadline` has passed with none. Drops counted
    /// since the last read are reported before the frame that came with
    /// the count, which the next call returns.
    fn next(&mut self, deadline: Instant) -> Result<Option<Received>, BusError> {
        if let Some(received) = self.pending.take() {
            return Ok(Some(received));
        }
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            // poll() counts whole milliseconds; round up so that a short
            // remainder sleeps instead of spinning.
            let wait = Duration::from_millis(left.as_micros().div_ceil(1000) as u64);
            match self.read(wait).map_err(|e| self.io(e))? {
                Some((received, drops)) => {
                    let dropped = drops.wrapping_sub(self.kernel_drops);
                    if dropped == 0 {
                        return Ok(Some(received));
                    }
                    self.kernel_drops = drops;
                    self.pending = Some(received);
                    return Err(BusError::RxDropped {
                        iface: self.iface.clone(),
                        dropped,
                    });
                }
                None if Instant::now() >= deadline => return Ok(None),
                None => {}
            }
        }
    }

    /// One frame and the kernel's drop count read with it, waiting up to
    /// `wait`; `None` when none came (or a signal interrupted the wait).
    /// The count comes with each frame as it stood when the frame was
    /// queued, so drops show with the first frame queued after them.
    fn read(&self, wait: Duration) -> io::Result<Option<(Received, u32)>> {
        let fd = self.sock.as_fd();
        let timeout = PollTimeout::try_from(wait).unwrap_or(PollTimeout::MAX);
        match poll(&mut [PollFd::new(fd, PollFlags::POLLIN)], timeout) {
            Ok(0) | Err(Errno::EINTR) => return Ok(None),
            Ok(_) => {}
            Err(e) => return Err(e.into()),
        }
        let mut buf = [0u8; CAN_MTU];
        let mut space = nix::cmsg_space!(u32);
        let (bytes, drops) = {
            let mut iov = [IoSliceMut::new(&mut buf)];
            let msg = match recvmsg::<()>(
                fd.as_raw_fd(),
                &mut iov,
                Some(&mut space),
                MsgFlags::MSG_DONTWAIT,
            ) {
                Ok(msg) => msg,
                Err(Errno::EAGAIN | Errno::EINTR) => return Ok(None),
                Err(e) => return Err(e.into()),
            };
            let drops = msg.cmsgs()?.fold(self.kernel_drops, |d, c| match c {
                ControlMessageOwned::RxqOvfl(n) => n,
                _ => d,
            });
            (msg.bytes, drops)
        };
        if bytes != CAN_MTU {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                format!("read {bytes} bytes where a CAN frame has {CAN_MTU}"),
            ));
        }
        Ok(Some((decode(&buf), drops)))
    }
}

/// A `struct can_frame` read from the socket, decoded.
fn decode(buf: &[u8; CAN_MTU]) -> Received {
    let id = u32::from_ne_bytes([buf[0], buf[1], buf[2], buf[3]]);
    let data = &buf[8..8 + usize::from(buf[4]).min(8)];
    if id & CAN_ERR_FLAG != 0 {
        // Cannot fail: at most 8 data bytes.
        return CanErrorFrame::new_error(id, data).map_or(Received::Other, Received::Error);
    }
    if id & (CAN_EFF_FLAG | CAN_RTR_FLAG) != 0 {
        return Received::Other;
    }
    // Cannot fail: the id is 11 bits, the data at most 8 bytes.
    Frame::new((id & CAN_SFF_MASK) as u16, data).map_or(Received::Other, Received::Data)
}
