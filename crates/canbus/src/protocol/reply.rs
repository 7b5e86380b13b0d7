//! The reply frame: 6 bytes (Ben Katz's firmware) or 8 bytes (newer AK
//! firmware, which appends a temperature and an error code).

use super::{MotorRanges, P_BITS, Special, T_BITS, V_BITS, float_to_uint, uint_to_float};
use crate::error::DecodeError;
use crate::frame::Frame;

/// The two bytes that newer AK firmware appends to the reply.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ReplyExtra {
    /// Driver temperature as sent; its scaling differs between firmware
    /// versions, so it is passed through raw.
    pub temperature_raw: u8,
    /// The driver's error code; 0 means no error.
    pub error: u8,
}

/// A driver's state as it reports it, in actuator units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reply {
    /// The id of the motor that answers (its CAN id).
    pub id: u8,
    pub p: f32,
    pub v: f32,
    /// Torque, N m (the firmware's measured current times its torque
    /// constant).
    pub t: f32,
    /// Present on 8-byte replies only.
    pub extra: Option<ReplyExtra>,
}

/// Encodes a reply as the firmware's `pack_reply` does (values are clamped
/// to the ranges; a real driver's state can leave them, e.g. a position
/// past P_MAX, and then it reports the edge).  The frame goes to `master_id`.
pub fn encode_reply(reply: &Reply, master_id: u16, r: &MotorRanges) -> Frame {
    let code = |x: f32, rg: &super::Range, bits| {
        let x = if x.is_nan() { 0.0 } else { x };
        float_to_uint(x.clamp(rg.min, rg.max), rg.min, rg.max, bits)
    };
    let p = code(reply.p, &r.p, P_BITS);
    let v = code(reply.v, &r.v, V_BITS);
    let t = code(reply.t, &r.t, T_BITS);
    let mut data = [
        reply.id,
        (p >> 8) as u8,
        p as u8,
        (v >> 4) as u8,
        (((v & 0xF) << 4) | (t >> 8)) as u8,
        t as u8,
        0,
        0,
    ];
    let len = match reply.extra {
        None => 6,
        Some(e) => {
            data[6] = e.temperature_raw;
            data[7] = e.error;
            8
        }
    };
    Frame::from_parts(master_id, data, len)
}

/// Decodes a reply's bytes, whatever motor it names.
pub fn decode_reply(data: &[u8], r: &MotorRanges) -> Result<Reply, DecodeError> {
    let extra = match data.len() {
        6 => None,
        8 if Special::from_bytes(data).is_some() => {
            return Err(DecodeError::Garbage {
                reason: "a special (mode) frame where a reply was expected",
            });
        }
        8 => Some(ReplyExtra {
            temperature_raw: data[6],
            error: data[7],
        }),
        n => {
            return Err(DecodeError::WrongDlc {
                frame: "reply",
                got: n,
                expected: "6 or 8",
            });
        }
    };
    let b = |i: usize| u32::from(data[i]);
    let p = (b(1) << 8) | b(2);
    let v = (b(3) << 4) | (b(4) >> 4);
    let t = ((b(4) & 0xF) << 8) | b(5);
    Ok(Reply {
        id: data[0],
        p: uint_to_float(p, r.p.min, r.p.max, P_BITS),
        v: uint_to_float(v, r.v.min, r.v.max, V_BITS),
        t: uint_to_float(t, r.t.min, r.t.max, T_BITS),
        extra,
    })
}

/// Decodes a reply that must come from motor `expected_id` (the one the
/// command was sent to).
pub fn decode_reply_from(
    data: &[u8],
    expected_id: u8,
    r: &MotorRanges,
) -> Result<Reply, DecodeError> {
    let reply = decode_reply(data, r)?;
    if reply.id != expected_id {
        return Err(DecodeError::IdMismatch {
            expected: expected_id,
            got: reply.id,
        });
    }
    Ok(reply)
}
