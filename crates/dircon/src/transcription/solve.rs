//! Solving a transcribed problem: optional time-step continuation, and the
//! curvature stages of [`Curvature::Adaptive`].
//!
//! Time-step continuation: the time steps enter the collocation
//! nonlinearly, and from a poor initial guess a first SQP step that moves
//! them together with everything else lands where the QPs are badly
//! conditioned (measured on the hopper test: QP failure after two
//! iterations). Solving first with every time step pinned at its initial
//! value, then again with the steps free from that solution (same solver,
//! multipliers warm-started), converges: the first problem is close to a
//! fixed-grid collocation, the second starts near its answer.
//!
//! Curvature stages: should the adaptive curvature not converge (an
//! earlier version's line search stalled near the gait's solution at the
//! noise level of the violation, the complementarity just above
//! tolerance: 1.2e-6 after 55 iterations), a polishing stage with the
//! projected curvature from that point, multipliers warm-started, ends it
//! in a few iterations. A solve that ends locally infeasible gets no
//! polish.
//!
//! The iteration and time limits of the settings hold for the whole solve,
//! all stages together: each stage gets what the earlier ones left, and
//! the polish does not run when nothing is left (a user's `--time-limit
//! 60` used to allow a minute for the main stage and another for the
//! polish).

use std::time::Instant;

use super::curvature::Curvature;
use super::nlp::DirconNlp;
use crate::sqp::{SqpError, SqpSettings, SqpSolution, SqpSolver, SqpStatus, Timings, WarmStart};

/// What [`solve`] did.
#[derive(Debug)]
pub struct DirconSolve {
    /// The last stage's solution: the answer.
    pub solution: SqpSolution,
    /// The stages before it, in order (pinned time steps, adaptive
    /// curvature).
    pub earlier: Vec<SqpSolution>,
}

impl DirconSolve {
    /// SQP iterations of all stages.
    pub fn iterations(&self) -> usize {
        self.stages().map(|s| s.iterations).sum()
    }

    /// Time of all stages.
    pub fn timings(&self) -> Timings {
        let mut t = Timings::default();
        for s in self.stages() {
            t.total += s.timings.total;
            t.function_evaluation += s.timings.function_evaluation;
            t.qp_build += s.timings.qp_build;
            t.qp_solve += s.timings.qp_solve;
            t.linear_algebra += s.timings.linear_algebra;
        }
        t
    }

    /// The stages' solutions in the order they ran, the answer last.
    pub fn stages(&self) -> impl Iterator<Item = &SqpSolution> {
        self.earlier.iter().chain(std::iter::once(&self.solution))
    }
}

/// The iterations and time the stages may still use.
struct Budget {
    max_iter: usize,
    time_limit: f64,
    started: Instant,
    used_iterations: usize,
}

impl Budget {
    fn new(settings: &SqpSettings) -> Self {
        Self {
            max_iter: settings.max_iter,
            time_limit: settings.time_limit,
            started: Instant::now(),
            used_iterations: 0,
        }
    }

    fn spend(&mut self, stage: &SqpSolution) {
        self.used_iterations += stage.iterations;
    }

    /// `settings` limited to what is left (a stage given none stops at its
    /// starting point with the status of the limit reached).
    fn left(&self, settings: &SqpSettings) -> SqpSettings {
        SqpSettings {
            max_iter: self.max_iter.saturating_sub(self.used_iterations),
            time_limit: (self.time_limit - self.started.elapsed().as_secs_f64())
                .max(f64::MIN_POSITIVE),
            ..settings.clone()
        }
    }

    fn exhausted(&self) -> bool {
        self.used_iterations >= self.max_iter
            || self.started.elapsed().as_secs_f64() >= self.time_limit
    }
}

fn warm(s: &SqpSolution) -> WarmStart<'_> {
    WarmStart {
        constraint_multipliers: &s.constraint_multipliers,
        bound_multipliers: &s.bound_multipliers,
        scaling: None,
    }
}

/// Solves from `z0`; with `time_continuation`, in two stages as the module
/// explains (skipped when no time step is free); then, if the adaptive
/// curvature did not converge, a projected polishing stage.
pub fn solve(
    nlp: &mut DirconNlp,
    z0: &[f64],
    settings: SqpSettings,
    time_continuation: bool,
) -> Result<DirconSolve, SqpError> {
    let mut earlier = Vec::new();
    let mut budget = Budget::new(&settings);
    let hs = nlp.problem.layout.h.clone();
    let free = hs
        .iter()
        .any(|&h| nlp.problem.lower[h] < nlp.problem.upper[h]);
    let mut start = z0.to_vec();
    let mut warm_from: Option<SqpSolution> = None;
    if time_continuation && free {
        let saved: Vec<(f64, f64)> = hs
            .iter()
            .map(|&h| (nlp.problem.lower[h], nlp.problem.upper[h]))
            .collect();
        for &h in &hs {
            let v = z0[h].clamp(nlp.problem.lower[h], nlp.problem.upper[h]);
            nlp.problem.lower[h] = v;
            nlp.problem.upper[h] = v;
        }
        // Pinned bounds change the QP's structure (equalities instead of
        // ranges), so each stage has its own solver.
        let pinned =
            SqpSolver::new(nlp, budget.left(&settings)).and_then(|mut s| s.solve(nlp, z0, None));
        for (&h, &(lo, hi)) in hs.iter().zip(&saved) {
            nlp.problem.lower[h] = lo;
            nlp.problem.upper[h] = hi;
        }
        let pinned = pinned?;
        budget.spend(&pinned);
        if pinned.status.is_converged() {
            start = pinned.z.clone();
            warm_from = Some(pinned);
        } else {
            earlier.push(pinned);
        }
    }
    // Even after a pinned stage that used up the limits, the free stage
    // runs (and stops at once), so that the answer is of the problem asked.
    let mut solver = SqpSolver::new(nlp, budget.left(&settings))?;
    let solution = solver.solve(nlp, &start, warm_from.as_ref().map(warm))?;
    budget.spend(&solution);
    earlier.extend(warm_from);
    // Locally infeasible constraints stay so with another Hessian model:
    // the polish is for an endgame that did not converge, within the limits.
    if solution.status.is_converged()
        || solution.status == SqpStatus::LocalInfeasibility
        || !matches!(nlp.curvature, Curvature::Adaptive { .. })
        || budget.exhausted()
    {
        return Ok(DirconSolve { solution, earlier });
    }
    solver.update_settings(budget.left(&settings))?;
    let adaptive = nlp.curvature;
    nlp.curvature = Curvature::BlockProjected;
    let polished = solver.solve(nlp, &solution.z, Some(warm(&solution)));
    nlp.curvature = adaptive;
    let polished = polished?;
    // A polish that does not converge either leaves the adaptive answer.
    let (solution, other) = if polished.status.is_converged() {
        (polished, solution)
    } else {
        (solution, polished)
    };
    earlier.push(other);
    Ok(DirconSolve { solution, earlier })
}
