//! The nonlinear constraint blocks, one small type of constraint each,
//! named as `family[mode m][knot k]` so that a report says which constraint
//! at which knot.
//!
//! Every block reads a few decision variables `z` (its `vars`), maps them
//! to the inputs `y = [q | v | a | f | gamma | u | anchors]` of one
//! [`PointEval`] call, and takes its rows from that call. The map is
//! affine for every block but the collocation (whose spline coefficients
//! depend on the time step), so Jacobians are `R A` and Hessians
//! `A^T H_y A` plus the map's own curvature.

use super::point::{PointEval, PointForce};
use dynamics::spatial::Scalar;
use nalgebra::DMatrix;

/// Which constraint a block is.
#[derive(Clone, Debug)]
pub enum BlockKind {
    /// `M a + h - J^T lambda - B u = 0` at a knot.
    Dynamics,
    /// Contact position (against anchors), velocity and acceleration.
    Contact,
    /// Hermite-Simpson defects at an interval's midpoint.
    Collocation,
    /// `M (v+ - v-) - J^T Lambda = 0` at a transition.
    Impact,
    /// Bounds on one frame coordinate at a knot.
    FrameBound { point: usize, axis: usize },
}

/// The sizes of the point inputs.
#[derive(Clone, Copy, Debug)]
pub struct YDims {
    pub nv: usize,
    pub nf: usize,
    pub ng: usize,
    pub nu: usize,
    pub ne: usize,
}

impl YDims {
    /// `nv` each of `q`, `v`, `a`; `nf` forces, `ng` velocity
    /// corrections, `nu` inputs, `ne` anchors.
    pub fn new(nv: usize, nf: usize, ng: usize, nu: usize, ne: usize) -> Self {
        Self { nv, nf, ng, nu, ne }
    }
    pub fn q(&self) -> usize {
        0
    }
    pub fn v(&self) -> usize {
        self.nv
    }
    pub fn a(&self) -> usize {
        2 * self.nv
    }
    pub fn f(&self) -> usize {
        3 * self.nv
    }
    pub fn g(&self) -> usize {
        3 * self.nv + self.nf
    }
    pub fn u(&self) -> usize {
        self.g() + self.ng
    }
    pub fn e(&self) -> usize {
        self.u() + self.nu
    }
    pub fn len(&self) -> usize {
        self.e() + self.ne
    }
}

/// One block of rows.
#[derive(Clone, Debug)]
pub struct Block {
    pub kind: BlockKind,
    pub name: String,
    pub row_names: Vec<String>,
    /// Global indices of the variables, in the block's local order.
    pub vars: Vec<usize>,
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
    pub dims: YDims,
    /// Force and velocity-correction components: (point, axis).
    pub forces: Vec<(usize, usize)>,
    /// Contact rows: (point, axis, anchor): anchor `Ok(value)` fixed, or
    /// `Err(k)` the k-th anchor variable of `y`.
    pub contact_rows: Vec<(usize, usize, Result<f64, usize>)>,
    /// Velocity index of each input `u_j`.
    pub actuated: Vec<usize>,
    /// The nominal time step of the block's mode (collocation row scale).
    pub h_ref: f64,
}

impl Block {
    /// A block whose rows are held at zero and that reads no forces, no
    /// contact rows and no inputs, at the unit row scale: what the
    /// builders then override.
    pub fn equality(
        kind: BlockKind,
        name: String,
        row_names: Vec<String>,
        vars: Vec<usize>,
        dims: YDims,
    ) -> Self {
        let rows = row_names.len();
        Self {
            kind,
            name,
            row_names,
            vars,
            lower: vec![0.0; rows],
            upper: vec![0.0; rows],
            dims,
            forces: Vec::new(),
            contact_rows: Vec::new(),
            actuated: Vec::new(),
            h_ref: 1.0,
        }
    }

    pub fn rows(&self) -> usize {
        self.lower.len()
    }

    /// The point inputs `y`, and `A = dy/dz`, for local values `z`.
    pub fn map(&self, z: &[f64], y: &mut [f64], a: &mut DMatrix<f64>) {
        let d = self.dims;
        let nv = d.nv;
        a.fill(0.0);
        y.fill(0.0);
        match self.kind {
            BlockKind::Dynamics | BlockKind::Contact | BlockKind::FrameBound { .. } => {
                // z is y without the gamma part (and, for frame bounds,
                // only q): a selection.
                for (i, &zi) in z.iter().enumerate() {
                    let yi = self.identity_slot(i);
                    y[yi] = zi;
                    a[(yi, i)] = 1.0;
                }
            }
            BlockKind::Impact => {
                // z = [q, v-, v+, Lambda]; y_a = v+ - v-.
                for i in 0..nv {
                    y[i] = z[i];
                    a[(i, i)] = 1.0;
                    y[d.a() + i] = z[2 * nv + i] - z[nv + i];
                    a[(d.a() + i, 2 * nv + i)] = 1.0;
                    a[(d.a() + i, nv + i)] = -1.0;
                }
                for k in 0..d.nf {
                    y[d.f() + k] = z[3 * nv + k];
                    a[(d.f() + k, 3 * nv + k)] = 1.0;
                }
            }
            BlockKind::Collocation => collocation_map(&d, self.h_ref, z, y, a),
        }
    }

