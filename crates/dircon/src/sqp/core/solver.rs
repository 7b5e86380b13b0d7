//! The solver object and the SQP loop.
//!
//! ```text
//!  setup (once per structure):  patterns -> CSC maps, Clarabel layouts,
//!                               faer symbolic factorisations
//!  solve:
//!    z0 projected on the bounds; scaling from the gradients at z0;
//!    optionally a few steps towards the equality rows (projection.rs);
//!    multipliers: warm start, or least squares (faer), or zero
//!    loop
//!      KKT measures at (z, lambda, mu); converged? limits?
//!      step:   equality-QP shortcut on the last active set (faer), else
//!              Clarabel QP with the convexified Hessian, else elastic QP
//!              with the steering rule (or: locally infeasible)
//!      penalty update, line search on the l1 merit (+ second-order correction)
//!      z, lambda, mu updated; derivatives and Hessian at the new point
//! ```

use std::io::Write;
use std::time::{Duration, Instant};

use super::super::convexify::Convexifier;
use super::super::error::SqpError;
use super::super::evaluator::Evaluator;
use super::super::filter::Filter;
use super::super::hessian::HessianModel;
use super::super::info::{Counters, IterationRecord, MeritDecision, SqpInfo, StepSource};
use super::super::info_print::{Banner, Recorder};
use super::super::kkt::KktSystem;
use super::super::merit::{L1Merit, violation};
use super::super::pattern::HessianPattern;
use super::super::problem::{BoundKind, Nlp};
use super::super::qp::{ActiveSet, ClarabelQp};
use super::super::scaling::ScalingFactors;
use super::super::settings::{HessianMode, SqpSettings};
use super::super::solution::{InfeasibilityReport, SqpSolution, SqpStatus, ViolatedConstraint};
use super::super::structure::ProblemStructure;
use super::iterate::{Iterate, project};
use super::residuals::{KktResiduals, kkt_residuals};
use super::stagnation::Stagnation;
use super::traits::{IterationLog, MeritFunction, ScaledProblem};

/// A primal-dual warm start: multipliers in the sign convention of
/// [`Nlp`], unscaled (for instance those of an earlier [`SqpSolution`]).
#[derive(Clone, Copy, Debug)]
pub struct WarmStart<'a> {
    /// One per constraint row.
    pub constraint_multipliers: &'a [f64],
    /// One per variable.
    pub bound_multipliers: &'a [f64],
    /// The scaling to reuse (e.g. [`SqpSolution::scaling`]) instead of
    /// recomputing it at the new initial point: the scaled tolerances then
    /// mean the same as in the earlier solve.
    pub scaling: Option<&'a ScalingFactors>,
}

/// Sizes of the structures built for a problem: QP dimensions and
/// non-zero counts, which grow linearly with the knots of a collocation
/// problem when the solver's per-iteration cost does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct QpStatistics {
    /// QP variables (normal form).
    pub qp_variables: usize,
    /// QP rows (normal form).
    pub qp_rows: usize,
    /// Non-zeros of the QP constraint matrix `A`.
    pub qp_nnz_a: usize,
    /// Non-zeros of the QP Hessian `P` (upper triangle).
    pub qp_nnz_p: usize,
    /// Non-zeros of the equality-QP KKT matrix (upper triangle).
    pub kkt_nnz: usize,
    /// Non-zeros of its LDL^T factor.
    pub kkt_factor_nnz: usize,
}

/// The SQP solver for one problem structure.  Building it does all the
/// symbolic work; [`solve`](Self::solve) can then be called any number of
/// times (new initial points, new bound values), reusing it.
pub struct SqpSolver {
    pub(crate) structure: ProblemStructure,
    pub(crate) settings: SqpSettings,
    pub(crate) hess_pattern: HessianPattern,
    exact_hessian: bool,
    pub(crate) qp: ClarabelQp,
    pub(crate) elastic_qp: Option<ClarabelQp>,
    pub(crate) convexifier: Convexifier,
    pub(crate) kkt: KktSystem,
    log: Box<dyn Write + Send>,
}

