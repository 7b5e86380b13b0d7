//! One SQP iteration after the step is known: penalty update, backtracking
//! line search on the l1 merit function with a second-order correction,
//! and the move to the accepted point.
//!
//! Second-order correction (Maratos effect): when the full step is rejected
//! and did not reduce the violation, the constraint curvature has spoiled
//! it.  The correction re-solves the equality QP on the step's active set
//! with the constraint values replaced by `c(z + d) - J d` (Nocedal &
//! Wright, section 18.3), using the faer KKT factorisation: after a
//! shortcut step it is already factored, so the correction costs one
//! solve; after a Clarabel step it costs one factorisation.

use super::super::eqp::targets;
use super::super::error::SqpError;
use super::super::evaluator::Evaluator;
use super::super::filter::Verdict;
use super::super::info::{IterationRecord, MeritDecision, StepSource, Stopwatch};
use super::super::merit::needed_penalty;
use super::super::merit::violation;
use super::super::pattern::norm_inf;
use super::super::problem::Nlp;
use super::super::settings::Globalization;
use super::super::solution::SqpStatus;
use super::iterate::{TrialPoint, project};
use super::solver::Run;
use super::stagnation::WINDOW as STAGNATION_WINDOW;
use super::step::{Step, StepMode, StepOutcome};
use super::traits::{IterationLog, MeritFunction, ScaledProblem};

/// Inconsistent linearisations in a row after which a step goes straight
/// to the elastic QP: the usual order (the shortcut, then the Clarabel QP
/// that finds the linearisation inconsistent, then the elastic QP) spends
/// its first two subproblems on nothing once the linearisations keep being
/// inconsistent, as they are all along an infeasible problem's solve. An
/// elastic step that needs no slack resets the count. Two, not one: seeds
/// 1, 11 and 20 of the gait begin with a single inconsistent linearisation
/// and a consistent one after it. Measured on the gait's impossible
/// configurations, with the same iterates: a 1 N m torque limit ends
/// infeasible in 23 s instead of 32 s, a 2 m stride in 7.6 s instead of
/// 12 s; the default gait, the baseline and seeds 1-20 are untouched.
const INCONSISTENT_STREAK: usize = 2;

/// An accepted trial point.
struct Accepted {
    trial: TrialPoint,
    alpha: f64,
    backtracks: u32,
    decision: MeritDecision,
}