    /// For selection maps: where local variable `i` goes in `y`.
    fn identity_slot(&self, i: usize) -> usize {
        let d = self.dims;
        match self.kind {
            // z = [q, v, a, f, u]
            BlockKind::Dynamics => {
                if i < d.g() {
                    i
                } else {
                    i + d.ng
                }
            }
            // z = [q, v, a, anchors]
            BlockKind::Contact => {
                if i < d.f() {
                    i
                } else {
                    d.e() + (i - d.f())
                }
            }
            _ => i,
        }
    }

    /// A factor `s(z)` multiplying the block's rows, with the local index
    /// of the one variable it depends on and its (constant) derivative.
    ///
    /// The collocation defects `qdot_c - f_c` hold `1/h` through the
    /// spline; multiplied by `h` they become (a multiple of) the Simpson
    /// form `x_k1 - x_k - h/6 (f_k + 4 f_c + f_k1)`, whose linearisation in
    /// `h` is far better (measured on the hopper test: Newton steps accepted
    /// in full instead of cut to a tenth). The variable is the step's ratio
    /// to the nominal step `h_ref` (see the layout), so the factor is that
    /// ratio: the rows keep the size of the residuals they measure, and
    /// the solver's tolerance means a dynamics residual.
    pub fn row_scale(&self, z: &[f64]) -> Option<(f64, usize, f64)> {
        match self.kind {
            BlockKind::Collocation => {
                let hh = z.len() - 1;
                Some((z[hh], hh, 1.0))
            }
            _ => None,
        }
    }

    /// Adds `sum_i g_i d2 y_i / dz2` (the map's curvature) into `h`.
    pub fn map_curvature(&self, z: &[f64], g: &[f64], h: &mut DMatrix<f64>) {
        if let BlockKind::Collocation = self.kind {
            collocation_curvature(&self.dims, self.h_ref, z, g, h);
        }
    }

    /// The first of the `nv` rows that hold inverse dynamics, for the
    /// blocks whose rows are otherwise affine in `v` (so that those rows
    /// carry all their curvature in `v`).
    pub fn dynamics_rows(&self) -> Option<usize> {
        match self.kind {
            BlockKind::Dynamics | BlockKind::Impact => Some(0),
            BlockKind::Collocation => Some(self.dims.nv),
            BlockKind::Contact | BlockKind::FrameBound { .. } => None,
        }
    }