impl SqpSolver {
    /// Reads and checks the problem's structure and builds every symbolic
    /// structure.  Fails on bad settings, bad bounds or out-of-range
    /// pattern entries, with an error that says which.
    pub fn new<P: Nlp>(nlp: &P, settings: SqpSettings) -> Result<Self, SqpError> {
        settings.validate()?;
        let structure = ProblemStructure::read(nlp)?;
        let exact_hessian = match settings.hessian {
            HessianMode::Auto => structure.hess_triplets.is_some(),
            HessianMode::Exact => {
                if structure.hess_triplets.is_none() {
                    return Err(SqpError::InvalidSettings {
                        name: "hessian",
                        reason: "HessianMode::Exact, but the problem gives no Hessian structure"
                            .into(),
                    });
                }
                true
            }
            HessianMode::QuasiNewton => false,
        };
        if !exact_hessian && structure.n > settings.max_dense_quasi_newton {
            return Err(SqpError::InvalidSettings {
                name: "hessian",
                reason: format!(
                    "dense quasi-Newton needs n <= max_dense_quasi_newton ({}), n = {}; give a Hessian",
                    settings.max_dense_quasi_newton, structure.n
                ),
            });
        }
        let hess_pattern = match (&structure.hess_triplets, exact_hessian) {
            (Some(t), true) => HessianPattern::new(structure.n, t)?,
            _ => HessianPattern::dense(structure.n),
        };
        let equality_rows: Vec<bool> = structure
            .con_kind
            .iter()
            .map(|k| *k == BoundKind::Equal)
            .collect();
        // The interior-point QP's structures and the shortcut's KKT system
        // are independent, and each was about 15 ms of the gait's set-up
        // (its symbolic factorisations): one on another thread.
        let (qp_parts, kkt) = std::thread::scope(|scope| {
            let kkt = scope.spawn(|| KktSystem::new(&hess_pattern, &structure.jac));
            let qp_parts = Convexifier::new(&hess_pattern, &structure.jac, &equality_rows).map(
                |convexifier| {
                    let qp = ClarabelQp::new(
                        &structure,
                        &convexifier.qp_hessian,
                        settings.qp.always_elastic,
                        &settings.qp,
                    );
                    (convexifier, qp)
                },
            );
            (
                qp_parts,
                kkt.join().expect("the KKT set-up thread panicked"),
            )
        });
        let (convexifier, qp) = qp_parts.map_err(SqpError::QpSetup)?;
        let kkt = kkt.map_err(SqpError::QpSetup)?;
        Ok(Self {
            structure,
            settings,
            hess_pattern,
            exact_hessian,
            qp,
            elastic_qp: None,
            convexifier,
            kkt,
            log: Box::new(std::io::stdout()),
        })
    }

    /// Where the iteration table and summary go (standard output by default).
    pub fn set_log_writer(&mut self, writer: Box<dyn Write + Send>) {
        self.log = writer;
    }

    /// The settings.
    pub fn settings(&self) -> &SqpSettings {
        &self.settings
    }

    /// Changes settings that do not affect the symbolic structures
    /// (tolerances, limits, verbosity, line search, penalty, ...).  The QP
    /// form, the linear solver and the Hessian mode are fixed at `new`.
    pub fn update_settings(&mut self, settings: SqpSettings) -> Result<(), SqpError> {
        settings.validate()?;
        if settings.qp != self.settings.qp
            || settings.hessian != self.settings.hessian
            || settings.max_dense_quasi_newton != self.settings.max_dense_quasi_newton
        {
            return Err(SqpError::InvalidSettings {
                name: "qp",
                reason: "QP settings and the Hessian mode are fixed when the solver is built"
                    .into(),
            });
        }
        self.settings = settings;
        Ok(())
    }

    /// Sizes of the QP and KKT structures.
    pub fn qp_statistics(&self) -> QpStatistics {
        let (qp_nnz_a, qp_nnz_p) = self.qp.nnz();
        let (kkt_nnz, kkt_factor_nnz) = self.kkt.nnz();
        QpStatistics {
            qp_variables: self.qp.num_variables(),
            qp_rows: self.qp.num_rows(),
            qp_nnz_a,
            qp_nnz_p,
            kkt_nnz,
            kkt_factor_nnz,
        }
    }

