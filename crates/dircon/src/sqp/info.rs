//! What the solver records while it runs: one [`IterationRecord`] per
//! iteration, the time spent in each part, and event counters.  Recording is
//! separate from printing (`info_print.rs`): the history is returned as data
//! whatever the verbosity.

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

/// Which subproblem produced an iteration's step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum StepSource {
    /// Iteration 0: no step yet.
    None,
    /// A Clarabel interior-point solve of the QP.
    Qp,
    /// A Clarabel solve of the elastic QP (the linearisation was inconsistent).
    ElasticQp,
    /// The equality-QP shortcut (faer LDL^T on the predicted active set).
    Eqp,
}

impl StepSource {
    /// One-letter code for the iteration table.
    pub fn code(self) -> char {
        match self {
            StepSource::None => ' ',
            StepSource::Qp => 'q',
            StepSource::ElasticQp => 'e',
            StepSource::Eqp => 'k',
        }
    }
}

/// What the line search decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum MeritDecision {
    /// Iteration 0.
    None,
    /// The full step was accepted.
    Full,
    /// The full step failed and its second-order correction was accepted.
    SecondOrderCorrection,
    /// Accepted after backtracking.
    Backtracked,
}

impl MeritDecision {
    /// One-letter code for the iteration table.
    pub fn code(self) -> char {
        match self {
            MeritDecision::None => ' ',
            MeritDecision::Full => 'f',
            MeritDecision::SecondOrderCorrection => 's',
            MeritDecision::Backtracked => 'b',
        }
    }
}

/// One line of the iteration log: the iterate reached, and the step that
/// reached it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IterationRecord {
    /// Iteration number (0 = the initial point).
    pub iter: usize,
    /// Unscaled objective.
    pub objective: f64,
    /// Scaled primal infeasibility (largest constraint violation).
    pub inf_pr: f64,
    /// Scaled dual infeasibility (stationarity).
    pub inf_du: f64,
    /// Scaled complementarity.
    pub complementarity: f64,
    /// Infinity norm of the step taken.
    pub step_norm: f64,
    /// Step length.
    pub alpha: f64,
    /// Line-search backtracks.
    pub backtracks: u32,
    /// Source of the step.
    pub source: StepSource,
    /// Merit decision.
    pub decision: MeritDecision,
    /// Interior-point iterations of the Clarabel solves of this step.
    pub qp_iterations: u32,
    /// Time spent solving subproblems for this step, seconds.
    pub qp_seconds: f64,
    /// Hessian shifts the equality-QP shortcut's first factorisation
    /// tried, the last the one that gave its KKT matrix the inertia of a
    /// well-posed equality QP (0: the step is not the shortcut's).
    #[serde(default)]
    pub shift_trials: u32,
    /// Hessian shift `delta` used by the step's QP.
    pub regularization: f64,
    /// l1 penalty parameter after the step.
    pub penalty: f64,
}

/// Time spent, seconds.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Timings {
    /// Whole solve.
    pub total: f64,
    /// In the caller's callbacks.
    pub function_evaluation: f64,
    /// Assembling QP data (scatters into the CSC value arrays, right-hand
    /// sides) and Clarabel's data updates.
    pub qp_build: f64,
    /// Inside Clarabel's solves (setup included).
    pub qp_solve: f64,
    /// In faer: Hessian convexification, the equality-QP shortcut, second-
    /// order corrections, least-squares multipliers.
    pub linear_algebra: f64,
}

/// Event counts.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Counters {
    /// Objective evaluations.
    pub objective: usize,
    /// Gradient evaluations.
    pub gradient: usize,
    /// Constraint evaluations.
    pub constraints: usize,
    /// Jacobian evaluations.
    pub jacobian: usize,
    /// Hessian evaluations.
    pub hessian: usize,
    /// Clarabel QP solves (normal form).
    pub qp_solves: usize,
    /// Clarabel elastic-QP solves.
    pub elastic_solves: usize,
    /// Clarabel feasibility-QP solves (steering of the elastic penalty).
    pub feasibility_solves: usize,
    /// Clarabel interior-point iterations, all solves.
    pub qp_iterations: usize,
    /// Steps taken from the equality-QP shortcut.
    pub eqp_steps: usize,
    /// Shortcut attempts that fell back to Clarabel.
    pub eqp_fallbacks: usize,
    /// Second-order corrections tried.
    pub soc_tried: usize,
    /// Second-order corrections accepted.
    pub soc_accepted: usize,
    /// Cholesky factorisations tried while convexifying the Hessian.
    pub convexify_factorizations: usize,
    /// LDL^T factorisations of the fixed-structure KKT matrix (the
    /// shortcut, its second-order corrections, the start's projection and
    /// the multiplier estimate); Schur-complement updates not counted.
    /// Absent from counters written before it was counted.
    #[serde(default)]
    pub kkt_factorizations: usize,
    /// Steps taken by the projection of the initial point onto the
    /// equality constraints (`SqpSettings::initial_projection_steps`).
    pub projection_steps: usize,
}

/// A stopwatch that adds into a `Duration`.
pub(crate) struct Stopwatch(Instant);

impl Stopwatch {
    pub fn start() -> Self {
        Self(Instant::now())
    }
    pub fn stop_into(self, total: &mut Duration) -> Duration {
        let dt = self.0.elapsed();
        *total += dt;
        dt
    }
}

/// Everything recorded during one solve.
#[derive(Default)]
pub(crate) struct SqpInfo {
    pub counters: Counters,
    pub eval_time: Duration,
    pub qp_build_time: Duration,
    pub qp_solve_time: Duration,
    pub linalg_time: Duration,
}

impl SqpInfo {
    pub fn timings(&self, total: Duration) -> Timings {
        Timings {
            total: total.as_secs_f64(),
            function_evaluation: self.eval_time.as_secs_f64(),
            qp_build: self.qp_build_time.as_secs_f64(),
            qp_solve: self.qp_solve_time.as_secs_f64(),
            linear_algebra: self.linalg_time.as_secs_f64(),
        }
    }
}
