//! The small interfaces the SQP loop is written against.  The loop
//! (`solver.rs`, `step.rs`, `linesearch.rs`) knows the algorithm; the
//! implementations beside this folder know the callbacks (`evaluator.rs`),
//! Clarabel (`qp.rs`), the penalty (`merit.rs`) and the recording
//! (`info_print.rs`).

use super::super::error::SqpError;
use super::super::info::IterationRecord;
use super::super::qp::{QpData, QpObjective, QpSolution};
use super::super::settings::PenaltySettings;
use super::super::structure::ProblemStructure;

/// The scaled problem: evaluations at a point, checked for finiteness.
pub(crate) trait ScaledProblem {
    fn objective(&mut self, z: &[f64]) -> Result<f64, SqpError>;
    fn gradient(&mut self, z: &[f64], out: &mut [f64]) -> Result<(), SqpError>;
    fn constraints(&mut self, z: &[f64], out: &mut [f64]) -> Result<(), SqpError>;
    fn jacobian(&mut self, z: &[f64], out: &mut [f64]) -> Result<(), SqpError>;
    /// Tells the evaluator the iteration number, for error messages.
    fn set_iteration(&mut self, iteration: usize);
}

/// A QP subproblem: scatter the local model in, solve it.
pub(crate) trait QpSubproblem {
    fn assemble(&mut self, s: &ProblemStructure, data: &QpData<'_>, objective: QpObjective);
    fn solve(&mut self, tol: f64, time_left: f64) -> Result<QpSolution, SqpError>;
}

/// The merit function that accepts or rejects trial points.
pub(crate) trait MeritFunction {
    fn value(&self, f: f64, violation: f64) -> f64;
    /// Updates the penalty for the step; returns the predicted reduction.
    fn update_penalty(
        &mut self,
        gd: f64,
        curv: f64,
        infeas_reduction: f64,
        max_multiplier: f64,
        settings: &PenaltySettings,
    ) -> f64;
    fn penalty(&self) -> f64;
    fn set_penalty(&mut self, penalty: f64);
}

/// Where the loop reports what it does.
pub(crate) trait IterationLog {
    fn record(&mut self, record: IterationRecord);
    /// A detail line (printed at `Verbosity::Detailed`).
    fn message(&mut self, iteration: usize, text: &str);
}
