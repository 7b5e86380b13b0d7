//! The contact modes of a gait and what follows from them: which foot
//! supports when (as intervals of the cycle, which may wrap through its
//! end), what changes at each transition, and modes read from the forces
//! where a file arrives without them.

use crate::series::{GaitSeries, TIME_TOLERANCE};

/// A leg.  Joints, links and contact points carry the conventions'
/// `left_` / `right_` prefixes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    Left,
    Right,
}

impl Side {
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    pub fn prefix(self) -> &'static str {
        match self {
            Side::Left => "left_",
            Side::Right => "right_",
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }

    /// 0 for the left leg, 1 for the right: the index of per-leg arrays.
    pub fn index(self) -> usize {
        self as usize
    }

    pub fn other(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// The side a name belongs to, by its prefix.
    pub fn of(name: &str) -> Option<Side> {
        Side::BOTH
            .into_iter()
            .find(|s| name.starts_with(s.prefix()))
    }
}

/// A contact mode of the gait: which feet are on the ground from `start`
/// to `end` (seconds from the cycle's start).
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    pub name: String,
    pub start: f64,
    pub end: f64,
    pub left_contact: bool,
    pub right_contact: bool,
}

impl Mode {
    pub fn contact(&self, side: Side) -> bool {
        match side {
            Side::Left => self.left_contact,
            Side::Right => self.right_contact,
        }
    }
}

/// A stretch of the cycle.  `end < start` wraps through the cycle's end:
/// `[start, period)` then `[0, end)`, as the left support of the
/// three-mode gait (its last mode and its first) does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    pub start: f64,
    pub end: f64,
}

impl Interval {
    pub fn new(start: f64, end: f64) -> Self {
        Self { start, end }
    }

    pub fn wraps(&self) -> bool {
        self.end < self.start
    }

    pub fn duration(&self, period: f64) -> f64 {
        if self.wraps() {
            self.end + period - self.start
        } else {
            self.end - self.start
        }
    }

    /// Time since the interval's start of cycle time `t`, if `t` lies in
    /// it (end excluded).
    pub fn elapsed(&self, t: f64, period: f64) -> Option<f64> {
        let d = if t + TIME_TOLERANCE >= self.start {
            t - self.start
        } else {
            t + period - self.start
        };
        (d >= -TIME_TOLERANCE && d < self.duration(period) - TIME_TOLERANCE).then_some(d.max(0.0))
    }

    /// The rest of the cycle.
    pub fn complement(&self) -> Interval {
        Interval::new(self.end, self.start)
    }
}

impl GaitSeries {
    /// The mode start times after the first: where the contacts change.
    pub fn boundaries(&self) -> Vec<f64> {
        self.modes.iter().skip(1).map(|m| m.start).collect()
    }

    /// The mode at cycle time `t`.
    pub fn mode_at(&self, t: f64) -> Option<usize> {
        self.modes
            .iter()
            .position(|m| t + TIME_TOLERANCE >= m.start && t < m.end - TIME_TOLERANCE)
            .or_else(|| (!self.modes.is_empty()).then(|| self.modes.len() - 1))
    }

    /// When a foot is on the ground, as one interval of the cycle (it may
    /// wrap through the cycle's end); `None` if the modes do not say, or
    /// the foot lands more than once a cycle.
    pub fn support(&self, side: Side) -> Option<Interval> {
        let on: Vec<bool> = self.modes.iter().map(|m| m.contact(side)).collect();
        let n = on.len();
        // Rising edges, cyclically: where a contact run starts.
        let starts: Vec<usize> = (0..n).filter(|&i| on[i] && !on[(i + n - 1) % n]).collect();
        match starts.as_slice() {
            [s] => {
                let end = (1..=n).map(|k| (s + k) % n).find(|&i| !on[i])?;
                Some(Interval::new(self.modes[*s].start, self.modes[end].start))
            }
            [] if n > 0 && on.iter().all(|&c| c) => Some(Interval::new(0.0, self.period)),
            _ => None,
        }
    }

