//! The gait's time series in memory: what `trajectory.csv` holds
//! (CONVENTIONS.md), column by column, plus what the file cannot say (the
//! contact modes and the cycle's period and stride), so that plots, logs
//! and animations read one plain type whether the samples come from the
//! planner, a file or a simulation.

use crate::error::SeriesError;
use crate::modes::Mode;

/// The sample times of the conventions' trajectories are multiples of 10
/// ms printed with limited precision; two times this close are one.
pub const TIME_TOLERANCE: f64 = 1e-6;
/// A last row whose joint positions are this close to the first row's
/// (rad) closes the cycle: it is the first row one period later.
const CLOSED_TOLERANCE: f64 = 1e-4;

/// The samples of one gait (a periodic plan or a simulated run): `t` and
/// every other column of `trajectory.csv` by name, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitSeries {
    t: Vec<f64>,
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
    /// The contact modes in time order (empty when unknown: see
    /// [`GaitSeries::infer_modes`]).
    pub modes: Vec<Mode>,
    /// The cycle's duration, s.
    pub period: f64,
    /// How far the base moves forward in one cycle, m: a plan's cycle
    /// repeats shifted by this.
    pub stride: f64,
}

impl GaitSeries {
    /// A series from its columns (each as long as `t`).  Times must
    /// increase and every value be finite.  The period and stride are
    /// inferred (see [`GaitSeries::infer_cycle`]); modes are left empty.
    pub fn from_columns(
        t: Vec<f64>,
        columns: Vec<(String, Vec<f64>)>,
    ) -> Result<Self, SeriesError> {
        if t.len() < 2 {
            return Err(SeriesError::TooShort { rows: t.len() });
        }
        check_times(&t, |i| i + 1)?;
        let mut names: Vec<String> = Vec::with_capacity(columns.len());
        let mut values = Vec::with_capacity(columns.len());
        for (index, (name, col)) in columns.into_iter().enumerate() {
            if name.is_empty() {
                return Err(SeriesError::UnnamedColumn { index: index + 2 });
            }
            if name == "t" || names.contains(&name) {
                return Err(SeriesError::DuplicateColumn { name });
            }
            if col.len() != t.len() {
                return Err(SeriesError::ColumnLength {
                    name,
                    found: col.len(),
                    expected: t.len(),
                });
            }
            if let Some(row) = col.iter().position(|v| !v.is_finite()) {
                return Err(SeriesError::NotFinite { name, row: row + 1 });
            }
            names.push(name);
            values.push(col);
        }
        let mut s = Self {
            t,
            names,
            columns: values,
            modes: Vec::new(),
            period: 0.0,
            stride: 0.0,
        };
        s.infer_cycle();
        Ok(s)
    }

    /// Sets the contact modes; they must follow each other without gaps
    /// and lie within the cycle.
    pub fn with_modes(mut self, modes: Vec<Mode>) -> Result<Self, SeriesError> {
        for (i, m) in modes.iter().enumerate() {
            let starts_right = match i {
                0 => m.start.abs() <= TIME_TOLERANCE,
                _ => (m.start - modes[i - 1].end).abs() <= TIME_TOLERANCE,
            };
            if !(starts_right && m.end > m.start && m.end <= self.period + TIME_TOLERANCE) {
                return Err(SeriesError::BadModes {
                    mode: m.name.clone(),
                    period: self.period,
                });
            }
        }
        self.modes = modes;
        Ok(self)
    }

    /// Sets the period and stride (for example from the plan's summary).
    pub fn with_cycle(mut self, period: f64, stride: f64) -> Result<Self, SeriesError> {
        let span = self.t[self.t.len() - 1] - self.t[0];
        if !(period.is_finite() && stride.is_finite() && period + TIME_TOLERANCE >= span) {
            return Err(SeriesError::BadCycle { period, span });
        }
        self.period = period;
        self.stride = stride;
        Ok(self)
    }

