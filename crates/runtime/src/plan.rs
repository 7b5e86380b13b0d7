//! The trajectory laid onto the bus map: one track per driver, in bus-map
//! order, so the real-time loop indexes arrays and never looks a name up.
//! Joints the trajectory leaves out (and `--hold` allows) are held at zero.

use canbus::BusMap;
use thiserror::Error;

use crate::trajectory::TrajectoryFile;

/// The trajectory's joints and the bus map's do not match.
#[derive(Debug, Error, PartialEq)]
#[error("{}", describe(.0))]
pub struct NameMismatch(pub Mismatch);

#[derive(Debug, PartialEq, Default)]
pub struct Mismatch {
    pub trajectory: String,
    pub config: String,
    /// In the trajectory, not on the bus map.
    pub only_in_trajectory: Vec<String>,
    /// On the bus map, not in the trajectory, and not allowed to be held.
    pub only_on_bus: Vec<String>,
    /// Named by `--hold`, but not on the bus map.
    pub unknown_hold: Vec<String>,
}

fn describe(m: &Mismatch) -> String {
    let mut parts = vec![format!(
        "the joint names of {} and {} differ",
        m.trajectory, m.config
    )];
    if !m.only_in_trajectory.is_empty() {
        parts.push(format!(
            "in the trajectory but not on the bus map: {}",
            m.only_in_trajectory.join(", ")
        ));
    }
    if !m.only_on_bus.is_empty() {
        parts.push(format!(
            "on the bus map but not in the trajectory (nor held at zero by --hold): {}",
            m.only_on_bus.join(", ")
        ));
    }
    if !m.unknown_hold.is_empty() {
        parts.push(format!(
            "--hold names joints that are not on the bus map: {}",
            m.unknown_hold.join(", ")
        ));
    }
    parts.join("; ")
}

/// Where one driver's targets come from.
#[derive(Debug, Clone, PartialEq)]
enum Track {
    /// Columns q, v, tau of the trajectory, f32 as the protocol carries.
    Planned {
        q: Vec<f32>,
        v: Vec<f32>,
        tau: Vec<f32>,
    },
    /// Held at zero.
    Held,
}

/// A planned sample for one joint, joint side.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    pub q: f32,
    pub v: f32,
    pub tau: f32,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    tracks: Vec<Track>,
    cycle_len: usize,
    base_x: Option<Vec<f64>>,
    stride: Option<f64>,
}

impl Plan {
    /// Matches names; `hold` lists the joints that may be missing from the
    /// trajectory.  `file.path` and `config` only name the files in errors.
    pub fn new(
        map: &BusMap,
        file: &TrajectoryFile,
        hold: &[String],
        config: &str,
    ) -> Result<Self, NameMismatch> {
        let traj = &file.cycle;
        let mut m = Mismatch {
            trajectory: file.path.display().to_string(),
            config: config.to_string(),
            ..Mismatch::default()
        };
        for j in &traj.joints {
            if map.joint(&j.name).is_none() {
                m.only_in_trajectory.push(j.name.clone());
            }
        }
        for h in hold {
            if map.joint(h).is_none() {
                m.unknown_hold.push(h.clone());
            }
        }
        let f32s = |x: &[f64]| x.iter().map(|&x| x as f32).collect::<Vec<f32>>();
        let mut tracks = Vec::with_capacity(map.joints.len());
        for j in &map.joints {
            match traj.joint(&j.name) {
                Some(t) => tracks.push(Track::Planned {
                    q: f32s(&t.q),
                    v: f32s(&t.v),
                    tau: f32s(&t.tau),
                }),
                None if hold.contains(&j.name) => tracks.push(Track::Held),
                None => m.only_on_bus.push(j.name.clone()),
            }
        }
        if !(m.only_in_trajectory.is_empty()
            && m.only_on_bus.is_empty()
            && m.unknown_hold.is_empty())
        {
            return Err(NameMismatch(m));
        }
        Ok(Self {
            tracks,
            cycle_len: traj.cycle_len(),
            base_x: traj.base_column("base_x").map(<[f64]>::to_vec),
            stride: traj.stride(),
        })
    }

    pub fn joints(&self) -> usize {
        self.tracks.len()
    }

    pub fn cycle_len(&self) -> usize {
        self.cycle_len
    }

    pub fn is_held(&self, joint: usize) -> bool {
        self.tracks[joint] == Track::Held
    }

