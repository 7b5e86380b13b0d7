//! The strict reader of `trajectory.csv` (CONVENTIONS.md) that everything
//! which plays a plan uses, the simulator and the runtime alike: one
//! complete periodic gait cycle at 100 Hz, a header row with `t` first,
//! `base_*` columns, `J_q, J_v, J_tau` per actuated joint, contact forces
//! (`..._fx`, `_fy`, `_fz`) where known.
//!
//! Every check that can fail on a bad file happens while loading, with the
//! line and column at fault, so that neither a simulation nor a robot
//! starts on half a file. [`GaitSeries`](crate::GaitSeries) reads the same
//! files for plots and logs, where any columns and time steps will do.

use crate::series::TIME_TOLERANCE;
use crate::table::{Table, TableFault, read_table};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The conventions' sample period, s: the runtime's loop runs at it.
pub const SAMPLE_PERIOD: f64 = 0.01;
/// The last row closes the cycle (repeats the first one period later) when
/// every joint position is within this of the first row's, rad.
const CLOSED_TOLERANCE: f64 = 1e-4;
/// The conventions' names of the planar base columns, in order.
pub const BASE_COLUMNS: [&str; 6] = [
    "base_x",
    "base_z",
    "base_pitch",
    "base_vx",
    "base_vz",
    "base_pitch_rate",
];
/// A joint column's suffixes, in the order of [`JointTrack`]'s fields.
const JOINT_PARTS: [&str; 3] = ["q", "v", "tau"];

/// What is wrong with a trajectory file; `origin` names the file (or the
/// text's source) in every message.
#[derive(Debug, Error)]
pub enum TrajectoryError {
    #[error("cannot read trajectory {}: {source}", path.display())]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{origin}: empty file, no header row")]
    Empty { origin: String },
    #[error("{origin}: the first column must be `t`, found {found:?}")]
    FirstColumn { origin: String, found: String },
    #[error("{origin}: column {name:?} appears twice")]
    DuplicateColumn { origin: String, name: String },
    #[error(
        "{origin}: column {name:?} is not `t`, a base_ column, a contact force (_fx, _fy, _fz) \
         or a joint's _q, _v or _tau"
    )]
    UnknownColumn { origin: String, name: String },
    #[error("{origin}: joint {joint} has a {joint}_{present} column but no {joint}_{missing}")]
    IncompleteJoint {
        origin: String,
        joint: String,
        present: &'static str,
        missing: &'static str,
    },
    #[error("{origin}: no joint columns (J_q, J_v, J_tau)")]
    NoJoints { origin: String },
    #[error(
        "{origin}:{line}: {found} fields where the header has {expected}: truncated or malformed row"
    )]
    FieldCount {
        origin: String,
        line: usize,
        found: usize,
        expected: usize,
    },
    #[error("{origin}:{line}: column {column}: {value:?} is not a number")]
    NotANumber {
        origin: String,
        line: usize,
        column: String,
        value: String,
    },
    #[error("{origin}:{line}: column {column} is {value}, not a finite number")]
    NotFinite {
        origin: String,
        line: usize,
        column: String,
        value: f64,
    },
    #[error(
        "{origin}: the last line has no line end: the file looks truncated (if it is complete, \
         end it with a newline)"
    )]
    NoFinalNewline { origin: String },
    #[error("{origin}: {rows} samples; a gait cycle needs at least 2")]
    TooShort { origin: String, rows: usize },
    #[error("{origin}: t starts at {t0} s; it must start at 0")]
    Start { origin: String, t0: f64 },
    #[error(
        "{origin}:{line}: time step {dt:.6} s from the previous row; trajectories are played at \
         100 Hz (0.01 s steps)"
    )]
    TimeStep {
        origin: String,
        line: usize,
        dt: f64,
    },
    #[error(
        "{origin}: not periodic: {joint} jumps by {jump:.4} rad from the last sample back to the \
         first (its largest step within the cycle is {max_step:.4} rad)"
    )]
    NotPeriodic {
        origin: String,
        joint: String,
        jump: f64,
        max_step: f64,
    },
}

/// One joint's columns, sample by sample.
#[derive(Debug, Clone, PartialEq)]
pub struct JointTrack {
    pub name: String,
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub tau: Vec<f64>,
}