    /// Solves from `z0` (projected onto the variable bounds), optionally
    /// warm-started with multipliers.
    pub fn solve<P: Nlp>(
        &mut self,
        nlp: &mut P,
        z0: &[f64],
        warm: Option<WarmStart<'_>>,
    ) -> Result<SqpSolution, SqpError> {
        let start = Instant::now();
        self.structure.check_same(nlp)?;
        self.structure.refresh_bounds(nlp);
        let (n, m) = (self.structure.n, self.structure.m);
        check_vector("z0", z0, n)?;
        if let Some(w) = &warm {
            check_vector("constraint multipliers", w.constraint_multipliers, m)?;
            check_vector("bound multipliers", w.bound_multipliers, n)?;
            if let Some(sc) = w.scaling {
                check_vector("warm-start constraint scaling", &sc.constraints, m)?;
                let bad = sc
                    .constraints
                    .iter()
                    .chain([&sc.objective])
                    .any(|v| *v <= 0.0);
                if bad {
                    return Err(SqpError::InvalidSettings {
                        name: "WarmStart::scaling",
                        reason: "scaling factors must be positive".into(),
                    });
                }
            }
        }
        let mut log = std::mem::replace(&mut self.log, Box::new(std::io::sink()));
        let result = self.run(nlp, z0, warm, start, log.as_mut());
        self.log = log;
        result
    }

    fn run<P: Nlp>(
        &mut self,
        nlp: &mut P,
        z0: &[f64],
        warm: Option<WarmStart<'_>>,
        start: Instant,
        out: &mut dyn Write,
    ) -> Result<SqpSolution, SqpError> {
        let structure = self.structure.clone();
        let hess_triplets = structure.hess_triplets.clone().unwrap_or_default();
        let mut eval = Evaluator::new(nlp, &structure.jac, &hess_triplets);
        let mut recorder = Recorder::new(self.settings.verbosity, out);
        let (qp_nnz_a, qp_nnz_p) = self.qp.nnz();
        recorder.banner(&Banner {
            n: structure.n,
            m: structure.m,
            nnz_jac: structure.jac.nnz(),
            nnz_hess: hess_triplets.len(),
            exact_hessian: self.exact_hessian,
            qp_rows: self.qp.num_rows(),
            qp_nnz_a,
            qp_nnz_p,
        });
        let hessian = if self.exact_hessian {
            HessianModel::exact(hess_triplets.len())
        } else {
            HessianModel::bfgs(structure.n)
        };
        self.convexifier.reset();
        let kkt_start = self.kkt.factorizations;
        let mut run = Run::new(self, &structure, hessian, start);
        let outcome = run
            .initialize(&mut eval, z0, warm, &mut recorder)
            .and_then(|_| run.iterate(&mut eval, &mut recorder));
        let status = outcome?;
        run.info.counters = merge_counters(&eval.counters, &run.info.counters);
        run.info.counters.kkt_factorizations = run.solver.kkt.factorizations - kkt_start;
        run.info.eval_time = eval.time;
        let solution = run.finish(&eval, status, &recorder);
        recorder.summary(&solution);
        Ok(SqpSolution {
            history: std::mem::take(&mut recorder.history),
            ..solution
        })
    }
}

fn check_vector(what: &'static str, v: &[f64], len: usize) -> Result<(), SqpError> {
    if v.len() != len {
        return Err(SqpError::DimensionMismatch {
            what: what.to_string(),
            expected: len,
            got: v.len(),
        });
    }
    if let Some(index) = v.iter().position(|x| !x.is_finite()) {
        return Err(SqpError::NonFiniteInput {
            what,
            index,
            value: v[index],
        });
    }
    Ok(())
}

fn merge_counters(eval: &Counters, run: &Counters) -> Counters {
    Counters {
        objective: eval.objective,
        gradient: eval.gradient,
        constraints: eval.constraints,
        jacobian: eval.jacobian,
        hessian: eval.hessian,
        ..run.clone()
    }
}

/// The state of one solve.
pub(crate) struct Run<'s> {
    pub solver: &'s mut SqpSolver,
    pub s: &'s ProblemStructure,
    pub it: Iterate,
    pub con_lower: Vec<f64>,
    pub con_upper: Vec<f64>,
    pub hessian: HessianModel,
    /// The model Hessian on the Hessian pattern, at the current iterate.
    pub hess_csc: Vec<f64>,
    pub merit: L1Merit,
    pub filter: Filter,
    pub info: SqpInfo,
    /// Active set of the last subproblem (the shortcut's guess).
    pub guess: Option<ActiveSet>,
    pub residuals: KktResiduals,
    /// The Hessian shift the shortcut tries first: its own last shift,
    /// faded, or, while that is zero, the shift of the last Clarabel step
    /// (see [`Run::compute_step`]).
    pub eqp_shift_start: f64,
    /// Whether `hess_csc` holds the caller's convex stand-in (see
    /// [`Run::use_convex_hessian`]) rather than the Hessian.
    pub hess_convex: bool,
    /// Whether `hess_csc` (exact mode) is still that of an earlier iterate.
    pub hessian_stale: bool,
    /// In the restoration phase: the violation when it began.
    pub restoration: Option<f64>,
    /// Whether the iterates still make progress while the violation
    /// matters.
    pub stagnation: Stagnation,
    /// Consecutive elastic steps, and the violation when they began.
    pub elastic_streak: usize,
    pub elastic_streak_violation: f64,
    /// Consecutive steps whose linearisation was inconsistent: elastic
    /// steps that kept some slack.
    pub inconsistent_streak: usize,
    pub iteration: usize,
    pub start: Instant,
    pub scratch_n: Vec<f64>,
    pub scratch_m: Vec<f64>,
}