    /// What changes at the start of mode `m`, in words ("right
    /// touch-down, left lift-off"); the first mode follows the last, the
    /// cycle repeating.
    pub fn transition(&self, m: usize) -> String {
        let n = self.modes.len();
        let (Some(prev), Some(next)) = (
            self.modes.get((m + n.max(1) - 1) % n.max(1)),
            self.modes.get(m),
        ) else {
            return String::new();
        };
        let mut parts = Vec::new();
        for (from, to, what) in [(false, true, "touch-down"), (true, false, "lift-off")] {
            for side in Side::BOTH {
                if (prev.contact(side), next.contact(side)) == (from, to) {
                    parts.push(format!("{} {what}", side.name()));
                }
            }
        }
        if parts.is_empty() {
            "no contact change".to_string()
        } else {
            parts.join(", ")
        }
    }

    /// Contact modes from the normal forces: a foot is on the ground where
    /// the sum of its points' `_fz` exceeds `threshold` (N).  For series
    /// that arrive without their modes (a `trajectory.csv` alone).
    pub fn infer_modes(&self, threshold: f64) -> Vec<Mode> {
        let contacts = self.contact_names();
        let load = |side: Side, i: usize| -> f64 {
            contacts
                .iter()
                .filter(|c| Side::of(c) == Some(side))
                .filter_map(|c| self.column(&format!("{c}_fz")))
                .map(|f| f[i])
                .sum()
        };
        let state = |i: usize| {
            (
                load(Side::Left, i) > threshold,
                load(Side::Right, i) > threshold,
            )
        };
        let n = self.cycle_len();
        let mut modes: Vec<Mode> = Vec::new();
        for i in 0..n {
            let (l, r) = state(i);
            match modes.last_mut() {
                Some(m) if (m.left_contact, m.right_contact) == (l, r) => {}
                _ => {
                    if let Some(m) = modes.last_mut() {
                        m.end = self.t()[i] - self.t()[0];
                    }
                    modes.push(Mode {
                        name: format!("mode {}", modes.len()),
                        start: self.t()[i] - self.t()[0],
                        end: self.period,
                        left_contact: l,
                        right_contact: r,
                    });
                }
            }
        }
        modes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gait(contacts: &[(bool, bool)]) -> GaitSeries {
        let t: Vec<f64> = (0..=8).map(|k| k as f64 * 0.1).collect();
        let n = contacts.len() as f64;
        let modes = contacts
            .iter()
            .enumerate()
            .map(|(i, &(l, r))| Mode {
                name: format!("m{i}"),
                start: 0.8 * i as f64 / n,
                end: 0.8 * (i + 1) as f64 / n,
                left_contact: l,
                right_contact: r,
            })
            .collect();
        let x = (t.clone(), vec![("base_x".to_string(), t.clone())]);
        GaitSeries::from_columns(x.0, x.1)
            .unwrap()
            .with_cycle(0.8, 0.8)
            .unwrap()
            .with_modes(modes)
            .unwrap()
    }

    #[test]
    fn the_three_mode_gait_supports_and_transitions() {
        let s = gait(&[(true, false), (false, true), (false, true), (true, false)]);
        let left = s.support(Side::Left).unwrap();
        assert!(left.wraps() && (left.start - 0.6).abs() < 1e-12 && (left.end - 0.2).abs() < 1e-12);
        assert!((left.duration(0.8) - 0.4).abs() < 1e-12);
        assert_eq!(
            left.elapsed(0.1, 0.8).map(|d| (d * 10.0).round()),
            Some(3.0)
        );
        assert_eq!(left.elapsed(0.3, 0.8), None);
        let right = s.support(Side::Right).unwrap();
        assert!((right.start - 0.2).abs() < 1e-12 && (right.end - 0.6).abs() < 1e-12);
        assert_eq!(s.transition(1), "right touch-down, left lift-off");
        assert_eq!(s.transition(2), "no contact change");
        assert_eq!(s.boundaries().len(), 3);
    }

    #[test]
    fn a_foot_that_lands_twice_has_no_single_support() {
        let s = gait(&[(true, true), (false, true), (true, true), (false, true)]);
        assert_eq!(s.support(Side::Left), None);
        assert_eq!(s.support(Side::Right), Some(Interval::new(0.0, 0.8)));
    }

    #[test]
    fn modes_must_tile_the_cycle() {
        let s = gait(&[(true, false)]);
        let gap = vec![Mode {
            name: "late".into(),
            start: 0.1,
            end: 0.8,
            left_contact: true,
            right_contact: false,
        }];
        assert!(s.with_modes(gap).unwrap_err().to_string().contains("late"));
    }
}
