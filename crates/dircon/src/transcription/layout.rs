//! Where every decision variable sits in the vector `z`, and its bounds.
//!
//! Per knot: `q` (absent on a post-impact virtual knot, which shares the
//! pre-impact knot's), `v`, `a` (the acceleration: the dynamics are
//! written in inverse form, `M(q) a + h(q, v) = B u + J^T lambda`, which
//! needs no ABA in the constraints and whose derivatives are those of
//! RNEA), `u`, `lambda`. Per interval: the collocation-point force
//! `lambda_bar` and the velocity correction `gamma`. Per mode: the time
//! step, as its ratio to the mode's nominal step `h_ref` (the middle of its
//! bounds): the solver regularises with multiples of the identity, which
//! froze a variable of size 0.03 among variables of size 1 (measured on
//! the hopper: 300 iterations without convergence, against 20 with the
//! ratio). Per transition: the impulse. Then the extra variables.

use super::spec::{Axis, DirconSpec};

/// One force component: which contact, which point, which axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceSlot {
    pub contact: usize,
    pub point: usize,
    pub axis: Axis,
    /// Index of the point's frame in the model.
    pub frame: usize,
    /// Index into the workspace's list of contact points.
    pub point_slot: usize,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KnotVars {
    pub q: usize,
    pub v: usize,
    pub a: usize,
    pub u: usize,
    pub lambda: usize,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntervalVars {
    pub lambda_bar: usize,
    pub gamma: usize,
}

#[derive(Clone, Debug)]
pub struct Layout {
    pub nv: usize,
    pub nu: usize,
    /// Per mode, its force components.
    pub slots: Vec<Vec<ForceSlot>>,
    pub knots: Vec<Vec<KnotVars>>,
    pub intervals: Vec<Vec<IntervalVars>>,
    /// Per mode, the index of its time-step ratio `h / h_ref`.
    pub h: Vec<usize>,
    /// Per mode, its nominal time step.
    pub h_ref: Vec<f64>,
    /// Per transition `t` (mode t to t + 1), the impulse's first index; it
    /// has the components of mode t + 1.
    pub impulse: Vec<usize>,
    pub extras: Vec<(String, usize)>,
    pub n: usize,
}

impl Layout {
    pub fn new(spec: &DirconSpec, nv: usize, slots: Vec<Vec<ForceSlot>>) -> Self {
        let nu = spec.actuated.len();
        let mut n = 0;
        let mut take = |k: usize| {
            let at = n;
            n += k;
            at
        };
        let mut knots = Vec::new();
        let mut intervals = Vec::new();
        let mut h = Vec::new();
        let mut h_ref = Vec::new();
        let mut impulse = Vec::new();
        for (m, mode) in spec.modes.iter().enumerate() {
            let nl = slots[m].len();
            let mut ks: Vec<KnotVars> = Vec::new();
            for k in 0..mode.knots {
                let q = if m > 0 && k == 0 {
                    let prev: &Vec<KnotVars> = &knots[m - 1];
                    prev.last().map(|p| p.q).unwrap_or(0)
                } else {
                    take(nv)
                };
                ks.push(KnotVars {
                    q,
                    v: take(nv),
                    a: take(nv),
                    u: take(nu),
                    lambda: take(nl),
                });
            }
            knots.push(ks);
            intervals.push(
                (0..mode.knots - 1)
                    .map(|_| IntervalVars {
                        lambda_bar: take(nl),
                        gamma: take(nl),
                    })
                    .collect(),
            );
            h.push(take(1));
            h_ref.push(0.5 * (mode.h_min + mode.h_max));
            if m > 0 {
                impulse.push(take(nl));
            }
        }
        let extras = spec
            .extra_variables
            .iter()
            .map(|e| (e.name.clone(), take(1)))
            .collect();
        Self {
            nv,
            nu,
            slots,
            knots,
            intervals,
            h,
            h_ref,
            impulse,
            extras,
            n,
        }
    }

    pub fn extra(&self, name: &str) -> Option<usize> {
        self.extras.iter().find(|(n, _)| n == name).map(|(_, i)| *i)
    }

    /// Knots of all modes in time order, as (mode, knot).
    pub fn all_knots(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.knots
            .iter()
            .enumerate()
            .flat_map(|(m, ks)| (0..ks.len()).map(move |k| (m, k)))
    }
}