/// A validated gait cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Sample times, s (0, 0.01, ...).
    pub t: Vec<f64>,
    /// The `base_*` columns, in file order.
    pub base: Vec<(String, Vec<f64>)>,
    pub joints: Vec<JointTrack>,
    /// The contact-force columns, in file order (not used for control;
    /// kept for the logs).
    pub contacts: Vec<(String, Vec<f64>)>,
    /// The last row repeats the first one period later, so it is not
    /// played twice when the cycle repeats.
    pub closed: bool,
}

impl Trajectory {
    /// Reads and validates a file.
    pub fn load(path: &Path) -> Result<Self, TrajectoryError> {
        let text = std::fs::read_to_string(path).map_err(|source| TrajectoryError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, &path.display().to_string())
    }

    /// Parses and validates CSV text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Self, TrajectoryError> {
        let o = || origin.to_string();
        let (layout, table) = read_table(
            text,
            |names| Layout::new(names, origin),
            |fault| match fault {
                TableFault::Empty => TrajectoryError::Empty { origin: o() },
                TableFault::FieldCount {
                    line,
                    found,
                    expected,
                } => TrajectoryError::FieldCount {
                    origin: o(),
                    line,
                    found,
                    expected,
                },
                TableFault::NotANumber {
                    line,
                    column,
                    value,
                } => TrajectoryError::NotANumber {
                    origin: o(),
                    line,
                    column,
                    value,
                },
                TableFault::NotFinite {
                    line,
                    column,
                    value,
                } => TrajectoryError::NotFinite {
                    origin: o(),
                    line,
                    column,
                    value,
                },
            },
        )?;
        let Table {
            names: columns,
            columns: mut data,
            ..
        } = table;
        // Writers end every line; a file cut inside its last number would
        // otherwise still parse.
        if !text.ends_with('\n') {
            return Err(TrajectoryError::NoFinalNewline { origin: o() });
        }
        let rows = data[0].len();
        if rows < 2 {
            return Err(TrajectoryError::TooShort { origin: o(), rows });
        }
        check_time(&data[0], origin)?;
        // Every column belongs to one field (the layout checked that), so
        // each is moved out once.
        let mut take = |c: usize| std::mem::take(&mut data[c]);
        let joints: Vec<JointTrack> = layout
            .joints
            .iter()
            .map(|(name, [q, v, tau])| JointTrack {
                name: name.clone(),
                q: take(*q),
                v: take(*v),
                tau: take(*tau),
            })
            .collect();
        let mut named = |cs: &[usize]| -> Vec<(String, Vec<f64>)> {
            cs.iter().map(|&c| (columns[c].clone(), take(c))).collect()
        };
        let base = named(&layout.base);
        let contacts = named(&layout.contacts);
        let closed = joints
            .iter()
            .all(|j| (j.q[rows - 1] - j.q[0]).abs() <= CLOSED_TOLERANCE);
        if !closed {
            check_periodic(&joints, origin)?;
        }
        Ok(Self {
            t: take(0),
            base,
            joints,
            contacts,
            closed,
        })
    }

    /// Rows in the file.
    pub fn rows(&self) -> usize {
        self.t.len()
    }

    /// Samples played per cycle when the cycle repeats.
    pub fn cycle_len(&self) -> usize {
        self.rows().saturating_sub(usize::from(self.closed))
    }

    /// Duration of one cycle, s.
    pub fn cycle_time(&self) -> f64 {
        self.cycle_len() as f64 * SAMPLE_PERIOD
    }

    pub fn joint(&self, name: &str) -> Option<&JointTrack> {
        self.joints.iter().find(|j| j.name == name)
    }

    pub fn base_column(&self, name: &str) -> Option<&[f64]> {
        self.base
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }

    /// How far the base advances in one cycle, m (the next cycle starts
    /// where this one ends).  An open cycle's last step back to the start
    /// is extrapolated at the cycle's mean speed.
    pub fn stride(&self) -> Option<f64> {
        let x = self.base_column("base_x")?;
        let n = x.len();
        if n < 2 {
            return None;
        }
        let span = x[n - 1] - x[0];
        Some(if self.closed {
            span
        } else {
            span * n as f64 / (n - 1) as f64
        })
    }

    /// The row played at stream sample `k` (cycles repeat) and its cycle.
    pub fn row_of(&self, k: usize) -> (usize, usize) {
        let n = self.cycle_len().max(1);
        (k % n, k / n)
    }
}

