//! The joint drivers: what an MIT driver does between two commands.
//!
//! The set-point (position, velocity, gains, feedforward torque) changes
//! when a command arrives, at 100 Hz; the PD law is evaluated at every
//! physics step on the current joint state, then saturated at the joint's
//! effort limit.  Holding one torque for the whole 10 ms instead is
//! unstable on this robot's light feet at useful gains (the ankle's
//! `kd * 10 ms / I` is above 2), which is why the law lives here and not in
//! the 100 Hz loop.

use serde::{Deserialize, Serialize};

/// One driver command, joint side (rad, rad/s, N m/rad, N m s/rad, N m).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct SetPoint {
    pub q: f64,
    pub v: f64,
    pub kp: f64,
    pub kd: f64,
    pub tau: f64,
}

impl SetPoint {
    /// Holding position `q` at rest with the given gains, no feedforward.
    pub fn hold(q: f64, kp: f64, kd: f64) -> Self {
        Self {
            q,
            v: 0.0,
            kp,
            kd,
            tau: 0.0,
        }
    }

    /// The driver's torque at joint state (`q`, `v`), saturated at
    /// `limit`; a NaN (a bad command) gives no torque, as the firmware's
    /// safe default.
    pub fn torque(&self, q: f64, v: f64, limit: f64) -> f64 {
        let t = self.kp * (self.q - q) + self.kd * (self.v - v) + self.tau;
        if t.is_nan() {
            0.0
        } else {
            let lim = limit.abs();
            t.clamp(-lim, lim)
        }
    }
}

/// What drives one joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drive {
    /// The simulated driver's PD law with this set-point.
    Pd(SetPoint),
    /// A torque computed elsewhere (an external driver model, e.g.
    /// canbus's simulated MIT drivers), applied as given up to the limit.
    Torque(f64),
}

impl Drive {
    pub fn torque(&self, q: f64, v: f64, limit: f64) -> f64 {
        match self {
            Self::Pd(s) => s.torque(q, v, limit),
            Self::Torque(t) if t.is_nan() => 0.0,
            Self::Torque(t) => t.clamp(-limit.abs(), limit.abs()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pd_law_saturates_and_rejects_nan() {
        let s = SetPoint {
            q: 1.0,
            v: 0.0,
            kp: 100.0,
            kd: 2.0,
            tau: 0.5,
        };
        assert!((s.torque(0.99, 0.1, 13.0) - (1.0 - 0.2 + 0.5)).abs() < 1e-12);
        assert_eq!(s.torque(0.0, 0.0, 13.0), 13.0);
        assert_eq!(s.torque(2.0, 0.0, 13.0), -13.0);
        assert_eq!(s.torque(f64::NAN, 0.0, 13.0), 0.0);
        assert_eq!(Drive::Torque(50.0).torque(0.0, 0.0, 38.7), 38.7);
        assert_eq!(Drive::Torque(f64::NAN).torque(0.0, 0.0, 38.7), 0.0);
    }
}