    /// The rows and their Jacobian `R = dr/dy`, from one evaluation.
    pub fn rows_at<T: Scalar>(
        &self,
        ev: &mut PointEval<T>,
        y: &[T],
        r: &mut [T],
        jr: &mut DMatrix<T>,
    ) -> dynamics::Result<()> {
        let d = self.dims;
        let nv = d.nv;
        let (q, v, a) = (&y[..nv], &y[nv..2 * nv], &y[2 * nv..3 * nv]);
        let forces: Vec<PointForce<T>> = self
            .forces
            .iter()
            .enumerate()
            .map(|(k, &(point, axis))| PointForce {
                point,
                axis,
                value: y[d.f() + k],
            })
            .collect();
        let gammas: Vec<PointForce<T>> = self
            .forces
            .iter()
            .enumerate()
            .take(d.ng)
            .map(|(k, &(point, axis))| PointForce {
                point,
                axis,
                value: y[d.g() + k],
            })
            .collect();
        match self.kind {
            BlockKind::Contact => {
                let points: Vec<usize> = self.contact_rows.iter().map(|c| c.0).collect();
                ev.eval_points(q, v, a, &points, true)?;
            }
            BlockKind::FrameBound { point, .. } => ev.eval_points(q, v, a, &[point], false)?,
            _ => {
                let gravity = !matches!(self.kind, BlockKind::Impact);
                ev.eval(q, v, a, &forces, &gammas, gravity)?;
            }
        }
        jr.fill(T::zero());
        let one = T::one();
        let dyn_rows = |r: &mut [T], jr: &mut DMatrix<T>, off: usize, ev: &PointEval<T>| {
            for i in 0..nv {
                r[off + i] = ev.dynamics[i];
                for j in 0..nv {
                    jr[(off + i, d.q() + j)] = ev.d_dynamics_dq[(i, j)];
                    jr[(off + i, d.v() + j)] = ev.d_dynamics_dv[(i, j)];
                    jr[(off + i, d.a() + j)] = ev.mass[(i, j)];
                }
            }
            for (k, &(point, axis)) in self.forces.iter().enumerate() {
                for i in 0..nv {
                    jr[(off + i, d.f() + k)] = -ev.points[point].jacobian[(axis, i)];
                }
            }
            for (j, &c) in self.actuated.iter().enumerate() {
                r[off + c] -= y[d.u() + j];
                jr[(off + c, d.u() + j)] = -one;
            }
        };
        match self.kind {
            BlockKind::Dynamics | BlockKind::Impact => dyn_rows(r, jr, 0, ev),
            BlockKind::Collocation => {
                // q-defect: qdot_c - v_c - J^T gamma; qdot_c sits in the
                // anchor slots of y (see `collocation_map`).
                for i in 0..nv {
                    r[i] = y[d.e() + i] - v[i] - ev.jt_gamma[i];
                    jr[(i, d.e() + i)] = one;
                    jr[(i, d.v() + i)] = -one;
                    for j in 0..nv {
                        jr[(i, d.q() + j)] = -ev.d_jt_gamma_dq[(i, j)];
                    }
                }
                for (k, &(point, axis)) in self.forces.iter().enumerate() {
                    for i in 0..nv {
                        jr[(i, d.g() + k)] = -ev.points[point].jacobian[(axis, i)];
                    }
                }
                dyn_rows(r, jr, nv, ev);
            }
            BlockKind::Contact => {
                let n = self.contact_rows.len();
                for (s, &(point, axis, anchor)) in self.contact_rows.iter().enumerate() {
                    let pk = &ev.points[point];
                    r[s] = pk.position[axis];
                    match anchor {
                        Ok(value) => r[s] -= T::from_subset(&value),
                        Err(k) => {
                            r[s] -= y[d.e() + k];
                            jr[(s, d.e() + k)] = -one;
                        }
                    }
                    r[n + s] = pk.velocity[axis];
                    r[2 * n + s] = pk.acceleration[axis];
                    for j in 0..nv {
                        jr[(s, d.q() + j)] = pk.jacobian[(axis, j)];
                        jr[(n + s, d.q() + j)] = pk.dvel_dq[(axis, j)];
                        jr[(n + s, d.v() + j)] = pk.jacobian[(axis, j)];
                        jr[(2 * n + s, d.q() + j)] = pk.dacc_dq[(axis, j)];
                        jr[(2 * n + s, d.v() + j)] = pk.dacc_dv[(axis, j)];
                        jr[(2 * n + s, d.a() + j)] = pk.jacobian[(axis, j)];
                    }
                }
            }
            BlockKind::FrameBound { point, axis } => {
                let pk = &ev.points[point];
                r[0] = pk.position[axis];
                for j in 0..nv {
                    jr[(0, d.q() + j)] = pk.jacobian[(axis, j)];
                }
            }
        }
        Ok(())
    }
}