impl<'s> Run<'s> {
    fn new(
        solver: &'s mut SqpSolver,
        s: &'s ProblemStructure,
        hessian: HessianModel,
        start: Instant,
    ) -> Self {
        let nnz_h = solver.hess_pattern.csc.nnz();
        let merit = L1Merit::new(&solver.settings.penalty);
        Self {
            it: Iterate::new(s.n, s.m, s.jac.nnz()),
            con_lower: s.con_lower.clone(),
            con_upper: s.con_upper.clone(),
            hessian,
            hess_csc: vec![0.0; nnz_h],
            merit,
            filter: Filter::default(),
            info: SqpInfo::default(),
            guess: None,
            residuals: KktResiduals::default(),
            eqp_shift_start: 0.0,
            hess_convex: false,
            hessian_stale: true,
            restoration: None,
            stagnation: Stagnation::default(),
            elastic_streak: 0,
            elastic_streak_violation: f64::INFINITY,
            inconsistent_streak: 0,
            iteration: 0,
            start,
            scratch_n: vec![0.0; s.n],
            scratch_m: vec![0.0; s.m],
            solver,
            s,
        }
    }

    pub fn settings(&self) -> &SqpSettings {
        &self.solver.settings
    }

    pub fn time_left(&self) -> f64 {
        self.settings().time_limit - self.start.elapsed().as_secs_f64()
    }

    /// Initial point, scaling, multipliers, first Hessian.
    fn initialize<P: Nlp, L: IterationLog>(
        &mut self,
        eval: &mut Evaluator<'_, P>,
        z0: &[f64],
        warm: Option<WarmStart<'_>>,
        log: &mut L,
    ) -> Result<(), SqpError> {
        let s = self.s;
        self.it.z.copy_from_slice(z0);
        project(&mut self.it.z, &s.var_lower, &s.var_upper);
        // Scaling from the unscaled derivatives at z0.
        eval.gradient_unscaled(&self.it.z, &mut self.it.grad)?;
        eval.jacobian_unscaled(&self.it.z, &mut self.it.jac)?;
        let scaling = match warm.and_then(|w| w.scaling) {
            Some(sc) => sc.clone(),
            None => ScalingFactors::gradient_based(
                &self.settings().scaling,
                &self.it.grad,
                &s.jac,
                &self.it.jac,
            ),
        };
        scaling.scale_gradient(&mut self.it.grad);
        scaling.scale_jacobian(&s.jac, &mut self.it.jac);
        for i in 0..s.m {
            self.con_lower[i] = s.con_lower[i] * scaling.constraints[i];
            self.con_upper[i] = s.con_upper[i] * scaling.constraints[i];
        }
        eval.set_scaling(scaling);
        eval.constraints(&self.it.z, &mut self.it.c)?;
        let steps = self.settings().initial_projection_steps;
        if steps > 0 && warm.is_none() && self.project_onto_equalities(eval, steps, log)? {
            eval.gradient(&self.it.z, &mut self.it.grad)?;
        }
        self.it.f = eval.objective(&self.it.z)?;
        self.it.violation = violation(&self.it.c, &self.con_lower, &self.con_upper).0;
        self.filter = Filter::new(self.it.violation, &self.settings().filter);
        match warm {
            Some(w) => {
                let sc = eval.scaling();
                for i in 0..s.m {
                    self.it.lambda[i] =
                        w.constraint_multipliers[i] * sc.objective / sc.constraints[i];
                }
                for j in 0..s.n {
                    self.it.mu[j] = w.bound_multipliers[j] * sc.objective;
                }
            }
            None if self.settings().least_squares_multipliers && s.m > 0 => {
                self.least_squares_multipliers(log);
            }
            None => {}
        }
        self.refresh_hessian(None);
        Ok(())
    }

