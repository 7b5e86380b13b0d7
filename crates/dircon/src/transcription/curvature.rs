//! The Hessian of the Lagrangian as the solver gets it: every block's
//! exact Hessian, found on two threads, the projected stand-in that the
//! interior-point QPs get far from feasibility, and, farther still, the
//! objective's Hessian alone.

use super::hessian::{HessianWorkspace, project_psd};
use super::nlp::DirconNlp;
use nalgebra::DMatrix;

/// Which curvature of the constraints the Hessian of the Lagrangian holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Curvature {
    /// The exact second derivatives of every block, for every subproblem.
    Exact,
    /// Each block's multiplier-weighted Hessian projected onto the
    /// positive semidefinite cone (negative eigenvalues clipped to zero):
    /// a sum of such blocks is positive semidefinite, so the QP needs no
    /// large shift. The exact Hessian of the gait is so indefinite far from
    /// a solution that the solver's convexification shifted it by 1e3 to
    /// 4e7 and the QP steps vanished (measured).
    BlockProjected,
    /// The objective's Hessian only (Gauss-Newton-like).
    ObjectiveOnly,
    /// Staged by how far the point is from feasibility. While some block's
    /// residual exceeds `objective_only_above`, the objective's Hessian
    /// alone, for every subproblem but the elastic QPs (which get the
    /// projection), and no block Hessian is evaluated for the others.
    /// Then the exact Hessian for the equality-QP shortcut, whose shift
    /// only has to give the right inertia on the active rows' null space;
    /// for the interior-point QPs, the projection while some block's
    /// residual exceeds `threshold`, the exact Hessian once every block
    /// nearly holds.
    ///
    /// Measured on the default gait (iterations, seconds): exact
    /// throughout 19, 0.85 s, but 0 of 20 seeds converge (the QPs' shift
    /// swamps their steps); projected for every subproblem while a
    /// residual exceeds 1e-2, exact after, 17, 0.93 s, and 20 of 20 seeds.
    /// The objective's stage (2026-12-24): far from feasibility the
    /// multipliers are poor estimates, and the steps with the objective's
    /// Hessian alone went as far as the exact ones (the default gait in 11
    /// iterations either way) for a fraction of the evaluation, the block
    /// Hessians being most of it; see BENCHMARKS.md.
    Adaptive {
        threshold: f64,
        objective_only_above: f64,
    },
}

impl Default for Curvature {
    fn default() -> Self {
        Curvature::Adaptive {
            threshold: 1e-2,
            objective_only_above: 1e-1,
        }
    }
}

/// The blocks' exact Hessians of the last [`Nlp::hessian_values`] call
/// (the point is the evaluation cache's), for the projection that may
/// follow at the same arguments.
///
/// [`Nlp::hessian_values`]: crate::sqp::Nlp::hessian_values
pub(crate) struct LastHessians {
    obj_factor: f64,
    lambda: Vec<f64>,
    blocks: Vec<Option<DMatrix<f64>>>,
}

impl DirconNlp {
    /// `obj_factor hess f + sum lambda_i hess c_i`, exact or projected as
    /// [`Curvature`] says, into `values` (the Hessian structure's order).
    pub(super) fn lagrangian_hessian(
        &mut self,
        z: &[f64],
        obj_factor: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) {
        self.ensure(z);
        let no = self.objective_hessian(z, obj_factor, values);
        if self.objective_only_here() {
            values[no..].fill(0.0);
            self.last_hessians = None;
            return;
        }
        let exact = self.block_hessians(lambda);
        if self.curvature == Curvature::BlockProjected {
            let projected = self.projected(&exact);
            self.scatter_blocks(&projected, &mut values[no..]);
            return;
        }
        self.scatter_blocks(&exact, &mut values[no..]);
        if matches!(self.curvature, Curvature::Adaptive { .. }) {
            self.last_hessians = Some(LastHessians {
                obj_factor,
                lambda: lambda.to_vec(),
                blocks: exact,
            });
        }
    }

    /// The projected stand-in for the interior-point QPs (see
    /// [`Curvature::Adaptive`]); `false` when they get the Hessian itself.
    /// With `elastic` (the solver's elastic mode: the linearisations were
    /// inconsistent) the projection replaces the objective's stage too:
    /// there the step is about the violation, and with the objective's
    /// curvature alone the 2 m stride took 49 iterations to be told
    /// infeasible instead of 24 (measured 2026-12-24).
    pub(super) fn convex_lagrangian_hessian(
        &mut self,
        z: &[f64],
        obj_factor: f64,
        lambda: &[f64],
        elastic: bool,
        values: &mut [f64],
    ) -> bool {
        let Curvature::Adaptive { threshold, .. } = self.curvature else {
            return false;
        };
        self.ensure(z);
        let objective_only = !elastic && self.objective_only_here();
        if objective_only || !self.some_residual_exceeds(threshold) {
            return false;
        }
        let cached = self
            .last_hessians
            .as_ref()
            .is_some_and(|l| l.obj_factor == obj_factor && l.lambda == lambda);
        let exact = match self.last_hessians.take() {
            Some(l) if cached => l.blocks,
            _ => self.block_hessians(lambda),
        };
        let no = self.objective_hessian(z, obj_factor, values);
        let projected = self.projected(&exact);
        self.scatter_blocks(&projected, &mut values[no..]);
        self.last_hessians = Some(LastHessians {
            obj_factor,
            lambda: lambda.to_vec(),
            blocks: exact,
        });
        true
    }