    /// Joint `joint` at stream sample `s` (any cycle).
    pub fn sample(&self, joint: usize, s: u64) -> Sample {
        let row = (s % self.cycle_len as u64) as usize;
        match &self.tracks[joint] {
            Track::Planned { q, v, tau } => Sample {
                q: q[row],
                v: v[row],
                tau: tau[row],
            },
            Track::Held => Sample::default(),
        }
    }

    /// The base's forward position at stream sample `s`, cycles advanced.
    pub fn base_x(&self, s: u64) -> Option<f32> {
        let (x, stride) = (self.base_x.as_ref()?, self.stride?);
        let n = self.cycle_len as u64;
        Some((x[(s % n) as usize] + (s / n) as f64 * stride) as f32)
    }

    pub fn stride(&self) -> Option<f64> {
        self.stride
    }

    /// Human-readable warnings: planned values that the limits of the bus
    /// map will clamp.
    pub fn warnings(&self, map: &BusMap) -> Vec<String> {
        let mut out = Vec::new();
        for (j, t) in map.joints.iter().zip(&self.tracks) {
            let Track::Planned { q, tau, .. } = t else {
                continue;
            };
            let (lo, hi) = minmax(q);
            if lo < j.limits.min || hi > j.limits.max {
                out.push(format!(
                    "{}: planned positions [{lo:.3}, {hi:.3}] rad leave the joint range \
                     [{:.3}, {:.3}]; they will be clamped",
                    j.name, j.limits.min, j.limits.max
                ));
            }
            let (lo, hi) = minmax(tau);
            let peak = lo.abs().max(hi.abs());
            if peak > j.rated_torque {
                out.push(format!(
                    "{}: planned torque reaches {peak:.2} N m, above the rated {:.2} N m; \
                     it will be clamped",
                    j.name, j.rated_torque
                ));
            }
        }
        out
    }
}

fn minmax(x: &[f32]) -> (f32, f32) {
    x.iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    const MAP: &str = include_str!("../../../models/can.toml");

    fn traj(joints: &[&str]) -> TrajectoryFile {
        let mut head = vec!["t".to_string(), "base_x".into()];
        for j in joints {
            head.extend([format!("{j}_q"), format!("{j}_v"), format!("{j}_tau")]);
        }
        let row = |t: f64| {
            let mut r = vec![format!("{t}"), format!("{}", t * 0.25)];
            r.extend(
                joints
                    .iter()
                    .flat_map(|_| ["0.1", "0", "1"].map(String::from)),
            );
            r.join(",")
        };
        let text = format!("{}\n{}\n{}\n", head.join(","), row(0.0), row(0.01));
        TrajectoryFile::parse(&text, Path::new("traj.csv")).unwrap()
    }

    fn map() -> BusMap {
        BusMap::parse(MAP, Path::new("can.toml")).unwrap()
    }

    const PLANAR: [&str; 6] = [
        "left_hip_pitch",
        "left_knee",
        "left_ankle",
        "right_hip_pitch",
        "right_knee",
        "right_ankle",
    ];

    #[test]
    fn planar_gait_holds_roll_and_yaw_at_zero() {
        let hold: Vec<String> = crate::config::DEFAULT_HOLD
            .split(',')
            .map(String::from)
            .collect();
        let p = Plan::new(&map(), &traj(&PLANAR), &hold, "can.toml").unwrap();
        let m = map();
        let knee = m.joints.iter().position(|j| j.name == "left_knee").unwrap();
        let roll = m
            .joints
            .iter()
            .position(|j| j.name == "left_hip_roll")
            .unwrap();
        assert_eq!(p.sample(knee, 3).q, 0.1);
        assert_eq!(p.sample(roll, 3), Sample::default());
        assert!(p.is_held(roll) && !p.is_held(knee));
        // Two open rows: the stride extrapolates to 2 steps of 2.5 mm.
        assert!((p.base_x(2).unwrap() - 0.005).abs() < 1e-6);
    }

    #[test]
    fn mismatched_names_are_all_named() {
        let mut names = PLANAR.to_vec();
        names[1] = "left_kne";
        let e = Plan::new(&map(), &traj(&names), &["left_hip_yawn".into()], "can.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("not on the bus map: left_kne"), "{e}");
        assert!(
            e.contains("left_hip_roll, left_hip_yaw, left_knee, right_hip_roll"),
            "{e}"
        );
        assert!(e.contains("--hold names joints that are not on the bus map: left_hip_yawn"));
    }
}
