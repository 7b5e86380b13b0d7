//! A plausible planar walking gait made from scratch: the three-mode
//! cycle of the paper (left support, right support, left support), the
//! stance foot flat and still on the ground, the swing foot lifted along
//! a smooth arc, joint angles by the leg's inverse kinematics on the
//! reference biped's dimensions (`models/biped.urdf`).  Tests and
//! demonstrations use it where planning a real gait would take a minute;
//! `asymmetry` makes a limping baseline to compare against.

use std::f64::consts::PI;

use crate::error::SeriesError;
use crate::modes::{Mode, Side};
use crate::series::GaitSeries;
use crate::trajectory::SAMPLE_PERIOD;

/// The reference biped's sagittal dimensions, m: hip pitch axis below the
/// base origin, thigh, shank, ankle to sole.
const HIP_DROP: f64 = 0.10;
const THIGH: f64 = 0.38;
const SHANK: f64 = 0.38;
const SOLE: f64 = 0.06;
const G: f64 = 9.81;

#[derive(Debug, Clone)]
pub struct SyntheticGait {
    /// Cycle duration, s.
    pub period: f64,
    /// Base advance per cycle (two steps), m.
    pub stride: f64,
    /// Mean base height, m.
    pub base_height: f64,
    /// Highest lift of the swing foot's sole, m.
    pub swing_height: f64,
    /// Robot mass carried by the stance foot, kg.
    pub mass: f64,
    /// How far the right foot lands ahead of midway, m (0: symmetric).
    pub asymmetry: f64,
}

impl Default for SyntheticGait {
    /// The paper's gait: 0.72 s, 0.2 m a cycle (1 km/h).
    fn default() -> Self {
        Self {
            period: 0.72,
            stride: 0.2,
            base_height: 0.86,
            swing_height: 0.04,
            mass: 18.5,
            asymmetry: 0.0,
        }
    }
}

/// Joint positions of one leg: hip pitch, knee, ankle.
type Leg = [f64; 3];

struct Pose {
    base: [f64; 3],
    legs: [Leg; 2],
}

impl SyntheticGait {
    /// The cycle at 100 Hz, closing row included, with its three modes.
    pub fn series(&self) -> Result<GaitSeries, SeriesError> {
        let n = (self.period / SAMPLE_PERIOD).round() as usize;
        let t: Vec<f64> = (0..=n).map(|k| k as f64 * SAMPLE_PERIOD).collect();
        let mut columns: Vec<(String, Vec<f64>)> = Vec::new();
        let mut push = |name: String, f: &dyn Fn(f64) -> f64| {
            columns.push((name, t.iter().map(|&t| f(t)).collect()));
        };
        let h = 1e-5;
        let rate = |f: &dyn Fn(f64) -> f64, t: f64| (f(t + h) - f(t - h)) / (2.0 * h);
        for (k, b) in ["base_x", "base_z", "base_pitch"].into_iter().enumerate() {
            push(b.to_string(), &|t| self.pose(t).base[k]);
        }
        for (k, b) in ["base_vx", "base_vz", "base_pitch_rate"]
            .into_iter()
            .enumerate()
        {
            push(b.to_string(), &|t| rate(&|s| self.pose(s).base[k], t));
        }
        for (s, side) in Side::BOTH.into_iter().enumerate() {
            for (k, joint) in ["hip_pitch", "knee", "ankle"].into_iter().enumerate() {
                let name = format!("{}{joint}", side.prefix());
                let q = |t: f64| self.pose(t).legs[s][k];
                push(format!("{name}_q"), &q);
                push(format!("{name}_v"), &|t| rate(&q, t));
                push(format!("{name}_tau"), &|t| self.torque(side, k, t));
            }
        }
        for side in Side::BOTH {
            for (point, share) in [("heel", true), ("toe", false)] {
                let name = format!("{}{point}", side.prefix());
                push(format!("{name}_fx"), &|t| self.force(side, t, share)[0]);
                push(format!("{name}_fz"), &|t| self.force(side, t, share)[1]);
            }
        }
        let p = self.period;
        let mode = |name: &str, start: f64, end: f64, left: bool| Mode {
            name: name.to_string(),
            start,
            end,
            left_contact: left,
            right_contact: !left,
        };
        GaitSeries::from_columns(t, columns)?
            .with_cycle(p, self.stride)?
            .with_modes(vec![
                mode("left_support_0", 0.0, p / 4.0, true),
                mode("right_support", p / 4.0, 3.0 * p / 4.0, false),
                mode("left_support_2", 3.0 * p / 4.0, p, true),
            ])
    }

