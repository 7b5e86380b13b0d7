//! The 8-byte command frame: encode with clamping, decode (for the
//! simulated drivers).

use super::{
    KD_BITS, KP_BITS, MotorRanges, P_BITS, Range, Special, T_BITS, V_BITS, float_to_uint,
    uint_to_float,
};
use crate::error::DecodeError;

/// One MIT command: the driver applies
/// `t = kp * (p - p_meas) + kd * (v - v_meas) + t_ff` (paper eq. 8), in the
/// actuator's own units (rad, rad/s, N m at its output).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    pub p: f32,
    pub v: f32,
    pub kp: f32,
    pub kd: f32,
    pub t: f32,
}

impl Command {
    /// No gains, no torque: the driver answers with its state and does
    /// nothing else.  Used to read a driver safely.
    pub const ZERO: Self = Self {
        p: 0.0,
        v: 0.0,
        kp: 0.0,
        kd: 0.0,
        t: 0.0,
    };

    /// Pure damping towards zero velocity: the safe state after a fault.
    pub const fn damping(kd: f32) -> Self {
        Self { kd, ..Self::ZERO }
    }
}

/// The five fields of a command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Field {
    P,
    V,
    Kp,
    Kd,
    T,
}

impl Field {
    pub const ALL: [Field; 5] = [Self::P, Self::V, Self::Kp, Self::Kd, Self::T];

    const fn bit(self) -> u8 {
        1 << self as u8
    }
}

/// Which fields of one command had to be changed before encoding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Clamps {
    /// Fields outside their range (infinities and NaN included).
    clamped: u8,
    /// Fields that were NaN or infinite.
    non_finite: u8,
}

impl Clamps {
    pub fn is_empty(&self) -> bool {
        self.clamped == 0
    }
    pub fn contains(&self, f: Field) -> bool {
        self.clamped & f.bit() != 0
    }
    pub fn non_finite(&self, f: Field) -> bool {
        self.non_finite & f.bit() != 0
    }
    /// Number of clamped fields, 0 to 5.
    pub fn count(&self) -> u32 {
        self.clamped.count_ones()
    }
    pub fn fields(&self) -> impl Iterator<Item = Field> + '_ {
        Field::ALL.into_iter().filter(|f| self.contains(*f))
    }
}

/// Running totals of clamps per field, for a driver's whole run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ClampCounts {
    pub p: u64,
    pub v: u64,
    pub kp: u64,
    pub kd: u64,
    pub t: u64,
    /// Commands whose field values were NaN or infinite.
    pub non_finite: u64,
    /// Commands nudged off a special-frame pattern.
    pub nudged: u64,
}

impl ClampCounts {
    pub fn record(&mut self, e: &EncodedCommand) {
        for f in e.clamps.fields() {
            *match f {
                Field::P => &mut self.p,
                Field::V => &mut self.v,
                Field::Kp => &mut self.kp,
                Field::Kd => &mut self.kd,
                Field::T => &mut self.t,
            } += 1;
        }
        self.non_finite += u64::from(e.clamps.non_finite != 0);
        self.nudged += u64::from(e.nudged);
    }

    pub fn total(&self) -> u64 {
        self.p + self.v + self.kp + self.kd + self.t
    }
}

/// An encoded command and what encoding had to change.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EncodedCommand {
    pub data: [u8; 8],
    pub clamps: Clamps,
    /// The frame would have been a special frame, so kd was lowered by one
    /// step (see [`encode_command`]).
    pub nudged: bool,
}

/// Puts `x` into `r`.  NaN becomes 0 (put into the range): no torque for a
/// feedforward, no gain for kp/kd, the middle for p/v.  The runtime should
/// never send NaN; this only guarantees a well-formed frame.
fn clamp(x: f32, r: &Range, f: Field, c: &mut Clamps) -> f32 {
    if !x.is_finite() {
        c.non_finite |= f.bit();
    }
    if x.is_nan() {
        c.clamped |= f.bit();
        return 0.0f32.clamp(r.min, r.max);
    }
    if x < r.min || x > r.max {
        c.clamped |= f.bit();
    }
    x.max(r.min).min(r.max)
}

fn code(x: f32, r: &Range, bits: u32) -> u32 {
    float_to_uint(x, r.min, r.max, bits)
}

fn pack(p: u32, v: u32, kp: u32, kd: u32, t: u32) -> [u8; 8] {
    [
        (p >> 8) as u8,
        p as u8,
        (v >> 4) as u8,
        (((v & 0xF) << 4) | (kp >> 8)) as u8,
        kp as u8,
        (kd >> 4) as u8,
        (((kd & 0xF) << 4) | (t >> 8)) as u8,
        t as u8,
    ]
}

/// Encodes a command, clamping each field into its range first and
/// recording every clamp.
///
/// A command can only look like a special frame `FF FF FF FF FF FF FF Fx`
/// when p, v, kp and kd are all at the top of their ranges and t's code is
/// `0xFFC..=0xFFE` (t just under its maximum).  Such a frame would switch
/// the driver's mode instead of commanding it, so kd's code is lowered by
/// one (kd_max - one step: the smallest change, and to less damping at the
/// extreme of every field rather than to more torque).
pub fn encode_command(cmd: &Command, r: &MotorRanges) -> EncodedCommand {
    let mut clamps = Clamps::default();
    let p = code(clamp(cmd.p, &r.p, Field::P, &mut clamps), &r.p, P_BITS);
    let v = code(clamp(cmd.v, &r.v, Field::V, &mut clamps), &r.v, V_BITS);
    let kp = code(clamp(cmd.kp, &r.kp, Field::Kp, &mut clamps), &r.kp, KP_BITS);
    let mut kd = code(clamp(cmd.kd, &r.kd, Field::Kd, &mut clamps), &r.kd, KD_BITS);
    let t = code(clamp(cmd.t, &r.t, Field::T, &mut clamps), &r.t, T_BITS);
    let mut data = pack(p, v, kp, kd, t);
    let nudged = Special::from_bytes(&data).is_some();
    if nudged {
        kd -= 1; // kd is 0xFFF here, so this cannot underflow
        data = pack(p, v, kp, kd, t);
    }
    EncodedCommand {
        data,
        clamps,
        nudged,
    }
}

/// Decodes a command frame as the firmware's `unpack_cmd` does.  Every bit
/// pattern of 8 bytes is a valid command; special frames are not commands
/// and should be recognised first ([`super::decode_request`]).
pub fn decode_command(data: &[u8], r: &MotorRanges) -> Result<Command, DecodeError> {
    let d: &[u8; 8] = data.try_into().map_err(|_| DecodeError::WrongDlc {
        frame: "command",
        got: data.len(),
        expected: "8",
    })?;
    let b = |i: usize| u32::from(d[i]);
    let p = (b(0) << 8) | b(1);
    let v = (b(2) << 4) | (b(3) >> 4);
    let kp = ((b(3) & 0xF) << 8) | b(4);
    let kd = (b(5) << 4) | (b(6) >> 4);
    let t = ((b(6) & 0xF) << 8) | b(7);
    Ok(Command {
        p: uint_to_float(p, r.p.min, r.p.max, P_BITS),
        v: uint_to_float(v, r.v.min, r.v.max, V_BITS),
        kp: uint_to_float(kp, r.kp.min, r.kp.max, KP_BITS),
        kd: uint_to_float(kd, r.kd.min, r.kd.max, KD_BITS),
        t: uint_to_float(t, r.t.min, r.t.max, T_BITS),
    })
}
