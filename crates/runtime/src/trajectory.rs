//! Loading `trajectory.csv` (CONVENTIONS.md): one periodic gait cycle at
//! 100 Hz, `t` first, base columns, `J_q, J_v, J_tau` per joint, contact
//! forces.  Every check that can fail on a bad file happens here, before
//! anything touches the bus: a robot must never start on half a file.

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};
use thiserror::Error;

/// The only sample period the runtime plays: the loop runs at it.
pub const SAMPLE_PERIOD: f64 = 0.01;
/// Times are printed with limited precision; a step within this of 10 ms
/// is 10 ms.
const TIME_TOLERANCE: f64 = 1e-6;
/// The last row closes the cycle (it repeats the first, one period later)
/// when every joint position is within this of the first row's.
const CLOSED_TOLERANCE: f64 = 1e-4;

#[derive(Debug, Error)]
pub enum TrajectoryError {
    #[error("cannot read trajectory {}: {source}", path.display())]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: empty file, no header row", path.display())]
    Empty { path: PathBuf },
    #[error("{}: the first column must be `t`, found {found:?}", path.display())]
    FirstColumn { path: PathBuf, found: String },
    #[error("{}: column {name:?} appears twice", path.display())]
    DuplicateColumn { path: PathBuf, name: String },
    #[error(
        "{}: column {name:?} is not `t`, a base_ column, a contact force (..._fx, _fy, _fz) \
         or a joint's _q, _v or _tau",
        path.display()
    )]
    UnknownColumn { path: PathBuf, name: String },
    #[error("{}: joint {joint} has a {joint}_{present} column but no {joint}_{missing}", path.display())]
    IncompleteJoint {
        path: PathBuf,
        joint: String,
        present: &'static str,
        missing: &'static str,
    },
    #[error(
        "{}: the last line has no line end: the file looks truncated (if it is complete, \
         end it with a newline)",
        path.display()
    )]
    NoFinalNewline { path: PathBuf },
    #[error("{}: no joint columns (J_q, J_v, J_tau)", path.display())]
    NoJoints { path: PathBuf },
    #[error(
        "{}:{line}: {found} fields where the header has {expected}: truncated or malformed row",
        path.display()
    )]
    FieldCount {
        path: PathBuf,
        line: usize,
        found: usize,
        expected: usize,
    },
    #[error("{}:{line}: column {column}: {value:?} is not a number", path.display())]
    NotANumber {
        path: PathBuf,
        line: usize,
        column: String,
        value: String,
    },
    #[error("{}:{line}: column {column} is {value}, not a finite number", path.display())]
    NotFinite {
        path: PathBuf,
        line: usize,
        column: String,
        value: f64,
    },
    #[error("{}: {rows} samples; a gait cycle needs at least 2", path.display())]
    TooShort { path: PathBuf, rows: usize },
    #[error("{}: t starts at {t0} s; it must start at 0", path.display())]
    Start { path: PathBuf, t0: f64 },
    #[error(
        "{}:{line}: time step {dt:.6} s from the previous row; the runtime plays 100 Hz \
         trajectories (0.01 s steps)",
        path.display()
    )]
    TimeStep { path: PathBuf, line: usize, dt: f64 },
    #[error(
        "{}: not periodic: {joint} jumps by {jump:.4} rad from the last sample back to the first \
         (its largest step within the cycle is {max_step:.4} rad)",
        path.display()
    )]
    NotPeriodic {
        path: PathBuf,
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

/// A validated trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pub path: PathBuf,
    /// SHA-256 of the file's bytes, hex: names the exact plan in the log.
    pub sha256: String,
    pub rows: usize,
    pub joints: Vec<JointTrack>,
    /// `base_*` columns, in file order.
    pub base: Vec<(String, Vec<f64>)>,
    /// Contact force column names (not used for control; kept for the log).
    pub contacts: Vec<String>,
    /// The last row repeats the first one period later, so it is not played
    /// twice when the cycle repeats.
    pub closed: bool,
}

