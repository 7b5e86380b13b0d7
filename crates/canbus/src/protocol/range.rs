//! Per-motor value ranges and the named presets.
//!
//! The MIT protocol carries no units and no scaling: both ends must agree
//! on P_MAX, V_MAX, KP_MAX, KD_MAX and T_MAX, which are compiled into the
//! driver's firmware.  Getting them wrong silently scales every command, so
//! they are configuration, with presets named by motor *and* firmware
//! version (the same motor model has shipped with different ranges).

use serde::{Deserialize, Serialize};

use crate::error::RangeError;

/// A closed interval `[min, max]` that one protocol field spans.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    pub min: f32,
    pub max: f32,
}

impl Range {
    pub const fn new(min: f32, max: f32) -> Self {
        Self { min, max }
    }

    /// `[-m, m]`, the shape of the position, velocity and torque ranges.
    pub const fn symmetric(m: f32) -> Self {
        Self { min: -m, max: m }
    }

    /// The value of one least-significant bit of a `bits`-wide field.
    pub fn step(&self, bits: u32) -> f32 {
        (self.max - self.min) / ((1u32 << bits) - 1) as f32
    }

    pub fn contains(&self, x: f32) -> bool {
        x >= self.min && x <= self.max
    }

    /// Checks that the range can be encoded at all: finite, and not empty.
    pub fn validate(&self, field: &'static str) -> Result<(), RangeError> {
        if !self.min.is_finite() || !self.max.is_finite() {
            return Err(RangeError::NotFinite { field });
        }
        if self.min >= self.max {
            return Err(RangeError::Empty {
                field,
                min: self.min,
                max: self.max,
            });
        }
        Ok(())
    }
}

/// The five ranges of one driver's firmware.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorRanges {
    /// Position, rad, at the actuator output.
    pub p: Range,
    /// Velocity, rad/s.
    pub v: Range,
    /// Position gain, N m/rad.
    pub kp: Range,
    /// Velocity gain, N m s/rad.
    pub kd: Range,
    /// Torque, N m; the reply's torque uses the same range.
    pub t: Range,
}

impl MotorRanges {
    /// Ben Katz's Mini Cheetah actuator firmware.
    pub const MINI_CHEETAH: Self = Self::common(65.0, 18.0);

    /// The usual shape: P +/-12.5 rad, KP 0-500, KD 0-5, V and T per motor.
    const fn common(v_max: f32, t_max: f32) -> Self {
        Self {
            p: Range::symmetric(12.5),
            v: Range::symmetric(v_max),
            kp: Range::new(0.0, 500.0),
            kd: Range::new(0.0, 5.0),
            t: Range::symmetric(t_max),
        }
    }

    pub fn validate(&self) -> Result<(), RangeError> {
        self.p.validate("p")?;
        self.v.validate("v")?;
        self.kp.validate("kp")?;
        self.kd.validate("kd")?;
        self.t.validate("t")?;
        // Gains below zero would make the firmware's PD law push away from
        // the target; no firmware does it and we refuse to encode it.
        if self.kp.min < 0.0 || self.kd.min < 0.0 {
            return Err(RangeError::NegativeGain);
        }
        Ok(())
    }
}

/// A named set of ranges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Preset {
    pub name: &'static str,
    pub ranges: MotorRanges,
    /// Reply length the firmware sends: 6, or 8 with temperature and error.
    pub reply_len: usize,
    /// Where the numbers come from, shown by `mit-sim --list-presets`.
    pub note: &'static str,
}

/// The known presets.  The AK numbers are those CubeMars publishes for the
/// MIT mode of its current driver firmware; T-Motor's 1.x firmware used a
/// +/-95.5 rad position range, which is kept for AK80-6 because it is the
/// only common range wide enough behind an external reduction.  Check the
/// manual of *your* firmware: a mismatch scales every value.
pub const PRESETS: &[Preset] = &[
    Preset {
        name: "mini-cheetah",
        ranges: MotorRanges::MINI_CHEETAH,
        reply_len: 6,
        note: "Mini Cheetah actuator, Ben Katz's motor-controller firmware",
    },
    Preset {
        name: "AK80-9-v2",
        ranges: MotorRanges::common(50.0, 18.0),
        reply_len: 8,
        note: "CubeMars AK80-9, MIT mode of the 2.x firmware",
    },
    Preset {
        name: "AK80-6-v2",
        ranges: MotorRanges::common(76.0, 12.0),
        reply_len: 8,
        note: "CubeMars AK80-6, MIT mode of the 2.x firmware",
    },
    Preset {
        name: "AK80-6-v1.0",
        ranges: MotorRanges {
            p: Range::symmetric(95.5),
            v: Range::symmetric(45.0),
            kp: Range::new(0.0, 500.0),
            kd: Range::new(0.0, 5.0),
            t: Range::symmetric(18.0),
        },
        reply_len: 6,
        note: "T-Motor AK80-6, 1.0 firmware (wide position range)",
    },
    Preset {
        name: "AK70-10-v2",
        ranges: MotorRanges::common(50.0, 25.0),
        reply_len: 8,
        note: "CubeMars AK70-10, MIT mode of the 2.x firmware",
    },
    Preset {
        name: "AK60-6-v2",
        ranges: MotorRanges::common(45.0, 15.0),
        reply_len: 8,
        note: "CubeMars AK60-6, MIT mode of the 2.x firmware",
    },
    Preset {
        name: "AK10-9-v2",
        ranges: MotorRanges::common(50.0, 65.0),
        reply_len: 8,
        note: "CubeMars AK10-9 V2.0, MIT mode of the 2.x firmware",
    },
    Preset {
        name: "AK80-64-v2",
        ranges: MotorRanges::common(8.0, 144.0),
        reply_len: 8,
        note: "CubeMars AK80-64, MIT mode of the 2.x firmware",
    },
];

/// Looks a preset up by its exact name.
pub fn preset(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_valid_and_unique() {
        for (i, p) in PRESETS.iter().enumerate() {
            p.ranges.validate().unwrap();
            assert!(PRESETS[..i].iter().all(|q| q.name != p.name), "{}", p.name);
        }
        assert_eq!(preset("mini-cheetah").unwrap().ranges.v.max, 65.0);
        assert!(preset("AK80-9").is_none());
    }

    #[test]
    fn bad_ranges_are_refused() {
        let mut r = MotorRanges::MINI_CHEETAH;
        r.v = Range::new(1.0, 1.0);
        assert!(matches!(
            r.validate(),
            Err(RangeError::Empty { field: "v", .. })
        ));
        r.v = Range::new(f32::NAN, 1.0);
        assert!(matches!(
            r.validate(),
            Err(RangeError::NotFinite { field: "v" })
        ));
        let mut r = MotorRanges::MINI_CHEETAH;
        r.kd = Range::new(-1.0, 1.0);
        assert_eq!(r.validate(), Err(RangeError::NegativeGain));
    }
}