    /// Period and stride from the samples: a file whose last row repeats
    /// the first (the planner's files) spans exactly one period; otherwise
    /// the period is one sample longer than the span, and the stride is
    /// the base's advance scaled to the period.
    pub fn infer_cycle(&mut self) {
        let n = self.t.len();
        let span = self.t[n - 1] - self.t[0];
        let dt = span / (n - 1) as f64;
        let joints = self.joint_names();
        let closed = !joints.is_empty()
            && joints.iter().all(|j| {
                let q = self.column(&format!("{j}_q")).unwrap_or(&[]);
                (q[n - 1] - q[0]).abs() <= CLOSED_TOLERANCE
            });
        self.period = if closed { span } else { span + dt };
        self.stride = self
            .column("base_x")
            .map_or(0.0, |x| (x[n - 1] - x[0]) * self.period / span);
    }

    pub fn len(&self) -> usize {
        self.t.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    pub fn t(&self) -> &[f64] {
        &self.t
    }

    /// Column names other than `t`, in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.names.iter().map(String::as_str)
    }

    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(&self.columns[i])
    }

    /// A column that must be there.
    pub fn require(&self, name: &str) -> Result<&[f64], SeriesError> {
        self.column(name).ok_or_else(|| SeriesError::MissingColumn {
            name: name.to_string(),
        })
    }

    /// The joints `J` with a `J_q` column, in order.
    pub fn joint_names(&self) -> Vec<String> {
        self.names_with_suffix("_q")
    }

    /// The contact points `P` with a `P_fz` column, in order.
    pub fn contact_names(&self) -> Vec<String> {
        self.names_with_suffix("_fz")
    }

    fn names_with_suffix(&self, suffix: &str) -> Vec<String> {
        self.names
            .iter()
            .filter_map(|n| n.strip_suffix(suffix))
            .filter(|n| !n.is_empty())
            .map(String::from)
            .collect()
    }

    /// Samples of one cycle: a closing last row (time = first + period)
    /// is left out, so that cycles laid end to end repeat no sample.
    pub fn cycle_len(&self) -> usize {
        let end = self.t[0] + self.period - TIME_TOLERANCE;
        self.t.iter().take_while(|&&t| t < end).count().max(1)
    }

    /// Value of a column at time `t` of a longer run, the cycle
    /// repeating (`base_x` moving on a stride each cycle), linear between
    /// samples: for laying a plan over a run.
    pub fn periodic_value(&self, name: &str, t: f64) -> Option<f64> {
        let col = self.column(name)?;
        let period = self.period.max(TIME_TOLERANCE);
        let cycle = ((t - self.t[0]) / period).floor();
        let tc = t - self.t[0] - cycle * period;
        let shift = if name == "base_x" { self.stride } else { 0.0 };
        let n = self.len();
        let k = self.t.partition_point(|&s| s - self.t[0] <= tc).clamp(1, n) - 1;
        let (t0, v0) = (self.t[k] - self.t[0], col[k]);
        let (t1, v1) = match k + 1 < n {
            true => (self.t[k + 1] - self.t[0], col[k + 1]),
            false => (period, col[0] + shift),
        };
        let w = if t1 > t0 {
            ((tc - t0) / (t1 - t0)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        Some(v0 + w * (v1 - v0) + cycle * shift)
    }
}

/// Times must be finite and increase; `line` names row `i` in messages.
pub(crate) fn check_times(t: &[f64], line: impl Fn(usize) -> usize) -> Result<(), SeriesError> {
    if let Some(i) = t.iter().position(|v| !v.is_finite()) {
        return Err(SeriesError::NotFinite {
            name: "t".into(),
            row: line(i),
        });
    }
    match t.windows(2).position(|w| w[1] <= w[0] + TIME_TOLERANCE) {
        Some(i) => Err(SeriesError::TimeNotIncreasing {
            line: line(i + 1),
            t: t[i + 1],
        }),
        None => Ok(()),
    }
}