/// Local z of a collocation block:
/// `[q_k, v_k, a_k, q_k1, v_k1, a_k1, u_k, u_k1, lambda_bar, gamma, h]`.
/// y: `q_c, v_c` (spline midpoint), `a = vdot_c`, `f = lambda_bar`,
/// `gamma`, `u_c`, and `qdot_c` in the anchor slots (`ne = nv`).
fn collocation_map(d: &YDims, h_ref: f64, z: &[f64], y: &mut [f64], a: &mut DMatrix<f64>) {
    let nv = d.nv;
    let (qk, vk, ak) = (0, nv, 2 * nv);
    let (qk1, vk1, ak1) = (3 * nv, 4 * nv, 5 * nv);
    let (uk, uk1) = (6 * nv, 6 * nv + d.nu);
    let (lb, gm) = (6 * nv + 2 * d.nu, 6 * nv + 2 * d.nu + d.nf);
    let hh = gm + d.ng;
    let h = z[hh] * h_ref;
    for i in 0..nv {
        // q_c = (q_k + q_k1)/2 + h/8 (v_k - v_k1)
        y[d.q() + i] = 0.5 * (z[qk + i] + z[qk1 + i]) + h / 8.0 * (z[vk + i] - z[vk1 + i]);
        a[(d.q() + i, qk + i)] = 0.5;
        a[(d.q() + i, qk1 + i)] = 0.5;
        a[(d.q() + i, vk + i)] = h / 8.0;
        a[(d.q() + i, vk1 + i)] = -h / 8.0;
        a[(d.q() + i, hh)] = h_ref * (z[vk + i] - z[vk1 + i]) / 8.0;
        // v_c = (v_k + v_k1)/2 + h/8 (a_k - a_k1)
        y[d.v() + i] = 0.5 * (z[vk + i] + z[vk1 + i]) + h / 8.0 * (z[ak + i] - z[ak1 + i]);
        a[(d.v() + i, vk + i)] = 0.5;
        a[(d.v() + i, vk1 + i)] = 0.5;
        a[(d.v() + i, ak + i)] = h / 8.0;
        a[(d.v() + i, ak1 + i)] = -h / 8.0;
        a[(d.v() + i, hh)] = h_ref * (z[ak + i] - z[ak1 + i]) / 8.0;
        // vdot_c = 3/(2h) (v_k1 - v_k) - (a_k + a_k1)/4
        let dv = z[vk1 + i] - z[vk + i];
        y[d.a() + i] = 1.5 / h * dv - 0.25 * (z[ak + i] + z[ak1 + i]);
        a[(d.a() + i, vk1 + i)] = 1.5 / h;
        a[(d.a() + i, vk + i)] = -1.5 / h;
        a[(d.a() + i, ak + i)] = -0.25;
        a[(d.a() + i, ak1 + i)] = -0.25;
        a[(d.a() + i, hh)] = -h_ref * 1.5 / (h * h) * dv;
        // qdot_c = 3/(2h) (q_k1 - q_k) - (v_k + v_k1)/4
        let dq = z[qk1 + i] - z[qk + i];
        y[d.e() + i] = 1.5 / h * dq - 0.25 * (z[vk + i] + z[vk1 + i]);
        a[(d.e() + i, qk1 + i)] = 1.5 / h;
        a[(d.e() + i, qk + i)] = -1.5 / h;
        a[(d.e() + i, vk + i)] = -0.25;
        a[(d.e() + i, vk1 + i)] = -0.25;
        a[(d.e() + i, hh)] = -h_ref * 1.5 / (h * h) * dq;
    }
    for j in 0..d.nu {
        y[d.u() + j] = 0.5 * (z[uk + j] + z[uk1 + j]);
        a[(d.u() + j, uk + j)] = 0.5;
        a[(d.u() + j, uk1 + j)] = 0.5;
    }
    for k in 0..d.nf {
        y[d.f() + k] = z[lb + k];
        a[(d.f() + k, lb + k)] = 1.0;
    }
    for k in 0..d.ng {
        y[d.g() + k] = z[gm + k];
        a[(d.g() + k, gm + k)] = 1.0;
    }
}

/// `sum_i g_i d2 y_i / dz2` of the collocation map (only `h` enters
/// nonlinearly).
fn collocation_curvature(d: &YDims, h_ref: f64, z: &[f64], g: &[f64], hm: &mut DMatrix<f64>) {
    let nv = d.nv;
    let (qk, vk, ak) = (0, nv, 2 * nv);
    let (qk1, vk1, ak1) = (3 * nv, 4 * nv, 5 * nv);
    let hh = 6 * nv + 2 * d.nu + d.nf + d.ng;
    let h = z[hh] * h_ref;
    // Derivatives with respect to the ratio z[hh] = h / h_ref: one factor
    // h_ref per h.
    let r = h_ref;
    let mut add = |i: usize, j: usize, x: f64| {
        hm[(i, j)] += x;
        if i != j {
            hm[(j, i)] += x;
        }
    };
    for i in 0..nv {
        let gq = g[d.q() + i];
        add(hh, vk + i, r * gq / 8.0);
        add(hh, vk1 + i, -r * gq / 8.0);
        let gv = g[d.v() + i];
        add(hh, ak + i, r * gv / 8.0);
        add(hh, ak1 + i, -r * gv / 8.0);
        let ga = g[d.a() + i];
        add(
            hh,
            hh,
            r * r * ga * 3.0 / (h * h * h) * (z[vk1 + i] - z[vk + i]),
        );
        add(hh, vk1 + i, -r * ga * 1.5 / (h * h));
        add(hh, vk + i, r * ga * 1.5 / (h * h));
        let ge = g[d.e() + i];
        add(
            hh,
            hh,
            r * r * ge * 3.0 / (h * h * h) * (z[qk1 + i] - z[qk + i]),
        );
        add(hh, qk1 + i, -r * ge * 1.5 / (h * h));
        add(hh, qk + i, r * ge * 1.5 / (h * h));
    }
}
