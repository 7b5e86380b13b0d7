//! The solution as a trajectory: knots per mode, pre- and post-impact
//! states, and evaluation at any time (positions and velocities from the
//! Hermite spline, inputs and forces by first-order hold), with the
//! velocity jump at each impact on the right side.

use super::problem::Dircon;
use nalgebra::DVector;

/// One knot of the solution.
#[derive(Clone, Debug)]
pub struct Knot {
    pub t: f64,
    pub q: DVector<f64>,
    pub v: DVector<f64>,
    pub a: DVector<f64>,
    pub u: DVector<f64>,
    /// Contact forces, in the mode's force-slot order.
    pub lambda: DVector<f64>,
}

/// One mode of the solution.
#[derive(Clone, Debug)]
pub struct ModeTrajectory {
    pub h: f64,
    pub start: f64,
    pub knots: Vec<Knot>,
    pub lambda_bar: Vec<DVector<f64>>,
    pub gamma: Vec<DVector<f64>>,
}

impl ModeTrajectory {
    pub fn end(&self) -> f64 {
        self.start + self.h * (self.knots.len() - 1) as f64
    }
}

#[derive(Clone, Debug)]
pub struct Trajectory {
    pub modes: Vec<ModeTrajectory>,
    /// Per transition, the impulse (components of the new mode's slots).
    pub impulses: Vec<DVector<f64>>,
    pub extras: Vec<(String, f64)>,
}

impl Trajectory {
    pub fn from_solution(p: &Dircon, z: &[f64]) -> Self {
        let l = &p.layout;
        let seg = |s: usize, n: usize| DVector::from_column_slice(&z[s..s + n]);
        let mut modes = Vec::new();
        let mut start = 0.0;
        for (m, ks) in l.knots.iter().enumerate() {
            let h = z[l.h[m]] * l.h_ref[m];
            let nf = l.slots[m].len();
            let knots = ks
                .iter()
                .enumerate()
                .map(|(k, kv)| Knot {
                    t: start + h * k as f64,
                    q: seg(kv.q, l.nv),
                    v: seg(kv.v, l.nv),
                    a: seg(kv.a, l.nv),
                    u: seg(kv.u, l.nu),
                    lambda: seg(kv.lambda, nf),
                })
                .collect();
            let mt = ModeTrajectory {
                h,
                start,
                knots,
                lambda_bar: l.intervals[m]
                    .iter()
                    .map(|iv| seg(iv.lambda_bar, nf))
                    .collect(),
                gamma: l.intervals[m].iter().map(|iv| seg(iv.gamma, nf)).collect(),
            };
            start = mt.end();
            modes.push(mt);
        }
        Self {
            modes,
            impulses: (1..l.knots.len())
                .map(|m| seg(l.impulse[m - 1], l.slots[m].len()))
                .collect(),
            extras: l.extras.iter().map(|(n, i)| (n.clone(), z[*i])).collect(),
        }
    }

    pub fn duration(&self) -> f64 {
        self.modes.last().map_or(0.0, |m| m.end())
    }

    /// The mode active at `t`; at a transition time, the later mode (the
    /// post-impact side).
    pub fn mode_at(&self, t: f64) -> usize {
        let last = self.modes.len() - 1;
        (0..last).find(|&m| t < self.modes[m].end()).unwrap_or(last)
    }

    /// Interval index and fraction `s` in [0, 1] within mode `m`.
    fn locate(&self, m: usize, t: f64) -> (usize, f64) {
        let mt = &self.modes[m];
        let n = mt.knots.len() - 1;
        let x = ((t - mt.start) / mt.h).clamp(0.0, n as f64);
        let k = (x.floor() as usize).min(n - 1);
        (k, x - k as f64)
    }

    /// Configuration and velocity at `t`, from the cubic Hermite spline.
    pub fn state(&self, t: f64) -> (DVector<f64>, DVector<f64>) {
        let m = self.mode_at(t);
        let (k, s) = self.locate(m, t);
        self.state_in(m, k, s)
    }

    /// Configuration and velocity at fraction `s` of interval `k` of mode
    /// `m` (its own spline at either end, where [`Trajectory::state`] at a
    /// transition time takes the later mode's).
    pub fn state_in(&self, m: usize, k: usize, s: f64) -> (DVector<f64>, DVector<f64>) {
        let mt = &self.modes[m];
        let (a, b) = (&mt.knots[k], &mt.knots[k + 1]);
        (
            hermite(&a.q, &a.v, &b.q, &b.v, mt.h, s),
            hermite(&a.v, &a.a, &b.v, &b.a, mt.h, s),
        )
    }

    /// Inputs at `t`, by first-order hold.
    pub fn input(&self, t: f64) -> DVector<f64> {
        let m = self.mode_at(t);
        let (k, s) = self.locate(m, t);
        self.input_in(m, k, s)
    }

    /// Inputs at fraction `s` of interval `k` of mode `m`.
    pub fn input_in(&self, m: usize, k: usize, s: f64) -> DVector<f64> {
        let ks = &self.modes[m].knots;
        &ks[k].u * (1.0 - s) + &ks[k + 1].u * s
    }

    /// The active mode and its contact forces at `t`, by first-order hold.
    pub fn forces(&self, t: f64) -> (usize, DVector<f64>) {
        let m = self.mode_at(t);
        let (k, s) = self.locate(m, t);
        let ks = &self.modes[m].knots;
        (m, &ks[k].lambda * (1.0 - s) + &ks[k + 1].lambda * s)
    }
}

/// The cubic Hermite interpolant of values `x0, x1` with derivatives
/// `d0, d1` over an interval of length `h`, at fraction `s`.
pub fn hermite(
    x0: &DVector<f64>,
    d0: &DVector<f64>,
    x1: &DVector<f64>,
    d1: &DVector<f64>,
    h: f64,
    s: f64,
) -> DVector<f64> {
    let (s2, s3) = (s * s, s * s * s);
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    x0 * h00 + d0 * (h10 * h) + x1 * h01 + d1 * (h11 * h)
}
