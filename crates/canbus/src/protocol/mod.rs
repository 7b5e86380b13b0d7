//! The MIT motor-driver protocol (Ben Katz's firmware, also the MIT mode of
//! CubeMars AK motors), as pure functions and types: no I/O here.
//!
//! * a command is 8 bytes to the motor's CAN id: p 16 bits, v 12, kp 12,
//!   kd 12, t 12, big-endian bit fields;
//! * a reply is 6 bytes (8 on newer AK firmware) to the master id: motor id,
//!   p 16, v 12, t 12 (then temperature and error code);
//! * three special 8-byte frames switch modes.
//!
//! The float/integer mapping is the firmware's own, in `f32`, truncating;
//! see [`float_to_uint`].  Unlike the firmware we clamp every field before
//! packing it (the firmware lets a value overflow into its neighbour).

mod command;
mod range;
mod reply;

pub use command::{
    ClampCounts, Clamps, Command, EncodedCommand, Field, decode_command, encode_command,
};
pub use range::{MotorRanges, PRESETS, Preset, Range, preset};
pub use reply::{Reply, ReplyExtra, decode_reply, decode_reply_from, encode_reply};

use crate::error::DecodeError;

/// Bits of each field.
pub const P_BITS: u32 = 16;
pub const V_BITS: u32 = 12;
pub const KP_BITS: u32 = 12;
pub const KD_BITS: u32 = 12;
pub const T_BITS: u32 = 12;

/// The firmware's `float_to_uint`:
/// `trunc((x - x_min) * (2^bits - 1) / (x_max - x_min))` in `f32`, in that
/// order of operations (the order changes the last bit).
///
/// The result is forced into `0..2^bits`: Rust's float-to-integer cast
/// saturates (negative and NaN give 0), and the upper end is capped, so a
/// value outside the range can never spill into a neighbouring field.
/// Callers that want the firmware's exact codes clamp `x` first, as
/// [`encode_command`] does.
pub fn float_to_uint(x: f32, min: f32, max: f32, bits: u32) -> u32 {
    let top = (1u32 << bits) - 1;
    let span = max - min;
    let scaled = (x - min) * top as f32 / span;
    (scaled as u32).min(top)
}

/// The firmware's `uint_to_float`: `x_int * (x_max - x_min) / (2^bits - 1) + x_min`.
pub fn uint_to_float(x: u32, min: f32, max: f32, bits: u32) -> f32 {
    let top = (1u32 << bits) - 1;
    let span = max - min;
    x as f32 * span / top as f32 + min
}

/// The three mode-switching frames.  They are eight bytes, seven `FF` and a
/// last byte that names the action.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Special {
    /// `FF FF FF FF FF FF FF FC`: enter motor mode (the PD law runs).
    EnterMotorMode,
    /// `... FD`: exit motor mode (no torque).
    ExitMotorMode,
    /// `... FE`: make the current position the zero.
    SetZero,
}

impl Special {
    pub const ALL: [Special; 3] = [Self::EnterMotorMode, Self::ExitMotorMode, Self::SetZero];

    pub const fn bytes(self) -> [u8; 8] {
        let last = match self {
            Self::EnterMotorMode => 0xFC,
            Self::ExitMotorMode => 0xFD,
            Self::SetZero => 0xFE,
        };
        [0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, last]
    }

    /// Recognises a special frame; anything else (including other DLCs) is
    /// not one.
    pub fn from_bytes(data: &[u8]) -> Option<Self> {
        Self::ALL.into_iter().find(|s| data == s.bytes())
    }
}

/// What a driver can receive on its CAN id.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Request {
    Special(Special),
    Command(Command),
}

/// Classifies a frame received by a driver: a special frame or a command.
pub fn decode_request(data: &[u8], ranges: &MotorRanges) -> Result<Request, DecodeError> {
    if let Some(s) = Special::from_bytes(data) {
        return Ok(Request::Special(s));
    }
    decode_command(data, ranges).map(Request::Command)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn firmware_mapping_truncates() {
        // (0 + 12.5) * 65535 / 25 = 32767.5 -> 32767
        assert_eq!(float_to_uint(0.0, -12.5, 12.5, 16), 0x7FFF);
        assert_eq!(float_to_uint(12.5, -12.5, 12.5, 16), 0xFFFF);
        assert_eq!(float_to_uint(-12.5, -12.5, 12.5, 16), 0);
        assert_eq!(uint_to_float(0, -12.5, 12.5, 16), -12.5);
        assert_eq!(uint_to_float(0xFFFF, -12.5, 12.5, 16), 12.5);
    }

    #[test]
    fn mapping_never_leaves_the_field() {
        for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 1e30, -1e30] {
            assert!(float_to_uint(x, -1.0, 1.0, 12) <= 0xFFF);
        }
        // A degenerate range divides by zero; still inside the field.
        assert!(float_to_uint(1.0, 1.0, 1.0, 12) <= 0xFFF);
    }

    #[test]
    fn special_frames() {
        assert_eq!(Special::EnterMotorMode.bytes()[7], 0xFC);
        assert_eq!(
            Special::from_bytes(&[0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFD]),
            Some(Special::ExitMotorMode)
        );
        assert_eq!(Special::from_bytes(&[0xFF; 7]), None);
        assert_eq!(Special::from_bytes(&[0xFF; 8]), None);
    }
}