impl Trajectory {
    pub fn load(path: &Path) -> Result<Self, TrajectoryError> {
        let bytes = std::fs::read(path).map_err(|source| TrajectoryError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let text = String::from_utf8_lossy(&bytes);
        let mut t = Self::parse(&text, path)?;
        t.sha256 = hex(&Sha256::digest(&bytes));
        Ok(t)
    }

    /// Parses and validates CSV text; `path` only names the source.
    pub fn parse(text: &str, path: &Path) -> Result<Self, TrajectoryError> {
        let p = || path.to_path_buf();
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
            .filter(|(_, l)| !l.trim().is_empty());
        let Some((_, header)) = lines.next() else {
            return Err(TrajectoryError::Empty { path: p() });
        };
        let columns: Vec<String> = header.split(',').map(|c| c.trim().to_string()).collect();
        let layout = Layout::new(&columns, path)?;
        let mut data: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
        for (line, row) in lines {
            let fields: Vec<&str> = row.split(',').map(str::trim).collect();
            if fields.len() != columns.len() {
                return Err(TrajectoryError::FieldCount {
                    path: p(),
                    line,
                    found: fields.len(),
                    expected: columns.len(),
                });
            }
            for (c, f) in fields.iter().enumerate() {
                let x: f64 = f.parse().map_err(|_| TrajectoryError::NotANumber {
                    path: p(),
                    line,
                    column: columns[c].clone(),
                    value: f.to_string(),
                })?;
                if !x.is_finite() {
                    return Err(TrajectoryError::NotFinite {
                        path: p(),
                        line,
                        column: columns[c].clone(),
                        value: x,
                    });
                }
                data[c].push(x);
            }
        }
        // Writers end every line; a file cut inside its last number would
        // otherwise still parse.
        if !text.ends_with('\n') {
            return Err(TrajectoryError::NoFinalNewline { path: p() });
        }
        let rows = data[0].len();
        if rows < 2 {
            return Err(TrajectoryError::TooShort { path: p(), rows });
        }
        check_time(&data[0], path)?;
        let joints: Vec<JointTrack> = layout
            .joints
            .iter()
            .map(|(name, [q, v, tau])| JointTrack {
                name: name.clone(),
                q: data[*q].clone(),
                v: data[*v].clone(),
                tau: data[*tau].clone(),
            })
            .collect();
        let base = layout
            .base
            .iter()
            .map(|&c| (columns[c].clone(), data[c].clone()))
            .collect();
        let closed = joints
            .iter()
            .all(|j| (j.q[rows - 1] - j.q[0]).abs() <= CLOSED_TOLERANCE);
        if !closed {
            check_periodic(&joints, path)?;
        }
        Ok(Self {
            path: p(),
            sha256: hex(&Sha256::digest(text.as_bytes())),
            rows,
            joints,
            base,
            contacts: layout
                .contacts
                .iter()
                .map(|&c| columns[c].clone())
                .collect(),
            closed,
        })
    }

    /// Samples played per cycle when the cycle repeats.
    pub fn cycle_len(&self) -> usize {
        self.rows - usize::from(self.closed)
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

    /// How far the base advances in one cycle, m: the next cycle starts
    /// where this one ends.  For an open cycle (last row one step before
    /// the repeat) the last step is extrapolated from the mean speed.
    pub fn stride(&self) -> Option<f64> {
        let x = self.base_column("base_x")?;
        let span = x[self.rows - 1] - x[0];
        Some(if self.closed {
            span
        } else {
            span * self.rows as f64 / (self.rows - 1) as f64
        })
    }

    /// `base_x` at stream sample `s` (cycles repeat with the base advanced).
    pub fn base_x_at(&self, s: u64) -> Option<f64> {
        let x = self.base_column("base_x")?;
        let n = self.cycle_len() as u64;
        let (cycle, row) = (s / n, (s % n) as usize);
        Some(x[row] + cycle as f64 * self.stride()?)
    }
}

/// Which column is what.
struct Layout {
    /// Joint name and the columns of q, v, tau, in order of first mention.
    joints: Vec<(String, [usize; 3])>,
    base: Vec<usize>,
    contacts: Vec<usize>,
}

impl Layout {
    fn new(columns: &[String], path: &Path) -> Result<Self, TrajectoryError> {
        let p = || path.to_path_buf();
        if columns[0] != "t" {
            return Err(TrajectoryError::FirstColumn {
                path: p(),
                found: columns[0].clone(),
            });
        }
        for (i, c) in columns.iter().enumerate() {
            if columns[..i].contains(c) {
                return Err(TrajectoryError::DuplicateColumn {
                    path: p(),
                    name: c.clone(),
                });
            }
        }
        const PARTS: [&str; 3] = ["q", "v", "tau"];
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
            let part = PARTS.iter().position(|s| {
                c.strip_suffix(s)
                    .is_some_and(|j| j.len() > 1 && j.ends_with('_'))
            });
            let Some(part) = part else {
                return Err(TrajectoryError::UnknownColumn {
                    path: p(),
                    name: c.clone(),
                });
            };
            let name = &c[..c.len() - PARTS[part].len() - 1];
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
            return Err(TrajectoryError::NoJoints { path: p() });
        }
        let joints = joints
            .into_iter()
            .map(|(name, cols)| match cols {
                [Some(q), Some(v), Some(t)] => Ok((name, [q, v, t])),
                _ => {
                    let present = PARTS[cols.iter().position(Option::is_some).unwrap_or(0)];
                    let missing = PARTS[cols.iter().position(Option::is_none).unwrap_or(0)];
                    Err(TrajectoryError::IncompleteJoint {
                        path: p(),
                        joint: name,
                        present,
                        missing,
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

fn check_time(t: &[f64], path: &Path) -> Result<(), TrajectoryError> {
    if t[0].abs() > TIME_TOLERANCE {
        return Err(TrajectoryError::Start {
            path: path.to_path_buf(),
            t0: t[0],
        });
    }
    for (i, w) in t.windows(2).enumerate() {
        let dt = w[1] - w[0];
        if (dt - SAMPLE_PERIOD).abs() > TIME_TOLERANCE {
            return Err(TrajectoryError::TimeStep {
                path: path.to_path_buf(),
                // Header is line 1, the first sample line 2; w[1] is row i+1.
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
fn check_periodic(joints: &[JointTrack], path: &Path) -> Result<(), TrajectoryError> {
    for j in joints {
        let max_step =
            j.q.windows(2)
                .map(|w| (w[1] - w[0]).abs())
                .fold(0.0, f64::max);
        let jump = (j.q[0] - j.q[j.q.len() - 1]).abs();
        if jump > 2.0 * max_step + 0.01 {
            return Err(TrajectoryError::NotPeriodic {
                path: path.to_path_buf(),
                joint: j.name.clone(),
                jump,
                max_step,
            });
        }
    }
    Ok(())
}

pub(crate) fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Trajectory, TrajectoryError> {
        Trajectory::parse(text, Path::new("t.csv"))
    }

    fn rows(n: usize, step: f64) -> String {
        cycle(n, n, step)
    }

    /// `n` rows of a cycle `period` steps long.
    fn cycle(n: usize, period: usize, step: f64) -> String {
        let mut s = String::from("t,base_x,a_q,a_v,a_tau,left_toe_fz\n");
        for i in 0..n {
            let t = i as f64 * step;
            let q = (i as f64 * 2.0 * std::f64::consts::PI / period as f64).cos() * 0.1;
            s += &format!("{t:.4},{:.4},{q:.6},0,0,1\n", t * 0.2);
        }
        s
    }

    #[test]
    fn a_periodic_cycle_loads() {
        let t = parse(&rows(72, 0.01)).unwrap();
        assert_eq!((t.rows, t.cycle_len(), t.closed), (72, 72, false));
        assert_eq!(t.joints[0].name, "a");
        assert_eq!(t.contacts, ["left_toe_fz"]);
        assert!((t.cycle_time() - 0.72).abs() < 1e-12);
        assert!((t.stride().unwrap() - 0.144).abs() < 1e-9);
        assert!((t.base_x_at(72).unwrap() - 0.144).abs() < 1e-9);
    }

    #[test]
    fn a_closed_cycle_does_not_repeat_its_last_row() {
        let t = parse(&cycle(73, 72, 0.01)).unwrap();
        assert!(t.closed);
        assert_eq!(t.cycle_len(), 72);
    }

    #[test]
    fn bad_files_say_what_is_wrong() {
        let e = |s: &str| parse(s).unwrap_err().to_string();
        assert!(e("").contains("empty"));
        assert!(e("x,a_q,a_v,a_tau\n0,0,0,0\n").contains("first column"));
        assert!(e("t,a_q,a_v\n0,0,0\n0.01,0,0\n").contains("no a_tau"));
        assert!(e("t,a_pos\n").contains("\"a_pos\""));
        assert!(e("t,a_q,a_v,a_tau\n0,0,0,0\n0.01,0,0\n").contains(":3: 3 fields"));
        assert!(e("t,a_q,a_v,a_tau\n0,0,0,0\n0.01,0,0,1").contains("no line end"));
        assert!(e("t,a_q,a_v,a_tau\n0,0,0,0\n0.01,NaN,0,0\n").contains("not a finite"));
        assert!(e("t,a_q,a_v,a_tau\n0,0,0,0\n0.01,x,0,0\n").contains("not a number"));
        assert!(e(&rows(10, 0.02)).contains("time step 0.020000"));
        assert!(e("t,a_q,a_v,a_tau\n0,0,0,0\n").contains("at least 2"));
        let ramp = "t,a_q,a_v,a_tau\n0,0,0,0\n0.01,0.1,0,0\n0.02,0.2,0,0\n0.03,0.3,0,0\n";
        assert!(
            e(ramp).contains("not periodic: a jumps by 0.3000"),
            "{}",
            e(ramp)
        );
        assert!(e("t,a_q,a_q\n").contains("twice"));
    }
}
