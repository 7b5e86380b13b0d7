//! Turning a [`DirconSpec`] into blocks, linear rows, bounds and an
//! objective over the [`Layout`], after checking the declaration.

use super::blocks::Block;
use super::error::TranscriptionError as E;
use super::layout::{ForceSlot, KnotVars, Layout};
use super::objective::{EffortTerm, Objective, SquaredTerm};
use super::point::PointEval;
use super::spec::{Anchor, DirconSpec, Var};
use dynamics::{JointKind, Model};

/// A linear row `lower <= sum coef z <= upper`.
#[derive(Clone, Debug)]
pub struct LinearRow {
    pub name: String,
    pub terms: Vec<(usize, f64)>,
    pub lower: f64,
    pub upper: f64,
}

/// The dual number of the Hessian passes: nine directions at a time
/// (`dynamics::Dual`, whose derivative part is a plain array: see there).
pub type HessianDual = dynamics::Dual<HESSIAN_CHUNK>;
pub const HESSIAN_CHUNK: usize = 9;

/// A transcribed DIRCON problem, ready for the SQP solver.
pub struct Dircon {
    pub model: Model,
    pub spec: DirconSpec,
    pub layout: Layout,
    pub blocks: Vec<Block>,
    pub linear: Vec<LinearRow>,
    pub objective: Objective,
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
    /// Frames of the registered points, in point order.
    pub point_frames: Vec<usize>,
    /// Velocity index of each actuated joint, in input order.
    pub actuated_v: Vec<usize>,
}

fn check_bounds(what: &'static str, name: &str, lower: f64, upper: f64) -> Result<(), E> {
    if lower > upper || lower.is_nan() || upper.is_nan() {
        return Err(E::InvertedBounds {
            what,
            name: name.to_string(),
            lower,
            upper,
        });
    }
    Ok(())
}

impl Dircon {
    pub fn new(model: &Model, spec: DirconSpec) -> Result<Self, E> {
        if model.nq != model.nv
            || model
                .joints
                .iter()
                .any(|j| matches!(j.kind, JointKind::FreeFlyer))
        {
            return Err(E::UnsupportedModel {
                nq: model.nq,
                nv: model.nv,
            });
        }
        if spec.modes.is_empty() {
            return Err(E::Invalid("the problem has no modes".into()));
        }
        let nv = model.nv;
        // Points: every contact frame and every bounded frame, once.
        let mut point_frames: Vec<usize> = Vec::new();
        let mut point_of = |frame: usize| match point_frames.iter().position(|&f| f == frame) {
            Some(p) => p,
            None => {
                point_frames.push(frame);
                point_frames.len() - 1
            }
        };
        let mut slots = Vec::new();
        for mode in &spec.modes {
            if mode.knots < 2 {
                return Err(E::TooFewKnots {
                    mode: mode.name.clone(),
                    knots: mode.knots,
                });
            }
            if !(mode.h_min > 0.0 && mode.h_min <= mode.h_max && mode.h_max.is_finite()) {
                return Err(E::EmptyTimeStep {
                    mode: mode.name.clone(),
                    lower: mode.h_min,
                    upper: mode.h_max,
                });
            }
            let mut ms = Vec::new();
            for (ci, c) in mode.contacts.iter().enumerate() {
                if c.friction.is_nan() || c.friction < 0.0 {
                    return Err(E::Invalid(format!(
                        "contact `{}` has friction {}",
                        c.name, c.friction
                    )));
                }
                for (pi, p) in c.points.iter().enumerate() {
                    let frame = model.frame_id(&p.frame).map_err(|_| E::UnknownFrame {
                        mode: mode.name.clone(),
                        frame: p.frame.clone(),
                    })?;
                    let point_slot = point_of(frame);
                    for ax in &p.axes {
                        if let Anchor::Variable { name, .. } = &ax.anchor
                            && !spec.extra_variables.iter().any(|e| &e.name == name)
                        {
                            return Err(E::UnknownVariable(name.clone()));
                        }
                        ms.push(ForceSlot {
                            contact: ci,
                            point: pi,
                            axis: ax.axis,
                            frame,
                            point_slot,
                        });
                    }
                }
            }
            slots.push(ms);
        }
        let mut bound_points = Vec::new();
        for fb in &spec.frame_bounds {
            let frame = model.frame_id(&fb.frame).map_err(|_| E::UnknownFrame {
                mode: fb.name.clone(),
                frame: fb.frame.clone(),
            })?;
            check_bounds("frame bound", &fb.name, fb.lower, fb.upper)?;
            bound_points.push(point_of(frame));
        }
        let actuated = spec
            .actuated
            .iter()
            .map(|n| {
                let j = model.joint_id(n).map_err(|_| E::UnknownJoint(n.clone()))?;
                Ok(model.joints[j].idx_v)
            })
            .collect::<Result<Vec<_>, E>>()?;
        for e in &spec.extra_variables {
            check_bounds("extra variable", &e.name, e.lower, e.upper)?;
        }
        let layout = Layout::new(&spec, nv, slots);
        // Every point evaluator of the problem is built from these frames
        // (with an `expect`): one built here checks them.
        PointEval::<f64>::new(model, &point_frames)?;
        let mut this = Self {
            model: model.clone(),
            lower: vec![f64::NEG_INFINITY; layout.n],
            upper: vec![f64::INFINITY; layout.n],
            layout,
            blocks: Vec::new(),
            linear: Vec::new(),
            objective: Objective::default(),
            point_frames,
            actuated_v: actuated.clone(),
            spec,
        };
        this.set_bounds()?;
        this.build_blocks(&actuated, &bound_points)?;
        this.build_linear()?;
        this.build_objective()?;
        Ok(this)
    }

