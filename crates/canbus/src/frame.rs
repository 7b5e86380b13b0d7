//! A classic CAN data frame with a standard (11-bit) id: all the MIT
//! protocol uses.  Our own type, so that the protocol and the in-process bus
//! need no socket library.

use crate::error::FrameError;

/// The largest standard CAN id.
pub const MAX_STANDARD_ID: u16 = 0x7FF;

#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Frame {
    id: u16,
    len: u8,
    data: [u8; 8],
}

impl Frame {
    /// A frame with the given id and payload (at most 8 bytes).
    pub fn new(id: u16, payload: &[u8]) -> Result<Self, FrameError> {
        if id > MAX_STANDARD_ID {
            return Err(FrameError::IdTooLarge { id: u32::from(id) });
        }
        if payload.len() > 8 {
            return Err(FrameError::TooLong { len: payload.len() });
        }
        let mut data = [0; 8];
        data[..payload.len()].copy_from_slice(payload);
        Ok(Self {
            id,
            len: payload.len() as u8,
            data,
        })
    }

    /// For callers that already hold valid parts; an id or a length out of
    /// range is masked/capped rather than trusted.
    pub(crate) fn from_parts(id: u16, data: [u8; 8], len: usize) -> Self {
        Self {
            id: id & MAX_STANDARD_ID,
            len: len.min(8) as u8,
            data,
        }
    }

    pub fn id(&self) -> u16 {
        self.id
    }

    pub fn data(&self) -> &[u8] {
        &self.data[..usize::from(self.len)]
    }

    pub fn dlc(&self) -> usize {
        usize::from(self.len)
    }
}

impl std::fmt::Debug for Frame {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{self}")
    }
}

/// `0x001 [8] 7F FF 7F F0 00 00 07 FF`, as candump prints it.
impl std::fmt::Display for Frame {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:#05x} [{}]", self.id, self.len)?;
        for b in self.data() {
            write!(f, " {b:02X}")?;
        }
        Ok(())
    }
}

/// Formats bytes as `7F FF 7F F0`, for test vectors and messages.
pub fn hex(bytes: &[u8]) -> String {
    bytes
        .iter()
        .map(|b| format!("{b:02X}"))
        .collect::<Vec<_>>()
        .join(" ")
}