/// Which column is what.
struct Layout {
    /// Joint name and its q, v, tau columns, in order of first mention.
    joints: Vec<(String, [usize; 3])>,
    base: Vec<usize>,
    contacts: Vec<usize>,
}

impl Layout {
    fn new(columns: &[String], origin: &str) -> Result<Self, TrajectoryError> {
        let o = || origin.to_string();
        if columns[0] != "t" {
            return Err(TrajectoryError::FirstColumn {
                origin: o(),
                found: columns[0].clone(),
            });
        }
        for (i, c) in columns.iter().enumerate() {
            if columns[..i].contains(c) {
                return Err(TrajectoryError::DuplicateColumn {
                    origin: o(),
                    name: c.clone(),
                });
            }
        }
        let mut joints: Vec<(String, [Option<usize>; 3])> = Vec::new();
        let (mut base, mut contacts) = (Vec::new(), Vec::new());
        for (i, c) in columns.iter().enumerate().skip(1) {
            if c.starts_with("base_") {
                base.push(i);
                continue;
            }
            if ["_fx", "_fy", "_fz"].iter().any(|s| c.ends_with(s)) {
                contacts.push(i);
                continue;
            }
            let found = JOINT_PARTS.iter().enumerate().find_map(|(k, part)| {
                c.strip_suffix(part)
                    .and_then(|rest| rest.strip_suffix('_'))
                    .filter(|name| !name.is_empty())
                    .map(|name| (k, name))
            });
            let Some((part, name)) = found else {
                return Err(TrajectoryError::UnknownColumn {
                    origin: o(),
                    name: c.clone(),
                });
            };
            match joints.iter_mut().find(|(n, _)| n == name) {
                Some((_, cols)) => cols[part] = Some(i),
                None => {
                    let mut cols = [None; 3];
                    cols[part] = Some(i);
                    joints.push((name.to_string(), cols));
                }
            }
        }
        if joints.is_empty() {
            return Err(TrajectoryError::NoJoints { origin: o() });
        }
        let joints = joints
            .into_iter()
            .map(|(name, cols)| match cols {
                [Some(q), Some(v), Some(t)] => Ok((name, [q, v, t])),
                _ => {
                    let part = |present: bool| {
                        JOINT_PARTS[cols
                            .iter()
                            .position(|c| c.is_some() == present)
                            .unwrap_or(0)]
                    };
                    Err(TrajectoryError::IncompleteJoint {
                        origin: o(),
                        present: part(true),
                        missing: part(false),
                        joint: name,
                    })
                }
            })
            .collect::<Result<_, _>>()?;
        Ok(Self {
            joints,
            base,
            contacts,
        })
    }
}

fn check_time(t: &[f64], origin: &str) -> Result<(), TrajectoryError> {
    if t[0].abs() > TIME_TOLERANCE {
        return Err(TrajectoryError::Start {
            origin: origin.to_string(),
            t0: t[0],
        });
    }
    for (i, w) in t.windows(2).enumerate() {
        let dt = w[1] - w[0];
        if (dt - SAMPLE_PERIOD).abs() > TIME_TOLERANCE {
            return Err(TrajectoryError::TimeStep {
                origin: origin.to_string(),
                // The header is line 1 and sample 0 line 2: w[1] is line i + 3.
                line: i + 3,
                dt,
            });
        }
    }
    Ok(())
}