    fn set_bounds(&mut self) -> Result<(), E> {
        let m = &self.model;
        let nv = m.nv;
        let mut qlo = m.lower_position_limit.clone();
        let mut qhi = m.upper_position_limit.clone();
        let mut vmax = m.velocity_limit.clone();
        for (name, lo, hi) in &self.spec.limits.position {
            check_bounds("position limit", name, *lo, *hi)?;
            let j = m
                .joint_id(name)
                .map_err(|_| E::UnknownJoint(name.clone()))?;
            qlo[m.joints[j].idx_q] = *lo;
            qhi[m.joints[j].idx_q] = *hi;
        }
        for (name, vm) in &self.spec.limits.velocity {
            let j = m
                .joint_id(name)
                .map_err(|_| E::UnknownJoint(name.clone()))?;
            vmax[m.joints[j].idx_v] = *vm;
        }
        for i in 0..nv {
            check_bounds("position limit", &m.velocity_names()[i], qlo[i], qhi[i])?;
        }
        let mut umax: Vec<f64> = self
            .spec
            .actuated
            .iter()
            .map(|n| {
                m.joint_id(n)
                    .map(|j| m.effort_limit[m.joints[j].idx_v])
                    .unwrap_or(0.0)
            })
            .collect();
        for (name, e) in &self.spec.limits.effort {
            let k = self
                .spec
                .actuated
                .iter()
                .position(|n| n == name)
                .ok_or_else(|| E::UnknownJoint(name.clone()))?;
            umax[k] = *e;
        }
        let l = self.layout.clone();
        for (mi, ks) in l.knots.iter().enumerate() {
            for kv in ks {
                for i in 0..nv {
                    self.lower[kv.q + i] = qlo[i];
                    self.upper[kv.q + i] = qhi[i];
                    self.lower[kv.v + i] = -vmax[i];
                    self.upper[kv.v + i] = vmax[i];
                }
                for (j, u) in umax.iter().enumerate() {
                    self.lower[kv.u + j] = -u;
                    self.upper[kv.u + j] = *u;
                }
                self.bound_normals(mi, kv.lambda);
            }
            for iv in &l.intervals[mi] {
                self.bound_normals(mi, iv.lambda_bar);
            }
            self.lower[l.h[mi]] = self.spec.modes[mi].h_min / l.h_ref[mi];
            self.upper[l.h[mi]] = self.spec.modes[mi].h_max / l.h_ref[mi];
            if mi > 0 {
                self.bound_normals(mi, l.impulse[mi - 1]);
            }
        }
        for (e, (_, idx)) in self.spec.extra_variables.iter().zip(&self.layout.extras) {
            self.lower[*idx] = e.lower;
            self.upper[*idx] = e.upper;
        }
        Ok(())
    }

    /// Normal force components are non-negative: a simple bound.
    fn bound_normals(&mut self, mode: usize, first: usize) {
        for (k, s) in self.layout.slots[mode].iter().enumerate() {
            if s.axis == self.spec.modes[mode].contacts[s.contact].normal {
                self.lower[first + k] = 0.0;
            }
        }
    }

    /// The index of a referenced variable.
    pub fn var_index(&self, var: &Var) -> Result<usize, E> {
        let l = &self.layout;
        let knot = |mode: usize, knot: usize| {
            l.knots
                .get(mode)
                .and_then(|ks| ks.get(knot))
                .ok_or_else(|| E::NoSuchKnot {
                    what: format!("{var:?}"),
                    mode,
                    knot,
                })
        };
        // A knot's variable: its block's start plus the checked index.
        let at = |mode: usize, k: usize, index: usize, n: usize, start: fn(&KnotVars) -> usize| {
            if index >= n {
                return Err(E::Invalid(format!(
                    "{var:?}: index {index} out of range (size {n})"
                )));
            }
            Ok(start(knot(mode, k)?) + index)
        };
        Ok(match var {
            Var::Q { mode, knot, index } => at(*mode, *knot, *index, l.nv, |kv| kv.q)?,
            Var::V { mode, knot, index } => at(*mode, *knot, *index, l.nv, |kv| kv.v)?,
            Var::U { mode, knot, index } => at(*mode, *knot, *index, l.nu, |kv| kv.u)?,
            Var::H { mode } => *l.h.get(*mode).ok_or_else(|| E::NoSuchKnot {
                what: "time step".into(),
                mode: *mode,
                knot: 0,
            })?,
            Var::Extra(name) => l
                .extra(name)
                .ok_or_else(|| E::UnknownVariable(name.clone()))?,
        })
    }

