//! The transcribed problem as the SQP solver's [`Nlp`]: constraint values,
//! their Jacobian and the Hessian of the Lagrangian, block by block.

use super::blocks::Block;
use super::curvature::{Curvature, LastHessians};
use super::hessian::HessianWorkspace;
use super::point::PointEval;
use super::problem::Dircon;
use super::sparsity::{BlockSparsity, detect};
use crate::sqp::Nlp;
use nalgebra::DMatrix;

/// One block's first-order results at a point.
#[derive(Clone, Debug)]
pub(crate) struct BlockEval {
    pub z: Vec<f64>,
    pub y: Vec<f64>,
    pub a: DMatrix<f64>,
    pub r: Vec<f64>,
    pub jr: DMatrix<f64>,
    /// dr/dz = R A.
    pub jz: DMatrix<f64>,
}

impl BlockEval {
    fn new(b: &Block) -> Self {
        let (nz, ny, nr) = (b.vars.len(), b.dims.len(), b.rows());
        Self {
            z: vec![0.0; nz],
            y: vec![0.0; ny],
            a: DMatrix::zeros(ny, nz),
            r: vec![0.0; nr],
            jr: DMatrix::zeros(nr, ny),
            jz: DMatrix::zeros(nr, nz),
        }
    }
}

impl Dircon {
    /// Evaluates block `b` at the global point `z` into `out`, with the
    /// evaluator `ev` (one per thread). A model evaluation that fails (it
    /// cannot with checked sizes) yields NaN, which the solver reports by
    /// name.
    pub(crate) fn eval_block(
        &self,
        ev: &mut PointEval<f64>,
        b: usize,
        z: &[f64],
        out: &mut BlockEval,
    ) {
        let block = &self.blocks[b];
        for (l, &g) in block.vars.iter().enumerate() {
            out.z[l] = z[g];
        }
        block.map(&out.z, &mut out.y, &mut out.a);
        if block.rows_at(ev, &out.y, &mut out.r, &mut out.jr).is_err() {
            out.r.fill(f64::NAN);
        }
        out.jr.mul_to(&out.a, &mut out.jz);
        if let Some((s, k, ds)) = block.row_scale(&out.z) {
            for r in 0..out.r.len() {
                for c in 0..out.jz.ncols() {
                    out.jz[(r, c)] *= s;
                }
                out.jz[(r, k)] += ds * out.r[r];
                out.r[r] *= s;
            }
        }
    }

    pub(crate) fn new_block_evals(&self) -> Vec<BlockEval> {
        self.blocks.iter().map(BlockEval::new).collect()
    }

    pub fn num_rows(&self) -> usize {
        self.blocks.iter().map(|b| b.rows()).sum::<usize>() + self.linear.len()
    }
}

/// [`Dircon`] with its evaluation caches, as the solver sees it.
pub struct DirconNlp {
    pub problem: Dircon,
    pub curvature: Curvature,
    pub(super) evals: Vec<BlockEval>,
    cached_z: Option<Vec<f64>>,
    /// One evaluation workspace per Hessian thread.
    pub(super) hessian_workspaces: Vec<HessianWorkspace>,
    /// Each block's true Jacobian entries.
    pub(super) sparsity: Vec<BlockSparsity>,
    /// The blocks' exact Hessians of the last `hessian_values` call.
    pub(super) last_hessians: Option<LastHessians>,
}

/// Threads of the Hessian evaluation: the blocks' Hessians are independent
/// and were three quarters of an iteration's time on the gait.
fn hessian_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get().min(4))
}

impl DirconNlp {
    pub fn new(problem: Dircon) -> Self {
        let mut evals = problem.new_block_evals();
        let mut hessian_workspaces: Vec<HessianWorkspace> = (0..hessian_threads())
            .map(|_| {
                HessianWorkspace::new(&problem.model, &problem.point_frames)
                    .expect("the problem's frames were checked when it was built")
            })
            .collect();
        let sparsity = detect(&problem, &mut evals, &mut hessian_workspaces[0]);
        Self {
            problem,
            curvature: Curvature::default(),
            evals,
            cached_z: None,
            hessian_workspaces,
            sparsity,
            last_hessians: None,
        }
    }

