//! Initial constraint multipliers by least squares (faer): the `lambda`
//! minimising `|g + J_A' lambda|` over the equality rows and the rows
//! active or violated at the initial point, from the fixed-structure KKT
//! system with `W = I`.  The exact-Hessian path needs multipliers from the
//! first iteration on (the Hessian of the Lagrangian depends on them);
//! zeros would give the first QP the objective's curvature only.  As in
//! IPOPT, an estimate larger than `max_initial_multiplier` is discarded.

use super::super::problem::BoundKind;
use super::super::qp::{Active, ActiveSet};
use super::solver::Run;
use super::traits::IterationLog;

impl Run<'_> {
    pub(crate) fn least_squares_multipliers<L: IterationLog>(&mut self, log: &mut L) {
        let s = self.s;
        let mut active = ActiveSet {
            rows: vec![Active::No; s.m],
            vars: vec![Active::No; s.n],
        };
        for i in 0..s.m {
            let (c, lo, up) = (self.it.c[i], self.con_lower[i], self.con_upper[i]);
            let near = |b: f64| (c - b).abs() <= 1e-8 * (1.0 + b.abs());
            active.rows[i] = match s.con_kind[i] {
                BoundKind::Equal => Active::Equal,
                BoundKind::Free => Active::No,
                kind if kind.has_upper() && (c >= up || near(up)) => Active::Upper,
                kind if kind.has_lower() && (c <= lo || near(lo)) => Active::Lower,
                _ => Active::No,
            };
        }
        if active.rows.iter().all(|a| *a == Active::No) {
            return;
        }
        let w = self.diagonal_metric(|_| 1.0);
        let (zeros_m, zeros_n) = (vec![0.0; s.m], vec![0.0; s.n]);
        let grad = std::mem::take(&mut self.it.grad);
        let solution = self.solve_least_change(&w, &active, &grad, &zeros_m, &zeros_n);
        self.it.grad = grad;
        let Some(sol) = solution else {
            log.message(
                0,
                "least-squares multipliers: KKT system singular, starting from zero",
            );
            return;
        };
        let mut lambda = sol.y;
        for (l, a) in lambda.iter_mut().zip(&active.rows) {
            match a {
                Active::Upper => *l = l.max(0.0),
                Active::Lower => *l = l.min(0.0),
                _ => {}
            }
        }
        let largest = lambda.iter().fold(0.0f64, |a, l| a.max(l.abs()));
        if largest > self.settings().max_initial_multiplier {
            log.message(
                0,
                &format!("least-squares multipliers too large ({largest:.2e}): starting from zero"),
            );
            return;
        }
        self.it.lambda = lambda;
    }
}