    fn build_linear(&mut self) -> Result<(), E> {
        let l = &self.layout;
        let mut rows = Vec::new();
        for (m, mode) in self.spec.modes.iter().enumerate() {
            let mut cone = |first: usize, tag: String| {
                for (ci, c) in mode.contacts.iter().enumerate() {
                    let of = |pred: &dyn Fn(&ForceSlot) -> bool| -> Vec<usize> {
                        l.slots[m]
                            .iter()
                            .enumerate()
                            .filter(|(_, s)| s.contact == ci && pred(s))
                            .map(|(k, _)| first + k)
                            .collect()
                    };
                    let normal = of(&|s| s.axis == c.normal);
                    for axis in [
                        super::spec::Axis::X,
                        super::spec::Axis::Y,
                        super::spec::Axis::Z,
                    ] {
                        if axis == c.normal {
                            continue;
                        }
                        let tangential = of(&|s| s.axis == axis);
                        if tangential.is_empty() {
                            continue;
                        }
                        for sign in [1.0, -1.0] {
                            let mut terms: Vec<(usize, f64)> =
                                normal.iter().map(|&i| (i, c.friction)).collect();
                            terms.extend(tangential.iter().map(|&i| (i, -sign)));
                            rows.push(LinearRow {
                                name: format!(
                                    "friction{tag}.{}.{}{}",
                                    c.name,
                                    if sign > 0.0 { "+" } else { "-" },
                                    axis.name()
                                ),
                                terms,
                                lower: 0.0,
                                upper: f64::INFINITY,
                            });
                        }
                    }
                }
            };
            for (k, kv) in l.knots[m].iter().enumerate() {
                cone(kv.lambda, format!("[mode {m}][knot {k}]"));
            }
            for (i, iv) in l.intervals[m].iter().enumerate() {
                cone(iv.lambda_bar, format!("[mode {m}][interval {i}]"));
            }
            if m > 0 {
                cone(l.impulse[m - 1], format!("[transition {}]", m - 1));
            }
        }
        for lc in &self.spec.linear_constraints.clone() {
            check_bounds("linear constraint", &lc.name, lc.lower, lc.upper)?;
            // A time step enters as its ratio to the nominal step.
            let terms = lc
                .terms
                .iter()
                .map(|(v, c)| {
                    let scale = match v {
                        Var::H { mode } => self.layout.h_ref.get(*mode).copied().unwrap_or(1.0),
                        _ => 1.0,
                    };
                    Ok((self.var_index(v)?, c * scale))
                })
                .collect::<Result<Vec<_>, E>>()?;
            rows.push(LinearRow {
                name: lc.name.clone(),
                terms,
                lower: lc.lower,
                upper: lc.upper,
            });
        }
        self.linear = rows;
        Ok(())
    }

    fn build_objective(&mut self) -> Result<(), E> {
        let l = &self.layout;
        let costs = self.spec.costs.clone();
        let mut obj = Objective::default();
        if costs.effort != 0.0 {
            for (m, ks) in l.knots.iter().enumerate() {
                obj.effort.push(EffortTerm {
                    weight: costs.effort * l.h_ref[m],
                    h: l.h[m],
                    u: ks.iter().flat_map(|kv| kv.u..kv.u + l.nu).collect(),
                });
            }
        }
        if costs.smoothness != 0.0 {
            for ks in &l.knots {
                for w in ks.windows(2) {
                    let (a, b) = (&w[0], &w[1]);
                    let pairs = (0..l.nv)
                        .map(|i| (a.q + i, b.q + i))
                        .chain((0..l.nv).map(|i| (a.v + i, b.v + i)))
                        .chain((0..l.nu).map(|i| (a.u + i, b.u + i)));
                    for (i, j) in pairs {
                        if i != j {
                            obj.squares.push(SquaredTerm::new(
                                costs.smoothness,
                                &[(j, 1.0), (i, -1.0)],
                                0.0,
                            ));
                        }
                    }
                }
            }
        }
        for sc in &costs.state {
            for &(c, target) in &sc.coordinates {
                let var = if c < l.nv {
                    Var::Q {
                        mode: sc.mode,
                        knot: sc.knot,
                        index: c,
                    }
                } else {
                    Var::V {
                        mode: sc.mode,
                        knot: sc.knot,
                        index: c - l.nv,
                    }
                };
                let i = self.var_index(&var)?;
                obj.squares
                    .push(SquaredTerm::new(sc.weight, &[(i, 1.0)], target));
            }
        }
        for (name, w) in &costs.extra_quadratic {
            let i = l
                .extra(name)
                .ok_or_else(|| E::UnknownVariable(name.clone()))?;
            obj.squares.push(SquaredTerm::new(*w, &[(i, 1.0)], 0.0));
        }
        self.objective = obj;
        Ok(())
    }
}