    /// Where a foot's ankle is at time `t` (any time: the gait repeats,
    /// moving forward a stride a cycle), and its stance progress in [0, 1)
    /// if it is on the ground.  The left foot stands from 3/4 of a cycle
    /// to 1/4 of the next, the right from 1/4 to 3/4.
    fn foot(&self, side: Side, t: f64) -> ([f64; 2], Option<f64>) {
        let p = self.period;
        let (centre, landing) = match side {
            Side::Left => (0.0, 0.0),
            Side::Right => (p / 2.0, self.stride / 2.0 + self.asymmetry),
        };
        // Time since this foot's touch-down, and which step it is on.
        let since = t - (centre - p / 4.0);
        let step = (since / p).floor();
        let local = since - step * p;
        let x0 = landing + step * self.stride;
        if local < p / 2.0 {
            return ([x0, SOLE], Some(local / (p / 2.0)));
        }
        let s = (local - p / 2.0) / (p / 2.0);
        let x = x0 + self.stride * (1.0 - (PI * s).cos()) / 2.0;
        let z = SOLE + self.swing_height * (PI * s).sin().powi(2);
        ([x, z], None)
    }

    fn pose(&self, t: f64) -> Pose {
        let w = 2.0 * PI / self.period;
        let base = [
            self.stride / self.period * t,
            self.base_height + 0.01 * (2.0 * w * t).cos(),
            0.02 * (2.0 * w * t).sin(),
        ];
        let legs = Side::BOTH.map(|side| leg_ik(base, self.foot(side, t).0));
        Pose { base, legs }
    }

    /// Smooth torques of the right size (the paper's peak is 9.8 N m),
    /// the right leg half a cycle behind the left.
    fn torque(&self, side: Side, joint: usize, t: f64) -> f64 {
        let amplitude = [6.0, 8.0, 5.0][joint];
        let lag = if side == Side::Right { PI } else { 0.0 };
        let w = 2.0 * PI / self.period;
        amplitude * (w * t + lag + joint as f64).sin()
    }

    /// (fx, fz) at the heel (`heel`) or toe of a foot: the weight moves
    /// from heel to toe over the stance, the horizontal force (braking,
    /// then pushing, within a 0.1 friction ratio) on the heel row.
    fn force(&self, side: Side, t: f64, heel: bool) -> [f64; 2] {
        let Some(progress) = self.foot(side, t).1 else {
            return [0.0, 0.0];
        };
        let load = self.mass * G;
        let heel_share = 0.7 - 0.4 * progress;
        let fz = if heel { heel_share } else { 1.0 - heel_share } * load;
        let fx = if heel {
            0.1 * load * (2.0 * progress - 1.0)
        } else {
            0.0
        };
        [fx, fz]
    }
}

/// Hip pitch, knee and ankle that put the ankle at `ankle` (x, z) with
/// the foot flat, the knee bending forward; an ankle out of reach is
/// reached for along the same line.
fn leg_ik(base: [f64; 3], ankle: [f64; 2]) -> Leg {
    let pitch = base[2];
    let hip = [
        base[0] - HIP_DROP * pitch.sin(),
        base[1] - HIP_DROP * pitch.cos(),
    ];
    let (dx, dz) = (ankle[0] - hip[0], ankle[1] - hip[1]);
    let reach = (dx * dx + dz * dz).sqrt().min(THIGH + SHANK - 1e-9);
    // A joint angle q about y turns the leg's downward direction to
    // (-sin q, -cos q) in x, z.
    let direction = (-dx).atan2(-dz);
    let cos_half =
        ((reach * reach + THIGH * THIGH - SHANK * SHANK) / (2.0 * reach * THIGH)).clamp(-1.0, 1.0);
    let thigh_off = cos_half.acos();
    let knee = thigh_off
        + ((reach * reach + SHANK * SHANK - THIGH * THIGH) / (2.0 * reach * SHANK))
            .clamp(-1.0, 1.0)
            .acos();
    let thigh = direction - thigh_off;
    [thigh - pitch, knee, -(thigh + knee)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cycle_closes_and_the_modes_cover_it() {
        let s = SyntheticGait::default().series().unwrap();
        assert_eq!(s.len(), 73);
        assert!((s.period - 0.72).abs() < 1e-12);
        assert_eq!(s.modes.len(), 3);
        let q = s.column("left_knee_q").unwrap();
        assert!((q[0] - q[72]).abs() < 1e-9, "periodic");
        assert!(
            q.iter().all(|&k| k > 0.0 && k < 1.1),
            "knee bends forward within its limits"
        );
    }

    #[test]
    fn the_modes_match_the_forces() {
        let s = SyntheticGait::default().series().unwrap();
        let inferred = s.infer_modes(1.0);
        assert_eq!(inferred.len(), 3);
        for (a, b) in inferred.iter().zip(&s.modes) {
            assert_eq!(
                (a.left_contact, a.right_contact),
                (b.left_contact, b.right_contact)
            );
            assert!(
                (a.start - b.start).abs() < 0.011,
                "{} vs {}",
                a.start,
                b.start
            );
        }
    }
}
