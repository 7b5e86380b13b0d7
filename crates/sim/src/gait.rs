//! Footfalls: when each foot lands and lifts, where it lands, and the step
//! lengths and support durations that follow.
//!
//! A foot's contact state is the ground's force on it, debounced: a change
//! counts once it has lasted [`ContactConfig::debounce`], and is dated to
//! when it began.  An impact that bounces for a few milliseconds is one
//! touchdown.
//!
//! Step length at a touchdown is the landing foot's ankle `x` minus the
//! other foot's ankle `x` at that moment: the distance between the feet at
//! the start of double support, the quantity the paper's Figures 9 and 10
//! mark with white rectangles.

use crate::config::ContactConfig;
use crate::error::Result;
use crate::robot::SimRobot;
use serde::Serialize;

/// The legs, as every crate names them (gaitlog's).
pub use gaitlog::Side;

/// A foot landing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Touchdown {
    pub foot: Side,
    pub time_s: f64,
    /// The landing foot's ankle x, m.
    pub x_m: f64,
    /// Landing ankle x minus the other ankle's x, m.
    pub step_length_m: f64,
}

/// A foot's time on the ground, from touchdown to lift-off.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stance {
    pub foot: Side,
    pub start_s: f64,
    /// `None`: still on the ground when the run ended.
    pub end_s: Option<f64>,
    /// False for a stance that began at the start of the run (its
    /// duration is not a whole support phase).
    pub complete: bool,
}

struct Foot {
    link: usize,
    ankle: String,
    /// `None` until the first physics step has told.
    on_ground: Option<bool>,
    /// Since when the raw contact disagrees with `on_ground`.
    change_since: Option<f64>,
}

pub struct FootTracker {
    feet: [Foot; 2],
    debounce: f64,
    pub touchdowns: Vec<Touchdown>,
    pub stances: Vec<Stance>,
}

impl FootTracker {
    /// Tracks the links `left_foot` and `right_foot` (their frames are the
    /// ankles).  Contact forces only exist after a physics step, so the
    /// state after the first step is the initial one: a foot on the ground
    /// then starts an incomplete stance, not a touchdown.
    pub fn new(robot: &SimRobot, config: &ContactConfig) -> Result<Self> {
        let names = robot.link_names();
        let foot = |side: Side| -> Result<Foot> {
            let name = format!("{}foot", side.prefix());
            let link = names.iter().position(|n| *n == name).ok_or_else(|| {
                crate::SimError::UnknownFrame(format!("{name} (a link with collision geometry)"))
            })?;
            Ok(Foot {
                link,
                ankle: name,
                on_ground: None,
                change_since: None,
            })
        };
        Ok(Self {
            feet: [foot(Side::Left)?, foot(Side::Right)?],
            debounce: config.debounce,
            touchdowns: Vec::new(),
            stances: Vec::new(),
        })
    }

    /// Whether each foot is on the ground (debounced), left then right.
    pub fn on_ground(&self) -> [bool; 2] {
        [
            self.feet[0].on_ground.unwrap_or(false),
            self.feet[1].on_ground.unwrap_or(false),
        ]
    }

    /// Updates with the robot's state after a physics step.
    pub fn update(&mut self, robot: &SimRobot) -> Result<()> {
        let t = robot.time();
        for side in Side::BOTH {
            let foot = &mut self.feet[side.index()];
            let raw = robot.touches(foot.link);
            let Some(on_ground) = foot.on_ground else {
                foot.on_ground = Some(raw);
                if raw {
                    self.stances.push(Stance {
                        foot: side,
                        start_s: t - robot.step_size(),
                        end_s: None,
                        complete: false,
                    });
                }
                continue;
            };
            if raw == on_ground {
                foot.change_since = None;
                continue;
            }
            let since = *foot.change_since.get_or_insert(t - robot.step_size());
            if t - since + 1e-12 < self.debounce {
                continue;
            }
            foot.on_ground = Some(raw);
            foot.change_since = None;
            if raw {
                let other = &self.feet[1 - side.index()];
                let x = robot.frame_position(&self.feet[side.index()].ankle)?.x;
                let x_other = robot.frame_position(&other.ankle)?.x;
                self.touchdowns.push(Touchdown {
                    foot: side,
                    time_s: since,
                    x_m: x,
                    step_length_m: x - x_other,
                });
                self.stances.push(Stance {
                    foot: side,
                    start_s: since,
                    end_s: None,
                    complete: true,
                });
            } else if let Some(s) = self
                .stances
                .iter_mut()
                .rev()
                .find(|s| s.foot == side && s.end_s.is_none())
            {
                s.end_s = Some(since);
            }
        }
        Ok(())
    }
}