impl Run<'_> {
    /// Computes a step, searches along it and moves; returns the record of
    /// the iteration or the status that ends the solve.
    pub fn take_step<P: Nlp, L: IterationLog>(
        &mut self,
        eval: &mut Evaluator<'_, P>,
        log: &mut L,
    ) -> Result<Result<IterationRecord, SqpStatus>, SqpError> {
        self.current_hessian(eval)?;
        let filter_mode = self.settings().globalization == Globalization::Filter;
        // Only a violation that matters (above the filter's switching
        // threshold) counts as stagnating.
        if filter_mode
            && self.residuals.inf_pr > self.settings().tol_primal.max(self.filter.theta_min())
        {
            let stagnates = self
                .stagnation
                .observe(self.iteration, self.it.violation, self.it.f);
            if stagnates && self.restoration.is_none() {
                log.message(
                    self.iteration,
                    &format!("no progress on the violation or the objective in {STAGNATION_WINDOW} iterations: restoration"),
                );
                self.restoration = Some(self.it.violation);
            }
        }
        if self.restoration.is_some() {
            // The steps after a restoration phase begin afresh.
            self.inconsistent_streak = 0;
            return self.restoration_step(eval, log);
        }
        let mut min_delta = 0.0;
        let mut mode = if self.inconsistent_streak >= INCONSISTENT_STREAK {
            StepMode::Elastic
        } else {
            StepMode::Any
        };
        for retry in 0..4 {
            let step = match self.compute_step(eval, min_delta, mode, log)? {
                StepOutcome::Step(step) => step,
                StepOutcome::LocallyInfeasible => return Ok(Err(SqpStatus::LocalInfeasibility)),
                StepOutcome::Failed(status) => return Ok(Err(status)),
            };
            if self.converged_with_step_multipliers(eval, &step) {
                log.message(
                    self.iteration,
                    "KKT conditions hold with the QP multipliers",
                );
                return Ok(Err(SqpStatus::Converged));
            }
            let pen = self.settings().penalty;
            let infeas_reduction = self.it.violation - step.lin_violation;
            let max_multiplier = norm_inf(&step.lambda);
            // A consistent but nearly inconsistent linearisation gives a huge
            // step that only an absurd penalty would accept: take the
            // elastic step instead, which trades the two off.
            let needed = needed_penalty(step.gd, step.curvature, infeas_reduction, &pen);
            let merit_mode = self.settings().globalization == Globalization::L1Merit;
            if merit_mode
                && step.source != StepSource::ElasticQp
                && needed > pen.elastic_trigger * self.merit.penalty().max(1.0)
            {
                log.message(
                    self.iteration,
                    &format!("step needs penalty {needed:.2e}: elastic QP instead"),
                );
                mode = StepMode::Elastic;
                continue;
            }
            // Under the filter the penalty is only the elastic slacks' price,
            // set by the steering rule.
            let pred = match self.settings().globalization {
                Globalization::L1Merit => self.merit.update_penalty(
                    step.gd,
                    step.curvature,
                    infeas_reduction,
                    max_multiplier,
                    &pen,
                ),
                Globalization::Filter => 0.0,
            };
            if let Some(acc) = self.line_search(eval, &step, pred, log)? {
                self.inconsistent_streak = match step.source {
                    StepSource::ElasticQp if step.lin_violation > self.settings().tol_primal => {
                        self.inconsistent_streak + 1
                    }
                    _ => 0,
                };
                let record = self.accept(eval, step, acc)?;
                return Ok(Ok(record));
            }
            if filter_mode && self.residuals.inf_pr > self.settings().tol_primal {
                log.message(self.iteration, "line search failed: restoration");
                self.restoration = Some(self.it.violation);
                return self.restoration_step(eval, log);
            }
            log.message(
                self.iteration,
                &format!(
                    "line search failed (retry {}): larger Hessian shift, no shortcut",
                    retry + 1
                ),
            );
            let scale = self
                .solver
                .hess_pattern
                .diag_slot
                .iter()
                .fold(1.0f64, |a, &s| a.max(self.hess_csc[s].abs()));
            min_delta = (step.regularization * 10.0)
                .max(self.settings().regularization.first * scale * 10f64.powi(retry));
            mode = match self.settings().globalization {
                // A restoration-like step: elastic, with the penalty steered
                // afresh from its initial value.
                Globalization::Filter
                    if self.it.violation > 0.0 && step.source != StepSource::ElasticQp =>
                {
                    self.merit.set_penalty(pen.initial);
                    StepMode::Elastic
                }
                _ if self.it.violation > 0.0 && retry >= 1 => StepMode::Elastic,
                _ => StepMode::NoShortcut,
            };
        }
        if self.residuals.inf_pr > self.settings().tol_primal {
            let tol = self.settings().qp.tol_tight;
            if let Some((best, d_feas, _)) = self.feasibility_measure(tol)?
                && (self.is_infeasible_stationary(best, d_feas) || best <= 1e-8 * self.it.violation)
            {
                return Ok(Err(SqpStatus::LocalInfeasibility));
            }
        }
        Ok(Err(SqpStatus::StepFailure))
    }

    /// One step of the restoration phase: the feasibility QP's step (the
    /// best reduction of the linearised violation, proximal term 1/2|d|^2),
    /// with backtracking on the violation alone.  The phase ends when the
    /// violation has dropped by 10 % since it began and the point is
    /// acceptable to the filter; it ends the solve with local infeasibility
    /// when the violation is stationary.
    fn restoration_step<P: Nlp, L: IterationLog>(
        &mut self,
        eval: &mut Evaluator<'_, P>,
        log: &mut L,
    ) -> Result<Result<IterationRecord, SqpStatus>, SqpError> {
        let tol = self.settings().qp.tol_tight;
        let Some((best, d_feas, sol)) = self.feasibility_measure(tol)? else {
            return Ok(Err(SqpStatus::QpFailure));
        };
        if self.is_infeasible_stationary(best, d_feas) || best <= 1e-10 * self.it.violation.max(1.0)
        {
            log.message(
                self.iteration,
                &format!("restoration: violation stationary (best reduction {best:.2e}, |d| {d_feas:.2e})"),
            );
            return Ok(Err(SqpStatus::LocalInfeasibility));
        }
        let mut alpha = 1.0;
        let mut backtracks = 0;
        let trial = loop {
            let trial = self.trial_point(eval, &sol.d, alpha)?;
            if trial.violation <= self.it.violation - 1e-4 * alpha * best {
                break trial;
            }
            alpha *= 0.5;
            backtracks += 1;
            if alpha < 1e-10 {
                return Ok(Err(SqpStatus::StepFailure));
            }
        };
        let entry = self.restoration.unwrap_or(self.it.violation);
        if trial.violation <= 0.9 * entry && self.filter.acceptable(trial.violation, trial.f) {
            log.message(self.iteration, "restoration ends");
            self.restoration = None;
            self.stagnation
                .restart(self.iteration, trial.violation, trial.f);
        }
        let step = Step {
            d: sol.d,
            lambda: self.it.lambda.clone(),
            mu: self.it.mu.clone(),
            active: sol.active,
            source: StepSource::ElasticQp,
            gd: 0.0,
            curvature: 0.0,
            lin_violation: self.it.violation - best,
            regularization: 0.0,
            w: Vec::new(),
            kkt_factored: false,
            qp_iterations: sol.iterations,
            qp_seconds: sol.build_seconds + sol.solve_seconds,
            shift_trials: 0,
        };
        let accepted = Accepted {
            trial,
            alpha,
            backtracks,
            decision: MeritDecision::Backtracked,
        };
        let record = self.accept(eval, step, accepted)?;
        self.guess = None;
        Ok(Ok(record))
    }

    /// Whether `(z, lambda_QP, mu_QP)` already satisfies the tolerances;
    /// adopts those multipliers if so.
    fn converged_with_step_multipliers<P: Nlp>(
        &mut self,
        eval: &Evaluator<'_, P>,
        step: &Step,
    ) -> bool {
        let saved = (self.it.lambda.clone(), self.it.mu.clone());
        self.it.lambda.copy_from_slice(&step.lambda);
        self.it.mu.copy_from_slice(&step.mu);
        let scaling = eval.scaling().clone();
        let r = self.measure(&scaling);
        if self.converged(&r) {
            self.residuals = r;
            return true;
        }
        self.it.lambda = saved.0;
        self.it.mu = saved.1;
        false
    }

    /// Backtracking; `None` if the step length falls below the minimum.
    fn line_search<P: Nlp, L: IterationLog>(
        &mut self,
        eval: &mut Evaluator<'_, P>,
        step: &Step,
        pred: f64,
        log: &mut L,
    ) -> Result<Option<Accepted>, SqpError> {
        match self.settings().globalization {
            Globalization::Filter => self.filter_line_search(eval, step, log),
            Globalization::L1Merit => self.merit_line_search(eval, step, pred, log),
        }
    }

    /// Backtracking with filter acceptance (halving, as IPOPT).
    fn filter_line_search<P: Nlp, L: IterationLog>(
        &mut self,
        eval: &mut Evaluator<'_, P>,
        step: &Step,
        log: &mut L,
    ) -> Result<Option<Accepted>, SqpError> {
        let fs = self.settings().filter;
        let soc_enabled = self.settings().line_search.second_order_correction;
        let here = (self.it.violation, self.it.f);
        let alpha_min = self
            .filter
            .min_step(here.0, step.gd, &fs)
            .max(self.settings().line_search.min_step);
        let mut alpha = 1.0;
        let mut backtracks = 0;
        loop {
            let trial = self.trial_point(eval, &step.d, alpha)?;
            let verdict = self
                .filter
                .judge(here, (trial.violation, trial.f), alpha, step.gd, &fs);
            if backtracks == 0 {
                log.message(
                    self.iteration,
                    &format!(
                        "full step: f {:.6e} -> {:.6e}, theta {:.3e} -> {:.3e}: {verdict:?}",
                        here.1, trial.f, here.0, trial.violation
                    ),
                );
            }
            let mut accepted = None;
            if verdict != Verdict::Reject {
                let decision = if backtracks == 0 {
                    MeritDecision::Full
                } else {
                    MeritDecision::Backtracked
                };
                accepted = Some((trial, verdict, decision));
            } else if backtracks == 0
                && soc_enabled
                && trial.violation >= here.0
                && let Some(soc) = self.second_order_correction(eval, step, &trial)?
            {
                let v = self
                    .filter
                    .judge(here, (soc.violation, soc.f), 1.0, step.gd, &fs);
                log.message(
                    self.iteration,
                    &format!(
                        "second-order correction: theta {:.3e}: {v:?}",
                        soc.violation
                    ),
                );
                if v != Verdict::Reject {
                    self.info.counters.soc_accepted += 1;
                    accepted = Some((soc, v, MeritDecision::SecondOrderCorrection));
                }
            }
            if let Some((trial, verdict, decision)) = accepted {
                if verdict == Verdict::AcceptFilter {
                    self.filter.augment(here, &fs);
                }
                let alpha = if decision == MeritDecision::SecondOrderCorrection {
                    1.0
                } else {
                    alpha
                };
                return Ok(Some(Accepted {
                    trial,
                    alpha,
                    backtracks,
                    decision,
                }));
            }
            alpha *= 0.5;
            backtracks += 1;
            if alpha < alpha_min {
                return Ok(None);
            }
        }
    }

    /// Backtracking on `phi`; `None` if the step length falls below the minimum.
    fn merit_line_search<P: Nlp, L: IterationLog>(
        &mut self,
        eval: &mut Evaluator<'_, P>,
        step: &Step,
        pred: f64,
        log: &mut L,
    ) -> Result<Option<Accepted>, SqpError> {
        let ls = self.settings().line_search;
        let phi0 = self.merit.value(self.it.f, self.it.violation);
        let slack = 10.0 * f64::EPSILON * phi0.abs().max(1.0);
        let pred = pred.max(0.0);
        let mut alpha = 1.0;
        let mut backtracks = 0;
        loop {
            let trial = self.trial_point(eval, &step.d, alpha)?;
            let phi = self.merit.value(trial.f, trial.violation);
            if backtracks == 0 {
                log.message(
                    self.iteration,
                    &format!(
                        "phi0 {phi0:.6e} pred {pred:.3e} | full step: phi {phi:.6e} f {:.6e} V {:.3e} (V0 {:.3e})",
                        trial.f, trial.violation, self.it.violation
                    ),
                );
            }
            if phi <= phi0 - ls.armijo * alpha * pred + slack {
                let decision = if backtracks == 0 {
                    MeritDecision::Full
                } else {
                    MeritDecision::Backtracked
                };
                return Ok(Some(Accepted {
                    trial,
                    alpha,
                    backtracks,
                    decision,
                }));
            }
            if backtracks == 0
                && ls.second_order_correction
                && trial.violation >= self.it.violation
                && let Some(soc) = self.second_order_correction(eval, step, &trial)?
            {
                let phi_soc = self.merit.value(soc.f, soc.violation);
                log.message(
                    self.iteration,
                    &format!(
                        "second-order correction: phi {phi_soc:.6e} V {:.3e}",
                        soc.violation
                    ),
                );
                if phi_soc <= phi0 - ls.armijo * pred + slack {
                    self.info.counters.soc_accepted += 1;
                    return Ok(Some(Accepted {
                        trial: soc,
                        alpha: 1.0,
                        backtracks: 0,
                        decision: MeritDecision::SecondOrderCorrection,
                    }));
                }
            }
            // Minimiser of the quadratic through phi0, slope -pred and phi.
            let curvature = (phi - phi0 + alpha * pred) / (alpha * alpha);
            let next = if curvature > 0.0 && pred > 0.0 {
                pred / (2.0 * curvature)
            } else {
                0.5 * alpha
            };
            alpha = next.clamp(0.1 * alpha, 0.5 * alpha);
            backtracks += 1;
            if alpha < ls.min_step {
                return Ok(None);
            }
        }
    }

    /// `proj(z + alpha d)` with `f`, `c` and `V` there.
    fn trial_point<P: Nlp>(
        &mut self,
        eval: &mut Evaluator<'_, P>,
        d: &[f64],
        alpha: f64,
    ) -> Result<TrialPoint, SqpError> {
        let mut z: Vec<f64> = self
            .it
            .z
            .iter()
            .zip(d)
            .map(|(z, d)| z + alpha * d)
            .collect();
        project(&mut z, &self.s.var_lower, &self.s.var_upper);
        let f = ScaledProblem::objective(eval, &z)?;
        let mut c = vec![0.0; self.s.m];
        ScaledProblem::constraints(eval, &z, &mut c)?;
        let violation = violation(&c, &self.con_lower, &self.con_upper).0;
        Ok(TrialPoint { z, f, c, violation })
    }

    /// The corrected trial point, or `None` when no correction is possible.
    fn second_order_correction<P: Nlp>(
        &mut self,
        eval: &mut Evaluator<'_, P>,
        step: &Step,
        trial: &TrialPoint,
    ) -> Result<Option<TrialPoint>, SqpError> {
        if step
            .active
            .rows
            .iter()
            .all(|a| *a == super::super::qp::Active::No)
        {
            return Ok(None);
        }
        self.info.counters.soc_tried += 1;
        let sw = Stopwatch::start();
        let kkt = &mut self.solver.kkt;
        if !step.kkt_factored {
            let expected = kkt.expected_inertia();
            let inertia = kkt.factor(&step.w, &self.it.jac, &self.s.jac, &step.active);
            if inertia.map(|i| (i.positive, i.negative)) != Some(expected) {
                sw.stop_into(&mut self.info.linalg_time);
                return Ok(None);
            }
        }
        // c(z + d) - J d in place of c(z).
        self.s.jac.times(&self.it.jac, &step.d, &mut self.scratch_m);
        let c_mod: Vec<f64> = trial
            .c
            .iter()
            .zip(&self.scratch_m)
            .map(|(c, jd)| c - jd)
            .collect();
        let (r, t) = targets(
            self.s,
            &step.active,
            &self.it.z,
            &c_mod,
            &self.con_lower,
            &self.con_upper,
        );
        let sol = kkt.solve(&self.it.grad, &r, &t, &self.s.jac, Some(&step.lambda));
        sw.stop_into(&mut self.info.linalg_time);
        let Some(sol) = sol else {
            return Ok(None);
        };
        let corrected = self.trial_point(eval, &sol.d, 1.0)?;
        Ok(Some(corrected))
    }

    /// Moves to the accepted point and evaluates the derivatives there.
    fn accept<P: Nlp>(
        &mut self,
        eval: &mut Evaluator<'_, P>,
        step: Step,
        acc: Accepted,
    ) -> Result<IterationRecord, SqpError> {
        let alpha = acc.alpha;
        for (l, lq) in self.it.lambda.iter_mut().zip(&step.lambda) {
            *l += alpha * (lq - *l);
        }
        for (m, mq) in self.it.mu.iter_mut().zip(&step.mu) {
            *m += alpha * (mq - *m);
        }
        // Lagrangian gradient at the old point with the new multipliers (BFGS).
        let mut grad_l_old = self.it.grad.clone();
        self.s
            .jac
            .add_transpose_times(&self.it.jac, &self.it.lambda, &mut grad_l_old);
        let z_old = std::mem::replace(&mut self.it.z, acc.trial.z);
        self.it.f = acc.trial.f;
        self.it.c = acc.trial.c;
        self.it.violation = acc.trial.violation;
        ScaledProblem::gradient(eval, &self.it.z, &mut self.it.grad)?;
        ScaledProblem::jacobian(eval, &self.it.z, &mut self.it.jac)?;
        self.refresh_hessian(Some((&z_old, &grad_l_old)));
        let moved: Vec<f64> = self.it.z.iter().zip(&z_old).map(|(a, b)| a - b).collect();
        self.guess = Some(step.active);
        Ok(IterationRecord {
            iter: self.iteration + 1,
            objective: 0.0,
            inf_pr: 0.0,
            inf_du: 0.0,
            complementarity: 0.0,
            step_norm: norm_inf(&moved),
            alpha,
            backtracks: acc.backtracks,
            source: step.source,
            decision: acc.decision,
            qp_iterations: step.qp_iterations,
            qp_seconds: step.qp_seconds,
            shift_trials: step.shift_trials,
            regularization: step.regularization,
            penalty: self.merit.penalty(),
        })
    }
}
