//! The summary of a plan: the keys of CONVENTIONS.md (`converged`,
//! `status`, ..., `joint_symmetry_rms_rad`) plus the check of every
//! constraint family on the solution, as `summary.json` and as a table.

use super::metrics::{self, PerJoint, PerSide};
use super::verify;
use crate::gait::{GaitKind, GaitProblem};
use crate::sqp::SqpStatus;
use crate::transcription::{DirconNlp, DirconSolve, Trajectory};
use dynamics::Model;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt;

/// Constraint families violated by more than this on the solution are
/// listed as violated (the 1e-6).
pub const FEASIBILITY_TOL: f64 = 1e-6;

#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    pub gait: &'static str,
    pub converged: bool,
    pub status: String,
    pub iterations: usize,
    pub solve_seconds: f64,
    pub objective: f64,
    /// Largest violation of any row or bound, checked on the solution.
    pub max_violation: f64,
    /// Scaled stationarity and complementarity at the end.
    pub dual_infeasibility: f64,
    pub complementarity: f64,
    pub specific_resistance: f64,
    pub peak_torque_nm: PerJoint,
    pub step_length_m: PerSide,
    pub support_duration_s: PerSide,
    pub joint_symmetry_rms_rad: PerJoint,
    pub period_s: f64,
    pub stride_m: f64,
    /// Per constraint family, its largest violation on the solution.
    pub constraint_violation: BTreeMap<String, f64>,
    /// The families violated by more than 1e-6, worst first.
    pub violated_families: Vec<(String, f64)>,
    /// Where the time went, s.
    pub seconds_functions: f64,
    pub seconds_qp_build: f64,
    pub seconds_clarabel: f64,
    pub seconds_faer: f64,
}

fn status_name(s: SqpStatus) -> &'static str {
    match s {
        SqpStatus::Converged => "converged",
        SqpStatus::MaxIterations => "iteration_limit",
        SqpStatus::MaxTime => "time_limit",
        SqpStatus::LocalInfeasibility => "infeasible",
        SqpStatus::StepFailure => "step_failure",
        SqpStatus::QpFailure => "qp_failure",
    }
}

impl Summary {
    pub fn new(
        model: &Model,
        gait: &GaitProblem,
        nlp: &mut DirconNlp,
        result: &DirconSolve,
        traj: &Trajectory,
        solve_seconds: f64,
    ) -> Self {
        let sol = &result.solution;
        let timings = result.timings();
        let families = verify::violations_by_family(nlp, &sol.z);
        let max_violation = families.values().copied().fold(0.0, f64::max);
        let violated_families = verify::violated(&families, FEASIBILITY_TOL);
        let c = &gait.config;
        let nan_side = PerSide {
            left: f64::NAN,
            right: f64::NAN,
        };
        let nan_joint = PerJoint {
            overall: f64::NAN,
            per_joint: BTreeMap::new(),
        };
        Self {
            gait: match gait.kind {
                GaitKind::Symmetric => "symmetric",
                GaitKind::Baseline => "baseline",
            },
            converged: sol.status.is_converged() && violated_families.is_empty(),
            status: status_name(sol.status).to_string(),
            iterations: result.iterations(),
            solve_seconds,
            objective: sol.objective,
            max_violation,
            dual_infeasibility: sol.dual_infeasibility,
            complementarity: sol.complementarity,
            specific_resistance: metrics::specific_resistance(
                traj,
                &nlp.problem.actuated_v,
                model.total_mass(),
                c.stride_m,
            ),
            peak_torque_nm: metrics::peak_torque(traj, &gait.spec.actuated),
            step_length_m: metrics::step_lengths(model, traj).unwrap_or(nan_side),
            support_duration_s: metrics::support_durations(traj),
            joint_symmetry_rms_rad: metrics::joint_symmetry(model, traj).unwrap_or(nan_joint),
            period_s: traj.duration(),
            stride_m: c.stride_m,
            constraint_violation: families,
            violated_families,
            seconds_functions: timings.function_evaluation,
            seconds_qp_build: timings.qp_build,
            seconds_clarabel: timings.qp_solve,
            seconds_faer: timings.linear_algebra,
        }
    }
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let row = |f: &mut fmt::Formatter<'_>, k: &str, v: String| writeln!(f, "  {k:<28} {v}");
        writeln!(f, "{} gait", self.gait)?;
        row(f, "status", self.status.clone())?;
        row(f, "iterations", self.iterations.to_string())?;
        row(f, "solve time", format!("{:.3} s", self.solve_seconds))?;
        row(f, "objective", format!("{:.6}", self.objective))?;
        row(f, "max violation", format!("{:.2e}", self.max_violation))?;
        row(
            f,
            "specific resistance",
            format!("{:.4}", self.specific_resistance),
        )?;
        row(
            f,
            "peak torque",
            format!("{:.3} N m", self.peak_torque_nm.overall),
        )?;
        row(
            f,
            "step length left / right",
            format!(
                "{:.4} / {:.4} m",
                self.step_length_m.left, self.step_length_m.right
            ),
        )?;
        row(
            f,
            "support left / right",
            format!(
                "{:.4} / {:.4} s",
                self.support_duration_s.left, self.support_duration_s.right
            ),
        )?;
        row(
            f,
            "joint symmetry RMS",
            format!("{:.4} rad", self.joint_symmetry_rms_rad.overall),
        )?;
        for (family, v) in &self.violated_families {
            row(f, "violated", format!("{family} by {v:.3e}"))?;
        }
        Ok(())
    }
}
