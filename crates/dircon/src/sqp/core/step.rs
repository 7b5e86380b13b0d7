//! Computing the search direction: which subproblem, in which order.
//!
//! 1. The equality-QP shortcut on the last step's active set (faer), when
//!    enabled: one sparse LDL^T, verified as a QP solution.
//! 2. Otherwise the Clarabel QP with the convexified Hessian (the caller's
//!    convex stand-in when it has one, `Nlp::convex_hessian_values`, from
//!    here to the end of the iteration).  An unbounded
//!    QP (a positive semidefinite Hessian with a descent direction along
//!    its null space) gets a larger shift and is solved again.
//! 3. If the linearisation is inconsistent (Clarabel: primal infeasible) or
//!    the QP fails, the elastic QP, with its penalty steered so that the
//!    step achieves a fair share of the best possible reduction of the
//!    linearised violation (Byrd, Nocedal & Waltz's steering rule); that
//!    best reduction comes from the feasibility QP (solved only for a step
//!    that removes less than that fraction of the whole violation), and when
//!    it is nil while the constraints are violated, the point is a
//!    stationary point of the violation: local infeasibility.
//!
//! After two inconsistent linearisations in a row the step starts at 3
//! (`StepMode::Elastic`, chosen by the line search's caller).

use super::super::convexify::QpHessian;
use super::super::eqp::{EqpData, linearized_violation, model_value, solve_eqp};
use super::super::error::SqpError;
use super::super::evaluator::Evaluator;
use super::super::info::{StepSource, Stopwatch};
use super::super::pattern::{dot, norm_inf};
use super::super::problem::Nlp;
use super::super::qp::{ActiveSet, ClarabelQp, QpData, QpObjective, QpSolution, QpStatus};
use super::super::solution::SqpStatus;
use super::iterate::Iterate;
use super::solver::Run;
use super::traits::{IterationLog, MeritFunction, QpSubproblem};

/// A search direction and what the line search needs to judge it.
pub(crate) struct Step {
    pub d: Vec<f64>,
    pub lambda: Vec<f64>,
    pub mu: Vec<f64>,
    pub active: ActiveSet,
    pub source: StepSource,
    /// `g'd`.
    pub gd: f64,
    /// `1/2 d'Hd` with the unshifted model Hessian.
    pub curvature: f64,
    /// `V_lin(d)`.
    pub lin_violation: f64,
    /// Hessian shift used.
    pub regularization: f64,
    /// The model Hessian plus the step's shift, on the model-Hessian
    /// pattern (the second-order correction's `W`).
    pub w: Vec<f64>,
    /// Whether the KKT system is still factored with `w` and `active`.
    pub kkt_factored: bool,
    pub qp_iterations: u32,
    pub qp_seconds: f64,
    /// Hessian shifts the shortcut's first factorisation tried (0: not a
    /// shortcut step).
    pub shift_trials: u32,
}

/// Which subproblems a step may come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum StepMode {
    /// Shortcut, then Clarabel QP, then elastic QP.
    Any,
    /// Clarabel QP, then elastic QP.
    NoShortcut,
    /// Elastic QP only.
    Elastic,
}

/// What the step computation found.
pub(crate) enum StepOutcome {
    Step(Step),
    LocallyInfeasible,
    Failed(SqpStatus),
}

/// The QP at iterate `it` with Hessian values `hess` (on the pattern the
/// subproblem expects), as the shortcut and Clarabel both read it.
fn qp_data<'a>(
    it: &'a Iterate,
    con_lower: &'a [f64],
    con_upper: &'a [f64],
    hess: &'a [f64],
) -> QpData<'a> {
    QpData {
        z: &it.z,
        grad: &it.grad,
        c: &it.c,
        jac: &it.jac,
        hess,
        con_lower,
        con_upper,
    }
}