/// An open cycle repeats from its last row straight to its first: that
/// step must look like any other step of the cycle, or the robot would be
/// commanded to jump.
fn check_periodic(joints: &[JointTrack], origin: &str) -> Result<(), TrajectoryError> {
    for j in joints {
        let max_step =
            j.q.windows(2)
                .map(|w| (w[1] - w[0]).abs())
                .fold(0.0, f64::max);
        let jump = (j.q[0] - j.q[j.q.len() - 1]).abs();
        if jump > 2.0 * max_step + 0.01 {
            return Err(TrajectoryError::NotPeriodic {
                origin: origin.to_string(),
                joint: j.name.clone(),
                jump,
                max_step,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Trajectory, TrajectoryError> {
        Trajectory::parse(text, "t.csv")
    }

    /// `n` rows of a walking-like cycle `period` samples long: the base
    /// advancing at 0.25 m/s, one joint moving periodically.
    fn cycle(n: usize, period: usize) -> String {
        let mut s = String::from(
            "t,base_x,base_z,base_pitch,base_vx,base_vz,base_pitch_rate,a_q,a_v,a_tau,\
             left_heel_fx,left_heel_fz\n",
        );
        for i in 0..n {
            let t = i as f64 * SAMPLE_PERIOD;
            let q = 0.1 * (i as f64 * 2.0 * std::f64::consts::PI / period as f64).cos();
            s += &format!("{t:.2},{:.4},0.88,0,0.25,0,0,{q:.6},0,0,0,90\n", 0.25 * t);
        }
        s
    }

    #[test]
    fn an_open_cycle_loads() {
        let t = parse(&cycle(72, 72)).unwrap();
        assert_eq!((t.rows(), t.cycle_len(), t.closed), (72, 72, false));
        assert_eq!(t.joints[0].name, "a");
        let contacts: Vec<&str> = t.contacts.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(contacts, ["left_heel_fx", "left_heel_fz"]);
        assert_eq!(t.base.len(), 6);
        assert!((t.cycle_time() - 0.72).abs() < 1e-12);
        // 71 steps of 2.5 mm cover 0.1775 m; the 72nd closes the cycle.
        assert!((t.stride().unwrap() - 0.18).abs() < 1e-3);
        assert_eq!(t.row_of(73), (1, 1));
    }

    #[test]
    fn a_closed_cycle_does_not_play_its_last_row_twice() {
        let t = parse(&cycle(73, 72)).unwrap();
        assert!(t.closed);
        assert_eq!(t.cycle_len(), 72);
        assert!((t.stride().unwrap() - 0.18).abs() < 1e-9);
    }

    #[test]
    fn windows_line_ends_and_blank_lines_are_fine() {
        let text = cycle(10, 10).replace('\n', "\r\n") + "\r\n\r\n";
        assert_eq!(parse(&text).unwrap().rows(), 10);
    }

    #[test]
    fn bad_files_say_what_is_wrong_and_where() {
        let e = |s: &str| parse(s).unwrap_err().to_string();
        let cases = [
            ("", "empty"),
            ("x,a_q,a_v,a_tau\n0,0,0,0\n", "first column"),
            (
                "t,a_q,a_v\n0,0,0\n0.01,0,0\n",
                "has a a_q column but no a_tau",
            ),
            ("t,a_pos\n", "\"a_pos\""),
            ("t,_q\n", "\"_q\""),
            ("t,a_q,a_q\n", "twice"),
            ("t,base_x\n0,0\n", "no joint columns"),
            ("t,a_q,a_v,a_tau\n0,0,0,0\n0.01,0,0\n", "t.csv:3: 3 fields"),
            ("t,a_q,a_v,a_tau\n0,0,0,0\n0.01,0,0,1", "no line end"),
            (
                "t,a_q,a_v,a_tau\n0,0,0,0\n0.01,NaN,0,0\n",
                "t.csv:3: column a_q is NaN",
            ),
            (
                "t,a_q,a_v,a_tau\n0,0,0,0\n0.01,x,0,0\n",
                "\"x\" is not a number",
            ),
            ("t,a_q,a_v,a_tau\n0,0,0,0\n", "at least 2"),
            ("t,a_q,a_v,a_tau\n0.5,0,0,0\n0.51,0,0,0\n", "starts at 0.5"),
            (
                "t,a_q,a_v,a_tau\n0,0,0,0\n0.01,0,0,0\n0.03,0,0,0\n",
                "t.csv:4: time step 0.020000",
            ),
            (
                "t,a_q,a_v,a_tau\n0,0,0,0\n0.01,0.1,0,0\n0.02,0.2,0,0\n0.03,0.3,0,0\n",
                "not periodic: a jumps by 0.3000",
            ),
        ];
        for (text, want) in cases {
            let got = e(text);
            assert!(got.contains(want), "{text:?}: {got}");
        }
    }

    #[test]
    fn a_missing_file_names_its_path() {
        let e = Trajectory::load(Path::new("/nonexistent/trajectory.csv")).unwrap_err();
        assert!(e.to_string().contains("/nonexistent/trajectory.csv"));
    }
}