    /// Updates (BFGS) the model Hessian at the current iterate, or marks
    /// the exact one for evaluation when a step needs it (see
    /// [`Run::current_hessian`]); `previous` is the point and gradient of
    /// the Lagrangian before the step, for BFGS.
    pub fn refresh_hessian(&mut self, previous: Option<(&[f64], &[f64])>) {
        self.hess_convex = false;
        if self.hessian.is_exact() {
            self.hessian_stale = true;
            return;
        }
        if let Some((z_old, grad_l_old)) = previous {
            let mut grad_l = self.it.grad.clone();
            self.s
                .jac
                .add_transpose_times(&self.it.jac, &self.it.lambda, &mut grad_l);
            let sv: Vec<f64> = self.it.z.iter().zip(z_old).map(|(a, b)| a - b).collect();
            let yv: Vec<f64> = grad_l.iter().zip(grad_l_old).map(|(a, b)| a - b).collect();
            self.hessian.update(&sv, &yv);
        }
        self.hessian
            .csc_values(&self.solver.hess_pattern, &mut self.hess_csc);
    }

    /// Evaluates the exact Hessian at the current iterate if it has not
    /// been yet: only once a step is to be computed there, so that the
    /// iterate that converges costs no Hessian (one of the default gait's
    /// twelve, about 10 ms).
    pub fn current_hessian<P: Nlp>(&mut self, eval: &mut Evaluator<'_, P>) -> Result<(), SqpError> {
        if self.hessian_stale {
            self.hessian.evaluate(eval, &self.it.z, &self.it.lambda)?;
            self.hessian
                .csc_values(&self.solver.hess_pattern, &mut self.hess_csc);
            self.hess_convex = false;
            self.hessian_stale = false;
        }
        Ok(())
    }

    /// For the rest of the iteration, the model Hessian is the caller's
    /// convex stand-in, if it has one (its elastic mode's if `elastic`):
    /// called before the first interior-point QP of an iteration (the
    /// shortcut keeps the Hessian).
    pub fn use_convex_hessian<P: Nlp>(
        &mut self,
        eval: &mut Evaluator<'_, P>,
        elastic: bool,
    ) -> Result<(), SqpError> {
        if self.hess_convex
            || !self
                .hessian
                .evaluate_convex(eval, &self.it.z, &self.it.lambda, elastic)?
        {
            return Ok(());
        }
        self.hessian
            .csc_values(&self.solver.hess_pattern, &mut self.hess_csc);
        self.hess_convex = true;
        Ok(())
    }

    /// KKT measures at the current iterate.
    pub fn measure(&mut self, scaling: &ScalingFactors) -> KktResiduals {
        kkt_residuals(
            self.s,
            &self.con_lower,
            &self.con_upper,
            &scaling.constraints,
            &self.it,
            &mut self.scratch_n,
        )
    }

    pub fn converged(&self, r: &KktResiduals) -> bool {
        let st = self.settings();
        r.inf_pr <= st.tol_primal
            && r.inf_du <= st.tol_dual
            && r.complementarity <= st.tol_complementarity
            && r.inf_pr_unscaled <= st.tol_primal_unscaled
    }

    /// Whether the constraints look locally infeasible in the way the
    /// feasibility test cannot see: every one of `ELASTIC_STALL` steps in a
    /// row needed the elastic QP (no linearisation was consistent) and the
    /// violation fell by less than a tenth over them. On the gait with a
    /// 1 N m torque limit the elastic steps go on for hundreds of
    /// iterations, the violation falling from 17 to 1.1 in the first 40
    /// and then creeping from 1.08 to 1.07 (measured). The streak is judged
    /// in windows of `ELASTIC_STALL` steps, each against the violation at
    /// its start, so that a fall early in a long streak does not hide the
    /// stall after it.
    fn elastic_stalled(&mut self, source: StepSource) -> bool {
        const ELASTIC_STALL: usize = 25;
        if source != StepSource::ElasticQp {
            self.elastic_streak = 0;
            return false;
        }
        if self.elastic_streak == 0 {
            self.elastic_streak_violation = self.residuals.inf_pr;
        }
        self.elastic_streak += 1;
        if self.elastic_streak < ELASTIC_STALL {
            return false;
        }
        // The next elastic step opens the next window.
        self.elastic_streak = 0;
        self.residuals.inf_pr > 0.9 * self.elastic_streak_violation
            && self.residuals.inf_pr > self.settings().tol_primal
    }