    /// The objective's part, first in the structure; returns its length.
    fn objective_hessian(&self, z: &[f64], obj_factor: f64, values: &mut [f64]) -> usize {
        self.problem.objective.hessian_values(z, obj_factor, values)
    }

    /// Whether the Hessian at the cached point is the objective's alone.
    fn objective_only_here(&self) -> bool {
        match self.curvature {
            Curvature::ObjectiveOnly => true,
            Curvature::Adaptive {
                objective_only_above,
                ..
            } => self.some_residual_exceeds(objective_only_above),
            Curvature::Exact | Curvature::BlockProjected => false,
        }
    }

    /// Whether some block's residual is outside its bounds by more than
    /// `threshold` at the cached point.
    fn some_residual_exceeds(&self, threshold: f64) -> bool {
        self.evals.iter().zip(&self.problem.blocks).any(|(ev, b)| {
            ev.r.iter()
                .zip(b.lower.iter().zip(&b.upper))
                .any(|(&r, (&lo, &hi))| lo - r > threshold || r - hi > threshold)
        })
    }

    /// Every block's exact Hessian `sum_r mu_r d2 r / dz2` at the cached
    /// point (`None` where its multipliers are all zero).
    fn block_hessians(&mut self, lambda: &[f64]) -> Vec<Option<DMatrix<f64>>> {
        let mut rows = Vec::with_capacity(self.evals.len());
        let mut row = 0;
        for ev in &self.evals {
            rows.push(row..row + ev.r.len());
            row += ev.r.len();
        }
        let (problem, evals, sparsity) = (&self.problem, &self.evals, &self.sparsity);
        on_threads(&mut self.hessian_workspaces, evals.len(), |ws, b| {
            let mu = &lambda[rows[b].clone()];
            if mu.iter().all(|m| *m == 0.0) {
                return None;
            }
            Some(problem.block_hessian(ws, b, &evals[b], mu, &sparsity[b].hessian))
        })
    }

    /// Each block's Hessian projected onto the positive semidefinite cone
    /// on its live variables.
    fn projected(&mut self, blocks: &[Option<DMatrix<f64>>]) -> Vec<Option<DMatrix<f64>>> {
        let sparsity = &self.sparsity;
        on_threads(&mut self.hessian_workspaces, blocks.len(), |_, b| {
            blocks[b]
                .as_ref()
                .map(|h| project_psd(h, &sparsity[b].hessian.live))
        })
    }

    /// The blocks' stored entries, in the structure's order.
    fn scatter_blocks(&self, blocks: &[Option<DMatrix<f64>>], values: &mut [f64]) {
        let mut k = 0;
        for (h, sp) in blocks.iter().zip(&self.sparsity) {
            for &(i, j) in &sp.hessian.entries {
                values[k] = h.as_ref().map_or(0.0, |h| h[(i, j)]);
                k += 1;
            }
        }
    }
}

/// `f(workspace, b)` for every block `b < nb`, one thread per workspace:
/// thread `t` takes blocks `t, t + threads, ...`, because the blocks come in
/// runs of one kind (a mode's dynamics, then its collocation, ...) whose
/// costs differ severalfold, and contiguous halves did not balance.
fn on_threads<F>(workspaces: &mut [HessianWorkspace], nb: usize, f: F) -> Vec<Option<DMatrix<f64>>>
where
    F: Fn(&mut HessianWorkspace, usize) -> Option<DMatrix<f64>> + Sync,
{
    let threads = workspaces.len().max(1);
    let mut out: Vec<Option<DMatrix<f64>>> = vec![None; nb];
    std::thread::scope(|scope| {
        let f = &f;
        let handles: Vec<_> = workspaces
            .iter_mut()
            .enumerate()
            .map(|(t, ws)| {
                scope.spawn(move || {
                    (t..nb)
                        .step_by(threads)
                        .map(|b| (b, f(ws, b)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for handle in handles {
            for (b, h) in handle.join().expect("a Hessian thread panicked") {
                out[b] = h;
            }
        }
    });
    out
}