impl Run<'_> {
    /// `V_lin(d)` at the current iterate.
    fn linearized_violation(&mut self, d: &[f64]) -> f64 {
        linearized_violation(
            &self.s.jac,
            &self.it.jac,
            &self.it.c,
            d,
            &self.con_lower,
            &self.con_upper,
            &mut self.scratch_m,
        )
    }

    /// QP tolerance for the current KKT error.
    fn qp_tolerance(&self) -> f64 {
        let q = &self.settings().qp;
        (q.forcing * self.residuals.error()).clamp(q.tol_tight, q.tol_loose)
    }

    /// Computes a step; `min_delta` forces a Hessian shift (line-search
    /// retries), `mode` chooses the subproblems allowed.
    pub fn compute_step<P: Nlp, L: IterationLog>(
        &mut self,
        eval: &mut Evaluator<'_, P>,
        min_delta: f64,
        mode: StepMode,
        log: &mut L,
    ) -> Result<StepOutcome, SqpError> {
        let always_elastic = self.settings().qp.always_elastic || mode == StepMode::Elastic;
        let allow_eqp = mode == StepMode::Any && self.settings().eqp.enabled;
        if allow_eqp
            && !always_elastic
            && let Some(step) = self.try_eqp(log)
        {
            return Ok(StepOutcome::Step(step));
        }
        self.use_convex_hessian(eval, mode == StepMode::Elastic)?;
        let tol = self.qp_tolerance();
        let mut p = vec![0.0; self.solver.convexifier.nnz()];
        let mut delta_min = min_delta;
        let scale = self
            .solver
            .hess_pattern
            .diag_slot
            .iter()
            .fold(1.0f64, |a, &s| a.max(self.hess_csc[s].abs()));
        let mut qp_seconds = 0.0;
        let mut qp_iterations = 0;
        for _ in 0..6 {
            let sw = Stopwatch::start();
            let reg = self.settings().regularization;
            let found = self.solver.convexifier.convexify(
                &self.hess_csc,
                &self.it.jac,
                delta_min,
                !always_elastic,
                &reg,
                &mut p,
            );
            sw.stop_into(&mut self.info.linalg_time);
            self.info.counters.convexify_factorizations = self.solver.convexifier.factorizations;
            let Some(found) = found else {
                log.message(self.iteration, "Hessian shift exceeds its maximum");
                return Ok(StepOutcome::Failed(SqpStatus::QpFailure));
            };
            let delta = found.delta;
            if found.sigma > 0.0 || delta > 0.0 {
                log.message(
                    self.iteration,
                    &format!(
                        "QP Hessian: + {:.2e} J_E'J_E + {:.2e} I",
                        found.sigma, delta
                    ),
                );
            }
            if always_elastic {
                return self.elastic_step(p, delta, tol, qp_seconds, qp_iterations, log);
            }
            let sol = self.solve_clarabel(false, &p, QpObjective::Model { penalty: 0.0 }, tol)?;
            self.info.counters.qp_solves += 1;
            qp_seconds += sol.build_seconds + sol.solve_seconds;
            qp_iterations += sol.iterations;
            match sol.status {
                QpStatus::Solved => {
                    // A shortcut without a shift of its own (none yet, or
                    // faded to zero) starts from this step's: when the QP Hessian `H + sigma J_E'J_E +
                    // delta I` is positive definite, `H + delta I` is so
                    // on the null space of the equality rows, and so on
                    // the smaller one of any active set, which is the
                    // inertia the shortcut needs (for the same `H`; the
                    // next iterate's is near). That saves factoring the
                    // shifts below it: on the default gait the first
                    // shortcut step tried 0, 1e-4 and 1e-2 before this
                    // step's 1. A shift of the shortcut's own is kept:
                    // replacing it too took seeds 1-20 719 factorisations
                    // of the shortcut's matrix instead of 648 (measured).
                    if self.eqp_shift_start == 0.0 {
                        self.eqp_shift_start = delta;
                    }
                    let step =
                        self.step_from_qp(sol, p, delta, StepSource::Qp, qp_seconds, qp_iterations);
                    return Ok(StepOutcome::Step(step));
                }
                QpStatus::Unbounded => {
                    log.message(self.iteration, "QP unbounded: larger Hessian shift");
                    delta_min = (delta * 100.0).max(self.settings().regularization.first * scale);
                }
                QpStatus::Infeasible | QpStatus::Failed => {
                    log.message(
                        self.iteration,
                        &format!(
                            "QP {:?} ({:?}): elastic mode",
                            sol.status, sol.clarabel_status
                        ),
                    );
                    // The elastic QP relaxes the equalities: sigma J'J is no
                    // longer exact there, so convexify by the shift alone.
                    let sw = Stopwatch::start();
                    let found = self.solver.convexifier.convexify(
                        &self.hess_csc,
                        &self.it.jac,
                        delta_min,
                        false,
                        &reg,
                        &mut p,
                    );
                    sw.stop_into(&mut self.info.linalg_time);
                    let Some(found) = found else {
                        return Ok(StepOutcome::Failed(SqpStatus::QpFailure));
                    };
                    return self.elastic_step(p, found.delta, tol, qp_seconds, qp_iterations, log);
                }
            }
        }
        Ok(StepOutcome::Failed(SqpStatus::QpFailure))
    }

    /// The shortcut, if it verifies.
    fn try_eqp<L: IterationLog>(&mut self, log: &mut L) -> Option<Step> {
        let guess = self.guess.clone()?;
        let sw = Stopwatch::start();
        let mut w = vec![0.0; self.hess_csc.len()];
        let settings = self.settings().clone();
        let data = EqpData {
            qp: qp_data(&self.it, &self.con_lower, &self.con_upper, &self.hess_csc),
            hess_diag: &self.solver.hess_pattern.diag_slot,
            lambda: &self.it.lambda,
        };
        let result = solve_eqp(
            &mut self.solver.kkt,
            self.s,
            &data,
            &guess,
            &settings.eqp,
            &settings.regularization,
            &mut w,
            self.eqp_shift_start,
        );
        let seconds = sw.stop_into(&mut self.info.linalg_time).as_secs_f64();
        let e = match result {
            Ok(e) => e,
            Err(why) => {
                self.info.counters.eqp_fallbacks += 1;
                log.message(
                    self.iteration,
                    &format!("equality-QP guess rejected ({why:?}): Clarabel"),
                );
                return None;
            }
        };
        self.eqp_shift_start = if e.delta < settings.regularization.min {
            0.0
        } else {
            e.delta * settings.eqp.shift_decrease
        };
        self.info.counters.eqp_steps += 1;
        let (gd, curvature) = self.model_terms(&e.d);
        let lin_violation = self.linearized_violation(&e.d);
        if e.corrections > 0 {
            log.message(
                self.iteration,
                &format!("equality QP verified after {} correction(s)", e.corrections),
            );
        }
        Some(Step {
            d: e.d,
            lambda: e.lambda,
            mu: e.mu,
            active: e.active,
            source: StepSource::Eqp,
            gd,
            curvature,
            lin_violation,
            regularization: e.delta,
            w,
            kkt_factored: true,
            qp_iterations: 0,
            qp_seconds: seconds,
            shift_trials: e.shift_trials,
        })
    }

    /// Assembles and solves one Clarabel QP (normal or elastic form).
    pub fn solve_clarabel(
        &mut self,
        elastic: bool,
        p: &[f64],
        objective: QpObjective,
        tol: f64,
    ) -> Result<QpSolution, SqpError> {
        let time_left = self.time_left();
        let s = self.s;
        if elastic && self.solver.elastic_qp.is_none() {
            let settings = self.solver.settings.qp;
            self.solver.elastic_qp = Some(ClarabelQp::new(
                s,
                &self.solver.convexifier.qp_hessian,
                true,
                &settings,
            ));
        }
        let data = qp_data(&self.it, &self.con_lower, &self.con_upper, p);
        let qp: &mut ClarabelQp = if elastic {
            match self.solver.elastic_qp.as_mut() {
                Some(qp) => qp,
                None => return Err(SqpError::QpSetup("elastic QP missing".into())),
            }
        } else {
            &mut self.solver.qp
        };
        let sw = Stopwatch::start();
        QpSubproblem::assemble(qp, s, &data, objective);
        sw.stop_into(&mut self.info.qp_build_time);
        let sol = QpSubproblem::solve(qp, tol, time_left)?;
        self.info.qp_build_time += std::time::Duration::from_secs_f64(sol.build_seconds.max(0.0));
        self.info.qp_solve_time += std::time::Duration::from_secs_f64(sol.solve_seconds);
        self.info.counters.qp_iterations += sol.iterations as usize;
        Ok(sol)
    }

    fn step_from_qp(
        &mut self,
        sol: QpSolution,
        _p: Vec<f64>,
        delta: f64,
        source: StepSource,
        qp_seconds: f64,
        qp_iterations: u32,
    ) -> Step {
        let (gd, curvature) = self.model_terms(&sol.d);
        let mut w = vec![0.0; self.hess_csc.len()];
        QpHessian::shifted_model(&self.solver.hess_pattern, &self.hess_csc, delta, &mut w);
        let lin_violation = self.linearized_violation(&sol.d);
        Step {
            d: sol.d,
            lambda: sol.lambda,
            mu: sol.mu,
            active: sol.active,
            source,
            gd,
            curvature,
            lin_violation,
            regularization: delta,
            w,
            kkt_factored: false,
            qp_iterations,
            qp_seconds,
            shift_trials: 0,
        }
    }

    /// `(g'd, 1/2 d'Hd)` with the unshifted model Hessian.
    fn model_terms(&mut self, d: &[f64]) -> (f64, f64) {
        let q = model_value(
            &self.solver.hess_pattern.csc,
            &self.hess_csc,
            &self.it.grad,
            d,
            &mut self.scratch_n,
        );
        let gd = dot(&self.it.grad, d);
        (gd, q - gd)
    }

    /// The best achievable reduction of the linearised violation and the
    /// stationarity of the violation: solves the feasibility QP.
    /// Returns `(best_reduction, |d_feas|_inf)`, or `None` if it failed.
    pub fn feasibility_measure(
        &mut self,
        tol: f64,
    ) -> Result<Option<(f64, f64, QpSolution)>, SqpError> {
        let empty = vec![0.0; self.solver.convexifier.nnz()];
        let sol =
            self.solve_clarabel(true, &empty, QpObjective::Feasibility { delta: 1.0 }, tol)?;
        self.info.counters.feasibility_solves += 1;
        if sol.status != QpStatus::Solved {
            return Ok(None);
        }
        let lin = self.linearized_violation(&sol.d);
        Ok(Some((self.it.violation - lin, norm_inf(&sol.d), sol)))
    }

    /// Whether the current point is a stationary point of the violation
    /// with the constraints violated.
    pub fn is_infeasible_stationary(&self, best_reduction: f64, d_feas: f64) -> bool {
        let st = self.settings();
        self.residuals.inf_pr > st.tol_primal
            && (d_feas <= st.tol_infeasibility
                || best_reduction <= 1e-12 * self.it.violation.max(1.0))
    }

    /// The best reduction of the linearised violation (the feasibility
    /// QP's), its time and iterations added to the step's; `Err` with the
    /// outcome that ends the step when that QP fails or finds the point a
    /// stationary point of the violation.
    fn best_reduction<L: IterationLog>(
        &mut self,
        tol: f64,
        qp_seconds: &mut f64,
        qp_iterations: &mut u32,
        log: &mut L,
    ) -> Result<Result<f64, StepOutcome>, SqpError> {
        let Some((best, d_feas, feas)) = self.feasibility_measure(tol)? else {
            log.message(self.iteration, "feasibility QP failed");
            return Ok(Err(StepOutcome::Failed(SqpStatus::QpFailure)));
        };
        *qp_seconds += feas.build_seconds + feas.solve_seconds;
        *qp_iterations += feas.iterations;
        if self.is_infeasible_stationary(best, d_feas) {
            log.message(
                self.iteration,
                &format!("no step reduces the violation (best {best:.2e}, |d| {d_feas:.2e}): locally infeasible"),
            );
            return Ok(Err(StepOutcome::LocallyInfeasible));
        }
        Ok(Ok(best))
    }

    fn elastic_step<L: IterationLog>(
        &mut self,
        p: Vec<f64>,
        delta: f64,
        tol: f64,
        mut qp_seconds: f64,
        mut qp_iterations: u32,
        log: &mut L,
    ) -> Result<StepOutcome, SqpError> {
        let pen = self.settings().penalty;
        let mut nu = self.merit.penalty();
        // The best reduction is at most the whole violation, so a step that
        // removes the steering fraction of the whole violation meets the
        // rule whatever the best is: the feasibility QP (an elastic-size
        // Clarabel solve, 15-20 iterations on the gait) runs only for a
        // step that falls short.
        let mut best_known: Option<f64> = None;
        let mut accepted = None;
        for _ in 0..8 {
            let sol = self.solve_clarabel(true, &p, QpObjective::Model { penalty: nu }, tol)?;
            self.info.counters.elastic_solves += 1;
            qp_seconds += sol.build_seconds + sol.solve_seconds;
            qp_iterations += sol.iterations;
            if sol.status != QpStatus::Solved {
                log.message(
                    self.iteration,
                    &format!("elastic QP {:?}", sol.clarabel_status),
                );
                return Ok(StepOutcome::Failed(SqpStatus::QpFailure));
            }
            let lin = self.linearized_violation(&sol.d);
            let reduction = self.it.violation - lin;
            accepted = Some(sol);
            if reduction >= pen.steering_fraction * self.it.violation {
                break;
            }
            let best = match best_known {
                Some(best) => best,
                None => match self.best_reduction(tol, &mut qp_seconds, &mut qp_iterations, log)? {
                    Ok(found) => *best_known.insert(found),
                    Err(outcome) => return Ok(outcome),
                },
            };
            if reduction >= pen.steering_fraction * best || nu >= pen.max {
                break;
            }
            nu = (nu * 10.0).min(pen.max);
        }
        let Some(sol) = accepted else {
            return Ok(StepOutcome::Failed(SqpStatus::QpFailure));
        };
        if nu > self.merit.penalty() {
            log.message(
                self.iteration,
                &format!("elastic penalty steered to {nu:.2e}"),
            );
            self.merit.set_penalty(nu);
        }
        let step = self.step_from_qp(
            sol,
            p,
            delta,
            StepSource::ElasticQp,
            qp_seconds,
            qp_iterations,
        );
        Ok(StepOutcome::Step(step))
    }
}