    /// The main loop; returns the final status.
    fn iterate<P: Nlp, L: IterationLog>(
        &mut self,
        eval: &mut Evaluator<'_, P>,
        log: &mut L,
    ) -> Result<SqpStatus, SqpError> {
        let mut last = IterationRecord {
            iter: 0,
            objective: 0.0,
            inf_pr: 0.0,
            inf_du: 0.0,
            complementarity: 0.0,
            step_norm: 0.0,
            alpha: 0.0,
            backtracks: 0,
            source: StepSource::None,
            decision: MeritDecision::None,
            qp_iterations: 0,
            qp_seconds: 0.0,
            shift_trials: 0,
            regularization: 0.0,
            penalty: self.merit.penalty(),
        };
        loop {
            eval.set_iteration(self.iteration);
            let scaling = eval.scaling().clone();
            self.residuals = self.measure(&scaling);
            last.iter = self.iteration;
            last.objective = self.it.f / scaling.objective;
            last.inf_pr = self.residuals.inf_pr;
            last.inf_du = self.residuals.inf_du;
            last.complementarity = self.residuals.complementarity;
            log.record(last.clone());
            if self.converged(&self.residuals) {
                return Ok(SqpStatus::Converged);
            }
            if self.iteration >= self.settings().max_iter {
                return Ok(SqpStatus::MaxIterations);
            }
            if self.time_left() <= 0.0 {
                return Ok(SqpStatus::MaxTime);
            }
            match self.take_step(eval, log)? {
                Ok(record) => last = record,
                Err(status) => return Ok(status),
            }
            if self.elastic_stalled(last.source) {
                log.message(
                    self.iteration,
                    "every linearisation inconsistent and the violation stalled: locally infeasible",
                );
                return Ok(SqpStatus::LocalInfeasibility);
            }
            self.iteration += 1;
        }
    }

    /// The solution object (without the history).
    fn finish<P: Nlp>(
        &mut self,
        eval: &Evaluator<'_, P>,
        status: SqpStatus,
        _log: &Recorder<'_>,
    ) -> SqpSolution {
        let s = self.s;
        let sc = eval.scaling().clone();
        let r = self.measure(&sc);
        let constraint_values: Vec<f64> = self
            .it
            .c
            .iter()
            .zip(&sc.constraints)
            .map(|(c, f)| c / f)
            .collect();
        let mut violated = Vec::new();
        let mut total = 0.0;
        for i in 0..s.m {
            let v = (s.con_lower[i] - constraint_values[i])
                .max(constraint_values[i] - s.con_upper[i])
                .max(0.0);
            total += v;
            if v * sc.constraints[i] > self.settings().tol_primal
                || v > self.settings().tol_primal_unscaled
            {
                violated.push(ViolatedConstraint {
                    index: i,
                    name: eval.nlp().constraint_name(i),
                    value: constraint_values[i],
                    lower: s.con_lower[i],
                    upper: s.con_upper[i],
                    violation: v,
                });
            }
        }
        violated.sort_by(|a, b| b.violation.total_cmp(&a.violation));
        let max_violation = violated.first().map(|v| v.violation).unwrap_or(0.0).max(
            (0..s.m)
                .map(|i| {
                    (s.con_lower[i] - constraint_values[i])
                        .max(constraint_values[i] - s.con_upper[i])
                        .max(0.0)
                })
                .fold(0.0, f64::max),
        );
        let infeasibility = if violated.is_empty() {
            None
        } else {
            Some(InfeasibilityReport {
                violated,
                total_violation: total,
            })
        };
        let total_time: Duration = self.start.elapsed();
        SqpSolution {
            status,
            constraint_multipliers: (0..s.m)
                .map(|i| self.it.lambda[i] * sc.constraints[i] / sc.objective)
                .collect(),
            bound_multipliers: self.it.mu.iter().map(|m| m / sc.objective).collect(),
            objective: self.it.f / sc.objective,
            z: self.it.z.clone(),
            constraint_values,
            max_violation,
            primal_infeasibility: r.inf_pr,
            dual_infeasibility: r.inf_du,
            complementarity: r.complementarity,
            iterations: self.iteration,
            timings: self.info.timings(total_time),
            counters: self.info.counters.clone(),
            infeasibility,
            scaling: sc,
            history: Vec::new(),
        }
    }
}
