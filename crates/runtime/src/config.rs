//! The run's settings: everything about a run that is not the bus map
//! (`models/can.toml`, owned by crates/canbus) or the trajectory.  Times are
//! given in seconds and turned into whole loop periods here, once, so the
//! real-time code only counts periods.

use serde::Serialize;
use thiserror::Error;

use crate::trajectory::SAMPLE_PERIOD;

/// The loop period, ns: the trajectory's sample period.
pub const PERIOD_NS: u64 = 10_000_000;

/// Joints held at zero when the trajectory does not drive them: the planar
/// gait leaves out hip roll and yaw (paper section 5.3, "non-main joints").
pub const DEFAULT_HOLD: &str = "left_hip_roll,left_hip_yaw,right_hip_roll,right_hip_yaw";

#[derive(Debug, Error)]
#[error("--{option}: {reason}")]
pub struct SettingsError {
    pub option: &'static str,
    pub reason: String,
}

/// Where the robot is put before the gains are ramped down at the end.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum StandPose {
    /// Every joint at zero: legs straight, the URDF's zero pose.
    Zero,
    /// The trajectory's first pose (the planner's standing-like initial
    /// state); held joints at zero.
    First,
}

/// Settings of one run, as given (seconds, joint-side units).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Settings {
    /// Gait cycles to stream.
    pub cycles: u32,
    /// Time to move from the measured pose to the first trajectory pose,
    /// and from the last one to the standing pose, s.
    pub move_time: f64,
    /// Time to ramp the gains up at the start and down at the end, s.
    pub ramp_time: f64,
    /// A driver that has not answered for this many periods is a fault.
    pub watchdog_periods: u32,
    /// Feedback this far outside the joint range is a fault, rad.
    pub range_margin: f32,
    /// The damping gain of the safe state (kp = 0), N m s/rad at the joint.
    pub damping_kd: f32,
    /// After a fault, damping lasts this long before exiting motor mode, s.
    pub fault_damping_time: f64,
    /// Every driver must have answered within this time at the start, s.
    pub startup_timeout: f64,
    /// Periods an enter or exit frame is repeated to a driver that does not
    /// confirm it.
    pub confirm_periods: u32,
    /// Joints the trajectory may leave out; they are held at zero.
    pub hold: Vec<String>,
    pub stand: StandPose,
    /// Slow time: the run's clock runs this many times slower than wall
    /// time (1: real time; more only on a virtual bus, see
    /// `crate::clock`).
    pub slow_time: u32,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            cycles: 10,
            move_time: 2.0,
            ramp_time: 1.0,
            watchdog_periods: 5,
            range_margin: 0.1,
            damping_kd: 0.5,
            fault_damping_time: 0.2,
            startup_timeout: 1.0,
            confirm_periods: 5,
            hold: DEFAULT_HOLD.split(',').map(String::from).collect(),
            stand: StandPose::Zero,
            slow_time: 1,
        }
    }
}

/// The settings in loop periods.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Periods {
    pub probe: u32,
    pub ramp: u32,
    pub moving: u32,
    pub damping: u32,
    pub confirm: u32,
    pub watchdog: u32,
}

impl Settings {
    pub fn validate(&self) -> Result<(), SettingsError> {
        let bad = |option, reason: &str| {
            Err(SettingsError {
                option,
                reason: reason.to_string(),
            })
        };
        let secs = [
            ("move-time", self.move_time, 0.0),
            ("ramp-time", self.ramp_time, 0.0),
            ("fault-damping-time", self.fault_damping_time, 0.0),
            ("startup-timeout", self.startup_timeout, SAMPLE_PERIOD),
        ];
        for (option, x, min) in secs {
            if !(x.is_finite() && x >= min && x <= 600.0) {
                return bad(option, &format!("{x} s: must be {min} to 600 s"));
            }
        }
        if self.cycles == 0 {
            return bad("cycles", "must be at least 1");
        }
        if self.watchdog_periods == 0 {
            return bad("watchdog-periods", "must be at least 1");
        }
        if !(1..=1000).contains(&self.slow_time) {
            return bad("slow-time", "must be 1 to 1000");
        }
        if self.confirm_periods == 0 {
            return bad("confirm-periods", "must be at least 1");
        }
        if !(self.range_margin.is_finite() && self.range_margin >= 0.0) {
            return bad("range-margin", "must be 0 or more");
        }
        if !(self.damping_kd.is_finite() && self.damping_kd >= 0.0) {
            return bad("damping-kd", "must be 0 or more");
        }
        Ok(())
    }

    pub fn periods(&self) -> Periods {
        let n = |s: f64| (s / SAMPLE_PERIOD).round() as u32;
        Periods {
            probe: n(self.startup_timeout).max(1),
            ramp: n(self.ramp_time),
            moving: n(self.move_time),
            damping: n(self.fault_damping_time),
            confirm: self.confirm_periods,
            watchdog: self.watchdog_periods,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_count_periods() {
        let s = Settings::default();
        s.validate().unwrap();
        let p = s.periods();
        assert_eq!((p.ramp, p.moving, p.damping, p.probe), (100, 200, 20, 100));
    }

    #[test]
    fn bad_settings_name_the_option() {
        let s = Settings {
            move_time: f64::NAN,
            ..Settings::default()
        };
        assert!(
            s.validate()
                .unwrap_err()
                .to_string()
                .starts_with("--move-time")
        );
        let s = Settings {
            cycles: 0,
            ..Settings::default()
        };
        assert!(
            s.validate()
                .unwrap_err()
                .to_string()
                .starts_with("--cycles")
        );
    }
}
