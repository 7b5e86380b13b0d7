//! A cold initial point moved towards the equality constraints before the
//! first iteration: a few Gauss-Newton steps, each the least-change step
//! `min d'Wd  s.t.  J_E d = l_E - c_E` from the fixed-structure KKT system
//! (the equality rows active, fixed variables pinned), clipped into the
//! bounds, halved until it lowers the equality rows' l1 violation by a
//! tenth of its length, and not taken when no halving does.
//!
//! `W` measures each bounded variable in units of its range, the scale a
//! guess's error is naturally measured in (a noisy guess's noise, a
//! guess's wrong posture), and leaves the others in their own units.
//!
//! Why: a start far from the equality manifold (the gait's seeded guesses)
//! has a first QP whose linearisation is often inconsistent with the
//! inequality rows, and early shortcut guesses that cannot be met; the
//! elastic QPs and Clarabel fallbacks that follow are most of such a
//! start's time. On the gait the projection took seeds 1-20 from 292
//! iterations to 230 and 21-40 from 294 to 248 (BENCHMARKS.md); the
//! walking guess, whose violation no step of it lowers, is left as it is.

use super::super::eqp::targets;
use super::super::error::SqpError;
use super::super::evaluator::Evaluator;
use super::super::problem::{BoundKind, Nlp};
use super::super::qp::{Active, ActiveSet};
use super::iterate::project;
use super::solver::Run;
use super::traits::IterationLog;

/// Fraction of the equality violation a full projection step must remove
/// (scaled by the step length for a shorter one).
const REQUIRED_DECREASE: f64 = 0.1;
/// Step lengths tried per projection step: 1, 1/2, 1/4, 1/8.
const STEP_LENGTHS: usize = 4;

/// How the projection holds a row or variable of `kind`: equality rows
/// met, fixed variables pinned, everything else free.
fn pinned(kind: &BoundKind) -> Active {
    match kind {
        BoundKind::Equal => Active::Equal,
        _ => Active::No,
    }
}

impl Run<'_> {
    /// The equality rows' l1 violation of the scaled constraint values `c`.
    fn equality_violation(&self, c: &[f64]) -> f64 {
        (0..self.s.m)
            .filter(|&i| self.s.con_kind[i] == BoundKind::Equal)
            .map(|i| (c[i] - self.con_lower[i]).abs())
            .sum()
    }

    /// Up to `steps` projection steps from `it.z`, with the scaled `it.c`
    /// and `it.jac` at it on entry and at the point reached on return;
    /// returns whether the point moved.
    pub(crate) fn project_onto_equalities<P: Nlp, L: IterationLog>(
        &mut self,
        eval: &mut Evaluator<'_, P>,
        steps: usize,
        log: &mut L,
    ) -> Result<bool, SqpError> {
        let s = self.s;
        let active = ActiveSet {
            rows: s.con_kind.iter().map(pinned).collect(),
            vars: s.var_kind.iter().map(pinned).collect(),
        };
        let w = self.diagonal_metric(|j| {
            let range = s.var_upper[j] - s.var_lower[j];
            if range.is_finite() && range > 0.0 {
                1.0 / (range * range)
            } else {
                1.0
            }
        });
        let zeros_n = vec![0.0; s.n];
        let mut z = vec![0.0; s.n];
        let mut c_trial = vec![0.0; s.m];
        let mut violation = self.equality_violation(&self.it.c);
        let mut moved = false;
        for step in 0..steps {
            if violation <= self.settings().tol_primal {
                break;
            }
            let (r, t) = targets(
                s,
                &active,
                &self.it.z,
                &self.it.c,
                &self.con_lower,
                &self.con_upper,
            );
            let solution = self.solve_least_change(&w, &active, &zeros_n, &r, &t);
            let Some(sol) = solution else {
                log.message(0, "projection: KKT system singular, start kept");
                break;
            };
            let mut accepted = None;
            let mut alpha = 1.0;
            for _ in 0..STEP_LENGTHS {
                for ((zj, &z0), &d) in z.iter_mut().zip(&self.it.z).zip(&sol.d) {
                    *zj = z0 + alpha * d;
                }
                project(&mut z, &s.var_lower, &s.var_upper);
                eval.constraints(&z, &mut c_trial)?;
                let trial = self.equality_violation(&c_trial);
                if trial <= (1.0 - REQUIRED_DECREASE * alpha) * violation {
                    accepted = Some(trial);
                    break;
                }
                alpha *= 0.5;
            }
            let Some(trial) = accepted else {
                log.message(
                    0,
                    &format!(
                        "projection step {step}: none lowers the equality violation {violation:.3e}"
                    ),
                );
                break;
            };
            log.message(
                0,
                &format!(
                    "projection step {step} (length {alpha}): equality violation {violation:.3e} -> {trial:.3e}"
                ),
            );
            violation = trial;
            std::mem::swap(&mut self.it.z, &mut z);
            std::mem::swap(&mut self.it.c, &mut c_trial);
            eval.jacobian(&self.it.z, &mut self.it.jac)?;
            self.info.counters.projection_steps += 1;
            moved = true;
        }
        Ok(moved)
    }
}
