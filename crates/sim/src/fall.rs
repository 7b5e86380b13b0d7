//! Fall detection: the base too low or pitched too far, or a link other
//! than the feet pushed by the ground (a knee or the base on the floor is
//! a fall even while the base is still high).

use crate::config::FallConfig;
use crate::error::{Result, SimError};
use crate::robot::SimRobot;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Why a run counts as a fall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FallReason {
    BaseTooLow {
        base_z: f64,
        min: f64,
    },
    Pitch {
        pitch: f64,
        max: f64,
    },
    LinkContact {
        link: String,
    },
    /// The physics produced a non-finite state.
    Diverged,
}

impl fmt::Display for FallReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BaseTooLow { base_z, min } => {
                write!(f, "base height {base_z:.3} m below {min:.3} m")
            }
            Self::Pitch { pitch, max } => {
                write!(f, "base pitch {pitch:.3} rad beyond +/-{max:.3} rad")
            }
            Self::LinkContact { link } => write!(f, "link {link} touched the ground"),
            Self::Diverged => write!(f, "the physics diverged"),
        }
    }
}

/// The first fall of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fall {
    pub time_s: f64,
    pub reason: FallReason,
    /// [`reason`](Self::reason) in words, for people reading summary.json.
    pub description: String,
}

impl Fall {
    pub fn new(time_s: f64, reason: FallReason) -> Self {
        Self {
            time_s,
            description: reason.to_string(),
            reason,
        }
    }
}

/// Checks a robot against the thresholds; built once per run so that the
/// allowed links are looked up once.
pub struct FallDetector {
    config: FallConfig,
    /// For each collision link of the robot: may it touch the ground?
    allowed: Vec<bool>,
}

impl FallDetector {
    pub fn new(config: &FallConfig, robot: &SimRobot) -> Result<Self> {
        let names = robot.link_names();
        for a in &config.allowed_contacts {
            if !names.contains(&a.as_str()) {
                return Err(SimError::ConfigInvalid(format!(
                    "fall.allowed_contacts: the robot has no link `{a}` with collision geometry \
                     (links: {})",
                    names.join(", ")
                )));
            }
        }
        Ok(Self {
            allowed: names
                .iter()
                .map(|n| config.allowed_contacts.iter().any(|a| a == n))
                .collect(),
            config: config.clone(),
        })
    }

    /// The reason the robot counts as fallen now, if it does.
    pub fn check(&self, robot: &SimRobot) -> Option<FallReason> {
        if let Some(b) = robot.base() {
            if b.z < self.config.min_base_height {
                return Some(FallReason::BaseTooLow {
                    base_z: b.z,
                    min: self.config.min_base_height,
                });
            }
            if b.pitch.abs() > self.config.max_pitch {
                return Some(FallReason::Pitch {
                    pitch: b.pitch,
                    max: self.config.max_pitch,
                });
            }
        }
        let names = robot.link_names();
        (0..names.len())
            .find(|&l| !self.allowed.get(l).copied().unwrap_or(false) && robot.touches(l))
            .map(|l| FallReason::LinkContact {
                link: names[l].to_string(),
            })
    }
}
