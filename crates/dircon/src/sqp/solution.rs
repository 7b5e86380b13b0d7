//! What a solve returns.

use std::fmt;

use serde::{Deserialize, Serialize};

use super::info::{Counters, IterationRecord, Timings};
use super::scaling::ScalingFactors;

/// How the solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SqpStatus {
    /// The scaled KKT conditions hold to the tolerances.
    Converged,
    /// The iteration limit was reached.
    MaxIterations,
    /// The wall-clock limit was reached.
    MaxTime,
    /// The constraints cannot be satisfied near the final point: it is a
    /// stationary point of the constraint violation, which is not zero.
    /// [`SqpSolution::infeasibility`] names the violated constraints.
    LocalInfeasibility,
    /// No acceptable step could be found (line search failed even with a
    /// strongly regularised QP).
    StepFailure,
    /// Clarabel could not solve a QP subproblem, even in elastic form.
    QpFailure,
}

impl SqpStatus {
    /// `true` only for [`SqpStatus::Converged`].
    pub fn is_converged(self) -> bool {
        self == SqpStatus::Converged
    }
}

impl fmt::Display for SqpStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let text = match self {
            SqpStatus::Converged => "converged",
            SqpStatus::MaxIterations => "iteration limit reached",
            SqpStatus::MaxTime => "time limit reached",
            SqpStatus::LocalInfeasibility => "locally infeasible",
            SqpStatus::StepFailure => "step failure",
            SqpStatus::QpFailure => "QP subproblem failure",
        };
        f.write_str(text)
    }
}

/// One violated constraint row of the final point (unscaled units).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ViolatedConstraint {
    /// Row index.
    pub index: usize,
    /// Row name, when the problem names its rows.
    pub name: Option<String>,
    /// `c_i(z)`.
    pub value: f64,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Distance of `value` to `[lower, upper]`.
    pub violation: f64,
}

/// Which constraints stay violated, worst first.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct InfeasibilityReport {
    /// Rows violated by more than the primal tolerance, worst first.
    pub violated: Vec<ViolatedConstraint>,
    /// Sum of the (unscaled) violations.
    pub total_violation: f64,
}

impl fmt::Display for InfeasibilityReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{} constraint(s) stay violated (total violation {:.3e}, unscaled):",
            self.violated.len(),
            self.total_violation
        )?;
        for v in &self.violated {
            let name = v
                .name
                .as_deref()
                .map(|n| format!(" `{n}`"))
                .unwrap_or_default();
            writeln!(
                f,
                "  row {}{name}: value {:.6e} outside [{:.6e}, {:.6e}] by {:.3e}",
                v.index, v.value, v.lower, v.upper, v.violation
            )?;
        }
        Ok(())
    }
}

/// The result of a solve.  Multipliers follow the sign convention of
/// [`Nlp`](super::Nlp): `grad f + J' lambda + mu = 0` at a solution, with
/// `lambda[i] > 0` (`mu[j] > 0`) where the upper bound is active.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SqpSolution {
    /// How the solve ended.
    pub status: SqpStatus,
    /// The final point.
    pub z: Vec<f64>,
    /// Constraint multipliers (unscaled).
    pub constraint_multipliers: Vec<f64>,
    /// Bound multipliers (unscaled).
    pub bound_multipliers: Vec<f64>,
    /// Objective at `z` (unscaled).
    pub objective: f64,
    /// Constraint values at `z` (unscaled).
    pub constraint_values: Vec<f64>,
    /// Largest unscaled constraint violation.
    pub max_violation: f64,
    /// Largest scaled constraint violation (the `inf_pr` of the log).
    pub primal_infeasibility: f64,
    /// Scaled stationarity (`inf_du`).
    pub dual_infeasibility: f64,
    /// Scaled complementarity.
    pub complementarity: f64,
    /// SQP iterations.
    pub iterations: usize,
    /// Where the time went.
    pub timings: Timings,
    /// Event counts.
    pub counters: Counters,
    /// The violated rows, when the status is `LocalInfeasibility` (and, for
    /// information, whenever the final point is infeasible).
    pub infeasibility: Option<InfeasibilityReport>,
    /// The scaling factors used.
    pub scaling: ScalingFactors,
    /// One record per iteration (the data of the iteration table).
    pub history: Vec<IterationRecord>,
}
