//! The fixed-structure KKT system with a diagonal metric `W` in place of
//! the Hessian of the Lagrangian: the least-change problems the solver
//! meets before its first iteration (the least-squares multipliers, with
//! `W = I`, and the projection's steps, with `W` measuring each variable
//! in units of its range).  Written once here so that both build `W` on
//! the same pattern and time their factorisation the same way.

use super::super::info::Stopwatch;
use super::super::kkt::KktSolution;
use super::super::qp::ActiveSet;
use super::solver::Run;

impl Run<'_> {
    /// `W = diag(weight(j))` as values on the solver's Hessian pattern.
    pub(crate) fn diagonal_metric(&self, weight: impl Fn(usize) -> f64) -> Vec<f64> {
        let mut w = vec![0.0; self.hess_csc.len()];
        for (j, &slot) in self.solver.hess_pattern.diag_slot.iter().enumerate() {
            w[slot] = weight(j);
        }
        w
    }

    /// Factors the KKT system of metric `w`, the current Jacobian and
    /// `active`, and solves it for the gradient `g`, the rows' targets `r`
    /// and the pinned variables' targets `t`; `None` when it is singular.
    /// The time counts as linear algebra.
    pub(crate) fn solve_least_change(
        &mut self,
        w: &[f64],
        active: &ActiveSet,
        g: &[f64],
        r: &[f64],
        t: &[f64],
    ) -> Option<KktSolution> {
        let sw = Stopwatch::start();
        let jac = &self.s.jac;
        let kkt = &mut self.solver.kkt;
        kkt.least_change_row_regularization();
        let solution = kkt
            .factor(w, &self.it.jac, jac, active)
            .and_then(|_| kkt.solve(g, r, t, jac, None));
        sw.stop_into(&mut self.info.linalg_time);
        solution
    }
}