    pub(super) fn ensure(&mut self, z: &[f64]) {
        if self.cached_z.as_deref() == Some(z) {
            return;
        }
        // The blocks on the Hessian's threads, dealt in turn as there: the
        // constraints and their Jacobian in 1.0-1.1 ms instead of 1.3-1.4
        // on the gait.
        let threads = self.hessian_workspaces.len().max(1);
        let mut dealt: Vec<Vec<(usize, &mut BlockEval)>> =
            (0..threads).map(|_| Vec::new()).collect();
        for (b, ev) in self.evals.iter_mut().enumerate() {
            dealt[b % threads].push((b, ev));
        }
        let problem = &self.problem;
        std::thread::scope(|scope| {
            for (ws, blocks) in self.hessian_workspaces.iter_mut().zip(dealt) {
                scope.spawn(move || {
                    for (b, out) in blocks {
                        problem.eval_block(&mut ws.real, b, z, out);
                    }
                });
            }
        });
        self.cached_z = Some(z.to_vec());
        self.last_hessians = None;
    }
}

impl Nlp for DirconNlp {
    fn num_variables(&self) -> usize {
        self.problem.layout.n
    }

    fn num_constraints(&self) -> usize {
        self.problem.num_rows()
    }

    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.copy_from_slice(&self.problem.lower);
        upper.copy_from_slice(&self.problem.upper);
    }

    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        let mut k = 0;
        for b in &self.problem.blocks {
            lower[k..k + b.rows()].copy_from_slice(&b.lower);
            upper[k..k + b.rows()].copy_from_slice(&b.upper);
            k += b.rows();
        }
        for l in &self.problem.linear {
            lower[k] = l.lower;
            upper[k] = l.upper;
            k += 1;
        }
    }

    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        let mut row = 0;
        for (b, sp) in self.problem.blocks.iter().zip(&self.sparsity) {
            for &(r, c) in &sp.jacobian {
                out.push((row + r, b.vars[c]));
            }
            row += b.rows();
        }
        for l in &self.problem.linear {
            for &(v, _) in &l.terms {
                out.push((row, v));
            }
            row += 1;
        }
        out
    }

    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        let mut out = self.problem.objective.hessian_structure();
        for (b, sp) in self.problem.blocks.iter().zip(&self.sparsity) {
            out.extend(
                sp.hessian
                    .entries
                    .iter()
                    .map(|&(i, j)| (b.vars[i], b.vars[j])),
            );
        }
        Some(out)
    }

    fn objective(&mut self, z: &[f64]) -> f64 {
        self.problem.objective.value(z)
    }

    fn gradient(&mut self, z: &[f64], grad: &mut [f64]) {
        self.problem.objective.gradient(z, grad);
    }

    fn constraints(&mut self, z: &[f64], c: &mut [f64]) {
        self.ensure(z);
        let mut k = 0;
        for ev in &self.evals {
            c[k..k + ev.r.len()].copy_from_slice(&ev.r);
            k += ev.r.len();
        }
        for l in &self.problem.linear {
            c[k] = l.terms.iter().map(|&(i, a)| a * z[i]).sum();
            k += 1;
        }
    }

    fn jacobian_values(&mut self, z: &[f64], values: &mut [f64]) {
        self.ensure(z);
        let mut k = 0;
        for (ev, sp) in self.evals.iter().zip(&self.sparsity) {
            for &(r, c) in &sp.jacobian {
                values[k] = ev.jz[(r, c)];
                k += 1;
            }
        }
        for l in &self.problem.linear {
            for &(_, a) in &l.terms {
                values[k] = a;
                k += 1;
            }
        }
    }

    fn hessian_values(&mut self, z: &[f64], obj_factor: f64, lambda: &[f64], values: &mut [f64]) {
        self.lagrangian_hessian(z, obj_factor, lambda, values);
    }

    fn convex_hessian_values(
        &mut self,
        z: &[f64],
        obj_factor: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> bool {
        self.convex_lagrangian_hessian(z, obj_factor, lambda, false, values)
    }

    fn elastic_hessian_values(
        &mut self,
        z: &[f64],
        obj_factor: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> bool {
        self.convex_lagrangian_hessian(z, obj_factor, lambda, true, values)
    }

    fn constraint_name(&self, i: usize) -> Option<String> {
        let mut row = 0;
        for b in &self.problem.blocks {
            if i < row + b.rows() {
                return b
                    .row_names
                    .get(i - row)
                    .cloned()
                    .or_else(|| Some(b.name.clone()));
            }
            row += b.rows();
        }
        self.problem.linear.get(i - row).map(|l| l.name.clone())
    }

    fn variable_name(&self, j: usize) -> Option<String> {
        Some(self.problem.variable_name(j))
    }
}
